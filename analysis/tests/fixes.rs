//! Quick fixes (`AnalysisHost::fixes`, `fix_all`): each diagnostic code's
//! fix stands next to the check that reports it (docs/architecture.md).
//! Modules: a missing version (section 4.1), a module used but not
//! imported and a name that another module exports (15.1), unused
//! imports.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::diagnostic::Fix;

/// The host with `/m.mdl` and `/lib.mdl`, and the main file.
fn host(main: &str) -> (AnalysisHost, mdl_analysis::FileId) {
    let mut host = AnalysisHost::new();
    let file = host.add_file(main.to_string());
    let lib = host.add_file("mdl 1.4;\nexport color shade(color c) = c;\n".to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file), ("/lib.mdl".to_string(), lib)]),
    )]);
    (host, file)
}

fn applied(text: &str, fix: &Fix) -> String {
    let mut result = text.to_string();
    let mut edits = fix.edits.clone();
    edits.sort_by_key(|(range, _)| std::cmp::Reverse(range.start));
    for (range, replacement) in edits {
        result.replace_range(range, &replacement);
    }
    result
}

/// The fixes of the first diagnostic of `code`, applied.
fn fixed(text: &str, code: &str) -> Vec<(String, String)> {
    let (host, file) = host(text);
    let diagnostic = host
        .diagnostics(file)
        .iter()
        .find(|diagnostic| diagnostic.code == code)
        .unwrap_or_else(|| panic!("no `{code}` in {:?}", host.diagnostics(file)));
    host.fixes(file, code, diagnostic.range.clone())
        .iter()
        .map(|fix| (fix.title.clone(), applied(text, fix)))
        .collect()
}

#[test]
fn a_missing_version_is_inserted_section_4_1() {
    let text = "export float f() = 1.0;\n";
    assert_eq!(
        fixed(text, "missing-version"),
        vec![("Insert `mdl 1.4;`".to_string(), format!("mdl 1.4;\n{text}"))]
    );
}

#[test]
fn a_module_used_unimported_is_imported_after_the_imports_section_15_1() {
    let text = "mdl 1.4;\nimport ::df::*;\nexport color f() = lib::shade(color(1.0));\n";
    assert_eq!(
        fixed(text, "module-not-imported"),
        vec![(
            "Add `import ::lib::*;`".to_string(),
            "mdl 1.4;\nimport ::df::*;\nimport ::lib::*;\nexport color f() = lib::shade(color(1.0));\n"
                .to_string()
        )]
    );
}

#[test]
fn an_unknown_name_that_a_module_exports_is_imported_two_ways_section_15_1() {
    let text = "mdl 1.4;\nexport color f() = shade(color(1.0));\n";
    let fixes = fixed(text, "unknown-name");
    let titles: Vec<&str> = fixes.iter().map(|(title, _)| title.as_str()).collect();
    assert_eq!(
        titles,
        [
            "Add `using ::lib import shade;`",
            "Add `import ::lib::shade;` (then write `lib::shade`)"
        ]
    );
    assert_eq!(
        fixes[0].1,
        "mdl 1.4;\nusing ::lib import shade;\nexport color f() = shade(color(1.0));\n"
    );
}

#[test]
fn unused_imports_are_removed_one_by_one_or_all_at_once() {
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::lib::*;\nexport float f() = 1.0;\n";
    let one = fixed(text, "unused-import");
    assert_eq!(one.len(), 1, "{one:?}");
    assert!(one[0].0.starts_with("Remove the unused import"), "{one:?}");
    let (host, file) = host(text);
    let all = host
        .fix_all(file, "unused-import")
        .expect("two unused imports");
    assert_eq!(all.title, "Remove all 2 unused imports");
    assert_eq!(applied(text, &all), "mdl 1.4;\nexport float f() = 1.0;\n");
    // Codes without a fix, or without one for all, have none.
    assert!(host.fix_all(file, "unknown-name").is_none());
    assert!(host.fixes(file, "syntax-error", 0..1).is_empty());
}
