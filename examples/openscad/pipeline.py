#!/usr/bin/env python3
"""OpenSCAD -> weft -> OpenSCAD: model.scad -> STL -> patch OBJ -> `weft flatten` ->
`weft export --dxf/--svg` -> pattern.scad that import()s the 2D pattern back.

    python3 examples/openscad/pipeline.py [--out DIR] [--weft PATH] [--openscad PATH]

`weft flatten` reads OBJ/OFF only, so the STL is converted here (vertices welded by exact
coordinates). A closed OpenSCAD solid is not a disk: ``--min-normal-z`` keeps the faces
whose unit normal has z above it (the curved top of model.scad).
"""

from __future__ import annotations

import argparse
import os
import shutil
import struct
import subprocess
import sys
from typing import Dict, List, Optional, Tuple

Vec = Tuple[float, float, float]
HERE = os.path.dirname(os.path.abspath(__file__))


def read_stl(path: str) -> List[Tuple[Vec, Vec, Vec]]:
    """The triangles of an ASCII or binary STL, as corner coordinate triples."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) >= 84:
        (n,) = struct.unpack_from("<I", data, 80)
        if 84 + 50 * n == len(data):
            tris = []
            for i in range(n):
                vals = struct.unpack_from("<12f", data, 84 + 50 * i)
                tris.append((tuple(vals[3:6]), tuple(vals[6:9]), tuple(vals[9:12])))
            return tris  # type: ignore[return-value]
    verts: List[Vec] = []
    for line in data.decode("ascii", "replace").splitlines():
        w = line.split()
        if len(w) == 4 and w[0] == "vertex":
            verts.append((float(w[1]), float(w[2]), float(w[3])))
    if len(verts) % 3:
        raise ValueError(f"{path}: vertex count {len(verts)} is not a multiple of 3")
    return [(verts[i], verts[i + 1], verts[i + 2]) for i in range(0, len(verts), 3)]


def weld(tris: List[Tuple[Vec, Vec, Vec]]) -> Tuple[List[Vec], List[Tuple[int, int, int]]]:
    """Shared vertices by exact coordinates; degenerate triangles (repeated corners) dropped."""
    index: Dict[Vec, int] = {}
    pos: List[Vec] = []
    faces: List[Tuple[int, int, int]] = []
    for tri in tris:
        ids = []
        for p in tri:
            if p not in index:
                index[p] = len(pos)
                pos.append(p)
            ids.append(index[p])
        if len(set(ids)) == 3:
            faces.append((ids[0], ids[1], ids[2]))
    return pos, faces


def select_up(pos: List[Vec], faces: List[Tuple[int, int, int]], min_normal_z: float):
    """The faces whose unit normal has z > min_normal_z, with unused vertices removed."""
    keep = []
    for a, b, c in faces:
        pa, pb, pc = pos[a], pos[b], pos[c]
        u = [pb[i] - pa[i] for i in range(3)]
        v = [pc[i] - pa[i] for i in range(3)]
        n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        length = (n[0] ** 2 + n[1] ** 2 + n[2] ** 2) ** 0.5
        if length > 0 and n[2] / length > min_normal_z:
            keep.append((a, b, c))
    used = sorted({i for f in keep for i in f})
    remap = {old: new for new, old in enumerate(used)}
    return [pos[i] for i in used], [(remap[a], remap[b], remap[c]) for a, b, c in keep]


def stl_to_obj(stl: str, obj: str, min_normal_z: Optional[float] = None) -> Tuple[int, int]:
    """Convert STL to OBJ (welded; optionally only the upward faces). Returns (vertices, faces)."""
    pos, faces = weld(read_stl(stl))
    if min_normal_z is not None:
        pos, faces = select_up(pos, faces, min_normal_z)
    with open(obj, "w") as f:
        f.write(f"# from {os.path.basename(stl)}: {len(pos)} vertices, {len(faces)} faces\n")
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in pos)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)
    return len(pos), len(faces)


PATTERN_SCAD = """// The flattened pattern of model.scad, imported back from weft's DXF (cut line only;
// POLYLINEs rewritten as LINEs, which OpenSCAD 2021.01 reads).
linear_extrude(height = 1) import("{dxf}", layer = "CUT_LINE");
"""

PATTERN_SVG_SCAD = """// The flattened pattern of model.scad, imported back from weft's SVG.
linear_extrude(height = 1) import("{svg}");
"""


def polylines_to_lines(src: str, dst: str, layer: str = "CUT_LINE") -> int:
    """Rewrite the closed POLYLINEs of ``layer`` in an R12 DXF as LINE entities.

    OpenSCAD 2021.01's DXF import ignores POLYLINE/VERTEX ("Unsupported DXF Entity"), which
    is what weft's R12 export writes; it reads LINE. Returns the number of lines written."""
    with open(src) as f:
        tok = [t.strip() for t in f.read().splitlines()]
    pairs = list(zip(tok[0::2], tok[1::2]))
    loops: List[List[Tuple[float, float]]] = []
    cur: Optional[List[Tuple[float, float]]] = None
    ent, lay, x = "", "", 0.0
    for code, val in pairs:
        if code == "0":
            ent, lay = val, ""
            if val == "POLYLINE":
                cur = None
            elif val == "SEQEND" and cur is not None:
                loops.append(cur)
                cur = None
        elif code == "8":
            lay = val
            if ent == "POLYLINE" and lay == layer:
                cur = []
        elif ent == "VERTEX" and cur is not None and code == "10":
            x = float(val)
        elif ent == "VERTEX" and cur is not None and code == "20":
            cur.append((x, float(val)))
    out = ["0", "SECTION", "2", "ENTITIES"]
    n = 0
    for loop in loops:
        for (x0, y0), (x1, y1) in zip(loop, loop[1:] + loop[:1]):
            out += ["0", "LINE", "8", layer, "10", repr(x0), "20", repr(y0), "30", "0.0",
                    "11", repr(x1), "21", repr(y1), "31", "0.0"]
            n += 1
    out += ["0", "ENDSEC", "0", "EOF"]
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")
    return n


