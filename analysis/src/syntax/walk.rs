//! Walking syntax trees.

use crate::syntax::{NodeExt, kind};
use tree_sitter::{Node, Tree};

/// Visits the nodes of the tree in pre-order; `visit` returns whether to
/// descend into the node's children. A cursor, not recursion, so deep
/// trees cannot overflow the stack.
pub fn preorder<'tree>(tree: &'tree Tree, visit: impl FnMut(Node<'tree>) -> bool) {
    preorder_from(tree.root_node(), visit);
}

/// [`preorder`] of the subtree of `node`.
pub fn preorder_from<'tree>(node: Node<'tree>, mut visit: impl FnMut(Node<'tree>) -> bool) {
    preorder_with_ancestors_from(node, |node, _| visit(node));
}

/// [`preorder`] that also hands each node its ancestors, root first.
/// `Node::parent` searches down from the root each time, so a check that
/// asks each node of a deep tree for its parent is quadratic; the cursor
/// knows them for free.
pub fn preorder_with_ancestors<'tree>(
    tree: &'tree Tree,
    visit: impl FnMut(Node<'tree>, &[Node<'tree>]) -> bool,
) {
    preorder_with_ancestors_from(tree.root_node(), visit);
}

/// [`preorder_with_ancestors`] of the subtree of `node`; the ancestors
/// are those inside it.
fn preorder_with_ancestors_from<'tree>(
    node: Node<'tree>,
    mut visit: impl FnMut(Node<'tree>, &[Node<'tree>]) -> bool,
) {
    let mut cursor = node.walk();
    let mut ancestors: Vec<Node<'tree>> = Vec::new();
    'nodes: loop {
        let node = cursor.node();
        if visit(node, &ancestors) && cursor.goto_first_child() {
            ancestors.push(node);
            continue;
        }
        loop {
            if cursor.goto_next_sibling() {
                continue 'nodes;
            }
            if !cursor.goto_parent() {
                break 'nodes;
            }
            ancestors.pop();
        }
    }
}

/// The children of a node, anonymous ones included, with their field names.
pub fn children_with_fields<'tree>(node: Node<'tree>) -> Vec<(Option<&'tree str>, Node<'tree>)> {
    let mut cursor = node.walk();
    node.children(&mut cursor)
        .enumerate()
        .map(|(index, child)| (node.field_name_for_child(index as u32), child))
        .collect()
}

/// Where a new import goes: after the last import or using declaration,
/// else after the version line, else at the start.
pub fn import_insertion(tree: &Tree) -> usize {
    let root = tree.root_node();
    let mut cursor = root.walk();
    root.named_children(&mut cursor)
        .filter(|node| {
            matches!(
                node.node_kind(),
                kind::IMPORT_DECLARATION | kind::USING_DECLARATION | kind::VERSION_DECLARATION
            )
        })
        .map(|node| node.end_byte())
        .max()
        .unwrap_or(0)
}
