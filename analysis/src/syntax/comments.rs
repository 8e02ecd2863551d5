//! Block comments as NVIDIA's compiler reads them, nested (its parser
//! declares `COMMENTS FROM "/*" TO "*/" NESTED`), against section 5.2 of
//! MDL 1.4, which ends a comment at the first `*/`. The grammar's scanner
//! reads them nested; this module reports where the readings differ and
//! where a comment is never closed.

use crate::syntax::{NodeExt, kind};
use std::ops::Range;

use tree_sitter::Tree;

use crate::diagnostic::Diagnostic;

/// What the nesting reading finds in one block comment.
struct BlockComment {
    /// The opening `/*`.
    opener: Range<usize>,
    /// The first `/*` inside it, where the spec's reading would still be
    /// inside the outer comment but NVIDIA's opens a nested one.
    nested: Option<usize>,
    /// The `*/` still missing at the end of the file (0 when closed).
    unclosed: u64,
}

/// Every block comment of the tree. Only comments that start with `/*`
/// in the text are visited: the text is searched for the marker and the
/// tree asked what lies there, so a module without block comments costs a
/// scan of its bytes.
fn block_comments(tree: &Tree, text: &str) -> Vec<BlockComment> {
    let root = tree.root_node();
    let mut found = Vec::new();
    let mut from = 0;
    while let Some(at) = text[from..].find("/*").map(|at| at + from) {
        let node = root.descendant_for_byte_range(at, at + 2);
        match node.filter(|node| node.node_kind() == kind::COMMENT && node.start_byte() == at) {
            Some(node) => {
                found.push(read_block_comment(at, &text.as_bytes()[node.byte_range()]));
                from = node.end_byte().max(at + 2);
            }
            // Inside a string, a line comment or the middle of a token.
            None => from = at + 2,
        }
    }
    found
}

/// Reads one comment's bytes as the grammar's scanner does.
fn read_block_comment(start: usize, bytes: &[u8]) -> BlockComment {
    let mut depth: u64 = 1;
    let mut nested = None;
    let mut index = 2;
    while index < bytes.len() && depth > 0 {
        match (bytes[index], bytes.get(index + 1)) {
            (b'*', Some(b'/')) => {
                depth -= 1;
                index += 2;
            }
            (b'/', Some(b'*')) => {
                nested.get_or_insert(start + index);
                depth += 1;
                index += 2;
            }
            _ => index += 1,
        }
    }
    BlockComment {
        opener: start..start + 2,
        nested,
        unclosed: depth,
    }
}

/// The block comments that are never closed: one error each, at the `/*`
/// (the scanner has read the rest of the file as the comment).
pub fn unterminated_comments(tree: &Tree, text: &str) -> Vec<Diagnostic> {
    block_comments(tree, text)
        .into_iter()
        .filter(|comment| comment.unclosed > 0)
        .map(|comment| {
            let message = if comment.nested.is_none() {
                "this comment is never closed: the rest of the file is inside it (MDL 1.4 section 5.2)"
                    .to_string()
            } else {
                let missing = match comment.unclosed {
                    1 => "1 `*/` is missing".to_string(),
                    n => format!("{n} `*/` are missing"),
                };
                format!(
                    "this comment is never closed: it holds nested comments, as NVIDIA's compiler reads them, \
                     and {missing}, so the rest of the file is inside it (MDL 1.4 section 5.2)"
                )
            };
            Diagnostic::error("unterminated-comment", comment.opener, message)
        })
        .collect()
}

/// A warning at the first `/*` inside each block comment: NVIDIA's compiler
/// nests comments, section 5.2 does not.
pub fn nested_comments(tree: &Tree, text: &str) -> Vec<Diagnostic> {
    block_comments(tree, text)
        .into_iter()
        .filter_map(|comment| {
            let at = comment.nested?;
            Some(Diagnostic::warning(
                "nested-comment",
                at..at + 2,
                "`/*` inside a comment: NVIDIA's compiler nests comments and reads on to the matching `*/`, \
                 but MDL 1.4 section 5.2 ends a comment at the first `*/`, where other tools would end it"
                    .to_string(),
            ))
        })
        .collect()
}
