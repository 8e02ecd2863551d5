"""Every request of docs/server.md, sent by pytest-lsp with the recorded
client capabilities of VS Code and Neovim: each is answered without an
error, with an answer of the expected shape, and pytest-lsp's checks find
nothing the client did not say it supports (snippets, markup kinds,
position encodings). Run by tests/protocol.sh against the debug mdl-lsp in
a copy of tests/editors/workspace."""

import os
import pathlib
import shutil
import sys

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

SERVER = os.environ.get("MDL_LSP", "mdl-lsp")
WORKSPACE = pathlib.Path(__file__).resolve().parent.parent / "editors" / "workspace"
CLIENTS = ["visual-studio-code", "neovim@v0.11.0"]


@pytest_lsp.fixture(
    params=CLIENTS,
    config=ClientServerConfig(server_command=[SERVER], server_env={**os.environ, "MDL_SYSTEM_PATH": "", "MDL_USER_PATH": ""}),
)
async def client(request, lsp_client: LanguageClient, tmp_path_factory):
    # What an editor answers to the server's own requests.
    @lsp_client.feature(types.CLIENT_REGISTER_CAPABILITY)
    def register_capability(params: types.RegistrationParams) -> None:
        return None

    root = tmp_path_factory.mktemp("workspace")
    shutil.copytree(WORKSPACE, root, dirs_exist_ok=True)
    lsp_client.root = root
    await lsp_client.initialize_session(
        types.InitializeParams(
            capabilities=client_capabilities(request.param),
            root_uri=root.as_uri(),
            workspace_folders=[types.WorkspaceFolder(uri=root.as_uri(), name="workspace")],
            initialization_options={"preview": {"path": str(root / "no-preview-here")}},
        )
    )
    yield
    await lsp_client.shutdown_session()


def open_module(client: LanguageClient, relative: str) -> tuple[str, str]:
    path = client.root / relative
    text = path.read_text()
    uri = path.as_uri()
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="mdl", version=1, text=text)
        )
    )
    return uri, text


def position(text: str, needle: str, offset: int = 0, nth: int = 0) -> types.Position:
    """The position of the nth `needle` plus `offset` characters (ASCII text:
    every encoding counts alike)."""
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    at += offset
    line = text.count("\n", 0, at)
    column = at - (text.rfind("\n", 0, at) + 1)
    return types.Position(line=line, character=column)


def document(uri: str) -> types.TextDocumentIdentifier:
    return types.TextDocumentIdentifier(uri=uri)


async def test_diagnostics_are_pushed(client: LanguageClient):
    uri, _ = open_module(client, "scene/main.mdl")
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    messages = [d.message for d in client.diagnostics[uri]]
    assert any("lerp" in m for m in messages), messages


async def test_navigation(client: LanguageClient):
    uri, text = open_module(client, "scene/main.mdl")
    lib = (client.root / "scene" / "lib.mdl").as_uri()
    at_call = position(text, "tint(base)", 1)
    hover = await client.text_document_hover_async(types.HoverParams(text_document=document(uri), position=at_call))
    assert "color tint(color c)" in hover.contents.value
    for request in (client.text_document_definition_async, client.text_document_declaration_async):
        found = await request(types.DefinitionParams(text_document=document(uri), position=at_call))
        locations = found if isinstance(found, list) else [found]
        assert any(getattr(l, "uri", getattr(l, "target_uri", None)) == lib for l in locations), found
    type_of = await client.text_document_type_definition_async(
        types.TypeDefinitionParams(text_document=document(uri), position=position(text, "base =", 1))
    )
    # `color` is built in: there is no declaration to go to.
    assert type_of in (None, []), type_of
    references = await client.text_document_references_async(
        types.ReferenceParams(text_document=document(uri), position=at_call, context=types.ReferenceContext(include_declaration=True))
    )
    assert {r.uri for r in references} == {uri, lib}, references
    highlights = await client.text_document_document_highlight_async(
        types.DocumentHighlightParams(text_document=document(uri), position=at_call)
    )
    assert len(highlights) >= 2
    ranges = await client.text_document_selection_range_async(
        types.SelectionRangeParams(text_document=document(uri), positions=[at_call])
    )
    assert ranges and ranges[0].range.start.line == at_call.line
    symbols = await client.text_document_document_symbol_async(types.DocumentSymbolParams(text_document=document(uri)))
    assert [s.name for s in symbols] == ["plastic"]
    workspace_symbols = await client.workspace_symbol_async(types.WorkspaceSymbolParams(query="tnt"))
    assert any(s.name == "tint" for s in workspace_symbols)
    links = await client.text_document_document_link_async(types.DocumentLinkParams(text_document=document(uri)))
    assert any(link.target == lib for link in links), links


