#!/usr/bin/env bash
# Runs every test of the project: the grammar's generated sources are
# current, tree-sitter's corpus and highlight tests, formatting, clippy and
# the workspace's Rust tests (the preview's on lavapipe). Checks against
# ../shared/corpus run when it exists.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
export PATH="$HOME/.cargo/bin:$PATH"

bash scripts/install-tools.sh

# The preview's renders and tests run on Mesa 25's lavapipe where there is
# no GPU (scripts/install-lavapipe.sh); a GPU driver the system has is used
# when VK_ICD_FILENAMES is set already.
if [ -z "${VK_ICD_FILENAMES:-}" ]; then
    lavapipe=$(bash scripts/install-lavapipe.sh)
    export VK_ICD_FILENAMES="$lavapipe/lvp_icd.json"
    export LD_LIBRARY_PATH="$lavapipe/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
# The preview window's test runs under a virtual X display.
if ! command -v xvfb-run >/dev/null 2>&1; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xvfb xauth
fi

# The preview's comparisons against Mitsuba 3 (preview/tests/mitsuba.rs)
# run scripts/mitsuba_reference.py with the python of a virtual environment
# that holds mitsuba 3.9.1 (variant scalar_rgb), made once.
mitsuba_venv="$HOME/.cache/mdl-lsp-tools/mitsuba-venv"
if ! "$mitsuba_venv/bin/python" -c 'import mitsuba, numpy; assert mitsuba.__version__ == "3.9.1"' >/dev/null 2>&1; then
    bash scripts/python-venv.sh "$mitsuba_venv"
    "$mitsuba_venv/bin/pip" install --quiet mitsuba==3.9.1 numpy
fi
export MDL_MITSUBA_PYTHON="$mitsuba_venv/bin/python"

js_runtime=native
if command -v node >/dev/null 2>&1; then js_runtime=node; fi

# A clean checkout gains nothing from incremental compilation, whose caches
# would take another gigabyte and a half of the disk.
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"

echo "== tree-sitter generate: the committed parser matches grammar.js"
(cd tree-sitter-mdl && tree-sitter generate --js-runtime "$js_runtime")
if ! git diff --quiet -- tree-sitter-mdl/src; then
    git --no-pager diff --stat -- tree-sitter-mdl/src
    echo "tree-sitter-mdl/src differs from what grammar.js generates: run tree-sitter generate and commit" >&2
    exit 1
fi

echo "== tree-sitter test"
(cd tree-sitter-mdl && tree-sitter test)

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== cargo clippy"
cargo clippy --workspace --all-targets --locked -- -D warnings

corpus="$root/../shared/corpus"
if [ -d "$corpus" ]; then
    export MDL_REQUIRE_CORPUS=1
    echo "== mdl-lsp parse over the shared corpus"
    cargo run --quiet --locked -p mdl-lsp -- parse "$corpus"
else
    echo "== no ../shared/corpus: the corpus checks are left out"
fi

echo "== cargo test"
cargo test --workspace --locked

echo "== the protocol surface with VS Code's and Neovim's capabilities (tests/protocol.sh, pytest-lsp)"
bash tests/protocol.sh

echo "== editors: the VS Code extension type-checks, passes its tests and packages (scripts/package-vscode.sh)"
vsix=$(bash scripts/package-vscode.sh)

echo "== editors: VS Code end to end (tests/editors/vscode.sh, code-server with the .vsix)"
MDL_VSIX="$vsix" bash tests/editors/vscode.sh

echo "== editors: Neovim 0.11 end to end (tests/editors/neovim.sh)"
bash tests/editors/neovim.sh

echo "== editors: the Helix set-up parses and its queries resolve"
python3 - <<'PYTHON'
import pathlib, tomllib
config = tomllib.loads(pathlib.Path("editors/helix/languages.toml").read_text())
language = next(l for l in config["language"] if l["name"] == "mdl")
assert language["language-servers"] == ["mdl-lsp"], language
assert config["language-server"]["mdl-lsp"]["command"] == "mdl-lsp"
assert any(g["name"] == language["grammar"] for g in config["grammar"])
queries = pathlib.Path("editors/helix/runtime/queries/mdl")
assert (queries / "highlights.scm").is_file(), queries
PYTHON

echo "== fuzzing: every target for 10 seconds (scripts/fuzz.sh, docs/fuzzing.md)"
bash scripts/fuzz.sh --seconds 10
