//! Name resolution through the host: scopes, imports and the standard
//! modules, as fixtures (`tests/common/fixture.rs`): the diagnostics of
//! each fixture's modules are exactly its marks (`check_every_diagnostic`
//! counts the `unused-` lints too). Each test names the spec section of
//! its rule.

mod common;

use std::collections::BTreeMap;

use common::fixture::{Fixture, check_every_diagnostic, check_fixture};
use mdl_analysis::AnalysisHost;

#[test]
fn names_resolve_through_the_standard_modules_section_16() {
    check_every_diagnostic(
        "mdl 1.4;
import ::math::*;
import ::state::normal;
import ::anno::*;
import ::df::*;
export float f(float x = 0.5 [[ anno::hard_range(0.0, 1.0) ]]) { return math::sin(x) + state::normal().x + math::PI; }
export material m() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf()));
",
    );
}

#[test]
fn std_re_exports_every_standard_module_section_16() {
    check_every_diagnostic(
        "mdl 1.4;
import std::*;
export float stdlib_example() { return std::sin(std::HALF_PI); }
",
    );
}

#[test]
fn misspelled_names_are_errors() {
    check_fixture(
        "mdl 1.4;
import ::math::*;
float f(float x) { return math::sinn(x) + y; }
//                        ^^^^^^^^^^ error[unknown-name]
//                                        ^ error[unknown-name]
",
    );
}

#[test]
fn a_module_must_be_imported_to_qualify_a_name_section_15_1() {
    check_fixture(
        "mdl 1.4;
float f(float x) { return math::sin(x); }
//                        ^^^^^^^^^ error[module-not-imported]
",
    );
    check_fixture(
        "mdl 1.4;
import ::math::cos;
float f(float x) { return math::sin(x) + math::cos(x); }
//                        ^^^^^^^^^ error[not-imported]
",
    );
}

#[test]
fn unqualified_use_needs_a_using_import_section_15_1() {
    check_fixture(
        "mdl 1.4;
import ::math::*;
float f(float x) { return sin(x); }
//                        ^^^ error[unknown-name]
",
    );
    check_fixture(
        "mdl 1.4;
using ::math import sin;
float f(float x) { return sin(x); }
",
    );
    check_fixture(
        "mdl 1.4;
using ::math import *;
float f(float x) { return sin(x) * PI; }
",
    );
}

#[test]
fn importing_an_enum_type_imports_its_values() {
    // The MDL SDK's examples import `tex::gamma_mode` and use
    // `tex::gamma_linear`; `using base import mono_mode` brings
    // `mono_average` in unqualified.
    check_every_diagnostic(
        "mdl 1.4;
import ::tex::gamma_mode;
using ::df import scatter_mode;
export tex::gamma_mode g() { return tex::gamma_linear; }
export scatter_mode s() { return scatter_reflect; }
",
    );
}

#[test]
fn module_level_declarations_are_visible_after_their_declaration() {
    check_fixture(
        "mdl 1.4;
float f() { return g(); }
//                 ^ error[used-before-declaration]
float g() { return 1.0; }
",
    );
    // A prototype declares it.
    check_fixture(
        "mdl 1.4;
float g();
float f() { return g(); }
float g() { return 1.0; }
",
    );
    check_fixture(
        "mdl 1.4;
struct s { int a; };
enum e { one = 1, two = one + 1 };
const int k = two;
s f(e v = two) { return s(k); }
",
    );
}

#[test]
fn locals_follow_block_scopes_section_11() {
    check_fixture(
        "mdl 1.4;
float f(int n) {
  float sum = 0.0;
  for (int i = 0; i < n; ++i) { float x = i; sum += x; }
  switch (n) { case 0: { float y = 1.0; sum += y; } break; case 1: float z = 2.0; sum += z; break; }
  return sum + i + x;
//             ^ error[unknown-name]
//                 ^ error[unknown-name]
}
",
    );
}

