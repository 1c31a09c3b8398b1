"""examples/openscad: OpenSCAD STL -> weft flatten -> DXF/SVG -> import() back into the real
OpenSCAD (skipped without it, failed when WEFT_REQUIRE_REAL_PROGRAMS=1)."""

from __future__ import annotations

import importlib.util
import struct
import subprocess

import numpy as np
import pytest

import weft
from conftest import ROOT, WEFT_CLI, real_program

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


def stl_precision(path):
    """Half a unit in the last digit OpenSCAD 2021.01 writes (6 significant digits, %g) at
    the largest coordinate of the STL: the rounding of every written coordinate."""
    tris = np.array(pipeline.read_stl(str(path)), dtype=np.float64)
    top = float(np.max(np.abs(tris)))
    return 0.5 * 10.0 ** (np.floor(np.log10(top)) - 5)


def area_tolerance(path, loop_uv):
    # Every corner of the extruded outline moves by at most delta in x and y: the area of a
    # height-1 prism changes by at most perimeter * delta * sqrt(2) per side, twice that bounds it
    delta = stl_precision(path)
    perimeter = float(np.sum(np.linalg.norm(np.roll(loop_uv, -1, axis=0) - loop_uv, axis=1)))
    return 2.0 * np.sqrt(2.0) * perimeter * delta


def test_stl_precision_matches_openscad_output(tmp_path):
    (tmp_path / "a.stl").write_text("solid s\nfacet normal 0 0 1\nouter loop\nvertex 100.17 -92.2842 0\n"
                                    "vertex 95.9395 0 1\nvertex 0 0 0\nendloop\nendfacet\nendsolid s\n")
    assert stl_precision(tmp_path / "a.stl") == pytest.approx(5e-4)


def test_pipeline_without_a_build_says_what_to_build(tmp_path, capsys):
    assert pipeline.main(["--out", str(tmp_path), "--weft", str(tmp_path / "no-weft"),
                          "--openscad", "openscad"]) == 2
    err = capsys.readouterr().err
    assert "cargo build --release --bin weft" in err and "no-weft" in err


def test_openscad_round_trip(tmp_path):
    scad = real_program("openscad", package="openscad")
    if not WEFT_CLI.exists():
        pytest.fail("target/release/weft not built (scripts/test-python.sh builds it)")
    assert pipeline.main(["--out", str(tmp_path), "--weft", str(WEFT_CLI), "--openscad", scad]) == 0
    patch = weft.Mesh.from_file(tmp_path / "patch.obj")
    patch.validate()
    pos, uv = weft.read_obj_uv(tmp_path / "patch_flat.obj")
    loop = weft.boundary_loops(patch.triangles)[0]
    area = weft.polygon_area(uv[loop])
    # the DXF as weft writes it (--dxf-flavor openscad), imported and extruded 1 mm:
    # volume = pattern area, to OpenSCAD's output precision
    stl = tmp_path / "pattern.stl"
    assert stl_volume(stl) == pytest.approx(area, abs=area_tolerance(stl, uv[loop]))
    # the CAD SVG (--svg-flavor cad) too: no isoline or stroke becomes geometry
    svg_stl = tmp_path / "svg.stl"
    proc = subprocess.run([scad, "-o", str(svg_stl), str(tmp_path / "pattern_svg.scad")], check=True,
                          capture_output=True, text=True)
    # the SVG's coordinates have 6 decimals: 5e-7 more per coordinate
    tol = area_tolerance(svg_stl, uv[loop]) * (1 + 5e-7 / stl_precision(svg_stl))
    assert stl_volume(svg_stl) == pytest.approx(area, abs=tol)
    # no warning about unsupported entities from either import
    dxf_log = subprocess.run([scad, "-o", str(tmp_path / "again.stl"), str(tmp_path / "pattern.scad")],
                             check=True, capture_output=True, text=True).stderr
    assert "Unsupported" not in dxf_log and "WARNING" not in dxf_log + proc.stderr


