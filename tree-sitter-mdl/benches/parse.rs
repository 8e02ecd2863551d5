//! Parse throughput on the largest corpus files and the cost of a one-byte
//! incremental reparse. Run with `cargo bench -p tree-sitter-mdl`; the
//! corpus is `../shared/corpus` beside the repository, or `$MDL_CORPUS`.
//! Results are recorded in `docs/benchmarks.md`.

use std::time::{Duration, Instant};

use tree_sitter::{InputEdit, Parser, Point, Tree};

#[path = "../tests/support/corpus.rs"]
mod corpus;

const FULL_PARSE_RUNS: usize = 30;
const REPARSE_RUNS: usize = 200;
const LARGEST_FILES: usize = 4;

fn main() {
    let Some(corpus) = corpus::corpus_root() else {
        eprintln!("no corpus (../shared/corpus or $MDL_CORPUS): nothing to measure");
        return;
    };
    let mut files = corpus::mdl_files(&corpus);
    files.sort_by_key(|(_, text)| std::cmp::Reverse(text.len()));
    files.truncate(LARGEST_FILES);

    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_mdl::LANGUAGE.into())
        .expect("the MDL grammar loads");

    println!("full parse, median of {FULL_PARSE_RUNS} runs:");
    for (path, text) in &files {
        let median = median_of(FULL_PARSE_RUNS, || {
            let start = Instant::now();
            let tree = parser.parse(text, None).expect("a tree");
            let elapsed = start.elapsed();
            assert!(
                !tree.root_node().has_error(),
                "{} has syntax errors",
                path.display()
            );
            elapsed
        });
        let ms = median.as_secs_f64() * 1e3;
        println!(
            "  {:<60} {:>7} bytes  {:>7.2} ms  {:>7.0} bytes/ms",
            path.strip_prefix(&corpus).unwrap_or(path).display(),
            text.len(),
            ms,
            text.len() as f64 / ms
        );
    }

    let (path, text) = &files[0];
    let original = parser.parse(text, None).expect("a tree");
    let (edit, edited) = one_byte_edit_in_a_function_body(text, &original);
    let median = median_of(REPARSE_RUNS, || {
        let mut old = original.clone();
        old.edit(&edit);
        let start = Instant::now();
        let tree = parser.parse(&edited, Some(&old)).expect("a tree");
        let elapsed = start.elapsed();
        assert!(!tree.root_node().has_error());
        elapsed
    });
    println!(
        "one-byte incremental reparse of {} (byte {}), median of {REPARSE_RUNS} runs: {:.3} ms",
        path.strip_prefix(&corpus).unwrap_or(path).display(),
        edit.start_byte,
        median.as_secs_f64() * 1e3
    );
}

fn median_of(runs: usize, mut measure: impl FnMut() -> Duration) -> Duration {
    let mut samples: Vec<Duration> = (0..runs).map(|_| measure()).collect();
    samples.sort();
    samples[runs / 2]
}

/// Replaces one digit of an integer or float literal in the middle of the
/// file by another digit, as a user tuning a constant would.
fn one_byte_edit_in_a_function_body(text: &str, tree: &Tree) -> (InputEdit, String) {
    let middle = text.len() / 2;
    let mut cursor = tree.walk();
    let literal = 'nodes: loop {
        let node = cursor.node();
        if node.start_byte() >= middle && matches!(node.kind(), "integer_literal" | "float_literal")
        {
            break Some(node);
        }
        if node.end_byte() > middle && cursor.goto_first_child() {
            continue;
        }
        loop {
            if cursor.goto_next_sibling() {
                continue 'nodes;
            }
            if !cursor.goto_parent() {
                break 'nodes None;
            }
        }
    };
    let literal = literal.expect("a numeric literal after the middle of the file");
    let offset = literal.start_byte()
        + text[literal.byte_range()]
            .find(|c: char| c.is_ascii_digit())
            .expect("a literal with a digit");
    let old_digit = text.as_bytes()[offset];
    let new_digit = if old_digit == b'9' {
        b'8'
    } else {
        old_digit + 1
    };
    let mut edited = text.as_bytes().to_vec();
    edited[offset] = new_digit;
    let edited = String::from_utf8(edited).expect("a digit for a digit keeps UTF-8");
    let position = point_at(text, offset);
    let edit = InputEdit {
        start_byte: offset,
        old_end_byte: offset + 1,
        new_end_byte: offset + 1,
        start_position: position,
        old_end_position: Point::new(position.row, position.column + 1),
        new_end_position: Point::new(position.row, position.column + 1),
    };
    (edit, edited)
}

fn point_at(text: &str, offset: usize) -> Point {
    let before = &text[..offset];
    let row = before.matches('\n').count();
    let column = offset - before.rfind('\n').map_or(0, |newline| newline + 1);
    Point::new(row, column)
}
