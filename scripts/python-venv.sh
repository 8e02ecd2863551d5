#!/usr/bin/env bash
# Makes a Python virtual environment at $1 (replacing what is there),
# installing Debian's python3-venv first where python3 cannot make one.
set -euo pipefail
venv="$1"
rm -rf "$venv"
mkdir -p "$(dirname "$venv")"
if ! python3 -m venv "$venv" >&2; then
    rm -rf "$venv"
    apt-get update -qq >&2 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >&2
    python3 -m venv "$venv" >&2
fi
