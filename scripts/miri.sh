#!/usr/bin/env bash
# Miri over the pure-Rust core on small meshes: tests/robustness_miri.rs (OBJ/OFF parsing,
# array checks, topology + validation, the Chebyshev local-step projection, the C ABI's mesh
# and constraint calls with their pointer checks and the thread-local last error).
# Excluded, and why: the sparse Cholesky (faer uses SIMD intrinsics and is far too slow under
# Miri), so LSCM, the global step and Solver::step; FaceGeometry and the other rayon loops
# (run, but too slowly to be worth it). Those run natively under ASan/UBSan/valgrind (C tests)
# and libFuzzer+ASan (fuzz targets).
# --no-default-features --features parallel: the library as shipped, without the
# command-line tool's dependencies (clap, indicatif, plotters), which Miri would otherwise
# build for nothing (cold, 291 -> 245 s of CPU here).
# Needs nightly with the miri component; when it cannot be installed (offline), prints
# "SKIPPED: ..." naming what is missing and exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."

skip() { echo "SKIPPED miri: $*"; exit 0; }

if ! cargo +nightly miri --version >/dev/null 2>&1; then
    if ! command -v rustup >/dev/null 2>&1; then
        skip "rustup is not available to install nightly + miri"
    fi
    if ! rustup toolchain install nightly --profile minimal --component miri,rust-src >/dev/null 2>&1 \
        && ! rustup component add --toolchain nightly miri rust-src >/dev/null 2>&1; then
        skip "the nightly toolchain with the miri component could not be installed (offline?)"
    fi
fi
cargo +nightly miri setup >/dev/null 2>&1 || skip "cargo miri setup failed (needs rust-src; offline?)"
# Building the dependencies for Miri is nearly all of this step (about 2 minutes cold on
# 2 cores, against 4 s for the tests). As for the fuzz build, the target dir lives outside
# the checkout so that a fresh clone on the same machine reuses them; cargo's fingerprints
# rebuild weft itself and whatever else changed. WEFT_MIRI_TARGET_DIR overrides the place.
target_dir=${WEFT_MIRI_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/weft/miri-target}
mkdir -p "$target_dir"
MIRIFLAGS="${MIRIFLAGS:--Zmiri-strict-provenance}" \
    cargo +nightly miri test --target-dir "$target_dir" --no-default-features --features parallel --test robustness_miri
