#!/usr/bin/env python3
"""OpenSCAD -> weft -> OpenSCAD: model.scad -> STL -> patch OBJ -> `weft flatten` ->
`weft export --dxf-flavor openscad / --svg-flavor cad` -> pattern.scad that import()s the
2D pattern back.

    cargo build --release --bin weft          # once, for target/release/weft
    python3 examples/openscad/pipeline.py [--out DIR] [--weft PATH] [--openscad PATH]

`weft flatten` reads OBJ, OFF and STL (ASCII or binary), but a closed OpenSCAD solid is not
a disk: the STL is converted here (vertices welded by exact coordinates) keeping the faces
whose unit normal has z above ``--min-normal-z`` (the curved top of model.scad). The DXF
(cut line alone, LWPOLYLINE) and the SVG (cut line alone, filled) import into OpenSCAD as
they are written.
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


PATTERN_SCAD = """// The flattened pattern of model.scad, imported back from weft's DXF
// (`weft export --dxf-flavor openscad`: the cut line as one closed LWPOLYLINE).
linear_extrude(height = 1) import("{dxf}");
"""

PATTERN_SVG_SCAD = """// The flattened pattern of model.scad, imported back from weft's SVG
// (`weft export --svg-flavor cad`: the cut line alone, filled, without stroke).
linear_extrude(height = 1) import("{svg}");
"""


def run(cmd: List[str]) -> None:
    subprocess.run(cmd, check=True)


def find_program(path: str, what: str, advice: str) -> Optional[str]:
    """``path`` if it runs (a file, or a name on PATH); else None after saying what to do."""
    found = path if os.path.isfile(path) else shutil.which(path)
    if found is None:
        print(f"pipeline.py: {what} not found at {path!r}: {advice}", file=sys.stderr)
    return found


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    ap.add_argument("--scad", default=os.path.join(HERE, "model.scad"))
    ap.add_argument("--weft", default=shutil.which("weft") or os.path.join(HERE, "..", "..", "target", "release", "weft"))
    ap.add_argument("--openscad", default=shutil.which("openscad") or "openscad")
    ap.add_argument("--min-normal-z", type=float, default=0.2)
    ap.add_argument("--isolines", type=float, default=10.0)
    a = ap.parse_args(argv)
    weft = find_program(a.weft, "the weft CLI", "build it with `cargo build --release --bin weft` "
                        "in the repository (or pass --weft PATH)")
    scad = find_program(a.openscad, "openscad", "install OpenSCAD (apt-get install -y openscad) "
                        "or pass --openscad PATH")
    if weft is None or scad is None:
        return 2
    a.weft, a.openscad = weft, scad
    os.makedirs(a.out, exist_ok=True)
    stl, obj, flat = (os.path.join(a.out, n) for n in ("model.stl", "patch.obj", "patch_flat.obj"))
    dxf, svg = os.path.join(a.out, "pattern.dxf"), os.path.join(a.out, "pattern.svg")
    run([a.openscad, "-o", stl, a.scad])
    stl_to_obj(stl, obj, a.min_normal_z)
    run([a.weft, "flatten", obj, "-o", flat, "-q", "--no-pattern"])
    # the drawings for people and cutters (every line, labels), and for OpenSCAD
    run([a.weft, "export", flat, "--dxf", dxf, "--svg", svg, "--isolines", str(a.isolines), "-q"])
    run([a.weft, "export", flat, "--dxf", os.path.join(a.out, "pattern_openscad.dxf"), "--dxf-flavor",
         "openscad", "--svg", os.path.join(a.out, "pattern_cad.svg"), "--svg-flavor", "cad", "-q"])
    with open(os.path.join(a.out, "pattern.scad"), "w") as f:
        f.write(PATTERN_SCAD.format(dxf="pattern_openscad.dxf"))
    with open(os.path.join(a.out, "pattern_svg.scad"), "w") as f:
        f.write(PATTERN_SVG_SCAD.format(svg="pattern_cad.svg"))
    run([a.openscad, "-o", os.path.join(a.out, "pattern.stl"), os.path.join(a.out, "pattern.scad")])
    return 0


if __name__ == "__main__":
    sys.exit(main())
