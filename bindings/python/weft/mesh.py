"""Triangle meshes."""

from __future__ import annotations

from ctypes import c_double, c_uint32
from typing import Any

import numpy as np

from . import _lib
from ._util import Handle, PathLike, as_f64, as_u32, encode_path


class Mesh(Handle):
    """An immutable triangle mesh (``weft_mesh``).

    Args:
        positions: ``n x 3`` vertex positions (anything numpy turns into float64).
        triangles: ``m x 3`` vertex indices, counter-clockwise seen from the normal's side.

    Raises:
        WeftError: ``INVALID_MESH`` for an empty mesh, an index out of range or a non-finite
            coordinate (the message names the face or vertex); ``INVALID_ARGUMENT`` for arrays
            of the wrong shape or type.
    """

    _free = "weft_mesh_free"

    def __init__(self, positions: Any, triangles: Any) -> None:
        p = as_f64(positions, 3, "positions")
        t = as_u32(triangles, 3, "triangles")
        out = _lib.new_handle()
        _lib.call(
            "weft_mesh_new", _lib.ptr(p, c_double), p.shape[0], _lib.ptr(t, c_uint32), t.shape[0], out
        )
        super().__init__(out)

    @classmethod
    def _from_handle(cls, handle: Any) -> "Mesh":
        obj = cls.__new__(cls)
        Handle.__init__(obj, handle)
        return obj

    @classmethod
    def from_file(cls, path: PathLike) -> "Mesh":
        """Read an OBJ, OFF or STL file (by extension: ``.off`` is OFF, ``.stl`` ASCII or
        binary STL with vertices welded by exact coordinates, anything else OBJ).

        Raises:
            WeftError: ``IO`` when the file cannot be read, ``INVALID_MESH`` when malformed.
        """
        out = _lib.new_handle()
        _lib.call("weft_mesh_from_file", encode_path(path), out)
        return cls._from_handle(out)

    @property
    def vertex_count(self) -> int:
        """The number of vertices."""
        return int(_lib.fn("weft_mesh_vertex_count")(self._handle))

    @property
    def triangle_count(self) -> int:
        """The number of triangles."""
        return int(_lib.fn("weft_mesh_triangle_count")(self._handle))

    @property
    def positions(self) -> np.ndarray:
        """A copy of the ``n x 3`` float64 positions."""
        out = np.empty((self.vertex_count, 3), dtype=np.float64)
        _lib.call("weft_mesh_get_positions", self._handle, _lib.ptr(out, c_double), out.shape[0])
        return out

    @property
    def triangles(self) -> np.ndarray:
        """A copy of the ``m x 3`` uint32 triangles."""
        out = np.empty((self.triangle_count, 3), dtype=np.uint32)
        _lib.call("weft_mesh_get_triangles", self._handle, _lib.ptr(out, c_uint32), out.shape[0])
        return out

    def validate(self) -> None:
        """Check that the mesh can be flattened as one piece (a valid topological disk).

        Raises:
            WeftError: ``INVALID_MESH`` or ``NOT_DISK`` naming the first offending vertex/face.
        """
        _lib.call("weft_mesh_validate", self._handle)

    def is_disk(self) -> bool:
        """Whether :meth:`validate` passes."""
        return int(_lib.fn("weft_mesh_validate")(self._handle)) == 0

    def __repr__(self) -> str:
        if self._h is None:
            return "Mesh(<closed>)"
        return f"Mesh({self.vertex_count} vertices, {self.triangle_count} triangles)"
