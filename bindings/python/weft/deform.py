"""3D deformation that keeps yarn lengths (``weft_deformer``)."""

from __future__ import annotations

from ctypes import byref, c_double, c_uint32
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _lib
from ._errors import Status, WeftError
from ._util import Handle, as_f64, as_u32
from .mesh import Mesh
from .solver import _DictLike

_FLOAT_KEYS = ("shear_weight", "bending_weight", "density", "time_step", "damping",
               "tolerance", "collision_margin")


def deformer_options(**options: Any) -> _lib.DeformerOptions:
    """A ``weft_deformer_options`` from the defaults and keyword overrides (field names)."""
    o = _lib.fn("weft_deformer_options_default")()
    for key, value in options.items():
        if key in _FLOAT_KEYS:
            setattr(o, key, float(value))
        elif key == "max_iterations":
            o.max_iterations = int(value)
        elif key == "gravity":
            g = as_f64(value, None, "gravity")
            if g.size != 3:
                raise WeftError(Status.INVALID_ARGUMENT, "gravity: expected 3 values")
            o.gravity[:] = [float(x) for x in g]
        else:
            raise WeftError(Status.INVALID_ARGUMENT, f"unknown deformer option {key!r}")
    return o


@dataclass(frozen=True)
class DeformReport(_DictLike):
    """What one :meth:`Deformer.step` / :meth:`Deformer.deform` call did."""

    iterations: int
    converged: bool
    objective: float
    change: float
    pushed: int
    seconds: float


class Deformer(Handle):
    """Deforms a mesh in 3D keeping the yarn lengths of its flattening.

    Args:
        mesh: the mesh (copied; any manifold topology).
        uv: ``n x 2`` uv per vertex, or None with ``corner_uv`` (``m x 3 x 2``) instead.
        **options: see :func:`deformer_options`.
    """

    _free = "weft_deformer_free"

    def __init__(self, mesh: Mesh, uv: Any = None, corner_uv: Any = None, **options: Any) -> None:
        opts = deformer_options(**options)
        out = _lib.new_handle()
        if (uv is None) == (corner_uv is None):
            raise WeftError(Status.INVALID_ARGUMENT, "Deformer: give exactly one of uv and corner_uv")
        if uv is not None:
            a = as_f64(uv, 2, "uv")
            _lib.call("weft_deformer_new", mesh._handle, _lib.ptr(a, c_double), a.shape[0], byref(opts), out)
        else:
            c = np.ascontiguousarray(corner_uv, dtype=np.float64)
            m = c.size // 6
            if c.size != 6 * m:
                raise WeftError(Status.INVALID_ARGUMENT, "corner_uv: expected m x 3 x 2 values")
            _lib.call("weft_deformer_new_corner_uv", mesh._handle, _lib.ptr(c, c_double), m, byref(opts), out)
        super().__init__(out)

    def set_options(self, **options: Any) -> None:
        """Replace the options (defaults plus the given overrides)."""
        _lib.call("weft_deformer_set_options", self._handle, byref(deformer_options(**options)))

    def set_handles(self, vertices: Any, targets: Any) -> None:
        """Pin ``vertices[i]`` to ``targets[i]`` (``k x 3``); empty removes all handles."""
        v = as_u32(vertices, None, "vertices")
        t = as_f64(targets, 3, "targets") if v.size else np.empty((0, 3))
        _lib.call("weft_deformer_set_handles", self._handle, _lib.ptr(v, c_uint32) if v.size else None,
                  _lib.ptr(t, c_double) if v.size else None, v.size)

    def move_handles(self, vertices: Any, targets: Any) -> None:
        """Move the targets of existing handles (no refactorisation)."""
        v = as_u32(vertices, None, "vertices")
        t = as_f64(targets, 3, "targets")
        _lib.call("weft_deformer_move_handles", self._handle, _lib.ptr(v, c_uint32), _lib.ptr(t, c_double), v.size)

    def add_plane(self, point: Any, normal: Any) -> None:
        """Add the half-space behind the plane through ``point`` with outward ``normal``."""
        p, n = as_f64(point, None, "point"), as_f64(normal, None, "normal")
        _lib.call("weft_deformer_add_plane", self._handle, _lib.ptr(p, c_double), _lib.ptr(n, c_double))

    def add_sphere(self, center: Any, radius: float) -> None:
        """Add a sphere collider."""
        c = as_f64(center, None, "center")
        _lib.call("weft_deformer_add_sphere", self._handle, _lib.ptr(c, c_double), float(radius))

    def add_mesh_collider(self, mesh: Mesh) -> None:
        """Add the inside of a closed mesh as a collider."""
        _lib.call("weft_deformer_add_mesh_collider", self._handle, mesh._handle)

    def clear_colliders(self) -> None:
        """Remove all colliders."""
        _lib.call("weft_deformer_clear_colliders", self._handle)

    def _run(self, name: str, *args: Any) -> DeformReport:
        r = _lib.DeformReport()
        _lib.call(name, self._handle, *args, byref(r))
        return DeformReport(int(r.iterations), bool(r.converged), float(r.objective),
                            float(r.change), int(r.pushed), float(r.seconds))

    def step(self, n: int = 1) -> DeformReport:
        """Run up to ``n`` iterations."""
        return self._run("weft_deformer_step", int(n))

    def deform(self) -> DeformReport:
        """Iterate until the stop rule or ``max_iterations``."""
        return self._run("weft_deformer_deform")

    @property
    def vertex_count(self) -> int:
        """Rows of :meth:`positions`."""
        return int(_lib.fn("weft_deformer_vertex_count")(self._handle))

    @property
    def triangle_count(self) -> int:
        """Length of the per-face outputs."""
        return int(_lib.fn("weft_deformer_triangle_count")(self._handle))

    def positions(self) -> np.ndarray:
        """The current ``n x 3`` positions."""
        out = np.empty((self.vertex_count, 3), dtype=np.float64)
        _lib.call("weft_deformer_get_positions", self._handle, _lib.ptr(out, c_double), out.shape[0])
        return out

    def set_positions(self, positions: Any) -> None:
        """Replace the current positions (velocities are zeroed)."""
        p = as_f64(positions, 3, "positions")
        _lib.call("weft_deformer_set_positions", self._handle, _lib.ptr(p, c_double), p.shape[0])

    def face_stretch(self) -> np.ndarray:
        """``m x 2``: surface length of a unit step along u, along v (1 = no stretch)."""
        out = np.empty((self.triangle_count, 2), dtype=np.float64)
        _lib.call("weft_deformer_face_stretch", self._handle, _lib.ptr(out, c_double), out.shape[0])
        return out

    def shear_angles(self) -> np.ndarray:
        """Per-face shear angle in degrees."""
        out = np.empty(self.triangle_count, dtype=np.float64)
        _lib.call("weft_deformer_shear_angles", self._handle, _lib.ptr(out, c_double), out.shape[0])
        return out
