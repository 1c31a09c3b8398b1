#!/usr/bin/env bash
# Python bindings, packaging (pip install into a fresh venv), FreeCAD addon and OpenSCAD
# pipeline tests:
#   bash scripts/test-python.sh [pytest args]
# Installs numpy/pytest with pip when missing, builds the CLI (the bit-for-bit and OpenSCAD
# tests compare with it) and libweft, runs tests/python with
# WEFT_LIBRARY=target/release/libweft.so. Exits non-zero on failure, also when no test ran.
# FreeCAD (freecadcmd) and openscad tests skip with a reason when those are not installed
# (apt-get install -y freecad openscad), and fail instead with WEFT_REQUIRE_REAL_PROGRAMS=1
# (scripts/test-all.sh sets it). The venv test's `pip install` fetches setuptools from PyPI
# (build isolation); offline, WEFT_PIP_OFFLINE=1 uses --no-build-isolation (needs setuptools
# >= 61 and wheel installed for python3).
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PYTHON:-python3}"
missing=()
"$PY" -c "import numpy" 2>/dev/null || missing+=(numpy)
"$PY" -c "import pytest" 2>/dev/null || missing+=(pytest)
if [ ${#missing[@]} -gt 0 ]; then
    "$PY" -m pip install --quiet "${missing[@]}"
fi
# Both builds are no-ops when target/ is fresh. The library comes last, with the very command
# the venv test's `pip install` runs (bindings/python/setup.py), so that one is a no-op too
# (a different target set can make cargo relink the library).
cargo build --release --bin weft
cargo build --release --lib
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
