//! Prints the syntax tree of MDL read from standard input as one
//! S-expression, with field names and MISSING nodes, as `tree-sitter test`
//! expects it. Used by `test/refresh_expected_trees.py`.

use std::io::Read;

fn main() {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .expect("standard input is UTF-8 text");
    let mut parser = tree_sitter::Parser::new();
    parser
        .set_language(&tree_sitter_mdl::LANGUAGE.into())
        .expect("the MDL grammar loads");
    let tree = parser.parse(&text, None).expect("a tree");
    println!("{}", tree.root_node().to_sexp());
}
