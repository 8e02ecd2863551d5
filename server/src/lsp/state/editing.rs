//! Answers that help write: completion and its resolution, signature
//! help, formatting and code actions (the analysis' quick fixes).

use std::collections::HashMap;

use mdl_analysis::ide::SymbolKind as AnalysisSymbolKind;
use tower_lsp_server::ls_types::*;

use super::State;
use crate::lsp::positions::{self, Encoding};

impl State {
    /// The analysis' candidates in its order (those of the expected type
    /// first), kept by `sortText`: named arguments, then by relevance.
    /// Snippets are plain text for clients without snippet support;
    /// declarations carry `data` for `completionItem/resolve`.
    pub fn completion(&self, uri: &Uri, position: Position) -> Option<Vec<CompletionItem>> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        use mdl_analysis::ide::completion::CompletionKind as Kind;
        Some(
            self.host
                .completions(file, offset)
                .into_iter()
                .enumerate()
                .map(|(index, entry)| {
                    let tier = match entry.kind {
                        Kind::NamedArgument => 0,
                        _ => 3 - entry.relevance.min(2),
                    };
                    let (insert_text, insert_text_format) = match &entry.insert_text {
                        Some(snippet) if self.completion_snippets => {
                            (Some(snippet.clone()), Some(InsertTextFormat::SNIPPET))
                        }
                        Some(snippet) => (
                            Some(mdl_analysis::ide::completion::plain_text(snippet)),
                            Some(InsertTextFormat::PLAIN_TEXT),
                        ),
                        None => (None, None),
                    };
                    CompletionItem {
                        label: entry.label.clone(),
                        kind: Some(match &entry.kind {
                            Kind::Symbol(kind) => completion_kind(kind),
                            Kind::Member => CompletionItemKind::FIELD,
                            Kind::Keyword => CompletionItemKind::KEYWORD,
                            Kind::NamedArgument => CompletionItemKind::FIELD,
                            Kind::Package => CompletionItemKind::FOLDER,
                            Kind::Module => CompletionItemKind::MODULE,
                            Kind::Snippet => CompletionItemKind::SNIPPET,
                        }),
                        detail: entry.detail.clone().or_else(|| match &entry.kind {
                            Kind::Symbol(kind) => Some(describe_kind(kind).to_string()),
                            _ => None,
                        }),
                        sort_text: Some(format!("{tier}{index:05}")),
                        insert_text,
                        insert_text_format,
                        data: entry.declaration.as_ref().map(|declaration| {
                            serde_json::json!({
                                "module": declaration.module,
                                "name": declaration.name,
                                "overload": declaration.overload,
                            })
                        }),
                        ..Default::default()
                    }
                })
                .collect(),
        )
    }

    /// `completionItem/resolve`: the signature or type as `detail`, and
    /// what the declaration's display name and description annotations say
    /// as markdown `documentation`.
    pub fn resolve_completion(&self, mut item: CompletionItem) -> CompletionItem {
        let declaration = item.data.as_ref().and_then(|data| {
            Some(mdl_analysis::ide::completion::CompletionDeclaration {
                module: data.get("module")?.as_str()?.to_string(),
                name: data.get("name")?.as_str()?.to_string(),
                overload: usize::try_from(data.get("overload")?.as_u64()?).ok()?,
            })
        });
        if let Some(details) = declaration.and_then(|d| self.host.resolve_completion(&d)) {
            if details.detail.is_some() {
                item.detail = details.detail;
            }
            if let Some(documentation) = details.documentation {
                item.documentation = Some(Documentation::MarkupContent(MarkupContent {
                    kind: MarkupKind::Markdown,
                    value: documentation,
                }));
            }
        }
        item
    }

    pub fn signature_help(&self, uri: &Uri, position: Position) -> Option<SignatureHelp> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        let help = self.host.signature_help(file, offset)?;
        let offsets = |label: &str, range: &std::ops::Range<usize>| -> [u32; 2] {
            // Parameter offsets within the label in the negotiated units.
            let units = |text: &str| match self.encoding() {
                Encoding::Utf8 => text.len() as u32,
                Encoding::Utf16 => text.encode_utf16().count() as u32,
            };
            [units(&label[..range.start]), units(&label[..range.end])]
        };
        Some(SignatureHelp {
            signatures: help
                .signatures
                .iter()
                .map(|(label, parameters)| SignatureInformation {
                    label: label.clone(),
                    documentation: None,
                    parameters: Some(
                        parameters
                            .iter()
                            .map(|range| ParameterInformation {
                                label: ParameterLabel::LabelOffsets(offsets(label, range)),
                                documentation: None,
                            })
                            .collect(),
                    ),
                    active_parameter: None,
                })
                .collect(),
            active_signature: Some(help.active_signature as u32),
            active_parameter: help.active_parameter.map(|p| p as u32),
        })
    }

    /// `textDocument/formatting` and `rangeFormatting`: the formatter's
    /// edits (every changed line its own), or why the document cannot be
    /// formatted (a syntax error, with its line and column). Read-only
    /// documents are not formatted.
    pub fn formatting(
        &self,
        uri: &Uri,
        range: Option<Range>,
    ) -> Result<Option<Vec<TextEdit>>, String> {
        let Some(file) = self.file_of(uri) else {
            return Ok(None);
        };
        if self.is_read_only(file) {
            return Ok(None);
        }
        let text = self.lines(file);
        let encoding = self.encoding();
        let bytes = range.map(|range| {
            positions::offset(text, range.start, encoding)
                ..positions::offset(text, range.end, encoding)
        });
        let edits = self
            .host
            .format_edits(file, bytes)
            .map_err(|error| format!("the document cannot be formatted: {error}"))?;
        Ok(Some(
            edits
                .into_iter()
                .map(|(range, replacement)| {
                    TextEdit::new(positions::range(text, &range, encoding), replacement)
                })
                .collect(),
        ))
    }

    /// Quick fixes for the diagnostics in the request: the import of a
    /// module named but not imported, a `using` import for an unknown
    /// name that a module exports, and a missing version line.
    pub fn code_actions(
        &self,
        uri: &Uri,
        range: Range,
        context: &CodeActionContext,
    ) -> CodeActionResponse {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let text = self.lines(file);
        let encoding = self.encoding();
        // A fix's edits in LSP terms.
        let edit_of = |fix: &mdl_analysis::diagnostic::Fix| WorkspaceEdit {
            changes: Some(HashMap::from([(
                uri.clone(),
                fix.edits
                    .iter()
                    .map(|(range, text_to_write)| {
                        TextEdit::new(
                            positions::range(text, range, encoding),
                            text_to_write.clone(),
                        )
                    })
                    .collect(),
            )])),
            ..Default::default()
        };
        let mut actions = Vec::new();
        for diagnostic in &context.diagnostics {
            let code = match &diagnostic.code {
                Some(NumberOrString::String(code)) => code.as_str(),
                _ => continue,
            };
            let start = positions::offset(text, diagnostic.range.start, encoding);
            let end = positions::offset(text, diagnostic.range.end, encoding);
            for fix in self.host.fixes(file, code, start..end) {
                actions.push(CodeActionOrCommand::CodeAction(CodeAction {
                    title: fix.title.clone(),
                    kind: Some(CodeActionKind::QUICKFIX),
                    diagnostics: Some(vec![diagnostic.clone()]),
                    edit: Some(edit_of(&fix)),
                    is_preferred: Some(true),
                    ..Default::default()
                }));
            }
        }
        // One fix of all a code's diagnostics at once, for each code asked
        // about that has one (all unused imports removed).
        let codes: std::collections::BTreeSet<&str> = context
            .diagnostics
            .iter()
            .filter_map(|diagnostic| match &diagnostic.code {
                Some(NumberOrString::String(code)) => Some(code.as_str()),
                _ => None,
            })
            .collect();
        for code in codes {
            if let Some(fix) = self.host.fix_all(file, code) {
                actions.push(CodeActionOrCommand::CodeAction(CodeAction {
                    title: fix.title.clone(),
                    kind: Some(CodeActionKind::QUICKFIX),
                    edit: Some(edit_of(&fix)),
                    ..Default::default()
                }));
            }
        }
        // A refactoring at the cursor: the positional arguments of the call
        // there become named ones (section 12).
        let at = positions::offset(text, range.start, encoding);
        let positional = self.host.positional_arguments(file, at);
        if !positional.is_empty() {
            let edits: Vec<TextEdit> = positional
                .iter()
                .map(|(argument, name)| {
                    let at = positions::position(text, argument.start, encoding);
                    TextEdit::new(Range::new(at, at), format!("{name}: "))
                })
                .collect();
            actions.push(CodeActionOrCommand::CodeAction(CodeAction {
                title: "Name the positional arguments".to_string(),
                kind: Some(CodeActionKind::REFACTOR_REWRITE),
                edit: Some(WorkspaceEdit {
                    changes: Some(HashMap::from([(uri.clone(), edits)])),
                    ..Default::default()
                }),
                ..Default::default()
            }));
        }
        actions
    }
}

