//! Answers from the shape of a file's syntax tree, for the editor features
//! that need no meaning: folds, selection ranges, the word at an offset,
//! a struct's fields, and the field or vector
//! component under the cursor. They speak in byte ranges and text, so
//! that no host sees the syntax tree.

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::syntax::parse_file;

/// A block, list, annotation block or comment that may fold.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fold {
    pub range: Range<usize>,
    pub comment: bool,
}

/// Every foldable node: compound statements, parameter, argument, field
/// and enumerator lists, annotation blocks, switch bodies and comments.
pub fn folds(db: &dyn Db, file: SourceFile) -> Vec<Fold> {
    let mut found = Vec::new();
    crate::syntax::preorder(&parse_file(db, file).tree, |node| {
        let foldable = matches!(
            node.node_kind(),
            kind::COMPOUND_STATEMENT
                | kind::PARAMETER_LIST
                | kind::ARGUMENT_LIST
                | kind::ANNOTATION_BLOCK
                | kind::FIELD_DECLARATION_LIST
                | kind::ENUMERATOR_LIST
                | kind::SWITCH_BODY
                | kind::COMMENT
        );
        if foldable {
            found.push(Fold {
                range: node.byte_range(),
                comment: node.node_kind() == kind::COMMENT,
            });
        }
        true
    });
    found
}

/// The most ranges a selection answer holds: the protocol nests each in
/// the next, and a client (or the server's own serializer) follows the
/// nesting by recursion.
pub const MAX_SELECTION_RANGES: usize = 200;

/// The ranges of the syntax nodes around `offset`, innermost first, each
/// once. Beyond [`MAX_SELECTION_RANGES`] (generated input nested deeper),
/// the innermost three quarters and the outermost quarter of that count
/// are kept: still each inside the next.
pub fn selection_ranges(db: &dyn Db, file: SourceFile, offset: usize) -> Vec<Range<usize>> {
    let root = parse_file(db, file).tree.root_node();
    let mut ranges: Vec<Range<usize>> = Vec::new();
    let Some(leaf) = root.descendant_for_byte_range(offset, offset) else {
        return ranges;
    };
    for node in crate::syntax::ancestors(root, leaf).into_iter().rev() {
        if ranges.last() != Some(&node.byte_range()) {
            ranges.push(node.byte_range());
        }
    }
    if ranges.len() > MAX_SELECTION_RANGES {
        let outermost = MAX_SELECTION_RANGES / 4;
        ranges.drain(MAX_SELECTION_RANGES - outermost..ranges.len() - outermost);
    }
    ranges
}

/// The keyword or name of the smallest syntax node at `offset`.
pub fn word_at(db: &dyn Db, file: SourceFile, offset: usize) -> Option<(String, Range<usize>)> {
    let text = file.text(db);
    let node = parse_file(db, file)
        .tree
        .root_node()
        .descendant_for_byte_range(offset, offset)?;
    let word = text.get(node.byte_range())?;
    (!word.is_empty() && word.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .then(|| (word.to_string(), node.byte_range()))
}

/// A field of a struct declaration, as written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StructField {
    pub name: String,
    pub ty: String,
    /// The whole field declaration.
    pub range: Range<usize>,
    pub name_range: Range<usize>,
}

/// The fields of the struct whose declaration holds `range`.
pub fn struct_fields(db: &dyn Db, file: SourceFile, range: Range<usize>) -> Vec<StructField> {
    let text = file.text(db);
    let Some(mut node) = parse_file(db, file)
        .tree
        .root_node()
        .descendant_for_byte_range(range.start, range.end)
    else {
        return Vec::new();
    };
    while node.node_kind() != kind::STRUCT_DECLARATION {
        match node.parent() {
            Some(parent) => node = parent,
            None => return Vec::new(),
        }
    }
    let Some(body) = node.field(field::BODY) else {
        return Vec::new();
    };
    let mut cursor = body.walk();
    body.named_children(&mut cursor)
        .filter(|field| field.node_kind() == kind::FIELD_DECLARATION)
        .filter_map(|field| {
            let name = field.field(field::NAME)?;
            let ty = field.field(field::TYPE)?;
            Some(StructField {
                name: text.get(name.byte_range())?.to_string(),
                ty: text.get(ty.byte_range())?.to_string(),
                range: field.byte_range(),
                name_range: name.byte_range(),
            })
        })
        .collect()
}

/// A struct field where it is declared or selected, or a vector
/// component: what hover shows of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldHover {
    /// `TYPE NAME`, as MDL writes it.
    pub shown: String,
    /// What it is a field or component of.
    pub note: String,
    /// The name under the cursor.
    pub range: Range<usize>,
}

/// The field's name under `offset`, declared (`struct s { float f; }`) or
/// selected (`value.f`, `v.x`).
pub fn field_hover(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Option<FieldHover> {
    let text = file.text(db);
    let node = parse_file(db, file)
        .tree
        .root_node()
        .descendant_for_byte_range(offset, offset)?;
    let parent = node.parent()?;
    let name = text.get(node.byte_range())?;
    let type_at = |offset: usize| {
        super::type_at(db, workspace, file, offset)
            .map(|ty| crate::hir::signatures::describe_type(db, &ty))
    };
    let (shown, note) = match parent.node_kind() {
        "field_declaration" if parent.field(field::NAME) == Some(node) => {
            let ty = text.get(parent.field(field::TYPE)?.byte_range())?;
            let mut owner = parent.parent();
            while let Some(found) = owner
                && found.node_kind() != kind::STRUCT_DECLARATION
            {
                owner = found.parent();
            }
            let owner = owner
                .and_then(|owner| owner.field(field::NAME))
                .and_then(|owner| text.get(owner.byte_range()))?;
            (format!("{ty} {name}"), format!("field of struct `{owner}`"))
        }
        "member_expression" if parent.field(field::MEMBER) == Some(node) => {
            let object = parent.field(field::OBJECT)?;
            let owner = type_at(object.end_byte().saturating_sub(1))?;
            let ty = type_at(node.start_byte())?;
            let what = if owner.starts_with(|c: char| c.is_ascii_lowercase())
                && super::spec_sections::builtin_type_section(&owner) == Some("6.8")
            {
                format!("component of `{owner}` (MDL 1.4 section 6.8.3)")
            } else {
                format!("field of `{owner}`")
            };
            (format!("{ty} {name}"), what)
        }
        _ => return None,
    };
    Some(FieldHover {
        shown,
        note,
        range: node.byte_range(),
    })
}
