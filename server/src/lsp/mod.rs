//! `mdl-lsp` as a language server over stdio (tower-lsp-server): the
//! protocol's handlers, the indexing of the search roots with progress, the
//! file watchers and the settings; the answers come from `state`.
//! `docs/server.md` lists what it offers and its settings.
//!
//! tower-lsp-server runs several handlers at once, so `didChange`
//! notifications could be applied out of order; the server runs with a
//! concurrency of one, and one mutex owns the analysis, so every request
//! sees the document changes before it in the order they came.

mod cancellation;
mod pending_changes;
mod positions;
mod preview_window;
mod state;
mod trace;
mod transport;

use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use tower_lsp_server::jsonrpc::Result;
use tower_lsp_server::ls_types::*;
use tower_lsp_server::{Client, LanguageServer, LspService};

use positions::Encoding;
use state::State;
use trace::{TraceLevel, Traced};

pub fn serve() -> std::process::ExitCode {
    let runtime = match tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
    {
        Ok(runtime) => runtime,
        Err(error) => {
            eprintln!("error: cannot start the server: {error}");
            return std::process::ExitCode::from(crate::cli::EXIT_FAILURE);
        }
    };
    runtime.block_on(async {
        let (service, socket) = service();
        transport::serve(service, socket).await
    })
}

/// The server's messages as a tower service, with its layers (tracing,
/// the count of queued changes, cancellation), and the socket on which it
/// sends the client its requests and notifications. Whoever feeds it
/// calls [`message_read`] for each message as it reads it, as the
/// transport does, before handing it over.
pub fn service() -> (
    impl tower::Service<
        tower_lsp_server::jsonrpc::Request,
        Response = Option<tower_lsp_server::jsonrpc::Response>,
        Error = tower_lsp_server::ExitedError,
        Future = impl std::future::Future<
            Output = std::result::Result<
                Option<tower_lsp_server::jsonrpc::Response>,
                tower_lsp_server::ExitedError,
            >,
        > + Send,
    > + Send
    + 'static,
    tower_lsp_server::ClientSocket,
) {
    let level = TraceLevel::default();
    let backend_level = level.clone();
    let (service, socket) = LspService::build(|client| Backend {
        client,
        state: Arc::new(Mutex::new(State::default())),
        capabilities: OnceLock::new(),
        trace: backend_level,
        progress_tokens: AtomicU32::new(0),
        watcher_registrations: AtomicU32::new(0),
        preview: preview_window::PreviewWindow::default(),
        changed_since_burst: Default::default(),
    })
    .custom_method("$/setTrace", Backend::set_trace)
    .custom_method(SYNTAX_TREE_REQUEST, Backend::syntax_tree)
    .custom_method(CURSOR_MOVED_NOTIFICATION, Backend::cursor_moved)
    .finish();
    let client = service.inner().client.clone();
    let service = Traced {
        inner: pending_changes::CountChanges {
            inner: cancellation::Cancellable::new(service),
        },
        client,
        level,
    };
    (service, socket)
}

/// A message of `method` was read from the client: the server counts
/// document changes that wait for their turn (`pending_changes`).
pub fn message_read(method: &str) {
    if method == "textDocument/didChange" {
        pending_changes::change_read();
    }
}

/// What the transport reads from a stream of bytes (the base protocol's
/// framing, `transport`): each well-formed message's method (`None` for a
/// response), or the error a malformed one is answered with.
pub fn read_messages(input: &[u8]) -> Vec<std::result::Result<Option<String>, (i64, String)>> {
    transport::read_all(input)
}

/// The editors' syntax tree view asks for a document's tree as text
/// (`docs/server.md`, "Requests of this server").
pub const SYNTAX_TREE_REQUEST: &str = "mdl/syntaxTree";

#[derive(Debug, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
struct SyntaxTreeParams {
    text_document: TextDocumentIdentifier,
}

#[derive(Debug, serde::Serialize)]
struct SyntaxTreeAnswer {
    tree: String,
}

/// The command of the "Preview material" code lens: arguments are the
/// document's URI and the material's name (`docs/server.md`).
pub const PREVIEW_COMMAND: &str = "mdl.previewMaterial";

/// Saves the preview window's render: arguments are the file (PNG or EXR)
/// and the samples per pixel to wait for (`docs/server.md`).
pub const PREVIEW_SCREENSHOT_COMMAND: &str = "mdl.previewScreenshot";

