//! Answers about a position in a file, for the language server: the symbol
//! under the cursor and where it is declared, the type there, and the
//! names in scope there.

pub mod colors;
pub mod completion;
pub mod hover_notes;
pub mod inlay_hints;
pub mod inspect;
pub mod references;
pub mod semantic;
pub mod signature_help;

use std::ops::Range;

use crate::db::Db;
use crate::hir::infer::file_types;
use crate::hir::resolve::{Definition, LocalKind, file_names};
use crate::hir::signatures::{constant_type, describe_type, function_signature, item_type};
use crate::hir::{ItemKind, item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::{ImportedNames, ModuleRef, module_exports, module_imports};
use crate::types::{ItemRef, Type};

/// What a name stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    Local(LocalKind),
    Item(ItemKind),
    /// Declared in a module whose declarations are not known.
    External,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SymbolInfo {
    pub name: String,
    /// The name under the cursor.
    pub range: Range<usize>,
    pub kind: SymbolKind,
    /// Where the symbol is declared.
    pub declaration: Option<(SourceFile, Range<usize>)>,
    /// Its type, or a function's signature, as MDL writes it.
    pub detail: Option<String>,
    /// A constant's or enum value's value, as MDL writes it (section 6.5).
    pub value: Option<String>,
}

/// The symbol at `offset`: a use of a name, or a declaration's name.
pub fn symbol_at(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Option<SymbolInfo> {
    let names = file_names(db, workspace, file);
    let contains = |range: &Range<usize>| range.start <= offset && offset <= range.end;
    if let Some(reference) = names
        .references
        .iter()
        .filter(|r| contains(&r.range))
        .min_by_key(|r| r.range.len())
    {
        let resolution = reference.resolution.as_ref().ok()?;
        return Some(describe(
            db,
            workspace,
            file,
            &reference.name,
            reference.range.clone(),
            resolution,
        ));
    }
    if let Some(local) = names
        .locals
        .iter()
        .find(|local| contains(&local.name_range))
    {
        let definition = Definition::Local {
            name_range: local.name_range.clone(),
            kind: local.kind,
        };
        return Some(describe(
            db,
            workspace,
            file,
            &local.name,
            local.name_range.clone(),
            &definition,
        ));
    }
    let items = module_items(db, file);
    let (index, item, name_range) = items
        .items
        .iter()
        .enumerate()
        .map(|(index, item)| (index, item, item_name_range(db, file, index)))
        .find(|(_, _, name_range)| contains(name_range))?;
    let definition = Definition::Item { file, index };
    Some(describe(
        db,
        workspace,
        file,
        &item.name,
        name_range,
        &definition,
    ))
}

fn describe(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    name: &str,
    range: Range<usize>,
    definition: &Definition,
) -> SymbolInfo {
    match definition {
        Definition::Local { name_range, kind } => {
            let detail = file_types(db, workspace, file)
                .declared_types
                .iter()
                .find(|(declared, _)| declared == name_range)
                .map(|(_, ty)| describe_type(db, ty));
            SymbolInfo {
                name: name.to_string(),
                range,
                kind: SymbolKind::Local(*kind),
                declaration: Some((file, name_range.clone())),
                detail,
                value: None,
            }
        }
        Definition::Item {
            file: origin,
            index,
        } => {
            let item = &module_items(db, *origin).items[*index];
            let reference = ItemRef {
                file: *origin,
                index: *index,
            };
            let simple_name = item.name.clone();
            let detail = match item.kind {
                ItemKind::Function => {
                    function_signature(db, workspace, reference).map(|signature| {
                        format!(
                            "{} {}",
                            describe_type(db, &signature.result),
                            signature.describe(db, &simple_name)
                        )
                    })
                }
                ItemKind::Constant => {
                    Some(describe_type(db, &constant_type(db, workspace, reference)))
                }
                ItemKind::EnumValue => item
                    .parent
                    .map(|parent| module_items(db, *origin).items[parent].name.clone()),
                ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef => {
                    Some(describe_type(db, &item_type(db, workspace, reference)))
                }
                _ => None,
            };
            SymbolInfo {
                name: name.to_string(),
                range,
                kind: SymbolKind::Item(item.kind),
                declaration: Some((*origin, item_name_range(db, *origin, *index))),
                detail,
                value: matches!(item.kind, ItemKind::Constant | ItemKind::EnumValue)
                    .then(|| crate::hir::const_eval::item_value(db, workspace, *origin, *index))
                    .flatten()
                    .map(|value| value.to_string()),
            }
        }
        Definition::External => SymbolInfo {
            name: name.to_string(),
            range,
            kind: SymbolKind::External,
            declaration: None,
            detail: None,
            value: None,
        },
    }
}

/// The type of the innermost expression at `offset`, or of the parameter
/// or variable declared there.
pub fn type_at(db: &dyn Db, workspace: Workspace, file: SourceFile, offset: usize) -> Option<Type> {
    let types = file_types(db, workspace, file);
    if let Some((_, ty)) = types
        .declared_types
        .iter()
        .find(|(range, _)| range.start <= offset && offset <= range.end)
    {
        return Some(ty.clone());
    }
    types.type_at(offset).cloned()
}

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
