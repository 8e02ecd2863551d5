"""The live preview driven by a scripted LSP client (docs/preview.md, "The
live link"; issue 16): pytest-lsp, with VS Code's recorded capabilities,
opens a module, runs mdl.previewMaterial, and reads the real mdl-preview
window (under Xvfb, on lavapipe where there is no GPU) through the
server's log: an unsaved colour shows in the window's screenshot; a syntax
error keeps the last good image and is reported both by the window and as
a diagnostic; the fix shows again; a parameter moved with write-back on
comes back as the matching workspace/applyEdit; the window follows the
cursor into another material unless a command pinned it. Run by
tests/protocol.sh."""

import asyncio
import json
import os
import pathlib
import re

import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

SERVER = os.environ.get("MDL_LSP", "mdl-lsp")
PREVIEW = os.environ.get("MDL_PREVIEW", "mdl-preview")

MODULE = """mdl 1.4;
import ::df::*;

export material plastic(color base = color(0.8, 0.05, 0.05))
= material(
    surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: base))
);

export material matte()
= material(
    surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: color(0.5)))
);
"""

# The window's work on lavapipe (a debug build) takes seconds a step.
PATIENCE = 120.0


@pytest_lsp.fixture(
    config=ClientServerConfig(server_command=[SERVER]),
)
async def client(lsp_client: LanguageClient, tmp_path_factory):
    @lsp_client.feature(types.CLIENT_REGISTER_CAPABILITY)
    def register_capability(params: types.RegistrationParams) -> None:
        return None

    @lsp_client.feature(types.CLIENT_UNREGISTER_CAPABILITY)
    def unregister_capability(params: types.UnregistrationParams) -> None:
        return None

    lsp_client.applied_edits = []

    @lsp_client.feature(types.WORKSPACE_APPLY_EDIT)
    def apply_edit(params: types.ApplyWorkspaceEditParams) -> types.ApplyWorkspaceEditResult:
        lsp_client.applied_edits.append(params.edit)
        return types.ApplyWorkspaceEditResult(applied=True)

    root = tmp_path_factory.mktemp("live")
    (root / "scene").mkdir()
    (root / "scene" / "main.mdl").write_text(MODULE)
    lsp_client.root = root
    await lsp_client.initialize_session(
        types.InitializeParams(
            capabilities=client_capabilities("visual-studio-code"),
            root_uri=root.as_uri(),
            workspace_folders=[types.WorkspaceFolder(uri=root.as_uri(), name="live")],
            initialization_options={
                "searchPaths": [],
                "preview": {"path": PREVIEW, "placement": "right"},
            },
        )
    )
    yield
    await lsp_client.shutdown_session()


async def log_line(client: LanguageClient, pattern: str, after: int) -> tuple[str, int]:
    """The first message of the server's log after the first `after` that
    matches `pattern`, and the count of messages up to it."""
    expression = re.compile(pattern, re.S)
    deadline = asyncio.get_running_loop().time() + PATIENCE
    while True:
        for index, message in enumerate(client.log_messages[after:], start=after):
            if expression.search(message.message):
                return message.message, index + 1
        if asyncio.get_running_loop().time() > deadline:
            seen = "\n".join(m.message for m in client.log_messages[after:])
            raise AssertionError(f"no log message matches {pattern!r}; after {after}:\n{seen}")
        await asyncio.sleep(0.1)


async def screenshot_centre(client: LanguageClient, path: pathlib.Path, after: int) -> tuple[list[float], int]:
    """The mean linear colour of the window's render at its centre."""
    await client.workspace_execute_command_async(
        types.ExecuteCommandParams(command="mdl.previewScreenshot", arguments=[str(path), 1])
    )
    line, after = await log_line(client, r"saved a screenshot to .*averages \[", after)
    centre = json.loads(line[line.index("averages ") + len("averages "):])
    assert path.is_file(), path
    return centre, after


def change(client: LanguageClient, uri: str, version: int, text: str) -> None:
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=text)],
        )
    )


def apply(text: str, edit: types.TextEdit) -> str:
    lines = text.split("\n")

    def offset(position: types.Position) -> int:
        return sum(len(line) + 1 for line in lines[: position.line]) + position.character

    return text[: offset(edit.range.start)] + edit.new_text + text[offset(edit.range.end):]


def dominant(colour: list[float]) -> int:
    return max(range(3), key=lambda channel: colour[channel])


