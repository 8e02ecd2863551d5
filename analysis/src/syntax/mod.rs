//! The syntax layer: MDL source text to a concrete syntax tree and the
//! diagnostics that the tree alone can give.

mod comments;
mod errors;
pub mod kinds;
mod node;
mod render;
pub mod units;
mod version;
mod walk;

pub use comments::nested_comments;
pub use errors::{reserved_word_as_name, syntax_diagnostics, syntax_error_diagnostics};
pub use kinds::{field, kind, token};
pub use node::{Field, NodeExt};
pub use render::render_tree;
pub use version::{MdlVersion, declared_version};
pub use walk::{
    children_with_fields, import_insertion, preorder, preorder_from, preorder_with_ancestors,
};

use tree_sitter::{Node, Parser, Tree};

use crate::db::Db;
use crate::input::SourceFile;

/// Parses a whole module (or `package.pkg` file).
pub fn parse(text: &str) -> Tree {
    parse_incrementally(text, None)
}

/// Reparses `text`, reusing the unchanged parts of `old_tree`, which must
/// already have been told of the edits with [`Tree::edit`].
pub fn parse_incrementally(text: &str, old_tree: Option<&Tree>) -> Tree {
    // A file is parsed once and then each of its units alone, thousands of
    // small parses: one parser per thread saves setting one up each time.
    thread_local! {
        static PARSER: std::cell::RefCell<Parser> = std::cell::RefCell::new(mdl_parser());
    }
    PARSER.with_borrow_mut(|parser| {
        parser
            .parse(text, old_tree)
            .expect("parsing without a timeout or cancellation flag always yields a tree")
    })
}

fn mdl_parser() -> Parser {
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_mdl::LANGUAGE.into())
        .expect("the MDL grammar's ABI matches the tree-sitter library");
    parser
}

/// The syntax tree of a file's current text.
#[derive(Clone)]
pub struct ParsedFile {
    pub tree: Tree,
}

impl ParsedFile {
    pub fn of(text: &str) -> Self {
        ParsedFile { tree: parse(text) }
    }
}

impl std::fmt::Debug for ParsedFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ParsedFile({})", self.tree.root_node().node_kind())
    }
}

// A tree stands for its text, which is an input of its own: comparing two
// trees is never needed, so every new tree counts as a change.
impl PartialEq for ParsedFile {
    fn eq(&self, _other: &Self) -> bool {
        false
    }
}

/// The nodes from `root` down to `node`, both included, outermost first.
/// Found from the top, one child a level: `Node::parent` searches down
/// from the root itself, so walking up with it costs the square of the
/// depth, minutes on generated input nested 100,000 deep.
pub fn ancestors<'tree>(root: Node<'tree>, node: Node<'tree>) -> Vec<Node<'tree>> {
    let mut path = vec![root];
    let mut current = root;
    while current.id() != node.id() {
        match current.child_with_descendant(node) {
            Some(child) if child.id() != current.id() => {
                path.push(child);
                current = child;
            }
            _ => break,
        }
    }
    path
}

/// The syntax tree of a file.
pub fn parse_file(db: &dyn Db, file: SourceFile) -> &ParsedFile {
    file.syntax(db)
}

/// The module's declared version, memoized: most checks depend on it.
#[salsa::tracked]
pub fn file_version(db: &dyn Db, file: SourceFile) -> Option<MdlVersion> {
    declared_version(&parse_file(db, file).tree, file.text(db))
}
