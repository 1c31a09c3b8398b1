"""examples/openscad: OpenSCAD STL -> weft flatten -> DXF/SVG -> import() back into OpenSCAD."""

from __future__ import annotations

import importlib.util
import shutil
import struct

import numpy as np
import pytest

import weft
from conftest import ROOT, WEFT_CLI

spec = importlib.util.spec_from_file_location("pipeline", ROOT / "examples" / "openscad" / "pipeline.py")
pipeline = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pipeline)


def stl_volume(path):
    tris = np.array(pipeline.read_stl(str(path)), dtype=np.float64)
    return abs(np.sum(np.einsum("ij,ij->i", tris[:, 0], np.cross(tris[:, 1], tris[:, 2])))) / 6.0


def test_stl_to_obj_welds(tmp_path):
    # binary STL of two triangles sharing an edge
    tris = [((0, 0, 0), (1, 0, 0), (1, 1, 0)), ((0, 0, 0), (1, 1, 0), (0, 1, 0))]
    data = b"\0" * 80 + struct.pack("<I", 2)
    for t in tris:
        data += struct.pack("<12fH", 0, 0, 1, *[c for p in t for c in p], 0)
    (tmp_path / "a.stl").write_bytes(data)
    assert pipeline.stl_to_obj(str(tmp_path / "a.stl"), str(tmp_path / "a.obj")) == (4, 2)
    m = weft.Mesh.from_file(tmp_path / "a.obj")
    m.validate()
    (tmp_path / "b.stl").write_text("solid x\n" + "".join(
        "facet normal 0 0 1\nouter loop\n" + "".join(f"vertex {p[0]} {p[1]} {p[2]}\n" for p in t) + "endloop\nendfacet\n"
        for t in tris) + "endsolid x\n")
    assert pipeline.stl_to_obj(str(tmp_path / "b.stl"), str(tmp_path / "b.obj")) == (4, 2)


def test_openscad_round_trip(tmp_path):
    scad = shutil.which("openscad")
    if scad is None:
        print("SKIP: openscad not installed (apt-get install -y openscad)")
        pytest.skip("openscad not installed (apt-get install -y openscad)")
    if not WEFT_CLI.exists():
        pytest.skip("target/release/weft not built")
    assert pipeline.main(["--out", str(tmp_path), "--weft", str(WEFT_CLI), "--openscad", scad]) == 0
    patch = weft.Mesh.from_file(tmp_path / "patch.obj")
    patch.validate()
    pos, uv = weft.read_obj_uv(tmp_path / "patch_flat.obj")
    loop = weft.boundary_loops(patch.triangles)[0]
    area = weft.polygon_area(uv[loop])
    # the imported DXF outline, extruded 1 mm: volume = pattern area
    assert stl_volume(tmp_path / "pattern.stl") == pytest.approx(area, rel=1e-6)
    # the SVG imports too
    import subprocess

    subprocess.run([scad, "-o", str(tmp_path / "svg.stl"), str(tmp_path / "pattern_svg.scad")], check=True)
    assert stl_volume(tmp_path / "svg.stl") > 0.5 * area
