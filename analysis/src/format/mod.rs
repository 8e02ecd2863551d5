//! The MDL formatter: the author's line breaks kept, everything else
//! normalized (indentation, spacing, blank lines, the final newline), in the
//! style that `docs/formatting.md` describes.
//!
//! - `layout`: the tokens of the tree laid out again;
//! - `edits`: the difference between a text and its formatted form as
//!   minimal line edits, for document and range formatting.

use crate::syntax::{NodeExt, kind};
mod edits;
mod layout;

use std::fmt;
use std::ops::Range;

/// Why a text cannot be formatted: a syntax error, at its first position.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FormatError {
    pub message: String,
    /// Byte offset into the text given to the formatter.
    pub offset: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for FormatError {}

/// The formatted text of a module, or the first syntax error: a text with
/// syntax errors is never formatted, not even in part.
pub fn format(text: &str) -> Result<String, FormatError> {
    let crlf = uses_crlf(text);
    let normalized;
    let lf_text = if crlf {
        normalized = text.replace("\r\n", "\n");
        normalized.as_str()
    } else {
        text
    };
    let tree = crate::syntax::parse(lf_text);
    if let Some(error) = crate::syntax::syntax_error_diagnostics(&tree, lf_text).first() {
        let offset = error.range.start;
        return Err(error_at(
            lf_text,
            offset,
            original_offset(text, offset),
            format!("syntax error: {}", error.message),
        ));
    }
    let formatted = layout::layout(&tree, lf_text);
    verify(lf_text, &tree, &formatted)?;
    Ok(if crlf {
        formatted.replace('\n', "\r\n")
    } else {
        formatted
    })
}

/// The edits that format `text`, as byte ranges of `text` with their
/// replacements, sorted and non-overlapping: whole changed lines, from a
/// line diff. With `range`, only the edits that touch it.
pub fn format_edits(
    text: &str,
    range: Option<Range<usize>>,
) -> Result<Vec<(Range<usize>, String)>, FormatError> {
    let formatted = format(text)?;
    let all = edits::line_edits(text, &formatted);
    Ok(match range {
        None => all,
        Some(range) => all
            .into_iter()
            .filter(|(edit, _)| touches(edit, &range))
            .collect(),
    })
}

/// Whether an edit of `edit` touches `range`: they overlap, or an insertion
/// lies within (or at an end of) the range.
fn touches(edit: &Range<usize>, range: &Range<usize>) -> bool {
    if edit.is_empty() || range.is_empty() {
        range.start <= edit.end && edit.start <= range.end
    } else {
        edit.start < range.end && range.start < edit.end
    }
}

/// A file is CRLF when its first line ends in `\r\n`.
fn uses_crlf(text: &str) -> bool {
    text.find('\n')
        .is_some_and(|end| text[..end].ends_with('\r'))
}

/// The offset in `original` of byte `offset` of the same text with its
/// `\r\n` turned into `\n`.
fn original_offset(original: &str, offset: usize) -> usize {
    let bytes = original.as_bytes();
    let (mut normalized, mut index) = (0, 0);
    while normalized < offset && index < bytes.len() {
        index += if bytes[index] == b'\r' && bytes.get(index + 1) == Some(&b'\n') {
            2
        } else {
            1
        };
        normalized += 1;
    }
    index
}

fn error_at(lf_text: &str, lf_offset: usize, offset: usize, message: String) -> FormatError {
    let mut lf_offset = lf_offset.min(lf_text.len());
    while !lf_text.is_char_boundary(lf_offset) {
        lf_offset -= 1;
    }
    let before = &lf_text[..lf_offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |newline| newline + 1);
    let column = before[line_start..].chars().count() + 1;
    FormatError {
        message,
        offset,
        line,
        column,
    }
}

/// The formatter's own guard: the result must parse, and with the same
/// tokens and comments as the input, or nothing is formatted.
fn verify(text: &str, tree: &tree_sitter::Tree, formatted: &str) -> Result<(), FormatError> {
    let new_tree = crate::syntax::parse(formatted);
    let old_tokens = token_texts(tree, text);
    let new_tokens = token_texts(&new_tree, formatted);
    let mismatch = old_tokens
        .iter()
        .zip(&new_tokens)
        .position(|(old, new)| old.1 != new.1);
    let broken = new_tree.root_node().has_error() || old_tokens.len() != new_tokens.len();
    if let Some(index) = mismatch.or(broken.then(|| old_tokens.len().min(new_tokens.len()))) {
        let offset = old_tokens
            .get(index)
            .map_or(text.len(), |(offset, _)| *offset);
        return Err(error_at(
            text,
            offset,
            offset,
            "internal formatter error: the formatted text would read differently here; \
             nothing was formatted"
                .to_string(),
        ));
    }
    Ok(())
}

/// The start and text of every leaf (comments trimmed at the end).
fn token_texts<'t>(tree: &tree_sitter::Tree, text: &'t str) -> Vec<(usize, &'t str)> {
    let mut tokens = Vec::new();
    crate::syntax::preorder(tree, |node| {
        let atomic = node.node_kind() == kind::STRING_LITERAL || node.node_kind() == kind::COMMENT;
        if atomic || node.child_count() == 0 {
            if !node.byte_range().is_empty() {
                tokens.push((node.start_byte(), text[node.byte_range()].trim_end()));
            }
            return false;
        }
        true
    });
    tokens
}
