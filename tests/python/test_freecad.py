"""FreeCAD: the WeftFabric addon installed as a user installs it (scripts/freecad-addon.sh
into a Mod folder under a temporary HOME, no WEFT_LIBRARY, no pip) in real headless FreeCAD
(freecadcmd), its DXF read back by FreeCAD's importer; the macro core against real FreeCAD and
against a small stand-in of the FreeCAD calls it makes. Without freecadcmd the real-program
tests skip, or fail when WEFT_REQUIRE_REAL_PROGRAMS=1 (scripts/test-all.sh)."""

from __future__ import annotations

import json
import os
import runpy
import subprocess
import sys
import types

import numpy as np
import pytest

import weft
from conftest import ROOT, SADDLE, WEFT_CLI, real_program

MACRO = ROOT / "bindings" / "freecad" / "FlattenFabric.FCMacro"


class Vector:
    def __init__(self, x=0.0, y=0.0, z=0.0):
        self.x, self.y, self.z = float(x), float(y), float(z)


class Wire:
    def __init__(self, pts):
        self.pts = pts


class FakeMesh:
    def __init__(self, pos, tri):
        self.Topology = ([Vector(*p) for p in pos], [tuple(int(i) for i in t) for t in tri])


class FakeDoc:
    FileName = ""

    def __init__(self):
        self.objects = []

    def addObject(self, kind, name):
        obj = types.SimpleNamespace(TypeId=kind, Name=name, Label=name, Shape=None)
        self.objects.append(obj)
        return obj

    def recompute(self):
        pass


def stand_in():
    App = types.SimpleNamespace(Vector=Vector)
    Part = types.SimpleNamespace(makePolygon=lambda vs: Wire(vs), Compound=lambda ws: list(ws))
    return App, Part


def saddle_obj():
    m = weft.Mesh.from_file(SADDLE)
    return types.SimpleNamespace(Label="Saddle", Mesh=FakeMesh(m.positions, m.triangles))


def test_core_with_stand_in(tmp_path):
    import flatten_fabric_core as core

    App, Part = stand_in()
    doc = FakeDoc()
    results = core.run([saddle_obj()], doc, App, Part, dxf_dir=str(tmp_path))
    (piece, path), = results
    assert path == str(tmp_path / "Saddle_pattern.dxf") and os.path.getsize(path) > 0
    names = [o.Name for o in doc.objects]
    assert names == ["Saddle_flat_Outline", "Saddle_flat_GrainLine", "Saddle_flat_IsolinesU", "Saddle_flat_IsolinesV"]
    outline = doc.objects[0].Shape
    assert (outline.pts[0].x, outline.pts[0].y) == (outline.pts[-1].x, outline.pts[-1].y)  # closed
    assert len(outline.pts) == 4 * 32 + 1
    # same flattening as the package directly
    m = weft.Mesh.from_file(SADDLE)
    s = weft.Solver(m)
    s.flatten()
    assert np.array_equal(piece.uv, s.uv())
    assert piece.error.error_avg == s.error().error_avg
    assert "Saddle" in core.summary(results)


def test_macro_file_without_gui_selection_says_so(monkeypatch):
    # freecadcmd has a FreeCADGui module without Selection: the macro must say so, not raise
    # AttributeError.
    App = types.SimpleNamespace(Vector=Vector, ActiveDocument=FakeDoc(), GuiUp=0)
    messages = []
    App.Console = types.SimpleNamespace(PrintMessage=messages.append, PrintError=messages.append)
    App.ParamGet = lambda path: None
    for name, mod in (("FreeCAD", App), ("Part", types.SimpleNamespace()),
                      ("FreeCADGui", types.SimpleNamespace())):
        monkeypatch.setitem(sys.modules, name, mod)
    monkeypatch.setitem(sys.modules, "MeshPart", None)  # import fails -> None
    monkeypatch.syspath_prepend(str(ROOT / "bindings" / "freecad" / "WeftFabric"))
    g = runpy.run_path(str(MACRO))
    assert g["FLATTEN_FABRIC_RESULTS"] is None
    assert len(messages) == 1 and "FreeCADGui.Selection is missing" in messages[0]
    assert "weft_fabric.flatten(doc, obj, 'Face1'" in messages[0]


def freecadcmd():
    return real_program("freecadcmd", "FreeCADCmd", package="freecad")


