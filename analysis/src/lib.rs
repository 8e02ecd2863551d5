//! The MDL semantic engine.
//!
//! The analysis does no I/O: its host hands it file texts and the listing
//! of the files on the search paths ([`AnalysisHost`]), and gets answers in
//! files and byte offsets. Everything is computed on demand and memoized by
//! salsa, so after an edit only what depends on it is recomputed.

pub mod archive;
pub mod check;
pub mod db;
pub mod diagnostic;
mod diagnostic_hint;
pub mod format;
pub mod hir;
mod host;
pub mod ide;
pub mod input;
pub mod line_index;
pub mod modules;
pub mod program;
mod symbol_kinds;
pub mod syntax;
pub mod types;

pub use db::ExecutionLog;
pub use diagnostic::{Diagnostic, Related, Severity};
pub use host::{AnalysisHost, ArchiveListing, FileId, FileLocation};
