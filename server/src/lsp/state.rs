//! What the language server knows: the analysis with the search roots'
//! files (open documents take precedence over disk), and the answers to
//! requests in LSP terms.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

use mdl_analysis::ide::SymbolKind as AnalysisSymbolKind;
use mdl_analysis::input::ResourceFile;
use mdl_analysis::{AnalysisHost, FileId, Severity};
use tower_lsp_server::ls_types::*;

use super::positions::{self, Encoding};

mod documents;
mod preview;
mod roots;
mod token_delta;

pub struct State {
    host: AnalysisHost,
    encoding: Option<Encoding>,
    /// The search roots in priority order (computed from the next three
    /// and the environment).
    roots: Vec<PathBuf>,
    /// `initializationOptions.searchPaths` or the `mdl.searchPaths`
    /// setting.
    configured: Vec<PathBuf>,
    folders: Vec<PathBuf>,
    /// Directories of opened files that lay under no other root.
    own_directories: Vec<PathBuf>,
    /// Every known file by its file-system path, and back.
    by_path: HashMap<PathBuf, FileId>,
    paths: HashMap<FileId, PathBuf>,
    /// The open documents and their versions.
    open: BTreeMap<PathBuf, i32>,
    /// The documents written out for modules without a file (standard
    /// modules, archives' modules), with what they are.
    read_only: HashMap<FileId, String>,
    /// Where those are written.
    cache: PathBuf,
    /// The roots' listings as the disk has them, in root order.
    listings: Vec<(String, BTreeMap<String, FileId>)>,
    archives: HashMap<PathBuf, roots::LoadedArchive>,
    resources: HashMap<PathBuf, (roots::Stamp, ResourceFile)>,
    indexing: Option<roots::Indexing>,
    /// Problems to tell the client's log about, taken by the server.
    problems: Vec<String>,
    /// Where a diagnostic's code links to: a URI to which `#code` is
    /// appended (`docs/diagnostics.md`).
    diagnostics_documentation: Option<String>,
    /// The last semantic tokens sent for each document, by result id.
    semantic_results: HashMap<FileId, (String, Vec<SemanticToken>)>,
    semantic_results_made: u64,
    /// The client takes completion snippets (`snippetSupport`).
    completion_snippets: bool,
    /// The `mdl.preview.*` settings.
    preview: super::preview_window::PreviewSettings,
    /// The client shows a document link's tooltip (`tooltipSupport`).
    link_tooltips: bool,
    /// Whole texts that changes set and the analysis does not have yet:
    /// in a burst of changes that each send the whole document, only the
    /// last is parsed (`apply_pending_texts` hands them over).
    pending_texts: HashMap<FileId, String>,
}

impl Default for State {
    fn default() -> Self {
        State {
            host: AnalysisHost::default(),
            encoding: None,
            roots: Vec::new(),
            configured: Vec::new(),
            folders: Vec::new(),
            own_directories: Vec::new(),
            by_path: HashMap::new(),
            paths: HashMap::new(),
            open: BTreeMap::new(),
            read_only: HashMap::new(),
            cache: documents::cache_directory(),
            listings: Vec::new(),
            archives: HashMap::new(),
            resources: HashMap::new(),
            indexing: None,
            problems: Vec::new(),
            diagnostics_documentation: installed_diagnostics_documentation(),
            semantic_results: HashMap::new(),
            semantic_results_made: 0,
            completion_snippets: false,
            preview: Default::default(),
            link_tooltips: false,
            pending_texts: HashMap::new(),
        }
    }
}

/// The `docs/diagnostics.md` that came with the binary: installed beside
/// it (`../share/doc/mdl-lsp/`), or the source tree it was built from.
fn installed_diagnostics_documentation() -> Option<String> {
    let exe = std::env::current_exe().ok()?;
    let exe_dir = exe.parent()?;
    let candidates = [
        exe_dir.join("../share/doc/mdl-lsp/diagnostics.md"),
        exe_dir.join("../../docs/diagnostics.md"),
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../docs/diagnostics.md"
        )),
    ];
    let found = candidates.iter().find(|path| path.is_file())?;
    let found = std::fs::canonicalize(found).ok()?;
    Some(Uri::from_file_path(found)?.to_string())
}

impl State {
    fn encoding(&self) -> Encoding {
        self.encoding.unwrap_or(Encoding::Utf16)
    }

