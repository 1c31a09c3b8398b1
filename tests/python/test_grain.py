"""Grain control: Constraints(grain=, grain_at=, grain_curve=), Solver.grain()."""

from __future__ import annotations

import numpy as np
import pytest

import weft

FINE = dict(tolerance=1e-9, max_iterations=5000)
NX = 12  # the cylinder_patch fixture is a 12 x 8 grid, axis z, vertex (i, j) = j * 13 + i


def test_grain_along_the_cylinder_axis(cylinder_patch):
    mesh = weft.Mesh(*cylinder_patch)
    at = 4 * (NX + 1) + 5
    s = weft.Solver(mesh, weft.Constraints(grain=(0, 0, 1), grain_at=at), **FINE)
    with pytest.raises(weft.WeftError) as ei:
        s.grain()
    assert "no uv yet" in ei.value.message
    s.flatten()
    g = s.grain()
    print(g)
    assert g.vertex == at and g["vertex"] == at
    assert g.angle_deg <= 0.5
    assert abs(g.direction[2] - 1.0) < 1e-9
    assert s.error().error_avg <= 1e-12
    # The warp runs along +z: u grows with z along the column through the grain vertex.
    uv = s.uv()
    column = [j * (NX + 1) + 5 for j in range(9)]
    assert np.all(np.diff(uv[column, 0]) > 0)
    # The column stays one straight warp yarn: its v varies by under 1e-3 over its length
    # 16 (a warp 30 degrees off the axis, as the LSCM start spirals, would move it by ~9).
    assert np.ptp(uv[column, 1]) < 1e-3


def test_grain_curve_is_one_warp_yarn(cylinder_patch):
    mesh = weft.Mesh(*cylinder_patch)
    column = [j * (NX + 1) + 3 for j in range(8, -1, -1)]  # top down
    c = weft.Constraints().set_grain_curve(column)
    s = weft.Solver(mesh, c, **FINE)
    s.flatten()
    g = s.grain()
    assert g.angle_deg <= 0.5 and abs(g.direction[2] + 1.0) < 1e-9, g
    assert g.vertex in column
    uv = s.uv()
    assert np.ptp(uv[column, 1]) < 1e-9
    assert np.all(np.diff(uv[column, 0]) > 0)


def test_no_grain_and_bad_grains(cylinder_patch):
    mesh = weft.Mesh(*cylinder_patch)
    s = weft.Solver(mesh, weft.Constraints(), **FINE)
    s.flatten()
    assert s.grain() is None
    with pytest.raises(weft.WeftError) as ei:
        s.init_drape()
    assert ei.value.status == weft.Status.INVALID_ARGUMENT

    for bad, needle in [((0, 0, 0), "(0, 0, 0)"), ((1, 2), "not three numbers"),
                        ((1, float("nan"), 0), "not finite")]:
        with pytest.raises(weft.WeftError) as ei:
            weft.Constraints(grain=bad)
        assert ei.value.status == weft.Status.INVALID_ARGUMENT and needle in ei.value.message, ei.value.message
    with pytest.raises(weft.WeftError) as ei:
        weft.Constraints(grain=(0, 0, 1), grain_at=-3)
    assert "-3" in ei.value.message
    with pytest.raises(weft.WeftError) as ei:
        weft.Constraints(grain_at=4)
    assert "grain_at=4" in ei.value.message
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(mesh, weft.Constraints(grain=(0, 0, 1), grain_at=500))
    assert "vertex 500" in ei.value.message
    with pytest.raises(weft.WeftError) as ei:
        weft.Solver(mesh, weft.Constraints(grain_curve=[0, 5]))
    assert "vertices 0 and 5 share no edge" in ei.value.message
    with pytest.raises(weft.WeftError) as ei:
        weft.Constraints(grain_curve=[7])
    assert "two vertices" in ei.value.message
