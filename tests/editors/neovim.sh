#!/usr/bin/env bash
# End-to-end test of the Neovim set-up: Neovim 0.11 (scripts/install-neovim.sh)
# with tests/editors/neovim/init.lua alone (the shipped editors/neovim folder
# on the runtimepath and `vim.lsp.enable('mdl_lsp')`), the debug mdl-lsp on
# PATH (and the debug mdl-preview beside it, for the preview window, under
# Xvfb), in a copy of tests/editors/workspace. With ../shared/corpus present,
# it also opens a module that imports ::base from the 2019 corpus.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
export PATH="$HOME/.cargo/bin:$PATH"

nvim=$(bash scripts/install-neovim.sh)
cargo build --quiet --locked -p mdl-lsp --bin mdl-lsp -p mdl-preview --bin mdl-preview
# The preview window runs under a virtual display, on lavapipe where there
# is no GPU (as in scripts/test.sh).
if [ -z "${VK_ICD_FILENAMES:-}" ]; then
    lavapipe=$(bash scripts/install-lavapipe.sh)
    export VK_ICD_FILENAMES="$lavapipe/lvp_icd.json"
    export LD_LIBRARY_PATH="$lavapipe/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi

work=$(mktemp -d)
trap '[ -f "$work/xdg-state/nvim/lsp.log" ] && tail -c 4000 "$work/xdg-state/nvim/lsp.log" > /tmp/neovim-e2e-lsp.log; rm -rf "$work"' EXIT
cp -r tests/editors/workspace "$work/workspace"
# The repository is the workspace's root marker in lsp/mdl_lsp.lua.
git -C "$work/workspace" init --quiet
for dir in config data state cache runtime; do mkdir -p "$work/xdg-$dir"; done
# The parser is built by the runtime folder itself, as on a user's machine.
rm -rf editors/neovim/parser
mkdir -p target/editors-e2e

base_root=""
if [ -f "$root/../shared/corpus/mdl-sdk-2019/base.mdl" ]; then
    base_root="$root/../shared/corpus/mdl-sdk-2019"
fi

cd "$work/workspace"
env PATH="$root/target/debug:$PATH" \
    XDG_CONFIG_HOME="$work/xdg-config" XDG_DATA_HOME="$work/xdg-data" \
    XDG_STATE_HOME="$work/xdg-state" XDG_CACHE_HOME="$work/xdg-cache" \
    XDG_RUNTIME_DIR="$work/xdg-runtime" \
    MDL_SYSTEM_PATH="$base_root" MDL_USER_PATH="" MDL_TEST_BASE_ROOT="$base_root" \
    MDL_EDITOR_EXPECTED="$root/tests/editors/expected" MDL_EDITOR_ARTIFACTS="$root/target/editors-e2e" \
    timeout 180 xvfb-run --auto-servernum "$nvim" --headless -u "$root/tests/editors/neovim/init.lua" \
        -c "luafile $root/tests/editors/neovim/e2e.lua"

# The server closes its preview window when it exits (or, when Neovim had
# to kill it, the window closes at the end of its input): within seconds.
cd "$root"
for _ in $(seq 1 40); do
    pgrep -f "mdl-preview window --live --mdl $work" >/dev/null || break
    sleep 0.25
done
if pgrep -f "mdl-preview window --live --mdl $work" >/dev/null; then
    echo "not ok - the preview window outlived the language server" >&2
    pkill -f "mdl-preview window --live --mdl $work" || true
    exit 1
fi
echo "ok - the preview window closed with the language server"
