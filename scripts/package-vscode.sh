#!/usr/bin/env bash
# Builds the VS Code extension into a .vsix that holds the linux-x64
# mdl-lsp: the release binary (cargo), the extension type-checked, tested
# and bundled (npm, esbuild), packaged with @vscode/vsce. Prints the path of
# the .vsix (target/vscode/mdl-lsp-linux-x64-VERSION.vsix). Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
export PATH="$HOME/.cargo/bin:$PATH"

if ! command -v npm >/dev/null 2>&1; then
    apt-get update -qq >&2 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm >&2
fi

cargo build --quiet --release --locked -p mdl-lsp --bin mdl-lsp >&2

cd vscode-extension
npm ci --no-audit --no-fund --loglevel=error >&2
npm run --silent check >&2
npm test --silent >&2 2>&1 | tail -n 8 >&2
# The server's binary, and the diagnostics' documentation where the server
# links to it (../share/doc/mdl-lsp/diagnostics.md beside the binary).
rm -rf server share
mkdir -p server share/doc/mdl-lsp
cp "$root/target/release/mdl-lsp" server/mdl-lsp
strip server/mdl-lsp 2>/dev/null || true
cp "$root/docs/diagnostics.md" share/doc/mdl-lsp/diagnostics.md
version=$(node -p 'require("./package.json").version')
mkdir -p "$root/target/vscode"
vsix="$root/target/vscode/mdl-lsp-linux-x64-$version.vsix"
npx vsce package --target linux-x64 --out "$vsix" >&2
echo "$vsix"
