//! Warnings about code that is legal but does nothing: expression
//! statements whose value is dropped and that assign nothing. Functions in
//! MDL are pure (section 12), but calls stay exempt, as the `debug`
//! functions (section 20.4) are called for what they do.

use tree_sitter::Node;

use crate::diagnostic::Diagnostic;

pub fn check_node(node: Node, out: &mut Vec<Diagnostic>) {
    if node.kind() != "expression_statement" || node.has_error() {
        return;
    }
    let Some(expression) = node.named_child(0).filter(|n| n.kind() != "comment") else {
        return;
    };
    if !has_effect(expression) {
        out.push(Diagnostic::warning(
            "no-effect",
            expression.byte_range(),
            "this expression's value is dropped and it assigns nothing, so the statement has no effect",
        ));
    }
}

fn has_effect(expression: Node) -> bool {
    let mut stack = vec![expression];
    while let Some(node) = stack.pop() {
        if matches!(
            node.kind(),
            "assignment_expression" | "update_expression" | "call_expression" | "operator_call"
        ) {
            return true;
        }
        let mut cursor = node.walk();
        stack.extend(node.named_children(&mut cursor));
    }
    false
}
