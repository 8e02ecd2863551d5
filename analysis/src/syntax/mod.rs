//! The syntax layer: MDL source text to a concrete syntax tree and the
//! diagnostics that the tree alone can give.

mod errors;
mod version;

pub use errors::syntax_diagnostics;
pub use version::{MdlVersion, declared_version};

use tree_sitter::{Parser, Tree};

/// Parses a whole module (or `package.pkg` file).
pub fn parse(text: &str) -> Tree {
    parse_incrementally(text, None)
}

/// Reparses `text`, reusing the unchanged parts of `old_tree`, which must
/// already have been told of the edits with [`Tree::edit`].
pub fn parse_incrementally(text: &str, old_tree: Option<&Tree>) -> Tree {
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_mdl::LANGUAGE.into())
        .expect("the MDL grammar's ABI matches the tree-sitter library");
    parser
        .parse(text, old_tree)
        .expect("parsing without a timeout or cancellation flag always yields a tree")
}
