"""ctypes struct layouts against the C compiler's view of include/weft.h."""

from __future__ import annotations

import ctypes
import shutil
import subprocess

import pytest

from conftest import ROOT
from weft import _lib


def test_struct_layouts_match_c(tmp_path):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler (cc) to compute the C layouts")
    lines = ['#include <stdio.h>', '#include <stddef.h>', '#include "weft.h"', "int main(void) {"]
    for cname, py in _lib.STRUCTS.items():
        lines.append(f'printf("{cname} size %zu align %zu\\n", sizeof(struct {cname}), _Alignof(struct {cname}));')
        for field, _ in py._fields_:
            lines.append(f'printf("{cname}.{field} %zu\\n", offsetof(struct {cname}, {field}));')
    lines.append("return 0; }")
    src = tmp_path / "layout.c"
    src.write_text("\n".join(lines))
    exe = tmp_path / "layout"
    subprocess.run([cc, "-std=c11", "-I", str(ROOT / "include"), str(src), "-o", str(exe)], check=True)
    c = {}
    for line in subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.splitlines():
        key, *vals = line.split()
        c[key] = vals
    for cname, py in _lib.STRUCTS.items():
        assert int(c[cname][1]) == ctypes.sizeof(py), cname
        assert int(c[cname][3]) == ctypes.alignment(py), cname
        for field, _ in py._fields_:
            assert int(c[f"{cname}.{field}"][0]) == getattr(py, field).offset, f"{cname}.{field}"


def test_every_header_function_is_declared():
    import re

    header = (ROOT / "include" / "weft.h").read_text()
    names = set(re.findall(r"\b(weft_[a-z0-9_]+)\(", header)) - {"weft_progress_fn"}
    assert names, "no functions parsed"
    missing = sorted(names - set(_lib.PROTOTYPES))
    assert not missing, f"header functions without a ctypes prototype: {missing}"


def test_status_enum_matches_header():
    import weft

    for s in weft.Status:
        expected = "WEFT_OK" if s == 0 else f"WEFT_ERR_{s.name}"
        assert weft.status_name(s) == expected


def test_newton_stop_names_match_header():
    import re

    from weft.garment import NEWTON_STOPS

    header = (ROOT / "include" / "weft.h").read_text()
    values = {int(v): n.lower() for n, v in re.findall(r"\bWEFT_NEWTON_STOP_([A-Z]+) = (\d+)", header)}
    assert values, "enum weft_newton_stop not parsed"
    assert {i: n for i, n in enumerate(NEWTON_STOPS)} == values
