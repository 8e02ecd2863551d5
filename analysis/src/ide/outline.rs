//! The module-level declarations of a file as plain data, for the outline,
//! the document and workspace symbols and the "Preview material" lenses:
//! each with its kind, whether it is a material (it returns `material`,
//! section 13), and where it is written.

use std::ops::Range;

use crate::db::Db;
use crate::hir::{ItemKind, item_name_range, item_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::types::{ItemRef, Type};

/// One module-level declaration; enum values follow their enum.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutlineEntry {
    pub name: String,
    pub kind: ItemKind,
    /// A function or variant whose result is `material`: a material
    /// definition (13) or a variant of one (12.3).
    pub material: bool,
    pub exported: bool,
    /// For an enum value, the index of its enum in the outline.
    pub parent: Option<usize>,
    pub range: Range<usize>,
    pub name_range: Range<usize>,
}

/// The file's declarations in source order.
pub fn outline(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<OutlineEntry> {
    module_items(db, file)
        .items
        .iter()
        .enumerate()
        .map(|(index, item)| OutlineEntry {
            name: item.name.clone(),
            kind: item.kind,
            material: matches!(item.kind, ItemKind::Function | ItemKind::Variant)
                && crate::hir::signatures::function_signature(
                    db,
                    workspace,
                    ItemRef { file, index },
                )
                .is_some_and(|signature| signature.result == Type::Material),
            exported: item.exported,
            parent: item.parent,
            range: item_range(db, file, index),
            name_range: item_name_range(db, file, index),
        })
        .collect()
}

/// A declaration found by a workspace symbol search.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WorkspaceSymbol {
    pub file: SourceFile,
    pub name: String,
    pub kind: ItemKind,
    pub name_range: Range<usize>,
}

/// The module-level declarations of `files` whose names contain the
/// query's characters in order (case aside), at most 500.
pub fn workspace_symbols(db: &dyn Db, files: &[SourceFile], query: &str) -> Vec<WorkspaceSymbol> {
    let query = query.to_lowercase();
    let matches = |name: &str| {
        let mut wanted = query.chars().peekable();
        for c in name.to_lowercase().chars() {
            if wanted.peek() == Some(&c) {
                wanted.next();
            }
        }
        wanted.peek().is_none()
    };
    let mut found = Vec::new();
    for &file in files {
        for (index, item) in module_items(db, file).items.iter().enumerate() {
            if matches(&item.name) {
                found.push(WorkspaceSymbol {
                    file,
                    name: item.name.clone(),
                    kind: item.kind,
                    name_range: item_name_range(db, file, index),
                });
            }
        }
    }
    found.truncate(500);
    found
}
