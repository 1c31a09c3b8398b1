"""WeftFabric: flatten faces of FreeCAD shapes (or meshes) as woven fabric with weft.

Headless use (``freecadcmd``, or FreeCAD's Python console)::

    import weft_fabric
    result = weft_fabric.flatten(doc, doc.getObject("Body"), "Face3", deflection=0.2,
                                 seam_allowance=10, isolines=20, grain=(1, 0, 0))
    result.objects, result.dxf_path, result.area

The GUI command (InitGui.py, the "WeftFabric" workbench, or FlattenFabric.FCMacro) opens a
task panel with the settings and calls :func:`flatten` for the selection. Settings left
``None`` come from FreeCAD's parameters (``User parameter:BaseApp/Preferences/Mod/WeftFabric``),
which the task panel saves. Needs only FreeCAD, numpy and the bundled ``weft`` package.
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

_HERE = os.path.dirname(os.path.abspath(__file__))
if _HERE not in sys.path:  # the bundled weft package and flatten_fabric_core sit here
    sys.path.insert(0, _HERE)

import numpy as np  # noqa: E402

import FreeCAD as App  # noqa: E402
import Part  # noqa: E402

import weft  # noqa: E402
import flatten_fabric_core as core  # noqa: E402

try:
    import MeshPart
except ImportError:  # FreeCAD built without it: only Mesh features can be flattened
    MeshPart = None

PARAM_PATH = "User parameter:BaseApp/Preferences/Mod/WeftFabric"
ICON = os.path.join(_HERE, "Resources", "icons", "WeftFabric.svg")

#: Line colours (r, g, b in 0..1) of the result in the 3D view.
COLOURS: Dict[str, Tuple[float, float, float]] = {
    "Outline": (0.0, 0.0, 0.0),
    "CutLine": (0.0, 0.31, 0.78),
    "GrainLine": (0.8, 0.0, 0.0),
    "IsolinesU": (0.53, 0.53, 0.53),
    "IsolinesV": (0.67, 0.53, 0.27),
}


@dataclass
class Settings:
    """The task panel's settings. ``deflection`` 0: automatic (0.1 % of the selection's
    size); ``isolines`` 0: about 10 lines across; ``seam_allowance`` 0: none; ``grain`` ""
    or a direction "x, y, z" in model coordinates; ``dxf_path`` "": beside the document
    (or in the home folder for an unsaved document), else a folder or a .dxf file."""

    deflection: float = 0.0
    seam_allowance: float = 0.0
    isolines: float = 0.0
    grain: str = ""
    dxf_path: str = ""


def load_settings() -> Settings:
    """The settings stored in FreeCAD's parameters (the defaults when none are)."""
    p = App.ParamGet(PARAM_PATH)
    d = Settings()
    return Settings(
        deflection=p.GetFloat("Deflection", d.deflection),
        seam_allowance=p.GetFloat("SeamAllowance", d.seam_allowance),
        isolines=p.GetFloat("Isolines", d.isolines),
        grain=p.GetString("Grain", d.grain),
        dxf_path=p.GetString("DxfPath", d.dxf_path),
    )


def save_settings(s: Settings) -> None:
    """Store ``s`` in FreeCAD's parameters (kept in user.cfg between sessions)."""
    p = App.ParamGet(PARAM_PATH)
    p.SetFloat("Deflection", float(s.deflection))
    p.SetFloat("SeamAllowance", float(s.seam_allowance))
    p.SetFloat("Isolines", float(s.isolines))
    p.SetString("Grain", str(s.grain))
    p.SetString("DxfPath", str(s.dxf_path))


def parse_grain(grain: Any) -> Optional[Tuple[float, float, float]]:
    """A grain direction from None / "" (weft's default), "x, y, z", a 3-sequence or an
    ``App.Vector``; :class:`weft.WeftError` (INVALID_ARGUMENT) otherwise."""
    if grain is None or (isinstance(grain, str) and not grain.strip()):
        return None
    if hasattr(grain, "x") and hasattr(grain, "z"):
        vals: Sequence[Any] = (grain.x, grain.y, grain.z)
    elif isinstance(grain, str):
        vals = grain.replace(";", ",").replace(" ", ",").split(",")
        vals = [v for v in vals if v]
    else:
        vals = list(grain)
    try:
        x, y, z = (float(v) for v in vals)
    except (TypeError, ValueError):
        raise weft.WeftError(
            weft.Status.INVALID_ARGUMENT,
            f"grain {grain!r}: give a direction as three numbers, e.g. 1, 0, 0 (or leave it empty)",
        ) from None
    if not all(math.isfinite(v) for v in (x, y, z)) or x == y == z == 0.0:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, f"grain {grain!r}: not a direction")
    return (x, y, z)