def run(cmd: List[str]) -> None:
    subprocess.run(cmd, check=True)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    ap.add_argument("--scad", default=os.path.join(HERE, "model.scad"))
    ap.add_argument("--weft", default=shutil.which("weft") or os.path.join(HERE, "..", "..", "target", "release", "weft"))
    ap.add_argument("--openscad", default=shutil.which("openscad") or "openscad")
    ap.add_argument("--min-normal-z", type=float, default=0.2)
    ap.add_argument("--isolines", type=float, default=10.0)
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    stl, obj, flat = (os.path.join(a.out, n) for n in ("model.stl", "patch.obj", "patch_flat.obj"))
    dxf, svg = os.path.join(a.out, "pattern.dxf"), os.path.join(a.out, "pattern.svg")
    run([a.openscad, "-o", stl, a.scad])
    stl_to_obj(stl, obj, a.min_normal_z)
    run([a.weft, "flatten", obj, "-o", flat, "-q", "--no-pattern"])
    run([a.weft, "export", flat, "--dxf", dxf, "--svg", svg, "--isolines", str(a.isolines), "-q"])
    with open(os.path.join(a.out, "pattern.scad"), "w") as f:
        f.write(PATTERN_SCAD.format(dxf="pattern_lines.dxf"))
    polylines_to_lines(dxf, os.path.join(a.out, "pattern_lines.dxf"))
    with open(os.path.join(a.out, "pattern_svg.scad"), "w") as f:
        f.write(PATTERN_SVG_SCAD.format(svg="pattern.svg"))
    run([a.openscad, "-o", os.path.join(a.out, "pattern.stl"), os.path.join(a.out, "pattern.scad")])
    return 0


if __name__ == "__main__":
    sys.exit(main())
