"""Loading libweft and declaring its C ABI (include/weft.h) for ctypes.

The library is looked up, in order: the path in the ``WEFT_LIBRARY`` environment variable
(an explicit choice wins), beside this package (``weft/libweft.so``, ``weft/lib/``: where a
wheel or the FreeCAD addon puts it), then the system library path. Struct layouts
mirror the header exactly; ``tests/python/test_abi.py`` checks sizes and offsets against a
C compiler.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
import threading
from ctypes import (
    POINTER,
    Structure,
    c_bool,
    c_char_p,
    c_double,
    c_int,
    c_int64,
    c_size_t,
    c_uint32,
    c_uint64,
    c_void_p,
)
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

from ._errors import Status, WeftError, LibraryNotFoundError

# ----------------------------------------------------------------------------- structs


class SolverOptions(Structure):
    """``struct weft_solver_options``."""

    _fields_ = [
        ("method", c_int),  # enum weft_method
        ("max_iterations", c_uint32),
        ("tolerance", c_double),
        ("energy_tolerance", c_double),
        ("shear_limit_deg", c_double),
        ("lscm_weighting", c_int),  # enum weft_lscm_weighting
        ("anderson_history", c_uint32),
        ("progress", c_void_p),  # weft_progress_fn
        ("user_data", c_void_p),
    ]


class Report(Structure):
    """``struct weft_report``."""

    _fields_ = [
        ("iterations", c_uint32),
        ("converged", c_bool),
        ("objective", c_double),
        ("error_avg", c_double),
        ("seconds", c_double),
    ]


class ErrorSummary(Structure):
    """``struct weft_error_summary``."""

    _fields_ = [
        ("error_sum", c_double),
        ("error_avg", c_double),
        ("face_min", c_double),
        ("face_max", c_double),
        ("flipped", c_uint32),
        ("max_shear_deg", c_double),
    ]


class GrainReport(Structure):
    """``struct weft_grain_report``."""

    _fields_ = [
        ("direction", c_double * 3),
        ("vertex", c_uint32),
        ("angle_deg", c_double),
    ]


class FaceMetrics(Structure):
    """``struct weft_face_metrics``."""

    _fields_ = [
        ("error", c_double),
        ("stretch_u", c_double),
        ("stretch_v", c_double),
        ("yarn_angle_deg", c_double),
        ("shear_deg", c_double),
        ("flipped", c_bool),
    ]


class DeformerOptions(Structure):
    """``struct weft_deformer_options``."""

    _fields_ = [
        ("shear_weight", c_double),
        ("bending_weight", c_double),
        ("gravity", c_double * 3),
        ("density", c_double),
        ("time_step", c_double),
        ("damping", c_double),
        ("max_iterations", c_uint32),
        ("tolerance", c_double),
        ("collision_margin", c_double),
    ]


class DeformReport(Structure):
    """``struct weft_deform_report``."""

    _fields_ = [
        ("iterations", c_uint32),
        ("converged", c_bool),
        ("objective", c_double),
        ("change", c_double),
        ("pushed", c_uint32),
        ("seconds", c_double),
    ]


class SeamReport(Structure):
    """``struct weft_seam_report``."""

    _fields_ = [
        ("length_3d_a", c_double),
        ("length_3d_b", c_double),
        ("uv_length_a", c_double),
        ("uv_length_b", c_double),
        ("difference", c_double),
        ("relative_difference", c_double),
        ("cut_length_a", c_double),
        ("cut_length_b", c_double),
    ]


class GarmentOptions(Structure):
    """``struct weft_garment_options``."""

    _fields_ = [
        ("method", c_int),  # enum weft_method
        ("shear_limit_deg", c_double),
        ("piece_max_iterations", c_uint32),
        ("anderson_history", c_uint32),
        ("seam_weight", c_double),
        ("max_iterations", c_uint32),
        ("seam_tolerance", c_double),
        ("balance", c_bool),
        ("max_balance", c_double),
        ("lbfgs_history", c_uint32),
        ("seam_split", c_bool),
        ("newton_iterations", c_uint32),
        ("piece_error_ratio", c_double),
        ("newton_work", c_uint64),
    ]


class GarmentReport(Structure):
    """``struct weft_garment_report``."""

    _fields_ = [
        ("iterations", c_uint32),
        ("newton_iterations", c_uint32),
        ("converged", c_bool),
        ("max_seam_mismatch", c_double),
        ("objective", c_double),
        ("seconds_separate", c_double),
        ("seconds_joint", c_double),
        ("newton_stop", c_int),  # enum weft_newton_stop
    ]


class PieceReport(Structure):
    """``struct weft_piece_report``."""

    _fields_ = [
        ("error_avg", c_double),
        ("face_max", c_double),
        ("max_shear_deg", c_double),
        ("flipped", c_uint32),
        ("overlaps", c_uint32),
        ("separate_error_avg", c_double),
        ("separate_max_shear_deg", c_double),
        ("separate_flipped", c_uint32),
        ("separate_overlaps", c_uint32),
        ("separate_iterations", c_uint32),
        ("reference_error_avg", c_double),
        ("error_ratio", c_double),
        ("has_grain", c_bool),
        ("grain_angle_deg", c_double),
        ("grain_vertex", c_uint32),
        ("shrinkage_warp_pct", c_double),
        ("shrinkage_weft_pct", c_double),
    ]


class ExportOptions(Structure):
    """``struct weft_export_options``."""

    _fields_ = [
        ("units", c_uint32),
        ("scale", c_double),
        ("astm", c_bool),
        ("dxf_flavor", c_uint32),
        ("svg_flavor", c_uint32),
        ("seam_allowance", c_double),
        ("isoline_spacing", c_double),
        ("isoline_offset_u", c_double),
        ("isoline_offset_v", c_double),
        ("name", c_char_p),
    ]


class BoundarySegmentReport(Structure):
    """``struct weft_boundary_segment_report``."""

    _fields_ = [
        ("length_3d", c_double),
        ("length_uv", c_double),
        ("edge_count", c_size_t),
    ]


#: The C structs by their C name (used by the ABI test).
STRUCTS: Dict[str, type] = {
    "weft_solver_options": SolverOptions,
    "weft_report": Report,
    "weft_error_summary": ErrorSummary,
    "weft_grain_report": GrainReport,
    "weft_face_metrics": FaceMetrics,
    "weft_deformer_options": DeformerOptions,
    "weft_deform_report": DeformReport,
    "weft_seam_report": SeamReport,
    "weft_garment_options": GarmentOptions,
    "weft_garment_report": GarmentReport,
    "weft_piece_report": PieceReport,
    "weft_export_options": ExportOptions,
    "weft_boundary_segment_report": BoundarySegmentReport,
}

#: ``typedef int (*weft_progress_fn)(uint32_t iteration, double objective, void *user_data)``.
PROGRESS_FN = ctypes.CFUNCTYPE(c_int, c_uint32, c_double, c_void_p)

# ----------------------------------------------------------------------------- prototypes

_P = c_void_p  # opaque handles
_PP = POINTER(c_void_p)
_D = POINTER(c_double)
_U32 = POINTER(c_uint32)
_S = c_int  # enum weft_status

PROTOTYPES: Dict[str, Tuple[Any, List[Any]]] = {
    "weft_version": (c_char_p, []),
    "weft_set_threads": (c_int, [c_size_t]),
    "weft_threads": (c_size_t, []),
    "weft_last_error_message": (c_char_p, []),
    "weft_status_name": (c_char_p, [c_int]),
    # mesh
    "weft_mesh_new": (_S, [_D, c_size_t, _U32, c_size_t, _PP]),
    "weft_mesh_new_ex": (_S, [_P, _PP]),  # const weft_mesh_desc *
    "weft_mesh_from_obj": (_S, [c_char_p, _PP]),
    "weft_mesh_from_file": (_S, [c_char_p, _PP]),
    "weft_mesh_free": (None, [_P]),
    "weft_mesh_vertex_count": (c_size_t, [_P]),
    "weft_mesh_triangle_count": (c_size_t, [_P]),
    "weft_mesh_validate": (_S, [_P]),
    "weft_mesh_get_positions": (_S, [_P, _D, c_size_t]),
    "weft_mesh_get_triangles": (_S, [_P, _U32, c_size_t]),
    # constraints
    "weft_constraints_new": (_S, [_PP]),
    "weft_constraints_free": (None, [_P]),
    "weft_constraints_pin_uv": (_S, [_P, c_uint32, c_double, c_double]),
    "weft_constraints_same_u": (_S, [_P, _U32, c_size_t]),
    "weft_constraints_same_v": (_S, [_P, _U32, c_size_t]),
    "weft_constraints_set_grain": (_S, [_P, c_double, c_double, c_double, c_int64]),
    "weft_constraints_set_grain_curve": (_S, [_P, _U32, c_size_t]),
    "weft_constraints_clear_grain": (_S, [_P]),
    # solver
    "weft_solver_options_default": (SolverOptions, []),
    "weft_solver_new": (_S, [_P, _P, POINTER(SolverOptions), _PP]),
    "weft_solver_free": (None, [_P]),
    "weft_solver_set_progress": (_S, [_P, c_void_p, c_void_p]),
    "weft_solver_set_stop_rule": (_S, [_P, c_uint32]),
    "weft_solver_set_injective": (_S, [_P, c_bool]),
    "weft_solver_init_lscm": (_S, [_P]),
    "weft_solver_init_drape": (_S, [_P]),
    "weft_solver_set_uv": (_S, [_P, _D, c_size_t]),
    "weft_solver_step": (_S, [_P, c_uint32, POINTER(Report)]),
    "weft_solver_flatten": (_S, [_P, POINTER(Report)]),
    "weft_solver_vertex_count": (c_size_t, [_P]),
    "weft_solver_triangle_count": (c_size_t, [_P]),
    "weft_solver_iterations": (c_uint32, [_P]),
    "weft_solver_get_uv": (_S, [_P, _D, c_size_t]),
    "weft_solver_error": (_S, [_P, POINTER(ErrorSummary)]),
    "weft_solver_overlaps": (_S, [_P, POINTER(c_uint32)]),
    "weft_solver_grain": (_S, [_P, POINTER(GrainReport)]),
    "weft_solver_face_errors": (_S, [_P, _D, c_size_t]),
    "weft_solver_shear_angles": (_S, [_P, _D, c_size_t]),
    "weft_solver_face_metrics": (_S, [_P, POINTER(FaceMetrics), c_size_t]),
    "weft_solver_objective_history_length": (c_size_t, [_P]),
    "weft_solver_objective_history_count": (c_size_t, [_P]),
    "weft_solver_objective_history": (_S, [_P, _D, c_size_t]),
    # garment
    "weft_garment_new": (_S, [_PP]),
    "weft_garment_free": (None, [_P]),
    "weft_garment_add_piece": (_S, [_P, c_char_p, _P, _D, c_int64, POINTER(c_size_t)]),
    "weft_garment_set_shrinkage": (_S, [_P, c_size_t, c_double, c_double]),
    "weft_garment_add_seam": (
        _S,
        [_P, c_size_t, _U32, c_size_t, c_size_t, _U32, c_size_t, c_int, POINTER(c_size_t)],
    ),
    "weft_garment_solve": (_S, [_P]),
    "weft_garment_options_default": (GarmentOptions, []),
    "weft_garment_solve_with": (_S, [_P, POINTER(GarmentOptions), POINTER(GarmentReport)]),
    "weft_garment_piece_report": (_S, [_P, c_size_t, POINTER(PieceReport)]),
    "weft_garment_get_uv": (_S, [_P, c_size_t, _D, c_size_t]),
    "weft_garment_piece_count": (c_size_t, [_P]),
    "weft_garment_seam_count": (c_size_t, [_P]),
    "weft_garment_piece_vertex_count": (c_size_t, [_P, c_size_t]),
    "weft_garment_seam_report": (_S, [_P, c_size_t, POINTER(SeamReport)]),
    # isolines / net
    "weft_isolines_from_uv": (_S, [_P, _D, c_size_t, c_uint32, c_double, c_double, _PP]),
    "weft_isolines_from_solver": (_S, [_P, c_uint32, c_double, c_double, _PP]),
    "weft_polylines_free": (None, [_P]),
    "weft_polylines_count": (c_size_t, [_P]),
    "weft_polylines_length": (c_size_t, [_P, c_size_t]),
    "weft_polylines_point_count": (c_size_t, [_P, c_size_t]),
    "weft_polylines_is_closed": (c_bool, [_P, c_size_t]),
    "weft_polylines_axis": (c_uint32, [_P, c_size_t]),
    "weft_polylines_level": (c_double, [_P, c_size_t]),
    "weft_polylines_points_uv": (_S, [_P, c_size_t, _D, c_size_t]),
    "weft_polylines_points_3d": (_S, [_P, c_size_t, _D, c_size_t]),
    "weft_net_from_uv": (_S, [_P, _D, c_size_t, c_double, c_double, c_double, _PP]),
    "weft_net_from_solver": (_S, [_P, c_double, c_double, c_double, _PP]),
    "weft_net_free": (None, [_P]),
    "weft_net_node_count": (c_size_t, [_P]),
    "weft_net_edge_count": (c_size_t, [_P]),
    "weft_net_nodes_3d": (_S, [_P, _D, c_size_t]),
    "weft_net_nodes_uv": (_S, [_P, _D, c_size_t]),
    "weft_net_node_labels": (_S, [_P, POINTER(c_int64), c_size_t]),
    "weft_net_edges": (_S, [_P, _U32, c_size_t]),
    # cutting
    "weft_mesh_cut_to_disk": (_S, [_P, _PP]),
    "weft_mesh_cut_along": (_S, [_P, _U32, POINTER(c_size_t), c_size_t, c_bool, _PP]),
    "weft_cut_free": (None, [_P]),
    "weft_cut_get_mesh": (_S, [_P, _PP]),
    "weft_cut_vertex_count": (c_size_t, [_P]),
    "weft_cut_original_vertex_count": (c_size_t, [_P]),
    "weft_cut_get_vertex_map": (_S, [_P, _U32, c_size_t]),
    "weft_cut_seam_pair_count": (c_size_t, [_P]),
    "weft_cut_get_seam_pairs": (_S, [_P, _U32, c_size_t]),
    "weft_cut_seam_count": (c_size_t, [_P]),
    "weft_cut_get_seams": (_S, [_P, POINTER(c_size_t), POINTER(c_bool), c_size_t]),
    "weft_cut_seam_report": (_S, [_P, _D, c_size_t, _D, c_size_t]),
    "weft_cut_write_obj": (_S, [_P, _D, c_size_t, c_char_p]),
    # pattern export
    "weft_export_options_default": (ExportOptions, []),
    "weft_export_svg": (_S, [_P, POINTER(ExportOptions), c_char_p]),
    "weft_export_svg_uv": (_S, [_P, _D, c_size_t, POINTER(ExportOptions), c_char_p]),
    "weft_export_svg_to_buffer": (_S, [_P, POINTER(ExportOptions), c_char_p, c_size_t]),
    "weft_export_svg_count": (_S, [_P, POINTER(ExportOptions), POINTER(c_size_t)]),
    "weft_export_svg_uv_to_buffer": (_S, [_P, _D, c_size_t, POINTER(ExportOptions), c_char_p, c_size_t]),
    "weft_export_svg_uv_count": (_S, [_P, _D, c_size_t, POINTER(ExportOptions), POINTER(c_size_t)]),
    "weft_export_dxf": (_S, [_P, POINTER(ExportOptions), c_char_p]),
    "weft_export_dxf_uv": (_S, [_P, _D, c_size_t, POINTER(ExportOptions), c_char_p]),
    "weft_export_dxf_to_buffer": (_S, [_P, POINTER(ExportOptions), c_char_p, c_size_t]),
    "weft_export_dxf_count": (_S, [_P, POINTER(ExportOptions), POINTER(c_size_t)]),
    "weft_export_dxf_uv_to_buffer": (_S, [_P, _D, c_size_t, POINTER(ExportOptions), c_char_p, c_size_t]),
    "weft_export_dxf_uv_count": (_S, [_P, _D, c_size_t, POINTER(ExportOptions), POINTER(c_size_t)]),
    "weft_export_obj": (_S, [_P, c_char_p]),
    "weft_export_obj_uv": (_S, [_P, _D, c_size_t, c_char_p]),
    "weft_export_obj_to_buffer": (_S, [_P, c_char_p, c_size_t]),
    "weft_export_obj_count": (_S, [_P, POINTER(c_size_t)]),
    "weft_export_obj_uv_to_buffer": (_S, [_P, _D, c_size_t, c_char_p, c_size_t]),
    "weft_export_obj_uv_count": (_S, [_P, _D, c_size_t, POINTER(c_size_t)]),
    "weft_outline": (_S, [_P, _U32, _D, c_size_t]),
    "weft_outline_count": (_S, [_P, POINTER(c_size_t)]),
    "weft_outline_uv": (_S, [_P, _D, c_size_t, _U32, _D, c_size_t]),
    "weft_outline_uv_count": (_S, [_P, _D, c_size_t, POINTER(c_size_t)]),
    "weft_seam_allowance": (_S, [_P, c_double, c_double, _D, c_size_t]),
    "weft_seam_allowance_count": (_S, [_P, c_double, c_double, POINTER(c_size_t)]),
    "weft_seam_allowance_uv": (_S, [_P, _D, c_size_t, c_double, c_double, _D, c_size_t]),
    "weft_seam_allowance_uv_count": (_S, [_P, _D, c_size_t, c_double, c_double, POINTER(c_size_t)]),
    "weft_boundary_segment": (_S, [_P, c_uint32, c_uint32, POINTER(BoundarySegmentReport)]),
    "weft_boundary_segment_uv": (
        _S,
        [_P, _D, c_size_t, c_uint32, c_uint32, POINTER(BoundarySegmentReport)],
    ),
    # deformation
    "weft_deformer_options_default": (DeformerOptions, []),
    "weft_deformer_new": (_S, [_P, _D, c_size_t, POINTER(DeformerOptions), _PP]),
    "weft_deformer_new_corner_uv": (_S, [_P, _D, c_size_t, POINTER(DeformerOptions), _PP]),
    "weft_deformer_free": (None, [_P]),
    "weft_deformer_set_options": (_S, [_P, POINTER(DeformerOptions)]),
    "weft_deformer_set_handles": (_S, [_P, _U32, _D, c_size_t]),
    "weft_deformer_move_handles": (_S, [_P, _U32, _D, c_size_t]),
    "weft_deformer_add_plane": (_S, [_P, _D, _D]),
    "weft_deformer_add_sphere": (_S, [_P, _D, c_double]),
    "weft_deformer_add_mesh_collider": (_S, [_P, _P]),
    "weft_deformer_clear_colliders": (_S, [_P]),
    "weft_deformer_step": (_S, [_P, c_uint32, POINTER(DeformReport)]),
    "weft_deformer_deform": (_S, [_P, POINTER(DeformReport)]),
    "weft_deformer_vertex_count": (c_size_t, [_P]),
    "weft_deformer_triangle_count": (c_size_t, [_P]),
    "weft_deformer_get_positions": (_S, [_P, _D, c_size_t]),
    "weft_deformer_set_positions": (_S, [_P, _D, c_size_t]),
    "weft_deformer_face_stretch": (_S, [_P, _D, c_size_t]),
    "weft_deformer_shear_angles": (_S, [_P, _D, c_size_t]),
}

# ----------------------------------------------------------------------------- loading

_LIB_NAMES = {
    "linux": "libweft.so",
    "darwin": "libweft.dylib",
    "win32": "weft.dll",
}


def _lib_file_name() -> str:
    for prefix, name in _LIB_NAMES.items():
        if sys.platform.startswith(prefix):
            return name
    return "libweft.so"


def candidate_paths() -> List[str]:
    """The places the library is looked for, in order (the last ones are system names)."""
    name = _lib_file_name()
    here = Path(__file__).resolve().parent
    out: List[str] = []
    env = os.environ.get("WEFT_LIBRARY")
    if env:
        out.append(env)
    out += [str(here / name), str(here / "lib" / name)]
    found = ctypes.util.find_library("weft")
    if found:
        out.append(found)
    out.append(name)
    return out


_lock = threading.Lock()
_lib: Optional[ctypes.CDLL] = None
_lib_path: Optional[str] = None


def _configure(lib: ctypes.CDLL) -> None:
    for fname, (restype, argtypes) in PROTOTYPES.items():
        fn = getattr(lib, fname, None)
        if fn is None:  # declared in a newer header than this library
            continue
        fn.restype = restype
        fn.argtypes = argtypes


def load() -> ctypes.CDLL:
    """The loaded library (loaded on first use); raises :class:`LibraryNotFoundError`."""
    global _lib, _lib_path
    if _lib is not None:
        return _lib
    with _lock:
        if _lib is not None:
            return _lib
        errors: List[str] = []
        for path in candidate_paths():
            is_file_path = os.sep in path
            if is_file_path and not os.path.exists(path):
                continue
            try:
                lib = ctypes.CDLL(path)
            except OSError as exc:
                errors.append(f"{path}: {exc}")
                continue
            if not hasattr(lib, "weft_solver_new"):
                errors.append(f"{path}: not libweft (no weft_solver_new)")
                continue
            _configure(lib)
            _lib, _lib_path = lib, path
            return lib
        raise LibraryNotFoundError(
            "libweft not found: put it beside the weft package, set WEFT_LIBRARY to its path "
            "or install it on the library path (tried: "
            + "; ".join(candidate_paths())
            + (("; errors: " + "; ".join(errors)) if errors else "")
            + ")"
        )


def library_path() -> str:
    """The path of the loaded library."""
    load()
    assert _lib_path is not None
    return _lib_path


def has(name: str) -> bool:
    """Whether the loaded library exports the C function ``name``."""
    return getattr(load(), name, None) is not None


def fn(name: str) -> Callable[..., Any]:
    """The C function ``name``; :class:`WeftError` if this library lacks it."""
    f = getattr(load(), name, None)
    if f is None:
        raise WeftError(
            Status.INVALID_ARGUMENT,
            f"{name} is not available in the loaded libweft ({_lib_path}); it is older than "
            "the bindings",
        )
    return f


def last_error_message() -> str:
    """``weft_last_error_message()`` decoded."""
    raw = fn("weft_last_error_message")()
    return raw.decode("utf-8", "replace") if raw else ""


def check(status: int, what: str = "") -> None:
    """Raise :class:`WeftError` for a non-zero status, with the library's message."""
    if status != 0:
        msg = last_error_message()
        if what:
            msg = f"{what}: {msg}" if msg else what
        raise WeftError(status, msg)