@dataclass
class FlattenResult:
    """What :func:`flatten` made: the document objects (the group first), the DXF written,
    the piece's outline area and perimeter (model units), the flattening's error summary,
    the triangle count, whether the selection was cut open, and the settings used."""

    group: Any
    objects: List[Any]
    dxf_path: str
    area: float
    perimeter: float
    error: Any
    triangles: int
    cut: bool
    deflection: float
    seam_allowance: float
    isolines: float
    grain: Optional[Tuple[float, float, float]]
    piece: Any = field(repr=False, default=None)


# ----------------------------------------------------------------------------- meshing


def _sub_names(subelement: Union[None, str, Sequence[str]]) -> List[str]:
    if subelement is None or subelement == "":
        return []
    if isinstance(subelement, str):
        return [subelement]
    return [str(s) for s in subelement if s]


def _faces(obj: Any, names: List[str]) -> List[Any]:
    shape = obj.Shape
    if not names:
        return list(shape.Faces)
    faces = []
    for name in names:
        if not name.startswith("Face"):
            raise weft.WeftError(
                weft.Status.INVALID_ARGUMENT,
                f"{obj.Label}.{name} is not a face: select faces (click on a surface, Ctrl+click for more)",
            )
        try:
            faces.append(shape.getElement(name))
        except Exception:  # FreeCAD raises its own error types for a bad name
            raise weft.WeftError(
                weft.Status.INVALID_ARGUMENT, f"{obj.Label} has no {name} (it has {len(shape.Faces)} faces)"
            ) from None
    return faces


def _max_curvature(faces: List[Any]) -> float:
    """The largest principal curvature sampled on the faces (11 x 11 parameter grid) and on
    their edges (11 points each); 0 for flat faces with straight edges."""
    k = 0.0
    t = np.linspace(0.0, 1.0, 11)
    for f in faces:
        u0, u1, v0, v1 = f.ParameterRange
        for a in t:
            for b in t:
                try:
                    k = max(k, *(abs(c) for c in f.curvatureAt(u0 + a * (u1 - u0), v0 + b * (v1 - v0))))
                except Exception:  # singular points (a cone apex, a sphere pole)
                    continue
        for e in f.Edges:
            p0, p1 = e.ParameterRange
            for a in t:
                try:
                    k = max(k, abs(e.curvatureAt(p0 + a * (p1 - p0))))
                except Exception:  # straight or degenerate edges
                    continue
    return k


def auto_deflection(shape: Any) -> float:
    """The default mesh deflection: 0.1 % of the bounding-box diagonal."""
    return max(shape.BoundBox.DiagonalLength * 1e-3, 1e-6)


def mesh_faces(faces: List[Any], deflection: float) -> Tuple[np.ndarray, np.ndarray]:
    """Positions and triangles of the faces meshed together (shared edges share vertices).

    Fabric needs triangles inside a face too, not only along curved edges: the faces are
    meshed with edge length L = sqrt(8 d / k) (the chord of a circle of curvature k that
    deviates by d), at most 1/40 of the bounding-box diagonal, by MeshPart's Mefisto mesher;
    FreeCAD's standard mesher (deflection only) is the fallback."""
    if MeshPart is None:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, "FreeCAD's MeshPart module is missing: cannot mesh faces")
    shape = faces[0] if len(faces) == 1 else Part.makeShell(faces)
    diag = shape.BoundBox.DiagonalLength
    k = _max_curvature(faces)
    length = diag / 40.0
    if k > 0.0:
        length = min(length, math.sqrt(8.0 * deflection / k))
    try:
        mesh = MeshPart.meshFromShape(Shape=shape, MaxLength=length)
    except Exception:  # a build without Mefisto
        mesh = None
    if mesh is None or mesh.CountFacets == 0:
        mesh = MeshPart.meshFromShape(
            Shape=shape, LinearDeflection=deflection, AngularDeflection=0.2, Relative=False
        )
    return core.mesh_arrays(mesh)


def _is_disk(tri: np.ndarray, n: int) -> bool:
    edges = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    e = np.unique(edges, axis=0).shape[0]
    return len(weft.boundary_loops(tri)) == 1 and n - e + tri.shape[0] == 1


# ----------------------------------------------------------------------------- results


def _source_key(obj: Any, names: List[str]) -> str:
    return obj.Name + ":" + (",".join(sorted(names)) if names else "*")


