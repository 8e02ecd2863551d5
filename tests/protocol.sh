#!/usr/bin/env bash
# The protocol tests (tests/protocol/), pytest-lsp against the debug
# mdl-lsp: the surface of docs/server.md with the recorded client
# capabilities of VS Code and Neovim 0.11, and the live preview with the
# real debug mdl-preview window under Xvfb (on lavapipe where there is no
# GPU, as in scripts/test.sh). Installs pytest-lsp into a virtual
# environment of its own, once.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
export PATH="$HOME/.cargo/bin:$PATH"

venv="$HOME/.cache/mdl-lsp-tools/pytest-lsp-1.0.1"
if ! "$venv/bin/python" -c 'import importlib.metadata as m; assert m.version("pytest-lsp") == "1.0.1"' >/dev/null 2>&1; then
    bash scripts/python-venv.sh "$venv"
    "$venv/bin/pip" install --quiet pytest-lsp==1.0.1 pygls==3.0.0 lsprotocol==2025.0.0 \
        pytest==9.2.0 pytest-asyncio==1.5.0
fi
cargo build --quiet --locked -p mdl-lsp --bin mdl-lsp -p mdl-preview --bin mdl-preview
if [ -z "${VK_ICD_FILENAMES:-}" ]; then
    lavapipe=$(bash scripts/install-lavapipe.sh)
    export VK_ICD_FILENAMES="$lavapipe/lvp_icd.json"
    export LD_LIBRARY_PATH="$lavapipe/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
if ! command -v xvfb-run >/dev/null 2>&1; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xvfb xauth
fi
state=$(mktemp -d)
trap 'rm -rf "$state"' EXIT
# The window keeps its views under XDG_STATE_HOME: a temporary one here.
MDL_LSP="$root/target/debug/mdl-lsp" MDL_PREVIEW="$root/target/debug/mdl-preview" \
    MDL_SYSTEM_PATH="" MDL_USER_PATH="" XDG_STATE_HOME="$state" \
    xvfb-run --auto-servernum "$venv/bin/pytest" -q -p no:cacheprovider \
    -c tests/protocol/pytest.ini tests/protocol/test_protocol_surface.py tests/protocol/test_live_preview.py