    /// Takes the settings of `initialize`: `initializationOptions`
    /// (`searchPaths`, `diagnosticsDocumentation`) and the workspace
    /// folders. The roots are listed on `initialized`.
    pub fn initialize(&mut self, params: &InitializeParams, encoding: Encoding) {
        self.encoding = Some(encoding);
        if let Some(options) = &params.initialization_options {
            self.take_settings(options);
            if let Some(base) = options
                .get("diagnosticsDocumentation")
                .and_then(|base| base.as_str())
            {
                self.diagnostics_documentation = Some(base.to_string()).filter(|b| !b.is_empty());
            }
        }
        for folder in params.workspace_folders.iter().flatten() {
            if let Some(path) = folder.uri.to_file_path() {
                self.folders.push(path.into_owned());
            }
        }
        #[allow(deprecated)]
        if let Some(path) = params.root_uri.as_ref().and_then(|uri| uri.to_file_path()) {
            self.folders.push(path.into_owned());
        }
    }

    /// `searchPaths` of a settings object (`initializationOptions`, or the
    /// `mdl` section of the configuration). Returns whether it had them.
    fn take_settings(&mut self, settings: &serde_json::Value) -> bool {
        if let Some(preview) = settings.get("preview") {
            self.preview = super::preview_window::PreviewSettings::from_settings(preview);
        }
        let Some(paths) = settings
            .get("searchPaths")
            .and_then(|paths| paths.as_array())
        else {
            return false;
        };
        self.configured = paths
            .iter()
            .filter_map(|p| p.as_str())
            .map(PathBuf::from)
            .collect();
        true
    }

    /// `workspace/didChangeConfiguration` with `{"mdl": {"searchPaths":
    /// [...]}}`, or the `mdl` section that `workspace/configuration`
    /// answered: the search paths change and every module is resolved
    /// again. Returns whether the settings held search paths.
    pub fn configure(&mut self, settings: &serde_json::Value) -> bool {
        let section = settings.get("mdl").unwrap_or(settings);
        self.take_settings(section)
    }

    /// The search roots in priority order.
    pub fn roots(&self) -> Vec<PathBuf> {
        self.roots.clone()
    }

    /// `workspace/didChangeWorkspaceFolders`; the roots are listed again
    /// by the caller.
    pub fn change_folders(&mut self, event: &WorkspaceFoldersChangeEvent) {
        for removed in &event.removed {
            if let Some(path) = removed.uri.to_file_path() {
                self.folders.retain(|folder| folder != path.as_ref());
            }
        }
        for added in &event.added {
            if let Some(path) = added.uri.to_file_path() {
                self.folders.push(path.into_owned());
            }
        }
    }

    /// Problems met since the last call, for the client's log.
    pub fn take_problems(&mut self) -> Vec<String> {
        std::mem::take(&mut self.problems)
    }

    fn path_of(uri: &Uri) -> Option<PathBuf> {
        let path = uri.to_file_path()?.into_owned();
        Some(std::fs::canonicalize(&path).unwrap_or(path))
    }

    fn file_of(&self, uri: &Uri) -> Option<FileId> {
        self.by_path.get(&Self::path_of(uri)?).copied()
    }

    /// A read-only document keeps the analysis' text; any other takes the
    /// client's text, and a new one joins the listing of its root (or has
    /// its own directory as a root, as `mdl-lsp check` does).
    pub fn open(&mut self, uri: &Uri, text: String, version: i32) {
        let Some(path) = Self::path_of(uri) else {
            return;
        };
        let known = self.by_path.get(&path).copied();
        self.open.insert(path.clone(), version);
        match known {
            Some(id) if self.is_read_only(id) => {}
            Some(id) => {
                self.host.set_file_text(id, text);
                if !self.listings_hold(id) {
                    self.publish_listings();
                }
            }
            None => {
                let id = self.host.add_file(text);
                self.by_path.insert(path.clone(), id);
                self.paths.insert(id, path.clone());
                if !self.roots.iter().any(|root| path.starts_with(root))
                    && let Some(directory) = path.parent()
                {
                    self.own_directories.push(directory.to_path_buf());
                    self.reindex();
                } else {
                    self.publish_listings();
                }
            }
        }
    }

    fn listings_hold(&self, id: FileId) -> bool {
        self.listings
            .iter()
            .any(|(_, listing)| listing.values().any(|listed| *listed == id))
    }

