//! Where each line of a file starts, computed once per text (a salsa
//! query), so that hosts turn positions (line and column) into byte
//! offsets and back by a binary search, never by counting lines from the
//! start of the file for each position.

use crate::db::Db;
use crate::input::SourceFile;

/// The byte offset of the start of each line; the first is 0.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(at, _)| at + 1));
        LineIndex { starts }
    }

    /// The 0-based line holding `offset`, and where that line starts.
    pub fn line_of(&self, offset: usize) -> (usize, usize) {
        let line = self.starts.partition_point(|&start| start <= offset) - 1;
        (line, self.starts[line])
    }

    /// Where the 0-based `line` starts, if the text has it.
    pub fn line_start(&self, line: usize) -> Option<usize> {
        self.starts.get(line).copied()
    }

    pub fn line_count(&self) -> usize {
        self.starts.len()
    }
}

/// The file's line index, made again only when its text changes.
#[salsa::tracked(returns(ref))]
pub fn line_index(db: &dyn Db, file: SourceFile) -> LineIndex {
    LineIndex::new(file.text(db))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_start_after_each_newline() {
        let index = LineIndex::new("ab\n\ncd\n");
        assert_eq!(index.line_count(), 4);
        assert_eq!(index.line_of(0), (0, 0));
        assert_eq!(index.line_of(2), (0, 0));
        assert_eq!(index.line_of(3), (1, 3));
        assert_eq!(index.line_of(4), (2, 4));
        assert_eq!(index.line_of(7), (3, 7));
        assert_eq!(index.line_start(2), Some(4));
        assert_eq!(index.line_start(4), None);
    }
}
