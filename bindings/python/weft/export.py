"""Pattern output in pure Python: flattened OBJ, outline, grain line, DXF R12 and SVG.

The layer names follow ``weft export``: ``CUT_LINE``, ``GRAIN_LINE``, ``ISOLINES_U``,
``ISOLINES_V`` (DXF) and groups ``cut_line``, ``grain_line``, ``isolines`` (SVG).
Coordinates are ``scale`` x uv (default 1 drawing unit per uv unit).
"""

from __future__ import annotations

import os
import secrets
import stat
from collections import defaultdict
from typing import Any, Dict, Iterable, List, Sequence, Tuple

import numpy as np

from ._errors import Status, WeftError
from ._util import PathLike, as_f64, as_u32

_INSUNITS = {"mm": 4, "cm": 5, "in": 1, "m": 6}


def write_file(path: PathLike, chunks: Iterable[str], encoding: str = "utf-8") -> None:
    """Write the text ``chunks`` to ``path`` the way the library writes every file: into a
    temporary file in the same folder, flushed to disk, then renamed over ``path``, so a
    failure part way (a full disk, an exception in ``chunks``) removes the temporary and
    leaves an existing file as it was. The new file keeps the old one's permissions (a new
    one gets 0666 less the umask); a symbolic link is followed and stays a link; an existing
    path that is not a regular file (``/dev/null``, a FIFO) is written in place. Lines end
    in ``\\n`` on every platform."""
    target = os.fspath(path)
    try:
        old = os.stat(target)
    except FileNotFoundError:
        old = None
    if old is not None and not stat.S_ISREG(old.st_mode):
        with open(target, "w", encoding=encoding, newline="\n") as f:
            f.writelines(chunks)
        return
    if os.path.islink(target):
        target = os.path.realpath(target)
    if old is not None:
        # The rename needs only the folder to be writable; keep the file's own protection.
        with open(target, "r+b"):
            pass
    folder = os.path.dirname(target) or "."
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        temp = os.path.join(folder, f".{os.path.basename(target)}.{secrets.token_hex(4)}.tmp")
        try:
            fd = os.open(temp, flags, 0o666)
            break
        except FileExistsError:
            continue
    try:
        with os.fdopen(fd, "w", encoding=encoding, newline="\n") as f:
            if old is not None:
                os.chmod(temp, stat.S_IMODE(old.st_mode))
            f.writelines(chunks)
            f.flush()
            os.fsync(f.fileno())
        os.replace(temp, target)
    except BaseException:
        try:
            os.unlink(temp)
        except OSError:
            pass
        raise
    if hasattr(os, "O_DIRECTORY"):
        # Makes the rename durable; best effort, the new file is already in place.
        try:
            dfd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
            try:
                os.fsync(dfd)
            finally:
                os.close(dfd)
        except OSError:
            pass


def write_obj(path: PathLike, positions: Any, triangles: Any, uv: Any) -> None:
    """Write ``v`` = positions, ``vt`` = uv (one per vertex), ``f a/a b/b c/c`` (shortest
    round-trip floats), atomically (:func:`write_file`)."""
    p = as_f64(positions, 3, "positions")
    t = as_u32(triangles, 3, "triangles")
    w = as_f64(uv, 2, "uv")

    def lines() -> Iterable[str]:
        yield "# written by the weft Python bindings; v = 3D positions, vt = flattening\n"
        yield from (f"v {x!r} {y!r} {z!r}\n" for x, y, z in p.tolist())
        yield from (f"vt {u!r} {v!r}\n" for u, v in w.tolist())
        yield from (f"f {a}/{a} {b}/{b} {c}/{c}\n" for a, b, c in (t.astype(np.int64) + 1).tolist())

    write_file(path, lines(), encoding="ascii")


def read_obj_uv(path: PathLike) -> Tuple[np.ndarray, np.ndarray]:
    """The ``v`` positions (n x 3) and ``vt`` uv (k x 2) of an OBJ, parsed exactly."""
    vs: List[List[float]] = []
    vts: List[List[float]] = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("v "):
                vs.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("vt "):
                vts.append([float(x) for x in line.split()[1:3]])
    return np.array(vs, dtype=np.float64).reshape(-1, 3), np.array(vts, dtype=np.float64).reshape(-1, 2)


def boundary_loops(triangles: Any) -> List[np.ndarray]:
    """The boundary loops of a manifold triangle mesh, each an array of vertex indices in
    the triangles' orientation (counter-clockwise in a non-flipped uv), longest first."""
    t = as_u32(triangles, 3, "triangles").astype(np.int64)
    count: Dict[Tuple[int, int], int] = defaultdict(int)
    for a, b, c in t.tolist():
        for e in ((a, b), (b, c), (c, a)):
            count[e] += 1
    nxt: Dict[int, int] = {}
    for (a, b) in count:
        if (b, a) not in count:
            if a in nxt:
                raise WeftError(Status.INVALID_MESH, f"vertex {a} is on the boundary twice (non-manifold)")
            nxt[a] = b
    loops: List[np.ndarray] = []
    seen: set = set()
    for start in sorted(nxt):
        if start in seen:
            continue
        loop = [start]
        seen.add(start)
        v = nxt[start]
        while v != start:
            if v in seen or v not in nxt:
                raise WeftError(Status.INVALID_MESH, f"boundary through vertex {v} does not close")
            loop.append(v)
            seen.add(v)
            v = nxt[v]
        loops.append(np.array(loop, dtype=np.int64))
    loops.sort(key=len, reverse=True)
    return loops