pub(super) fn completion_kind(kind: &AnalysisSymbolKind) -> CompletionItemKind {
    use mdl_analysis::ide::ItemKind;
    use mdl_analysis::ide::LocalKind;
    match kind {
        AnalysisSymbolKind::Local(LocalKind::Parameter | LocalKind::Variable) => {
            CompletionItemKind::VARIABLE
        }
        AnalysisSymbolKind::Local(LocalKind::Constant) => CompletionItemKind::CONSTANT,
        AnalysisSymbolKind::Local(LocalKind::Type) => CompletionItemKind::STRUCT,
        AnalysisSymbolKind::Local(LocalKind::EnumValue) => CompletionItemKind::ENUM_MEMBER,
        AnalysisSymbolKind::Local(LocalKind::SizeIdentifier) => CompletionItemKind::VARIABLE,
        AnalysisSymbolKind::Item(ItemKind::Function | ItemKind::Variant) => {
            CompletionItemKind::FUNCTION
        }
        AnalysisSymbolKind::Item(ItemKind::Struct | ItemKind::Typedef) => {
            CompletionItemKind::STRUCT
        }
        AnalysisSymbolKind::Item(ItemKind::Enum) => CompletionItemKind::ENUM,
        AnalysisSymbolKind::Item(ItemKind::EnumValue) => CompletionItemKind::ENUM_MEMBER,
        AnalysisSymbolKind::Item(ItemKind::Constant) => CompletionItemKind::CONSTANT,
        AnalysisSymbolKind::Item(_) | AnalysisSymbolKind::External => CompletionItemKind::TEXT,
    }
}

pub(super) fn describe_kind(kind: &AnalysisSymbolKind) -> &'static str {
    match kind {
        AnalysisSymbolKind::Local(local) => {
            use mdl_analysis::ide::LocalKind;
            match local {
                LocalKind::Variable => "local variable",
                LocalKind::Constant => "local constant",
                LocalKind::Parameter => "parameter",
                LocalKind::SizeIdentifier => {
                    "array size of a size-deferred parameter (section 12.5)"
                }
                LocalKind::Type => "local type",
                LocalKind::EnumValue => "enum value of a local enum",
            }
        }
        AnalysisSymbolKind::Item(item) => item.describe(),
        AnalysisSymbolKind::External => "declaration of a standard module",
    }
}
