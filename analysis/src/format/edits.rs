//! A text's formatting as edits: the line diff between the text and its
//! formatted form, each changed run of lines one edit.

use std::ops::Range;

use similar::{Algorithm, DiffOp, capture_diff_slices};

/// The edits that turn `old` into `new`, as byte ranges of `old` (whole
/// lines) and their replacements, sorted and non-overlapping.
pub(super) fn line_edits(old: &str, new: &str) -> Vec<(Range<usize>, String)> {
    let old_lines: Vec<&str> = old.split_inclusive('\n').collect();
    let new_lines: Vec<&str> = new.split_inclusive('\n').collect();
    let old_starts = line_starts(&old_lines);
    let new_starts = line_starts(&new_lines);
    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    for op in capture_diff_slices(Algorithm::Myers, &old_lines, &new_lines) {
        if let DiffOp::Equal { .. } = op {
            continue;
        }
        let (old_range, new_range) = (op.old_range(), op.new_range());
        let bytes = old_starts[old_range.start]..old_starts[old_range.end];
        let replacement = &new[new_starts[new_range.start]..new_starts[new_range.end]];
        // Adjacent operations (a deletion then an insertion) join into one
        // edit, so that no two edits share a position.
        match edits.last_mut() {
            Some((last, text)) if last.end == bytes.start => {
                last.end = bytes.end;
                text.push_str(replacement);
            }
            _ => edits.push((bytes, replacement.to_string())),
        }
    }
    edits
}

/// The byte offset of each line's start, and the text's length last.
fn line_starts(lines: &[&str]) -> Vec<usize> {
    let mut starts = Vec::with_capacity(lines.len() + 1);
    let mut offset = 0;
    starts.push(0);
    for line in lines {
        offset += line.len();
        starts.push(offset);
    }
    starts
}