    pub fn change(
        &mut self,
        uri: &Uri,
        version: i32,
        changes: Vec<TextDocumentContentChangeEvent>,
    ) {
        let Some(path) = Self::path_of(uri) else {
            return;
        };
        let Some(&id) = self.by_path.get(&path) else {
            return;
        };
        self.open.insert(path, version);
        if self.is_read_only(id) {
            return;
        }
        let encoding = self.encoding();
        for change in changes {
            match (change.range, self.pending_texts.get_mut(&id)) {
                (Some(range), Some(pending)) => {
                    // A text that the burst's changes are still making has
                    // no memoized index: one for it, as it stands.
                    let index = mdl_analysis::line_index::LineIndex::new(pending);
                    let lines = positions::Lines::new(pending, &index);
                    let start = positions::offset(lines, range.start, encoding);
                    let end = positions::offset(lines, range.end, encoding).max(start);
                    pending.replace_range(start..end, &change.text);
                }
                (Some(range), None) => {
                    let lines = self.lines(id);
                    let start = positions::offset(lines, range.start, encoding);
                    let end = positions::offset(lines, range.end, encoding).max(start);
                    self.host.edit_file(id, start..end, &change.text);
                }
                (None, _) => {
                    self.pending_texts.insert(id, change.text);
                }
            }
        }
    }

    /// Hands the whole texts that changes left pending to the analysis.
    /// Everything but a change calls this first, so no answer sees an
    /// older text than the client's.
    pub fn apply_pending_texts(&mut self) {
        for (id, text) in std::mem::take(&mut self.pending_texts) {
            self.host.set_file_text(id, text);
        }
    }

    /// The document goes back to what the disk holds; one that the disk
    /// no longer has leaves the listings.
    pub fn close(&mut self, uri: &Uri) {
        let Some(path) = Self::path_of(uri) else {
            return;
        };
        self.open.remove(&path);
        let Some(&id) = self.by_path.get(&path) else {
            return;
        };
        if self.is_read_only(id) {
            return;
        }
        match std::fs::read(&path) {
            Ok(bytes) => self
                .host
                .set_file_text(id, String::from_utf8_lossy(&bytes).into_owned()),
            Err(_) => self.publish_listings(),
        }
    }

    pub fn all_diagnostics(&self) -> Vec<(Uri, Vec<Diagnostic>, Option<i32>)> {
        self.open
            .iter()
            .filter_map(|(path, version)| {
                let id = *self.by_path.get(path)?;
                let uri = Uri::from_file_path(path)?;
                if self.is_read_only(id) {
                    return Some((uri, Vec::new(), Some(*version)));
                }
                Some((uri, self.diagnostics(id), Some(*version)))
            })
            .collect()
    }

    fn diagnostics(&self, file: FileId) -> Vec<Diagnostic> {
        let text = self.lines(file);
        let encoding = self.encoding();
        self.host
            .diagnostics(file)
            .iter()
            .map(|diagnostic| Diagnostic {
                range: positions::range(text, &diagnostic.range, encoding),
                severity: Some(match diagnostic.severity {
                    Severity::Error => DiagnosticSeverity::ERROR,
                    Severity::Warning => DiagnosticSeverity::WARNING,
                    Severity::Information => DiagnosticSeverity::INFORMATION,
                    Severity::Hint => DiagnosticSeverity::HINT,
                }),
                code: Some(NumberOrString::String(diagnostic.code.to_string())),
                code_description: self.diagnostics_documentation.as_ref().and_then(|base| {
                    Some(CodeDescription {
                        href: format!("{base}#{}", diagnostic.code).parse().ok()?,
                    })
                }),
                source: Some("mdl".to_string()),
                tags: diagnostic
                    .is_unnecessary()
                    .then(|| vec![DiagnosticTag::UNNECESSARY]),
                message: diagnostic.message.clone(),
                related_information: Some(
                    diagnostic
                        .related
                        .iter()
                        .filter_map(|related| {
                            let path = self.paths.get(&related.file)?;
                            let related_text = self.lines(related.file);
                            Some(DiagnosticRelatedInformation {
                                location: Location::new(
                                    Uri::from_file_path(path)?,
                                    positions::range(related_text, &related.range, encoding),
                                ),
                                message: related.message.clone(),
                            })
                        })
                        .collect(),
                ),
                ..Default::default()
            })
            .collect()
    }

