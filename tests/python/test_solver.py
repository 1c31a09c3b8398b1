"""Mesh, solver, errors, constraints, progress, isolines, cutting, deformation."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import weft
from conftest import ROOT, SADDLE, WEFT_CLI, grid


def face_areas(pos, tri):
    a, b, c = pos[tri[:, 0]], pos[tri[:, 1]], pos[tri[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


def test_flat_grid_is_exact(flat_grid):
    mesh = weft.Mesh(*flat_grid)
    s = weft.Solver(mesh)
    s.init_lscm()
    rep = s.flatten()
    assert isinstance(rep, weft.Report) and rep.converged
    e = s.error()
    assert e.error_avg < 1e-12 and e["error_avg"] == e.error_avg
    assert e.flipped == 0 and e.face_max < 1e-12
    uv = s.uv()
    assert uv.shape == (mesh.vertex_count, 2) and uv.dtype == np.float64
    # isometric: every edge keeps its length
    tri = flat_grid[1]
    for i, j in ((0, 1), (1, 2), (2, 0)):
        d3 = np.linalg.norm(flat_grid[0][tri[:, i]] - flat_grid[0][tri[:, j]], axis=1)
        d2 = np.linalg.norm(uv[tri[:, i]] - uv[tri[:, j]], axis=1)
        np.testing.assert_allclose(d2, d3, atol=1e-9)


def test_cylinder_patch_is_developable(cylinder_patch):
    s = weft.Solver(weft.Mesh(*cylinder_patch), tolerance=0.0, max_iterations=200)
    s.flatten()
    assert s.error().error_avg < 1e-8
    assert np.max(s.face_errors()) < 1e-7


def test_error_queries_are_consistent():
    mesh = weft.Mesh.from_file(SADDLE)
    s = weft.Solver(mesh)
    s.flatten()
    e = s.error()
    fe = s.face_errors()
    area = face_areas(mesh.positions, mesh.triangles.astype(np.int64))
    assert fe.shape == (mesh.triangle_count,)
    assert np.isclose(np.sum(area * fe), e.error_sum, rtol=1e-9)
    assert np.isclose(np.sum(area * fe) / np.sum(area), e.error_avg, rtol=1e-9)
    assert np.max(fe) == e.face_max and np.min(fe) == e.face_min
    sh = s.shear_angles()
    fm = s.face_metrics()
    np.testing.assert_array_equal(sh, fm.shear_deg)
    np.testing.assert_array_equal(fe, fm.error)
    assert np.max(sh) == pytest.approx(e.max_shear_deg, abs=1e-12)
    assert not fm.flipped.any()
    np.testing.assert_allclose(fm.error, (fm.stretch_u - 1) ** 2 + (fm.stretch_v - 1) ** 2, rtol=1e-9, atol=1e-15)
    hist = s.objective_history()
    assert hist.size == s.iterations + 1 and np.all(np.diff(hist) <= 1e-12 * hist[0])


def test_uv_matches_cli_bit_for_bit(tmp_path):
    if not WEFT_CLI.exists():
        pytest.skip("target/release/weft not built")
    out = tmp_path / "flat.obj"
    subprocess.run([str(WEFT_CLI), "flatten", str(SADDLE), "-o", str(out), "-q", "--no-pattern"], check=True)
    pos_cli, uv_cli = weft.read_obj_uv(out)
    mesh = weft.Mesh.from_file(SADDLE)
    s = weft.Solver(mesh)
    s.flatten()
    uv = s.uv()
    assert uv.shape == uv_cli.shape
    assert np.array_equal(uv.view(np.uint64), uv_cli.view(np.uint64))
    assert np.array_equal(mesh.positions, pos_cli)


def test_write_obj_round_trips_exactly(tmp_path):
    mesh = weft.Mesh.from_file(SADDLE)
    uv, _, _ = weft.flatten(mesh, method="lscm")
    weft.write_obj(tmp_path / "a.obj", mesh.positions, mesh.triangles, uv)
    back = weft.Mesh.from_file(tmp_path / "a.obj")
    assert np.array_equal(back.positions, mesh.positions)
    assert np.array_equal(back.triangles, mesh.triangles)
    assert np.array_equal(weft.read_obj_uv(tmp_path / "a.obj")[1], uv)


def test_step_and_methods():
    mesh = weft.Mesh.from_file(SADDLE)
    s = weft.Solver(mesh, anderson_history=0, tolerance=0.0)
    r1 = s.step(3)
    assert r1.iterations == 3 and s.iterations == 3
    r2 = s.step(2)
    assert r2.iterations == 2 and s.iterations == 5
    assert r2.objective <= r1.objective
    lscm = weft.Solver(mesh, method="lscm")
    rep = lscm.flatten()
    assert rep.iterations == 0 and rep.converged
    arap = weft.Solver(mesh, method="arap", max_iterations=5)
    assert arap.flatten().iterations <= 5


def test_progress_callback_and_cancel():
    mesh = weft.Mesh.from_file(SADDLE)
    seen = []
    s = weft.Solver(mesh, progress=lambda i, obj: seen.append((i, obj)), tolerance=0.0, max_iterations=4)
    rep = s.flatten()
    assert [i for i, _ in seen] == [1, 2, 3, 4] and rep.iterations == 4
    assert seen[-1][1] == pytest.approx(rep.objective)
    s.set_progress(lambda i, obj: i >= 2)  # cancel at the second iteration
    with pytest.raises(weft.WeftError) as ei:
        s.step(10)
    assert ei.value.status == weft.Status.CANCELLED
    s.set_progress(None)
    assert s.step(1).iterations == 1  # can continue after a cancel

    def boom(i, obj):
        raise KeyError("from callback")

    s.set_progress(boom)
    with pytest.raises(KeyError):
        s.step(3)


def test_uv_before_any_start_is_an_error(flat_grid):
    s = weft.Solver(weft.Mesh(*flat_grid))
    with pytest.raises(weft.WeftError) as ei:
        s.uv()
    assert ei.value.status == weft.Status.INVALID_ARGUMENT
    assert "no uv yet" in ei.value.message and "weft_solver_init_lscm" in ei.value.message
    s.init_lscm()
    assert s.uv().shape == (flat_grid[0].shape[0], 2)


def test_bad_mesh_errors_name_the_element():
    pos, tri = grid(2, 2)
    bad = tri.copy()
    bad[3, 1] = 99
    with pytest.raises(weft.WeftError) as ei:
        weft.Mesh(pos, bad)
    assert ei.value.status == weft.Status.INVALID_MESH and ei.value.status == 3
    assert "face 3" in ei.value.message and "99" in ei.value.message
    nan = pos.copy()
    nan[4, 2] = np.nan
    with pytest.raises(weft.WeftError) as ei:
        weft.Mesh(nan, tri)
    assert ei.value.status == weft.Status.INVALID_MESH and "vertex 4" in ei.value.message
    degenerate = np.vstack([tri, [[0, 0, 1]]])
    m = weft.Mesh(pos, degenerate)
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(m)
    assert ei.value.status == weft.Status.INVALID_MESH and "face 8" in ei.value.message
    assert not m.is_disk()
    with pytest.raises(weft.WeftError) as ei:
        weft.Mesh(pos, -tri)
    assert ei.value.status == weft.Status.INVALID_ARGUMENT
    with pytest.raises(weft.WeftError) as ei:
        weft.Mesh(pos[:, :2], tri)
    assert ei.value.status == weft.Status.INVALID_ARGUMENT
    with pytest.raises(weft.WeftError) as ei:
        weft.Mesh.from_file(ROOT / "no" / "such.obj")
    assert ei.value.status == weft.Status.IO
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(weft.Mesh(pos, tri), method="nope")
    assert ei.value.status == weft.Status.INVALID_ARGUMENT
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(weft.Mesh(pos, tri), shear_limit_deg=120.0)
    assert ei.value.status == weft.Status.INVALID_ARGUMENT


def test_not_disk():
    # a closed tetrahedron
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    tri = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(weft.Mesh(pos, tri))
    assert ei.value.status == weft.Status.NOT_DISK


def test_constraints(flat_grid):
    pos, tri = flat_grid
    c = weft.Constraints(pins=[(0, 5.0, 7.0)]).pin(8, 13.0, 7.0)
    s = weft.Solver(weft.Mesh(pos, tri), c)
    s.flatten()
    uv = s.uv()
    np.testing.assert_allclose(uv[0], [5.0, 7.0], atol=1e-12)
    np.testing.assert_allclose(uv[8], [13.0, 7.0], atol=1e-12)
    line = [0, 9, 18, 27]  # a column of the grid: x = 0
    s2 = weft.Solver(weft.Mesh(pos, tri), weft.Constraints(same_u=[line]))
    s2.flatten()
    assert np.ptp(s2.uv()[line, 0]) < 1e-9
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(weft.Mesh(pos, tri), weft.Constraints().pin(10_000, 0.0, 0.0))
    assert ei.value.status == weft.Status.INVALID_ARGUMENT and "10000" in ei.value.message


def test_isolines_and_net(flat_grid):
    mesh = weft.Mesh(*flat_grid)
    s = weft.Solver(mesh, constraints=weft.Constraints(pins=[(0, 0.0, 0.0), (8, 8.0, 0.0)]))
    s.flatten()
    lines = s.isolines(2.0, offset=0.5)
    assert {p.axis for p in lines} == {"u", "v"}
    for p in lines:
        col = 0 if p.axis == "u" else 1
        np.testing.assert_allclose(p.uv[:, col], p.level, atol=1e-9)
        assert p.points.shape == (p.uv.shape[0], 3)
    assert sorted({round(p.level, 9) for p in lines if p.axis == "u"}) == [0.5, 2.5, 4.5, 6.5]
    same = weft.isolines(mesh, s.uv(), 2.0, 0.5)
    assert [p.level for p in same] == [p.level for p in lines]
    n = s.net(2.0)
    assert n.nodes_uv.shape[0] == n.labels.shape[0] > 0 and n.edges.shape[1] == 2
    np.testing.assert_allclose(n.nodes_uv, 2.0 * n.labels, atol=1e-9)
    with pytest.raises(weft.WeftError) as ei:
        s.isolines(0.0)
    assert ei.value.status == weft.Status.INVALID_ARGUMENT


def test_cut_open_tube():
    k, h = 16, 4
    th = np.arange(k) * 2 * np.pi / k
    pos = np.array([[np.cos(t), np.sin(t), z] for z in range(h + 1) for t in th]) * 3
    tri = []
    for z in range(h):
        for i in range(k):
            a, b = z * k + i, z * k + (i + 1) % k
            tri += [(a, b, b + k), (a, b + k, a + k)]
    mesh = weft.Mesh(pos, tri)
    assert not mesh.is_disk()
    cut = weft.cut_to_disk(mesh)
    assert cut.original_vertex_count == mesh.vertex_count
    assert cut.vertex_count == mesh.vertex_count + h + 1
    cm = cut.mesh
    cm.validate()
    vm = cut.vertex_map
    np.testing.assert_array_equal(vm[: mesh.vertex_count], np.arange(mesh.vertex_count))
    s = weft.Solver(cm, tolerance=0.0, max_iterations=100)
    s.flatten()
    assert s.error().error_avg < 1e-6
    rep = cut.seam_report(s.uv())
    assert rep.shape == (len(cut.seams), 4) and np.all(np.abs(rep[:, 3]) < 1e-6)
    assert cut.seam_pairs.shape == (h, 6)


def test_deformer_keeps_flat_grid(flat_grid):
    pos, tri = flat_grid
    mesh = weft.Mesh(pos, tri)
    uv = pos[:, :2].copy()
    d = weft.Deformer(mesh, uv, max_iterations=20)
    d.set_handles([0], [pos[0]])
    rep = d.deform()
    assert isinstance(rep, weft.DeformReport)
    np.testing.assert_allclose(d.positions(), pos, atol=1e-9)
    np.testing.assert_allclose(d.face_stretch(), 1.0, atol=1e-9)
    assert np.max(d.shear_angles()) < 1e-6


def test_pattern_dxf_svg(tmp_path):
    ezdxf = pytest.importorskip("ezdxf")
    mesh = weft.Mesh.from_file(SADDLE)
    s = weft.Solver(mesh)
    s.flatten()
    uv = s.uv()
    pat = weft.Pattern.from_flattening(mesh.triangles, uv, s.isolines(20.0))
    loops = weft.boundary_loops(mesh.triangles)
    assert len(loops) == 1 and len(loops[0]) == 4 * 32
    assert weft.polygon_area(uv[loops[0]]) > 0  # counter-clockwise
    pat.write_dxf(tmp_path / "p.dxf")
    pat.write_svg(tmp_path / "p.svg")
    doc = ezdxf.readfile(tmp_path / "p.dxf")
    msp = doc.modelspace()
    cut = [e for e in msp if e.dxf.layer == "CUT_LINE"]
    assert len(cut) == 1 and cut[0].is_closed
    pts = np.array([(v.dxf.location.x, v.dxf.location.y) for v in cut[0].vertices])
    assert np.array_equal(pts, uv[loops[0]])
    assert weft.polygon_area(pts) == pytest.approx(pat.area)
    assert len([e for e in msp if e.dxf.layer.startswith("ISOLINES")]) == len(pat.isolines_u) + len(pat.isolines_v)
    assert "<svg" in (tmp_path / "p.svg").read_text()


def test_library_lookup_order(tmp_path):
    code = "import weft; print(weft.library_path()); print(weft.version())"
    env = dict(os.environ, PYTHONPATH=str(ROOT / "bindings" / "python"))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split()[0] == os.environ["WEFT_LIBRARY"]
    env["WEFT_LIBRARY"] = str(tmp_path / "missing.so")
    env["LD_LIBRARY_PATH"] = ""
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode != 0 and "LibraryNotFoundError" in out.stderr


def test_pip_install(tmp_path):
    import shutil

    target = tmp_path / "site"
    src = tmp_path / "src"  # setuptools builds in the source tree: keep the checkout clean
    shutil.copytree(ROOT / "bindings" / "python", src, ignore=shutil.ignore_patterns("__pycache__", "build", "*.egg-info"))
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                    "--target", str(target), str(src)], check=True)
    env = dict(os.environ, PYTHONPATH=str(target))
    out = subprocess.run([sys.executable, "-c", "import weft; print(weft.__file__, weft.Mesh)"],
                         env=env, capture_output=True, text=True, check=True, cwd=tmp_path)
    assert str(target) in out.stdout


def test_overlaps_of_a_wound_strip():
    """A strip of 10 cells wound 1.25 turns (a square spiral in exact binary coordinates,
    no face flipped) touches its own outline 4 times: inner vertex 8 on the start edge
    0-11, outer vertex 13 on the end edge 10-21, two outline edges at each."""
    pos, tri = grid(10, 1)
    s = weft.Solver(weft.Mesh(pos, tri))
    with pytest.raises(weft.WeftError) as err:
        s.overlaps()
    assert err.value.status == weft.Status.INVALID_ARGUMENT and "no uv yet" in str(err.value)
    assert s.error().overlaps == 0
    dirs = [(1, 0), (1, -1), (0, -1), (-1, -1), (-1, 0), (-1, 1), (0, 1), (1, 1)]
    uv = np.array([[(1.0 + 2 * j + i / 8) * c for c in dirs[i % 8]] for j in range(2) for i in range(11)])
    s.set_uv(uv)
    assert s.overlaps() == 4
    e = s.error()
    assert e.overlaps == 4 and e["overlaps"] == 4 and e.flipped == 0
    s.init_lscm()
    assert s.overlaps() == 0 and s.error().overlaps == 0


def torus_patch():
    """Tube radius 1 around radius 2, half-way around the axis and the tube."""
    pos, tri = grid(64, 32)
    a, b = (pos[:, 0] / 64 - 0.5) * np.pi, (pos[:, 1] / 32 - 0.5) * np.pi
    rho = 2.0 + np.cos(b)
    return np.column_stack([rho * np.cos(a), rho * np.sin(a), np.sin(b)]), tri


def test_stop_rule_quality_by_default_and_motion_on_request():
    mesh = weft.Mesh(*torus_patch())
    quality = weft.Solver(mesh)
    q = quality.flatten()
    motion = weft.Solver(mesh, stop_rule="motion")
    m = motion.flatten()
    assert q.converged and m.converged
    # The motion rule stops the accelerated run early; the quality rule runs on.
    assert m.iterations < 40 < q.iterations
    assert quality.error().error_avg < 0.5 * motion.error().error_avg
    # Switching on a running solver: the motion rule's result goes on to the quality one's.
    motion.set_stop_rule("quality")
    more = motion.flatten()
    assert more.iterations > 0 and motion.error().error_avg < 0.5 * m.error_avg
    with pytest.raises(weft.WeftError) as info:
        weft.Solver(mesh, stop_rule="fast")
    assert info.value.status == weft.Status.INVALID_ARGUMENT and "fast" in str(info.value)
    with pytest.raises(weft.WeftError) as info:
        quality.set_stop_rule(7)
    assert info.value.status == weft.Status.INVALID_ARGUMENT and "7" in str(info.value)
def test_injective_switch(flat_grid):
    pos, tri = flat_grid
    t = tri[0]
    # The corners of face 0 pinned clockwise: a fold the default refuses, naming the face.
    c = weft.Constraints(pins=[(int(t[0]), 0.0, 0.0), (int(t[1]), 0.0, 1.0), (int(t[2]), 1.0, 0.0)])
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(weft.Mesh(pos, tri), c).flatten()
    assert ei.value.status == weft.Status.INVALID_CONSTRAINTS and "face 0" in ei.value.message
    s = weft.Solver(weft.Mesh(pos, tri), c, injective=False)
    s.flatten()
    assert s.error().flipped > 0
