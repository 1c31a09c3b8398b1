"""Garments: pieces flattened jointly so that every seam's two sides have one uv length."""

from __future__ import annotations

from ctypes import byref, c_double, c_size_t, c_uint32
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from . import _lib
from ._util import Handle, as_f64, as_u32
from .mesh import Mesh


@dataclass(frozen=True)
class SeamReport:
    """One seam of a solved garment (``weft_seam_report``; lengths in mesh units)."""

    length_3d_a: float
    length_3d_b: float
    #: uv lengths of sides a and b at finished size, their difference a - b and its
    #: absolute value over the larger length.
    uv_length_a: float
    uv_length_b: float
    difference: float
    relative_difference: float
    #: Lengths on the cut pattern (shrinkage applied).
    cut_length_a: float
    cut_length_b: float


class Garment(Handle):
    """Pieces (meshes with a name and an optional grain) and seams between them.

    ``add_piece`` / ``add_seam`` return indices; :meth:`solve` checks the garment (a bad
    seam raises :class:`WeftError` naming the seam, the piece and the vertex) and flattens
    all pieces jointly; then :meth:`uv` gives each piece's cut uv and :meth:`seam_report`
    each seam's lengths.
    """

    _free = "weft_garment_free"

    def __init__(self) -> None:
        out = _lib.new_handle()
        _lib.call("weft_garment_new", out)
        super().__init__(out)
        self._vertex_counts: list = []
        self._seams = 0

    def add_piece(
        self,
        name: str,
        mesh: Mesh,
        grain: Optional[Sequence[float]] = None,
        grain_at: Optional[int] = None,
    ) -> int:
        """Adds a copy of ``mesh`` called ``name``; ``grain`` as in ``Constraints(grain=)``."""
        g = None if grain is None else as_f64(grain, None, "grain")
        if g is not None and g.shape != (3,):
            raise ValueError("grain must be 3 numbers")
        index = c_size_t()
        _lib.call(
            "weft_garment_add_piece",
            self._handle,
            name.encode("utf-8"),
            mesh._handle,
            None if g is None else _lib.ptr(g, c_double),
            -1 if grain_at is None else int(grain_at),
            byref(index),
        )
        self._vertex_counts.append(mesh.vertex_count)
        return int(index.value)

    def set_shrinkage(self, warp_pct: float, weft_pct: float, piece: Optional[int] = None) -> None:
        """Shrinkage of one piece, or of the garment (pieces without their own)."""
        k = c_size_t(-1).value if piece is None else int(piece)
        _lib.call("weft_garment_set_shrinkage", self._handle, k, float(warp_pct), float(weft_pct))

    def add_seam(
        self, a: "tuple[int, Any]", b: "tuple[int, Any]", match_points: bool = False
    ) -> int:
        """Sews side ``a`` = (piece, vertex path) to side ``b``; a[1][0] meets b[1][0]."""
        va, vb = as_u32(a[1], None, "vertices a"), as_u32(b[1], None, "vertices b")
        index = c_size_t()
        _lib.call(
            "weft_garment_add_seam",
            self._handle,
            int(a[0]),
            _lib.ptr(va, c_uint32),
            va.shape[0],
            int(b[0]),
            _lib.ptr(vb, c_uint32),
            vb.shape[0],
            1 if match_points else 0,
            byref(index),
        )
        self._seams += 1
        return int(index.value)

    def solve(self) -> None:
        """Validates and flattens all pieces jointly (default options)."""
        _lib.call("weft_garment_solve", self._handle)

    def uv(self, piece: int) -> np.ndarray:
        """The cut uv of piece ``piece`` (``#V x 2``, shrinkage applied)."""
        counts = self._vertex_counts
        n = counts[piece] if 0 <= piece < len(counts) else 1
        out = np.empty((n, 2), dtype=np.float64)
        _lib.call("weft_garment_get_uv", self._handle, int(piece), _lib.ptr(out, c_double), n)
        return out

    def seam_report(self, seam: int) -> SeamReport:
        """The lengths of seam ``seam`` of the solved garment."""
        r = _lib.SeamReport()
        _lib.call("weft_garment_seam_report", self._handle, int(seam), byref(r))
        return SeamReport(**{f: getattr(r, f) for f, _ in r._fields_})