/// Sets a parameter of the preview window's material as its panel would:
/// arguments are the parameter's name and its value (`docs/server.md`).
pub const PREVIEW_SET_PARAMETER_COMMAND: &str = "mdl.previewSetParameter";

/// The editors tell the server where the cursor is, so that the preview
/// can follow the material under it (`docs/server.md`).
pub const CURSOR_MOVED_NOTIFICATION: &str = "mdl/cursorMoved";

#[derive(Debug, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
struct CursorMovedParams {
    text_document: TextDocumentIdentifier,
    position: Position,
}

/// The id under which the file watchers are registered.
const WATCHERS_REGISTRATION: &str = "mdl-lsp/watched-files";

struct Backend {
    client: Client,
    /// Shared with the preview window's reader, which asks for the edits
    /// that write values back into the source.
    state: Arc<Mutex<State>>,
    /// What the client said it can do, in `initialize`.
    capabilities: OnceLock<ClientCapabilities>,
    trace: TraceLevel,
    progress_tokens: AtomicU32,
    /// How many times the watchers were registered (each new registration
    /// replaces the one before).
    watcher_registrations: AtomicU32,
    preview: preview_window::PreviewWindow,
    /// The documents changed since the last burst of changes ended.
    changed_since_burst: std::sync::Mutex<std::collections::BTreeSet<Uri>>,
}

