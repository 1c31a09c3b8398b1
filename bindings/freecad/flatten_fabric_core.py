"""Core of FlattenFabric.FCMacro, importable and testable without the FreeCAD GUI.

FreeCAD modules are passed in (``App`` = FreeCAD, ``Part``, ``MeshPart``), so tests can
run it with real FreeCAD (``freecadcmd``) or a small stand-in. Needs only numpy, ctypes and
the ``weft`` package (``bindings/python``, found beside this file when not installed).
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field
from typing import Any, List, Optional, Tuple

_HERE = os.path.dirname(os.path.abspath(__file__))
_BINDINGS = os.path.join(os.path.dirname(_HERE), "python")
if os.path.isdir(os.path.join(_BINDINGS, "weft")) and _BINDINGS not in sys.path:
    sys.path.insert(0, _BINDINGS)

import numpy as np  # noqa: E402

import weft  # noqa: E402


@dataclass
class FlatPiece:
    """A flattened piece in uv: outline loops, grain line, isolines, error summary."""

    uv: np.ndarray
    triangles: np.ndarray
    pattern: "weft.Pattern"
    error: "weft.ErrorSummary"
    report: "weft.Report"
    objects: List[Any] = field(default_factory=list)


def mesh_arrays(mesh: Any) -> Tuple[np.ndarray, np.ndarray]:
    """Positions (n x 3) and triangles (m x 3) of a FreeCAD ``Mesh.Mesh`` (its ``Topology``)."""
    points, facets = mesh.Topology
    pos = np.array([[p.x, p.y, p.z] for p in points], dtype=np.float64)
    tri = np.array([list(f) for f in facets], dtype=np.int64).reshape(-1, 3)
    return pos, tri


def mesh_of(obj: Any, MeshPart: Any = None, deflection: float = 1.0) -> Any:
    """The FreeCAD mesh of a selected object: a Mesh feature's ``Mesh``, or a face/shape
    meshed with ``MeshPart.meshFromShape`` at ``deflection``."""
    if hasattr(obj, "Mesh"):
        return obj.Mesh
    shape = getattr(obj, "Shape", obj)
    if MeshPart is None:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, "a shape needs MeshPart to be meshed")
    return MeshPart.meshFromShape(Shape=shape, LinearDeflection=deflection, AngularDeflection=0.3, Relative=False)


def flatten_arrays(positions: Any, triangles: Any, isoline_spacing: Optional[float] = None,
                   name: str = "PIECE", constraints: Optional["weft.Constraints"] = None,
                   **options: Any) -> FlatPiece:
    """Flatten a mesh given as arrays; ``isoline_spacing`` None picks ~10 lines across."""
    pos = np.asarray(positions, dtype=np.float64)
    tri = np.asarray(triangles)
    used = np.unique(tri)
    if used.size < pos.shape[0]:  # drop vertices no facet uses (FreeCAD keeps none, but be safe)
        remap = -np.ones(pos.shape[0], dtype=np.int64)
        remap[used] = np.arange(used.size)
        pos, tri = pos[used], remap[tri]
    mesh = weft.Mesh(pos, tri)
    solver = weft.Solver(mesh, constraints, **options)
    report = solver.flatten()
    uv = solver.uv()
    if isoline_spacing is None:
        isoline_spacing = float(np.max(np.ptp(uv, axis=0))) / 10.0 or 1.0
    lines = solver.isolines(isoline_spacing)
    pattern = weft.Pattern.from_flattening(tri, uv, lines, name=name, positions=pos)
    return FlatPiece(uv, np.asarray(tri), pattern, solver.error(), report)


def polygon_wire(pts: Any, closed: bool, App: Any, Part: Any,
                 offset: Tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Any:
    """A ``Part.makePolygon`` wire through uv points at z = 0, moved by ``offset``; None for
    fewer than two distinct points."""
    ox, oy, oz = offset
    pts = np.asarray(pts, dtype=np.float64)
    if len(pts) > 1:  # Part.makePolygon refuses (nearly) repeated points: drop them
        kept = [pts[0]]
        for q in pts[1:]:
            if np.linalg.norm(q - kept[-1]) > 1e-6:
                kept.append(q)
        if closed and len(kept) > 1 and np.linalg.norm(kept[-1] - kept[0]) <= 1e-6:
            kept.pop()
        pts = np.array(kept)
    if len(pts) < 2:
        return None
    vs = [App.Vector(float(x) + ox, float(y) + oy, oz) for x, y in pts.tolist()]
    if closed:
        vs.append(vs[0])
    return Part.makePolygon(vs)


def add_wires(piece: FlatPiece, doc: Any, App: Any, Part: Any, name: str = "Pattern",
              offset: Tuple[float, float, float] = (0.0, 0.0, 0.0)) -> List[Any]:
    """Add the outline, grain line and isolines as ``Part::Feature`` wires in the XY plane."""

    def wire(pts: np.ndarray, closed: bool) -> Any:
        return polygon_wire(pts, closed, App, Part, offset)

    groups = [("Outline", [wire(o, True) for o in piece.pattern.outlines]),
              ("GrainLine", [wire(piece.pattern.grain, False)]),
              ("IsolinesU", [wire(p, False) for p in piece.pattern.isolines_u if len(p) >= 2]),
              ("IsolinesV", [wire(p, False) for p in piece.pattern.isolines_v if len(p) >= 2])]
    objs = []
    for suffix, wires in groups:
        wires = [w for w in wires if w is not None]
        if not wires:
            continue
        obj = doc.addObject("Part::Feature", f"{name}_{suffix}")
        obj.Shape = Part.Compound(wires) if len(wires) > 1 else wires[0]
        objs.append(obj)
    doc.recompute()
    piece.objects = objs
    return objs


def run(objects: List[Any], doc: Any, App: Any, Part: Any, MeshPart: Any = None,
        dxf_dir: Optional[str] = None, deflection: float = 1.0, **options: Any) -> List[Tuple[FlatPiece, str]]:
    """Flatten every selected object, add its wires to ``doc`` and write ``<Label>_pattern.dxf``
    into ``dxf_dir`` (default: the document's folder, else the current one). Returns
    ``(piece, dxf_path)`` per object; raises :class:`weft.WeftError` on failure."""
    if not objects:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, "select a mesh or a face first")
    if dxf_dir is None:
        fn = getattr(doc, "FileName", "") or ""
        dxf_dir = os.path.dirname(fn) if fn else os.getcwd()
    results = []
    for i, obj in enumerate(objects):
        label = str(getattr(obj, "Label", f"Piece{i}"))
        pos, tri = mesh_arrays(mesh_of(obj, MeshPart, deflection))
        piece = flatten_arrays(pos, tri, name=label, **options)
        add_wires(piece, doc, App, Part, name=f"{label}_flat")
        path = os.path.join(dxf_dir, f"{label}_pattern.dxf")
        piece.pattern.write_dxf(path)
        results.append((piece, path))
    return results


def summary(results: List[Tuple[FlatPiece, str]]) -> str:
    """One line per piece for FreeCAD's report view."""
    return "".join(
        f"FlattenFabric: {p.pattern.name}: {p.report.iterations} iterations, error_avg "
        f"{p.error.error_avg:.3e}, max shear {p.error.max_shear_deg:.1f} deg, flipped {p.error.flipped}; DXF {path}\n"
        for p, path in results
    )
