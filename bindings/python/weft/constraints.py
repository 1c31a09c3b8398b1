"""Flattening constraints: pinned uv positions and yarn lines."""

from __future__ import annotations

from ctypes import c_uint32
from typing import Any, Iterable, Tuple

from . import _lib
from ._errors import Status, WeftError
from ._util import Handle, as_u32


class Constraints(Handle):
    """A set of constraints (``weft_constraints``); indices are checked by :class:`Solver`.

    Args:
        pins: optional ``(vertex, u, v)`` triples, see :meth:`pin`.
        same_u: optional vertex lists, see :meth:`same_u`.
        same_v: optional vertex lists, see :meth:`same_v`.
    """

    _free = "weft_constraints_free"

    def __init__(
        self,
        pins: Iterable[Tuple[int, float, float]] = (),
        same_u: Iterable[Any] = (),
        same_v: Iterable[Any] = (),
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