def test_openscad_reads_the_seam_allowance_cut_line(tmp_path):
    scad = real_program("openscad", package="openscad")
    if not WEFT_CLI.exists():
        pytest.fail("target/release/weft not built (scripts/test-python.sh builds it)")
    # a flat 8 x 6 rectangle in uv: with seam allowance s the cut line (round corners,
    # sampled every 5 degrees) encloses A + P s + pi s^2 less the chords' segments
    from conftest import grid

    pos, tri = grid(8, 6)
    flat = tmp_path / "flat.obj"
    weft.write_obj(flat, pos * 10.0, tri, pos[:, :2] * 10.0)
    dxf = tmp_path / "p.dxf"
    subprocess.run([str(WEFT_CLI), "export", str(flat), "--dxf", str(dxf), "--dxf-flavor", "openscad",
                    "--seam-allowance", "5", "-q"], check=True)
    text = dxf.read_text()
    assert "LWPOLYLINE" in text and "POLYLINE\n" not in text.replace("LWPOLYLINE\n", "") and "TEXT" not in text
    try:  # ezdxf (tests/requirements.txt) reads the flavour too
        import ezdxf
    except ImportError:
        ezdxf = None
    if ezdxf is not None:
        msp = ezdxf.readfile(str(dxf)).modelspace()
        lw = [e for e in msp if e.dxftype() == "LWPOLYLINE"]
        assert len(lw) == 1 and lw[0].closed and len(msp) == 1 and lw[0].dxf.layer == "CUT_LINE"
    (tmp_path / "p.scad").write_text('linear_extrude(height = 1) import("p.dxf");\n')
    stl = tmp_path / "p.stl"
    subprocess.run([scad, "-o", str(stl), str(tmp_path / "p.scad")], check=True, capture_output=True)
    s, a, p = 5.0, 80.0 * 60.0, 2 * (80.0 + 60.0)
    # a circle of radius s drawn as a 72-gon (5 degree steps) through the arc's points
    circle = 0.5 * 72 * s * s * np.sin(2 * np.pi / 72)
    expected = a + p * s + circle
    assert stl_volume(stl) == pytest.approx(expected, abs=2.0 * np.sqrt(2.0) * (p + 2 * np.pi * s) * stl_precision(stl))


def test_python_pattern_openscad_flavour_imports(tmp_path):
    scad = real_program("openscad", package="openscad")
    square = np.array([[0.0, 0.0], [30.0, 0.0], [30.0, 20.0], [0.0, 20.0]])
    p = weft.Pattern([square], np.array([[5.0, 10.0], [25.0, 10.0]]),
                     isolines_u=[np.array([[10.0, 0.0], [10.0, 20.0], [12.0, 25.0]])])
    p.write_dxf(tmp_path / "p.dxf", flavor="openscad")
    text = (tmp_path / "p.dxf").read_text()
    assert "LWPOLYLINE" in text and "ISOLINES" not in text and "GRAIN_LINE" not in text
    (tmp_path / "p.scad").write_text('linear_extrude(height = 1) import("p.dxf");\n')
    stl = tmp_path / "p.stl"
    proc = subprocess.run([scad, "-o", str(stl), str(tmp_path / "p.scad")], check=True, capture_output=True, text=True)
    assert "WARNING" not in proc.stderr
    assert stl_volume(stl) == pytest.approx(600.0, abs=2.0 * np.sqrt(2.0) * 100.0 * stl_precision(stl))
    with pytest.raises(weft.WeftError, match="flavor"):
        p.write_dxf(tmp_path / "q.dxf", flavor="acad")


def test_cli_dxf_flavor_contradicting_astm_is_bad_input(tmp_path):
    if not WEFT_CLI.exists():
        pytest.fail("target/release/weft not built (scripts/test-python.sh builds it)")
    from conftest import grid

    pos, tri = grid(2, 2)
    weft.write_obj(tmp_path / "f.obj", pos, tri, pos[:, :2])
    proc = subprocess.run([str(WEFT_CLI), "export", str(tmp_path / "f.obj"), "--dxf", str(tmp_path / "p.dxf"),
                           "--astm", "--dxf-flavor", "openscad"], capture_output=True, text=True)
    assert proc.returncode == 2 and "--astm contradicts --dxf-flavor openscad" in proc.stderr
    assert not (tmp_path / "p.dxf").exists()
    ok = subprocess.run([str(WEFT_CLI), "export", str(tmp_path / "f.obj"), "--dxf", str(tmp_path / "a.dxf"),
                         "--astm", "--dxf-flavor", "astm", "-q"], capture_output=True, text=True)
    assert ok.returncode == 0 and "Piece Name: PIECE" in (tmp_path / "a.dxf").read_text()
