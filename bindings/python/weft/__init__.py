"""weft: Chebyshev-net (woven fabric) flattening of triangle meshes, over libweft's C ABI.

Pure Python (ctypes + numpy). Typical use::

    import weft
    mesh = weft.Mesh.from_file("piece.obj")          # or weft.Mesh(positions, triangles)
    solver = weft.Solver(mesh, max_iterations=500)
    report = solver.flatten()
    uv = solver.uv()                                  # n x 2, true scale
    print(solver.error().error_avg)

Every failure raises :class:`WeftError` with ``.status`` (a :class:`Status`) and the
library's message. The package never prints.
"""

from __future__ import annotations

from ._errors import LibraryNotFoundError, Status, WeftError
from ._lib import has, library_path, set_threads, status_name, threads, version
from .constraints import Constraints
from .cut import Cut, Seam, cut_along, cut_to_disk
from .deform import Deformer, DeformReport, deformer_options
from .garment import Garment, GarmentReport, PieceReport, SeamReport, garment_options
from .export import (
    Pattern, boundary_loops, boundary_segment, grain_line, outline, polygon_area, read_obj_uv, seam_allowance,
    write_obj,
)
from .isolines import AXIS_BOTH, AXIS_U, AXIS_V, Net, Polyline, isolines, net
from .mesh import Mesh
from .solver import ErrorSummary, FaceMetrics, GrainReport, Report, Solver, flatten, solver_options

__version__ = "0.1.0"

__all__ = [
    "AXIS_BOTH", "AXIS_U", "AXIS_V", "Constraints", "Cut", "DeformReport", "Deformer",
    "ErrorSummary", "FaceMetrics", "Garment", "GarmentReport", "GrainReport", "LibraryNotFoundError", "Mesh", "Net", "Pattern",
    "PieceReport", "Polyline", "Report", "Seam", "SeamReport", "Solver", "Status", "WeftError", "boundary_loops", "boundary_segment",
    "cut_along", "cut_to_disk", "deformer_options", "flatten", "garment_options", "grain_line", "has",
    "isolines", "library_path", "net", "outline", "polygon_area", "read_obj_uv", "seam_allowance", "set_threads",
    "solver_options", "status_name", "threads", "version", "write_obj",
]
