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


def areas(mesh: weft.Mesh, uv: np.ndarray) -> "tuple[float, float]":
    """The 3-D area of ``mesh`` and the area of its ``uv``."""
    p, t = mesh.positions, mesh.triangles
    a3 = 0.5 * np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1).sum()
    e, f = uv[t[:, 1]] - uv[t[:, 0]], uv[t[:, 2]] - uv[t[:, 0]]
    return a3, abs(0.5 * (e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0]).sum())


def check_piece(g: weft.Garment, k: int, mesh: weft.Mesh, within_3x: bool = True) -> weft.PieceReport:
    """The bounds of the maths on piece ``k`` (derivation: tests/c/test_garment.c).

    A Chebyshev net face's 3-D area is its uv area times s_u s_v sin(yarn angle), so the uv
    area lies in [A / (1 + sqrt(e / 2))^2, A / (cos(max shear) (1 - sqrt(face_max))^2)]; the
    reference is the piece's separate error floored at 1e-3 of the garment's largest, and
    with ``within_3x`` the error is at most 3x it (issue 22); no flips or overlaps; the warp
    on the grain within 1 degree.
    """
    p = g.piece_report(k)
    other = g.piece_report(1 - k)
    a3, auv = areas(mesh, g.uv(k))
    lo = a3 / (1 + np.sqrt(p.error_avg / 2)) ** 2
    hi = a3 / (np.cos(np.radians(p.max_shear_deg)) * (1 - np.sqrt(p.face_max)) ** 2)
    print(k, p, auv, (lo, hi))
    assert p.face_max < 1 and lo <= auv <= hi
    reference = max(p.separate_error_avg, 1e-3 * max(p.separate_error_avg, other.separate_error_avg))
    assert p.reference_error_avg == reference
    assert p.error_ratio == pytest.approx(p.error_avg / reference, rel=1e-15)
    assert p.error_avg <= 3 * reference or not within_3x
    assert (p.flipped, p.overlaps, p.separate_flipped, p.separate_overlaps) == (0, 0, 0, 0)
    assert p.has_grain and 0 <= p.grain_angle_deg <= 1
    assert p.separate_iterations >= 1
    return p


def test_piece_reports_and_options():
    meshes = [panel(-np.pi / 2, np.pi / 2), panel(np.pi / 2, 3 * np.pi / 2)]
    g = bodice()
    with pytest.raises(weft.WeftError) as ei:
        g.piece_report(0)
    assert "not solved" in ei.value.message
    r = g.solve()
    print(r)
    assert r.max_seam_mismatch == max(g.seam_report(k).relative_difference for k in range(2))
    assert r.max_seam_mismatch <= 1e-3 and r.newton_iterations <= 100 and r["iterations"] >= 1
    default_uv = [g.uv(k) for k in range(2)]
    # The back (nearly exact on its own) ends at 14x its reference with the defaults: see
    # test_defaults_keep_every_piece_within_3x below.
    for k in range(2):
        check_piece(g, k, meshes[k], within_3x=False)
    with pytest.raises(weft.WeftError) as ei:
        g.piece_report(2)
    assert "piece 2 is out of range" in ei.value.message

    # Explicit defaults: the same uv bit for bit; no polish: no Newton step.
    o = weft.garment_options()
    g.solve(**{f: getattr(o, f) for f, _ in o._fields_})
    assert all(np.array_equal(g.uv(k), default_uv[k]) for k in range(2))
    assert g.solve(newton_iterations=0).newton_iterations == 0

    # A larger balance bound lets the nearly exact back resist the seams' compromise more:
    # both pieces within 3x (measured 1.95x and 0.86x with 32; 14.3x for the back with 4).
    g.solve(max_balance=32.0)
    for k in range(2):
        check_piece(g, k, meshes[k])

    # A shear limit of 75 degrees: within 15 degrees of square to the error level
    # (sqrt(face_max) radians, see tests/c/test_garment.c).
    g.solve(shear_limit_deg=75.0)
    for k in range(2):
        p = check_piece(g, k, meshes[k], within_3x=False)
        assert p.max_shear_deg <= 15 + np.degrees(np.sqrt(p.face_max))

    # Bad options are named and leave the garment unsolved.
    for options, field in [
        ({"seam_weight": -1.0}, "options.seam_weight:"),
        ({"piece_error_ratio": float("nan")}, "options.piece_error_ratio:"),
        ({"method": "lscm"}, "options.method:"),
        ({"newton_iterations": 20000}, "options.newton_iterations:"),
    ]:
        with pytest.raises(weft.WeftError) as ei:
            g.solve(**options)
        assert ei.value.status == weft.Status.INVALID_ARGUMENT and field in ei.value.message, ei.value.message
        with pytest.raises(weft.WeftError) as ei:
            g.piece_report(0)
        assert "not solved" in ei.value.message
    for options in [{"sean_weight": 1.0}, {"balance": 1}, {"max_iterations": -1}, {"method": "cubic"}]:
        with pytest.raises(weft.WeftError) as ei:
            g.solve(**options)
        assert ei.value.status == weft.Status.INVALID_ARGUMENT


# The back is exact to 5e-16 on its own, so its reference is the floor (the front's 1.8e-6
# times EXACT_PIECE). Under the balance's fixed weights (at most 4) the polish's optimum left
# it at 14x that floor; Lawson's reweighting rounds raise its weight until both are within
# piece_error_ratio (measured 1.42x / 1.81x after one round).
def test_defaults_keep_every_piece_within_3x():
    g = bodice()
    report = g.solve()
    ratios = [g.piece_report(k).error_ratio for k in range(2)]
    # The polish stops on quality exactly when every ratio is within piece_error_ratio (2).
    assert report.newton_stop == "quality" and report.newton_iterations > 0, report
    assert max(ratios) <= 2, ratios
    # A zero work budget keeps the local-global result, and says so.
    budget = g.solve(newton_work=0)
    assert (budget.newton_stop, budget.newton_iterations) == ("budget", 0), budget
