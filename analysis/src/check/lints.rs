//! Warnings about code that is legal but most likely not what was meant:
//! expression statements whose value is dropped and that assign nothing
//! (functions in MDL are pure, section 12, but calls stay exempt, as the
//! `debug` functions of section 20.4 are called for what they do), empty
//! bodies of `if` and loops, an assignment as a condition, and the same
//! operand on both sides of an operator.

use tree_sitter::Node;

use crate::diagnostic::Diagnostic;

pub fn check_node(node: Node, text: &str, out: &mut Vec<Diagnostic>) {
    if node.has_error() {
        return;
    }
    match node.kind() {
        "expression_statement" => no_effect(node, out),
        "if_statement" | "while_statement" | "for_statement" | "do_statement" => {
            control_statement(node, out)
        }
        "binary_expression" => identical_operands(node, text, out),
        _ => {}
    }
}

fn control_statement(node: Node, out: &mut Vec<Diagnostic>) {
    let body = match node.kind() {
        "if_statement" => node.child_by_field_name("consequence"),
        _ => node.child_by_field_name("body"),
    };
    if let Some(body) = body
        && body.kind() == "expression_statement"
        && body.named_child_count() == 0
        && node.kind() != "do_statement"
    {
        out.push(Diagnostic::warning(
            "empty-body",
            body.byte_range(),
            "this `;` is the whole body of the statement; write `{ }` if an empty body is meant",
        ));
    }
    // The parentheses of `if (...)`, `while (...)` and `do ... while (...)`
    // are the statement's; a second pair marks an intended assignment.
    let mut condition = node.child_by_field_name("condition");
    if node.kind() != "for_statement" {
        condition = condition
            .filter(|c| c.kind() == "parenthesized_expression")
            .and_then(|c| c.named_child(0));
    }
    if let Some(assignment) = condition.filter(|c| c.kind() == "assignment_expression")
        && assignment
            .child_by_field_name("operator")
            .is_some_and(|operator| operator.kind() == "=")
    {
        out.push(Diagnostic::warning(
            "assignment-as-condition",
            assignment.byte_range(),
            "an assignment as the condition: `==` compares; put the assignment in extra parentheses if it is meant",
        ));
    }
}

/// `x - x`, `a == a`, `b && b`: the result does not depend on the operand.
fn identical_operands(node: Node, text: &str, out: &mut Vec<Diagnostic>) {
    let (Some(left), Some(right), Some(operator)) = (
        node.child_by_field_name("left"),
        node.child_by_field_name("right"),
        node.child_by_field_name("operator"),
    ) else {
        return;
    };
    let operator = &text[operator.byte_range()];
    if !matches!(
        operator,
        "-" | "/" | "%" | "==" | "!=" | "<" | ">" | "<=" | ">=" | "&&" | "||" | "&" | "|" | "^"
    ) {
        return;
    }
    let squeeze = |n: Node| -> String {
        text[n.byte_range()]
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect()
    };
    // `2.0 - 2.0` computes a constant on purpose; only named operands
    // are suspicious.
    let named = |n: Node| {
        let mut found = false;
        crate::syntax::preorder_from(n, |node| {
            found |= matches!(node.kind(), "identifier" | "qualified_name");
            !found
        });
        found
    };
    if named(left) && squeeze(left) == squeeze(right) {
        out.push(Diagnostic::warning(
            "identical-operands",
            node.byte_range(),
            format!(
                "both operands of `{operator}` are the same, so the result does not depend on them"
            ),
        ));
    }
}

fn no_effect(node: Node, out: &mut Vec<Diagnostic>) {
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
