//! A module cut into units: each top-level declaration (import, version
//! line, function, struct, ...) parsed on its own, so that its offsets are
//! relative to its start. The per-declaration queries (items, names, types)
//! read a unit's own text and tree, never the file's: an edit inside one
//! function body changes that unit's text alone, and the results of every
//! other unit stay valid (they are not even re-verified against the edit).

use crate::syntax::{NodeExt, kind};
use tree_sitter::Node;

use super::{ParsedFile, parse_file};
use crate::db::Db;
use crate::input::SourceFile;

/// One top-level declaration of a file. Its identity is its file and its
/// ordinal among the file's units; its text is tracked on its own, so only
/// readers of a unit whose text changed are recomputed.
#[salsa::tracked(debug)]
pub struct Unit<'db> {
    pub file: SourceFile,
    pub ordinal: usize,
    #[tracked]
    #[returns(ref)]
    pub text: String,
}

/// The units of a file, in source order. Re-running this after an edit
/// recreates the same units (same identities), so its result compares
/// equal and only the edited unit's text counts as changed.
#[salsa::tracked(returns(ref))]
pub fn file_units(db: &dyn Db, file: SourceFile) -> Vec<Unit<'_>> {
    let text = file.text(db);
    unit_nodes(parse_file(db, file).tree.root_node())
        .into_iter()
        .enumerate()
        .map(|(ordinal, node)| Unit::new(db, file, ordinal, text[node.byte_range()].to_string()))
        .collect()
}

/// Where each unit starts in its file: what turns a unit's offsets into
/// the file's. This changes with every edit; only file-level results read it.
#[salsa::tracked(returns(ref))]
pub fn unit_starts(db: &dyn Db, file: SourceFile) -> Vec<usize> {
    unit_nodes(parse_file(db, file).tree.root_node())
        .into_iter()
        .map(|node| node.start_byte())
        .collect()
}

/// The units of a file with where each starts in it.
pub fn units_with_starts(db: &dyn Db, file: SourceFile) -> impl Iterator<Item = (Unit<'_>, usize)> {
    file_units(db, file)
        .iter()
        .copied()
        .zip(unit_starts(db, file).iter().copied())
}

/// The syntax tree of a unit's text alone: a `source_file` holding the one
/// declaration.
#[salsa::tracked(returns(ref), no_eq)]
pub fn unit_tree<'db>(db: &'db dyn Db, unit: Unit<'db>) -> ParsedFile {
    ParsedFile::of(unit.text(db))
}

/// The declaration node of a unit's own tree.
pub fn unit_node<'db>(db: &'db dyn Db, unit: Unit<'db>) -> Option<Node<'db>> {
    unit_nodes(unit_tree(db, unit).tree.root_node())
        .into_iter()
        .next()
}

/// The unit of a file whose ordinal is given.
pub fn file_unit(db: &dyn Db, file: SourceFile, ordinal: usize) -> Option<Unit<'_>> {
    file_units(db, file).get(ordinal).copied()
}

/// The top-level nodes that are units: every named child of the root but
/// comments (which may come and go without shifting the ordinals) and
/// syntax errors (whose text may read differently alone; their names are
/// left unresolved, as before a unit existed).
fn unit_nodes(root: Node) -> Vec<Node> {
    let mut cursor = root.walk();
    root.named_children(&mut cursor)
        .filter(|node| node.node_kind() != kind::COMMENT && !node.is_error())
        .collect()
}
