//! Module-level checks through the host, on in-memory workspaces.
//! Each test names the spec section whose rule it checks.

use std::collections::BTreeMap;

use mdl_analysis::{AnalysisHost, Diagnostic, FileId};

/// A workspace of search roots, each a list of (canonical path, text).
struct Fixture {
    host: AnalysisHost,
    files: BTreeMap<(usize, String), FileId>,
}

impl Fixture {
    fn new(roots: &[&[(&str, &str)]]) -> Self {
        let mut host = AnalysisHost::new();
        let mut files = BTreeMap::new();
        let mut listings = Vec::new();
        for (index, root) in roots.iter().enumerate() {
            let mut listing = BTreeMap::new();
            for (path, text) in root.iter() {
                let id = host.add_file(text.to_string());
                listing.insert(path.to_string(), id);
                files.insert((index, path.to_string()), id);
            }
            listings.push((format!("/root{index}"), listing));
        }
        host.set_search_roots(listings);
        Fixture { host, files }
    }

    fn file(&self, root: usize, path: &str) -> FileId {
        self.files[&(root, path.to_string())]
    }

    /// (code, the text the diagnostic covers) of a file's diagnostics,
    /// leaving out the unused-name warnings that `names.rs` tests.
    fn findings(&self, root: usize, path: &str) -> Vec<(&'static str, String)> {
        let file = self.file(root, path);
        let text = self.host.file_text(file);
        self.host
            .diagnostics(file)
            .iter()
            .filter(|d| !d.code.starts_with("unused-"))
            .map(|d: &Diagnostic| (d.code, text[d.range.clone()].to_string()))
            .collect()
    }
}

fn single(text: &str) -> Vec<(&'static str, String)> {
    Fixture::new(&[&[("/m.mdl", text)]]).findings(0, "/m.mdl")
}

