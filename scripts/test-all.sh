#!/usr/bin/env bash
# The one test command of weft, for a fresh Debian/Ubuntu machine with Rust (rustup or a
# distribution toolchain):
#
#   bash scripts/test-all.sh
#
# 1. system packages (C toolchain, CMake, CGAL/OpenMesh/valgrind for the C/C++ tests, FreeCAD
#    and OpenSCAD): installs the missing ones with apt-get when run as root (running
#    `apt-get update` once, only if something is missing); otherwise names them and stops;
# 2. the Rust toolchain (and the nightly one for steps 10-11, installed with rustup);
# 3. cargo fmt --check;  4. cargo clippy --all-targets --features bench -- -D warnings (every
#    target, weft-bench too), then cargo clippy -- -D warnings (the library and `weft` as
#    shipped, without the test-only features that make internals public);
# 5. the Python test dependencies (pip, tests/requirements.txt);
# 6. cargo test --release --no-fail-fast --features bench (every test binary runs even after
#    a failure; the feature adds weft-bench and its tests), then bash scripts/serial-bits.sh
#    (the library without the `parallel` feature: no rayon, and the default build's bits);
# 7. bash tests/c/run.sh (the C ABI: ctest, ASan+UBSan, TSan suppressions, valgrind,
#    install/consumer with --strip and pkg-config; without tests/cpp, which step 8 runs);
# 8. bash tests/cpp/run.sh (C++ with OpenMesh, compared against CGAL's parameterizations);
# 9. bash scripts/test-python.sh (the Python package in a fresh venv, the FreeCAD addon in
#    freecadcmd, the OpenSCAD import);
# 10. bash scripts/fuzz-smoke.sh (60 s over every fuzz target); 11. bash scripts/miri.sh.
# Prints a summary with the time of every step. Budget: under 25 minutes on 2 cores.
#
# Extra Debian packages for the C/C++ tests may be listed, one per line (# comments
# allowed), in tests/c/packages.txt; they are checked and installed the same way.
# FreeCAD (freecadcmd) and OpenSCAD are required too: the Python step runs the FreeCAD addon
# and the OpenSCAD import against the real programs, with WEFT_REQUIRE_REAL_PROGRAMS=1 so
# that a missing one fails instead of skipping (apt-get install -y freecad openscad: about
# 1.5 minutes, 250 packages, on a Debian 12 machine with a warm mirror).
set -euo pipefail
cd "$(dirname "$0")/.."

steps=()
started=$(date +%s)
current=""

summary() {
    local status=$?
    echo
    echo "== summary =="
    local s
    for s in "${steps[@]}"; do
        echo "  $s"
    done
    if [ "$status" -ne 0 ] && [ -n "$current" ]; then
        echo "  FAILED  $current (exit status $status)"
    fi
    echo "  total $(( $(date +%s) - started )) s"
    if [ "$status" -eq 0 ]; then
        echo "ALL TESTS PASSED"
    else
        echo "TESTS FAILED"
    fi
}
trap summary EXIT

step() {
    current="$1"
    shift
    echo
    echo "== $current: $* =="
    local t0
    t0=$(date +%s)
    "$@"
    steps+=("ok      $current ($(( $(date +%s) - t0 )) s)")
    current=""
}

# --- 1.-2. system packages, Rust toolchain ---------------------------------------------
# The Rust build needs a C toolchain (linker, the `cc` crate); the C tests need CMake too.
required=(gcc g++ make pkg-config)
if [ -f tests/c/run.sh ] || [ -d cmake ]; then
    required+=(cmake)
fi
# the real-program tests of the Python step (tests/python/test_freecad.py, test_openscad.py)
required+=(freecad openscad)
if [ -f tests/c/packages.txt ]; then
    while read -r pkg _; do
        case "$pkg" in ''|'#'*) continue ;; esac
        required+=("$pkg")
    done < tests/c/packages.txt
fi

