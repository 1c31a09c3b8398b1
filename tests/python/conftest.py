"""Shared fixtures: the package from bindings/python, the library via WEFT_LIBRARY."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bindings" / "python"))
sys.path.insert(0, str(ROOT / "bindings" / "freecad"))
os.environ.setdefault("WEFT_LIBRARY", str(ROOT / "target" / "release" / "libweft.so"))

SADDLE = ROOT / "examples" / "data" / "saddle.obj"

#: Set by scripts/test-all.sh: a missing FreeCAD or OpenSCAD fails the test instead of
#: skipping it, so the test command cannot pass without running the real programs.
REQUIRE_REAL_PROGRAMS = os.environ.get("WEFT_REQUIRE_REAL_PROGRAMS") == "1"


def real_program(*names: str, package: str) -> str:
    """The path of the first of ``names`` on PATH; else skip, or fail when
    WEFT_REQUIRE_REAL_PROGRAMS=1."""
    for name in names:
        found = shutil.which(name)
        if found:
            return found
    msg = f"{names[0]} not installed (apt-get install -y {package})"
    if REQUIRE_REAL_PROGRAMS:
        pytest.fail(msg + "; WEFT_REQUIRE_REAL_PROGRAMS=1 requires it")
    pytest.skip(msg)
WEFT_CLI = ROOT / "target" / "release" / "weft"


def grid(nx: int, ny: int, f=lambda x, y: np.zeros_like(x)):
    """A regular (nx+1) x (ny+1) grid over [0, nx] x [0, ny], z = f(x, y), CCW triangles."""
    x, y = np.meshgrid(np.arange(nx + 1, dtype=float), np.arange(ny + 1, dtype=float))
    x, y = x.ravel(), y.ravel()
    pos = np.column_stack([x, y, f(x, y)])
    tri = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            b, c, d = a + 1, a + nx + 2, a + nx + 1
            tri += [(a, b, c), (a, c, d)]
    return pos, np.array(tri)


@pytest.fixture
def flat_grid():
    return grid(8, 6)


@pytest.fixture
def cylinder_patch():
    """A quarter of a cylinder of radius 10: developable, so the flattening is exact."""
    pos, tri = grid(12, 8)
    theta = pos[:, 0] / 12 * (np.pi / 2)
    r = 10.0
    return np.column_stack([r * np.cos(theta), r * np.sin(theta), pos[:, 1] * 2.0]), tri
