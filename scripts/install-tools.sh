#!/usr/bin/env bash
# Installs what the build and the tests need beyond a Rust toolchain:
# rustfmt and clippy, and the pinned tree-sitter CLI. Safe to run again.
set -euo pipefail

TREE_SITTER_CLI_VERSION=0.27.1
export PATH="$HOME/.cargo/bin:$PATH"

if ! command -v cargo >/dev/null 2>&1; then
    echo "install-tools: cargo is missing; install Rust with rustup first" >&2
    exit 1
fi
if command -v rustup >/dev/null 2>&1; then
    rustup component add rustfmt clippy >/dev/null 2>&1 || true
fi
# `tree-sitter generate` runs grammar.js with node when it is there and
# with its built-in QuickJS otherwise; `tree-sitter test` compiles the
# parser with the system C compiler.
if ! command -v cc >/dev/null 2>&1; then
    apt-get update -qq && apt-get install -y -qq gcc
fi
installed=$(tree-sitter --version 2>/dev/null | awk '{print $2}' || true)
if [ "$installed" != "$TREE_SITTER_CLI_VERSION" ]; then
    echo "install-tools: installing tree-sitter-cli $TREE_SITTER_CLI_VERSION (about 10 minutes)"
    cargo install tree-sitter-cli --version "$TREE_SITTER_CLI_VERSION" --locked
fi
