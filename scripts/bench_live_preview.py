"""The live preview's latencies (issue 16, point 6; docs/benchmarks.md):
an LSP client (pygls) drives mdl-lsp, which drives the real mdl-preview
window, on a corpus material that uses ::base, and times from the client's
side:

- a text edit of a parameter's default (`didChange`) to the window's
  compiled report, to the first frame that shows the edit and to its
  first whole sample (every pixel), the same shader with new parameter
  values;
- the same for a text edit of the material's code (a new shader);
- a parameter set as the panel sets it (`mdl.previewSetParameter`) to the
  next frame.

The window renders at 256x256 (a wrapper adds `--size 256x256`). Run under
a display, on lavapipe where there is no GPU, with the Python of the
pytest-lsp environment (tests/protocol.sh makes it):

    xvfb-run --auto-servernum ~/.cache/mdl-lsp-tools/pytest-lsp-1.0.1/bin/python \\
        scripts/bench_live_preview.py target/release/mdl-lsp target/release/mdl-preview \\
        ../shared/corpus/mdl-sdk-2019
"""

import argparse
import asyncio
import os
import pathlib
import re
import statistics
import sys
import tempfile
import time

from lsprotocol import types
from pygls.lsp.client import LanguageClient

MODULE = pathlib.Path("nvidia") / "core_definitions.mdl"
MATERIAL = "scratched_plastic"
PATIENCE = 600.0


class Log:
    """The server's log messages as they arrive, with their arrival times."""

    def __init__(self) -> None:
        self.messages: list[tuple[float, str]] = []
        self.seen = 0

    async def next(self, pattern: str) -> float:
        """When the next message after those seen matched `pattern`."""
        expression = re.compile(pattern, re.S)
        deadline = time.monotonic() + PATIENCE
        while time.monotonic() < deadline:
            for index in range(self.seen, len(self.messages)):
                at, message = self.messages[index]
                if expression.search(message):
                    self.seen = index + 1
                    return at
            await asyncio.sleep(0.001)
        tail = "\n".join(m for _, m in self.messages[self.seen:])
        raise SystemExit(f"no log message matched {pattern!r}; after the last match:\n{tail}")


def summary(name: str, milliseconds: list[float]) -> str:
    ordered = sorted(milliseconds)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return (
        f"{name}: n={len(ordered)} median {statistics.median(ordered):.0f} ms, "
        f"p95 {p95:.0f} ms, max {ordered[-1]:.0f} ms"
    )


