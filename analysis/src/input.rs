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

/// A file that MDL references as a resource (a texture, light profile,
/// BSDF measurement or thumbnail, sections 2.3-2.5): its size and its
/// first bytes, which are enough to tell its format and check its header.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ResourceFile {
    pub size: u64,
    pub head: Vec<u8>,
}

/// How many leading bytes of a resource file hosts hand over.
pub const RESOURCE_HEAD_BYTES: usize = 64 * 1024;

/// The search roots in priority order, as the host lists them, and the
/// resource files below each (by canonical path, index for index with the
/// roots; the standard root has none).
#[salsa::input(debug)]
pub struct Workspace {
    #[returns(ref)]
    pub roots: Vec<SearchRoot>,
    #[returns(ref)]
    pub resources: Vec<BTreeMap<String, ResourceFile>>,
}
