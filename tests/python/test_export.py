"""Pattern output through the library (weft_export_*): the Python writers give the bytes
``weft export`` writes for the same piece and options; seam allowance, ASTM layers, units
and the piece name reach the file; the outline, the seam allowance and the boundary report
against the geometry."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import weft
from conftest import WEFT_CLI


def flattened(cylinder_patch):
    pos, tri = cylinder_patch
    mesh = weft.Mesh(pos, tri)
    s = weft.Solver(mesh)
    s.flatten()
    return pos, tri, mesh, s


@pytest.mark.parametrize("flags,kwargs", [
    ([], {}),
    (["--astm", "--seam-allowance", "0.5", "--isolines", "2", "--units", "cm", "--scale", "10",
      "--name", "Front panel"],
     {"astm": True, "seam_allowance": 0.5, "isolines": 2.0, "units": "cm", "scale": 10.0, "name": "Front panel"}),
    (["--dxf-flavor", "openscad", "--svg-flavor", "cad", "--seam-allowance", "1", "--units", "in"],
     {"flavor": "openscad", "seam_allowance": 1.0, "units": "in"}),
])
def test_python_writers_give_the_cli_bytes(tmp_path, cylinder_patch, flags, kwargs):
    if not WEFT_CLI.exists():
        pytest.fail("target/release/weft not built (scripts/test-python.sh builds it)")
    pos, tri, mesh, s = flattened(cylinder_patch)
    uv = s.uv()
    flat = tmp_path / "flat.obj"
    weft.write_obj(flat, pos, tri, uv)
    svg, dxf = tmp_path / "cli.svg", tmp_path / "cli.dxf"
    subprocess.run([str(WEFT_CLI), "export", str(flat), "--svg", str(svg), "--dxf", str(dxf), "-q", *flags],
                   check=True)
    pat = weft.Pattern.from_flattening(tri, uv, positions=pos)
    dxf_kw = dict(kwargs)
    svg_kw = {k: v for k, v in kwargs.items() if k != "astm"}
    if svg_kw.get("flavor") == "openscad":
        svg_kw["flavor"] = "cad"
    pat.write_dxf(tmp_path / "py.dxf", **dxf_kw)
    pat.write_svg(tmp_path / "py.svg", **svg_kw)
    assert (tmp_path / "py.dxf").read_bytes() == dxf.read_bytes()
    assert (tmp_path / "py.svg").read_bytes() == svg.read_bytes()
    # The OBJ the Python writer wrote is the library's (weft flatten -o) and reads back exactly.
    assert pat.obj() == flat.read_text()
    assert np.array_equal(weft.read_obj_uv(flat)[1], uv)


def test_astm_layers_seam_allowance_and_name_reach_the_dxf(cylinder_patch):
    ezdxf = pytest.importorskip("ezdxf")
    pos, tri, mesh, s = flattened(cylinder_patch)
    lines = s.isolines(2.0)
    pat = weft.Pattern.from_flattening(tri, s.uv(), lines, name="Sleeve", positions=pos, seam_allowance=0.5)
    assert pat.isoline_spacing == 2.0
    text = pat.dxf(astm=True)
    for layer in ("\n  8\n1\n", "\n  8\n7\n", "\n  8\n8\n", "\n  8\n14\n"):
        assert layer in text
    assert "Piece Name: Sleeve" in text
    import io
    doc = ezdxf.read(io.StringIO(pat.dxf()))
    msp = doc.modelspace()
    assert len([e for e in msp if e.dxf.layer == "SEW_LINE"]) == 1
    assert len([e for e in msp if e.dxf.layer.startswith("ISOLINES")]) == len(lines)
    with pytest.raises(weft.WeftError, match="units"):
        pat.dxf(units="m")
    with pytest.raises(weft.WeftError, match="seam allowance"):
        pat.dxf(seam_allowance=-1.0)


def test_outline_seam_allowance_and_boundary_segment(cylinder_patch):
    pos, tri, mesh, s = flattened(cylinder_patch)
    uv = s.uv()
    vertices, points = weft.outline(mesh, uv)
    assert len(vertices) == 2 * (12 + 8) and np.array_equal(points, uv[vertices])
    assert weft.polygon_area(points) > 0
    d = 0.5
    cut = weft.seam_allowance(mesh, uv, d, max_angle_deg=5.0)
    assert np.all(cut[:, 2] == 0.0)
    # every point is d from the outline (segment distance)
    a, b = points, np.roll(points, -1, axis=0)
    for q in cut[:, :2]:
        e = b - a
        t = np.clip(np.einsum("ij,ij->i", q - a, e) / np.einsum("ij,ij->i", e, e), 0.0, 1.0)
        dist = np.min(np.linalg.norm(q - (a + t[:, None] * e), axis=1))
        assert dist == pytest.approx(d, abs=1e-9)
    # The bottom edge: 12 chords of the quarter circle of radius 10, 20 sin(pi / 48) each.
    chords = 12 * 20.0 * np.sin(np.pi / 48)
    seg = weft.boundary_segment(mesh, uv, 0, 12)
    assert seg["edge_count"] == 12
    assert seg["length_3d"] == pytest.approx(chords, rel=1e-12)
    assert seg["length_uv"] == pytest.approx(chords, rel=1e-6)
    pat = weft.Pattern.from_flattening(tri, uv, positions=pos)
    assert pat.boundary_segment(0, 12) == seg
    with pytest.raises(weft.WeftError, match="vertex 14 is not on the boundary"):
        weft.boundary_segment(mesh, uv, 0, 14)