is_installed() {
    if command -v dpkg-query >/dev/null 2>&1; then
        dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"
    else
        command -v "$1" >/dev/null 2>&1
    fi
}

check_packages() {
    local missing=() pkg
    for pkg in "${required[@]}"; do
        is_installed "$pkg" || missing+=("$pkg")
    done
    if [ ${#missing[@]} -eq 0 ]; then
        echo "all present: ${required[*]}"
        return 0
    fi
    echo "missing system packages: ${missing[*]}"
    if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get update
        apt-get install -y --no-install-recommends "${missing[@]}"
    else
        echo "run as root to install them, or install them yourself:" >&2
        echo "  sudo apt-get install -y ${missing[*]}" >&2
        return 1
    fi
}

check_rust() {
    if ! command -v cargo >/dev/null 2>&1; then
        echo "cargo not found: install Rust (https://rustup.rs) first" >&2
        return 1
    fi
    local comp
    for comp in rustfmt clippy; do
        local probe=fmt
        [ "$comp" = clippy ] && probe=clippy
        if ! cargo "$probe" --version >/dev/null 2>&1; then
            if command -v rustup >/dev/null 2>&1; then
                rustup component add "$comp"
            else
                echo "cargo $probe is missing: install the Rust component $comp" \
                     "(rustup component add $comp, or apt-get install rust-$comp)" >&2
                return 1
            fi
        fi
    done
    cargo --version
}

step "system packages" check_packages
step "rust toolchain" check_rust

# --- 3.-6. Rust: format, clippy, Python test deps, the Rust tests ---------------------------
step "format" cargo fmt --check
step "clippy" cargo clippy --all-targets --features bench -- -D warnings
step "clippy (library and weft as shipped)" cargo clippy -- -D warnings
# ezdxf reads our DXF back in tests/integration/export.rs (a reader not written here).
step "python test deps" python3 -m pip install --quiet -r tests/requirements.txt
step "rust tests" cargo test --release --no-fail-fast --features bench
# Reuses the example that step built; rebuilds weft alone without the feature.
step "serial build (no rayon): the parallel build's bits" bash scripts/serial-bits.sh

# --- 7.-9. C, C++, Python -------------------------------------------------------------------
if [ -f tests/c/run.sh ]; then
    # WEFT_C_WITH_CPP=OFF: the weft CMake project would build and run tests/cpp as well,
    # which the next step does (standalone, against the same library); twice only doubled
    # the time of the CGAL build and of the comparisons.
    step "C tests" env WEFT_C_WITH_CPP=OFF bash tests/c/run.sh
else
    steps+=("skipped C tests (tests/c/run.sh not present)")
fi
# C++ against CGAL and OpenMesh (installs libcgal-dev, libopenmesh-dev, libeigen3-dev).
step "C++ tests (CGAL, OpenMesh)" bash tests/cpp/run.sh
# Python bindings (ctypes), `pip install bindings/python` in a fresh venv, the FreeCAD addon
# in real freecadcmd and the OpenSCAD pipeline in real openscad (pytest; step 1 installed
# both programs, and WEFT_REQUIRE_REAL_PROGRAMS=1 turns a skip for a missing one into a failure).
step "python bindings (venv, FreeCAD, OpenSCAD)" env WEFT_REQUIRE_REAL_PROGRAMS=1 bash scripts/test-python.sh

# --- 10.-11. robustness: fuzz smoke + Miri -----------------------------------------------
# >>> robustness block (scripts/fuzz-smoke.sh, scripts/miri.sh) >>>
# Both need the nightly toolchain (+ cargo-fuzz, + miri); each installs what it can and
# prints "SKIPPED ..." naming what is missing instead of failing when it cannot (offline).
step "fuzz smoke (60 s of fuzzing after the instrumented build)" bash scripts/fuzz-smoke.sh
step "miri" bash scripts/miri.sh
# <<< robustness block <<<