async def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("server")
    parser.add_argument("preview")
    parser.add_argument("corpus", help="a search root holding nvidia/core_definitions.mdl and base.mdl")
    parser.add_argument("--edits", type=int, default=40)
    parser.add_argument("--rebuilds", type=int, default=10)
    arguments = parser.parse_args()
    corpus = pathlib.Path(arguments.corpus).resolve()
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="mdl-bench-live-"))
    wrapper = scratch / "mdl-preview-256"
    wrapper.write_text(
        f'#!/bin/sh\nexec "{pathlib.Path(arguments.preview).resolve()}" "$@" --size 256x256\n'
    )
    wrapper.chmod(0o755)

    log = Log()
    client = LanguageClient("bench-live-preview", "1")

    @client.feature(types.WINDOW_LOG_MESSAGE)
    def logged(params: types.LogMessageParams) -> None:
        log.messages.append((time.monotonic(), params.message))

    @client.feature(types.CLIENT_REGISTER_CAPABILITY)
    def register(params: types.RegistrationParams) -> None:
        return None

    environment = {
        **os.environ,
        "MDL_SYSTEM_PATH": "",
        "MDL_USER_PATH": "",
        "XDG_STATE_HOME": str(scratch / "state"),
        "XDG_CACHE_HOME": str(scratch / "cache"),
    }
    await client.start_io(str(pathlib.Path(arguments.server).resolve()), env=environment)
    await client.initialize_async(
        types.InitializeParams(
            capabilities=types.ClientCapabilities(),
            root_uri=scratch.as_uri(),
            initialization_options={"searchPaths": [str(corpus)], "preview": {"path": str(wrapper)}},
        )
    )
    client.initialized(types.InitializedParams())
    path = corpus / MODULE
    uri = path.as_uri()
    text = path.read_text()
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="mdl", version=1, text=text)
        )
    )
    opened = await client.workspace_execute_command_async(
        types.ExecuteCommandParams(command="mdl.previewMaterial", arguments=[uri, MATERIAL])
    )
    assert opened["shown"], opened
    await log.next(rf"the preview shows `{MATERIAL}` \(a new shader\)")
    await log.next(rf"the preview showed the edit of `{MATERIAL}` in a whole sample")

    declaration = text.index(f"export material {MATERIAL}(")
    default = text.index("color diffuse_color = color(.5)", declaration)
    version = 1

    def edited(new: str, old: str, at: int) -> str:
        return text[:at] + new + text[at + len(old):]

    def change(new_text: str) -> float:
        nonlocal version
        version += 1
        sent = time.monotonic()
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
                content_changes=[types.TextDocumentContentChangeWholeDocument(text=new_text)],
            )
        )
        return sent

    old_default = "color diffuse_color = color(.5)"
    async def edit(new_text: str, compiled_pattern: str) -> tuple[float, float, float]:
        """From didChange to the compiled report, to the first frame that
        shows the edit and to its first whole sample, in milliseconds."""
        sent = change(new_text)
        compiled = await log.next(compiled_pattern)
        first = await log.next(rf"the preview showed the edit of `{MATERIAL}` in (its first frame|a whole sample)")
        if "whole sample" in log.messages[log.seen - 1][1]:
            whole = first
        else:
            whole = await log.next(rf"the preview showed the edit of `{MATERIAL}` in a whole sample")
        return ((compiled - sent) * 1000, (first - sent) * 1000, (whole - sent) * 1000)

    compiles, defaults, default_wholes = [], [], []
    for index in range(arguments.edits):
        grey = 0.3 + 0.01 * (index % 40)
        times = await edit(
            edited(f"color diffuse_color = color({grey:.2f})", old_default, default),
            rf"the preview shows `{MATERIAL}` \(new parameter values",
        )
        compiles.append(times[0])
        defaults.append(times[1])
        default_wholes.append(times[2])

    # A change of code: the diffuse tint scaled, and back.
    tint = text.index("tint: diffuse_color", declaration)
    rebuilds, rebuild_compiles, rebuild_wholes = [], [], []
    for index in range(arguments.rebuilds):
        factor = 0.9 if index % 2 == 0 else 0.8
        times = await edit(
            edited(f"tint: diffuse_color * {factor}", "tint: diffuse_color", tint),
            rf"the preview shows `{MATERIAL}` \(a new shader\)",
        )
        rebuild_compiles.append(times[0])
        rebuilds.append(times[1])
        rebuild_wholes.append(times[2])

    sliders = []
    for index in range(arguments.edits):
        value = 0.2 + 0.015 * (index % 40)
        sent = time.monotonic()
        await client.workspace_execute_command_async(
            types.ExecuteCommandParams(
                command="mdl.previewSetParameter", arguments=["diffuse_color", [value, 0.3, 0.2]]
            )
        )
        shown = await log.next(rf"the preview showed the new parameter value of `{MATERIAL}`")
        sliders.append((shown - sent) * 1000)

    print(f"{MODULE} `{MATERIAL}` at 256x256, VK_ICD_FILENAMES={os.environ.get('VK_ICD_FILENAMES', 'unset')}")
    print(summary("didChange of a default -> compiled (log)", compiles))
    print(summary("didChange of a default -> first frame showing it", defaults))
    print(summary("didChange of a default -> first whole sample", default_wholes))
    print(summary("didChange of code -> compiled (log)", rebuild_compiles))
    print(summary("didChange of code -> first frame showing it", rebuilds))
    print(summary("didChange of code -> first whole sample", rebuild_wholes))
    print(summary("set parameter -> next frame", sliders))
    await client.shutdown_async(None)
    client.exit(None)
    await client.stop()


if __name__ == "__main__":
    asyncio.run(main())
    sys.exit(0)
