#!/usr/bin/env bash
# weft's C++ comparison tests (OpenMesh + CGAL), from a clean clone:
#   installs the missing Debian packages (as root; otherwise names them and fails), builds
#   libweft with `cargo build --release --lib` (honours CARGO_TARGET_DIR), configures and builds
#   tests/cpp + examples/cpp (build dir $WEFT_CPP_BUILD_DIR, default <repo>/build-cpp), runs
#   ctest and prints the weft-vs-CGAL tables. Exits non-zero on any failure.
# To test against an already built library instead of building it, set both
#   WEFT_INCLUDE_DIR (holding weft.h, weft.hpp) and WEFT_LIBRARY (libweft.so or libweft.a).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${WEFT_CPP_BUILD_DIR:-$repo/build-cpp}
start=$(date +%s)

missing=()
need_cmd() { command -v "$1" >/dev/null 2>&1 || missing+=("$2"); }
need_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed" || missing+=("$1"); }
need_cmd cmake cmake
need_cmd pkg-config pkg-config
need_cmd c++ g++
need_cmd readelf binutils
if command -v dpkg-query >/dev/null 2>&1; then
  need_pkg libcgal-dev
  need_pkg libopenmesh-dev
  need_pkg libeigen3-dev
fi
if ((${#missing[@]})); then
  if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null 2>&1; then
    echo "run.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq "${missing[@]}" >/dev/null
  else
    echo "run.sh: missing packages; install them with:  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

if [[ -n ${WEFT_INCLUDE_DIR:-} && -n ${WEFT_LIBRARY:-} ]]; then
  include=$WEFT_INCLUDE_DIR
  library=$WEFT_LIBRARY
else
  cargo=$(command -v cargo || echo "${CARGO_HOME:-$HOME/.cargo}/bin/cargo")
  if [[ ! -x $cargo ]]; then
    echo "run.sh: cargo not found (install Rust: https://rustup.rs)" >&2
    exit 1
  fi
  (cd "$repo" && "$cargo" build --release --lib --quiet)
  include=$repo/include
  library=${CARGO_TARGET_DIR:-$repo/target}/release/libweft.so
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$repo/tests/cpp" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DWEFT_INCLUDE_DIR="$include" -DWEFT_LIBRARY="$library" >/dev/null
cmake --build "$build" -j "$jobs"
built=$(date +%s)
# The comparison tests time weft against CGAL, so they run alone (RUN_SERIAL in CMakeLists).
ctest --test-dir "$build" --output-on-failure -j "$jobs"
for table in "$build"/table_generated.md "$build"/table_shared.md; do
  [[ -f $table ]] && { echo; cat "$table"; }
done
echo "run.sh: C++ tests passed; build $((built - start)) s, tests $(($(date +%s) - built)) s, total $(($(date +%s) - start)) s"
