//! Literals that the grammar lexes but section 5.7 forbids: octal literals
//! with the digits 8 or 9, integers too large for `int`, unknown escape
//! sequences and escapes of no Unicode scalar value.

use crate::syntax::{NodeExt, kind};
use tree_sitter::Node;

use crate::diagnostic::Diagnostic;

/// `ancestors`: the node's, root first.
pub fn check_node(node: Node, ancestors: &[Node], text: &str, out: &mut Vec<Diagnostic>) {
    match node.node_kind() {
        kind::INTEGER_LITERAL => check_integer(node, ancestors.last().copied(), text, out),
        kind::ESCAPE_SEQUENCE => check_escape(node, text, out),
        _ => {}
    }
}

fn check_integer(node: Node, parent: Option<Node>, text: &str, out: &mut Vec<Diagnostic>) {
    let literal = &text[node.byte_range()];
    let (digits, radix) = if let Some(hex) = literal
        .strip_prefix("0x")
        .or_else(|| literal.strip_prefix("0X"))
    {
        (hex, 16)
    } else if literal.len() > 1 && literal.starts_with('0') {
        if literal.contains(['8', '9']) {
            out.push(Diagnostic::error(
                "invalid-octal-literal",
                node.byte_range(),
                format!("`{literal}` starts with 0, so it is octal, and octal digits go from 0 to 7 (MDL 1.4 section 5.7.3)"),
            ));
            return;
        }
        (&literal[1..], 8)
    } else {
        (literal, 10)
    };
    // `-2147483648` is the negation of a literal one above the largest int.
    let negated = parent.is_some_and(|parent| {
        parent.node_kind() == kind::UNARY_EXPRESSION
            && parent.child(0).is_some_and(|op| op.node_kind() == "-")
    });
    let limit: u64 = if negated { 1 << 31 } else { (1 << 31) - 1 };
    let fits = u64::from_str_radix(digits, radix).is_ok_and(|value| value <= limit);
    // Hexadecimal and octal literals may spell any 32-bit pattern.
    let fits_as_bits = radix != 10
        && u64::from_str_radix(digits, radix).is_ok_and(|value| value <= u32::MAX as u64);
    if !fits && !fits_as_bits {
        out.push(Diagnostic::error(
            "integer-overflow",
            node.byte_range(),
            format!(
                "`{literal}` does not fit in `int`, whose values go from -2147483648 to 2147483647"
            ),
        ));
    }
}

fn check_escape(node: Node, text: &str, out: &mut Vec<Diagnostic>) {
    let escape = &text[node.byte_range()];
    let body = &escape[1..];
    let code_point = match body.chars().next() {
        Some('\'' | '"' | '\\' | 'a' | 'b' | 'f' | 'n' | 'r' | 't' | 'v') => return,
        Some('0'..='7') => return,
        Some('x') => {
            if body.len() > 3 {
                out.push(Diagnostic::error(
                    "invalid-escape",
                    node.byte_range(),
                    format!("`{escape}` has too many digits: `\\x` takes two hexadecimal digits (MDL 1.4 section 5.7.5)"),
                ));
            }
            return;
        }
        Some('u' | 'U') => u32::from_str_radix(&body[1..], 16).ok(),
        _ => {
            out.push(Diagnostic::error(
                "invalid-escape",
                node.byte_range(),
                format!(
                    "`{escape}` is no escape sequence of MDL; the permitted ones are \\' \\\" \\\\ \\a \\b \\f \\n \\r \\t \\v, octal \\nnn, \\xnn, \\unnnn and \\Unnnnnnnn (MDL 1.4 section 5.7.5)"
                ),
            ));
            return;
        }
    };
    if code_point.and_then(char::from_u32).is_none() {
        out.push(Diagnostic::error(
            "invalid-escape",
            node.byte_range(),
            format!("`{escape}` names no Unicode character"),
        ));
    }
}
