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

/// A quick fix of a diagnostic: a title and the edits of the file, each a
/// byte range of its text and the text that replaces it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fix {
    pub title: String,
    pub edits: Vec<(Range<usize>, String)>,
}

impl Fix {
    pub(crate) fn insert(title: String, at: usize, text: String) -> Fix {
        Fix {
            title,
            edits: vec![(at..at, text)],
        }
    }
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
    /// Set while the place is the name of item `index` of `file` whose
    /// range is not known yet: the per-declaration analyses read no other
    /// declaration's position, and the file-level results fill it in.
    pub(crate) item_name: Option<usize>,
}

impl Diagnostic {
    pub fn error(code: &'static str, range: Range<usize>, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, code, range, message)
    }

    pub fn warning(code: &'static str, range: Range<usize>, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, code, range, message)
    }

    /// A hint: editors show it faintly, and `mdl-lsp check` does not
    /// print it.
    pub fn hint(code: &'static str, range: Range<usize>, message: impl Into<String>) -> Self {
        Self::new(Severity::Hint, code, range, message)
    }

    /// Whether the diagnostic marks code that can go without changing the
    /// module (an unused import, variable or parameter): the server tags it
    /// `DiagnosticTag::UNNECESSARY`, which editors show faded.
    pub fn is_unnecessary(&self) -> bool {
        matches!(
            self.code,
            "unused-import" | "unused-variable" | "unused-parameter"
        )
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
            item_name: None,
        });
        self
    }

    /// Points at the name of item `index` of `file`; the range is filled in
    /// by [`Diagnostic::locate`].
    pub(crate) fn with_related_item(
        mut self,
        file: SourceFile,
        index: usize,
        message: impl Into<String>,
    ) -> Self {
        self.related.push(Related {
            file,
            range: 0..0,
            message: message.into(),
            item_name: Some(index),
        });
        self
    }

    /// Turns a diagnostic of a unit of `file` that starts at `start` into
    /// one of the file: its own ranges and those of related places in the
    /// unit move by `start`, and item names get their ranges.
    pub(crate) fn locate(
        mut self,
        file: SourceFile,
        start: usize,
        item_name_range: impl Fn(SourceFile, usize) -> Range<usize>,
    ) -> Self {
        self.range = self.range.start + start..self.range.end + start;
        for related in &mut self.related {
            match related.item_name.take() {
                Some(index) => related.range = item_name_range(related.file, index),
                None if related.file == file => {
                    related.range = related.range.start + start..related.range.end + start
                }
                None => {}
            }
        }
        self
    }
}
