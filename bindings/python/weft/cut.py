"""Cutting a mesh open into a disk (seams)."""

from __future__ import annotations

from ctypes import c_bool, c_double, c_size_t, c_uint32
from dataclasses import dataclass
from typing import Any, List, Sequence

import numpy as np

from . import _lib
from ._util import Handle, PathLike, as_f64, as_u32, encode_path
from .mesh import Mesh


@dataclass(frozen=True)
class Seam:
    """One seam: its range of seam pairs and whether the user asked for it."""

    first_pair: int
    pair_count: int
    is_user: bool


class Cut(Handle):
    """A mesh cut open (``weft_cut``); build with :func:`cut_to_disk` or :func:`cut_along`.

    Cut vertex v < :attr:`original_vertex_count` is original vertex v; copies of seam
    vertices follow. Faces keep their order.
    """

    _free = "weft_cut_free"

    @property
    def mesh(self) -> Mesh:
        """The cut mesh (a new :class:`Mesh`), ready for :class:`Solver`."""
        out = _lib.new_handle()
        _lib.call("weft_cut_get_mesh", self._handle, out)
        return Mesh._from_handle(out)

    @property
    def vertex_count(self) -> int:
        """Vertices of the cut mesh."""
        return int(_lib.fn("weft_cut_vertex_count")(self._handle))

    @property
    def original_vertex_count(self) -> int:
        """Vertices of the original mesh."""
        return int(_lib.fn("weft_cut_original_vertex_count")(self._handle))

    @property
    def vertex_map(self) -> np.ndarray:
        """Per cut vertex, its original vertex (uint32)."""
        n = self.vertex_count
        out = np.empty(n, dtype=np.uint32)
        _lib.call("weft_cut_get_vertex_map", self._handle, _lib.ptr(out, c_uint32), n)
        return out

    @property
    def seam_pairs(self) -> np.ndarray:
        """``k x 6`` uint32: original edge a b, left cut vertices of a b, right of a b."""
        k = int(_lib.fn("weft_cut_seam_pair_count")(self._handle))
        out = np.empty((k, 6), dtype=np.uint32)
        _lib.call("weft_cut_get_seam_pairs", self._handle, _lib.ptr(out, c_uint32), k)
        return out

    @property
    def seams(self) -> List[Seam]:
        """The seams, user seams first, then automatic ones."""
        k = int(_lib.fn("weft_cut_seam_count")(self._handle))
        ranges = np.empty((k, 2), dtype=np.uintp)
        user = np.empty(k, dtype=np.bool_)
        _lib.call("weft_cut_get_seams", self._handle, _lib.ptr(ranges, c_size_t), _lib.ptr(user, c_bool), k)
        return [Seam(int(r[0]), int(r[1]), bool(u)) for r, u in zip(ranges, user)]

    def seam_report(self, uv: Any) -> np.ndarray:
        """Per seam: 3D length, uv length left, uv length right, left - right (``k x 4``)."""
        a = as_f64(uv, 2, "uv")
        k = int(_lib.fn("weft_cut_seam_count")(self._handle))
        out = np.empty((k, 4), dtype=np.float64)
        _lib.call("weft_cut_seam_report", self._handle, _lib.ptr(a, c_double), a.shape[0],
                  _lib.ptr(out, c_double), k)
        return out

    def write_obj(self, uv: Any, path: PathLike) -> None:
        """Write the original mesh with the cut mesh's ``uv`` as per-corner ``vt`` to OBJ."""
        a = as_f64(uv, 2, "uv")
        _lib.call("weft_cut_write_obj", self._handle, _lib.ptr(a, c_double), a.shape[0], encode_path(path))


def _wrap(h: Any) -> Cut:
    c = Cut.__new__(Cut)
    Handle.__init__(c, h)
    return c


def cut_to_disk(mesh: Mesh) -> Cut:
    """Cut ``mesh`` open into a disk automatically (a disk comes back uncut)."""
    out = _lib.new_handle()
    _lib.call("weft_mesh_cut_to_disk", mesh._handle, out)
    return _wrap(out)


def cut_along(mesh: Mesh, seams: Sequence[Any], complete_to_disk: bool = False) -> Cut:
    """Cut ``mesh`` open along ``seams`` (each an edge path of >= 2 vertex indices)."""
    parts = [as_u32(s, None, f"seams[{i}]") for i, s in enumerate(seams)]
    lengths = np.array([p.size for p in parts], dtype=np.uintp)
    flat = np.ascontiguousarray(np.concatenate(parts) if parts else np.empty(0, np.uint32), dtype=np.uint32)
    out = _lib.new_handle()
    _lib.call("weft_mesh_cut_along", mesh._handle, _lib.ptr(flat, c_uint32) if flat.size else None,
              _lib.ptr(lengths, c_size_t) if lengths.size else None, len(parts), bool(complete_to_disk), out)
    return _wrap(out)
