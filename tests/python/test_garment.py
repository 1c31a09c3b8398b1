"""Garments through the Python binding: the two halves of a tube with a bulge on one,
sewn at both sides, come out with equal seam lengths; bad seams raise naming them."""

from __future__ import annotations

import numpy as np
import pytest

import weft

NX, NY = 10, 14


def panel(phi0: float, phi1: float) -> weft.Mesh:
    """An NX x NY grid on a tube around y (radius 0.15, a bulge near phi = 0.4)."""
    s, t = np.meshgrid(np.linspace(0, 1, NX + 1), np.linspace(0, 1, NY + 1))
    phi, y = (phi0 + s * (phi1 - phi0)).ravel(), 0.6 * t.ravel()
    r = 0.15 + 0.03 * np.exp(-((0.15 * (phi - 0.4)) ** 2 + (y - 0.4) ** 2) / 0.004)
    pos = np.column_stack([r * np.sin(phi), y, r * np.cos(phi)])
    tri = []
    for j in range(NY):
        for i in range(NX):
            a = j * (NX + 1) + i
            b, c, d = a + 1, a + NX + 1, a + NX + 2
            tri += [(a, b, c), (b, d, c)]
    return weft.Mesh(pos, np.array(tri))


def column(i: int) -> list:
    return [j * (NX + 1) + i for j in range(NY + 1)]


def bodice() -> weft.Garment:
    g = weft.Garment()
    assert g.add_piece("front", panel(-np.pi / 2, np.pi / 2), grain=(0, 1, 0)) == 0
    assert g.add_piece("back", panel(np.pi / 2, 3 * np.pi / 2), grain=(0, 1, 0)) == 1
    g.add_seam((0, column(NX)), (1, column(0)))
    assert g.add_seam((1, column(NX)), (0, column(0))) == 1
    return g


def test_seams_match_and_shrinkage_scales():
    g = bodice()
    g.solve()
    for k in range(2):
        r = g.seam_report(k)
        print(r)
        assert r.relative_difference <= 1e-3
        assert abs(r.difference) == pytest.approx(abs(r.uv_length_a - r.uv_length_b))
    plain = g.uv(0)
    assert plain.shape == ((NX + 1) * (NY + 1), 2) and np.all(np.isfinite(plain))
    g.set_shrinkage(4.0, 2.0, piece=0)
    g.solve()
    scaled = g.uv(0)
    np.testing.assert_allclose(np.ptp(scaled, axis=0), np.ptp(plain, axis=0) / [0.96, 0.98], rtol=1e-12)


def test_bad_seam_and_order_errors():
    g = bodice()
    with pytest.raises(weft.WeftError) as ei:
        g.uv(0)
    assert "not solved" in ei.value.message
    g.add_seam((0, [0, 2]), (1, column(0)[:2]))
    with pytest.raises(weft.WeftError) as ei:
        g.solve()
    assert ei.value.status == weft.Status.INVALID_ARGUMENT
    assert 'seam "seam 2" side a (piece "front") is not an edge path: vertices 0 and 2' in ei.value.message
    with pytest.raises(weft.WeftError) as ei:
        g.seam_report(5)
    assert "not solved" in ei.value.message
