//! Name resolution through the host: scopes, imports and the standard
//! modules. Each test names the spec section of its rule.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;

fn check_files(files: &[(&str, &str)], target: &str) -> Vec<(&'static str, String)> {
    let mut host = AnalysisHost::new();
    let mut listing = BTreeMap::new();
    let mut wanted = None;
    for (path, text) in files {
        let id = host.add_file(text.to_string());
        listing.insert(path.to_string(), id);
        if *path == target {
            wanted = Some(id);
        }
    }
    host.set_search_roots(vec![("/root".to_string(), listing)]);
    let file = wanted.expect("the target is among the files");
    let text = host.file_text(file).to_string();
    host.diagnostics(file)
        .iter()
        .map(|d| (d.code, text[d.range.clone()].to_string()))
        .collect()
}

fn check(text: &str) -> Vec<(&'static str, String)> {
    check_files(&[("/m.mdl", text)], "/m.mdl")
}

fn errors(text: &str) -> Vec<(&'static str, String)> {
    check(text)
        .into_iter()
        .filter(|(code, _)| !code.starts_with("unused"))
        .collect()
}

#[test]
fn names_resolve_through_the_standard_modules_section_16() {
    let text = "mdl 1.4;\nimport ::math::*;\nimport ::state::normal;\nimport ::anno::*;\nimport ::df::*;\n\
        export float f(float x = 0.5 [[ anno::hard_range(0.0, 1.0) ]]) { return math::sin(x) + state::normal().x + math::PI; }\n\
        export material m() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf()));\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn std_re_exports_every_standard_module_section_16() {
    let text = "mdl 1.4;\nimport std::*;\nexport float stdlib_example() { return std::sin(std::HALF_PI); }\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn misspelled_names_are_errors() {
    assert_eq!(
        errors("mdl 1.4;\nimport ::math::*;\nfloat f(float x) { return math::sinn(x) + y; }\n"),
        vec![
            ("unknown-name", "math::sinn".to_string()),
            ("unknown-name", "y".to_string())
        ]
    );
}

#[test]
fn a_module_must_be_imported_to_qualify_a_name_section_15_1() {
    assert_eq!(
        errors("mdl 1.4;\nfloat f(float x) { return math::sin(x); }\n"),
        vec![("module-not-imported", "math::sin".to_string())]
    );
    assert_eq!(
        errors(
            "mdl 1.4;\nimport ::math::cos;\nfloat f(float x) { return math::sin(x) + math::cos(x); }\n"
        ),
        vec![("not-imported", "math::sin".to_string())]
    );
}

#[test]
fn unqualified_use_needs_a_using_import_section_15_1() {
    assert_eq!(
        errors("mdl 1.4;\nimport ::math::*;\nfloat f(float x) { return sin(x); }\n"),
        vec![("unknown-name", "sin".to_string())]
    );
    assert_eq!(
        errors("mdl 1.4;\nusing ::math import sin;\nfloat f(float x) { return sin(x); }\n"),
        vec![]
    );
    assert_eq!(
        errors("mdl 1.4;\nusing ::math import *;\nfloat f(float x) { return sin(x) * PI; }\n"),
        vec![]
    );
}

#[test]
fn importing_an_enum_type_imports_its_values() {
    // The MDL SDK's examples import `tex::gamma_mode` and use
    // `tex::gamma_linear`; `using base import mono_mode` brings
    // `mono_average` in unqualified.
    let text = "mdl 1.4;\nimport ::tex::gamma_mode;\nusing ::df import scatter_mode;\n\
        export tex::gamma_mode g() { return tex::gamma_linear; }\nexport scatter_mode s() { return scatter_reflect; }\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn module_level_declarations_are_visible_after_their_declaration() {
    assert_eq!(
        errors("mdl 1.4;\nfloat f() { return g(); }\nfloat g() { return 1.0; }\n"),
        vec![("used-before-declaration", "g".to_string())]
    );
    assert_eq!(
        errors("mdl 1.4;\nfloat g();\nfloat f() { return g(); }\nfloat g() { return 1.0; }\n"),
        vec![],
        "a prototype declares it"
    );
    assert_eq!(
        errors(
            "mdl 1.4;\nstruct s { int a; };\nenum e { one = 1, two = one + 1 };\nconst int k = two;\ns f(e v = two) { return s(k); }\n"
        ),
        vec![]
    );
}

