"""Pattern output: flattened OBJ, SVG and DXF written by the library (the writers of
``weft export``, through ``weft_export_*``), the outline, the seam allowance and the
boundary report.

The drawings are those of ``weft export`` byte for byte: cut line (the seam-allowance
offset, or the outline), sew line, grain line, isolines and labels; DXF with named layers
(``CUT_LINE``, ``SEW_LINE``, ``GRAIN_LINE``, ``ISOLINES_U``, ``ISOLINES_V``, ``LABELS``), the
AAMA/ASTM D6673 layers (1, 7, 8, 14) or the OpenSCAD cut line. Coordinates are ``scale`` x
uv (default 1 drawing unit per uv unit). Files are written by :func:`write_file`.
"""

from __future__ import annotations

import os
import secrets
import stat
from collections import defaultdict
from ctypes import byref, c_double, c_size_t, c_uint32, create_string_buffer
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from . import _lib
from ._errors import Status, WeftError
from ._util import PathLike, as_f64, as_u32
from .mesh import Mesh

_UNITS = {"mm": 0, "cm": 1, "in": 2}
_DXF_FLAVORS = {"plain": 0, "astm": 1, "openscad": 2}
_SVG_FLAVORS = {"plain": 0, "cad": 1}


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


def _mesh(positions: Any, triangles: Any) -> Mesh:
    return Mesh(positions, triangles)


def _text(fname: str, *args: Any) -> str:
    """The text a ``weft_export_*_to_buffer`` call writes, sized by its ``_count`` function
    (the same name with ``_count`` for ``_to_buffer``; it runs the writer, which is
    deterministic, so the fill writes exactly that many bytes)."""
    needed = c_size_t(0)
    _lib.call(fname.replace("_to_buffer", "_count"), *args, byref(needed))
    buf = create_string_buffer(needed.value)
    _lib.call(fname, *args, buf, needed.value)
    return buf.raw[: needed.value - 1].decode("utf-8")


def _choice(value: str, table: Dict[str, int], what: str) -> int:
    if value not in table:
        raise WeftError(Status.INVALID_ARGUMENT, f"{what}: {value!r} is not one of {', '.join(map(repr, table))}")
    return table[value]


def write_obj(path: PathLike, positions: Any, triangles: Any, uv: Any) -> None:
    """Write ``v`` = positions, ``vt`` = uv (one per vertex), ``f a/a b/b c/c`` (shortest
    round-trip floats) as ``weft flatten -o`` does (``weft_export_obj_uv``), atomically
    (:func:`write_file`)."""
    w = as_f64(uv, 2, "uv")
    mesh = _mesh(positions, triangles)
    text = _text("weft_export_obj_uv_to_buffer", mesh._handle, _lib.ptr(w, c_double), w.shape[0])
    write_file(path, [text], encoding="ascii")


def outline(mesh: Any, uv: Any) -> Tuple[np.ndarray, np.ndarray]:
    """The boundary loop of the flattening ``uv`` (n x 2) of ``mesh`` (a :class:`weft.Mesh`),
    counter-clockwise in uv: its vertex indices (k, uint32) and uv points (k x 2)
    (``weft_outline_uv``). Raises ``NOT_DISK`` without exactly one boundary loop."""
    w = as_f64(uv, 2, "uv")
    needed = c_size_t(0)
    _lib.call("weft_outline_uv_count", mesh._handle, _lib.ptr(w, c_double), w.shape[0], byref(needed))
    k = needed.value
    vertices = np.empty(k, dtype=np.uint32)
    points = np.empty((k, 2), dtype=np.float64)
    _lib.call("weft_outline_uv", mesh._handle, _lib.ptr(w, c_double), w.shape[0],
              _lib.ptr(vertices, c_uint32), _lib.ptr(points, c_double), k)
    return vertices, points


def seam_allowance(mesh: Any, uv: Any, distance: float, max_angle_deg: float = 0.0) -> np.ndarray:
    """The outline of the flattening offset outward by ``distance`` with round corners
    (``weft_seam_allowance_uv``): rows (x, y, bulge), counter-clockwise, closed (a bulge b != 0
    is a circular arc to the next row with b = tan(sweep / 4)). ``max_angle_deg`` > 0 splits
    the arcs into points at most that angle apart (all bulges 0)."""
    w = as_f64(uv, 2, "uv")
    args = (mesh._handle, _lib.ptr(w, c_double), w.shape[0], float(distance), float(max_angle_deg))
    needed = c_size_t(0)
    _lib.call("weft_seam_allowance_uv_count", *args, byref(needed))
    out = np.empty((needed.value, 3), dtype=np.float64)
    _lib.call("weft_seam_allowance_uv", *args, _lib.ptr(out, c_double), needed.value)
    return out


