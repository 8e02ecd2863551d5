//! The syntax tree as text, for `mdl-lsp parse --tree` and the editors'
//! syntax tree views.

use crate::syntax::NodeExt;
use tree_sitter::Tree;

/// The tree as an indented S-expression with field names and 1-based
/// line:column positions, one node a line.
pub fn render_tree(tree: &Tree, text: &str) -> String {
    let mut rendered = String::new();
    let mut cursor = tree.walk();
    let mut depth = 0usize;
    'nodes: loop {
        let node = cursor.node();
        if node.is_named() || node.is_missing() {
            let start = node.start_position();
            let end = node.end_position();
            rendered.push_str(&"  ".repeat(depth));
            if let Some(field) = cursor.field_name() {
                rendered.push_str(field);
                rendered.push_str(": ");
            }
            let kind = if node.is_missing() {
                format!("MISSING {}", node.node_kind())
            } else {
                node.node_kind().to_string()
            };
            rendered.push_str(&format!(
                "({kind} {}:{}-{}:{}",
                start.row + 1,
                start.column + 1,
                end.row + 1,
                end.column + 1
            ));
            if node.named_child_count() == 0 && !node.is_missing() {
                let snippet = &text[node.byte_range()];
                if snippet.len() <= 40 && !snippet.contains('\n') {
                    rendered.push_str(&format!(" {snippet:?}"));
                }
            }
            rendered.push_str(")\n");
        }
        if cursor.goto_first_child() {
            if node.is_named() {
                depth += 1;
            }
            continue;
        }
        loop {
            if cursor.goto_next_sibling() {
                continue 'nodes;
            }
            if !cursor.goto_parent() {
                break 'nodes;
            }
            if cursor.node().is_named() {
                depth -= 1;
            }
        }
    }
    rendered
}
