//! A text's formatting as edits: the line diff between the text and its
//! formatted form, each changed run of lines one edit.

use std::ops::Range;
use std::time::{Duration, Instant};

use similar::{Algorithm, DiffOp, capture_diff_slices_deadline};

/// How long the diff may search for the smallest edits; past it, the
/// edits are still right but coarser (texts whose lines mostly repeat).
const DIFF_TIMEOUT: Duration = Duration::from_millis(500);

/// The edits that turn `old` into `new`, as byte ranges of `old` (whole
/// lines) and their replacements, sorted and non-overlapping (two may
/// meet, but an insertion never meets another edit). Within a run of changed lines, lines that differ only in
/// whitespace are paired and each pair is an edit of its own, so that range
/// formatting can take exactly the lines of its range.
pub(super) fn line_edits(old: &str, new: &str) -> Vec<(Range<usize>, String)> {
    let old_lines: Vec<&str> = old.split_inclusive('\n').collect();
    let new_lines: Vec<&str> = new.split_inclusive('\n').collect();
    let old_starts = line_starts(&old_lines);
    let new_starts = line_starts(&new_lines);
    let deadline = Instant::now() + DIFF_TIMEOUT;
    let ops =
        capture_diff_slices_deadline(Algorithm::Myers, &old_lines, &new_lines, Some(deadline));
    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    let mut push = |old_range: Range<usize>, new_range: Range<usize>| {
        let bytes = old_starts[old_range.start]..old_starts[old_range.end];
        let replacement = &new[new_starts[new_range.start]..new_starts[new_range.end]];
        if old[bytes.clone()] == *replacement {
            return;
        }
        match edits.last_mut() {
            // An insertion joins the edit it meets, so that no insertion
            // sits at another edit's end (their order would be ambiguous).
            Some((last, text))
                if last.end == bytes.start && (last.start == last.end || bytes.is_empty()) =>
            {
                last.end = bytes.end;
                text.push_str(replacement);
            }
            _ => edits.push((bytes, replacement.to_string())),
        }
    };
    let mut previous_end = 0;
    for op in ops {
        let (old_range, new_range) = (op.old_range(), op.new_range());
        if old_range.start < previous_end {
            // Never seen from Myers' diff; one edit for the whole changed
            // span is right whatever the diff did.
            return one_edit(old, new);
        }
        previous_end = old_range.end;
        if let DiffOp::Equal { .. } = op {
            continue;
        }
        // Pair the lines that read the same without whitespace.
        let old_keys: Vec<String> = old_lines[old_range.clone()]
            .iter()
            .map(|l| key(l))
            .collect();
        let new_keys: Vec<String> = new_lines[new_range.clone()]
            .iter()
            .map(|l| key(l))
            .collect();
        for pairing in
            capture_diff_slices_deadline(Algorithm::Myers, &old_keys, &new_keys, Some(deadline))
        {
            let (old_part, new_part) = (pairing.old_range(), pairing.new_range());
            let shift = |part: Range<usize>, by: usize| part.start + by..part.end + by;
            let (old_part, new_part) = (
                shift(old_part, old_range.start),
                shift(new_part, new_range.start),
            );
            if let DiffOp::Equal { len, .. } = pairing {
                for line in 0..len {
                    push(
                        old_part.start + line..old_part.start + line + 1,
                        new_part.start + line..new_part.start + line + 1,
                    );
                }
            } else {
                push(old_part, new_part);
            }
        }
    }
    edits
}

/// A line without its whitespace, to pair lines that only the formatting
/// changed.
fn key(line: &str) -> String {
    line.split_whitespace().collect()
}

/// The changed span as one edit: everything between the common leading
/// and trailing lines.
fn one_edit(old: &str, new: &str) -> Vec<(Range<usize>, String)> {
    let old_lines: Vec<&str> = old.split_inclusive('\n').collect();
    let new_lines: Vec<&str> = new.split_inclusive('\n').collect();
    let prefix = old_lines
        .iter()
        .zip(&new_lines)
        .take_while(|(a, b)| a == b)
        .count();
    let suffix = old_lines[prefix..]
        .iter()
        .rev()
        .zip(new_lines[prefix..].iter().rev())
        .take_while(|(a, b)| a == b)
        .count();
    let old_starts = line_starts(&old_lines);
    let new_starts = line_starts(&new_lines);
    let bytes = old_starts[prefix]..old_starts[old_lines.len() - suffix];
    let replacement = &new[new_starts[prefix]..new_starts[new_lines.len() - suffix]];
    if bytes.is_empty() && replacement.is_empty() {
        Vec::new()
    } else {
        vec![(bytes, replacement.to_string())]
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(text: &str, edits: &[(Range<usize>, String)]) -> String {
        let mut result = text.to_string();
        for (range, replacement) in edits.iter().rev() {
            result.replace_range(range.clone(), replacement);
        }
        result
    }

    #[test]
    fn one_edit_covers_the_changed_span() {
        let (old, new) = ("a\nb\nc\nd\n", "a\nB\nc\nD\n");
        assert_eq!(one_edit(old, new), vec![(2..8, "B\nc\nD\n".to_string())]);
        assert_eq!(apply(old, &one_edit(old, new)), new);
        assert!(one_edit(old, old).is_empty());
        assert_eq!(apply("a\n", &one_edit("a\n", "a\nb\n")), "a\nb\n");
        assert_eq!(apply("a\nb", &one_edit("a\nb", "a\n")), "a\n");
    }

    #[test]
    fn line_edits_are_minimal_and_ordered() {
        let (old, new) = ("a\nb\nc\nd\ne\n", "a\nB\nc\nd\nE\nf\n");
        let edits = line_edits(old, new);
        assert_eq!(
            edits,
            vec![(2..4, "B\n".to_string()), (8..10, "E\nf\n".to_string())]
        );
        assert_eq!(apply(old, &edits), new);
    }

    #[test]
    fn lines_changed_only_in_whitespace_are_edits_of_their_own() {
        let old = "f() {\nx=1;\n\n\ny = 2;\n  z;\n}\n";
        let new = "f() {\n    x = 1;\n\n    y = 2;\n    z;\n}\n";
        let edits = line_edits(old, new);
        assert_eq!(
            edits,
            vec![
                (6..11, "    x = 1;\n".to_string()),
                (12..13, "".to_string()),
                (13..20, "    y = 2;\n".to_string()),
                (20..25, "    z;\n".to_string()),
            ]
        );
        assert_eq!(apply(old, &edits), new);
    }
}
