//! `mdl-lsp` as a language server over stdio (tower-lsp-server): text
//! synchronization, diagnostics, hover, go to definition, completion of the
//! names in scope and document symbols. `docs/server.md` lists what it
//! offers and its settings.
//!
//! tower-lsp-server runs several handlers at once, so `didChange`
//! notifications could be applied out of order; the server runs with a
//! concurrency of one, and one mutex owns the analysis, so every request
//! sees the document changes before it in the order they came.

mod positions;
mod state;

use std::sync::Mutex;

use tower_lsp_server::jsonrpc::Result;
use tower_lsp_server::ls_types::*;
use tower_lsp_server::{Client, LanguageServer, LspService, Server};

use positions::Encoding;
use state::State;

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
        let (service, socket) = LspService::new(|client| Backend {
            client,
            state: Mutex::new(State::default()),
        });
        Server::new(tokio::io::stdin(), tokio::io::stdout(), socket)
            .concurrency_level(1)
            .serve(service)
            .await;
    });
    std::process::ExitCode::SUCCESS
}

/// The command of the "Preview material" code lens: arguments are the
/// document's URI and the material's name (`docs/server.md`).
pub const PREVIEW_COMMAND: &str = "mdl.previewMaterial";

struct Backend {
    client: Client,
    state: Mutex<State>,
}

impl Backend {
    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        // A handler that panicked left the state as it was before its
        // change: keep serving with it.
        self.state
            .lock()
            .unwrap_or_else(|poison| poison.into_inner())
    }

    /// Runs a request's work on the state. A panic in it is logged and
    /// answered as an internal error, and the server keeps serving.
    fn answer<T>(&self, work: impl FnOnce(&mut State) -> T) -> Result<T> {
        let mut state = self.state();
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&mut state))).map_err(
            |panic| {
                let why = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                eprintln!("mdl-lsp: a request failed and was answered as an error: {why}");
                tower_lsp_server::jsonrpc::Error::internal_error()
            },
        )
    }

    /// A notification's work, guarded like a request's.
    fn apply(&self, work: impl FnOnce(&mut State)) {
        let _ = self.answer(work);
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
        self.apply(|state| state.initialize(&params, encoding));
        self.apply(|state| state.set_completion_capabilities(&params.capabilities));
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
                    commands: vec![PREVIEW_COMMAND.to_string()],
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
                            full: Some(SemanticTokensFullOptions::Bool(true)),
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
                diagnostic_provider: Some(DiagnosticServerCapabilities::Options(
                    DiagnosticOptions {
                        identifier: Some("mdl".to_string()),
                        inter_file_dependencies: true,
                        workspace_diagnostics: true,
                        work_done_progress_options: Default::default(),
                    },
                )),
                ..Default::default()
            },
            server_info: Some(ServerInfo {
                name: "mdl-lsp".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
            offset_encoding: None,
        })
    }

    async fn shutdown(&self) -> Result<()> {
        Ok(())
    }

    async fn did_open(&self, params: DidOpenTextDocumentParams) {
        let document = params.text_document;
        self.apply(|state| state.open(&document.uri, document.text, document.version));
        self.publish().await;
    }

    async fn did_change(&self, params: DidChangeTextDocumentParams) {
        let document = params.text_document;
        self.apply(|state| state.change(&document.uri, document.version, params.content_changes));
        self.publish().await;
    }

    async fn did_change_configuration(&self, params: DidChangeConfigurationParams) {
        self.apply(|state| state.configure(&params.settings));
        self.publish().await;
    }

    async fn did_close(&self, params: DidCloseTextDocumentParams) {
        let uri = params.text_document.uri;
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

    async fn workspace_diagnostic(
        &self,
        _: WorkspaceDiagnosticParams,
    ) -> Result<WorkspaceDiagnosticReportResult> {
        let items = self.answer(|state| state.workspace_diagnostics())?;
        Ok(WorkspaceDiagnosticReportResult::Report(
            WorkspaceDiagnosticReport {
                items: items
                    .into_iter()
                    .map(|(uri, version, items)| {
                        WorkspaceDocumentDiagnosticReport::Full(
                            WorkspaceFullDocumentDiagnosticReport {
                                uri,
                                version: version.map(i64::from),
                                full_document_diagnostic_report: FullDocumentDiagnosticReport {
                                    result_id: None,
                                    items,
                                },
                            },
                        )
                    })
                    .collect(),
            },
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
                .semantic_tokens(&params.text_document.uri, None)
                .map(SemanticTokensResult::Tokens)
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
        if params.command != PREVIEW_COMMAND {
            return Err(tower_lsp_server::jsonrpc::Error::invalid_params(format!(
                "unknown command `{}`",
                params.command
            )));
        }
        let material = params
            .arguments
            .get(1)
            .and_then(|name| name.as_str())
            .unwrap_or("the material")
            .to_string();
        let message = format!(
            "The material preview is not part of mdl-lsp yet, so `{material}` cannot be shown; it comes with the preview renderer."
        );
        self.client.show_message(MessageType::INFO, &message).await;
        Ok(Some(
            serde_json::json!({ "shown": false, "message": message }),
        ))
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
