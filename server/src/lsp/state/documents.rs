//! Read-only documents: the standard modules and the modules inside
//! archives have no file of their own, so the server writes them into its
//! cache folder (read-only) and answers with those files, which every
//! client can open. Edits of them are never applied to the analysis.

use std::path::{Path, PathBuf};

use mdl_analysis::FileId;
use mdl_analysis::modules::StdModule;

use super::State;

/// `$XDG_CACHE_HOME/mdl-lsp/VERSION`, else `~/.cache/mdl-lsp/VERSION`, else
/// the same below the temporary folder.
pub(super) fn cache_directory() -> PathBuf {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .filter(|path| path.is_absolute())
        .or_else(|| {
            std::env::var_os("HOME")
                .map(PathBuf::from)
                .filter(|path| path.is_absolute())
                .map(|home| home.join(".cache"))
        })
        .unwrap_or_else(std::env::temp_dir);
    base.join("mdl-lsp").join(env!("CARGO_PKG_VERSION"))
}

/// Writes `text` to the file at `relative` below `cache` unless it holds
/// it already, and makes the file read-only; returns the file's path.
///
/// `relative` may come from an archive on a search path, which anybody
/// can craft, so nothing is written anywhere but below the cache: the
/// path must be `/`-separated names without `.`, `..`, colons or
/// backslashes, no directory on the way may be a symbolic link (checked
/// component by component, so that a link planted in the cache leads
/// nowhere), and the only file ever replaced is a regular file at that
/// place, which is the cache's own.
pub(super) fn write_read_only(
    cache: &Path,
    relative: &str,
    text: &str,
) -> std::io::Result<PathBuf> {
    use std::io::{Error, ErrorKind, Write};
    if let Some(reason) = mdl_analysis::archive::unsafe_entry_name(relative) {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("the name `{}` {reason}", relative.escape_debug()),
        ));
    }
    std::fs::create_dir_all(cache)?;
    let names: Vec<&str> = relative.split('/').collect();
    let (file_name, directories) = names.split_last().expect("split gives one name at least");
    let mut path = cache.to_path_buf();
    for directory in directories {
        path.push(directory);
        match std::fs::symlink_metadata(&path) {
            Ok(metadata) if metadata.is_dir() => {}
            Ok(_) => {
                return Err(Error::new(
                    ErrorKind::AlreadyExists,
                    format!("{} is not a directory of the cache", path.display()),
                ));
            }
            Err(error) if error.kind() == ErrorKind::NotFound => std::fs::create_dir(&path)?,
            Err(error) => return Err(error),
        }
    }
    path.push(file_name);
    match std::fs::symlink_metadata(&path) {
        Ok(metadata) if metadata.is_file() => {
            if std::fs::read(&path).is_ok_and(|held| held == text.as_bytes()) {
                return Ok(path);
            }
            // An older read-only copy cannot be overwritten in place.
            std::fs::remove_file(&path)?;
        }
        Ok(_) => {
            return Err(Error::new(
                ErrorKind::AlreadyExists,
                format!("{} is not a file of the cache", path.display()),
            ));
        }
        Err(error) if error.kind() == ErrorKind::NotFound => {}
        Err(error) => return Err(error),
    }
    // `create_new` neither follows a link nor replaces a file that
    // appeared since.
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)?;
    file.write_all(text.as_bytes())?;
    let mut permissions = file.metadata()?.permissions();
    permissions.set_readonly(true);
    file.set_permissions(permissions)?;
    Ok(path)
}

impl State {
    /// The standard modules as read-only files in the cache (once).
    pub(super) fn materialize_standard_modules(&mut self) {
        for module in StdModule::ALL {
            let name = format!("::{}", module.name());
            let Some(id) = self.host.module_file(&name) else {
                continue;
            };
            if self.read_only.contains_key(&id) {
                continue;
            }
            let relative = format!("std{}", module.canonical_path());
            let text = self.host.file_text(id).to_string();
            self.add_read_only(id, &relative, &text, format!("the standard module {name}"));
        }
    }

    /// Writes a module that has no file of its own (a standard module, an
    /// archive's module) out read-only at `relative` below the cache, so
    /// that clients can open it.
    pub(super) fn add_read_only(&mut self, id: FileId, relative: &str, text: &str, name: String) {
        match write_read_only(&self.cache, relative, text) {
            Ok(path) => {
                self.by_path.insert(path.clone(), id);
                self.paths.insert(id, path);
                self.read_only.insert(id, name);
            }
            Err(error) => self.problems.push(format!(
                "{name} cannot be offered as a document: {relative} cannot be written below {}: {error}",
                self.cache.display()
            )),
        }
    }

    /// Whether the file is one of the read-only documents.
    pub(super) fn is_read_only(&self, id: mdl_analysis::FileId) -> bool {
        self.read_only.contains_key(&id)
    }
}