def run_freecad(fc, script, out, env=None, timeout=300):
    """Run ``script`` (text) in freecadcmd; it writes JSON to ``out``; returns it parsed."""
    path = out.with_suffix(".py")
    path.write_text(script)
    # -c exec(...): freecadcmd FILE.py may run a file twice (it is opened and executed)
    proc = subprocess.run([fc, "-c", f"exec(open({str(path)!r}).read())"], capture_output=True,
                          text=True, timeout=timeout, env=env)
    assert out.exists(), f"freecadcmd wrote no {out.name}:\n" + proc.stdout[-3000:] + proc.stderr[-3000:]
    return json.loads(out.read_text())


def test_macro_with_real_freecad(tmp_path):
    fc = freecadcmd()
    script = tmp_path / "run.py"
    script.write_text(f"""
import sys, os
sys.path[:0] = [{str(ROOT / 'bindings' / 'freecad')!r}, {str(ROOT / 'bindings' / 'python')!r}]
os.environ['WEFT_LIBRARY'] = {os.environ['WEFT_LIBRARY']!r}
import FreeCAD as App, Part, Mesh, MeshPart
import flatten_fabric_core as core
doc = App.newDocument('t')
m = Mesh.Mesh({str(SADDLE)!r})
feat = doc.addObject('Mesh::Feature', 'Saddle'); feat.Mesh = m
# a curved face (quarter cylinder r 50 h 80) meshed with MeshPart
cyl = Part.makeCylinder(50, 80, App.Vector(0, 0, 0), App.Vector(0, 0, 1), 90)
face = [f for f in cyl.Faces if f.Surface.__class__.__name__ == 'Cylinder'][0]
fobj = doc.addObject('Part::Feature', 'Quarter'); fobj.Shape = face
res = core.run([feat, fobj], doc, App, Part, MeshPart, dxf_dir={str(tmp_path)!r})
with open({str(tmp_path / 'out.txt')!r}, 'w') as f:
    for piece, path in res:
        f.write('%s %r %d %d\\n' % (path, piece.error.error_avg, len(piece.objects), sum(o.Shape.isValid() for o in piece.objects)))
    f.write('len %r\\n' % doc.getObject('Saddle_flat_Outline').Shape.Length)
""")
    proc = subprocess.run([fc, str(script)], capture_output=True, text=True, timeout=120)
    out = tmp_path / "out.txt"
    assert out.exists(), proc.stdout[-2000:] + proc.stderr[-2000:]
    lines = out.read_text().split("\n")
    p1, e1, n1, v1 = lines[0].split()
    p2, e2, n2, v2 = lines[1].split()
    assert os.path.getsize(p1) > 0 and os.path.getsize(p2) > 0
    assert float(e1) < 1e-4 and int(n1) == int(v1) == 4
    assert float(e2) < 1e-6 and int(v2) == int(n2)  # a cylinder face is developable
    m = weft.Mesh.from_file(SADDLE)
    s = weft.Solver(m)
    s.flatten()
    uv = s.uv()
    loop = weft.boundary_loops(m.triangles)[0]
    perim = float(np.sum(np.linalg.norm(uv[np.roll(loop, -1)] - uv[loop], axis=1)))
    # FreeCAD's Mesh keeps coordinates as float32 (relative rounding 6e-8): the same flattening
    # up to that rounding, propagated through the solver
    assert float(lines[2].split()[1]) == pytest.approx(perim, rel=1e-6)


# ----------------------------------------------------------------------------- the addon