    fn offset_of(&self, file: FileId, position: Position) -> usize {
        positions::offset(self.lines(file), position, self.encoding())
    }

    /// The file's text with its line index, for position conversions.
    fn lines(&self, file: FileId) -> positions::Lines<'_> {
        positions::Lines::new(self.host.file_text(file), self.host.line_index(file))
    }

    pub fn hover(&self, uri: &Uri, position: Position) -> Option<Hover> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        let text = self.lines(file);
        if let Some(symbol) = self.host.symbol_at(file, offset) {
            let shown = match (&symbol.declaration_text, &symbol.detail) {
                (Some(declaration), _) => declaration.clone(),
                (None, Some(detail)) => format!("{}: {detail}", symbol.name),
                (None, None) => symbol.name.clone(),
            };
            let mut lines = vec![format!("```mdl\n{shown}\n```")];
            if let Some(value) = &symbol.value {
                lines.push(format!("value: `{value}`"));
            }
            lines.extend(self.host.hover_notes(file, offset));
            let section = symbol
                .declaration
                .as_ref()
                .and_then(|(declared_in, range)| {
                    self.host.spec_section(*declared_in, range.clone())
                });
            lines.push(match section {
                Some(section) => format!(
                    "{} (MDL 1.4 section {section})",
                    describe_kind(&symbol.kind)
                ),
                None => describe_kind(&symbol.kind).to_string(),
            });
            return Some(Hover {
                contents: HoverContents::Markup(MarkupContent {
                    kind: MarkupKind::Markdown,
                    value: lines.join("\n\n"),
                }),
                range: Some(positions::range(text, &symbol.range, self.encoding())),
            });
        }
        if let Some(hover) = self.field_hover(file, offset) {
            return Some(hover);
        }
        if let Some((word, range)) = self.host.word_at(file, offset)
            && let Some(section) = mdl_analysis::ide::spec_sections::builtin_type_section(&word)
        {
            return Some(Hover {
                contents: HoverContents::Markup(MarkupContent {
                    kind: MarkupKind::Markdown,
                    value: format!(
                        "```mdl\n{word}\n```\n\nbuilt-in type (MDL 1.4 section {section})"
                    ),
                }),
                range: Some(positions::range(text, &range, self.encoding())),
            });
        }
        let ty = self.host.type_at(file, offset)?;
        Some(Hover {
            contents: HoverContents::Markup(MarkupContent {
                kind: MarkupKind::Markdown,
                value: format!("```mdl\n{ty}\n```"),
            }),
            range: None,
        })
    }

    /// A struct field where it is declared or selected (`value.field`),
    /// or a vector component.
    fn field_hover(&self, file: FileId, offset: usize) -> Option<Hover> {
        let field = self.host.field_hover(file, offset)?;
        let text = self.lines(file);
        Some(Hover {
            contents: HoverContents::Markup(MarkupContent {
                kind: MarkupKind::Markdown,
                value: format!("```mdl\n{}\n```\n\n{}", field.shown, field.note),
            }),
            range: Some(positions::range(text, &field.range, self.encoding())),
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

    /// Where the name under the cursor is defined: for a function declared
    /// by a prototype first (section 12), the declaration with the body.
    pub fn definition(&self, uri: &Uri, position: Position) -> Option<Location> {
        let (declared_in, range) = self.declared_at(uri, position)?;
        let range = match self.host.function_declarations(declared_in, range.clone()) {
            Some((_, Some(with_body))) => with_body,
            _ => range,
        };
        self.location(declared_in, &range)
    }

    /// Where the name under the cursor is first declared: for a function,
    /// its first declaration (a prototype, if it has one).
    pub fn declaration(&self, uri: &Uri, position: Position) -> Option<Location> {
        let (declared_in, range) = self.declared_at(uri, position)?;
        let range = match self.host.function_declarations(declared_in, range.clone()) {
            Some((first, _)) => first,
            None => range,
        };
        self.location(declared_in, &range)
    }

    fn declared_at(
        &self,
        uri: &Uri,
        position: Position,
    ) -> Option<(FileId, std::ops::Range<usize>)> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        self.host.symbol_at(file, offset)?.declaration
    }

    /// What the client declared it shows: `snippetSupport` for completion
    /// items, `tooltipSupport` for document links.
    pub fn take_client_capabilities(&mut self, capabilities: &ClientCapabilities) {
        self.completion_snippets = capabilities
            .text_document
            .as_ref()
            .and_then(|document| document.completion.as_ref())
            .and_then(|completion| completion.completion_item.as_ref())
            .and_then(|item| item.snippet_support)
            .unwrap_or(false);
        self.link_tooltips = capabilities
            .text_document
            .as_ref()
            .and_then(|document| document.document_link.as_ref())
            .and_then(|links| links.tooltip_support)
            .unwrap_or(false);
    }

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

    fn location(&self, file: FileId, range: &std::ops::Range<usize>) -> Option<Location> {
        let path = self.paths.get(&file)?;
        Some(Location::new(
            Uri::from_file_path(path)?,
            positions::range(self.lines(file), range, self.encoding()),
        ))
    }

    pub fn references(
        &self,
        uri: &Uri,
        position: Position,
        include_declaration: bool,
    ) -> Vec<Location> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let offset = self.offset_of(file, position);
        let declaration = self
            .host
            .symbol_at(file, offset)
            .and_then(|symbol| symbol.declaration);
        self.host
            .references(file, offset)
            .into_iter()
            .filter(|(in_file, range)| {
                include_declaration
                    || declaration
                        .as_ref()
                        .is_none_or(|(declared, at)| declared != in_file || at != range)
            })
            .filter_map(|(in_file, range)| self.location(in_file, &range))
            .collect()
    }

    pub fn highlights(&self, uri: &Uri, position: Position) -> Vec<DocumentHighlight> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let offset = self.offset_of(file, position);
        let text = self.lines(file);
        self.host
            .references(file, offset)
            .into_iter()
            .filter(|(in_file, _)| *in_file == file)
            .map(|(_, range)| DocumentHighlight {
                range: positions::range(text, &range, self.encoding()),
                kind: None,
            })
            .collect()
    }

    pub fn prepare_rename(&self, uri: &Uri, position: Position) -> Option<Range> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        let range = self.host.rename_range(file, offset)?;
        Some(positions::range(self.lines(file), &range, self.encoding()))
    }

    pub fn rename(
        &self,
        uri: &Uri,
        position: Position,
        new_name: &str,
    ) -> Result<WorkspaceEdit, String> {
        let file = self.file_of(uri).ok_or("the document is not known")?;
        let offset = self.offset_of(file, position);
        let edits = self.host.rename(file, offset, new_name)?;
        let mut changes: HashMap<Uri, Vec<TextEdit>> = HashMap::new();
        for (in_file, range) in edits {
            if let Some(what) = self.read_only.get(&in_file) {
                return Err(format!(
                    "the name is declared in {what}, which cannot be edited"
                ));
            }
            let location = self
                .location(in_file, &range)
                .ok_or("a declaration to rename lies in a file without a path")?;
            changes
                .entry(location.uri)
                .or_default()
                .push(TextEdit::new(location.range, new_name.to_string()));
        }
        Ok(WorkspaceEdit {
            changes: Some(changes),
            ..Default::default()
        })
    }

    /// Blocks, lists and annotation blocks that span lines, and runs of
    /// comment lines.
    pub fn folding_ranges(&self, uri: &Uri) -> Option<Vec<FoldingRange>> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let mut ranges = Vec::new();
        for fold in self.host.folds(file) {
            let start = positions::position(text, fold.range.start, encoding);
            let end = positions::position(text, fold.range.end, encoding);
            if end.line > start.line {
                ranges.push(FoldingRange {
                    start_line: start.line,
                    end_line: end.line,
                    kind: fold.comment.then_some(FoldingRangeKind::Comment),
                    ..Default::default()
                });
            }
        }
        Some(ranges)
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

    /// The semantic tokens of the document (or of a range of it), encoded
    /// relative to each other as LSP wants them.
    pub fn semantic_tokens(&self, uri: &Uri, range: Option<Range>) -> Option<SemanticTokens> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let (from, to) = match range {
            Some(range) => (
                positions::offset(text, range.start, encoding),
                positions::offset(text, range.end, encoding),
            ),
            None => (0, text.len()),
        };
        let mut data = Vec::new();
        let (mut previous_line, mut previous_start) = (0, 0);
        for token in self.host.semantic_tokens(file) {
            if token.range.start < from || token.range.end > to {
                continue;
            }
            let start = positions::position(text, token.range.start, encoding);
            let end = positions::position(text, token.range.end, encoding);
            if end.line != start.line {
                continue;
            }
            let delta_line = start.line - previous_line;
            let delta_start = if delta_line == 0 {
                start.character - previous_start
            } else {
                start.character
            };
            data.push(SemanticToken {
                delta_line,
                delta_start,
                length: end.character - start.character,
                token_type: mdl_analysis::ide::semantic::TokenKind::ALL
                    .iter()
                    .position(|kind| *kind == token.kind)
                    .unwrap_or(0) as u32,
                token_modifiers_bitset: token.modifiers,
            });
            previous_line = start.line;
            previous_start = start.character;
        }
        Some(SemanticTokens {
            result_id: None,
            data,
        })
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

    pub fn type_definition(&self, uri: &Uri, position: Position) -> Option<Location> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        let (declared_in, range) = self.host.type_definition(file, offset)?;
        self.location(declared_in, &range)
    }

    /// For each position, the syntax nodes around it, innermost first.
    pub fn selection_ranges(
        &self,
        uri: &Uri,
        positions: &[Position],
    ) -> Option<Vec<SelectionRange>> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        Some(
            positions
                .iter()
                .map(|position| {
                    let offset = positions::offset(text, *position, encoding);
                    let ranges = self.host.selection_ranges(file, offset);
                    let mut selection: Option<SelectionRange> = None;
                    for range in ranges.into_iter().rev() {
                        selection = Some(SelectionRange {
                            range: positions::range(text, &range, encoding),
                            parent: selection.map(Box::new),
                        });
                    }
                    selection.unwrap_or(SelectionRange {
                        range: Range::new(*position, *position),
                        parent: None,
                    })
                })
                .collect(),
        )
    }

    /// A "Preview material" lens on every material definition.
    pub fn code_lenses(&self, uri: &Uri) -> Vec<CodeLens> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let text = self.lines(file);
        let encoding = self.encoding();
        self.host
            .outline(file)
            .into_iter()
            .filter(|entry| entry.material)
            .map(|entry| CodeLens {
                range: positions::range(text, &entry.name_range, encoding),
                command: Some(Command {
                    title: "Preview material".to_string(),
                    command: super::PREVIEW_COMMAND.to_string(),
                    arguments: Some(vec![
                        serde_json::Value::String(uri.to_string()),
                        serde_json::Value::String(entry.name.clone()),
                    ]),
                }),
                data: None,
            })
            .collect()
    }

    /// The parameter names of positional arguments, the sizes calls bind
    /// to size-deferred arrays, and the types of `auto` variables.
    pub fn inlay_hints(&self, uri: &Uri, range: Range) -> Option<Vec<InlayHint>> {
        use mdl_analysis::ide::inlay_hints::InlayHintKind as Kind;
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let bytes = positions::offset(text, range.start, encoding)
            ..positions::offset(text, range.end, encoding);
        Some(
            self.host
                .inlay_hints(file, bytes)
                .into_iter()
                .map(|hint| {
                    let before = hint.before;
                    InlayHint {
                        position: positions::position(text, hint.offset, encoding),
                        label: InlayHintLabel::String(hint.label),
                        kind: Some(match hint.kind {
                            Kind::Parameter => InlayHintKind::PARAMETER,
                            Kind::Type => InlayHintKind::TYPE,
                        }),
                        text_edits: None,
                        tooltip: None,
                        padding_left: (!before && hint.kind == Kind::Parameter).then_some(true),
                        padding_right: before.then_some(true),
                        data: None,
                    }
                })
                .collect(),
        )
    }

    #[allow(deprecated)]
    pub fn workspace_symbols(&self, query: &str) -> Vec<SymbolInformation> {
        self.host
            .workspace_symbols(query)
            .into_iter()
            .filter_map(|symbol| {
                Some(SymbolInformation {
                    kind: symbol_kind(symbol.kind),
                    tags: None,
                    deprecated: None,
                    location: self.location(symbol.file, &symbol.name_range)?,
                    name: symbol.name,
                    container_name: None,
                })
            })
            .collect()
    }

    /// The open documents' paths and texts, as the editor has them.
    pub fn open_documents(&self) -> Vec<(PathBuf, String)> {
        self.open
            .keys()
            .filter_map(|path| {
                let file = self.by_path.get(path)?;
                Some((path.clone(), self.host.file_text(*file).to_string()))
            })
            .collect()
    }

    /// An open document's path and text, as the editor has it.
    pub fn open_document(&self, uri: &Uri) -> Option<(PathBuf, String)> {
        let path = Self::path_of(uri)?;
        if !self.open.contains_key(&path) {
            return None;
        }
        let file = self.by_path.get(&path)?;
        Some((path, self.host.file_text(*file).to_string()))
    }

    /// The `mdl.preview.*` settings.
    pub fn preview_settings(&self) -> super::preview_window::PreviewSettings {
        self.preview.clone()
    }

    /// The file-system path of a document the server knows.
    pub fn document_path(&self, uri: &Uri) -> Option<PathBuf> {
        self.file_of(uri)?;
        Self::path_of(uri)
    }

    /// `mdl/syntaxTree`: the document's syntax tree as text.
    pub fn syntax_tree_text(&self, uri: &Uri) -> Option<String> {
        self.file_of(uri)
            .map(|file| self.host.syntax_tree_text(file))
    }

    /// `color(r, g, b)` and `color(v)` with number literals: a swatch and a
    /// picker in the editor.
    pub fn colors(&self, uri: &Uri) -> Vec<ColorInformation> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let text = self.lines(file);
        let encoding = self.encoding();
        self.host
            .color_literals(file)
            .into_iter()
            .map(|(range, [red, green, blue])| ColorInformation {
                range: positions::range(text, &range, encoding),
                color: Color {
                    red: red.clamp(0.0, 1.0),
                    green: green.clamp(0.0, 1.0),
                    blue: blue.clamp(0.0, 1.0),
                    alpha: 1.0,
                },
            })
            .collect()
    }

    /// Import paths open the imported module; resource paths (textures,
    /// light profiles, measurements) open the file.
    pub fn links(&self, uri: &Uri) -> Vec<DocumentLink> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let text = self.lines(file);
        let encoding = self.encoding();
        let mut links = Vec::new();
        for (range, target) in self.host.import_targets(file) {
            if let Some(path) = self.paths.get(&target)
                && let Some(target) = Uri::from_file_path(path)
            {
                links.push(DocumentLink {
                    range: positions::range(text, &range, encoding),
                    target: Some(target),
                    tooltip: self.link_tooltips.then(|| path.display().to_string()),
                    data: None,
                });
            }
        }
        for (range, root, canonical) in self.host.resource_targets(file) {
            let Some(root) = root.checked_sub(1).and_then(|index| self.roots.get(index)) else {
                continue;
            };
            let path = root.join(canonical.trim_start_matches('/'));
            if let Some(target) = Uri::from_file_path(&path) {
                links.push(DocumentLink {
                    range: positions::range(text, &range, encoding),
                    target: Some(target),
                    tooltip: self.link_tooltips.then(|| path.display().to_string()),
                    data: None,
                });
            }
        }
        links
    }

    /// The modules on the search paths, in path order, for the workspace
    /// diagnostics (the read-only documents left out).
    pub fn workspace_modules(&self) -> Vec<PathBuf> {
        let mut modules: Vec<PathBuf> = self
            .by_path
            .iter()
            .filter(|(_, id)| !self.is_read_only(**id))
            .map(|(path, _)| path.clone())
            .collect();
        modules.sort();
        modules
    }

    /// A module's diagnostics, with its version when it is open.
    pub fn module_diagnostics(
        &self,
        path: &PathBuf,
    ) -> Option<(Uri, Option<i32>, Vec<Diagnostic>)> {
        let id = *self.by_path.get(path)?;
        let uri = Uri::from_file_path(path)?;
        Some((uri, self.open.get(path).copied(), self.diagnostics(id)))
    }

    pub fn document_diagnostics(&self, uri: &Uri) -> Vec<Diagnostic> {
        self.file_of(uri)
            .map(|file| self.diagnostics(file))
            .unwrap_or_default()
    }

    #[allow(deprecated)]
    pub fn document_symbols(&self, uri: &Uri) -> Option<Vec<DocumentSymbol>> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let outline = self.host.outline(file);
        let mut symbols: Vec<DocumentSymbol> = Vec::new();
        // Index of each item's symbol among the top-level ones.
        let mut top_level: HashMap<usize, usize> = HashMap::new();
        for (index, item) in outline.iter().enumerate() {
            let (range, name_range) = (&item.range, &item.name_range);
            let is_material = item.material;
            let fields = (item.kind == mdl_analysis::hir::ItemKind::Struct)
                .then(|| self.struct_fields(file, range))
                .filter(|fields| !fields.is_empty());
            let symbol = DocumentSymbol {
                name: item.name.clone(),
                detail: Some(if is_material {
                    "material".to_string()
                } else {
                    item.kind.describe().to_string()
                }),
                kind: if is_material {
                    SymbolKind::OBJECT
                } else {
                    symbol_kind(item.kind)
                },
                tags: None,
                deprecated: None,
                range: positions::range(text, range, encoding),
                selection_range: positions::range(text, name_range, encoding),
                children: fields,
            };
            match item.parent.and_then(|parent| top_level.get(&parent)) {
                Some(&parent) => symbols[parent]
                    .children
                    .get_or_insert_with(Vec::new)
                    .push(symbol),
                None => {
                    top_level.insert(index, symbols.len());
                    symbols.push(symbol);
                }
            }
        }
        Some(symbols)
    }
}

