//! Helpers shared by the grammar's integration tests.

#![allow(dead_code)]

pub mod corpus;

use tree_sitter::{Node, Parser, Tree};

pub fn parse(text: &str) -> Tree {
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_mdl::LANGUAGE.into())
        .expect("the MDL grammar loads");
    parser.parse(text, None).expect("a tree")
}

/// Every node of the tree in pre-order, anonymous ones included.
pub fn all_nodes(tree: &Tree) -> Vec<Node<'_>> {
    let mut nodes = Vec::new();
    let mut cursor = tree.walk();
    'nodes: loop {
        nodes.push(cursor.node());
        if cursor.goto_first_child() {
            continue;
        }
        loop {
            if cursor.goto_next_sibling() {
                continue 'nodes;
            }
            if !cursor.goto_parent() {
                break 'nodes;
            }
        }
    }
    nodes
}

/// The ERROR and MISSING nodes of a tree, as `kind line:column` strings.
pub fn syntax_problems(tree: &Tree) -> Vec<String> {
    all_nodes(tree)
        .into_iter()
        .filter(|node| node.is_error() || node.is_missing())
        .map(|node| {
            let at = node.start_position();
            let what = if node.is_missing() {
                format!("MISSING {}", node.kind())
            } else {
                "ERROR".to_string()
            };
            format!("{what} at {}:{}", at.row + 1, at.column + 1)
        })
        .collect()
}
