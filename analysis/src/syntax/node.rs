//! What the analysis asks of a syntax node, by the grammar's ids rather
//! than by name: tree-sitter finds a field by name with a string search
//! over every field of the grammar, and gives a kind's name by measuring
//! and validating a C string, at every call.

use std::num::NonZeroU16;
use std::sync::OnceLock;

use tree_sitter::{Node, TreeCursor};

/// A field of the grammar: the id tree-sitter gives it and its name (the
/// constants of [`super::field`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    pub id: NonZeroU16,
    pub name: &'static str,
}

impl Field {
    pub const fn new(id: u16, name: &'static str) -> Field {
        match NonZeroU16::new(id) {
            Some(id) => Field { id, name },
            None => panic!("field ids start at one"),
        }
    }
}

/// A syntax node's kind and fields, by id.
pub trait NodeExt<'tree> {
    /// The node's kind, as [`Node::kind`] names it.
    fn node_kind(&self) -> &'static str;
    /// The node's child in `field`, as [`Node::child_by_field_name`].
    fn field(&self, field: Field) -> Option<Node<'tree>>;
    /// The node's children in `field`, as [`Node::children_by_field_name`].
    fn fields<'cursor>(
        &self,
        field: Field,
        cursor: &'cursor mut TreeCursor<'tree>,
    ) -> impl Iterator<Item = Node<'tree>> + 'cursor;
}

impl<'tree> NodeExt<'tree> for Node<'tree> {
    fn node_kind(&self) -> &'static str {
        kind_names()
            .get(usize::from(self.kind_id()))
            .copied()
            .unwrap_or_default()
    }

    fn field(&self, field: Field) -> Option<Node<'tree>> {
        self.child_by_field_id(field.id.get())
    }

    fn fields<'cursor>(
        &self,
        field: Field,
        cursor: &'cursor mut TreeCursor<'tree>,
    ) -> impl Iterator<Item = Node<'tree>> + 'cursor {
        self.children_by_field_id(field.id, cursor)
    }
}

/// The name of every kind id of the grammar (aliases included: a node's
/// `kind_id` is its alias's where it has one, as its `kind` is).
fn kind_names() -> &'static [&'static str] {
    static LANGUAGE: OnceLock<tree_sitter::Language> = OnceLock::new();
    static NAMES: OnceLock<Vec<&'static str>> = OnceLock::new();
    NAMES.get_or_init(|| {
        let language = LANGUAGE.get_or_init(|| tree_sitter_mdl::LANGUAGE.into());
        (0..language.node_kind_count())
            .map(|id| {
                u16::try_from(id)
                    .ok()
                    .and_then(|id| language.node_kind_for_id(id))
                    .unwrap_or_default()
            })
            .collect()
    })
}
