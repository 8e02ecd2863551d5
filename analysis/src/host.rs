//! The host's handle on the analysis: it sets inputs (file texts, search
//! roots) and asks for answers. The analysis itself never touches disk.

use std::collections::BTreeMap;
use std::ops::Range;

use salsa::Setter;
use tree_sitter::{InputEdit, Point};

use crate::check::file_diagnostics;
use crate::db::RootDatabase;
use crate::diagnostic::Diagnostic;
use crate::input::{SearchRoot, SourceFile, Workspace};
use crate::modules::{STANDARD_ROOT_NAME, StdModule};
use crate::syntax::{ParsedFile, parse_incrementally};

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
                let file = SourceFile::new(&db, source.to_string(), ParsedFile::of(source));
                files.insert(format!("/{}.mdl", module.name()), file);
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
        let syntax = ParsedFile::of(&text);
        SourceFile::new(&self.db, text, syntax)
    }

    /// Replaces the whole text of a file (and parses it from scratch).
    pub fn set_file_text(&mut self, file: FileId, text: String) {
        let syntax = ParsedFile::of(&text);
        file.set_text(&mut self.db).to(text);
        file.set_syntax(&mut self.db).to(syntax);
    }

    /// Replaces the bytes `range` of the file's text by `replacement`,
    /// reparsing incrementally from the old tree. Panics if the range is
    /// not on character boundaries of the current text.
    pub fn edit_file(&mut self, file: FileId, range: Range<usize>, replacement: &str) {
        let old_text = file.text(&self.db);
        let mut new_text = String::with_capacity(old_text.len() + replacement.len());
        new_text.push_str(&old_text[..range.start]);
        new_text.push_str(replacement);
        new_text.push_str(&old_text[range.end..]);
        let edit = InputEdit {
            start_byte: range.start,
            old_end_byte: range.end,
            new_end_byte: range.start + replacement.len(),
            start_position: point_at(old_text, range.start),
            old_end_position: point_at(old_text, range.end),
            new_end_position: point_at(&new_text, range.start + replacement.len()),
        };
        let mut old_tree = file.syntax(&self.db).tree.clone();
        old_tree.edit(&edit);
        let tree = parse_incrementally(&new_text, Some(&old_tree));
        file.set_text(&mut self.db).to(new_text);
        file.set_syntax(&mut self.db).to(ParsedFile { tree });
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

    /// The symbol at a byte offset of the file: a use of a name or a
    /// declaration's name.
    pub fn symbol_at(&self, file: FileId, offset: usize) -> Option<crate::ide::SymbolInfo> {
        crate::ide::symbol_at(&self.db, self.workspace, file, offset)
    }

    /// The type at a byte offset, as MDL writes it.
    pub fn type_at(&self, file: FileId, offset: usize) -> Option<String> {
        crate::ide::type_at(&self.db, self.workspace, file, offset)
            .map(|ty| crate::hir::signatures::describe_type(&self.db, &ty))
    }

    /// The names visible at a byte offset.
    pub fn scope_at(&self, file: FileId, offset: usize) -> Vec<crate::ide::ScopeEntry> {
        crate::ide::scope_at(&self.db, self.workspace, file, offset)
    }

    /// Every diagnostic of the file, sorted by position.
    pub fn diagnostics(&self, file: FileId) -> &[Diagnostic] {
        file_diagnostics(&self.db, self.workspace, file)
    }
}

/// The tree-sitter point (row, byte column) of a byte offset.
fn point_at(text: &str, offset: usize) -> Point {
    let before = &text[..offset];
    let row = before.matches('\n').count();
    Point::new(
        row,
        offset - before.rfind('\n').map_or(0, |newline| newline + 1),
    )
}