#[test]
fn each_switch_case_is_its_own_scope() {
    check_fixture(
        "mdl 1.4;
int f(int n) {
  switch (n) { case 0: int a = 1; return a; case 1: return a; }
//                                                         ^ error[unknown-name]
  return 0;
}
",
    );
}

#[test]
fn a_local_is_visible_after_its_declarator() {
    check_fixture(
        "mdl 1.4;
float f() { float a = 1.0, b = a; return b; }
",
    );
    check_fixture(
        "mdl 1.4;
float f() { float b = a; float a = 1.0; return b + a; }
//                    ^ error[unknown-name]
",
    );
}

#[test]
fn parameters_share_the_body_scope_section_12() {
    // "It is thus not possible to shadow function parameters immediately
    // in the function body."
    check_fixture(
        "mdl 1.4;
float f(float x) { float x = 2.0; return x; }
//                       ^ error[redeclaration]
",
    );
    // Legal in a nested block; only the shadowing lint.
    check_fixture(
        "mdl 1.4;
float f(float x) { { float x = 2.0; return x; } }
//                         ^ warning[shadowed-parameter]
",
    );
    check_fixture(
        "mdl 1.4;
float f() { float a; int a; return 1.0; }
//                       ^ error[redeclaration]
",
    );
}

#[test]
fn let_expressions_scope_their_variables_sections_12_7_and_13_8() {
    check_fixture(
        "mdl 1.4;
import ::df::*;
material m(color tint = color(1.0)) = let {
  bsdf b = df::diffuse_reflection_bsdf(tint: tint);
  material_surface s = material_surface(scattering: b);
} in material(surface: s);
float g() { return b; }
//                 ^ error[unknown-name]
",
    );
}

#[test]
fn size_identifiers_bind_in_parameters_return_type_and_body_section_12_5() {
    check_every_diagnostic(
        "mdl 1.4;
int local_variable_example(int[<n>] a) {
  int[n] b = a;
  float[n] c;
  return b[0] + n + int(c[0]);
}
float[N] copy(float[<N>] values) { return values; }
",
    );
}

#[test]
fn parameter_defaults_see_earlier_parameters() {
    check_fixture(
        "mdl 1.4;
int add(int a, int b = a + 1) { return a + b; }
",
    );
}

#[test]
fn unknown_annotations_are_warnings_section_14() {
    check_every_diagnostic(
        "mdl 1.4;
import ::anno::*;
float f() [[ anno::no_such_thing(), my_marker() ]] { return 1.0; }
//           ^^^^^^^^^^^^^^^^^^^ warning[unknown-annotation]
//                                  ^^^^^^^^^ warning[unknown-annotation]
",
    );
    check_every_diagnostic(
        "mdl 1.4;
annotation my_marker();
float f() [[ my_marker() ]] { return 1.0; }
",
    );
}

#[test]
fn unused_variables_and_parameters_are_warnings() {
    check_every_diagnostic(
        "mdl 1.4;
import ::anno::*;
float f(float used, float unused_one, float quiet [[ anno::unused() ]]) {
//                        ^^^^^^^^^^ warning[unused-parameter]
  float never = 1.0;
//      ^^^^^ warning[unused-variable]
  float also = 2.0 [[ anno::unused() ]];
  return used;
}
float prototype(float x);
float prototype(float x) { return x; }
",
    );
}

#[test]
fn using_a_size_identifier_uses_its_parameter() {
    check_every_diagnostic(
        "mdl 1.4;
export int size(color[<L>] a) { return L; }
",
    );
}

#[test]
fn names_resolve_across_user_modules() {
    check_every_diagnostic(
        "//- /lib.mdl
mdl 1.4;
export struct pair { float a; float b; };
export enum mode { fast, slow };
export pair make(mode m = fast) { return pair(1.0, 2.0); }
//                    ^ warning[unused-parameter]
//- /app.mdl
mdl 1.4;
import ::lib::*;
using ::lib import mode;
export float f(mode m = slow) { return lib::make(m).a; }
export lib::pair g() { return lib::make(lib::fast); }
",
    );
}

