//! LSP positions (a line and a character offset in the negotiated
//! encoding, UTF-16 unless the client offers UTF-8) to byte offsets and
//! back.

use mdl_analysis::line_index::LineIndex;
use tower_lsp_server::ls_types::{Position, Range};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
}

/// A file's text with its line index (`AnalysisHost::line_index`,
/// memoized per text): positions are found by a binary search over the
/// line starts, never by counting lines from the start of the file. It
/// reads as the text (`Deref<Target = str>`).
#[derive(Clone, Copy)]
pub struct Lines<'a> {
    text: &'a str,
    index: &'a LineIndex,
}

impl<'a> Lines<'a> {
    pub fn new(text: &'a str, index: &'a LineIndex) -> Lines<'a> {
        Lines { text, index }
    }
}

impl std::ops::Deref for Lines<'_> {
    type Target = str;

    fn deref(&self) -> &str {
        self.text
    }
}

/// The byte offset of a position; a position past the end of its line or
/// of the text is clamped there.
pub fn offset(lines: Lines<'_>, position: Position, encoding: Encoding) -> usize {
    let text = lines.text;
    let Some(line_start) = lines.index.line_start(position.line as usize) else {
        return text.len();
    };
    let line_end = lines
        .index
        .line_start(position.line as usize + 1)
        .map_or(text.len(), |next| next - 1);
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
pub fn position(lines: Lines<'_>, offset: usize, encoding: Encoding) -> Position {
    let text = lines.text;
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let (line, line_start) = lines.index.line_of(offset);
    let character: usize = text[line_start..offset]
        .chars()
        .map(|c| match encoding {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
        })
        .sum();
    Position::new(line as u32, character as u32)
}

pub fn range(lines: Lines<'_>, bytes: &std::ops::Range<usize>, encoding: Encoding) -> Range {
    Range::new(
        position(lines, bytes.start, encoding),
        position(lines, bytes.end, encoding),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_counts_surrogate_pairs_and_utf8_counts_bytes() {
        let text = "a\nÖ😀x\n";
        let index = LineIndex::new(text);
        let lines = Lines::new(text, &index);
        // `x` is after Ö (2 bytes, 1 UTF-16 unit) and 😀 (4 bytes, 2 units).
        let x = text.find('x').unwrap();
        assert_eq!(position(lines, x, Encoding::Utf16), Position::new(1, 3));
        assert_eq!(position(lines, x, Encoding::Utf8), Position::new(1, 6));
        assert_eq!(offset(lines, Position::new(1, 3), Encoding::Utf16), x);
        assert_eq!(offset(lines, Position::new(1, 6), Encoding::Utf8), x);
        // Past the end of a line or of the text: clamped.
        assert_eq!(offset(lines, Position::new(0, 99), Encoding::Utf16), 1);
        assert_eq!(
            offset(lines, Position::new(99, 0), Encoding::Utf16),
            text.len()
        );
    }

    /// The index's answers are those of counting lines from the start.
    #[test]
    fn the_line_index_agrees_with_counting_from_the_start() {
        let text = "mdl 1.4;\r\n\nimport ::df::*;\n  é😀 x\n\nlast";
        let index = LineIndex::new(text);
        let lines = Lines::new(text, &index);
        for offset in (0..=text.len()).filter(|&at| text.is_char_boundary(at)) {
            let before = &text[..offset];
            let line = before.matches('\n').count() as u32;
            let line_start = before.rfind('\n').map_or(0, |at| at + 1);
            let character = text[line_start..offset].encode_utf16().count() as u32;
            let expected = Position::new(line, character);
            assert_eq!(
                position(lines, offset, Encoding::Utf16),
                expected,
                "at {offset}"
            );
            assert_eq!(offset_of(lines, expected), offset, "at {offset}");
        }
    }

    fn offset_of(lines: Lines<'_>, position: Position) -> usize {
        offset(lines, position, Encoding::Utf16)
    }
}