fn codes(findings: &[(&'static str, String)]) -> Vec<&'static str> {
    findings.iter().map(|(code, _)| *code).collect()
}

#[test]
fn a_clean_module_has_no_diagnostics() {
    assert!(single("mdl 1.4;\nimport ::df::*;\nexport float f() { return 1.0; }\n").is_empty());
}

#[test]
fn standard_modules_always_resolve_section_16() {
    let text = "mdl 1.4;\nimport ::anno::*, math::*, ::std::*, limits::*, state::*, tex::*, debug::*, df::*;\nusing df import fresnel_layer;\n";
    assert!(single(text).is_empty());
}

#[test]
fn a_missing_module_is_reported_at_its_path_section_15_1() {
    let found = single("mdl 1.4;\nimport ::nowhere::lib::*;\n");
    assert_eq!(
        found,
        vec![("module-not-found", "::nowhere::lib".to_string())]
    );
    let found = single("mdl 1.4;\nusing ::nowhere import x;\n");
    assert_eq!(found, vec![("module-not-found", "::nowhere".to_string())]);
}

#[test]
fn modules_are_found_on_the_search_paths_section_2_2() {
    let fixture = Fixture::new(&[
        &[(
            "/lib/util.mdl",
            "mdl 1.4;\nexport float one() { return 1.0; }\n",
        )],
        &[
            (
                "/app/main.mdl",
                "mdl 1.4;\nimport ::lib::util::one;\nimport lib::util::*;\nimport .::helper::*;\nimport helper::*;\n",
            ),
            ("/app/helper.mdl", "mdl 1.4;\n"),
        ],
    ]);
    assert_eq!(fixture.findings(1, "/app/main.mdl"), vec![]);
}

#[test]
fn parent_package_imports_section_15_1() {
    let fixture = Fixture::new(&[&[
        (
            "/P1/user.mdl",
            "mdl 1.4;\nimport ..::P2::M::example_material;\nimport ..::..::top::*;\n",
        ),
        (
            "/P2/M.mdl",
            "mdl 1.4;\nexport material example_material() = material();\n",
        ),
    ]]);
    assert_eq!(
        fixture.findings(0, "/P1/user.mdl"),
        vec![("invalid-import-path", "..::..::top".to_string())]
    );
}

#[test]
fn strict_relative_imports_must_not_be_shadowed_check_1() {
    let fixture = Fixture::new(&[
        &[("/a/b/y.mdl", "mdl 1.4;\n")],
        &[
            ("/a/b/y.mdl", "mdl 1.4;\n"),
            ("/a/b/test.mdl", "mdl 1.4;\nimport .::y::*;\n"),
        ],
    ]);
    assert_eq!(
        fixture.findings(1, "/a/b/test.mdl"),
        vec![("module-shadowed", ".::y".to_string())]
    );
}

#[test]
fn weak_relative_imports_must_not_be_shadowed_in_the_module_directory_check_2() {
    let fixture = Fixture::new(&[
        &[("/a/b/y.mdl", "mdl 1.4;\n")],
        &[
            ("/a/b/y.mdl", "mdl 1.4;\n"),
            (
                "/a/b/test.mdl",
                "mdl 1.4;\nimport y::*;\nimport ::a::b::y::*;\n",
            ),
        ],
    ]);
    assert_eq!(
        codes(&fixture.findings(1, "/a/b/test.mdl")),
        vec!["module-shadowed", "module-shadowed"]
    );
}

#[test]
fn an_import_must_name_a_declaration_or_all_section_15_1() {
    let found = single("mdl 1.4;\nimport df;\n");
    assert_eq!(found, vec![("incomplete-import", "import df;".to_string())]);
}

#[test]
fn a_module_must_not_import_itself_section_15_1() {
    let fixture = Fixture::new(&[&[("/m.mdl", "mdl 1.4;\nimport ::m::*;\n")]]);
    assert_eq!(
        fixture.findings(0, "/m.mdl"),
        vec![("self-import", "::m".to_string())]
    );
}

#[test]
fn import_cycles_are_errors_in_every_module_of_the_cycle_section_15_1() {
    let fixture = Fixture::new(&[&[
        ("/a.mdl", "mdl 1.4;\nimport ::b::*;\n"),
        ("/b.mdl", "mdl 1.4;\nimport ::c::*;\n"),
        ("/c.mdl", "mdl 1.4;\nimport ::a::*;\nimport ::d::*;\n"),
        ("/d.mdl", "mdl 1.4;\n"),
    ]]);
    for (path, import) in [("/a.mdl", "::b"), ("/b.mdl", "::c"), ("/c.mdl", "::a")] {
        assert_eq!(
            fixture.findings(0, path),
            vec![("import-cycle", import.to_string())],
            "{path}"
        );
    }
    let a = fixture.file(0, "/a.mdl");
    let diagnostic = fixture
        .host
        .diagnostics(a)
        .iter()
        .find(|d| d.code == "import-cycle")
        .unwrap();
    assert!(
        diagnostic.message.contains("`::b` imports `::c`"),
        "{}",
        diagnostic.message
    );
    assert_eq!(diagnostic.related[0].file, fixture.file(0, "/c.mdl"));
    assert!(fixture.findings(0, "/d.mdl").is_empty());
}

#[test]
fn the_version_declaration_comes_first_section_4_1() {
    assert_eq!(codes(&single("import ::df::*;\n")), vec!["missing-version"]);
    assert_eq!(codes(&single("")), vec!["missing-version"]);
    assert_eq!(
        codes(&single("import ::df::*;\nmdl 1.4;\n")),
        vec!["version-not-first"]
    );
    assert_eq!(
        codes(&single("mdl 1.4;\nmdl 1.4;\n")),
        vec!["duplicate-version"]
    );
    assert_eq!(codes(&single("mdl 0.9;\n")), vec!["invalid-version"]);
    assert_eq!(codes(&single("mdl 1.4f;\n")), vec!["invalid-version"]);
    assert!(
        single("/* header */\n// more\nmdl 1.3;\n").is_empty(),
        "older versions are checked as 1.4"
    );
}

#[test]
fn newer_modules_get_one_warning_instead_of_semantic_errors() {
    let found = single(
        "mdl 1.7;\nimport ::nowhere::*;\nfloat g = 1.0;\nfloat f(float lambda) { return cast<float>(lambda); }\n",
    );
    assert_eq!(found, vec![("unsupported-version", "mdl 1.7;".to_string())]);
}

#[test]
fn imports_come_before_the_module_annotation_and_declarations_section_15_1() {
    let found = single(
        "mdl 1.4;\nimport ::anno::*;\nmodule [[ anno::author(\"x\") ]];\nimport ::df::*;\nfloat f() { return 1.0; }\nusing ::math import sin;\n",
    );
    assert_eq!(
        codes(&found),
        vec!["import-after-declaration", "import-after-declaration"]
    );
    let found = single(
        "mdl 1.4;\nimport ::anno::*;\nfloat f() { return 1.0; }\nmodule [[ anno::author(\"x\") ]];\nmodule [[ ]];\n",
    );
    assert_eq!(
        codes(&found),
        vec!["misplaced-module-annotation", "duplicate-module-annotation"]
    );
}

#[test]
fn there_are_no_global_variables_section_4_3() {
    assert_eq!(
        single("mdl 1.4;\nfloat g = 1.0;\nconst float k = 2.0;\n"),
        vec![("global-variable", "float g = 1.0;".to_string())]
    );
}

#[test]
fn only_module_level_declarations_are_exported_section_15_2() {
    let found = single("mdl 1.4;\nexport float f() { export const int k = 1; return k; }\n");
    assert_eq!(found, vec![("local-export", "export".to_string())]);
}

#[test]
fn a_return_statement_needs_a_value_section_11_3() {
    assert_eq!(
        single("mdl 1.4;\nfloat f() { return; }\n"),
        vec![("return-without-value", "return;".to_string())]
    );
}

#[test]
fn syntax_of_later_versions_is_reported_in_1_4_modules() {
    let found = single(
        "mdl 1.4;\nint f(float x) { return cast<int>(x); }\nauto g() { return 1; }\nexport declarative struct s in c { int a; };\nstruct_category c;\nfloat h(float a,) { return a; }\nhair_bsdf k();\nimport ::'ü'::*;\n",
    );
    let newer: Vec<String> = found
        .iter()
        .filter(|(code, _)| *code == "newer-syntax")
        .map(|(_, t)| t.clone())
        .collect();
    assert_eq!(
        newer,
        vec![
            "cast",
            "auto",
            "declarative",
            "c",
            "struct_category",
            ",",
            "hair_bsdf",
            "'ü'"
        ]
    );
}

#[test]
fn literals_follow_section_5_7() {
    let found = single(
        "mdl 1.4;\nconst int a = 089;\nconst int b = 2147483648;\nconst int c = -2147483648;\nconst int d = 0xFFFFFFFF;\nconst string s = \"\\q \\u00e9 \\x41 \\x414\";\n",
    );
    assert_eq!(
        found,
        vec![
            ("invalid-octal-literal", "089".to_string()),
            ("integer-overflow", "2147483648".to_string()),
            ("invalid-escape", "\\q".to_string()),
            ("invalid-escape", "\\x414".to_string()),
        ]
    );
}

#[test]
fn fixing_a_file_updates_its_diagnostics_and_its_importers() {
    let mut fixture = Fixture::new(&[&[
        ("/a.mdl", "mdl 1.4;\nimport ::b::*;\n"),
        ("/b.mdl", "mdl 1.4;\nimport ::a::*;\n"),
    ]]);
    assert_eq!(codes(&fixture.findings(0, "/a.mdl")), vec!["import-cycle"]);
    let b = fixture.file(0, "/b.mdl");
    fixture.host.set_file_text(b, "mdl 1.4;\n".to_string());
    assert!(fixture.findings(0, "/a.mdl").is_empty());
    assert!(fixture.findings(0, "/b.mdl").is_empty());
}

/// Section 15.1's module `m` with `a`, `b`, `c` and module `n` with `d`.
const M: &str = "mdl 1.4;\nexport float a() { return 1.0; }\nexport float b() { return 2.0; }\nexport float c() { return 3.0; }\nfloat hidden() { return 4.0; }\n";
const N: &str = "mdl 1.4;\nexport float d() { return 1.0; }\n";

fn with_m_and_n(main: &str) -> Vec<(&'static str, String)> {
    Fixture::new(&[&[("/m.mdl", M), ("/n.mdl", N), ("/main.mdl", main)]]).findings(0, "/main.mdl")
}

#[test]
fn the_import_forms_of_section_15_1() {
    assert!(with_m_and_n("mdl 1.4;\nimport m::*, n::*;\n").is_empty());
    assert!(with_m_and_n("mdl 1.4;\nimport m::a, m::b, n::d;\n").is_empty());
    assert!(with_m_and_n("mdl 1.4;\nusing m import *;\n").is_empty());
    assert!(with_m_and_n("mdl 1.4;\nusing m import a, b;\n").is_empty());
    assert!(
        with_m_and_n("mdl 1.4;\nimport m::*;\nusing m import a, b;\nimport m::a;\n").is_empty(),
        "importing twice is fine"
    );
}

#[test]
fn imported_names_must_be_exported_section_15_2() {
    assert_eq!(
        with_m_and_n("mdl 1.4;\nimport m::hidden;\n"),
        vec![("not-exported", "hidden".to_string())]
    );
    assert_eq!(
        with_m_and_n("mdl 1.4;\nusing n import d, e;\n"),
        vec![("unknown-import", "e".to_string())]
    );
}

#[test]
fn re_exports_make_names_importable_from_the_exporting_module_section_15_2() {
    let fixture = Fixture::new(&[&[
        ("/m.mdl", M),
        ("/p.mdl", "mdl 1.4;\nexport using m import a, b;\n"),
        (
            "/example.mdl",
            "mdl 1.4;\nusing p import a;\nimport p::b;\nimport p::c;\n",
        ),
    ]]);
    assert_eq!(
        fixture.findings(0, "/example.mdl"),
        vec![("unknown-import", "c".to_string())]
    );
    assert!(fixture.findings(0, "/p.mdl").is_empty());
}

#[test]
fn qualified_imports_cannot_be_exported_section_15_2() {
    assert_eq!(
        codes(&with_m_and_n("mdl 1.4;\nexport import m::a;\n")),
        vec!["export-qualified-import"]
    );
}

#[test]
fn a_name_is_imported_unqualified_from_one_module_only_section_15_2() {
    // The example of section 15.2: `p` re-exports `m::a`, and importing
    // `a` unqualified from both is still an error.
    let fixture = Fixture::new(&[&[
        ("/m.mdl", M),
        ("/p.mdl", "mdl 1.4;\nexport using m import a, b;\n"),
        (
            "/example.mdl",
            "mdl 1.4;\nusing m import a;\nusing p import a;\n",
        ),
    ]]);
    let file = fixture.file(0, "/example.mdl");
    let found = fixture.findings(0, "/example.mdl");
    assert_eq!(
        found,
        vec![("conflicting-unqualified-import", "a".to_string())]
    );
    let conflict = fixture
        .host
        .diagnostics(file)
        .iter()
        .find(|d| d.code == "conflicting-unqualified-import")
        .unwrap();
    assert_eq!(conflict.related[0].file, file);
}

#[test]
fn module_level_names_do_not_clash() {
    let found = single(
        "mdl 1.4;\nstruct s { int a; };\nfloat s() { return 1.0; }\nconst int k = 1;\nconst int k = 2;\nenum e { k2, k3 };\nconst int k3 = 3;\n",
    );
    assert_eq!(
        found,
        vec![
            ("redeclaration", "s".to_string()),
            ("redeclaration", "k".to_string()),
            ("redeclaration", "k3".to_string()),
        ]
    );
    assert!(
        single("mdl 1.4;\nfloat f(int a) { return 1.0; }\nfloat f(float a) { return 2.0; }\nfloat f(float a);\n")
            .is_empty(),
        "overloads"
    );
    assert_eq!(
        codes(&single(
            "mdl 1.4;\nannotation f();\nfloat f() { return 1.0; }\n"
        )),
        vec!["redeclaration"],
        "annotations share the name space with functions (section 14)"
    );
}

#[test]
fn overloads_are_exported_all_or_none_section_15_2() {
    assert_eq!(
        single(
            "mdl 1.4;\nexport float f(int a) { return 1.0; }\nfloat f(float a) { return 2.0; }\n"
        ),
        vec![("mixed-export-overloads", "f".to_string())]
    );
}

#[test]
fn unqualified_imported_functions_may_get_more_overloads_section_15_3() {
    assert!(
        with_m_and_n("mdl 1.4;\nusing m import a;\nfloat a(int x) { return 2.0; }\n").is_empty()
    );
    assert_eq!(
        with_m_and_n("mdl 1.4;\nusing m import a;\nconst float a = 2.0;\n"),
        vec![("redeclaration", "a".to_string())]
    );
    assert!(
        with_m_and_n("mdl 1.4;\nimport m::a;\nconst float a = 2.0;\n").is_empty(),
        "a qualified import does not bring `a` into the module's scope"
    );
}

#[test]
fn re_export_cycles_terminate() {
    let fixture = Fixture::new(&[&[
        (
            "/a.mdl",
            "mdl 1.4;\nexport using b import *;\nexport float fa() { return 1.0; }\n",
        ),
        (
            "/b.mdl",
            "mdl 1.4;\nexport using a import *;\nexport float fb() { return 1.0; }\n",
        ),
    ]]);
    assert_eq!(codes(&fixture.findings(0, "/a.mdl")), vec!["import-cycle"]);
}

#[test]
fn incremental_edits_give_the_diagnostics_of_a_fresh_parse() {
    let text = "mdl 1.4;\nimport ::math::*;\nfloat f(float x) {\n  return math::sin(x) + 1.0;\n}\n";
    let mut fixture = Fixture::new(&[&[("/m.mdl", text)]]);
    let file = fixture.file(0, "/m.mdl");
    // Type a misspelling into the call, then a missing semicolon, then fix both.
    let at = text.find("sin(").unwrap() + 3;
    fixture.host.edit_file(file, at..at, "n");
    assert_eq!(
        fixture.findings(0, "/m.mdl"),
        vec![("unknown-name", "math::sinn".to_string())]
    );
    let semicolon = fixture.host.file_text(file).find("1.0;").unwrap() + 3;
    fixture.host.edit_file(file, semicolon..semicolon + 1, "");
    let edited = fixture.host.file_text(file).to_string();
    let fresh = Fixture::new(&[&[("/m.mdl", edited.as_str())]]);
    assert_eq!(fixture.findings(0, "/m.mdl"), fresh.findings(0, "/m.mdl"));
    assert!(codes(&fresh.findings(0, "/m.mdl")).contains(&"missing-token"));
    fixture.host.edit_file(file, semicolon..semicolon, ";");
    fixture.host.edit_file(file, at..at + 1, "");
    assert_eq!(fixture.host.file_text(file), text);
    assert!(fixture.findings(0, "/m.mdl").is_empty());
}

#[test]
fn package_files_hold_the_package_annotation_section_15_7() {
    let fixture = Fixture::new(&[&[
        (
            "/pkg/package.pkg",
            "mdl 1.3;\nimport anno::*;\npackage [[ anno::display_name(\"Example Package\") ]];\n",
        ),
        (
            "/pkg/bad/package.pkg",
            "mdl 1.4;\nmodule [[ ]];\nfloat f();\n",
        ),
        ("/pkg/m.mdl", "mdl 1.4;\npackage [[ ]];\n"),
    ]]);
    assert!(
        fixture.findings(0, "/pkg/package.pkg").is_empty(),
        "the example of 15.7"
    );
    assert_eq!(
        codes(&fixture.findings(0, "/pkg/bad/package.pkg")),
        vec!["module-annotation-in-package", "declaration-in-package"]
    );
    assert_eq!(
        codes(&fixture.findings(0, "/pkg/m.mdl")),
        vec!["package-annotation-in-module"]
    );
}

#[test]
fn every_path_through_a_function_body_returns_section_12() {
    // "A function return value must be initialized with a return statement."
    let ok = "mdl 1.4;\nenum mode { a, b };\n\
        float branches(bool c) { if (c) return 1.0; else { return 2.0; } }\n\
        float endless() { while (true) { } }\n\
        float endless_for() { for (int i = 0; ; ++i) { if (i > 3) return 1.0; } }\n\
        float exhaustive(mode m) { switch (m) { case a: return 1.0; case b: return 2.0; } }\n\
        float with_default(int i) { switch (i) { case 0: return 1.0; default: return 2.0; } }\n\
        float do_loop() { do { return 1.0; } while (false); }\n\
        material expression_bodied() = material();\n";
    assert_eq!(single(ok), vec![]);
    let cases = [
        "float f(bool c) { if (c) return 1.0; }",
        "float f(int i) { while (i < 3) { return 1.0; } }",
        "float f() { while (true) { break; } }",
        "float f(int i) { switch (i) { case 0: return 1.0; } }",
        "float f(int i) { switch (i) { case 0: return 1.0; default: break; } }",
        "enum e { a, b };\nfloat f(e v) { switch (v) { case a: return 1.0; } }",
        "float f() { float x = 1.0; }",
    ];
    for case in cases {
        // The enum case also gets its `unhandled-enum-value` warning.
        let found = single(&format!("mdl 1.4;\n{case}\n"));
        let found: Vec<&str> = codes(&found)
            .into_iter()
            .filter(|code| *code != "unhandled-enum-value")
            .collect();
        assert_eq!(found, vec!["missing-return"], "{case}");
    }
}

#[test]
fn statements_after_a_jump_are_unreachable_section_11() {
    assert_eq!(
        single(
            "mdl 1.4;\nfloat f(int i) {\n  while (i > 0) { break; i = 0; }\n  return 1.0;\n  i = 2;\n}\n"
        ),
        vec![
            ("unreachable-code", "i = 0;".to_string()),
            ("unreachable-code", "i = 2;".to_string())
        ]
    );
    assert_eq!(
        single(
            "mdl 1.4;\nfloat f(int i) {\n  switch (i) { case 0: return 1.0; case 1: i = 3; break; }\n  return 2.0;\n}\n"
        ),
        vec![]
    );
}

#[test]
fn constants_are_neither_uniform_nor_varying_section_6_6() {
    assert_eq!(
        single("mdl 1.4;\nconst uniform float k = 1.0;\nconst float j = 2.0;\n"),
        vec![("frequency-on-constant", "uniform".to_string())]
    );
}

#[test]
fn struct_fields_have_no_size_deferred_arrays_section_8() {
    assert_eq!(
        single("mdl 1.4;\nstruct s { float[<n>] a; float[3] b; };\n"),
        vec![("deferred-array-field", "<n>".to_string())]
    );
}

#[test]
fn exported_signatures_name_only_exported_declarations_section_15_2() {
    let text = "mdl 1.4;\n\
        struct hidden { float a; };\nexport struct shown { float a; };\n\
        enum hidden_mode { off, on };\nconst float hidden_default = 1.0;\nfloat helper() { return 2.0; }\n\
        export float f(hidden h, shown s = shown(hidden_default)) { return s.a; }\n\
        export hidden g() { return hidden(); }\n\
        export float k(float x = helper()) { return x; }\n\
        export float m(int i = on) { return 1.0; }\n\
        float internal(hidden h = hidden(helper())) { return h.a; }\n";
    assert_eq!(
        single(text),
        vec![
            ("unexported-in-exported-signature", "hidden".to_string()),
            (
                "unexported-in-exported-signature",
                "hidden_default".to_string()
            ),
            ("unexported-in-exported-signature", "hidden".to_string()),
            ("unexported-in-exported-signature", "helper".to_string()),
            ("unexported-in-exported-signature", "on".to_string()),
        ]
    );
    // Declarations of other modules are exported by them, which is enough.
    let files: &[(&str, &str)] = &[
        ("/a.mdl", "mdl 1.4;\nexport struct pair { float x; };\n"),
        (
            "/b.mdl",
            "mdl 1.4;\nimport a::pair;\nexport float f(a::pair p = a::pair()) { return p.x; }\n",
        ),
    ];
    assert_eq!(Fixture::new(&[files]).findings(0, "/b.mdl"), vec![]);
}

#[test]
fn struct_fields_without_defaults_come_first_section_8() {
    assert_eq!(
        single(
            "mdl 1.4;\nstruct s { float a; float b = 1.0; float c; int d = 2; };\nstruct t { float a; float b = 1.0; };\n"
        ),
        vec![("field-default-order", "c".to_string())]
    );
}

#[test]
fn an_enumerator_cannot_share_the_enum_name_section_9() {
    assert_eq!(
        single("mdl 1.4;\nenum e { a, e };\n"),
        vec![("redeclaration", "e".to_string())]
    );
}

#[test]
fn a_struct_cannot_contain_itself_section_8() {
    assert_eq!(
        single("mdl 1.4;\nstruct s { float a; s next; };\nstruct t { s inner; float[2] b; };\n"),
        vec![("recursive-struct", "s".to_string())]
    );
}

#[test]
fn struct_field_names_are_distinct_section_8() {
    assert_eq!(
        single("mdl 1.4;\nstruct s { float x; int x; float y; };\n"),
        vec![("duplicate-field", "x".to_string())]
    );
}

#[test]
fn statements_without_effect_are_warned_about() {
    assert_eq!(
        single(
            "mdl 1.4;\nimport ::debug::*;\nfloat f(float x) {\n  x == 1.0;\n  x + 1.0, x;\n  x = 2.0, x;\n  x++;\n  debug::breakpoint();\n  for (; x < 3.0; x += 1.0) ;\n  return x;\n}\n"
        ),
        vec![
            ("no-effect", "x == 1.0".to_string()),
            ("no-effect", "x + 1.0, x".to_string()),
            // The loop's work is in its update; its `;` body is a lint.
            ("empty-body", ";".to_string())
        ]
    );
}
