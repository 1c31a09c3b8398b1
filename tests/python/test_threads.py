"""weft.set_threads: 1 computes on the calling thread alone (no thread is started), n starts
n workers, and every count gives the same uv bit for bit. Run in a process of its own: the
count is process-wide."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

import weft

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc/self/task")

CHILD = textwrap.dedent(
    """
    import os
    import numpy as np
    import weft

    def threads_now():
        return len(os.listdir("/proc/self/task"))

    def flatten():
        n = 120
        i, j = np.meshgrid(np.arange(n + 1), np.arange(71))
        theta, z = i.ravel() / n * 2.0, j.ravel() / 70 * 1.5
        r = 1.0 + 0.3 * np.sin(np.pi * z / 1.5)
        pos = np.column_stack([r * np.cos(theta), r * np.sin(theta), z])
        a = (j[:-1, :-1] * (n + 1) + i[:-1, :-1]).ravel()
        tri = np.concatenate([np.column_stack([a, a + 1, a + n + 2]),
                              np.column_stack([a, a + n + 2, a + n + 1])]).astype(np.uint32)
        solver = weft.Solver(weft.Mesh(pos, tri), max_iterations=8)
        solver.flatten()
        return solver.uv().tobytes()

    before = threads_now()
    weft.set_threads(1)
    assert weft.threads() == 1
    one = flatten()
    assert threads_now() == before, (threads_now(), before)
    weft.set_threads(3)
    assert flatten() == one
    assert threads_now() == before + 3, (threads_now(), before)
    try:
        weft.set_threads(5000)
    except weft.WeftError as e:
        assert e.status == weft.Status.INVALID_ARGUMENT and "5000" in str(e), e
    else:
        raise AssertionError("5000 threads accepted")
    assert weft.threads() == 3
    weft.set_threads(0)
    assert flatten() == one
    print("ok")
    """
)


def test_thread_counts_in_a_process_of_their_own():
    package_root = os.path.dirname(os.path.dirname(weft.__file__))
    env = dict(os.environ, PYTHONPATH=package_root + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run(
        [sys.executable, "-c", CHILD], capture_output=True, text=True, timeout=300, env=env
    )
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr
