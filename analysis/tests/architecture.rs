//! The architecture invariants of docs/architecture.md that a test can
//! check by reading the sources.

use std::path::{Path, PathBuf};

fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "rs") {
                found.push(path);
            }
        }
    }
    found
}

/// The files under `dir` (of `analysis/src`) that name the module `other`.
fn naming(dir: &str, other: &str) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = sources(&root.join(dir));
    assert!(!files.is_empty(), "no sources under {dir}");
    let paths = [format!("crate::{other}::"), format!("crate::{other}::{{")];
    files
        .into_iter()
        .filter(|file| {
            let text = std::fs::read_to_string(file).unwrap();
            paths.iter().any(|path| text.contains(path.as_str()))
        })
        .map(|file| file.display().to_string())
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
