//! Diagnostics as plain data: the analysis never formats them for display.

use std::ops::Range;

/// How serious a diagnostic is, in the terms of the LSP specification.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    Error,
    Warning,
    Information,
    Hint,
}

/// One finding about a source file, located by byte offsets into its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// A stable identifier, documented in `docs/diagnostics.md`.
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    /// Byte range of the offending text; empty for a missing token.
    pub range: Range<usize>,
}