def _remove_previous(doc: Any, key: str) -> None:
    groups = [o for o in doc.Objects
              if o.TypeId == "App::DocumentObjectGroup" and getattr(o, "WeftSource", None) == key]
    for g in groups:
        names = [c.Name for c in g.Group] + [g.Name]
        for name in names:
            if doc.getObject(name) is not None:
                doc.removeObject(name)
    doc.recompute()


def _results_of(doc: Any, obj: Any) -> List[Any]:
    return [o for o in doc.Objects
            if o.TypeId == "App::DocumentObjectGroup" and str(getattr(o, "WeftSource", "")).startswith(obj.Name + ":")]


def _placement(doc: Any, obj: Any, lo: np.ndarray, hi: np.ndarray) -> Tuple[float, float, float]:
    """Beside the model: right of it (and of earlier patterns of it), bottoms aligned."""
    bb = obj.Shape.BoundBox if hasattr(obj, "Shape") and not obj.Shape.isNull() else obj.Mesh.BoundBox
    x = bb.XMax
    for g in _results_of(doc, obj):
        for child in g.Group:
            if hasattr(child, "Shape") and not child.Shape.isNull():
                x = max(x, child.Shape.BoundBox.XMax)
    gap = 0.1 * max(bb.XLength, bb.YLength, float(np.max(hi - lo))) + 1.0
    return (x + gap - float(lo[0]), bb.YMin - float(lo[1]), bb.ZMin)


def _label(obj: Any, names: List[str]) -> str:
    return str(obj.Label) + ("_" + "_".join(names) if names else "")


def default_dxf_path(doc: Any, label: str, setting: str = "") -> str:
    """Where the DXF goes: ``setting`` if it names a .dxf file, inside it if it is a folder,
    else beside the saved document, else in the home folder."""
    name = f"{label}_pattern.dxf"
    if setting:
        setting = os.path.expanduser(setting)
        if setting.lower().endswith(".dxf"):
            return setting
        return os.path.join(setting, name)
    fn = getattr(doc, "FileName", "") or ""
    return os.path.join(os.path.dirname(fn) if fn else os.path.expanduser("~"), name)


def _colour(obj: Any, kind: str) -> None:
    vo = getattr(obj, "ViewObject", None)
    if vo is None:  # freecadcmd: no view
        return
    vo.LineColor = COLOURS[kind]
    vo.LineWidth = 2.0 if kind in ("Outline", "CutLine", "GrainLine") else 1.0


