//! `unused-import` (MDL 1.4 section 15.1): imports, and names of import
//! lists, that bring nothing the module uses; with the text a quick fix
//! deletes. Re-exports (section 15.2) are never unused.

use std::collections::BTreeMap;

use mdl_analysis::{AnalysisHost, Severity};

const A: &str = "mdl 1.4;\n\
    export float f(float x = 1.0) { return x; }\n\
    export float g() { return 2.0; }\n\
    export enum mode { m_one, m_two };\n\
    export struct s { float v = 0.0; };\n\
    export const float K = 1.0;\n\
    export annotation note();\n";

/// The host with `/a.mdl` and `/m.mdl` (the text), and `/m.mdl`.
fn host_with(text: &str) -> (AnalysisHost, mdl_analysis::FileId) {
    let mut host = AnalysisHost::new();
    let a = host.add_file(A.to_string());
    let m = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/a.mdl".to_string(), a), ("/m.mdl".to_string(), m)]),
    )]);
    (host, m)
}

/// The unused imports of the module: (the text the hint covers, the text
/// the fix deletes).
fn unused(text: &str) -> Vec<(String, String)> {
    let (host, file) = host_with(text);
    let hints: Vec<_> = host
        .diagnostics(file)
        .iter()
        .filter(|d| d.code == "unused-import")
        .collect();
    let removals = host.unused_import_removals(file);
    assert_eq!(hints.len(), removals.len());
    for (hint, (range, _)) in hints.iter().zip(&removals) {
        assert_eq!(hint.severity, Severity::Hint);
        assert!(hint.is_unnecessary());
        assert_eq!(&hint.range, range);
    }
    removals
        .into_iter()
        .map(|(range, removal)| (text[range].to_string(), text[removal].to_string()))
        .collect()
}

/// The errors and warnings of the module after the fixes are applied.
fn problems_after_removing(text: &str) -> Vec<&'static str> {
    let (host, file) = host_with(text);
    let mut fixed = text.to_string();
    let mut removals = host.unused_import_removals(file);
    removals.sort_by_key(|(_, removal)| std::cmp::Reverse(removal.start));
    for (_, removal) in removals {
        fixed.replace_range(removal, "");
    }
    let (host, file) = host_with(&fixed);
    host.diagnostics(file)
        .iter()
        .filter(|d| d.severity != Severity::Hint)
        .map(|d| d.code)
        .collect()
}