ADDON_SCRIPT = r"""
import json, math, os, sys
res = {"env_weft_library": os.environ.get("WEFT_LIBRARY"), "sys_path_has_bindings":
       any("bindings" in p for p in sys.path)}
import FreeCAD as App, Part
import weft_fabric as wf
res["module"] = wf.__file__
res["library"] = wf.weft.library_path()
doc = App.newDocument("t")
solid = Part.makeCylinder(50, 80, App.Vector(0, 0, 0), App.Vector(0, 0, 1), 90)
obj = doc.addObject("Part::Feature", "Quarter")
obj.Shape = solid
doc.recompute()
kinds = [f.Surface.__class__.__name__ for f in solid.Faces]
curved = "Face%d" % (kinds.index("Cylinder") + 1)
disk = "Face%d" % (1 + [i for i, f in enumerate(solid.Faces) if kinds[i] == "Plane" and abs(f.Area - 4000) > 1][0])
side = "Face%d" % (1 + [i for i, f in enumerate(solid.Faces) if abs(f.Area - 4000) < 1e-6][0])
caps = ["Face%d" % (1 + i) for i, f in enumerate(solid.Faces) if kinds[i] == "Plane" and abs(f.Area - 4000) > 1]
res["faces"] = {n: [obj.Shape.getElement(n).Area, obj.Shape.getElement(n).OuterWire.Length] for n in (curved, disk, side)}
res["solid_xmax"] = solid.BoundBox.XMax

def rec(r):
    o = r.objects[1].Shape.BoundBox
    return {"area": r.area, "perimeter": r.perimeter, "deflection": r.deflection, "cut": r.cut,
            "triangles": r.triangles, "names": [x.Name for x in r.objects], "dxf": r.dxf_path,
            "error_avg": r.error.error_avg, "outline_xmin": o.XMin, "outline_xlen": o.XLength,
            "outline_ylen": o.YLength, "isolines": r.isolines, "seam": r.seam_allowance,
            "source": r.group.WeftSource}

dx = os.environ["OUT_DIR"]
res["curved"] = rec(wf.flatten(doc, obj, curved, deflection=0.1, dxf_path=dx))
res["count_after_first"] = len(doc.Objects)
r = wf.flatten(doc, obj, curved, deflection=0.1, dxf_path=dx, seam_allowance=5.0, grain=(0, 0, 1))
res["rerun"] = rec(r)
res["count_after_rerun"] = len(doc.Objects)
cut = doc.getObject(r.objects[1].Name.replace("Outline", "CutLine"))
res["cut_line_area"] = Part.Face(cut.Shape.Wires[0]).Area
res["grain_45"] = rec(wf.flatten(doc, obj, curved, deflection=0.1, dxf_path=dx, grain=(-1, 1, 0)))
res["disk"] = rec(wf.flatten(doc, obj, disk, deflection=0.1, dxf_path=dx))
res["two"] = rec(wf.flatten(doc, obj, [curved, side], deflection=0.1, dxf_path=dx))
res["solid"] = rec(wf.flatten(doc, obj, None, deflection=0.5, dxf_path=dx))
for what, args in (("disjoint", (caps,)), ("edge", ("Edge1",))):
    try:
        wf.flatten(doc, obj, *args, dxf_path=dx)
        res[what] = "no error"
    except wf.weft.WeftError as exc:
        res[what] = str(exc)
wf.save_settings(wf.Settings(deflection=0.25, seam_allowance=0.0, isolines=7.0, grain="", dxf_path=dx))
res["from_settings"] = rec(wf.flatten(doc, obj, disk))
res["colours_distinct"] = len(set(wf.COLOURS.values())) == len(wf.COLOURS)
# the addon's DXF read back by FreeCAD's own importer
import importDXF
d2 = App.newDocument("dxf")
importDXF.insert(res["disk"]["dxf"], d2.Name)
res["dxf_import_length"] = sum(o.Shape.Length for o in d2.Objects if hasattr(o, "Shape"))
# the task panel's form (Qt offscreen: no display) shows the saved settings and returns edits
from PySide import QtGui
app = QtGui.QApplication.instance() or QtGui.QApplication([])
panel = wf.TaskPanel()
res["panel_loaded"] = [panel.deflection.value(), panel.iso.value(), panel.grain.text(), panel.dxf.text()]
panel.seam.setValue(6.5)
panel.grain.setText("0, 0, 1")
s = panel.settings()
res["panel_settings"] = [s.deflection, s.seam_allowance, s.isolines, s.grain]
json.dump(res, open(os.environ["OUT_JSON"], "w"))
"""


@pytest.fixture(scope="module")
def addon_run(tmp_path_factory):
    fc = freecadcmd()
    tmp = tmp_path_factory.mktemp("addon")
    home = tmp / "home"
    mod = home / ".local" / "share" / "FreeCAD" / "Mod"  # FreeCAD 0.20's user Mod folder on Linux
    mod.mkdir(parents=True)
    subprocess.run(["bash", str(ROOT / "scripts" / "freecad-addon.sh"), str(mod)], check=True,
                   capture_output=True, text=True)
    env = {k: v for k, v in os.environ.items() if k not in ("WEFT_LIBRARY", "PYTHONPATH")}
    env.update(HOME=str(home), OUT_DIR=str(tmp / "dxf"), OUT_JSON=str(tmp / "addon.json"),
               QT_QPA_PLATFORM="offscreen")
    res = run_freecad(fc, ADDON_SCRIPT, tmp / "addon.json", env=env)
    res["mod"] = str(mod)
    res["user_cfg"] = (home / ".config" / "FreeCAD" / "user.cfg").read_text()
    return res


