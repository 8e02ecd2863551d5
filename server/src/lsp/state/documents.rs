//! Read-only documents: the standard modules and the modules inside
//! archives have no file of their own, so the server writes them into its
//! cache folder (read-only) and answers with those files, which every
//! client can open. Edits of them are never applied to the analysis.

use std::path::{Path, PathBuf};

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

/// Writes `text` to `path` unless it holds it already, and makes the file
/// read-only.
pub(super) fn write_read_only(path: &Path, text: &str) -> std::io::Result<()> {
    if std::fs::read(path).is_ok_and(|held| held == text.as_bytes()) {
        return Ok(());
    }
    if let Some(folder) = path.parent() {
        std::fs::create_dir_all(folder)?;
    }
    // An older read-only copy cannot be overwritten in place.
    if path.exists() {
        std::fs::remove_file(path)?;
    }
    std::fs::write(path, text)?;
    let mut permissions = std::fs::metadata(path)?.permissions();
    permissions.set_readonly(true);
    std::fs::set_permissions(path, permissions)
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
            let path = self
                .cache
                .join("std")
                .join(format!("{}.mdl", module.name()));
            let text = self.host.file_text(id).to_string();
            self.add_read_only(id, path, &text, format!("the standard module {name}"));
        }
    }

    /// Whether the file is one of the read-only documents.
    pub(super) fn is_read_only(&self, id: mdl_analysis::FileId) -> bool {
        self.read_only.contains_key(&id)
    }
}
