#!/usr/bin/env bash
# The C side of weft's tests, from a clean clone:
#   configure cmake/ (build dir $WEFT_C_BUILD_DIR, default <repo>/build-c), build the library
#   through cargo (release; reuses $CARGO_TARGET_DIR or <repo>/target), the C/C++ tests and
#   examples, then ctest: C API (static and shared), C++ wrapper (gcc and clang, with and
#   without exceptions), ASan+UBSan, valgrind,
#   the example, install + consumer (CMake and pkg-config); and tests/cpp (OpenMesh + CGAL),
#   which the weft CMake project adds too, unless WEFT_C_WITH_CPP=OFF (scripts/test-all.sh
#   sets it: its next step, tests/cpp/run.sh, builds and runs those tests standalone).
# Missing Debian packages are installed with apt-get when run as root; otherwise the script
# says which to install and fails. Exits non-zero on any failure.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${WEFT_C_BUILD_DIR:-$repo/build-c}
start=$(date +%s)

missing=()
need() { command -v "$1" >/dev/null 2>&1 || missing+=("$2"); }
need cmake cmake
need pkg-config pkg-config
need valgrind valgrind
need cc gcc
need c++ g++
need clang++ clang   # weft.hpp is compiled with clang too (cpp_header_clang_* tests)
if ((${#missing[@]})); then
  if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null 2>&1; then
    echo "run.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq "${missing[@]}" >/dev/null
  else
    echo "run.sh: missing tools; install them with:  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi
if ! command -v cargo >/dev/null 2>&1 && [[ ! -x ${CARGO_HOME:-$HOME/.cargo}/bin/cargo ]]; then
  echo "run.sh: cargo not found (install Rust: https://rustup.rs)" >&2
  exit 1
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$repo/cmake" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWEFT_BUILD_TESTS=ON \
  -DWEFT_BUILD_CPP_TESTS="${WEFT_C_WITH_CPP:-ON}" >/dev/null
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs"
echo "run.sh: C side passed in $(($(date +%s) - start)) s"