def test_addon_layout_matches_the_addon_manager(tmp_path):
    subprocess.run(["bash", str(ROOT / "scripts" / "freecad-addon.sh"), str(tmp_path)], check=True,
                   capture_output=True)
    root = tmp_path / "WeftFabric"
    for name in ("Init.py", "InitGui.py", "weft_fabric.py", "flatten_fabric_core.py", "package.xml",
                 "Resources/icons/WeftFabric.svg", "weft/__init__.py", "weft/_lib.py", "weft/libweft.so"):
        assert (root / name).is_file(), name
    import xml.etree.ElementTree as ET

    ns = {"p": "https://wiki.freecad.org/Package_Metadata"}
    pkg = ET.parse(root / "package.xml").getroot()
    assert pkg.find("p:name", ns).text == "WeftFabric"
    assert pkg.find("p:version", ns).text == weft.version()
    wb = pkg.find("p:content/p:workbench", ns)
    assert wb.find("p:classname", ns).text == "WeftFabricWorkbench"
    assert (root / wb.find("p:icon", ns).text).is_file()
    assert "class WeftFabricWorkbench" in (root / "InitGui.py").read_text()


def test_addon_found_without_environment_or_pip(addon_run):
    assert addon_run["env_weft_library"] is None and not addon_run["sys_path_has_bindings"]
    assert addon_run["module"].startswith(addon_run["mod"])
    assert addon_run["library"] == os.path.join(addon_run["mod"], "WeftFabric", "weft", "libweft.so")


def _tolerance(deflection, radius=50.0):
    # The mesh is within `deflection` d of the surface; for curvature 1/R an inscribed
    # chord loses a fraction ~ d / (3 R) of the area (d / (12 R) of an arc's length):
    # d / R bounds both with a margin.
    return deflection / radius


def test_addon_flattens_the_selected_face_not_the_solid(addon_run):
    faces = addon_run["faces"]
    curved = next(v for k, v in faces.items() if abs(v[0] - 6283.185) < 0.01)
    r = addon_run["curved"]
    tol = _tolerance(r["deflection"])
    assert r["deflection"] == 0.1 and r["cut"] is False
    assert r["area"] == pytest.approx(curved[0], rel=tol)  # the quarter cylinder: developable
    assert r["perimeter"] == pytest.approx(curved[1], rel=tol)
    assert r["error_avg"] < 1e-6 and r["triangles"] >= 1000
    disk = next(v for k, v in faces.items() if abs(v[0] - 1963.495) < 0.01)
    assert addon_run["disk"]["area"] == pytest.approx(disk[0], rel=tol)
    assert addon_run["disk"]["perimeter"] == pytest.approx(disk[1], rel=tol)
    side = next(v for k, v in faces.items() if abs(v[0] - 4000) < 1e-6)
    # two adjacent faces flatten as one piece: the areas add, the shared edge (80) is inside
    two = addon_run["two"]
    assert two["area"] == pytest.approx(curved[0] + side[0], rel=tol)
    assert two["perimeter"] == pytest.approx(curved[1] + side[1] - 2 * 80.0, rel=tol)


def test_addon_rerun_replaces_the_result_beside_the_model(addon_run):
    first, again = addon_run["curved"], addon_run["rerun"]
    assert first["names"][0].endswith("_pattern") and first["source"].endswith(":Face1")
    assert again["names"] == first["names"][:2] + [first["names"][1].replace("Outline", "CutLine")] + first["names"][2:]
    assert addon_run["count_after_rerun"] == addon_run["count_after_first"] + 1  # + the cut line only
    assert first["outline_xmin"] > addon_run["solid_xmax"]  # beside the model, not on it
    # seam allowance 5 around the (rectangular) piece with round corners: A + P s + pi s^2
    a, p, s = again["area"], again["perimeter"], 5.0
    assert addon_run["cut_line_area"] == pytest.approx(a + p * s + np.pi * s * s, rel=1e-3)


