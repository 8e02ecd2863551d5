//! The syntax that the semantic queries read, with the names resolved in
//! it: either one unit's own tree (offsets relative to the unit), which is
//! what the per-declaration queries use, or a whole file (offsets in the
//! file), which is what the file-level checks and the IDE use.

use crate::syntax::NodeExt;
use tree_sitter::Node;

use super::module_items;
use super::resolve::{FileNames, file_names, unit_names};
use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::syntax::units::{Unit, file_unit, unit_node, unit_tree};
use crate::types::ItemRef;

#[derive(Clone, Copy)]
pub struct SyntaxContext<'db> {
    pub file: SourceFile,
    /// The text that the nodes' offsets index.
    pub text: &'db str,
    pub names: &'db FileNames,
}

impl<'db> SyntaxContext<'db> {
    pub fn of_file(db: &'db dyn Db, workspace: Workspace, file: SourceFile) -> Self {
        SyntaxContext {
            file,
            text: file.text(db),
            names: file_names(db, workspace, file),
        }
    }

    pub fn of_unit(db: &'db dyn Db, workspace: Workspace, unit: Unit<'db>) -> Self {
        SyntaxContext {
            file: *unit.file(db),
            text: unit.text(db),
            names: unit_names(db, workspace, unit),
        }
    }
}

/// The diagnostics of every unit of a file, in file offsets: each unit's
/// own (`per_unit`) moved by the unit's start, with related item names
/// located (`Diagnostic::locate`).
pub fn located_unit_diagnostics<'db>(
    db: &'db dyn Db,
    file: SourceFile,
    per_unit: impl Fn(Unit<'db>) -> &'db [crate::diagnostic::Diagnostic],
) -> Vec<crate::diagnostic::Diagnostic> {
    let name_range = |file, index| super::item_name_range(db, file, index);
    crate::syntax::units::units_with_starts(db, file)
        .flat_map(|(unit, start)| {
            per_unit(unit)
                .iter()
                .map(move |diagnostic| diagnostic.clone().locate(file, start, name_range))
        })
        .collect()
}

/// An item's declaration node (of `kind`) in its unit's tree, with that
/// unit's context. For an enum value, the enumerator.
pub fn item_syntax<'db>(
    db: &'db dyn Db,
    workspace: Workspace,
    item: ItemRef,
    kind: &str,
) -> Option<(SyntaxContext<'db>, Node<'db>)> {
    let declaration = module_items(db, item.file).items.get(item.index)?;
    let unit = file_unit(db, item.file, declaration.unit)?;
    let node = match &declaration.enumerator_in_unit {
        None => unit_node(db, unit).filter(|node| node.node_kind() == kind)?,
        Some(range) => {
            let root = unit_tree(db, unit).tree.root_node();
            let mut node = root.descendant_for_byte_range(range.start, range.end)?;
            while node.node_kind() != kind || node.byte_range() != *range {
                node = node.parent()?;
            }
            node
        }
    };
    Some((SyntaxContext::of_unit(db, workspace, unit), node))
}

/// An item's name node in its unit's tree, with that unit's context.
pub fn item_name_syntax<'db>(
    db: &'db dyn Db,
    workspace: Workspace,
    item: ItemRef,
) -> Option<(SyntaxContext<'db>, Node<'db>)> {
    let declaration = module_items(db, item.file).items.get(item.index)?;
    let unit = file_unit(db, item.file, declaration.unit)?;
    let range = &declaration.name_in_unit;
    let root = unit_tree(db, unit).tree.root_node();
    let name = root.descendant_for_byte_range(range.start, range.end)?;
    Some((SyntaxContext::of_unit(db, workspace, unit), name))
}