def boundary_segment(mesh: Any, uv: Any, from_vertex: int, to_vertex: int) -> Dict[str, Any]:
    """The boundary stretch of the flattening from ``from_vertex`` to ``to_vertex`` along the
    outline (counter-clockwise in uv; equal vertices: the whole loop), as
    ``{"length_3d", "length_uv", "edge_count"}`` (``weft_boundary_segment_uv``): for checking
    seam lengths. Raises ``INVALID_ARGUMENT`` naming a vertex that is not on the boundary."""
    w = as_f64(uv, 2, "uv")
    r = _lib.BoundarySegmentReport()
    _lib.call("weft_boundary_segment_uv", mesh._handle, _lib.ptr(w, c_double), w.shape[0],
              int(from_vertex), int(to_vertex), byref(r))
    return {"length_3d": r.length_3d, "length_uv": r.length_uv, "edge_count": int(r.edge_count)}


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
    """A pattern piece in uv: outline loops, grain line and isolines (all ``k x 2``), and the
    flattening it was made from, which the library draws.

    Build it with :meth:`from_flattening`; write it with :meth:`write_dxf` / :meth:`write_svg`
    (or get the text from :meth:`dxf` / :meth:`svg`). The attributes ``seam_allowance``,
    ``isoline_spacing`` and ``isoline_offset`` are the defaults of the writers.

    A Pattern built directly from ``outlines`` (no flattening) is drawn from its first
    outline (triangulated as a fan, a topological disk): the cut line, the seam allowance
    and the library's grain line; the ``isolines_u`` / ``isolines_v`` arrays given then are
    kept as attributes but not drawn (isolines are drawn from a spacing, on a flattening).
    """

    def __init__(self, outlines: Sequence[np.ndarray], grain: np.ndarray,
                 isolines_u: Sequence[np.ndarray] = (), isolines_v: Sequence[np.ndarray] = (),
                 name: str = "PIECE") -> None:
        self.outlines = [np.asarray(o, dtype=np.float64) for o in outlines]
        self.grain = np.asarray(grain, dtype=np.float64)
        self.isolines_u = [np.asarray(o, dtype=np.float64) for o in isolines_u]
        self.isolines_v = [np.asarray(o, dtype=np.float64) for o in isolines_v]
        self.name = name
        #: Cut lines computed elsewhere (closed loops, ``k x 2``), kept for the caller; the
        #: writers draw the library's seam allowance (:attr:`seam_allowance`).
        self.cut_lines: List[np.ndarray] = []
        #: Seam allowance D in uv units the writers draw (None: none).
        self.seam_allowance: Optional[float] = None
        #: Isoline spacing the writers draw (None: none) and the u / v level offsets.
        self.isoline_spacing: Optional[float] = None
        self.isoline_offset: Tuple[float, float] = (0.0, 0.0)
        self._positions: Optional[np.ndarray] = None
        self._triangles: Optional[np.ndarray] = None
        self._uv: Optional[np.ndarray] = None

    @classmethod
    def from_flattening(cls, triangles: Any, uv: Any, isolines: Iterable[Any] = (), name: str = "PIECE",
                        positions: Any = None, seam_allowance: Optional[float] = None,
                        isoline_spacing: Optional[float] = None) -> "Pattern":
        """The piece of a flattening: the boundary loops of ``triangles`` in ``uv``, the grain
        line of the longest loop, and ``isolines`` (:class:`weft.Polyline` objects; a closed
        one gets its first point repeated). The writers draw the isolines at their spacing
        (``isoline_spacing`` overrides it) and ``seam_allowance``. ``positions`` (n x 3, the
        3D surface) is needed for :meth:`boundary_segment` and :meth:`obj`."""
        w = as_f64(uv, 2, "uv")
        t = as_u32(triangles, 3, "triangles")
        outlines = [w[loop] for loop in boundary_loops(t)]
        if not outlines:
            raise WeftError(Status.NOT_DISK, "the mesh has no boundary: nothing to outline")
        iu: List[np.ndarray] = []
        iv: List[np.ndarray] = []
        spacing, offsets = None, [0.0, 0.0]
        for line in isolines:
            pts = line.uv if not line.closed else np.vstack([line.uv, line.uv[:1]])
            (iu if line.axis == "u" else iv).append(pts)
            if getattr(line, "spacing", 0.0) > 0.0:
                spacing = float(line.spacing)
                offsets[0 if line.axis == "u" else 1] = float(line.offset)
        pattern = cls(outlines, grain_line(outlines[0]), iu, iv, name)
        pattern.seam_allowance = seam_allowance
        pattern.isoline_spacing = isoline_spacing if isoline_spacing is not None else spacing
        pattern.isoline_offset = (offsets[0], offsets[1])
        pattern._triangles = t
        pattern._uv = w
        if positions is not None:
            pattern._positions = as_f64(positions, 3, "positions")
        return pattern

    def _source(self) -> Tuple[Any, np.ndarray]:
        """The library mesh and the uv the writers draw."""
        if self._uv is None:
            loop = self.outlines[0]
            k = len(loop)
            tri = np.array([[0, i, i + 1] for i in range(1, k - 1)], dtype=np.uint32).reshape(-1, 3)
            uv = np.ascontiguousarray(loop, dtype=np.float64)
            if polygon_area(uv) < 0:
                tri = tri[:, ::-1].copy()
            pos = np.column_stack([uv, np.zeros(k)])
            return _mesh(pos, tri), uv
        pos = self._positions
        if pos is None:
            pos = np.column_stack([self._uv, np.zeros(len(self._uv))])
        return _mesh(pos, self._triangles), self._uv

    def _options(self, scale: float, units: str, dxf_flavor: str, svg_flavor: str, astm: bool,
                 seam_allowance: Optional[float], isolines: Optional[float], name: Optional[str]) -> Any:
        o = _lib.fn("weft_export_options_default")()
        o.units = _choice(units, _UNITS, "units")
        o.dxf_flavor = _choice(dxf_flavor, _DXF_FLAVORS, "flavor")
        o.svg_flavor = _choice(svg_flavor, _SVG_FLAVORS, "flavor")
        o.scale = float(scale)
        o.astm = bool(astm)
        sa = self.seam_allowance if seam_allowance is None else seam_allowance
        h = self.isoline_spacing if isolines is None else isolines
        o.seam_allowance = float(sa or 0.0)
        o.isoline_spacing = float(h or 0.0)
        o.isoline_offset_u, o.isoline_offset_v = (float(x) for x in self.isoline_offset)
        o.name = (self.name if name is None else name).encode("utf-8")
        return o

    def dxf(self, scale: float = 1.0, units: str = "mm", flavor: str = "plain", astm: bool = False,
            seam_allowance: Optional[float] = None, isolines: Optional[float] = None,
            name: Optional[str] = None) -> str:
        """The DXF text ``weft export --dxf`` writes for this piece (``weft_export_dxf_uv``):
        ``flavor`` "plain" (named layers, R12), "astm" (AAMA/ASTM D6673 layers 1, 7, 8, 14,
        the piece as a block; as ``astm=True``) or "openscad" (the cut line alone, R2000
        LWPOLYLINE); ``units`` "mm", "cm" or "in"; ``seam_allowance`` D and ``isolines``
        spacing in uv units (None: the attributes; 0: none); ``name`` the piece name."""
        mesh, uv = self._source()
        o = self._options(scale, units, flavor, "plain", astm, seam_allowance, isolines, name)
        return _text("weft_export_dxf_uv_to_buffer", mesh._handle, _lib.ptr(uv, c_double), uv.shape[0], byref(o))

    def svg(self, scale: float = 1.0, units: str = "mm", flavor: str = "plain",
            seam_allowance: Optional[float] = None, isolines: Optional[float] = None,
            name: Optional[str] = None) -> str:
        """The SVG text ``weft export --svg`` writes (``weft_export_svg_uv``): ``flavor``
        "plain" (cut, sew and grain lines, isolines, labels) or "cad" (the cut line alone,
        filled); other arguments as :meth:`dxf`."""
        mesh, uv = self._source()
        o = self._options(scale, units, "plain", flavor, False, seam_allowance, isolines, name)
        return _text("weft_export_svg_uv_to_buffer", mesh._handle, _lib.ptr(uv, c_double), uv.shape[0], byref(o))

    def obj(self) -> str:
        """The OBJ text of the flattening (``weft_export_obj_uv``); needs ``positions``."""
        if self._positions is None:
            raise WeftError(Status.INVALID_ARGUMENT, "the pattern has no 3D positions: pass positions= "
                            "to Pattern.from_flattening")
        mesh, uv = self._source()
        return _text("weft_export_obj_uv_to_buffer", mesh._handle, _lib.ptr(uv, c_double), uv.shape[0])

    def boundary_segment(self, from_vertex: int, to_vertex: int) -> Dict[str, Any]:
        """:func:`boundary_segment` of the flattening; needs ``positions``."""
        if self._positions is None:
            raise WeftError(Status.INVALID_ARGUMENT, "the pattern has no 3D positions: pass positions= "
                            "to Pattern.from_flattening")
        mesh, uv = self._source()
        return boundary_segment(mesh, uv, from_vertex, to_vertex)

    @property
    def area(self) -> float:
        """Area of the piece in uv units^2 (outer outline minus holes)."""
        a = [abs(polygon_area(o)) for o in self.outlines]
        return a[0] - sum(a[1:])

    def write_dxf(self, path: PathLike, scale: float = 1.0, units: str = "mm", flavor: str = "plain",
                  astm: bool = False, seam_allowance: Optional[float] = None, isolines: Optional[float] = None,
                  name: Optional[str] = None) -> None:
        """Write :meth:`dxf` to ``path`` (atomically, :func:`write_file`)."""
        write_file(path, [self.dxf(scale, units, flavor, astm, seam_allowance, isolines, name)])

    def write_svg(self, path: PathLike, scale: float = 1.0, units: str = "mm", flavor: str = "plain",
                  seam_allowance: Optional[float] = None, isolines: Optional[float] = None,
                  name: Optional[str] = None) -> None:
        """Write :meth:`svg` to ``path`` (atomically, :func:`write_file`)."""
        write_file(path, [self.svg(scale, units, flavor, seam_allowance, isolines, name)])
