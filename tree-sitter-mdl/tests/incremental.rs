//! An incremental reparse after an edit gives exactly the tree a full parse
//! of the new text gives.

mod support;

use support::corpus::{corpus_root, mdl_files};
use tree_sitter::{InputEdit, Parser, Point, Tree};

fn parser() -> Parser {
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_mdl::LANGUAGE.into())
        .expect("the MDL grammar loads");
    parser
}

fn point_at(text: &str, offset: usize) -> Point {
    let before = &text[..offset];
    let row = before.matches('\n').count();
    Point::new(row, offset - before.rfind('\n').map_or(0, |n| n + 1))
}

/// Replaces `old_len` bytes at `offset` by `insert`, reparsing incrementally.
fn edit_and_reparse(
    parser: &mut Parser,
    text: &str,
    tree: &Tree,
    offset: usize,
    old_len: usize,
    insert: &str,
) -> (String, Tree) {
    let new_text = format!("{}{}{}", &text[..offset], insert, &text[offset + old_len..]);
    let mut old_tree = tree.clone();
    old_tree.edit(&InputEdit {
        start_byte: offset,
        old_end_byte: offset + old_len,
        new_end_byte: offset + insert.len(),
        start_position: point_at(text, offset),
        old_end_position: point_at(text, offset + old_len),
        new_end_position: point_at(&new_text, offset + insert.len()),
    });
    let reparsed = parser.parse(&new_text, Some(&old_tree)).expect("a tree");
    (new_text, reparsed)
}

fn check_edits(text: &str, edits: usize) {
    let mut parser = parser();
    let tree = parser.parse(text, None).expect("a tree");
    let step = (text.len() / edits).max(1);
    let inserts = ["x", ";", "(", "}", " ", "\"", "/*", "1.0"];
    for (i, offset) in (0..text.len()).step_by(step).enumerate() {
        if !text.is_char_boundary(offset) || !text.is_char_boundary((offset + 1).min(text.len())) {
            continue;
        }
        let insert = inserts[i % inserts.len()];
        let old_len = usize::from(i % 3 == 0 && offset < text.len());
        let (new_text, reparsed) =
            edit_and_reparse(&mut parser, text, &tree, offset, old_len, insert);
        let fresh = parser.parse(&new_text, None).expect("a tree");
        assert_eq!(
            reparsed.root_node().to_sexp(),
            fresh.root_node().to_sexp(),
            "edit at byte {offset} inserting {insert:?}"
        );
    }
}

#[test]
fn reparsing_after_edits_matches_a_fresh_parse() {
    let text = "mdl 1.4;\nimport ::df::*;\nfloat f(float x) {\n  float y = x * 2.0;\n  return y;\n}\nexport material m() = material(surface: material_surface(df::diffuse_reflection_bsdf()));\n";
    check_edits(text, text.len());
}

#[test]
fn reparsing_corpus_files_after_edits_matches_a_fresh_parse() {
    let Some(root) = corpus_root() else { return };
    for (_, text) in mdl_files(&root).into_iter().take(6) {
        check_edits(&text, 40);
    }
}

#[test]
fn an_edit_inside_one_function_reuses_the_others() {
    let text = "float a() { return 1.0; }\nfloat b() { return 2.0; }\nfloat c() { return 3.0; }\n";
    let mut parser = parser();
    let tree = parser.parse(text, None).expect("a tree");
    let offset = text.find("2.0").unwrap();
    let (_, reparsed) = edit_and_reparse(&mut parser, text, &tree, offset, 1, "4");
    let mut old = tree.clone();
    old.edit(&InputEdit {
        start_byte: offset,
        old_end_byte: offset + 1,
        new_end_byte: offset + 1,
        start_position: point_at(text, offset),
        old_end_position: point_at(text, offset + 1),
        new_end_position: point_at(text, offset + 1),
    });
    let changed: Vec<_> = old.changed_ranges(&reparsed).collect();
    assert!(
        changed
            .iter()
            .all(|range| range.start_byte >= text.find("float b").unwrap()
                && range.end_byte <= text.find("float c").unwrap()),
        "changed ranges {changed:?} reach beyond function b"
    );
}
