#!/usr/bin/env bash
# weft without the `parallel` feature: builds the library with no rayon at all (checked in
# the dependency tree) and compares what it computes with the default, multi-threaded build,
# bit for bit: examples/build_bits.rs prints a hash of every stage's floats (flatten, grain
# flatten, metrics, isolines, OBJ text and reading, deformer, garment) and the two outputs must
# be equal.
#
# The parallel run uses the features of the test command's Rust test step (`--features
# bench`), whose build of the example it reuses; the serial one rebuilds weft alone.
set -euo pipefail
cd "$(dirname "$0")/.."

out=target/serial-bits
mkdir -p "$out"

rayon_crates=$(cargo tree --no-default-features -e normal --prefix none | grep -c '^rayon' || true)
if [ "$rayon_crates" -ne 0 ]; then
    echo "the build without the parallel feature still depends on rayon:" >&2
    cargo tree --no-default-features -e normal -i rayon >&2 || true
    exit 1
fi
echo "no rayon without the parallel feature"

cargo run --quiet --release --features bench --example build_bits \
    > "$out/parallel.txt" 2> "$out/parallel.err"
# Code only the parallel build uses shows up as warnings here (clippy -D warnings runs on the
# default build only): they fail the step.
cargo build --quiet --release --no-default-features --features test-meshes --example build_bits \
    2> "$out/serial-build.log" || { cat "$out/serial-build.log" >&2; exit 1; }
if grep -q '^warning' "$out/serial-build.log"; then
    cat "$out/serial-build.log" >&2
    echo "the build without the parallel feature has warnings" >&2
    exit 1
fi
cargo run --quiet --release --no-default-features --features test-meshes --example build_bits \
    > "$out/serial.txt" 2> "$out/serial.err"
cat "$out/parallel.err" "$out/serial.err"
if ! cmp -s "$out/parallel.txt" "$out/serial.txt"; then
    echo "the serial build computes other bits than the parallel one:" >&2
    diff "$out/parallel.txt" "$out/serial.txt" >&2 || true
    exit 1
fi
# The example set 2 threads: the parallel build computes with them, the serial one accepts
# the count and stays on the calling thread (on Linux, where /proc lists the threads, the
# process never had another one).
grep -qx 'weft::threads() = 2' "$out/parallel.err"
grep -qx 'weft::threads() = 1' "$out/serial.err" \
    || { echo "the serial build reports another thread count than 1" >&2; exit 1; }
if grep -q '^threads in this process' "$out/serial.err"; then
    grep -qx 'threads in this process = 1' "$out/serial.err" \
        || { echo "the serial build started a thread" >&2; exit 1; }
fi
cat "$out/serial.txt"
echo "serial build: the bits of the parallel build ($(wc -l < "$out/serial.txt") stages)"
