//! Diagnostics as plain data: the analysis never formats them for display.

use std::ops::Range;

use crate::input::SourceFile;

/// How serious a diagnostic is, in the terms of the LSP specification.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    Error,
    Warning,
    Information,
    Hint,
}

/// One finding about a source file, located by byte offsets into its text.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Diagnostic {
    /// A stable identifier, documented in `docs/diagnostics.md`.
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    /// Byte range of the offending text; empty for a missing token.
    pub range: Range<usize>,
    /// Other places that explain this one ("first imported here").
    pub related: Vec<Related>,
}

/// A place, possibly in another file, that a diagnostic refers to.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Related {
    pub file: SourceFile,
    pub range: Range<usize>,
    pub message: String,
}

impl Diagnostic {
    pub fn error(code: &'static str, range: Range<usize>, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, code, range, message)
    }

    pub fn warning(code: &'static str, range: Range<usize>, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, code, range, message)
    }

    fn new(
        severity: Severity,
        code: &'static str,
        range: Range<usize>,
        message: impl Into<String>,
    ) -> Self {
        Diagnostic {
            code,
            severity,
            message: message.into(),
            range,
            related: Vec::new(),
        }
    }

    pub fn with_related(
        mut self,
        file: SourceFile,
        range: Range<usize>,
        message: impl Into<String>,
    ) -> Self {
        self.related.push(Related {
            file,
            range,
            message: message.into(),
        });
        self
    }
}
