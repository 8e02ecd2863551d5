//! Module-level checks through the host, as fixtures
//! (`tests/common/fixture.rs`): the diagnostics of each fixture's modules,
//! the `unused-` lints aside, are exactly its marks; several modules and
//! search roots stand under `//- [@ROOT] PATH` headers. Each test names
//! the spec section whose rule it checks.

mod common;

use common::fixture::{Fixture, check_fixture};
use mdl_analysis::{AnalysisHost, FileId};

/// A host with the fixture's files, and a function giving the id of the
/// module at a path.
fn host_of(text: &str) -> (AnalysisHost, impl Fn(&str) -> FileId + use<>) {
    let fixture = Fixture::parse(text);
    let (host, ids) = fixture.host();
    let paths: Vec<String> = fixture
        .files
        .iter()
        .map(|(_, path, _)| path.clone())
        .collect();
    let id = move |path: &str| {
        let index = paths
            .iter()
            .position(|file| file == path)
            .expect("the fixture holds the file");
        ids[index].expect("a module")
    };
    (host, id)
}

#[test]
fn a_clean_module_has_no_diagnostics() {
    check_fixture(
        "mdl 1.4;
import ::df::*;
export float f() { return 1.0; }
",
    );
}

#[test]
fn standard_modules_always_resolve_section_16() {
    check_fixture(
        "mdl 1.4;
import ::anno::*, math::*, ::std::*, limits::*, state::*, tex::*, debug::*, df::*;
using df import fresnel_layer;
",
    );
}

#[test]
fn a_missing_module_is_reported_at_its_path_section_15_1() {
    check_fixture(
        "mdl 1.4;
import ::nowhere::lib::*;
//     ^^^^^^^^^^^^^^ error[module-not-found]
",
    );
    check_fixture(
        "mdl 1.4;
using ::nowhere import x;
//    ^^^^^^^^^ error[module-not-found]
",
    );
}

#[test]
fn modules_are_found_on_the_search_paths_section_2_2() {
    check_fixture(
        "//- /lib/util.mdl
mdl 1.4;
export float one() { return 1.0; }
//- @1 /app/helper.mdl
mdl 1.4;
//- @1 /app/main.mdl
mdl 1.4;
import ::lib::util::one;
import lib::util::*;
import .::helper::*;
import helper::*;
",
    );
}

#[test]
fn parent_package_imports_section_15_1() {
    check_fixture(
        "//- /P1/user.mdl
mdl 1.4;
import ..::P2::M::example_material;
import ..::..::top::*;
//     ^^^^^^^^^^^ error[invalid-import-path]
//- /P2/M.mdl
mdl 1.4;
export material example_material() = material();
",
    );
}

#[test]
fn strict_relative_imports_must_not_be_shadowed_check_1() {
    check_fixture(
        "//- /a/b/y.mdl
mdl 1.4;
//- @1 /a/b/test.mdl
mdl 1.4;
import .::y::*;
//     ^^^^ error[module-shadowed]
//- @1 /a/b/y.mdl
mdl 1.4;
",
    );
}

#[test]
fn weak_relative_imports_must_not_be_shadowed_in_the_module_directory_check_2() {
    check_fixture(
        "//- /a/b/y.mdl
mdl 1.4;
//- @1 /a/b/test.mdl
mdl 1.4;
import y::*;
//     ^ error[module-shadowed]
import ::a::b::y::*;
//     ^^^^^^^^^ error[module-shadowed]
//- @1 /a/b/y.mdl
mdl 1.4;
",
    );
}

#[test]
fn an_import_must_name_a_declaration_or_all_section_15_1() {
    check_fixture(
        "mdl 1.4;
import df;
//@0 ^^^^^^^^^^ error[incomplete-import]
",
    );
}

#[test]
fn a_module_must_not_import_itself_section_15_1() {
    check_fixture(
        "mdl 1.4;
import ::m::*;
//     ^^^ error[self-import]
",
    );
}