def flatten(doc: Any, obj: Any, subelement: Union[None, str, Sequence[str]] = None, *,
            deflection: Optional[float] = None, seam_allowance: Optional[float] = None,
            isolines: Optional[float] = None, grain: Any = None,
            dxf_path: Optional[str] = None) -> FlattenResult:
    """Flatten face(s) ``subelement`` ("Face3", or a list of adjacent faces; None: the whole
    shape, or a Mesh feature's mesh) of ``obj`` as one fabric piece.

    Adds a group ``<Label>_<faces>_pattern`` beside the model with the outline (sew line),
    the cut line (with a seam allowance), the grain line and the isolines, replacing the
    group an earlier run made for the same faces; writes the DXF. A closed selection (a
    whole solid) is cut open along seams (weft's auto-cut). Settings left None come from
    :func:`load_settings`. Raises :class:`weft.WeftError` with advice on failure."""
    s = load_settings()
    names = _sub_names(subelement)
    label = _label(obj, names)
    is_mesh = hasattr(obj, "Mesh") and not names
    if is_mesh:
        pos, tri = core.mesh_arrays(obj.Mesh)
        size_shape = obj.Mesh
    else:
        if not hasattr(obj, "Shape") or obj.Shape.isNull():
            raise weft.WeftError(weft.Status.INVALID_ARGUMENT, f"{obj.Label} has no shape or mesh to flatten")
        faces = _faces(obj, names)
        if not faces:
            raise weft.WeftError(weft.Status.INVALID_ARGUMENT, f"{obj.Label} has no faces")
        size_shape = faces[0] if len(faces) == 1 else Part.makeCompound(faces)
    d = float(s.deflection if deflection is None else deflection)
    if not math.isfinite(d) or d < 0:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, f"deflection {d}: give a positive length (0: automatic)")
    if d == 0.0:
        d = auto_deflection(size_shape)
    sa = float(s.seam_allowance if seam_allowance is None else seam_allowance)
    if not math.isfinite(sa) or sa < 0:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, f"seam allowance {sa}: give 0 (none) or a positive length")
    iso = float(s.isolines if isolines is None else isolines)
    if not math.isfinite(iso) or iso < 0:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, f"isoline spacing {iso}: give 0 (automatic) or a positive length")
    g = parse_grain(s.grain if grain is None else grain)
    if not is_mesh:
        pos, tri = mesh_faces(faces, d)

    cut = False
    if not _is_disk(tri, pos.shape[0]):
        loops = len(weft.boundary_loops(tri))
        try:
            c = weft.cut_to_disk(weft.Mesh(pos, tri))
            m = c.mesh
            pos, tri = m.positions, m.triangles
        except weft.WeftError as exc:
            what = "closed (it has no edge)" if loops == 0 else f"not one open piece ({loops} boundary loops)"
            raise weft.WeftError(
                exc.status,
                f"the selection of {obj.Label} is {what} and could not be cut open ({exc}): select "
                "the faces of one panel (click a face, Ctrl+click its neighbours), not every face "
                "of the solid, or split the surface with Part > Split first",
            ) from None
        cut = True

    constraints = weft.Constraints(grain=g) if g is not None else None
    piece = core.flatten_arrays(pos, tri, isoline_spacing=iso or None, name=label, constraints=constraints)
    pattern = piece.pattern
    outline = pattern.outlines[0]
    lo, hi = outline.min(axis=0), outline.max(axis=0)

    cut_wire = None
    if sa > 0.0:
        ow = core.polygon_wire(outline, True, App, Part)
        try:
            cut_wire = ow.makeOffset2D(sa, 0, False, False, False)  # join 0: round corners
        except Exception as exc:  # OCC refuses offsets of self-touching outlines
            raise weft.WeftError(weft.Status.INVALID_ARGUMENT, f"seam allowance {sa}: {exc}") from None
        pts = np.array([[p.x, p.y] for p in cut_wire.discretize(Deflection=min(d, 0.05 * sa))])
        if len(pts) > 1 and np.allclose(pts[0], pts[-1]):
            pts = pts[:-1]
        pattern.cut_lines = [pts]
        pattern.seam_allowance = sa  # the DXF draws weft's own offset as its cut line
        lo, hi = np.minimum(lo, pts.min(axis=0)), np.maximum(hi, pts.max(axis=0))

    key = _source_key(obj, names)
    _remove_previous(doc, key)
    offset = _placement(doc, obj, lo, hi)
    group = doc.addObject("App::DocumentObjectGroup", f"{label}_pattern")
    group.Label = f"{label}_pattern"
    objects = [group]

    def add(kind: str, shapes: List[Any]) -> None:
        shapes = [w for w in shapes if w is not None]
        if not shapes:
            return
        o = doc.addObject("Part::Feature", f"{label}_{kind}")
        o.Label = f"{label}_{kind}"
        o.Shape = Part.makeCompound(shapes) if len(shapes) > 1 else shapes[0]
        group.addObject(o)
        _colour(o, kind)
        objects.append(o)

    add("Outline", [core.polygon_wire(o, True, App, Part, offset) for o in pattern.outlines])
    if cut_wire is not None:
        moved = cut_wire.copy()
        moved.translate(App.Vector(*offset))
        add("CutLine", [moved])
    add("GrainLine", [core.polygon_wire(pattern.grain, False, App, Part, offset)])
    add("IsolinesU", [core.polygon_wire(p, False, App, Part, offset) for p in pattern.isolines_u if len(p) >= 2])
    add("IsolinesV", [core.polygon_wire(p, False, App, Part, offset) for p in pattern.isolines_v if len(p) >= 2])
    for o in objects:
        o.addProperty("App::PropertyString", "WeftSource", "Weft", "the faces this pattern was flattened from")
        o.WeftSource = key
    doc.recompute()

    path = default_dxf_path(doc, label, s.dxf_path if dxf_path is None else dxf_path)
    folder = os.path.dirname(path)
    if folder:
        os.makedirs(folder, exist_ok=True)
    pattern.write_dxf(path)
    area = pattern.area
    perimeter = float(np.sum(np.linalg.norm(np.roll(outline, -1, axis=0) - outline, axis=1)))
    return FlattenResult(group, objects, path, area, perimeter, piece.error, int(tri.shape[0]), cut,
                         d, sa, iso, g, piece)


def summary(result: FlattenResult) -> str:
    """One line for FreeCAD's report view."""
    e = result.error
    return (f"WeftFabric: {result.group.Label}: {result.triangles} triangles"
            f"{' (cut open)' if result.cut else ''}, area {result.area:.6g}, error_avg {e.error_avg:.3e}, "
            f"max shear {e.max_shear_deg:.1f} deg, flipped {e.flipped}; DXF {result.dxf_path}\n")


