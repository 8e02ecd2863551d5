//! Warnings about code that is legal but most likely not what was meant:
//! expression statements whose value is dropped and that assign nothing
//! (functions in MDL are pure, section 12, but calls stay exempt, as the
//! `debug` functions of section 20.4 are called for what they do), empty
//! bodies of `if` and loops, an assignment as a condition, and the same
//! operand on both sides of an operator.

use crate::syntax::{NodeExt, field, kind};
use tree_sitter::Node;

use crate::diagnostic::Diagnostic;

pub fn check_node(node: Node, text: &str, out: &mut Vec<Diagnostic>) {
    if node.has_error() {
        return;
    }
    match node.node_kind() {
        kind::EXPRESSION_STATEMENT => no_effect(node, out),
        kind::IF_STATEMENT | kind::WHILE_STATEMENT | kind::FOR_STATEMENT | kind::DO_STATEMENT => {
            control_statement(node, out)
        }
        kind::BINARY_EXPRESSION => identical_operands(node, text, out),
        _ => {}
    }
}

fn control_statement(node: Node, out: &mut Vec<Diagnostic>) {
    let body = match node.node_kind() {
        kind::IF_STATEMENT => node.field(field::CONSEQUENCE),
        _ => node.field(field::BODY),
    };
    if let Some(body) = body
        && body.node_kind() == kind::EXPRESSION_STATEMENT
        && body.named_child_count() == 0
        && node.node_kind() != kind::DO_STATEMENT
    {
        out.push(Diagnostic::warning(
            "empty-body",
            body.byte_range(),
            "this `;` is the whole body of the statement; write `{ }` if an empty body is meant",
        ));
    }
    // The parentheses of `if (...)`, `while (...)` and `do ... while (...)`
    // are the statement's; a second pair marks an intended assignment.
    let mut condition = node.field(field::CONDITION);
    if node.node_kind() != kind::FOR_STATEMENT {
        condition = condition
            .filter(|c| c.node_kind() == kind::PARENTHESIZED_EXPRESSION)
            .and_then(|c| c.named_child(0));
    }
    if let Some(assignment) = condition.filter(|c| c.node_kind() == kind::ASSIGNMENT_EXPRESSION)
        && assignment
            .field(field::OPERATOR)
            .is_some_and(|operator| operator.node_kind() == "=")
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
        node.field(field::LEFT),
        node.field(field::RIGHT),
        node.field(field::OPERATOR),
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
            found |= matches!(node.node_kind(), kind::IDENTIFIER | kind::QUALIFIED_NAME);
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
    let Some(expression) = node
        .named_child(0)
        .filter(|n| n.node_kind() != kind::COMMENT)
    else {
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
            node.node_kind(),
            kind::ASSIGNMENT_EXPRESSION
                | kind::UPDATE_EXPRESSION
                | kind::CALL_EXPRESSION
                | kind::OPERATOR_CALL
        ) {
            return true;
        }
        let mut cursor = node.walk();
        stack.extend(node.named_children(&mut cursor));
    }
    false
}
