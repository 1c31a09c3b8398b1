"""Flattening constraints: pinned uv positions and yarn lines."""

from __future__ import annotations

from ctypes import c_uint32
import math
from typing import Any, Iterable, Optional, Sequence, Tuple

from . import _lib
from ._errors import Status, WeftError
from ._util import Handle, as_u32


class Constraints(Handle):
    """A set of constraints (``weft_constraints``); indices are checked by :class:`Solver`.

    Args:
        pins: optional ``(vertex, u, v)`` triples, see :meth:`pin`.
        same_u: optional vertex lists, see :meth:`same_u`.
        same_v: optional vertex lists, see :meth:`same_v`.
        grain: optional ``(x, y, z)`` grain direction, see :meth:`set_grain`.
        grain_at: the grain's vertex (needs ``grain``); None = nearest the area centroid.
        grain_curve: optional vertex path that is one warp yarn, see :meth:`set_grain_curve`.
    """

    _free = "weft_constraints_free"

    def __init__(
        self,
        pins: Iterable[Tuple[int, float, float]] = (),
        same_u: Iterable[Any] = (),
        same_v: Iterable[Any] = (),
        grain: Optional[Sequence[float]] = None,
        grain_at: Optional[int] = None,
        grain_curve: Any = None,
    ) -> None:
        out = _lib.new_handle()
        _lib.call("weft_constraints_new", out)
        super().__init__(out)
        for vertex, u, v in pins:
            self.pin(vertex, u, v)
        for line in same_u:
            self.same_u(line)
        for line in same_v:
            self.same_v(line)
        if grain_at is not None and grain is None:
            raise WeftError(Status.INVALID_ARGUMENT, f"grain_at={grain_at} needs grain=(x, y, z)")
        if grain_curve is not None:
            self.set_grain_curve(grain_curve)
        if grain is not None:
            self.set_grain(grain, grain_at)

    def pin(self, vertex: int, u: float, v: float) -> "Constraints":
        """Pin ``vertex`` at ``(u, v)`` (finite). Returns ``self`` for chaining."""
        if not 0 <= int(vertex) <= 0xFFFFFFFF:
            raise WeftError(Status.INVALID_ARGUMENT, f"pin: vertex {vertex} is not a vertex index")
        _lib.call("weft_constraints_pin_uv", self._handle, int(vertex), float(u), float(v))
        return self

    def same_u(self, vertices: Any) -> "Constraints":
        """These vertices share one u (a yarn running along v, e.g. the straight grain)."""
        idx = as_u32(vertices, None, "same_u")
        _lib.call("weft_constraints_same_u", self._handle, _lib.ptr(idx, c_uint32), idx.size)
        return self

    def same_v(self, vertices: Any) -> "Constraints":
        """These vertices share one v (a yarn running along u)."""
        idx = as_u32(vertices, None, "same_v")
        _lib.call("weft_constraints_same_v", self._handle, _lib.ptr(idx, c_uint32), idx.size)
        return self

    def set_grain(self, direction: Sequence[float], at: Optional[int] = None) -> "Constraints":
        """The warp yarn through vertex ``at`` (None: the vertex nearest the area centroid,
        or the middle of the grain curve) runs along ``direction`` projected onto the
        surface there, u increasing along it; the solver then starts from a net draped
        along it. ``direction`` is three finite numbers, not all zero."""
        try:
            x, y, z = (float(d) for d in direction)
        except (TypeError, ValueError):
            raise WeftError(
                Status.INVALID_ARGUMENT, f"set_grain: direction {direction!r} is not three numbers"
            ) from None
        if at is None:
            vertex = -1
        elif isinstance(at, bool) or not 0 <= int(at) <= 0xFFFFFFFF or int(at) != at:
            raise WeftError(Status.INVALID_ARGUMENT, f"set_grain: vertex {at!r} is not a vertex index")
        else:
            vertex = int(at)
        if not all(math.isfinite(d) for d in (x, y, z)):
            raise WeftError(
                Status.INVALID_ARGUMENT, f"set_grain: direction ({x}, {y}, {z}) is not finite"
            )
        _lib.call("weft_constraints_set_grain", self._handle, x, y, z, vertex)
        return self

    def set_grain_curve(self, vertices: Any) -> "Constraints":
        """These vertices (an edge path, at least two) are one warp yarn: they share their
        v; u increases along their order, or along the grain direction when one is set."""
        idx = as_u32(vertices, None, "grain_curve")
        _lib.call("weft_constraints_set_grain_curve", self._handle, _lib.ptr(idx, c_uint32), idx.size)
        return self

    def clear_grain(self) -> "Constraints":
        """Remove the grain and the grain curve."""
        _lib.call("weft_constraints_clear_grain", self._handle)
        return self
