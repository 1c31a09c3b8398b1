"""The flattening solver."""

from __future__ import annotations

import ctypes
from ctypes import byref, c_double, c_uint32
from dataclasses import asdict, dataclass
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np

from . import _lib
from ._errors import Status, WeftError
from ._util import Handle, as_f64
from .constraints import Constraints
from .isolines import Net, Polyline, _axis_code, _net_from_handle, _polylines_from_handle
from .mesh import Mesh

#: ``weft_method`` by name.
METHODS: Dict[str, int] = {"chebyshev": 0, "arap": 1, "lscm": 2}
#: ``weft_lscm_weighting`` by name.
LSCM_WEIGHTINGS: Dict[str, int] = {"area": 0, "area_squared": 1}
#: ``weft_stop_rule`` by name.
STOP_RULES: Dict[str, int] = {"quality": 0, "motion": 1}

#: ``progress(iteration, objective)``; return True (or any truthy value) to cancel.
ProgressFn = Callable[[int, float], Optional[bool]]


class _DictLike:
    """Dataclass results also read like dicts: ``r["error_avg"]``, ``r.as_dict()``."""

    def __getitem__(self, key: str) -> Any:
        if key not in self.__dataclass_fields__:  # type: ignore[attr-defined]
            raise KeyError(key)
        return getattr(self, key)

    def keys(self) -> List[str]:
        return list(self.__dataclass_fields__)  # type: ignore[attr-defined]

    def as_dict(self) -> Dict[str, Any]:
        """The fields as a plain dict."""
        return asdict(self)  # type: ignore[call-overload]


@dataclass(frozen=True)
class Report(_DictLike):
    """What one :meth:`Solver.step` / :meth:`Solver.flatten` call did (``weft_report``)."""

    iterations: int
    converged: bool
    objective: float
    error_avg: float
    seconds: float


@dataclass(frozen=True)
class ErrorSummary(_DictLike):
    """The Chebyshev error of the current uv (``weft_error_summary``); areas are 3D."""

    error_sum: float
    error_avg: float
    face_min: float
    face_max: float
    flipped: int
    max_shear_deg: float
    #: Pairs of outline edges that cross or touch in uv (``weft_solver_overlaps``); 0
    #: before the solver has a uv.
    overlaps: int = 0


@dataclass(frozen=True)
class GrainReport(_DictLike):
    """Where the warp ended up against the grain (``weft_grain_report``)."""

    #: The grain direction used: projected onto the surface at ``vertex``, unit.
    direction: "tuple[float, float, float]"
    #: The grain's vertex (given, or chosen: nearest the centroid / the curve's middle).
    vertex: int
    #: Degrees between ``direction`` and the final warp at ``vertex``.
    angle_deg: float


@dataclass(frozen=True)
class FaceMetrics:
    """Per-face fabric measures of the current uv, one array entry per face."""

    error: np.ndarray
    stretch_u: np.ndarray
    stretch_v: np.ndarray
    yarn_angle_deg: np.ndarray
    shear_deg: np.ndarray
    flipped: np.ndarray


def solver_options(**options: Any) -> _lib.SolverOptions:
    """A ``weft_solver_options`` from the defaults and keyword overrides.

    Keys: ``method`` ("chebyshev", "arap", "lscm"), ``max_iterations``, ``tolerance``,
    ``energy_tolerance``, ``shear_limit_deg``, ``lscm_weighting`` ("area", "area_squared"),
    ``anderson_history``. Unknown keys raise :class:`WeftError` (``INVALID_ARGUMENT``).
    ``stop_rule`` is no field of this struct: :class:`Solver` takes it and calls
    :meth:`Solver.set_stop_rule`.
    """
    o = _lib.fn("weft_solver_options_default")()
    for key, value in options.items():
        if key == "method":
            o.method = _enum(value, METHODS, "method")
        elif key == "lscm_weighting":
            o.lscm_weighting = _enum(value, LSCM_WEIGHTINGS, "lscm_weighting")
        elif key in ("max_iterations", "anderson_history"):
            if not isinstance(value, (int, np.integer)) or not 0 <= int(value) <= 0xFFFFFFFF:
                raise WeftError(Status.INVALID_ARGUMENT, f"{key}: expected a non-negative int, got {value!r}")
            setattr(o, key, int(value))
        elif key in ("tolerance", "energy_tolerance", "shear_limit_deg"):
            setattr(o, key, float(value))
        else:
            raise WeftError(Status.INVALID_ARGUMENT, f"unknown solver option {key!r}")
    return o


