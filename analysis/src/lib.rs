//! The MDL semantic engine.
//!
//! The analysis does no I/O: its host hands it file contents and gets back
//! answers in files and byte offsets. So far it has the syntax layer: parsing
//! with the tree-sitter grammar and turning the tree's errors into
//! diagnostics.

pub mod diagnostic;
pub mod syntax;

pub use diagnostic::{Diagnostic, Severity};
