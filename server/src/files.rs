//! Finding MDL files on disk: the host's side of the analysis' inputs.

use std::path::{Path, PathBuf};

/// The `.mdl` and `package.pkg` files below `dir`, recursively, sorted by
/// path so that every run sees them in the same order.
pub fn mdl_files_under(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    collect(dir, &mut found)?;
    found.sort();
    Ok(found)
}

fn collect(dir: &Path, found: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|entry| entry.map(|entry| entry.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for entry in entries {
        if entry.is_dir() {
            collect(&entry, found)?;
        } else if entry.extension().is_some_and(|ext| ext == "mdl")
            || entry.file_name().is_some_and(|name| name == "package.pkg")
        {
            found.push(entry);
        }
    }
    Ok(())
}

/// A file as named, or a directory's `.mdl` files.
pub fn expand(path: &Path) -> std::io::Result<Vec<PathBuf>> {
    if path.is_dir() {
        mdl_files_under(path)
    } else {
        std::fs::metadata(path)?;
        Ok(vec![path.to_path_buf()])
    }
}