# ----------------------------------------------------------------------------- GUI


def selection() -> List[Tuple[Any, List[str]]]:
    """(object, face names) per selected object; raises :class:`weft.WeftError` without a GUI."""
    try:
        import FreeCADGui as Gui

        sel = Gui.Selection.getSelectionEx()
    except (ImportError, AttributeError):
        raise weft.WeftError(
            weft.Status.INVALID_ARGUMENT,
            "no GUI selection: FreeCADGui.Selection is missing (running under freecadcmd?). "
            "Headless, call weft_fabric.flatten(doc, obj, 'Face1', ...) instead",
        ) from None
    out = []
    for item in sel:
        faces = [n for n in item.SubElementNames if n.startswith("Face")]
        out.append((item.Object, faces))
    return out


def run_selection(settings: Optional[Settings] = None) -> List[FlattenResult]:
    """Flatten every selected object's selected faces with ``settings`` (saved first)."""
    if settings is not None:
        save_settings(settings)
    doc = App.ActiveDocument
    if doc is None:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, "no active document: open or create one first")
    items = selection()
    if not items:
        raise weft.WeftError(weft.Status.INVALID_ARGUMENT, "select a face of a solid (or a mesh) first")
    results = []
    for obj, faces in items:
        r = flatten(doc, obj, faces or None)
        App.Console.PrintMessage(summary(r))
        results.append(r)
    return results


class TaskPanel:
    """The settings form (Qt, built in code so no .ui file is needed)."""

    def __init__(self) -> None:
        from PySide import QtGui

        s = load_settings()
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("Flatten as fabric (weft)")
        lay = QtGui.QFormLayout(self.form)

        def spin(value: float, suffix: str, tip: str) -> Any:
            w = QtGui.QDoubleSpinBox()
            w.setDecimals(3)
            w.setRange(0.0, 1e6)
            w.setValue(value)
            w.setSuffix(suffix)
            w.setToolTip(tip)
            return w

        self.deflection = spin(s.deflection, " mm", "mesh deflection; 0 = automatic (0.1 % of the size)")
        self.seam = spin(s.seam_allowance, " mm", "seam allowance around the outline; 0 = none")
        self.iso = spin(s.isolines, " mm", "spacing of the yarn isolines; 0 = about 10 across")
        self.grain = QtGui.QLineEdit(s.grain)
        self.grain.setPlaceholderText("automatic, or x, y, z (e.g. 0, 0, 1)")
        self.dxf = QtGui.QLineEdit(s.dxf_path)
        self.dxf.setPlaceholderText("beside the document")
        browse = QtGui.QPushButton("...")
        browse.clicked.connect(self._browse)
        row = QtGui.QHBoxLayout()
        row.addWidget(self.dxf)
        row.addWidget(browse)
        lay.addRow("Mesh deflection", self.deflection)
        lay.addRow("Seam allowance", self.seam)
        lay.addRow("Isoline spacing", self.iso)
        lay.addRow("Grain direction", self.grain)
        lay.addRow("DXF file or folder", row)

    def _browse(self) -> None:
        from PySide import QtGui

        path, _ = QtGui.QFileDialog.getSaveFileName(self.form, "DXF pattern", self.dxf.text(), "DXF (*.dxf)")
        if path:
            self.dxf.setText(path)

    def settings(self) -> Settings:
        return Settings(self.deflection.value(), self.seam.value(), self.iso.value(),
                        self.grain.text().strip(), self.dxf.text().strip())

    def accept(self) -> bool:
        import FreeCADGui as Gui

        try:
            run_selection(self.settings())
        except weft.WeftError as exc:
            App.Console.PrintError(f"WeftFabric: {exc}\n")
            return False  # keep the panel open to change the settings or the selection
        Gui.Control.closeDialog()
        return True

    def reject(self) -> bool:
        import FreeCADGui as Gui

        Gui.Control.closeDialog()
        return True


class FlattenCommand:
    """The GUI command ``WeftFabric_Flatten``: opens the task panel."""

    def GetResources(self) -> Dict[str, str]:
        return {"Pixmap": ICON, "MenuText": "Flatten as fabric",
                "ToolTip": "Flatten the selected face(s) as woven fabric (weft) and write a DXF pattern"}

    def IsActive(self) -> bool:
        return App.ActiveDocument is not None

    def Activated(self) -> None:
        import FreeCADGui as Gui

        Gui.Control.showDialog(TaskPanel())