#[test]
fn import_cycles_are_errors_in_every_module_of_the_cycle_section_15_1() {
    let text = "//- /a.mdl
mdl 1.4;
import ::b::*;
//     ^^^ error[import-cycle]
//- /b.mdl
mdl 1.4;
import ::c::*;
//     ^^^ error[import-cycle]
//- /c.mdl
mdl 1.4;
import ::a::*;
//     ^^^ error[import-cycle]
import ::d::*;
//- /d.mdl
mdl 1.4;
";
    check_fixture(text);
    let (host, id) = host_of(text);
    let diagnostic = host
        .diagnostics(id("/a.mdl"))
        .iter()
        .find(|d| d.code == "import-cycle")
        .unwrap()
        .clone();
    assert!(
        diagnostic.message.contains("`::b` imports `::c`"),
        "{}",
        diagnostic.message
    );
    assert_eq!(diagnostic.related[0].file, id("/c.mdl"));
}

#[test]
fn the_version_declaration_comes_first_section_4_1() {
    check_fixture(
        "import ::df::*;
//@0 ^ error[missing-version]
",
    );
    check_fixture(
        "import ::df::*;
mdl 1.4;
//@0 ^^^^^^^^ error[version-not-first]
",
    );
    check_fixture(
        "mdl 1.4;
mdl 1.4;
//@0 ^^^^^^^^ error[duplicate-version]
",
    );
    check_fixture(
        "mdl 0.9;
//  ^^^ error[invalid-version]
",
    );
    check_fixture(
        "mdl 1.4f;
//  ^^^^ error[invalid-version]
",
    );
    // Older versions are checked as 1.4.
    check_fixture(
        "/* header */
// more
mdl 1.3;
",
    );
    // An empty module has no line to mark.
    let (host, id) = host_of("");
    let codes: Vec<&str> = host
        .diagnostics(id("/m.mdl"))
        .iter()
        .map(|d| d.code)
        .collect();
    assert_eq!(codes, ["missing-version"]);
}

#[test]
fn newer_modules_get_one_warning_instead_of_semantic_errors() {
    check_fixture(
        "mdl 1.7;
//@0 ^^^^^^^^ warning[unsupported-version]
import ::nowhere::*;
float g = 1.0;
float f(float lambda) { return cast<float>(lambda); }
",
    );
}

