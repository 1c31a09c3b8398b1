"""Shared fixtures: the package from bindings/python, the library via WEFT_LIBRARY."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bindings" / "python"))
sys.path.insert(0, str(ROOT / "bindings" / "freecad"))
os.environ.setdefault("WEFT_LIBRARY", str(ROOT / "target" / "release" / "libweft.so"))

SADDLE = ROOT / "examples" / "data" / "saddle.obj"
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