def polygon_area(points: Any) -> float:
    """Signed area (shoelace) of a closed 2D polygon (last point joins the first)."""
    p = as_f64(points, 2, "points")
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def grain_line(outline: Any) -> np.ndarray:
    """The grain line (2 x 2): a segment along u through the outline's centroid, as
    ``weft::pattern::grain_line`` draws it."""
    p = as_f64(outline, 2, "outline")
    a = polygon_area(p)
    x, y = p[:, 0], p[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    if abs(a) > 0:
        c = np.array([np.sum((x + xn) * cross) / (6 * a), np.sum((y + yn) * cross) / (6 * a)])
    else:
        c = p.mean(axis=0)
    xs: List[float] = []
    for (ax, ay), (bx, by) in zip(p.tolist(), np.roll(p, -1, axis=0).tolist()):
        if (ay > c[1]) != (by > c[1]):
            s = (c[1] - ay) / (by - ay)
            xs.append(ax + s * (bx - ax))
    xs.sort()
    chords = [(xs[i], xs[i + 1]) for i in range(0, len(xs) - 1, 2)]
    inside = [ch for ch in chords if ch[0] <= c[0] <= ch[1]]
    if inside:
        chord = inside[0]
    elif chords:
        chord = max(chords, key=lambda ch: ch[1] - ch[0])
    else:
        chord = (float(c[0]), float(c[0]))
    margin = 0.1 * (chord[1] - chord[0])
    x0, x1 = chord[0] + margin, chord[1] - margin
    if chord[0] <= c[0] <= chord[1]:
        x0, x1 = min(x0, c[0]), max(x1, c[0])
    return np.array([[x0, c[1]], [x1, c[1]]])


class Pattern:
    """A pattern piece in uv: outline loops, grain line and isolines (all ``k x 2``).

    Build it with :meth:`from_flattening`; write it with :meth:`write_dxf` / :meth:`write_svg`.
    """

    def __init__(self, outlines: Sequence[np.ndarray], grain: np.ndarray,
                 isolines_u: Sequence[np.ndarray] = (), isolines_v: Sequence[np.ndarray] = (),
                 name: str = "PIECE") -> None:
        self.outlines = [np.asarray(o, dtype=np.float64) for o in outlines]
        self.grain = np.asarray(grain, dtype=np.float64)
        self.isolines_u = [np.asarray(o, dtype=np.float64) for o in isolines_u]
        self.isolines_v = [np.asarray(o, dtype=np.float64) for o in isolines_v]
        self.name = name
        #: Cut lines with a seam allowance (closed loops, ``k x 2``); empty: the outlines
        #: are the cut lines. With them the outlines are written as sew lines.
        self.cut_lines: List[np.ndarray] = []

    @classmethod
    def from_flattening(cls, triangles: Any, uv: Any, isolines: Iterable[Any] = (), name: str = "PIECE") -> "Pattern":
        """The piece of a flattening: the boundary loops of ``triangles`` in ``uv``, the grain
        line of the longest loop, and ``isolines`` (:class:`weft.Polyline` objects; a closed
        one gets its first point repeated)."""
        w = as_f64(uv, 2, "uv")
        outlines = [w[loop] for loop in boundary_loops(triangles)]
        if not outlines:
            raise WeftError(Status.NOT_DISK, "the mesh has no boundary: nothing to outline")
        iu: List[np.ndarray] = []
        iv: List[np.ndarray] = []
        for line in isolines:
            pts = line.uv if not line.closed else np.vstack([line.uv, line.uv[:1]])
            (iu if line.axis == "u" else iv).append(pts)
        return cls(outlines, grain_line(outlines[0]), iu, iv, name)

    @property
    def area(self) -> float:
        """Area of the piece in uv units^2 (outer outline minus holes)."""
        a = [abs(polygon_area(o)) for o in self.outlines]
        return a[0] - sum(a[1:])

    def write_dxf(self, path: PathLike, scale: float = 1.0, units: str = "mm", flavor: str = "plain") -> None:
        """Write DXF R12 (atomically, :func:`write_file`).

        ``flavor="plain"``: closed ``POLYLINE`` cut lines on ``CUT_LINE`` (the outlines, or
        :attr:`cut_lines` with the outlines on ``SEW_LINE``), the grain ``LINE`` on
        ``GRAIN_LINE``, isolines as open polylines on ``ISOLINES_U`` / ``ISOLINES_V``.
        ``flavor="openscad"``: the cut lines alone as closed ``LWPOLYLINE`` in an R2000
        header (OpenSCAD's ``import()`` reads LINE/LWPOLYLINE only and turns every other line
        into geometry)."""
        if units not in _INSUNITS:
            raise WeftError(Status.INVALID_ARGUMENT, f"units: {units!r} is not one of {', '.join(_INSUNITS)}")
        if flavor not in ("plain", "openscad"):
            raise WeftError(Status.INVALID_ARGUMENT, f"flavor: {flavor!r} is not 'plain' or 'openscad'")
        out: List[str] = []

        def g(code: int, value: Any) -> None:
            out.append(f"{code}\n{value}\n")

        def num(x: float) -> str:
            return repr(float(x) * scale)

        g(0, "SECTION"); g(2, "HEADER")
        # LWPOLYLINE is R2000 (AC1015): ezdxf drops its layer and closed flag in an R12 file
        g(9, "$ACADVER"); g(1, "AC1015" if flavor == "openscad" else "AC1009")
        g(9, "$INSUNITS"); g(70, _INSUNITS[units])
        g(0, "ENDSEC")
        g(0, "SECTION"); g(2, "TABLES")
        cuts = self.cut_lines or self.outlines
        layers = [("CUT_LINE", 7)]
        if flavor == "plain":
            layers += [("SEW_LINE", 4)] if self.cut_lines else []
            layers += [("GRAIN_LINE", 3), ("ISOLINES_U", 5), ("ISOLINES_V", 1)]
        g(0, "TABLE"); g(2, "LAYER"); g(70, len(layers))
        for layer, colour in layers:
            g(0, "LAYER"); g(2, layer); g(70, 0); g(62, colour); g(6, "CONTINUOUS")
        g(0, "ENDTAB"); g(0, "ENDSEC")
        g(0, "SECTION"); g(2, "ENTITIES")
        if flavor == "openscad":
            for o in cuts:
                g(0, "LWPOLYLINE"); g(100, "AcDbEntity"); g(8, "CUT_LINE"); g(100, "AcDbPolyline")
                g(90, len(o)); g(70, 1)
                for x, y in o.tolist():
                    g(10, num(x)); g(20, num(y))
            g(0, "ENDSEC"); g(0, "EOF")
            write_file(path, out, encoding="ascii")
            return

        def polyline(layer: str, pts: np.ndarray, closed: bool) -> None:
            g(0, "POLYLINE"); g(8, layer); g(66, 1); g(10, 0.0); g(20, 0.0); g(30, 0.0); g(70, 1 if closed else 0)
            for x, y in pts.tolist():
                g(0, "VERTEX"); g(8, layer); g(10, num(x)); g(20, num(y)); g(30, 0.0)
            g(0, "SEQEND"); g(8, layer)

        for o in cuts:
            polyline("CUT_LINE", o, True)
        if self.cut_lines:
            for o in self.outlines:
                polyline("SEW_LINE", o, True)
        (x0, y0), (x1, y1) = self.grain.tolist()
        g(0, "LINE"); g(8, "GRAIN_LINE"); g(10, num(x0)); g(20, num(y0)); g(30, 0.0)
        g(11, num(x1)); g(21, num(y1)); g(31, 0.0)
        for layer, lines in (("ISOLINES_U", self.isolines_u), ("ISOLINES_V", self.isolines_v)):
            for pts in lines:
                if len(pts) >= 2:
                    polyline(layer, pts, False)
        g(0, "ENDSEC"); g(0, "EOF")
        write_file(path, out, encoding="ascii")

    def write_svg(self, path: PathLike, scale: float = 1.0, units: str = "mm") -> None:
        """Write SVG at true scale (atomically, :func:`write_file`; y up in uv becomes y down
        in SVG): groups ``cut_line`` (filled outline, even-odd for holes), ``grain_line``,
        ``isolines``."""
        allpts = np.vstack(self.outlines) * scale
        lo, hi = allpts.min(axis=0), allpts.max(axis=0)
        pad = 0.02 * float(max(hi - lo)) + 1e-9
        lo, hi = lo - pad, hi + pad
        w, h = hi - lo

        def pt(p: np.ndarray) -> str:
            return " ".join(f"{(x * scale - lo[0])!r},{(hi[1] - y * scale)!r}" for x, y in p.tolist())

        parts = [
            '<?xml version="1.0" encoding="UTF-8"?>\n',
            f'<svg xmlns="http://www.w3.org/2000/svg" width="{w!r}{units}" height="{h!r}{units}" '
            f'viewBox="0 0 {w!r} {h!r}">\n',
            '<g id="cut_line">',
            '<path fill="#f0e6d2" fill-rule="evenodd" stroke="black" stroke-width="0.3" d="',
            " ".join(f"M {pt(o)} Z" for o in self.outlines),
            '"/></g>\n<g id="grain_line">',
            f'<polyline fill="none" stroke="green" stroke-width="0.3" points="{pt(self.grain)}"/>',
            '</g>\n<g id="isolines">',
        ]
        for pts in self.isolines_u + self.isolines_v:
            parts.append(f'<polyline fill="none" stroke="blue" stroke-width="0.1" points="{pt(pts)}"/>')
        parts.append(f'</g>\n<g id="labels"><title>{self.name}</title></g>\n</svg>\n')
        write_file(path, parts)