impl Backend {
    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        // A handler that panicked left the state as it was before its
        // change: keep serving with it.
        self.state
            .lock()
            .unwrap_or_else(|poison| poison.into_inner())
    }

    /// Runs a request's work on the state, with every document change
    /// before it applied. A panic in it is logged and answered as an
    /// internal error, and the server keeps serving.
    fn answer<T>(&self, work: impl FnOnce(&mut State) -> T) -> Result<T> {
        self.answer_unflushed(|state| {
            state.apply_pending_texts();
            work(state)
        })
    }

    /// [`Self::answer`] without handing pending texts to the analysis
    /// first: for a document change, which may leave its text pending.
    fn answer_unflushed<T>(&self, work: impl FnOnce(&mut State) -> T) -> Result<T> {
        let mut state = self.state();
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&mut state))).map_err(
            |panic| {
                let why = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                let message = format!("a request failed and was answered as an error: {why}");
                eprintln!("mdl-lsp: {message}");
                let client = self.client.clone();
                tokio::spawn(async move { client.log_message(MessageType::ERROR, message).await });
                tower_lsp_server::jsonrpc::Error::internal_error()
            },
        )
    }

    /// A notification's work, guarded like a request's.
    fn apply(&self, work: impl FnOnce(&mut State)) {
        let _ = self.answer(work);
    }

    fn capabilities(&self) -> ClientCapabilities {
        self.capabilities.get().cloned().unwrap_or_default()
    }

    /// Publishes the diagnostics of every open document: an edit of one
    /// can change those of the modules that import it.
    async fn publish(&self) {
        let batches = self
            .answer(|state| state.all_diagnostics())
            .unwrap_or_default();
        for (uri, diagnostics, version) in batches {
            self.client
                .publish_diagnostics(uri, diagnostics, version)
                .await;
        }
    }

    /// Asks the client for the `mdl` section of its settings, when it
    /// offers `workspace/configuration`. Returns whether that set search
    /// paths.
    async fn pull_configuration(&self) -> bool {
        let offered = self
            .capabilities()
            .workspace
            .and_then(|workspace| workspace.configuration)
            .unwrap_or(false);
        if !offered {
            return false;
        }
        let item = ConfigurationItem {
            scope_uri: None,
            section: Some("mdl".to_string()),
        };
        match self.client.configuration(vec![item]).await {
            Ok(values) => values.first().is_some_and(|section| {
                self.answer(|state| state.configure(section))
                    .unwrap_or(false)
            }),
            Err(error) => {
                self.client
                    .log_message(
                        MessageType::WARNING,
                        format!("workspace/configuration failed: {}", error.message),
                    )
                    .await;
                false
            }
        }
    }

    /// Lists the search roots again, with progress reports where the
    /// client takes them, and logs what was found.
    async fn index(&self, reason: &str) {
        let started = Instant::now();
        let roots = self
            .answer(|state| state.begin_indexing())
            .unwrap_or_default();
        let offers_progress = self
            .capabilities()
            .window
            .and_then(|window| window.work_done_progress)
            .unwrap_or(false);
        let mut progress = None;
        if offers_progress {
            let number = self.progress_tokens.fetch_add(1, Ordering::Relaxed);
            let token = NumberOrString::String(format!("mdl-lsp/indexing/{number}"));
            if self
                .client
                .create_work_done_progress(token.clone())
                .await
                .is_ok()
            {
                progress = Some(
                    self.client
                        .progress(token, "Indexing MDL search paths")
                        .with_percentage(0)
                        .with_message(format!("{} search roots", roots.len()))
                        .begin()
                        .await,
                );
            }
        }
        for (index, root) in roots.iter().enumerate() {
            if let Some(progress) = &progress {
                let percentage = (index * 100 / roots.len().max(1)) as u32;
                progress
                    .report_with_message(root.display().to_string(), percentage)
                    .await;
            }
            self.apply(|state| state.index_root(index));
        }
        let summary = self
            .answer(|state| state.finish_indexing())
            .unwrap_or_default();
        let message = format!(
            "indexed {} search roots ({reason}): {} modules, {} archives, {} resource files in {:.0} ms",
            summary.roots,
            summary.modules,
            summary.archives,
            summary.resources,
            started.elapsed().as_secs_f64() * 1000.0
        );
        if let Some(progress) = progress {
            progress
                .finish_with_message(format!("{} modules", summary.modules))
                .await;
        }
        self.client.log_message(MessageType::INFO, message).await;
        self.log_problems(summary.problems).await;
    }

    async fn log_problems(&self, mut problems: Vec<String>) {
        problems.extend(
            self.answer(|state| state.take_problems())
                .unwrap_or_default(),
        );
        for problem in problems {
            self.client.log_message(MessageType::WARNING, problem).await;
        }
    }

    /// Registers watchers for modules, archives and resource files below
    /// every search root, when the client can register them (relative
    /// patterns where it takes them, for roots outside the workspace).
    async fn register_watchers(&self) {
        let Some(watching) = self
            .capabilities()
            .workspace
            .and_then(|workspace| workspace.did_change_watched_files)
            .filter(|watching| watching.dynamic_registration == Some(true))
        else {
            return;
        };
        let mut extensions = vec!["mdl", "mdr", "pkg"];
        extensions.extend(mdl_loader::files::RESOURCE_EXTENSIONS);
        let pattern = format!("**/*.{{{}}}", extensions.join(","));
        let watchers: Vec<FileSystemWatcher> = if watching.relative_pattern_support == Some(true) {
            let roots = self.answer(|state| state.roots()).unwrap_or_default();
            roots
                .iter()
                .filter_map(Uri::from_file_path)
                .map(|base| FileSystemWatcher {
                    glob_pattern: GlobPattern::Relative(RelativePattern {
                        base_uri: OneOf::Right(base),
                        pattern: pattern.clone(),
                    }),
                    kind: None,
                })
                .collect()
        } else {
            vec![FileSystemWatcher {
                glob_pattern: GlobPattern::String(pattern),
                kind: None,
            }]
        };
        let options = DidChangeWatchedFilesRegistrationOptions { watchers };
        if self.watcher_registrations.fetch_add(1, Ordering::Relaxed) > 0 {
            let _ = self
                .client
                .unregister_capability(vec![Unregistration {
                    id: WATCHERS_REGISTRATION.to_string(),
                    method: "workspace/didChangeWatchedFiles".to_string(),
                }])
                .await;
        }
        let registration = Registration {
            id: WATCHERS_REGISTRATION.to_string(),
            method: "workspace/didChangeWatchedFiles".to_string(),
            register_options: serde_json::to_value(options).ok(),
        };
        if let Err(error) = self.client.register_capability(vec![registration]).await {
            self.client
                .log_message(
                    MessageType::WARNING,
                    format!(
                        "the file watchers could not be registered: {}",
                        error.message
                    ),
                )
                .await;
        }
    }

    /// Opens the preview window of `material` in the document `uri`; a
    /// pinned one does not follow the cursor.
    fn open_preview(
        &self,
        uri: &str,
        material: &str,
        pinned: bool,
    ) -> std::result::Result<preview_window::Opened, String> {
        let uri: Uri = uri
            .parse()
            .map_err(|_| format!("`{uri}` is no URI of a document"))?;
        let (module, search_paths, settings, documents) = self
            .answer(|state| {
                (
                    state.document_path(&uri),
                    state.roots(),
                    state.preview_settings(),
                    state.open_documents(),
                )
            })
            .map_err(|_| "the server failed to look up the document".to_string())?;
        let module = module.ok_or_else(|| {
            format!(
                "the preview shows materials of MDL files, and {} is none the server knows",
                uri.as_str()
            )
        })?;
        let binary = preview_window::find_binary(settings.path.as_deref())?;
        let state = self.state.clone();
        let write_back: preview_window::WriteBackEdit =
            Arc::new(move |module, material, parameter, value| {
                let mut state = state.lock().unwrap_or_else(|e| e.into_inner());
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    state.apply_pending_texts();
                    state.write_back_edit(module, material, parameter, value)
                }))
                .unwrap_or_else(|_| Err("the server failed to make the edit".to_string()))
            });
        self.preview.open(
            preview_window::PreviewRequest {
                binary,
                module,
                material: material.to_string(),
                search_paths,
            },
            pinned,
            &settings,
            documents,
            self.client.clone(),
            write_back,
        )
    }

    /// `mdl/cursorMoved`: an unpinned preview window shows the material
    /// under the cursor, when `mdl.preview.followCursor` is on.
    async fn cursor_moved(&self, params: CursorMovedParams) {
        if !self.preview.is_open() {
            return;
        }
        let found = self
            .answer(|state| {
                state
                    .preview_settings()
                    .follow_cursor
                    .then(|| state.material_at(&params.text_document.uri, params.position))
            })
            .ok()
            .flatten()
            .flatten();
        if let Some((module, material)) = found
            && self.preview.follow(&module, &material)
        {
            self.client
                .log_message(
                    MessageType::INFO,
                    format!("the preview follows the cursor to `{material}`"),
                )
                .await;
        }
    }

    /// Hands the preview window, when one is open, the document's text as
    /// the editor has it now.
    fn forward_to_preview(&self, uri: &Uri) {
        if !self.preview.is_open() {
            return;
        }
        if let Ok(Some((path, text))) = self.answer(|state| state.open_document(uri)) {
            self.preview.document_changed(&path, &text);
        }
    }

    async fn set_trace(&self, params: SetTraceParams) {
        self.trace.set(params.value);
    }

    async fn syntax_tree(&self, params: SyntaxTreeParams) -> Result<Option<SyntaxTreeAnswer>> {
        self.answer(|state| {
            state
                .syntax_tree_text(&params.text_document.uri)
                .map(|tree| SyntaxTreeAnswer { tree })
        })
    }
}