def _enum(value: Union[str, int], table: Dict[str, int], what: str) -> int:
    if isinstance(value, str):
        if value.lower() not in table:
            raise WeftError(
                Status.INVALID_ARGUMENT, f"{what}: {value!r} is not one of {', '.join(table)}"
            )
        return table[value.lower()]
    return int(value)


class Solver(Handle):
    """A flattening in progress (``weft_solver``).

    Args:
        mesh: a valid disk-topology :class:`Mesh` (copied).
        constraints: optional :class:`Constraints` (copied).
        progress: optional ``progress(iteration, objective)`` called after every iteration;
            a truthy return cancels (``WeftError`` with ``CANCELLED``; the solver keeps the
            last completed iteration). An exception raised in it cancels and is re-raised.
        **options: solver options, see :func:`solver_options`; also ``stop_rule``
            ("quality", the default: stop when the result has settled; "motion": the paper's
            rule, relative uv change below ``tolerance``) and ``injective`` (default True,
            see :meth:`set_injective`).

    Raises:
        WeftError: ``INVALID_MESH`` / ``NOT_DISK`` naming the offending vertex or face,
            ``INVALID_ARGUMENT`` for bad options or contradictory constraints.
    """

    _free = "weft_solver_free"

    def __init__(
        self,
        mesh: Mesh,
        constraints: Optional[Constraints] = None,
        progress: Optional[ProgressFn] = None,
        **options: Any,
    ) -> None:
        if not isinstance(mesh, Mesh):
            raise WeftError(Status.INVALID_ARGUMENT, f"mesh: expected a weft.Mesh, got {type(mesh).__name__}")
        if constraints is not None and not isinstance(constraints, Constraints):
            raise WeftError(
                Status.INVALID_ARGUMENT,
                f"constraints: expected a weft.Constraints, got {type(constraints).__name__}",
            )
        stop_rule = options.pop("stop_rule", None)
        if stop_rule is not None:
            stop_rule = _enum(stop_rule, STOP_RULES, "stop_rule")
        injective = options.pop("injective", True)
        opts = solver_options(**options)
        out = _lib.new_handle()
        _lib.call(
            "weft_solver_new",
            mesh._handle,
            constraints._handle if constraints is not None else None,
            byref(opts),
            out,
        )
        super().__init__(out)
        self._mesh = mesh
        self._callback: Any = None
        self._progress: Optional[ProgressFn] = None
        self._progress_exc: Optional[BaseException] = None
        if progress is not None:
            self.set_progress(progress)
        if stop_rule is not None:
            self.set_stop_rule(stop_rule)
        if not injective:
            self.set_injective(False)

    # -- setup -----------------------------------------------------------------------------

    @property
    def mesh(self) -> Mesh:
        """The mesh the solver was built from."""
        return self._mesh

    @property
    def vertex_count(self) -> int:
        """The rows of :meth:`uv`."""
        return int(_lib.fn("weft_solver_vertex_count")(self._handle))

    @property
    def triangle_count(self) -> int:
        """The length of the per-face outputs."""
        return int(_lib.fn("weft_solver_triangle_count")(self._handle))

    @property
    def iterations(self) -> int:
        """Iterations since the last start (LSCM or :meth:`set_uv`)."""
        return int(_lib.fn("weft_solver_iterations")(self._handle))

    def set_stop_rule(self, rule: Union[str, int]) -> None:
        """The stop rule of the following ``step`` / ``flatten`` calls: "quality" (the
        default) or "motion" (the paper's rule)."""
        _lib.call("weft_solver_set_stop_rule", self._handle, _enum(rule, STOP_RULES, "stop_rule"))

    def set_progress(self, progress: Optional[ProgressFn]) -> None:
        """Replace the progress callback (None for none)."""
        if progress is None:
            _lib.call("weft_solver_set_progress", self._handle, None, None)
            self._callback = self._progress = None
            return

        def trampoline(iteration: int, objective: float, _user: Any) -> int:
            try:
                return 1 if progress(int(iteration), float(objective)) else 0
            except BaseException as exc:  # never unwind into C
                self._progress_exc = exc
                return 1

        cb = _lib.PROGRESS_FN(trampoline)
        _lib.call("weft_solver_set_progress", self._handle, ctypes.cast(cb, ctypes.c_void_p), None)
        self._callback, self._progress = cb, progress

    def set_injective(self, injective: bool) -> None:
        """Switch the injectivity safeguards (on by default) for what follows: False gives
        the paper's unconstrained iterations, which may fold."""
        _lib.call("weft_solver_set_injective", self._handle, bool(injective))

    def init_lscm(self) -> None:
        """Start (again) from the LSCM flattening, honouring the constraints."""
        _lib.call("weft_solver_init_lscm", self._handle)

    def init_drape(self) -> None:
        """Start (again) from the net draped along the grain (the default start when the
        constraints set a grain); ``INVALID_ARGUMENT`` without one."""
        _lib.call("weft_solver_init_drape", self._handle)

    def set_uv(self, uv: Any) -> None:
        """Start from the given ``n x 2`` uv (warm start)."""
        a = as_f64(uv, 2, "uv")
        _lib.call("weft_solver_set_uv", self._handle, _lib.ptr(a, c_double), a.shape[0])

    # -- iterations ------------------------------------------------------------------------

    def _run(self, name: str, *args: Any) -> Report:
        r = _lib.Report()
        self._progress_exc = None
        status = _lib.fn(name)(self._handle, *args, byref(r))
        if self._progress_exc is not None:
            exc, self._progress_exc = self._progress_exc, None
            raise exc
        _lib.check(status)
        return Report(int(r.iterations), bool(r.converged), float(r.objective), float(r.error_avg), float(r.seconds))

    def step(self, n: int = 1) -> Report:
        """Run up to ``n`` iterations (fewer when a stop rule is met)."""
        if not isinstance(n, (int, np.integer)) or not 0 <= int(n) <= 0xFFFFFFFF:
            raise WeftError(Status.INVALID_ARGUMENT, f"step: n must be a non-negative int, got {n!r}")
        return self._run("weft_solver_step", int(n))

    def flatten(self) -> Report:
        """Iterate until a stop rule holds or ``max_iterations`` have run; the report."""
        return self._run("weft_solver_flatten")

    # -- results ---------------------------------------------------------------------------

    def uv(self) -> np.ndarray:
        """The current ``n x 2`` float64 flattening (true scale; unreferenced vertices at 0).

        Raises:
            WeftError: ``INVALID_ARGUMENT`` before the first ``init_lscm``, ``set_uv``,
                ``step`` or ``flatten`` (there is no uv yet).
        """
        out = np.empty((self.vertex_count, 2), dtype=np.float64)
        _lib.call("weft_solver_get_uv", self._handle, _lib.ptr(out, c_double), out.shape[0])
        return out

    def error(self) -> ErrorSummary:
        """The Chebyshev error summary of the current uv, with its outline overlaps."""
        e = _lib.ErrorSummary()
        _lib.call("weft_solver_error", self._handle, byref(e))
        try:
            overlaps = self.overlaps()
        except WeftError as err:
            if err.status != Status.INVALID_ARGUMENT:
                raise
            overlaps = 0  # no uv yet
        return ErrorSummary(
            float(e.error_sum), float(e.error_avg), float(e.face_min), float(e.face_max),
            int(e.flipped), float(e.max_shear_deg), overlaps,
        )

    def overlaps(self) -> int:
        """Pairs of outline edges of the current uv that cross or touch: the piece
        overlaps itself in the plane (0 for a piece that can be cut as it is).

        Raises:
            WeftError: ``INVALID_ARGUMENT`` before the solver has a uv.
        """
        out = c_uint32(0)
        _lib.call("weft_solver_overlaps", self._handle, byref(out))
        return int(out.value)

    def grain(self) -> Optional[GrainReport]:
        """Where the warp of the current uv runs against the grain; None when the
        constraints set no grain (or grain curve).

        Raises:
            WeftError: ``INVALID_ARGUMENT`` before the solver has a uv.
        """
        g = _lib.GrainReport()
        status = _lib.fn("weft_solver_grain")(self._handle, byref(g))
        if status == Status.INVALID_ARGUMENT and "has no grain" in _lib.last_error_message():
            return None
        _lib.check(status)
        return GrainReport(tuple(float(d) for d in g.direction), int(g.vertex), float(g.angle_deg))

    def _per_face(self, name: str) -> np.ndarray:
        out = np.empty(self.triangle_count, dtype=np.float64)
        _lib.call(name, self._handle, _lib.ptr(out, c_double), out.shape[0])
        return out

    def face_errors(self) -> np.ndarray:
        """Per-face Chebyshev error D^2 (infinite for a collapsed face)."""
        return self._per_face("weft_solver_face_errors")

    def shear_angles(self) -> np.ndarray:
        """Per-face shear angle |90 - yarn angle| in degrees."""
        return self._per_face("weft_solver_shear_angles")

    def face_metrics(self) -> FaceMetrics:
        """Per-face error, stretch along warp and weft, yarn angle, shear and flipped flag."""
        m = self.triangle_count
        buf = (_lib.FaceMetrics * m)()
        _lib.call("weft_solver_face_metrics", self._handle, buf, m)
        F = _lib.FaceMetrics
        names = [f[0] for f in F._fields_]
        dt = np.dtype({
            "names": names,
            "formats": [np.float64] * 5 + [np.bool_],
            "offsets": [getattr(F, k).offset for k in names],
            "itemsize": ctypes.sizeof(F),
        })
        rec = np.frombuffer(buf, dtype=dt, count=m) if m else np.empty(0, dtype=dt)
        return FaceMetrics(
            np.array(rec["error"]), np.array(rec["stretch_u"]), np.array(rec["stretch_v"]),
            np.array(rec["yarn_angle_deg"]), np.array(rec["shear_deg"]), np.array(rec["flipped"], dtype=bool),
        )

    def objective_history(self) -> np.ndarray:
        """The objective of the start uv, then one per iteration since the last start."""
        n = int(_lib.fn("weft_solver_objective_history_length")(self._handle))
        out = np.empty(n, dtype=np.float64)
        _lib.call("weft_solver_objective_history", self._handle, _lib.ptr(out, c_double) if n else None, n)
        return out

    def isolines(self, spacing: float, offset: float = 0.0, axis: Union[str, int] = "both") -> List[Polyline]:
        """Isolines u = k*spacing + offset and/or v = ... of the current uv."""
        out = _lib.new_handle()
        _lib.call(
            "weft_isolines_from_solver", self._handle, _axis_code(axis), float(spacing), float(offset), out
        )
        return _polylines_from_handle(out, spacing, offset)

    def net(self, spacing: float, offset_u: float = 0.0, offset_v: float = 0.0) -> Net:
        """The Chebyshev net of the current uv at ``spacing``."""
        out = _lib.new_handle()
        _lib.call(
            "weft_net_from_solver", self._handle, float(spacing), float(offset_u), float(offset_v), out
        )
        return _net_from_handle(out)


def flatten(mesh: Mesh, constraints: Optional[Constraints] = None, **options: Any) -> "tuple[np.ndarray, Report, ErrorSummary]":
    """Flatten ``mesh`` in one call: ``(uv, report, error)``."""
    s = Solver(mesh, constraints, **options)
    try:
        report = s.flatten()
        return s.uv(), report, s.error()
    finally:
        s.close()
