#!/usr/bin/env bash
# Runs the fuzz targets (fuzz/, cargo-fuzz with libFuzzer on the nightly
# toolchain; their properties are mdl-fuzzing's), each for SECONDS:
#
#   bash scripts/fuzz.sh [--seconds N] [TARGET...]
#
# Seeds come from `fuzz-seeds` (with ../shared/corpus where it exists) and
# the kept regressions; what a campaign finds new is kept in
# fuzz/corpus/TARGET for the next one. A target that breaks its property
# leaves its input in fuzz/artifacts/TARGET/ and fails the run; minimise
# it (`cargo +nightly fuzz tmin TARGET FILE`), fix the bug and keep the
# minimised input in fuzzing/regressions/TARGET/, which the stable tests
# replay. Installs the nightly toolchain and cargo-fuzz where missing.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
export PATH="$HOME/.cargo/bin:$PATH"

seconds=20
targets=()
while [ $# -gt 0 ]; do
    case "$1" in
        --seconds) seconds=$2; shift 2 ;;
        *) targets+=("$1"); shift ;;
    esac
done

if ! rustup run nightly rustc --version >/dev/null 2>&1; then
    rustup toolchain install nightly --profile minimal
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --version 0.13.2 --locked
fi

seeds="$root/target/fuzz-seeds"
rm -rf "$seeds"
corpus_flag=()
if [ -d "$root/../shared/corpus" ]; then corpus_flag=(--corpus "$root/../shared/corpus"); fi
cargo run --quiet --locked -p mdl-fuzzing --bin fuzz-seeds -- "$seeds" "${corpus_flag[@]}"

if [ ${#targets[@]} -eq 0 ]; then
    mapfile -t targets < <(cd fuzz && cargo +nightly fuzz list)
fi
# One build for every target: they share all their dependencies.
(cd fuzz && cargo +nightly fuzz build)
binaries="$root/fuzz/target/$(rustc -vV | sed -n 's/^host: //p')/release"

failed=()
for target in "${targets[@]}"; do
    mkdir -p "fuzz/corpus/$target" "fuzz/artifacts/$target" "fuzzing/regressions/$target" "$seeds/$target"
    echo "== fuzz $target for ${seconds}s"
    # Inputs are cut to 8 KiB of MDL (the corpus' largest modules are
    # longer, and every query is asked of each input), 32 KiB of protocol
    # and 64 KiB of files; an input that takes 20 s or 2 GiB is a finding,
    # as a crash is. The workspace a target keeps for the process is no
    # leak.
    case "$target" in
        analysis | compiler) max_len=8192 ;;
        lsp_messages | lsp_framing) max_len=32768 ;;
        *) max_len=65536 ;;
    esac
    log="$root/target/fuzz-$target.log"
    status=0
    # The binaries run as built above, so that editing the sources while
    # a campaign runs does not rebuild them.
    (cd fuzz && ASAN_OPTIONS=detect_leaks=0 "$binaries/$target" \
        "corpus/$target" "$seeds/$target" "$root/fuzzing/regressions/$target" \
        -max_total_time="$seconds" -max_len="$max_len" -timeout=20 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="artifacts/$target/") >"$log" 2>&1 || status=$?
    grep -aE '^(#[0-9]+ *(INITED|DONE)|stat::number_of_executed_units|==[0-9]+== ERROR|SUMMARY|Test unit written|thread .* panicked)' "$log" || true
    if [ "$status" -ne 0 ]; then
        tail -40 "$log"
        failed+=("$target")
    fi
done

if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz: ${failed[*]} broke their properties; the inputs are in fuzz/artifacts/ (logs: target/fuzz-TARGET.log)" >&2
    exit 1
fi
echo "fuzz: every target held its property for ${seconds}s"