def call(name: str, *args: Any) -> None:
    """Call a status-returning function and raise :class:`WeftError` on failure."""
    check(fn(name)(*args))


def version() -> str:
    """``weft_version()``: the library version ``"MAJOR.MINOR.PATCH"``."""
    return fn("weft_version")().decode()


def set_threads(threads: int) -> None:
    """``weft_set_threads()``: the number of threads weft computes with in this process
    (0 = automatic, 1 = the calling thread only, no pool; at most 4096). Results are the
    same bits for every count."""
    if threads < 0:
        raise ValueError(f"threads must be >= 0, got {threads}")
    call("weft_set_threads", int(threads))


def threads() -> int:
    """``weft_threads()``: the number of threads the next call computes with."""
    return int(fn("weft_threads")())


def status_name(status: int) -> str:
    """``weft_status_name()``, e.g. ``"WEFT_ERR_INVALID_MESH"``."""
    return fn("weft_status_name")(int(status)).decode()


def ptr(array: Any, ctype: Any) -> Any:
    """A ctypes pointer to a C-contiguous numpy array's data (NULL for None)."""
    if array is None:
        return None
    return array.ctypes.data_as(POINTER(ctype))


def new_handle() -> c_void_p:
    """A fresh ``void *`` out-parameter."""
    return c_void_p()
