"""weft in processes forked by multiprocessing (the default start method on Linux before
Python 3.14) after the parent has flattened: the children's results equal the parent's bit
for bit. A child that hangs (the worker pool did not survive the fork) fails on the
timeout of ``AsyncResult.get``."""

from __future__ import annotations

import multiprocessing
import os
import sys

import numpy as np
import pytest

import weft
from conftest import grid

# Generous: the children flatten in well under a second.
TIMEOUT_SECONDS = int(os.environ.get("WEFT_TEST_FORK_TIMEOUT", "120"))

pytestmark = [
    pytest.mark.skipif(sys.platform == "win32", reason="no fork() on Windows"),
    # Python 3.12+ warns on any fork of a process with threads; weft's own are the point of
    # this test and are rebuilt in the child.
    pytest.mark.filterwarnings("ignore:This process .* is multi-threaded:DeprecationWarning"),
]


def bulged_cylinder():
    """16800 faces (above the size where mesh setup goes parallel), not developable."""
    pos, tri = grid(120, 70)
    theta, z = pos[:, 0] / 120 * 2.0, pos[:, 1] / 70 * 1.5
    r = 1.0 + 0.3 * np.sin(np.pi * z / 1.5)
    return np.column_stack([r * np.cos(theta), r * np.sin(theta), z]), tri


def flatten(_task: int = 0) -> tuple[bytes, bytes, int]:
    """The uv and per-face errors as raw bytes (for a bit-for-bit comparison), iterations."""
    mesh = weft.Mesh(*bulged_cylinder())
    mesh.validate()
    solver = weft.Solver(mesh, max_iterations=30)
    report = solver.flatten()
    return solver.uv().tobytes(), solver.face_errors().tobytes(), report.iterations


def test_forked_children_flatten_like_the_parent():
    uv, errors, iterations = flatten()
    assert iterations > 1
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(2) as pool:
        pending = [pool.apply_async(flatten, (k,)) for k in range(4)]
        try:
            results = [p.get(timeout=TIMEOUT_SECONDS) for p in pending]
        except multiprocessing.TimeoutError:
            pool.terminate()
            pytest.fail(f"a forked child did not finish a flattening within {TIMEOUT_SECONDS} s")
    for child_uv, child_errors, child_iterations in results:
        assert child_iterations == iterations
        assert child_uv == uv
        assert child_errors == errors
    # The parent's own pool still works after the forks.
    assert flatten() == (uv, errors, iterations)
