//! Finding the shared corpus of real MDL beside the repository.

use std::path::{Path, PathBuf};

/// `$MDL_CORPUS`, or `../shared/corpus` beside the repository; `None` when
/// neither exists (the project's tests must pass without it).
pub fn corpus_root() -> Option<PathBuf> {
    let root = std::env::var_os("MDL_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus"));
    root.is_dir().then_some(root)
}

/// Every `.mdl` file under `root` with its text, sorted by path.
pub fn mdl_files(root: &Path) -> Vec<(PathBuf, String)> {
    let mut found = Vec::new();
    let mut pending = vec![root.to_path_buf()];
    while let Some(dir) = pending.pop() {
        let entries = std::fs::read_dir(&dir)
            .unwrap_or_else(|error| panic!("cannot list {}: {error}", dir.display()));
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "mdl") {
                let text = std::fs::read_to_string(&path)
                    .unwrap_or_else(|error| panic!("cannot read {}: {error}", path.display()));
                found.push((path, text));
            }
        }
    }
    found.sort();
    found
}