async def test_the_window_follows_the_editor_and_writes_back(client: LanguageClient):
    path = client.root / "scene" / "main.mdl"
    uri = path.as_uri()
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="mdl", version=1, text=MODULE)
        )
    )
    opened = await client.workspace_execute_command_async(
        types.ExecuteCommandParams(command="mdl.previewMaterial", arguments=[uri, "plastic"])
    )
    assert opened["shown"], opened
    _, seen = await log_line(client, r"the preview shows `plastic` \(a new shader\)", 0)
    red, seen = await screenshot_centre(client, client.root / "red.png", seen)
    assert dominant(red) == 0, red

    # An unsaved colour: the same shader, new parameter values.
    green_text = MODULE.replace("color(0.8, 0.05, 0.05)", "color(0.05, 0.8, 0.05)")
    change(client, uri, 2, green_text)
    _, seen = await log_line(client, r"shows `plastic` \(new parameter values, the same shader\)", seen)
    green, seen = await screenshot_centre(client, client.root / "green.png", seen)
    assert dominant(green) == 1, green

    # A syntax error: the window keeps its image and says where; the
    # editor gets the same error as a diagnostic.
    broken = green_text.replace("tint: base))", "tint: base)")
    change(client, uri, 3, broken)
    error, seen = await log_line(client, r"keeps its last image: `plastic` does not compile", seen)
    assert "main.mdl:" in error, error
    deadline = asyncio.get_running_loop().time() + PATIENCE
    while not any(d.severity == types.DiagnosticSeverity.Error for d in client.diagnostics.get(uri, [])):
        assert asyncio.get_running_loop().time() < deadline, client.diagnostics
        await asyncio.sleep(0.1)
    kept, seen = await screenshot_centre(client, client.root / "kept.png", seen)
    assert dominant(kept) == 1, kept

    # Fixed: shown again (the text is the last good one).
    change(client, uri, 4, green_text)
    _, seen = await log_line(client, r"the preview shows `plastic`", seen)

    # Write-back on, a panel value moved: the matching edit comes back.
    client.workspace_did_change_configuration(
        types.DidChangeConfigurationParams(
            settings={"mdl": {"searchPaths": [], "preview": {"path": PREVIEW, "writeBack": True}}}
        )
    )
    moved = await client.workspace_execute_command_async(
        types.ExecuteCommandParams(command="mdl.previewSetParameter", arguments=["base", [0.1, 0.2, 0.9]])
    )
    assert moved["requested"], moved
    written, seen = await log_line(client, r"the preview wrote `base = color\(0\.1, 0\.2, 0\.9\)` of `plastic`", seen)
    assert len(client.applied_edits) == 1, client.applied_edits
    edits = client.applied_edits[0].changes[uri]
    assert [e.new_text for e in edits] == ["color(0.1, 0.2, 0.9)"], edits
    blue_text = apply(green_text, edits[0])
    assert blue_text == MODULE.replace("color(0.8, 0.05, 0.05)", "color(0.1, 0.2, 0.9)"), blue_text
    change(client, uri, 5, blue_text)
    blue, seen = await screenshot_centre(client, client.root / "blue.png", seen)
    assert dominant(blue) == 2, blue

    # The cursor in another material: the window follows it.
    at_matte = types.Position(line=MODULE[: MODULE.index("matte")].count("\n"), character=18)
    client.protocol.notify("mdl/cursorMoved", {"textDocument": {"uri": uri}, "position": {"line": at_matte.line, "character": at_matte.character}})
    _, seen = await log_line(client, r"the preview follows the cursor to `matte`", seen)
    _, seen = await log_line(client, r"the preview shows `matte` \(a new shader\)", seen)

    # Pinned by the command: the cursor no longer moves it.
    await client.workspace_execute_command_async(
        types.ExecuteCommandParams(command="mdl.previewMaterial", arguments=[uri, "plastic", {"pin": True}])
    )
    _, seen = await log_line(client, r"the preview shows `plastic`", seen)
    before = len(client.log_messages)
    client.protocol.notify("mdl/cursorMoved", {"textDocument": {"uri": uri}, "position": {"line": at_matte.line, "character": at_matte.character}})
    # A screenshot after it: the notification was handled before it.
    await screenshot_centre(client, client.root / "pinned.png", seen)
    followed = [m.message for m in client.log_messages[before:] if "follows the cursor" in m.message]
    assert not followed, followed

    # Each material's camera and environment are kept (here: in the
    # XDG_STATE_HOME that tests/protocol.sh makes), by module and name.
    views = pathlib.Path(os.environ["XDG_STATE_HOME"]) / "mdl-preview" / "views.json"
    kept = json.loads(views.read_text())["views"]
    module = str(path.resolve())
    assert {f"{module}::plastic", f"{module}::matte"} <= set(kept), kept