impl LanguageServer for Backend {
    async fn initialize(&self, params: InitializeParams) -> Result<InitializeResult> {
        let offers_utf8 = params
            .capabilities
            .general
            .as_ref()
            .and_then(|general| general.position_encodings.as_ref())
            .is_some_and(|encodings| encodings.contains(&PositionEncodingKind::UTF8));
        let encoding = if offers_utf8 {
            Encoding::Utf8
        } else {
            Encoding::Utf16
        };
        let _ = self.capabilities.set(params.capabilities.clone());
        if let Some(trace) = params.trace {
            self.trace.set(trace);
        }
        self.apply(|state| state.initialize(&params, encoding));
        self.apply(|state| state.take_client_capabilities(&params.capabilities));
        Ok(InitializeResult {
            capabilities: ServerCapabilities {
                position_encoding: Some(if offers_utf8 {
                    PositionEncodingKind::UTF8
                } else {
                    PositionEncodingKind::UTF16
                }),
                text_document_sync: Some(TextDocumentSyncCapability::Options(
                    TextDocumentSyncOptions {
                        open_close: Some(true),
                        change: Some(TextDocumentSyncKind::INCREMENTAL),
                        save: Some(TextDocumentSyncSaveOptions::Supported(true)),
                        ..Default::default()
                    },
                )),
                hover_provider: Some(HoverProviderCapability::Simple(true)),
                definition_provider: Some(OneOf::Left(true)),
                declaration_provider: Some(DeclarationCapability::Simple(true)),
                document_formatting_provider: Some(OneOf::Left(true)),
                document_range_formatting_provider: Some(OneOf::Left(true)),
                completion_provider: Some(CompletionOptions {
                    trigger_characters: Some(vec![":".to_string(), ".".to_string()]),
                    resolve_provider: Some(true),
                    ..Default::default()
                }),
                document_symbol_provider: Some(OneOf::Left(true)),
                references_provider: Some(OneOf::Left(true)),
                document_highlight_provider: Some(OneOf::Left(true)),
                rename_provider: Some(OneOf::Right(RenameOptions {
                    prepare_provider: Some(true),
                    work_done_progress_options: Default::default(),
                })),
                folding_range_provider: Some(FoldingRangeProviderCapability::Simple(true)),
                color_provider: Some(ColorProviderCapability::Simple(true)),
                code_lens_provider: Some(CodeLensOptions {
                    resolve_provider: Some(false),
                }),
                execute_command_provider: Some(ExecuteCommandOptions {
                    commands: vec![
                        PREVIEW_COMMAND.to_string(),
                        PREVIEW_SCREENSHOT_COMMAND.to_string(),
                        PREVIEW_SET_PARAMETER_COMMAND.to_string(),
                    ],
                    work_done_progress_options: Default::default(),
                }),
                type_definition_provider: Some(TypeDefinitionProviderCapability::Simple(true)),
                selection_range_provider: Some(SelectionRangeProviderCapability::Simple(true)),
                inlay_hint_provider: Some(OneOf::Left(true)),
                workspace_symbol_provider: Some(OneOf::Left(true)),
                code_action_provider: Some(CodeActionProviderCapability::Options(
                    CodeActionOptions {
                        code_action_kinds: Some(vec![
                            CodeActionKind::QUICKFIX,
                            CodeActionKind::REFACTOR_REWRITE,
                        ]),
                        ..Default::default()
                    },
                )),
                semantic_tokens_provider: Some(
                    SemanticTokensServerCapabilities::SemanticTokensOptions(
                        SemanticTokensOptions {
                            legend: state::semantic_legend(),
                            full: Some(SemanticTokensFullOptions::Delta { delta: Some(true) }),
                            range: Some(true),
                            work_done_progress_options: Default::default(),
                        },
                    ),
                ),
                signature_help_provider: Some(SignatureHelpOptions {
                    trigger_characters: Some(vec!["(".to_string(), ",".to_string()]),
                    retrigger_characters: Some(vec![":".to_string()]),
                    work_done_progress_options: Default::default(),
                }),
                document_link_provider: Some(DocumentLinkOptions {
                    resolve_provider: Some(false),
                    work_done_progress_options: Default::default(),
                }),
                // Not advertised, though `textDocument/diagnostic` and
                // `workspace/diagnostic` are answered: clients that pull
                // (VS Code's language client, Neovim 0.11) keep pushed and
                // pulled diagnostics apart and would show each one twice.
                diagnostic_provider: None,
                workspace: Some(WorkspaceServerCapabilities {
                    workspace_folders: Some(WorkspaceFoldersServerCapabilities {
                        supported: Some(true),
                        change_notifications: Some(OneOf::Left(true)),
                    }),
                    file_operations: None,
                }),
                ..Default::default()
            },
            server_info: Some(ServerInfo {
                name: "mdl-lsp".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
            offset_encoding: None,
        })
    }

    async fn initialized(&self, _: InitializedParams) {
        self.pull_configuration().await;
        self.index("start").await;
        self.register_watchers().await;
        self.publish().await;
    }

    async fn shutdown(&self) -> Result<()> {
        Ok(())
    }

    async fn did_open(&self, params: DidOpenTextDocumentParams) {
        let document = params.text_document;
        self.apply(|state| state.open(&document.uri, document.text, document.version));
        self.forward_to_preview(&document.uri);
        self.log_problems(Vec::new()).await;
        self.publish().await;
    }

    async fn did_change(&self, params: DidChangeTextDocumentParams) {
        let document = params.text_document;
        let _ = self.answer_unflushed(|state| {
            state.change(&document.uri, document.version, params.content_changes)
        });
        self.changed_since_burst
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(document.uri);
        // The last change of a burst publishes for all of them, and hands
        // the preview the texts of every document they changed.
        if pending_changes::last_of_burst().await {
            let changed = std::mem::take(
                &mut *self
                    .changed_since_burst
                    .lock()
                    .unwrap_or_else(|e| e.into_inner()),
            );
            for uri in &changed {
                self.forward_to_preview(uri);
            }
            self.publish().await;
        }
    }

    /// Settings in the notification are taken as they are; a client that
    /// sends none (as VS Code does) is asked for them.
    async fn did_change_configuration(&self, params: DidChangeConfigurationParams) {
        let write_back = |backend: &Backend| {
            backend
                .answer(|state| state.preview_settings().write_back)
                .ok()
        };
        let before = write_back(self);
        let given = self
            .answer(|state| state.configure(&params.settings))
            .unwrap_or(false);
        if !given {
            self.pull_configuration().await;
        }
        if let Some(after) = write_back(self)
            && before != Some(after)
        {
            self.preview.set_write_back(after);
        }
        self.index("configuration changed").await;
        self.register_watchers().await;
        self.publish().await;
    }

    async fn did_change_workspace_folders(&self, params: DidChangeWorkspaceFoldersParams) {
        self.apply(|state| state.change_folders(&params.event));
        self.index("workspace folders changed").await;
        self.register_watchers().await;
        self.publish().await;
    }

    async fn did_change_watched_files(&self, params: DidChangeWatchedFilesParams) {
        let summary = self
            .answer(|state| state.files_changed(&params.changes))
            .ok()
            .flatten();
        if let Some(summary) = summary {
            self.client
                .log_message(
                    MessageType::INFO,
                    format!(
                        "files changed on disk: {} modules, {} archives, {} resource files listed again",
                        summary.modules, summary.archives, summary.resources
                    ),
                )
                .await;
            self.log_problems(summary.problems).await;
        }
        self.publish().await;
    }

    async fn did_close(&self, params: DidCloseTextDocumentParams) {
        let uri = params.text_document.uri;
        if self.preview.is_open()
            && let Ok(Some(path)) = self.answer(|state| state.document_path(&uri))
        {
            self.preview.document_closed(&path);
        }
        self.apply(|state| state.close(&uri));
        self.client.publish_diagnostics(uri, Vec::new(), None).await;
        self.publish().await;
    }

    async fn hover(&self, params: HoverParams) -> Result<Option<Hover>> {
        let at = params.text_document_position_params;
        self.answer(|state| state.hover(&at.text_document.uri, at.position))
    }

    async fn goto_definition(
        &self,
        params: GotoDefinitionParams,
    ) -> Result<Option<GotoDefinitionResponse>> {
        let at = params.text_document_position_params;
        self.answer(|state| {
            state
                .definition(&at.text_document.uri, at.position)
                .map(GotoDefinitionResponse::Scalar)
        })
    }

    async fn goto_declaration(
        &self,
        params: request::GotoDeclarationParams,
    ) -> Result<Option<request::GotoDeclarationResponse>> {
        let at = params.text_document_position_params;
        self.answer(|state| {
            state
                .declaration(&at.text_document.uri, at.position)
                .map(GotoDefinitionResponse::Scalar)
        })
    }

    async fn completion(&self, params: CompletionParams) -> Result<Option<CompletionResponse>> {
        let at = params.text_document_position;
        self.answer(|state| {
            state
                .completion(&at.text_document.uri, at.position)
                .map(CompletionResponse::Array)
        })
    }

    async fn completion_resolve(&self, item: CompletionItem) -> Result<CompletionItem> {
        self.answer(|state| state.resolve_completion(item))
    }

    async fn references(&self, params: ReferenceParams) -> Result<Option<Vec<Location>>> {
        let at = params.text_document_position;
        let include_declaration = params.context.include_declaration;
        self.answer(|state| {
            Some(state.references(&at.text_document.uri, at.position, include_declaration))
        })
    }

    async fn document_highlight(
        &self,
        params: DocumentHighlightParams,
    ) -> Result<Option<Vec<DocumentHighlight>>> {
        let at = params.text_document_position_params;
        self.answer(|state| Some(state.highlights(&at.text_document.uri, at.position)))
    }

    async fn prepare_rename(
        &self,
        params: TextDocumentPositionParams,
    ) -> Result<Option<PrepareRenameResponse>> {
        self.answer(|state| {
            state
                .prepare_rename(&params.text_document.uri, params.position)
                .map(PrepareRenameResponse::Range)
        })
    }

    async fn rename(&self, params: RenameParams) -> Result<Option<WorkspaceEdit>> {
        let at = params.text_document_position;
        self.answer(|state| state.rename(&at.text_document.uri, at.position, &params.new_name))?
            .map(Some)
            .map_err(tower_lsp_server::jsonrpc::Error::invalid_params)
    }

    async fn folding_range(&self, params: FoldingRangeParams) -> Result<Option<Vec<FoldingRange>>> {
        self.answer(|state| state.folding_ranges(&params.text_document.uri))
    }

    async fn diagnostic(
        &self,
        params: DocumentDiagnosticParams,
    ) -> Result<DocumentDiagnosticReportResult> {
        let items = self.answer(|state| state.document_diagnostics(&params.text_document.uri))?;
        Ok(DocumentDiagnosticReportResult::Report(
            DocumentDiagnosticReport::Full(RelatedFullDocumentDiagnosticReport {
                related_documents: None,
                full_document_diagnostic_report: FullDocumentDiagnosticReport {
                    result_id: None,
                    items,
                },
            }),
        ))
    }

    /// Module by module, yielding between them, so that a
    /// `$/cancelRequest` that arrives meanwhile ends the request.
    async fn workspace_diagnostic(
        &self,
        _: WorkspaceDiagnosticParams,
    ) -> Result<WorkspaceDiagnosticReportResult> {
        let modules = self.answer(|state| state.workspace_modules())?;
        let mut items = Vec::new();
        for path in modules {
            if let Some((uri, version, diagnostics)) =
                self.answer(|state| state.module_diagnostics(&path))?
            {
                items.push(WorkspaceDocumentDiagnosticReport::Full(
                    WorkspaceFullDocumentDiagnosticReport {
                        uri,
                        version: version.map(i64::from),
                        full_document_diagnostic_report: FullDocumentDiagnosticReport {
                            result_id: None,
                            items: diagnostics,
                        },
                    },
                ));
            }
            tokio::task::yield_now().await;
        }
        Ok(WorkspaceDiagnosticReportResult::Report(
            WorkspaceDiagnosticReport { items },
        ))
    }

    async fn signature_help(&self, params: SignatureHelpParams) -> Result<Option<SignatureHelp>> {
        let at = params.text_document_position_params;
        self.answer(|state| state.signature_help(&at.text_document.uri, at.position))
    }

    async fn semantic_tokens_full(
        &self,
        params: SemanticTokensParams,
    ) -> Result<Option<SemanticTokensResult>> {
        self.answer(|state| {
            state
                .full_semantic_tokens(&params.text_document.uri)
                .map(SemanticTokensResult::Tokens)
        })
    }

    async fn semantic_tokens_full_delta(
        &self,
        params: SemanticTokensDeltaParams,
    ) -> Result<Option<SemanticTokensFullDeltaResult>> {
        self.answer(|state| {
            state.semantic_tokens_delta(&params.text_document.uri, &params.previous_result_id)
        })
    }

    async fn semantic_tokens_range(
        &self,
        params: SemanticTokensRangeParams,
    ) -> Result<Option<SemanticTokensRangeResult>> {
        self.answer(|state| {
            state
                .semantic_tokens(&params.text_document.uri, Some(params.range))
                .map(SemanticTokensRangeResult::Tokens)
        })
    }

    async fn formatting(&self, params: DocumentFormattingParams) -> Result<Option<Vec<TextEdit>>> {
        self.answer(|state| state.formatting(&params.text_document.uri, None))?
            .map_err(tower_lsp_server::jsonrpc::Error::invalid_params)
    }

    async fn range_formatting(
        &self,
        params: DocumentRangeFormattingParams,
    ) -> Result<Option<Vec<TextEdit>>> {
        self.answer(|state| state.formatting(&params.text_document.uri, Some(params.range)))?
            .map_err(tower_lsp_server::jsonrpc::Error::invalid_params)
    }

    async fn code_action(&self, params: CodeActionParams) -> Result<Option<CodeActionResponse>> {
        self.answer(|state| {
            Some(state.code_actions(&params.text_document.uri, params.range, &params.context))
        })
    }

    async fn inlay_hint(&self, params: InlayHintParams) -> Result<Option<Vec<InlayHint>>> {
        self.answer(|state| state.inlay_hints(&params.text_document.uri, params.range))
    }

    async fn symbol(
        &self,
        params: WorkspaceSymbolParams,
    ) -> Result<Option<WorkspaceSymbolResponse>> {
        self.answer(|state| {
            Some(WorkspaceSymbolResponse::Flat(
                state.workspace_symbols(&params.query),
            ))
        })
    }

    async fn goto_type_definition(
        &self,
        params: request::GotoTypeDefinitionParams,
    ) -> Result<Option<request::GotoTypeDefinitionResponse>> {
        let at = params.text_document_position_params;
        self.answer(|state| {
            state
                .type_definition(&at.text_document.uri, at.position)
                .map(GotoDefinitionResponse::Scalar)
        })
    }

    async fn selection_range(
        &self,
        params: SelectionRangeParams,
    ) -> Result<Option<Vec<SelectionRange>>> {
        self.answer(|state| state.selection_ranges(&params.text_document.uri, &params.positions))
    }

    async fn code_lens(&self, params: CodeLensParams) -> Result<Option<Vec<CodeLens>>> {
        self.answer(|state| Some(state.code_lenses(&params.text_document.uri)))
    }

    async fn execute_command(
        &self,
        params: ExecuteCommandParams,
    ) -> Result<Option<serde_json::Value>> {
        if params.command == PREVIEW_SCREENSHOT_COMMAND {
            // `[path, samples]`, or one object (a key binding's `args`).
            let (path, samples) = match params.arguments.as_slice() {
                [serde_json::Value::Object(options)] => {
                    (options.get("path"), options.get("samples"))
                }
                arguments => (arguments.first(), arguments.get(1)),
            };
            let Some(path) = path.and_then(|path| path.as_str()) else {
                return Err(tower_lsp_server::jsonrpc::Error::invalid_params(
                    "mdl.previewScreenshot takes the file to write and the samples per pixel",
                ));
            };
            let samples = samples
                .and_then(|samples| samples.as_u64())
                .map_or(1, |samples| samples.min(u64::from(u32::MAX)) as u32);
            let requested = self.preview.screenshot(std::path::Path::new(path), samples);
            return Ok(Some(serde_json::json!({ "requested": requested })));
        }
        if params.command == PREVIEW_SET_PARAMETER_COMMAND {
            // `[parameter, value]`, or one object (a key binding's `args`).
            let (parameter, value) = match params.arguments.as_slice() {
                [serde_json::Value::Object(options)] => {
                    (options.get("parameter"), options.get("value"))
                }
                arguments => (arguments.first(), arguments.get(1)),
            };
            let (Some(parameter), Some(value)) = (parameter.and_then(|name| name.as_str()), value)
            else {
                return Err(tower_lsp_server::jsonrpc::Error::invalid_params(
                    "mdl.previewSetParameter takes the parameter's name and its value",
                ));
            };
            let requested = self.preview.set_parameter(parameter, value.clone());
            return Ok(Some(serde_json::json!({ "requested": requested })));
        }
        if params.command != PREVIEW_COMMAND {
            return Err(tower_lsp_server::jsonrpc::Error::invalid_params(format!(
                "unknown command `{}`",
                params.command
            )));
        }
        let (Some(document), Some(material)) = (
            params.arguments.first().and_then(|uri| uri.as_str()),
            params.arguments.get(1).and_then(|name| name.as_str()),
        ) else {
            return Err(tower_lsp_server::jsonrpc::Error::invalid_params(
                "mdl.previewMaterial takes the document's URI and the material's name",
            ));
        };
        let pinned = params
            .arguments
            .get(2)
            .and_then(|options| options.get("pin"))
            .and_then(|pin| pin.as_bool())
            .unwrap_or(false);
        let material = material.to_string();
        let outcome = self.open_preview(document, &material, pinned);
        let answer = match outcome {
            Ok(opened) => {
                let message = match opened {
                    preview_window::Opened::AlreadyOpen { .. } => {
                        format!("the preview of `{material}` is open already")
                    }
                    preview_window::Opened::Switched { .. } => {
                        format!("the preview window shows `{material}` now")
                    }
                    _ => format!("opened the preview of `{material}`"),
                };
                self.client
                    .log_message(
                        MessageType::INFO,
                        format!("{message} (pid {})", opened.pid()),
                    )
                    .await;
                serde_json::json!({ "shown": true, "pid": opened.pid(), "message": message })
            }
            Err(message) => {
                self.client.show_message(MessageType::ERROR, &message).await;
                serde_json::json!({ "shown": false, "message": message })
            }
        };
        Ok(Some(answer))
    }

    async fn document_color(&self, params: DocumentColorParams) -> Result<Vec<ColorInformation>> {
        self.answer(|state| state.colors(&params.text_document.uri))
    }

    async fn color_presentation(
        &self,
        params: ColorPresentationParams,
    ) -> Result<Vec<ColorPresentation>> {
        Ok(state::color_presentations(params.color, params.range))
    }

    async fn document_link(&self, params: DocumentLinkParams) -> Result<Option<Vec<DocumentLink>>> {
        self.answer(|state| Some(state.links(&params.text_document.uri)))
    }

    async fn document_symbol(
        &self,
        params: DocumentSymbolParams,
    ) -> Result<Option<DocumentSymbolResponse>> {
        self.answer(|state| {
            state
                .document_symbols(&params.text_document.uri)
                .map(DocumentSymbolResponse::Nested)
        })
    }
}