#[test]
fn locals_follow_block_scopes_section_11() {
    let text = "mdl 1.4;\nfloat f(int n) {\n  float sum = 0.0;\n  for (int i = 0; i < n; ++i) { float x = i; sum += x; }\n  \
        switch (n) { case 0: { float y = 1.0; sum += y; } break; case 1: float z = 2.0; sum += z; break; }\n  \
        return sum + i + x;\n}\n";
    assert_eq!(
        errors(text),
        vec![
            ("unknown-name", "i".to_string()),
            ("unknown-name", "x".to_string())
        ]
    );
}

#[test]
fn each_switch_case_is_its_own_scope() {
    let text = "mdl 1.4;\nint f(int n) {\n  switch (n) { case 0: int a = 1; return a; case 1: return a; }\n  return 0;\n}\n";
    assert_eq!(errors(text), vec![("unknown-name", "a".to_string())]);
}

#[test]
fn a_local_is_visible_after_its_declarator() {
    assert_eq!(
        errors("mdl 1.4;\nfloat f() { float a = 1.0, b = a; return b; }\n"),
        vec![]
    );
    assert_eq!(
        errors("mdl 1.4;\nfloat f() { float b = a; float a = 1.0; return b + a; }\n"),
        vec![("unknown-name", "a".to_string())]
    );
}

#[test]
fn parameters_share_the_body_scope_section_12() {
    // "It is thus not possible to shadow function parameters immediately
    // in the function body."
    assert_eq!(
        errors("mdl 1.4;\nfloat f(float x) { float x = 2.0; return x; }\n"),
        vec![("redeclaration", "x".to_string())]
    );
    assert_eq!(
        errors("mdl 1.4;\nfloat f(float x) { { float x = 2.0; return x; } }\n"),
        // Legal in a nested block; only the shadowing lint.
        vec![("shadowed-parameter", "x".to_string())]
    );
    assert_eq!(
        errors("mdl 1.4;\nfloat f() { float a; int a; return 1.0; }\n"),
        vec![("redeclaration", "a".to_string())]
    );
}

#[test]
fn let_expressions_scope_their_variables_sections_12_7_and_13_8() {
    let text = "mdl 1.4;\nimport ::df::*;\nmaterial m(color tint = color(1.0)) = let {\n  bsdf b = df::diffuse_reflection_bsdf(tint: tint);\n  \
        material_surface s = material_surface(scattering: b);\n} in material(surface: s);\nfloat g() { return b; }\n";
    assert_eq!(errors(text), vec![("unknown-name", "b".to_string())]);
}

#[test]
fn size_identifiers_bind_in_parameters_return_type_and_body_section_12_5() {
    let text = "mdl 1.4;\nint local_variable_example(int[<n>] a) {\n  int[n] b = a;\n  float[n] c;\n  return b[0] + n + int(c[0]);\n}\n\
        float[N] copy(float[<N>] values) { return values; }\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn parameter_defaults_see_earlier_parameters() {
    assert_eq!(
        errors("mdl 1.4;\nint add(int a, int b = a + 1) { return a + b; }\n"),
        vec![]
    );
}

#[test]
fn unknown_annotations_are_warnings_section_14() {
    let found = check(
        "mdl 1.4;\nimport ::anno::*;\nfloat f() [[ anno::no_such_thing(), my_marker() ]] { return 1.0; }\n",
    );
    assert_eq!(
        found,
        vec![
            ("unknown-annotation", "anno::no_such_thing".to_string()),
            ("unknown-annotation", "my_marker".to_string())
        ]
    );
    assert_eq!(
        check("mdl 1.4;\nannotation my_marker();\nfloat f() [[ my_marker() ]] { return 1.0; }\n"),
        vec![]
    );
}

