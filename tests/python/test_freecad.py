"""The FreeCAD macro core: with real FreeCAD (freecadcmd) when installed, and against a
small stand-in of the FreeCAD calls it makes (always)."""

from __future__ import annotations

import os
import runpy
import shutil
import subprocess
import sys
import types

import numpy as np
import pytest

import weft
from conftest import ROOT, SADDLE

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


def test_macro_file_with_stand_in(tmp_path, monkeypatch):
    App, Part = stand_in()
    doc = FakeDoc()
    doc.FileName = str(tmp_path / "model.FCStd")
    messages = []
    App.ActiveDocument = doc
    App.Console = types.SimpleNamespace(PrintMessage=messages.append, PrintError=messages.append)
    sel = [types.SimpleNamespace(Object=saddle_obj())]
    Gui = types.SimpleNamespace(Selection=types.SimpleNamespace(getSelectionEx=lambda: sel))
    for name, mod in (("FreeCAD", App), ("Part", Part), ("FreeCADGui", Gui)):
        monkeypatch.setitem(sys.modules, name, mod)
    monkeypatch.setitem(sys.modules, "MeshPart", None)  # import fails -> None
    g = runpy.run_path(str(MACRO))
    assert g["FLATTEN_FABRIC_RESULTS"] and (tmp_path / "Saddle_pattern.dxf").exists()
    assert "error_avg" in messages[0]


def test_macro_with_real_freecad(tmp_path):
    fc = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    if fc is None:
        pytest.skip("freecadcmd not installed (apt-get install freecad)")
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
    assert float(lines[2].split()[1]) == pytest.approx(perim, rel=1e-9)
