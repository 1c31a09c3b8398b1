#!/usr/bin/env bash
# Python bindings, FreeCAD macro core and OpenSCAD pipeline tests (issue 10):
#   bash scripts/test-python.sh [pytest args]
# Installs numpy/pytest with pip when missing, builds libweft (and the CLI the
# bit-for-bit and OpenSCAD tests compare with) when missing, runs tests/python with
# WEFT_LIBRARY=target/release/libweft.so. Exits non-zero on failure, also when no test ran.
# FreeCAD (freecadcmd) and openscad tests skip with a reason when those are not installed
# (apt-get install -y freecad openscad).
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PYTHON:-python3}"
missing=()
"$PY" -c "import numpy" 2>/dev/null || missing+=(numpy)
"$PY" -c "import pytest" 2>/dev/null || missing+=(pytest)
if [ ${#missing[@]} -gt 0 ]; then
    "$PY" -m pip install --quiet "${missing[@]}"
fi
if [ ! -f target/release/libweft.so ]; then
    cargo build --release --lib
fi
if [ ! -x target/release/weft ]; then
    cargo build --release --bin weft
fi
export WEFT_LIBRARY="$PWD/target/release/libweft.so"
set +e
"$PY" -m pytest -ra tests/python "$@"
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
    echo "test-python: no tests were collected" >&2
    exit 1
fi
exit "$rc"
