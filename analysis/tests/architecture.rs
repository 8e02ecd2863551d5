//! The architecture invariants of docs/architecture.md that a test can
//! check by reading the sources.

mod common;

/// The files under `dir` (of `analysis/src`) that name the module `other`.
fn naming(dir: &str, other: &str) -> Vec<String> {
    let paths = [format!("crate::{other}::"), format!("crate::{other}::{{")];
    common::crate_sources(&format!("src/{dir}"))
        .into_iter()
        .filter(|(_, text)| paths.iter().any(|path| text.contains(path.as_str())))
        .map(|(file, _)| file.display().to_string())
        .collect()
}

/// Architecture invariant: `check` and `ide` do not import each other.
/// What both need (the names in scope, whether two signatures overload)
/// lives below them, in `hir`.
#[test]
fn checks_and_ide_features_do_not_import_each_other() {
    assert_eq!(naming("check", "ide"), Vec::<String>::new());
    assert_eq!(naming("ide", "check"), Vec::<String>::new());
    // Both rest on hir, which knows neither.
    assert_eq!(naming("hir", "ide"), Vec::<String>::new());
    assert_eq!(naming("hir", "check"), Vec::<String>::new());
}
