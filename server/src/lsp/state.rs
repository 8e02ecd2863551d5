//! What the language server knows: the analysis with the search roots'
//! files (open documents take precedence over disk), its settings, and
//! the positions and locations of its documents in LSP terms. The answers
//! to requests are its children's: `navigation`, `editing` and
//! `presentation`.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

use mdl_analysis::input::ResourceFile;
use mdl_analysis::{AnalysisHost, FileId, Severity};
use tower_lsp_server::ls_types::*;

use super::positions::{self, Encoding};

mod documents;
mod editing;
mod navigation;
mod presentation;
mod preview;
mod roots;
mod token_delta;

pub use presentation::{color_presentations, semantic_legend};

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
            Err(_) => {
                self.host.forget_file(id);
                self.publish_listings();
                crate::memory::give_back_freed();
            }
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

    fn location(&self, file: FileId, range: &std::ops::Range<usize>) -> Option<Location> {
        let path = self.paths.get(&file)?;
        Some(Location::new(
            Uri::from_file_path(path)?,
            positions::range(self.lines(file), range, self.encoding()),
        ))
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
}
