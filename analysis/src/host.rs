//! The host's handle on the analysis: it sets inputs (file texts, search
//! roots) and asks for answers. The analysis itself never touches disk.

use std::collections::BTreeMap;

use salsa::Setter;

use crate::check::file_diagnostics;
use crate::db::RootDatabase;
use crate::diagnostic::Diagnostic;
use crate::input::{SearchRoot, SourceFile, Workspace};
use crate::modules::{STANDARD_ROOT_NAME, StdModule};

pub use crate::modules::FileLocation;

/// A file known to the analysis.
pub type FileId = SourceFile;

pub struct AnalysisHost {
    db: RootDatabase,
    workspace: Workspace,
    /// The standard modules, always the first search root.
    standard_root: SearchRoot,
}

impl Default for AnalysisHost {
    fn default() -> Self {
        Self::new()
    }
}

impl AnalysisHost {
    pub fn new() -> Self {
        let db = RootDatabase::default();
        let mut files = BTreeMap::new();
        for module in StdModule::ALL {
            if let Some(source) = module.source() {
                files.insert(
                    format!("/{}.mdl", module.name()),
                    SourceFile::new(&db, source.to_string()),
                );
            }
        }
        let standard_root = SearchRoot {
            name: STANDARD_ROOT_NAME.to_string(),
            files,
        };
        let workspace = Workspace::new(&db, vec![standard_root.clone()]);
        AnalysisHost {
            db,
            workspace,
            standard_root,
        }
    }

    /// A new file with its text; it takes part in module resolution once a
    /// search root lists it.
    pub fn add_file(&mut self, text: String) -> FileId {
        SourceFile::new(&self.db, text)
    }

    pub fn set_file_text(&mut self, file: FileId, text: String) {
        file.set_text(&mut self.db).to(text);
    }

    pub fn file_text(&self, file: FileId) -> &str {
        file.text(&self.db)
    }

    /// The search roots in priority order: each a name (its directory, for
    /// messages) and its files by canonical path (`/a/b/m.mdl`). The
    /// standard modules come before them all.
    pub fn set_search_roots(&mut self, roots: Vec<(String, BTreeMap<String, FileId>)>) {
        let roots = std::iter::once(self.standard_root.clone())
            .chain(
                roots
                    .into_iter()
                    .map(|(name, files)| SearchRoot { name, files }),
            )
            .collect();
        self.workspace.set_roots(&mut self.db).to(roots);
    }

    pub fn file_location(&self, file: FileId) -> Option<&FileLocation> {
        crate::modules::file_location(&self.db, self.workspace, file)
    }

    /// Every diagnostic of the file, sorted by position.
    pub fn diagnostics(&self, file: FileId) -> &[Diagnostic] {
        file_diagnostics(&self.db, self.workspace, file)
    }
}
