//! The inputs that hosts set: file texts and the listing of the files on
//! the search paths. Everything else is computed from these.

use std::collections::BTreeMap;

use crate::syntax::ParsedFile;

/// One MDL source file (a module or a `package.pkg`): its text and the
/// syntax tree of that text. The host keeps the two in step
/// ([`crate::AnalysisHost`]), so that an edit can reuse the old tree
/// (tree-sitter's incremental parsing) instead of parsing from scratch.
#[salsa::input(debug)]
pub struct SourceFile {
    #[returns(ref)]
    pub text: String,
    #[returns(ref)]
    pub syntax: ParsedFile,
}

/// One search root: the files below it by canonical path (`/a/b/m.mdl`).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SearchRoot {
    /// How diagnostics and hosts name the root (a directory path).
    pub name: String,
    pub files: BTreeMap<String, SourceFile>,
}

/// The search roots in priority order, as the host lists them.
#[salsa::input(debug)]
pub struct Workspace {
    #[returns(ref)]
    pub roots: Vec<SearchRoot>,
}