#[test]
fn misspellings_get_a_suggestion() {
    let fixture = Fixture::parse(
        "mdl 1.4;
import ::df::*;
material f(color tint) = material(surface: material_surface(scattering: df::simple_glossy_bsdf(roughnes_u: 0.1, tint: tnit)));
",
    );
    let (host, ids) = fixture.host();
    let messages: Vec<String> = host
        .diagnostics(ids[0].unwrap())
        .iter()
        .map(|d| d.message.clone())
        .collect();
    assert!(
        messages.iter().any(|m| m.contains("did you mean `tint`?")),
        "{messages:?}"
    );
    assert!(
        messages
            .iter()
            .any(|m| m.contains("did you mean `roughness_u`?")),
        "{messages:?}"
    );
}

#[test]
fn module_names_live_in_their_own_namespace_section_15_1() {
    // "Package and module names live in a separate namespace. In case of
    // ambiguities other declarations are preferred over a module."
    check_every_diagnostic(
        "//- /shapes/m.mdl
mdl 1.4;
export float size() { return 1.0; }
//- /user.mdl
mdl 1.4;
import ::math::*;
import shapes::m::*;
export float math(float x) { return x; }
export struct m { float size; };
export float shapes(float m) { return m; }
export float g() {
  m v = m(2.0);
  float math = 0.5;
  return math::sin(math) + math + v.size + shapes::m::size() + shapes(1.0);
}
",
    );
}

#[test]
fn a_parameter_declared_twice_is_one_error_section_12() {
    check_every_diagnostic(
        "mdl 1.4;
float f(float a, float a) { return a; }
//                     ^ error[redeclaration]
",
    );
}

#[test]
fn enum_values_imported_with_their_types_clash_like_other_names_section_15_1() {
    // `using ::a import e1;` brings `e1`'s values unqualified, so two
    // enums with a value `red` imported unqualified from two modules
    // clash.
    check_fixture(
        "//- /a.mdl
mdl 1.4;
export enum e1 { red, green };
//- /b.mdl
mdl 1.4;
export enum e2 { red, blue };
//- /m.mdl
mdl 1.4;
using ::a import e1;
using ::b import e2;
//               ^^ error[conflicting-unqualified-import]
int f() { return green + blue; }
",
    );
}

/// Section 15.1: the names listed by `using ::m import name;` and
/// `import ::m::name;` name the declaration they bring in, so references
/// and rename include them, and work from them.
#[test]
fn references_and_rename_include_imported_names_section_15_1() {
    let mut host = AnalysisHost::new();
    let library = "mdl 1.4;\nexport color tint(color c) { return c; }\n";
    let user = "mdl 1.4;\nusing ::lib import tint;\nimport ::lib::tint;\nexport color f(color c) { return tint(c) + lib::tint(c); }\n";
    let library_id = host.add_file(library.to_string());
    let user_id = host.add_file(user.to_string());
    let listing = BTreeMap::from([
        ("/lib.mdl".to_string(), library_id),
        ("/user.mdl".to_string(), user_id),
    ]);
    host.set_search_roots(vec![("/root".to_string(), listing)]);
    let in_user: Vec<usize> = user.match_indices("tint").map(|(at, _)| at).collect();
    // (in the library, offset) pairs, sorted.
    let mut sorted: Vec<_> = std::iter::once((true, library.find("tint").unwrap()))
        .chain(in_user.iter().map(|&at| (false, at)))
        .collect();
    sorted.sort();
    let starts = |found: Vec<(mdl_analysis::FileId, std::ops::Range<usize>)>| {
        let mut starts: Vec<_> = found
            .into_iter()
            .map(|(file, range)| (file == library_id, range.start))
            .collect();
        starts.sort();
        starts
    };
    // From the call, and from the name in the using declaration.
    assert_eq!(starts(host.references(user_id, in_user[2])), sorted);
    assert_eq!(starts(host.references(user_id, in_user[0] + 1)), sorted);
    let edits = host.rename(user_id, in_user[0], "shade").unwrap();
    assert_eq!(starts(edits), sorted);
}
