//! LSP positions (a line and a character offset in the negotiated
//! encoding, UTF-16 unless the client offers UTF-8) to byte offsets and
//! back.

use tower_lsp_server::ls_types::{Position, Range};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
}

/// The byte offset of a position; a position past the end of its line or
/// of the text is clamped there.
pub fn offset(text: &str, position: Position, encoding: Encoding) -> usize {
    let mut line_start = 0;
    for _ in 0..position.line {
        match text[line_start..].find('\n') {
            Some(at) => line_start += at + 1,
            None => return text.len(),
        }
    }
    let line_end = text[line_start..]
        .find('\n')
        .map_or(text.len(), |at| line_start + at);
    let line = &text[line_start..line_end];
    let wanted = position.character as usize;
    let mut units = 0;
    for (at, c) in line.char_indices() {
        if units >= wanted {
            return line_start + at;
        }
        units += match encoding {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
        };
    }
    line_end
}

/// The position of a byte offset (clamped to the text).
pub fn position(text: &str, offset: usize, encoding: Encoding) -> Position {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let line_start = before.rfind('\n').map_or(0, |at| at + 1);
    let character: usize = text[line_start..offset]
        .chars()
        .map(|c| match encoding {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
        })
        .sum();
    Position::new(line as u32, character as u32)
}

pub fn range(text: &str, bytes: &std::ops::Range<usize>, encoding: Encoding) -> Range {
    Range::new(
        position(text, bytes.start, encoding),
        position(text, bytes.end, encoding),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_counts_surrogate_pairs_and_utf8_counts_bytes() {
        let text = "a\nÖ😀x\n";
        // `x` is after Ö (2 bytes, 1 UTF-16 unit) and 😀 (4 bytes, 2 units).
        let x = text.find('x').unwrap();
        assert_eq!(position(text, x, Encoding::Utf16), Position::new(1, 3));
        assert_eq!(position(text, x, Encoding::Utf8), Position::new(1, 6));
        assert_eq!(offset(text, Position::new(1, 3), Encoding::Utf16), x);
        assert_eq!(offset(text, Position::new(1, 6), Encoding::Utf8), x);
        // Past the end of a line or of the text: clamped.
        assert_eq!(offset(text, Position::new(0, 99), Encoding::Utf16), 1);
        assert_eq!(
            offset(text, Position::new(99, 0), Encoding::Utf16),
            text.len()
        );
    }
}