async def test_editing_help(client: LanguageClient):
    uri, text = open_module(client, "scene/main.mdl")
    completion = await client.text_document_completion_async(
        types.CompletionParams(text_document=document(uri), position=position(text, "df::diffuse", 4))
    )
    items = completion.items if hasattr(completion, "items") else completion
    labels = {item.label for item in items}
    assert "diffuse_reflection_bsdf" in labels
    chosen = next(item for item in items if item.label == "diffuse_reflection_bsdf")
    resolved = await client.completion_item_resolve_async(chosen)
    assert resolved.label == "diffuse_reflection_bsdf"
    signature = await client.text_document_signature_help_async(
        types.SignatureHelpParams(text_document=document(uri), position=position(text, "(tint:", 1))
    )
    assert signature and signature.signatures
    hints = await client.text_document_inlay_hint_async(
        types.InlayHintParams(text_document=document(uri), range=types.Range(start=types.Position(line=0, character=0), end=types.Position(line=12, character=0)))
    )
    assert any("c" in (h.label if isinstance(h.label, str) else "".join(p.value for p in h.label)) for h in hints)
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=document(uri),
            range=types.Range(start=position(text, "lerp"), end=position(text, "lerp", 4)),
            context=types.CodeActionContext(diagnostics=[]),
        )
    )
    assert actions is not None
    lenses = await client.text_document_code_lens_async(types.CodeLensParams(text_document=document(uri)))
    assert [lens.command.command for lens in lenses] == ["mdl.previewMaterial"]
    colours = await client.text_document_document_color_async(types.DocumentColorParams(text_document=document(uri)))
    assert len(colours) == 1
    presentations = await client.text_document_color_presentation_async(
        types.ColorPresentationParams(text_document=document(uri), color=colours[0].color, range=colours[0].range)
    )
    assert presentations and presentations[0].label.startswith("color(")
    folds = await client.text_document_folding_range_async(types.FoldingRangeParams(text_document=document(uri)))
    assert folds


async def test_semantic_tokens(client: LanguageClient):
    uri, text = open_module(client, "scene/main.mdl")
    full = await client.text_document_semantic_tokens_full_async(types.SemanticTokensParams(text_document=document(uri)))
    assert full.data and len(full.data) % 5 == 0
    delta = await client.text_document_semantic_tokens_full_delta_async(
        types.SemanticTokensDeltaParams(text_document=document(uri), previous_result_id=full.result_id or "")
    )
    assert delta is not None
    ranged = await client.text_document_semantic_tokens_range_async(
        types.SemanticTokensRangeParams(
            text_document=document(uri),
            range=types.Range(start=types.Position(line=5, character=0), end=types.Position(line=9, character=0)),
        )
    )
    assert ranged.data


async def test_rename_and_formatting(client: LanguageClient):
    uri, text = open_module(client, "scene/main.mdl")
    at_call = position(text, "tint(base)", 1)
    prepared = await client.text_document_prepare_rename_async(types.PrepareRenameParams(text_document=document(uri), position=at_call))
    assert prepared is not None
    edit = await client.text_document_rename_async(types.RenameParams(text_document=document(uri), position=at_call, new_name="shade"))
    assert len(edit.changes) == 2, edit
    messy, messy_text = open_module(client, "scene/messy.mdl")
    options = types.FormattingOptions(tab_size=4, insert_spaces=True)
    edits = await client.text_document_formatting_async(types.DocumentFormattingParams(text_document=document(messy), options=options))
    assert edits
    ranged = await client.text_document_range_formatting_async(
        types.DocumentRangeFormattingParams(
            text_document=document(messy),
            range=types.Range(start=types.Position(line=4, character=0), end=types.Position(line=5, character=0)),
            options=options,
        )
    )
    assert ranged


async def test_pulled_diagnostics_commands_and_syntax_tree(client: LanguageClient):
    uri, text = open_module(client, "scene/main.mdl")
    pulled = await client.text_document_diagnostic_async(types.DocumentDiagnosticParams(text_document=document(uri)))
    assert any("lerp" in d.message for d in pulled.items)
    everything = await client.workspace_diagnostic_async(types.WorkspaceDiagnosticParams(previous_result_ids=[]))
    assert len(everything.items) >= 3
    answer = await client.workspace_execute_command_async(
        types.ExecuteCommandParams(command="mdl.previewMaterial", arguments=[uri, "plastic"])
    )
    # The preview binary named in the settings is not there: a clear answer.
    assert answer["shown"] is False and "mdl.preview.path" in answer["message"], answer
    tree = await client.protocol.send_request_async("mdl/syntaxTree", {"textDocument": {"uri": uri}})
    assert tree.tree.startswith("(source_file"), tree


if __name__ == "__main__":
    sys.exit(pytest.main([__file__]))
