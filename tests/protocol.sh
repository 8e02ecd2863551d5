#!/usr/bin/env bash
# The protocol surface test (tests/protocol/): pytest-lsp drives the debug
# mdl-lsp with the recorded client capabilities of VS Code and Neovim 0.11
# through every request of docs/server.md. Installs pytest-lsp into a
# virtual environment of its own, once.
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
cargo build --quiet --locked -p mdl-lsp --bin mdl-lsp
MDL_LSP="$root/target/debug/mdl-lsp" "$venv/bin/pytest" -q -p no:cacheprovider \
    -c tests/protocol/pytest.ini tests/protocol/test_protocol_surface.py