fn pairs(list: &[(&str, &str)]) -> Vec<(String, String)> {
    list.iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

#[test]
fn an_import_whose_names_nothing_uses_is_removed_with_its_line() {
    let text = "mdl 1.4;\nimport ::a::*;\nimport ::a::g;\nfloat h() { return a::f(); }\n";
    assert_eq!(
        unused(text),
        pairs(&[("import ::a::g;", "import ::a::g;\n")])
    );
    // `import ::a::*;` is used by `a::f`; removing the other leaves no error.
    assert_eq!(problems_after_removing(text), Vec::<&str>::new());
}

#[test]
fn a_wildcard_is_unused_when_no_name_resolves_through_it() {
    let text = "mdl 1.4;\nimport ::a::*;\nimport ::df::*;\nfloat h() { return 1.0; }\n";
    assert_eq!(
        unused(text),
        pairs(&[
            ("import ::a::*;", "import ::a::*;\n"),
            ("import ::df::*;", "import ::df::*;\n"),
        ])
    );
}

#[test]
fn one_unused_name_of_a_list_is_removed_with_its_comma() {
    // Section 15.1: `using m import a, b;` and `import m::a, m::b;`.
    let text = "mdl 1.4;\nusing ::a import f, K, g;\nimport ::a::s, ::a::mode;\n\
        float h(a::mode m) { return f() + g(); }\n";
    assert_eq!(unused(text), pairs(&[("K", "K, "), ("::a::s", "::a::s, ")]));
    let text = "mdl 1.4;\nusing ::a import f, g, K;\nfloat h() { return f() + g(); }\n";
    assert_eq!(unused(text), pairs(&[("K", ", K")]));
    assert_eq!(problems_after_removing(text), Vec::<&str>::new());
    // The table of 15.1: `using m import a` makes `m::a` accessible too.
    let text = "mdl 1.4;\nusing ::a import f, g;\nfloat h() { return a::f() + g(); }\n";
    assert_eq!(unused(text), Vec::new());
    assert_eq!(problems_after_removing(text), Vec::<&str>::new());
}

#[test]
fn a_list_of_unused_names_is_one_hint_for_the_declaration() {
    let text = "mdl 1.4;\nfloat x() { return 1.0; } using ::a import f, g;\n";
    // Not alone on its line: the declaration goes, the line stays.
    assert_eq!(
        unused("mdl 1.4;\nusing ::a import f, g;  float x() { return 1.0; }\n"),
        pairs(&[("using ::a import f, g;", "using ::a import f, g;  ")])
    );
    // (An import after a declaration is an error of its own, 15.1.)
    assert_eq!(unused(text).len(), 1);
}

#[test]
fn names_used_anywhere_in_the_module_use_their_import() {
    // Parameter types and defaults, annotations, return types, struct
    // fields, enum values (importing an enum imports its values), constants
    // in enum values, let bodies, material bodies.
    let uses = [
        "float h(a::s p = a::s()) { return p.v; }",
        "float h(float x = a::f()) { return x; }",
        "float h() [[ a::note() ]] { return 1.0; }",
        "a::s h() { return a::s(); }",
        "struct t { a::mode m = a::m_one; };",
        "enum e { e_one = int(a::K) };",
        "float h() { return let { float y = 1.0; } in y * a::K; }",
        "material h() = let { float y = a::g(); } in material();",
        // Section 15.6: annotations on the module.
        "module [[ a::note() ]];",
        "typedef a::s t;",
        "float h() { a::mode m = a::m_one; switch (m) { case a::m_two: return 1.0; } return 0.0; }",
    ];
    for body in uses {
        let text = format!("mdl 1.4;\nimport ::a::*;\n{body}\n");
        assert_eq!(unused(&text), Vec::new(), "{body}");
    }
    let text = "mdl 1.4;\nusing ::a import mode;\nint h() { return int(m_two); }\n";
    assert_eq!(unused(text), Vec::new());
}

#[test]
fn a_name_meant_as_a_local_or_own_declaration_does_not_use_the_import() {
    let text = "mdl 1.4;\nusing ::a import g, K;\n\
        float h(float g) { return g; }\nconst float K = 2.0;\nfloat k() { return K; }\n";
    let found = unused(text);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].0, "using ::a import g, K;");
}

#[test]
fn re_exports_and_unresolved_imports_are_never_unused() {
    // Section 15.2: `export using` re-exports.
    let text = "mdl 1.4;\nexport using ::a import f;\nimport ::nope::*;\n";
    assert_eq!(unused(text), Vec::new());
    let (host, file) = host_with(text);
    assert!(
        host.diagnostics(file)
            .iter()
            .any(|d| d.code == "module-not-found")
    );
}

#[test]
fn names_in_enable_if_conditions_use_their_import() {
    // Section 18: the condition is an expression in a string.
    let text = "mdl 1.4;\nimport ::anno::*;\nimport ::a::*;\n\
        float h(float x = 1.0 [[ anno::enable_if(\"x > a::K\") ]]) { return x; }\n";
    assert_eq!(unused(text), Vec::new());
}

#[test]
fn a_misspelt_name_keeps_the_wildcard_it_meant() {
    let text = "mdl 1.4;\nimport ::a::*;\nfloat h() { return a::ff(); }\n";
    assert_eq!(unused(text), Vec::new());
}

#[test]
fn modules_with_syntax_errors_get_no_hint() {
    let text = "mdl 1.4;\nimport ::a::*;\nfloat h() { return a::f( }\n";
    assert_eq!(unused(text), Vec::new());
}

#[test]
fn standard_module_imports_are_checked_too() {
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::state::normal;\n\
        material h() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf()));\n";
    assert_eq!(
        unused(text),
        pairs(&[("import ::state::normal;", "import ::state::normal;\n")])
    );
}

#[test]
fn removals_keep_the_lines_around_and_handle_crlf_and_wrapped_lists() {
    let text = "mdl 1.4;\r\nimport ::a::g;\r\nusing ::a import f,\r\n    K;\r\nfloat h() { return f(); }\r\n";
    assert_eq!(
        unused(text),
        pairs(&[
            ("import ::a::g;", "import ::a::g;\r\n"),
            ("K", ",\r\n    K"),
        ])
    );
    assert_eq!(problems_after_removing(text), Vec::<&str>::new());
}
