"""Isolines (yarn lines) and the Chebyshev net of a flattening."""

from __future__ import annotations

from ctypes import c_double, c_int64, c_uint32, c_void_p
from dataclasses import dataclass
from typing import Any, List, Union

import numpy as np

from . import _lib
from ._errors import Status, WeftError
from ._util import as_f64

AXIS_U = 0
AXIS_V = 1
AXIS_BOTH = 2
_AXES = {"u": AXIS_U, "v": AXIS_V, "both": AXIS_BOTH}


def _axis_code(axis: Union[str, int]) -> int:
    if isinstance(axis, str):
        if axis.lower() not in _AXES:
            raise WeftError(Status.INVALID_ARGUMENT, f"axis: {axis!r} is not 'u', 'v' or 'both'")
        return _AXES[axis.lower()]
    return int(axis)


@dataclass(frozen=True)
class Polyline:
    """One isoline: ``uv`` (k x 2) and ``points`` (k x 3) on the surface.

    ``axis`` is "u" (constant u, follows the weft yarns) or "v" (constant v, follows the
    warp); ``closed`` lines connect their last point to the first (not repeated).
    ``spacing`` and ``offset`` are those the lines were computed with (levels
    k*spacing + offset; 0 when unknown): :meth:`weft.Pattern.from_flattening` draws the
    same isolines from them.
    """

    axis: str
    level: float
    closed: bool
    uv: np.ndarray
    points: np.ndarray
    spacing: float = 0.0
    offset: float = 0.0


@dataclass(frozen=True)
class Net:
    """A Chebyshev net: nodes (uv, 3D, integer labels i j) and edges between neighbours."""

    nodes_uv: np.ndarray
    nodes_3d: np.ndarray
    labels: np.ndarray
    edges: np.ndarray


def _polylines_from_handle(h: c_void_p, spacing: float = 0.0, offset: float = 0.0) -> List[Polyline]:
    try:
        count = int(_lib.fn("weft_polylines_count")(h))
        out: List[Polyline] = []
        for i in range(count):
            n = int(_lib.fn("weft_polylines_length")(h, i))
            uv = np.empty((n, 2), dtype=np.float64)
            p3 = np.empty((n, 3), dtype=np.float64)
            _lib.call("weft_polylines_points_uv", h, i, _lib.ptr(uv, c_double), n)
            _lib.call("weft_polylines_points_3d", h, i, _lib.ptr(p3, c_double), n)
            axis = "u" if int(_lib.fn("weft_polylines_axis")(h, i)) == AXIS_U else "v"
            out.append(
                Polyline(axis, float(_lib.fn("weft_polylines_level")(h, i)),
                         bool(_lib.fn("weft_polylines_is_closed")(h, i)), uv, p3, float(spacing), float(offset))
            )
        return out
    finally:
        _lib.fn("weft_polylines_free")(h)


def _net_from_handle(h: c_void_p) -> Net:
    try:
        n = int(_lib.fn("weft_net_node_count")(h))
        m = int(_lib.fn("weft_net_edge_count")(h))
        uv = np.empty((n, 2), dtype=np.float64)
        p3 = np.empty((n, 3), dtype=np.float64)
        lab = np.empty((n, 2), dtype=np.int64)
        edges = np.empty((m, 2), dtype=np.uint32)
        _lib.call("weft_net_nodes_uv", h, _lib.ptr(uv, c_double), n)
        _lib.call("weft_net_nodes_3d", h, _lib.ptr(p3, c_double), n)
        _lib.call("weft_net_node_labels", h, _lib.ptr(lab, c_int64), n)
        _lib.call("weft_net_edges", h, _lib.ptr(edges, c_uint32), m)
        return Net(uv, p3, lab, edges)
    finally:
        _lib.fn("weft_net_free")(h)


def isolines(mesh: Any, uv: Any, spacing: float, offset: float = 0.0, axis: Union[str, int] = "both") -> List[Polyline]:
    """Isolines of the flattening ``uv`` (n x 2) of ``mesh`` at levels k*spacing + offset."""
    a = as_f64(uv, 2, "uv")
    out = _lib.new_handle()
    _lib.call("weft_isolines_from_uv", mesh._handle, _lib.ptr(a, c_double), a.shape[0],
              _axis_code(axis), float(spacing), float(offset), out)
    return _polylines_from_handle(out, spacing, offset)


def net(mesh: Any, uv: Any, spacing: float, offset_u: float = 0.0, offset_v: float = 0.0) -> Net:
    """The Chebyshev net of the flattening ``uv`` of ``mesh``."""
    a = as_f64(uv, 2, "uv")
    out = _lib.new_handle()
    _lib.call("weft_net_from_uv", mesh._handle, _lib.ptr(a, c_double), a.shape[0],
              float(spacing), float(offset_u), float(offset_v), out)
    return _net_from_handle(out)
