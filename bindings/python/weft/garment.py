"""Garments: pieces flattened jointly so that every seam's two sides have one uv length."""

from __future__ import annotations

from ctypes import byref, c_double, c_size_t, c_uint32
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from . import _lib
from ._errors import Status, WeftError
from ._util import Handle, as_f64, as_u32
from .mesh import Mesh
from .solver import METHODS, _DictLike, _enum

_INT_OPTIONS = (
    "piece_max_iterations",
    "anderson_history",
    "max_iterations",
    "lbfgs_history",
    "newton_iterations",
)
_FLOAT_OPTIONS = ("shear_limit_deg", "seam_weight", "seam_tolerance", "max_balance", "piece_error_ratio")
_BOOL_OPTIONS = ("balance", "seam_split")
_U64_OPTIONS = ("newton_work",)
#: ``enum weft_newton_stop`` by value.
NEWTON_STOPS = ("off", "quality", "stalled", "cap", "budget")


def garment_options(**options: Any) -> _lib.GarmentOptions:
    """A ``weft_garment_options`` from the library's defaults and keyword overrides.

    Keys (the C fields): ``method`` ("chebyshev", "arap"), ``shear_limit_deg``,
    ``piece_max_iterations``, ``anderson_history``, ``seam_weight``, ``max_iterations``,
    ``seam_tolerance``, ``balance``, ``max_balance``, ``lbfgs_history``, ``seam_split``,
    ``newton_iterations``, ``piece_error_ratio``, ``newton_work``. An unknown key or a value of the wrong type
    raises :class:`WeftError` (``INVALID_ARGUMENT``) here; a value out of range is refused by
    :meth:`Garment.solve`, the message naming the field (``options.seam_weight: ...``).
    """
    o = _lib.fn("weft_garment_options_default")()
    for key, value in options.items():
        if key == "method":
            o.method = _enum(value, METHODS, "method")
        elif key in _INT_OPTIONS:
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) <= 0xFFFFFFFF:
                raise WeftError(Status.INVALID_ARGUMENT, f"{key}: expected a non-negative int, got {value!r}")
            setattr(o, key, int(value))
        elif key in _U64_OPTIONS:
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) < 1 << 64:
                raise WeftError(Status.INVALID_ARGUMENT, f"{key}: expected a non-negative int, got {value!r}")
            setattr(o, key, int(value))
        elif key in _FLOAT_OPTIONS:
            setattr(o, key, float(value))
        elif key in _BOOL_OPTIONS:
            if not isinstance(value, (bool, np.bool_)):
                raise WeftError(Status.INVALID_ARGUMENT, f"{key}: expected a bool, got {value!r}")
            setattr(o, key, bool(value))
        else:
            raise WeftError(Status.INVALID_ARGUMENT, f"unknown garment option {key!r}")
    return o


@dataclass(frozen=True)
class GarmentReport(_DictLike):
    """What one :meth:`Garment.solve` did (``weft_garment_report``)."""

    #: Joint local-global iterations, then the Newton steps accepted after them.
    iterations: int
    newton_iterations: int
    #: Whether the local-global phase met its stop rule before ``max_iterations``.
    converged: bool
    #: The largest relative seam length difference of the result.
    max_seam_mismatch: float
    #: The joint objective at the end.
    objective: float
    seconds_separate: float
    seconds_joint: float
    #: Why the Newton polish stopped: "off", "quality", "stalled", "cap" or "budget".
    newton_stop: str


@dataclass(frozen=True)
class PieceReport(_DictLike):
    """One piece of the solved garment against its own separate flattening
    (``weft_piece_report``): Chebyshev error (3-D areas), shear, flips, outline overlaps,
    grain."""

    error_avg: float
    face_max: float
    max_shear_deg: float
    flipped: int
    overlaps: int
    separate_error_avg: float
    separate_max_shear_deg: float
    separate_flipped: int
    separate_overlaps: int
    #: Iterations of the piece's own flattening.
    separate_iterations: int
    #: The separate error_avg, floored at 1e-3 of the garment's largest; ``error_ratio`` is
    #: error_avg over it (the Newton polish runs while some ratio exceeds
    #: ``piece_error_ratio``).
    reference_error_avg: float
    error_ratio: float
    #: Whether the piece has a grain; ``grain_angle_deg`` (warp against grain at
    #: ``grain_vertex``) is NaN without one.
    has_grain: bool
    grain_angle_deg: float
    grain_vertex: int
    shrinkage_warp_pct: float
    shrinkage_weft_pct: float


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
    all pieces jointly; then :meth:`uv` gives each piece's cut uv, :meth:`seam_report`
    each seam's lengths and :meth:`piece_report` each piece's error against its own
    separate flattening.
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

    def solve(self, **options: Any) -> GarmentReport:
        """Validates and flattens all pieces jointly; ``options`` as in
        :func:`garment_options` (none: the defaults). Returns what the solve did. A bad
        option raises :class:`WeftError` (``INVALID_ARGUMENT``) naming the field, and leaves
        the garment unsolved."""
        o = garment_options(**options)
        r = _lib.GarmentReport()
        _lib.call("weft_garment_solve_with", self._handle, byref(o), byref(r))
        fields = {f: getattr(r, f) for f, _ in r._fields_}
        fields["newton_stop"] = NEWTON_STOPS[fields["newton_stop"]]
        return GarmentReport(**fields)

    def piece_report(self, piece: int) -> PieceReport:
        """The report of piece ``piece`` of the solved garment."""
        r = _lib.PieceReport()
        _lib.call("weft_garment_piece_report", self._handle, int(piece), byref(r))
        return PieceReport(**{f: getattr(r, f) for f, _ in r._fields_})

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
