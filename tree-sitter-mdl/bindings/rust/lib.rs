//! The MDL (NVIDIA Material Definition Language) grammar for [tree-sitter].
//!
//! ```
//! let mut parser = tree_sitter::Parser::new();
//! parser
//!     .set_language(&tree_sitter_mdl::LANGUAGE.into())
//!     .expect("the MDL grammar loads");
//! let tree = parser.parse("mdl 1.4;\nexport float half_of(float x) = x / 2.0;\n", None).unwrap();
//! assert!(!tree.root_node().has_error());
//! ```
//!
//! The query files live in `queries/` at the repository root: the top level
//! uses nvim-treesitter's capture names, `queries/helix/` Helix's.
//!
//! [tree-sitter]: https://tree-sitter.github.io/

use tree_sitter_language::LanguageFn;

unsafe extern "C" {
    fn tree_sitter_mdl() -> *const ();
}

/// The tree-sitter [`LanguageFn`] of the MDL grammar.
pub const LANGUAGE: LanguageFn = unsafe { LanguageFn::from_raw(tree_sitter_mdl) };

/// The content of the grammar's `node-types.json`.
pub const NODE_TYPES: &str = include_str!("../../src/node-types.json");

/// The words that section 5.6 of MDL 1.4 reserves for future use, as
/// `grammar.js` lists them. A name spelled like one of them parses as a
/// `reserved_identifier` node, or as an ERROR where no name can stand.
pub const FUTURE_RESERVED_WORDS: &[&str] = &[
    "auto",
    "catch",
    "char",
    "class",
    "const_cast",
    "delete",
    "dynamic_cast",
    "explicit",
    "extern",
    "external",
    "foreach",
    "friend",
    "goto",
    "graph",
    "half",
    "half2",
    "half2x2",
    "half2x3",
    "half2x4",
    "half3",
    "half3x2",
    "half3x3",
    "half3x4",
    "half4",
    "half4x2",
    "half4x3",
    "half4x4",
    "inline",
    "inout",
    "lambda",
    "long",
    "mutable",
    "namespace",
    "native",
    "new",
    "operator",
    "out",
    "phenomenon",
    "private",
    "protected",
    "public",
    "reinterpret_cast",
    "sampler",
    "shader",
    "short",
    "signed",
    "sizeof",
    "static",
    "static_cast",
    "technique",
    "template",
    "this",
    "throw",
    "try",
    "typeid",
    "typename",
    "union",
    "unsigned",
    "virtual",
    "void",
    "volatile",
    "wchar_t",
];

/// The words that NVIDIA's MDL compiler reserves beyond section 5.6:
/// `bool2x2` .. `bool4x4` and `int2x2` .. `int4x4`, as `grammar.js`
/// lists them (`SDK_RESERVED`). They parse like [`FUTURE_RESERVED_WORDS`].
pub const SDK_RESERVED_WORDS: &[&str] = &[
    "bool2x2", "bool2x3", "bool2x4", "bool3x2", "bool3x3", "bool3x4", "bool4x2", "bool4x3",
    "bool4x4", "int2x2", "int2x3", "int2x4", "int3x2", "int3x3", "int3x4", "int4x2", "int4x3",
    "int4x4",
];

/// Syntax highlighting, nvim-treesitter capture names.
pub const HIGHLIGHTS_QUERY: &str = include_str!("../../queries/highlights.scm");
/// Scopes, definitions and references, nvim-treesitter capture names.
pub const LOCALS_QUERY: &str = include_str!("../../queries/locals.scm");
/// Language injections, nvim-treesitter capture names.
pub const INJECTIONS_QUERY: &str = include_str!("../../queries/injections.scm");
/// Folding ranges, nvim-treesitter capture names.
pub const FOLDS_QUERY: &str = include_str!("../../queries/folds.scm");
/// Indentation, nvim-treesitter capture names.
pub const INDENTS_QUERY: &str = include_str!("../../queries/indents.scm");
/// Text objects, nvim-treesitter-textobjects capture names.
pub const TEXTOBJECTS_QUERY: &str = include_str!("../../queries/textobjects.scm");

/// The query files for Helix, which uses its own capture names.
pub mod helix {
    /// Syntax highlighting, Helix scope names.
    pub const HIGHLIGHTS_QUERY: &str = include_str!("../../queries/helix/highlights.scm");
    /// Scopes, definitions and references for Helix.
    pub const LOCALS_QUERY: &str = include_str!("../../queries/helix/locals.scm");
    /// Indentation for Helix.
    pub const INDENTS_QUERY: &str = include_str!("../../queries/helix/indents.scm");
    /// Text objects for Helix.
    pub const TEXTOBJECTS_QUERY: &str = include_str!("../../queries/helix/textobjects.scm");
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_language_loads() {
        let mut parser = tree_sitter::Parser::new();
        parser
            .set_language(&super::LANGUAGE.into())
            .expect("the MDL grammar loads");
    }
}
