//! The names visible at a position (sections 4 and 15.1): locals, the
//! module's declarations, imported names and module qualifiers. Both the
//! checks (suggestions for an unknown name) and the IDE features
//! (completion) ask it, so it lives below both.

use crate::db::Db;
use crate::hir::resolve::file_names;
use crate::hir::{item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::{ImportedNames, ModuleRef, module_exports, module_imports};

pub use crate::symbol_kinds::SymbolKind;

/// A name visible at a position.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScopeEntry {
    pub name: String,
    pub kind: SymbolKind,
}

/// The names visible at `offset` (section 4 and 15.1): the locals in
/// scope there (the innermost of each name), the module's declarations
/// made so far, the names imported unqualified, and the module qualifiers
/// of the imports.
pub fn scope_at(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<ScopeEntry> {
    let mut entries: Vec<ScopeEntry> = Vec::new();
    let push = |name: &str, kind: SymbolKind, entries: &mut Vec<ScopeEntry>| {
        if !entries.iter().any(|entry| entry.name == name) {
            entries.push(ScopeEntry {
                name: name.to_string(),
                kind,
            });
        }
    };
    let names = file_names(db, workspace, file);
    let mut locals: Vec<_> = names
        .locals
        .iter()
        .filter(|local| {
            local.scope.start <= offset
                && offset <= local.scope.end
                && local.name_range.end <= offset
        })
        .collect();
    // Innermost scope first, then the latest declaration.
    locals.sort_by_key(|local| (local.scope.len(), std::cmp::Reverse(local.name_range.start)));
    for local in locals {
        push(&local.name, SymbolKind::Local(local.kind), &mut entries);
    }
    for (_, item) in module_items(db, file)
        .items
        .iter()
        .enumerate()
        .filter(|(index, _)| item_name_range(db, file, *index).start < offset)
    {
        push(&item.name, SymbolKind::Item(item.kind), &mut entries);
    }
    for import in module_imports(db, workspace, file) {
        if import.unqualified
            && let Ok(ModuleRef::File(target)) = import.target
        {
            for (name, declarations) in &module_exports(db, workspace, target).names {
                let listed = match &import.names {
                    ImportedNames::All => true,
                    ImportedNames::Names(names) => names.iter().any(|(listed, _)| listed == name),
                };
                if listed && let Some(first) = declarations.first() {
                    push(name, SymbolKind::Item(first.kind), &mut entries);
                }
            }
        }
        let qualifier = import.path.qualifier();
        if !qualifier.is_empty() {
            push(&qualifier, SymbolKind::External, &mut entries);
        }
    }
    entries
}
