"""Packaging: the library lookup order, and `pip install bindings/python` in a fresh venv
(the wheel carries libweft: `import weft` works with no WEFT_LIBRARY)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

from weft import _lib
from conftest import ROOT


def test_weft_library_env_comes_before_the_package_folder(monkeypatch, tmp_path):
    lib = tmp_path / "libweft.so"
    monkeypatch.setenv("WEFT_LIBRARY", str(lib))
    paths = _lib.candidate_paths()
    here = Path(_lib.__file__).resolve().parent
    assert paths[0] == str(lib)
    assert paths[1:3] == [str(here / _lib._lib_file_name()), str(here / "lib" / _lib._lib_file_name())]
    monkeypatch.delenv("WEFT_LIBRARY")
    assert _lib.candidate_paths()[0] == str(here / _lib._lib_file_name())


def test_pip_install_in_a_fresh_venv_finds_its_library(tmp_path):
    venv = tmp_path / "venv"
    # --system-site-packages: numpy comes from this interpreter instead of a download; weft
    # itself is not installed there (conftest puts bindings/python on sys.path of pytest only)
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    py = venv / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k not in ("WEFT_LIBRARY", "PYTHONPATH")}
    cmd = [str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    if os.environ.get("WEFT_PIP_OFFLINE") == "1":  # setuptools and wheel from the system
        cmd.append("--no-build-isolation")
    proc = subprocess.run(cmd + [str(ROOT / "bindings" / "python")], env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    script = textwrap.dedent("""
        import os, numpy as np, weft
        assert "WEFT_LIBRARY" not in os.environ
        # a quarter cylinder of radius 10, height 8 (developable): flattens exactly
        n = 12
        t = np.linspace(0, np.pi / 2, n + 1)
        pos = np.array([[10 * np.cos(a), 10 * np.sin(a), z] for z in (0.0, 4.0, 8.0) for a in t])
        tri = [(j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1) for j in range(2) for i in range(n)]
        tri += [(j * (n + 1) + i, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i) for j in range(2) for i in range(n)]
        uv, report, err = weft.flatten(weft.Mesh(pos, np.array(tri)))
        # the height (vertex 0 to the one above it) and the unrolled bottom edge (0 to n)
        ext = [np.linalg.norm(uv[2 * (n + 1)] - uv[0]), np.linalg.norm(uv[n] - uv[0])]
        print(weft.library_path())
        print(err.error_avg, [float(x) for x in ext])
    """)
    out = subprocess.run([str(py), "-c", script], env=env, cwd=str(tmp_path), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    lib_path, numbers = out.stdout.strip().splitlines()
    assert lib_path.startswith(str(venv)) and lib_path.endswith(os.path.join("weft", "libweft.so"))
    err_avg, ext = numbers.split(" ", 1)
    assert float(err_avg) < 1e-8
    chord = 2 * 10 * 12 * __import__("math").sin(__import__("math").pi / 48)  # the 12 chords
    height, bottom = (float(x) for x in ext.strip("[]").split(","))
    assert abs(height - 8.0) < 1e-6 and abs(bottom - chord) < 1e-6