#[test]
fn unused_variables_and_parameters_are_warnings() {
    let found = check(
        "mdl 1.4;\nimport ::anno::*;\nfloat f(float used, float unused_one, float quiet [[ anno::unused() ]]) {\n  \
        float never = 1.0;\n  float also = 2.0 [[ anno::unused() ]];\n  return used;\n}\nfloat prototype(float x);\nfloat prototype(float x) { return x; }\n",
    );
    assert_eq!(
        found,
        vec![
            ("unused-parameter", "unused_one".to_string()),
            ("unused-variable", "never".to_string())
        ]
    );
}

#[test]
fn using_a_size_identifier_uses_its_parameter() {
    assert_eq!(
        check("mdl 1.4;\nexport int size(color[<L>] a) { return L; }\n"),
        vec![]
    );
}

#[test]
fn names_resolve_across_user_modules() {
    let files = [
        (
            "/lib.mdl",
            "mdl 1.4;\nexport struct pair { float a; float b; };\nexport enum mode { fast, slow };\nexport pair make(mode m = fast) { return pair(1.0, 2.0); }\n",
        ),
        (
            "/app.mdl",
            "mdl 1.4;\nimport ::lib::*;\nusing ::lib import mode;\nexport float f(mode m = slow) { return lib::make(m).a; }\nexport lib::pair g() { return lib::make(lib::fast); }\n",
        ),
    ];
    assert_eq!(check_files(&files, "/app.mdl"), vec![]);
}

#[test]
fn misspellings_get_a_suggestion() {
    let mut host = AnalysisHost::new();
    let text = "mdl 1.4;\nimport ::df::*;\nmaterial f(color tint) = material(surface: material_surface(scattering: df::simple_glossy_bsdf(roughnes_u: 0.1, tint: tnit)));\n";
    let id = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), id)]),
    )]);
    let messages: Vec<String> = host
        .diagnostics(id)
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
    let files = [
        (
            "/shapes/m.mdl",
            "mdl 1.4;\nexport float size() { return 1.0; }\n",
        ),
        (
            "/user.mdl",
            "mdl 1.4;\nimport ::math::*;\nimport shapes::m::*;\n\
             export float math(float x) { return x; }\n\
             export struct m { float size; };\n\
             export float shapes(float m) { return m; }\n\
             export float g() {\n  m v = m(2.0);\n  float math = 0.5;\n  return math::sin(math) + math + v.size + shapes::m::size() + shapes(1.0);\n}\n",
        ),
    ];
    assert_eq!(check_files(&files, "/user.mdl"), vec![]);
}

#[test]
fn a_parameter_declared_twice_is_one_error_section_12() {
    assert_eq!(
        check("mdl 1.4;\nfloat f(float a, float a) { return a; }\n"),
        vec![("redeclaration", "a".to_string())]
    );
}

#[test]
fn enum_values_imported_with_their_types_clash_like_other_names_section_15_1() {
    // `using ::a import e1;` brings `e1`'s values unqualified, so two
    // enums with a value `red` imported unqualified from two modules
    // clash.
    let mut host = AnalysisHost::new();
    let a = host.add_file("mdl 1.4;\nexport enum e1 { red, green };\n".to_string());
    let b = host.add_file("mdl 1.4;\nexport enum e2 { red, blue };\n".to_string());
    let m = host.add_file(
        "mdl 1.4;\nusing ::a import e1;\nusing ::b import e2;\nint f() { return green + blue; }\n"
            .to_string(),
    );
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([
            ("/a.mdl".to_string(), a),
            ("/b.mdl".to_string(), b),
            ("/m.mdl".to_string(), m),
        ]),
    )]);
    let codes: Vec<&str> = host.diagnostics(m).iter().map(|d| d.code).collect();
    assert_eq!(codes, ["conflicting-unqualified-import"]);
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
