//! Byte offsets to 1-based lines and columns counted in Unicode scalar
//! values, as the command line reports them. Built once per file, an
//! index answers each position without counting from the file's or the
//! line's start: a module of one 5 MB line gets as many positions as it
//! has diagnostics.

pub struct LineIndex<'a> {
    text: &'a str,
    line_starts: Vec<usize>,
    /// Char boundaries about every [`MARK_SPACING`] bytes, each with the
    /// number of characters before it.
    char_marks: Vec<(usize, usize)>,
}

/// The distance between two marks of `char_marks`.
const MARK_SPACING: usize = 4096;

impl<'a> LineIndex<'a> {
    pub fn new(text: &'a str) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(at, _)| at + 1))
            .collect();
        let mut char_marks = vec![(0, 0)];
        let (mut at, mut chars) = (0, 0);
        while at + MARK_SPACING < text.len() {
            let mut next = at + MARK_SPACING;
            while !text.is_char_boundary(next) {
                next += 1;
            }
            chars += text[at..next].chars().count();
            at = next;
            char_marks.push((at, chars));
        }
        LineIndex {
            text,
            line_starts,
            char_marks,
        }
    }

    /// How many characters come before a byte offset (a char boundary).
    fn chars_before(&self, offset: usize) -> usize {
        let mark = self.char_marks.partition_point(|&(at, _)| at <= offset) - 1;
        let (at, chars) = self.char_marks[mark];
        chars + self.text[at..offset].chars().count()
    }

    /// The 1-based line and column of a byte offset.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line_starts.partition_point(|&start| start <= offset) - 1;
        let start = self.line_starts[line];
        let column = self.chars_before(offset) - self.chars_before(start);
        (line + 1, column + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::LineIndex;

    #[test]
    fn columns_count_unicode_scalar_values() {
        let index = LineIndex::new("ab\nÖl x\n");
        assert_eq!(index.line_column(0), (1, 1));
        assert_eq!(index.line_column(3), (2, 1));
        // "Öl " is 4 bytes; the x is the fourth character.
        assert_eq!(index.line_column(7), (2, 4));
        assert_eq!(index.line_column(100), (3, 1));
    }

    #[test]
    fn long_lines_of_wide_characters_count_the_same_as_counting_from_the_start() {
        let line: String = (0..5000)
            .map(|i| if i % 3 == 0 { 'Ö' } else { 'x' })
            .collect();
        let text = format!("a\n{line}\n{line}\n");
        let index = LineIndex::new(&text);
        for offset in (0..text.len())
            .filter(|at| text.is_char_boundary(*at))
            .step_by(97)
        {
            let line_start = text[..offset].rfind('\n').map_or(0, |at| at + 1);
            let expected = (
                text[..offset].matches('\n').count() + 1,
                text[line_start..offset].chars().count() + 1,
            );
            assert_eq!(index.line_column(offset), expected, "{offset}");
        }
    }
}