def test_addon_grain_direction_turns_the_piece(addon_run):
    # grain (0, 0, 1) puts u (the pattern's x) along the cylinder's height 80; a grain along
    # the arc (-1, 1, 0) at the middle puts the arc length 25 pi along x.
    assert addon_run["rerun"]["outline_xlen"] == pytest.approx(80.0, rel=1e-3)
    assert addon_run["rerun"]["outline_ylen"] == pytest.approx(25 * np.pi, rel=1e-3)
    assert addon_run["grain_45"]["outline_xlen"] == pytest.approx(25 * np.pi, rel=1e-3)
    assert addon_run["grain_45"]["outline_ylen"] == pytest.approx(80.0, rel=1e-3)


def test_addon_cuts_a_closed_solid_and_refuses_with_advice(addon_run):
    assert addon_run["solid"]["cut"] is True and addon_run["solid"]["triangles"] > 0
    assert "select the faces of one panel" in addon_run["disjoint"], addon_run["disjoint"]
    assert "Quarter.Edge1 is not a face" in addon_run["edge"]


def test_addon_settings_are_remembered(addon_run):
    r = addon_run["from_settings"]
    assert r["deflection"] == 0.25 and r["isolines"] == 7.0 and r["seam"] == 0.0
    assert os.path.dirname(r["dxf"]) == os.path.dirname(addon_run["disk"]["dxf"])
    cfg = addon_run["user_cfg"]  # FreeCAD saved the parameters on exit
    assert 'Name="WeftFabric"' in cfg and 'Name="Deflection" Value="0.25' in cfg
    assert addon_run["colours_distinct"]
    dx = os.path.dirname(addon_run["disk"]["dxf"])
    assert addon_run["panel_loaded"] == [0.25, 7.0, "", dx]
    assert addon_run["panel_settings"] == [0.25, 6.5, 7.0, "0, 0, 1"]


def test_addon_dxf_reads_back_in_freecad(addon_run):
    # FreeCAD's DXF importer draws every polyline segment as an edge: their total length is
    # the outline's perimeter plus the grain line and the isolines, at least the perimeter
    assert addon_run["dxf_import_length"] > addon_run["disk"]["perimeter"]


def test_cli_default_dxf_reads_back_in_freecad(tmp_path):
    fc = freecadcmd()
    if not WEFT_CLI.exists():
        pytest.fail("target/release/weft not built (scripts/test-python.sh builds it)")
    flat, dxf = tmp_path / "flat.obj", tmp_path / "plain.dxf"
    subprocess.run([str(WEFT_CLI), "flatten", str(SADDLE), "-o", str(flat), "-q", "--no-pattern"], check=True)
    subprocess.run([str(WEFT_CLI), "export", str(flat), "--dxf", str(dxf), "--isolines", "20", "-q"], check=True)
    # the total length of the DXF's POLYLINE segments and LINEs (no bulges without a seam allowance)
    tok = dxf.read_text().splitlines()
    pairs = list(zip([t.strip() for t in tok[0::2]], tok[1::2]))
    total, cur, ent, x = 0.0, None, "", 0.0
    polys = []
    for code, val in pairs:
        if code == "0":
            ent = val
            if val == "POLYLINE":
                cur = {"pts": [], "closed": False}
                polys.append(cur)
            elif val == "LINE":
                cur = {"pts": [], "closed": False, "line": True}
                polys.append(cur)
        elif code == "70" and ent == "POLYLINE":
            cur["closed"] = val.strip() == "1"
        elif code in ("10", "11") and ent in ("VERTEX", "LINE"):
            x = float(val)
        elif code in ("20", "21") and ent in ("VERTEX", "LINE"):
            cur["pts"].append((x, float(val)))
    for pl in polys:
        pts = np.array(pl["pts"])
        if pl["closed"]:
            pts = np.vstack([pts, pts[:1]])
        total += float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    out = tmp_path / "dxf.json"
    res = run_freecad(fc, f"""
import json, FreeCAD as App, importDXF
doc = App.newDocument("d")
importDXF.insert({str(dxf)!r}, doc.Name)
json.dump({{"length": sum(o.Shape.Length for o in doc.Objects if hasattr(o, "Shape")),
           "objects": len(doc.Objects)}}, open({str(out)!r}, "w"))
""", out)
    assert res["objects"] > 0
    assert res["length"] == pytest.approx(total, rel=1e-6)