#[test]
fn imports_come_before_the_module_annotation_and_declarations_section_15_1() {
    check_fixture(
        "mdl 1.4;
import ::anno::*;
module [[ anno::author(\"x\") ]];
import ::df::*;
//@0 ^^^^^^^^^^^^^^^ error[import-after-declaration]
float f() { return 1.0; }
using ::math import sin;
//@0 ^^^^^^^^^^^^^^^^^^^^^^^^ error[import-after-declaration]
",
    );
    check_fixture(
        "mdl 1.4;
import ::anno::*;
float f() { return 1.0; }
module [[ anno::author(\"x\") ]];
//@0 ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[misplaced-module-annotation]
module [[ ]];
//@0 ^^^^^^^^^^^^^ error[duplicate-module-annotation]
",
    );
}

#[test]
fn there_are_no_global_variables_section_4_3() {
    check_fixture(
        "mdl 1.4;
float g = 1.0;
//@0 ^^^^^^^^^^^^^^ error[global-variable]
const float k = 2.0;
",
    );
}

#[test]
fn only_module_level_declarations_are_exported_section_15_2() {
    check_fixture(
        "mdl 1.4;
export float f() { export const int k = 1; return k; }
//                 ^^^^^^ error[local-export]
",
    );
}

#[test]
fn a_return_statement_needs_a_value_section_11_3() {
    check_fixture(
        "mdl 1.4;
float f() { return; }
//          ^^^^^^^ error[return-without-value]
",
    );
}

#[test]
fn syntax_of_later_versions_is_reported_in_1_4_modules() {
    check_fixture(
        "mdl 1.4;
int f(float x) { return cast<int>(x); }
//                      ^^^^ error[newer-syntax]
auto g() { return 1; }
//@0 ^^^^ error[newer-syntax]
export declarative struct s in c { int a; };
//     ^^^^^^^^^^^ error[newer-syntax]
//                             ^ error[newer-syntax]
//                             ^ error[used-before-declaration]
struct_category c;
//@0 ^^^^^^^^^^^^^^^ error[newer-syntax]
float h(float a,) { return a; }
//             ^ error[newer-syntax]
hair_bsdf k();
//@0 ^^^^^^^^^ error[material-type-in-function]
//@0 ^^^^^^^^^ error[newer-syntax]
//        ^ error[missing-definition]
import ::'ü'::*;
//@0 ^^^^^^^^^^^^^^^^^ error[import-after-declaration]
//     ^^^^^^ error[module-not-found]
//       ^^^^ error[newer-syntax]
",
    );
}

#[test]
fn literals_follow_section_5_7() {
    check_fixture(
        "mdl 1.4;
const int a = 089;
//            ^^^ error[invalid-octal-literal]
const int b = 2147483648;
//            ^^^^^^^^^^ error[integer-overflow]
const int c = -2147483648;
const int d = 0xFFFFFFFF;
const string s = \"\\q \\u00e9 \\x41 \\x414\";
//                ^^ error[invalid-escape]
//                               ^^^^^ error[invalid-escape]
",
    );
}

#[test]
fn fixing_a_file_updates_its_diagnostics_and_its_importers() {
    let text = "//- /a.mdl
mdl 1.4;
import ::b::*;
//     ^^^ error[import-cycle]
//- /b.mdl
mdl 1.4;
import ::a::*;
//     ^^^ error[import-cycle]
";
    check_fixture(text);
    let (mut host, id) = host_of(text);
    let (a, b) = (id("/a.mdl"), id("/b.mdl"));
    host.set_file_text(b, "mdl 1.4;\n".to_string());
    // Only the lint of `a`'s import, which nothing uses, is left.
    let codes =
        |file| -> Vec<&'static str> { host.diagnostics(file).iter().map(|d| d.code).collect() };
    assert_eq!(codes(a), ["unused-import"]);
    assert!(codes(b).is_empty());
}

/// Section 15.1's module `m` with `a`, `b`, `c` and module `n` with `d`,
/// beside the fixture's `/main.mdl`.
fn with_m_and_n(main: &str) -> String {
    format!(
        "//- /m.mdl
mdl 1.4;
export float a() {{ return 1.0; }}
export float b() {{ return 2.0; }}
export float c() {{ return 3.0; }}
float hidden() {{ return 4.0; }}
//- /n.mdl
mdl 1.4;
export float d() {{ return 1.0; }}
//- /main.mdl
{main}"
    )
}

#[test]
fn the_import_forms_of_section_15_1() {
    check_fixture(&with_m_and_n(
        "mdl 1.4;
import m::*, n::*;
",
    ));
    check_fixture(&with_m_and_n(
        "mdl 1.4;
import m::a, m::b, n::d;
",
    ));
    check_fixture(&with_m_and_n(
        "mdl 1.4;
using m import *;
",
    ));
    check_fixture(&with_m_and_n(
        "mdl 1.4;
using m import a, b;
",
    ));
    // Importing twice is fine.
    check_fixture(&with_m_and_n(
        "mdl 1.4;
import m::*;
using m import a, b;
import m::a;
",
    ));
}

#[test]
fn imported_names_must_be_exported_section_15_2() {
    check_fixture(&with_m_and_n(
        "mdl 1.4;
import m::hidden;
//        ^^^^^^ error[not-exported]
",
    ));
    check_fixture(&with_m_and_n(
        "mdl 1.4;
using n import d, e;
//                ^ error[unknown-import]
",
    ));
}

#[test]
fn re_exports_make_names_importable_from_the_exporting_module_section_15_2() {
    check_fixture(
        "//- /example.mdl
mdl 1.4;
using p import a;
import p::b;
import p::c;
//        ^ error[unknown-import]
//- /m.mdl
mdl 1.4;
export float a() { return 1.0; }
export float b() { return 2.0; }
export float c() { return 3.0; }
float hidden() { return 4.0; }
//- /p.mdl
mdl 1.4;
export using m import a, b;
",
    );
}

#[test]
fn qualified_imports_cannot_be_exported_section_15_2() {
    check_fixture(&with_m_and_n(
        "mdl 1.4;
export import m::a;
//@0 ^^^^^^^^^^^^^^^^^^^ error[export-qualified-import]
",
    ));
}

#[test]
fn a_name_is_imported_unqualified_from_one_module_only_section_15_2() {
    // The example of section 15.2: `p` re-exports `m::a`, and importing
    // `a` unqualified from both is still an error.
    let text = "//- /example.mdl
mdl 1.4;
using m import a;
using p import a;
//             ^ error[conflicting-unqualified-import]
//- /m.mdl
mdl 1.4;
export float a() { return 1.0; }
export float b() { return 2.0; }
export float c() { return 3.0; }
float hidden() { return 4.0; }
//- /p.mdl
mdl 1.4;
export using m import a, b;
";
    check_fixture(text);
    let (host, id) = host_of(text);
    let file = id("/example.mdl");
    let conflict = host
        .diagnostics(file)
        .iter()
        .find(|d| d.code == "conflicting-unqualified-import")
        .unwrap()
        .clone();
    assert_eq!(conflict.related[0].file, file);
}

#[test]
fn module_level_names_do_not_clash() {
    check_fixture(
        "mdl 1.4;
struct s { int a; };
float s() { return 1.0; }
//    ^ error[redeclaration]
const int k = 1;
const int k = 2;
//        ^ error[redeclaration]
enum e { k2, k3 };
const int k3 = 3;
//        ^^ error[redeclaration]
",
    );
    // Overloads.
    check_fixture(
        "mdl 1.4;
float f(int a) { return 1.0; }
float f(float a) { return 2.0; }
float f(float a);
",
    );
    // Annotations share the name space with functions (section 14).
    check_fixture(
        "mdl 1.4;
annotation f();
float f() { return 1.0; }
//    ^ error[redeclaration]
",
    );
}

#[test]
fn overloads_are_exported_all_or_none_section_15_2() {
    check_fixture(
        "mdl 1.4;
export float f(int a) { return 1.0; }
float f(float a) { return 2.0; }
//    ^ error[mixed-export-overloads]
",
    );
}

#[test]
fn unqualified_imported_functions_may_get_more_overloads_section_15_3() {
    check_fixture(&with_m_and_n(
        "mdl 1.4;
using m import a;
float a(int x) { return 2.0; }
",
    ));
    check_fixture(&with_m_and_n(
        "mdl 1.4;
using m import a;
const float a = 2.0;
//          ^ error[redeclaration]
",
    ));
    // A qualified import does not bring `a` into the module's scope.
    check_fixture(&with_m_and_n(
        "mdl 1.4;
import m::a;
const float a = 2.0;
",
    ));
}

#[test]
fn re_export_cycles_terminate() {
    check_fixture(
        "//- /a.mdl
mdl 1.4;
export using b import *;
//           ^ error[import-cycle]
export float fa() { return 1.0; }
//- /b.mdl
mdl 1.4;
export using a import *;
//           ^ error[import-cycle]
export float fb() { return 1.0; }
",
    );
}

#[test]
fn incremental_edits_give_the_diagnostics_of_a_fresh_parse() {
    let text = "mdl 1.4;\nimport ::math::*;\nfloat f(float x) {\n  return math::sin(x) + 1.0;\n}\n";
    let (mut host, id) = host_of(text);
    let file = id("/m.mdl");
    let findings = |host: &AnalysisHost| -> Vec<(&'static str, String)> {
        let text = host.file_text(file);
        host.diagnostics(file)
            .iter()
            .filter(|d| !d.code.starts_with("unused-"))
            .map(|d| (d.code, text[d.range.clone()].to_string()))
            .collect()
    };
    // Type a misspelling into the call, then a missing semicolon, then fix both.
    let at = text.find("sin(").unwrap() + 3;
    host.edit_file(file, at..at, "n");
    assert_eq!(
        findings(&host),
        vec![("unknown-name", "math::sinn".to_string())]
    );
    let semicolon = host.file_text(file).find("1.0;").unwrap() + 3;
    host.edit_file(file, semicolon..semicolon + 1, "");
    // What the edits left is what a fresh parse of the text gives. (Not
    // as a fixture: its marks, comments after the line, would move the
    // missing semicolon's place.)
    let (fresh, fresh_id) = host_of(host.file_text(file));
    let fresh_file = fresh_id("/m.mdl");
    let codes = |host: &AnalysisHost, file| -> Vec<&'static str> {
        host.diagnostics(file).iter().map(|d| d.code).collect()
    };
    assert_eq!(codes(&host, file), codes(&fresh, fresh_file));
    assert!(codes(&host, file).contains(&"missing-token"));
    host.edit_file(file, semicolon..semicolon, ";");
    host.edit_file(file, at..at + 1, "");
    assert_eq!(host.file_text(file), text);
    assert!(findings(&host).is_empty());
}

#[test]
fn package_files_hold_the_package_annotation_section_15_7() {
    // `/pkg/package.pkg` is the example of 15.7.
    check_fixture(
        "//- /pkg/bad/package.pkg
mdl 1.4;
module [[ ]];
//@0 ^^^^^^^^^^^^^ error[module-annotation-in-package]
float f();
//@0 ^^^^^^^^^^ error[declaration-in-package]
//- /pkg/m.mdl
mdl 1.4;
package [[ ]];
//@0 ^^^^^^^^^^^^^^ error[package-annotation-in-module]
//- /pkg/package.pkg
mdl 1.3;
import anno::*;
package [[ anno::display_name(\"Example Package\") ]];
",
    );
}

#[test]
fn every_path_through_a_function_body_returns_section_12() {
    // "A function return value must be initialized with a return statement."
    check_fixture(
        "mdl 1.4;
enum mode { a, b };
float branches(bool c) { if (c) return 1.0; else { return 2.0; } }
float endless() { while (true) { } }
float endless_for() { for (int i = 0; ; ++i) { if (i > 3) return 1.0; } }
float exhaustive(mode m) { switch (m) { case a: return 1.0; case b: return 2.0; } }
float with_default(int i) { switch (i) { case 0: return 1.0; default: return 2.0; } }
float do_loop() { do { return 1.0; } while (false); }
material expression_bodied() = material();
",
    );
    check_fixture(
        "mdl 1.4;
float f(bool c) { if (c) return 1.0; }
//                                   ^ error[missing-return]
",
    );
    check_fixture(
        "mdl 1.4;
float f(int i) { while (i < 3) { return 1.0; } }
//                                             ^ error[missing-return]
",
    );
    check_fixture(
        "mdl 1.4;
float f() { while (true) { break; } }
//                                  ^ error[missing-return]
",
    );
    check_fixture(
        "mdl 1.4;
float f(int i) { switch (i) { case 0: return 1.0; } }
//                                                  ^ error[missing-return]
",
    );
    check_fixture(
        "mdl 1.4;
float f(int i) { switch (i) { case 0: return 1.0; default: break; } }
//                                                                  ^ error[missing-return]
",
    );
    check_fixture(
        "mdl 1.4;
enum e { a, b };
float f(e v) { switch (v) { case a: return 1.0; } }
//             ^^^^^^ warning[unhandled-enum-value]
//                                                ^ error[missing-return]
",
    );
    check_fixture(
        "mdl 1.4;
float f() { float x = 1.0; }
//                         ^ error[missing-return]
",
    );
}

#[test]
fn statements_after_a_jump_are_unreachable_section_11() {
    check_fixture(
        "mdl 1.4;
float f(int i) {
  while (i > 0) { break; i = 0; }
//                       ^^^^^^ warning[unreachable-code]
  return 1.0;
  i = 2;
//^^^^^^ warning[unreachable-code]
}
",
    );
    check_fixture(
        "mdl 1.4;
float f(int i) {
  switch (i) { case 0: return 1.0; case 1: i = 3; break; }
  return 2.0;
}
",
    );
}

#[test]
fn constants_are_neither_uniform_nor_varying_section_6_6() {
    check_fixture(
        "mdl 1.4;
const uniform float k = 1.0;
//    ^^^^^^^ error[frequency-on-constant]
const float j = 2.0;
",
    );
}

#[test]
fn struct_fields_have_no_size_deferred_arrays_section_8() {
    check_fixture(
        "mdl 1.4;
struct s { float[<n>] a; float[3] b; };
//               ^^^ error[deferred-array-field]
",
    );
}

#[test]
fn exported_signatures_name_only_exported_declarations_section_15_2() {
    check_fixture(
        "mdl 1.4;
struct hidden { float a; };
export struct shown { float a; };
enum hidden_mode { off, on };
const float hidden_default = 1.0;
float helper() { return 2.0; }
export float f(hidden h, shown s = shown(hidden_default)) { return s.a; }
//             ^^^^^^ error[unexported-in-exported-signature]
//                                       ^^^^^^^^^^^^^^ error[unexported-in-exported-signature]
export hidden g() { return hidden(); }
//     ^^^^^^ error[unexported-in-exported-signature]
export float k(float x = helper()) { return x; }
//                       ^^^^^^ error[unexported-in-exported-signature]
export float m(int i = on) { return 1.0; }
//                     ^^ error[unexported-in-exported-signature]
float internal(hidden h = hidden(helper())) { return h.a; }
",
    );
    // Declarations of other modules are exported by them, which is enough.
    check_fixture(
        "//- /a.mdl
mdl 1.4;
export struct pair { float x; };
//- /b.mdl
mdl 1.4;
import a::pair;
export float f(a::pair p = a::pair()) { return p.x; }
",
    );
}

#[test]
fn struct_fields_without_defaults_come_first_section_8() {
    check_fixture(
        "mdl 1.4;
struct s { float a; float b = 1.0; float c; int d = 2; };
//                                       ^ error[field-default-order]
struct t { float a; float b = 1.0; };
",
    );
}

#[test]
fn an_enumerator_cannot_share_the_enum_name_section_9() {
    check_fixture(
        "mdl 1.4;
enum e { a, e };
//          ^ error[redeclaration]
",
    );
}

#[test]
fn a_struct_cannot_contain_itself_section_8() {
    check_fixture(
        "mdl 1.4;
struct s { float a; s next; };
//                  ^ error[recursive-struct]
struct t { s inner; float[2] b; };
",
    );
}

#[test]
fn struct_field_names_are_distinct_section_8() {
    check_fixture(
        "mdl 1.4;
struct s { float x; int x; float y; };
//                      ^ error[duplicate-field]
",
    );
}

#[test]
fn statements_without_effect_are_warned_about() {
    // The loop's work is in its update; its `;` body is a lint.
    check_fixture(
        "mdl 1.4;
import ::debug::*;
float f(float x) {
  x == 1.0;
//^^^^^^^^ warning[no-effect]
  x + 1.0, x;
//^^^^^^^^^^ warning[no-effect]
  x = 2.0, x;
  x++;
  debug::breakpoint();
  for (; x < 3.0; x += 1.0) ;
//                          ^ warning[empty-body]
  return x;
}
",
    );
}