impl State {
    /// The fields of the struct declared at `range`, as symbols with their
    /// types.
    #[allow(deprecated)]
    fn struct_fields(&self, file: FileId, range: &std::ops::Range<usize>) -> Vec<DocumentSymbol> {
        let text = self.lines(file);
        let encoding = self.encoding();
        self.host
            .struct_fields(file, range.clone())
            .into_iter()
            .map(|field| DocumentSymbol {
                name: field.name,
                detail: Some(field.ty),
                kind: SymbolKind::FIELD,
                tags: None,
                deprecated: None,
                range: positions::range(text, &field.range, encoding),
                selection_range: positions::range(text, &field.name_range, encoding),
                children: None,
            })
            .collect()
    }
}

/// The token types and modifiers the server's semantic tokens use.
pub fn semantic_legend() -> SemanticTokensLegend {
    use mdl_analysis::ide::semantic::{MODIFIER_NAMES, TokenKind};
    SemanticTokensLegend {
        token_types: TokenKind::ALL
            .iter()
            .map(|kind| SemanticTokenType::new(kind.name()))
            .collect(),
        token_modifiers: MODIFIER_NAMES
            .iter()
            .map(|name| SemanticTokenModifier::new(name))
            .collect(),
    }
}

/// A colour written back as `color(r, g, b)`.
pub fn color_presentations(color: Color, range: Range) -> Vec<ColorPresentation> {
    let number = |v: f32| {
        let text = format!("{:.3}", v);
        let text = text.trim_end_matches('0');
        if text.ends_with('.') {
            format!("{text}0")
        } else {
            text.to_string()
        }
    };
    let label = if color.red == color.green && color.green == color.blue {
        format!("color({})", number(color.red))
    } else {
        format!(
            "color({}, {}, {})",
            number(color.red),
            number(color.green),
            number(color.blue)
        )
    };
    vec![ColorPresentation {
        label: label.clone(),
        text_edit: Some(TextEdit::new(range, label)),
        additional_text_edits: None,
    }]
}

fn symbol_kind(kind: mdl_analysis::hir::ItemKind) -> SymbolKind {
    use mdl_analysis::hir::ItemKind;
    match kind {
        ItemKind::Function | ItemKind::Variant => SymbolKind::FUNCTION,
        ItemKind::Struct => SymbolKind::STRUCT,
        ItemKind::Enum => SymbolKind::ENUM,
        ItemKind::EnumValue => SymbolKind::ENUM_MEMBER,
        ItemKind::Typedef => SymbolKind::TYPE_PARAMETER,
        ItemKind::Constant => SymbolKind::CONSTANT,
        ItemKind::Annotation => SymbolKind::INTERFACE,
        ItemKind::StructCategory => SymbolKind::CLASS,
    }
}

fn describe_kind(kind: &AnalysisSymbolKind) -> &'static str {
    match kind {
        AnalysisSymbolKind::Local(local) => {
            use mdl_analysis::hir::resolve::LocalKind;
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

fn completion_kind(kind: &AnalysisSymbolKind) -> CompletionItemKind {
    use mdl_analysis::hir::ItemKind;
    use mdl_analysis::hir::resolve::LocalKind;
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
