#!/usr/bin/env bash
# Smoke run of weft's cargo-fuzz targets (fuzz/): FUZZ_TOTAL_SECONDS (default 60) of fuzzing
# divided evenly among the targets (FUZZ_SECONDS per target overrides the share), over each
# target's in-tree corpus fuzz/corpus/<target>, seeds only read (new inputs go to a scratch
# dir). Any crash, leak, timeout or out-of-memory fails the script; the reproducer lands in
# fuzz/artifacts/<target>/.
# Needs the nightly toolchain and cargo-fuzz; when they are missing and cannot be installed
# (offline), prints "SKIPPED: ..." naming what is missing and exits 0.
#
# Long runs, e.g. an hour per target (the same build, limits and scratch corpora):
#   FUZZ_SECONDS=3600 bash scripts/fuzz-smoke.sh
# or one target, keeping what it finds in its corpus (minimise it with
# `cargo +nightly fuzz cmin <target>` before committing):
#   cargo +nightly fuzz run --target-dir ~/.cache/weft/fuzz-target <target> \
#       fuzz/corpus/<target> -- -max_total_time=3600 -rss_limit_mb=2048 -timeout=20
# Reproduce a crash: the same command with fuzz/artifacts/<target>/<file> for the corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(obj_off_reader validator c_api_sequence stl_reader seams_reader handles_reader
    isolines_options garment_reader)
total=${FUZZ_TOTAL_SECONDS:-60}
seconds=${FUZZ_SECONDS:-$(( total / ${#targets[@]} ))}
(( seconds >= 1 )) || seconds=1

skip() { echo "SKIPPED fuzz smoke: $*"; exit 0; }

if ! cargo +nightly --version >/dev/null 2>&1; then
    if command -v rustup >/dev/null 2>&1 && rustup toolchain install nightly --profile minimal >/dev/null 2>&1; then
        echo "installed the nightly toolchain"
    else
        skip "the nightly Rust toolchain is not installed and 'rustup toolchain install nightly' failed (offline?)"
    fi
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    if ! cargo install cargo-fuzz --locked >/dev/null 2>&1; then
        skip "cargo-fuzz is not installed and 'cargo install cargo-fuzz' failed (offline?)"
    fi
fi
# The instrumented build is most of this script's time (about 5 minutes cold on 2 cores:
# every dependency is rebuilt with the sanitizer). Its target dir lives outside the
# checkout so that a fresh clone on the same machine reuses it; cargo's fingerprints
# rebuild whatever changed. WEFT_FUZZ_TARGET_DIR overrides the place.
target_dir=${WEFT_FUZZ_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/weft/fuzz-target}
mkdir -p "$target_dir"
fuzz=(cargo +nightly fuzz)
"${fuzz[@]}" build --target-dir "$target_dir" >/dev/null 2>&1 \
    || "${fuzz[@]}" build --target-dir "$target_dir"   # show errors on failure
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for t in "${targets[@]}"; do
    mkdir -p "$scratch/$t"
    echo "fuzz $t: ${seconds}s"
    "${fuzz[@]}" run --target-dir "$target_dir" "$t" "$scratch/$t" "fuzz/corpus/$t" -- \
        -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 \
        >"$scratch/$t.log" 2>&1 || { tail -60 "$scratch/$t.log"; echo "fuzz $t FAILED"; exit 1; }
    grep -E "^stat::number_of_executed_units" "$scratch/$t.log" || true
done
echo "fuzz smoke passed"
