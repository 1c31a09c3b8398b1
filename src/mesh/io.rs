//! Reading meshes from Wavefront OBJ (through `tobj`), OFF and STL (both hand-written).
//!
//! Output: a [`Mesh`] with positions `#V by 3` in the file's vertex order and count, including
//! vertices no face uses, and triangles `#F by 3` in file order (polygons fan-triangulated).
//! `read_obj_with_uv` also returns per-vertex uv (`#V by 2`) when every corner of each vertex
//! refers to one and the same `vt`. STL facets become triangles in file order; corners with
//! equal coordinates (0 and -0 alike) are welded into one vertex, numbered and placed as at
//! its first appearance.
//!
//! Text (OBJ, OFF, ASCII STL): a UTF-8 byte-order mark at the start is skipped. Bytes that are
//! not UTF-8 (Latin-1 names from older exporters) are accepted where the reader drops the
//! text anyway: OBJ and OFF comments, OBJ `o`/`g`/`s`/`usemtl`/`mtllib` lines and the ASCII
//! STL `solid`/`endsolid` lines; anywhere else they are an error naming the line.
//!
//! No data of the file is dropped and none is made up: an OFF holding fewer or more vertices
//! or faces than its header claims is refused with both counts; a binary STL must be
//! 84 + 50·n bytes long, and a header count above n (a file cut at a facet boundary) is
//! refused; a count below n (0 from streaming exporters, which cannot seek back to fill it
//! in) is overruled by the n facets the file holds. An ASCII STL must end with `endsolid`
//! (several `solid` blocks are read as one mesh).
//!
//! Why OBJ input is rewritten before `tobj` sees it: `tobj` renumbers vertices per model in
//! first-use order, drops vertices no face uses, starts a new model (with its own vertex
//! numbering) at every `o`/`g`/`usemtl`, and gives errors without line numbers. We therefore
//! (1) drop `o`/`g`/`usemtl`/`mtllib` lines so there is a single model, (2) prepend one
//! synthetic polygon `f 1 2 ... N` so first use equals file order and no vertex is unused,
//! then discard its triangles, and (3) on a `tobj` error rescan the text to name the line.
//! For texts from 256 KiB on, the rewriting pass runs on its own thread and hands its
//! output to `tobj` in chunks (`chunk_pipe`), so the two passes overlap.
//!
//! Vertex lines: `v x y z`, `v x y z r g b` (colours, dropped) and `v x y z w` (a homogeneous
//! weight, non-zero: the point is (x/w, y/w, z/w), tobj's reading).
//!
//! Errors: a missing/unreadable file is `Io` naming the path; anything malformed (bytes that
//! are not text, garbage, truncated lines, bad counts, indices out of range) is
//! `InvalidMesh` naming the line (text) or facet (binary STL), and for the readers given a
//! path, the file. No input makes these functions panic.

use super::{chunk_pipe, Mesh};
use crate::error::{Error, Result};
use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// Reads an OBJ file (see the module docs for vertex order and errors).
pub fn read_obj(path: &Path) -> Result<Mesh> {
    read_obj_with_uv(path).map(|(mesh, _)| mesh)
}

/// Reads OBJ text.
pub fn read_obj_str(text: &str) -> Result<Mesh> {
    read_obj_with_uv_str(text).map(|(mesh, _)| mesh)
}

/// Reads an OBJ file and, when consistent, its per-vertex uv (see [`read_obj_with_uv_str`]).
pub fn read_obj_with_uv(path: &Path) -> Result<(Mesh, Option<Vec<[f64; 2]>>)> {
    read_obj_file(path, read_obj_with_uv_str)
}

/// Reads OBJ text plus per-vertex uv: `Some` when the file has `vt`, every face corner names
/// one, and all corners of each vertex name the same `vt` (as in `f a/a b/b c/c`); vertices
/// no face uses get uv (0, 0). `None` otherwise.
pub fn read_obj_with_uv_str(text: &str) -> Result<(Mesh, Option<Vec<[f64; 2]>>)> {
    let (scan, model) = scan_and_load(without_bom(text))?;
    let model = model?;
    let injected = 3 * injected_triangles(scan.vertex_lines.len());
    if model.positions.len() != 3 * scan.vertex_lines.len() || model.indices.len() < injected {
        return Err(Error::invalid_mesh(format!(
            "OBJ: read {} vertices where the file has {} 'v' lines",
            model.positions.len() / 3,
            scan.vertex_lines.len()
        )));
    }
    let positions: Vec<[f64; 3]> = model
        .positions
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let corners = &model.indices[injected..];
    let triangles: Vec<[u32; 3]> = corners
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let uv = if scan.all_corners_have_vt {
        per_vertex_uv(&model, injected)
    } else {
        None
    };
    let mesh = Mesh::new(positions, triangles).map_err(|e| explain_empty(e, &scan))?;
    Ok((mesh, uv))
}

/// Reads an OBJ whose faces name a `vt` at every corner, splitting each vertex by the
/// `vt`s it is used with: one vertex per distinct (v, vt) pair, in the order of (v, vt).
/// This reads back a piece cut open along seams (`f a/ta b/tb c/tc`, several `vt` per
/// `v`) as the disk it was flattened as; a file with one `vt` per vertex comes back with
/// its referenced vertices in file order. Fails (InvalidMesh) when a corner has no `vt`.
pub fn read_obj_split_by_uv(path: &Path) -> Result<(Mesh, Vec<[f64; 2]>)> {
    read_obj_file(path, read_obj_split_by_uv_str)
}

/// [`read_obj_split_by_uv`] from text.
pub fn read_obj_split_by_uv_str(text: &str) -> Result<(Mesh, Vec<[f64; 2]>)> {
    let (scan, model) = scan_and_load(without_bom(text))?;
    if !scan.all_corners_have_vt {
        return Err(Error::invalid_mesh("OBJ: not every face corner names a vt"));
    }
    let model = model?;
    let injected = 3 * injected_triangles(scan.vertex_lines.len());
    let corners = &model.indices[injected.min(model.indices.len())..];
    let tex = &model.texcoord_indices[injected.min(model.texcoord_indices.len())..];
    let mut pairs: Vec<(u32, u32)> = corners.iter().copied().zip(tex.iter().copied()).collect();
    pairs.sort_unstable();
    pairs.dedup();
    let index = |p: (u32, u32)| {
        pairs
            .binary_search(&p)
            .expect("every corner pair is listed") as u32
    };
    let mut positions = Vec::with_capacity(pairs.len());
    let mut uv = Vec::with_capacity(pairs.len());
    for &(v, t) in &pairs {
        let (v, t) = (v as usize, t as usize);
        let (Some(p), Some(w)) = (
            model.positions.get(3 * v..3 * v + 3),
            model.texcoords.get(2 * t..2 * t + 2),
        ) else {
            return Err(Error::invalid_mesh(format!(
                "OBJ: corner refers to a missing v {} or vt {}",
                v + 1,
                t + 1
            )));
        };
        positions.push([p[0], p[1], p[2]]);
        uv.push([w[0], w[1]]);
    }
    let triangles = corners
        .chunks_exact(3)
        .zip(tex.chunks_exact(3))
        .map(|(c, t)| {
            [
                index((c[0], t[0])),
                index((c[1], t[1])),
                index((c[2], t[2])),
            ]
        })
        .collect();
    let mesh = Mesh::new(positions, triangles).map_err(|e| explain_empty(e, &scan))?;
    Ok((mesh, uv))
}

/// Reads an STL file, ASCII or binary (see the module docs for welding and counts). STL
/// stores single-precision coordinates; they are widened exactly to f64.
pub fn read_stl(path: &Path) -> Result<Mesh> {
    let bytes = read_bytes(path)?;
    read_stl_bytes(&bytes).map_err(|e| prefix_path(e, path))
}

/// [`read_stl`] from the file's bytes.
pub fn read_stl_bytes(bytes: &[u8]) -> Result<Mesh> {
    let mut weld = Welder::default();
    if is_ascii_stl(bytes) {
        read_ascii_stl(&decode_text(bytes, &STL_TEXT)?, &mut weld)?;
    } else {
        read_binary_stl(bytes, &mut weld)?;
    }
    Mesh::new(weld.positions, weld.triangles)
}

/// Reads an OFF file (optional `OFF` header, counts, vertices, polygons; `#` comments).
pub fn read_off(path: &Path) -> Result<Mesh> {
    read_file(path, &OFF_TEXT, read_off_str)
}

/// Reads OFF text; polygons are fan-triangulated, extra per-line values (colours) ignored.
pub fn read_off_str(text: &str) -> Result<Mesh> {
    let mut tokens = Tokens::new(without_bom(text));
    let (nv, nf) = read_off_header(&mut tokens)?;
    let (positions, vertex_lines) = read_off_vertices(&mut tokens, nv)?;
    let triangles = read_off_faces(&mut tokens, nf, nv)?;
    Mesh::new(positions, triangles).map_err(|e| with_vertex_line(e, &vertex_lines))
}

/// Reads an OBJ file's text (decoded as the OBJ readers do) and hands it to `parse`; errors
/// of either name the file.
pub(crate) fn read_obj_file<T>(path: &Path, parse: impl FnOnce(&str) -> Result<T>) -> Result<T> {
    read_file(path, &OBJ_TEXT, parse)
}

// ---------------------------------------------------------------------------------------
// shared helpers

fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::io(format!("cannot read {}: {e}", path.display())))
}

/// The decoded text of the file at `path` handed to `parse`; errors name the file.
fn read_file<T>(path: &Path, free: &FreeText, parse: impl FnOnce(&str) -> Result<T>) -> Result<T> {
    let bytes = read_bytes(path)?;
    decode_text(&bytes, free)
        .and_then(|text| parse(&text))
        .map_err(|e| prefix_path(e, path))
}

const BOM: &str = "\u{feff}";

/// Text without the byte-order mark some editors (Notepad) and exporters put first: it is no
/// blank to `split_whitespace`, so it would hide the first statement.
fn without_bom(text: &str) -> &str {
    text.strip_prefix(BOM).unwrap_or(text)
}

/// The parts of a text format's lines that its reader drops, where bytes that are not
/// UTF-8 do no harm.
struct FreeText {
    /// `#` starts a comment.
    comments: bool,
    /// Lines whose first word is one of these carry a name.
    name_lines: &'static [&'static str],
    /// The above in words, for the error.
    described: &'static str,
}

const OBJ_TEXT: FreeText = FreeText {
    comments: true,
    name_lines: &["o", "g", "s", "usemtl", "mtllib"],
    described: "comments and o/g/s/usemtl/mtllib names",
};
const OFF_TEXT: FreeText = FreeText {
    comments: true,
    name_lines: &[],
    described: "comments",
};
const STL_TEXT: FreeText = FreeText {
    comments: false,
    name_lines: &["solid", "endsolid"],
    described: "the solid name",
};

impl FreeText {
    /// Where the dropped part of `line` begins (its length when none is).
    fn start(&self, line: &[u8]) -> usize {
        let comment = self
            .comments
            .then(|| line.iter().position(|&b| b == b'#'))
            .flatten();
        let first = line
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .unwrap_or(line.len());
        let end = line[first..]
            .iter()
            .position(u8::is_ascii_whitespace)
            .map_or(line.len(), |k| first + k);
        let word = &line[first..end];
        let name = self
            .name_lines
            .iter()
            .any(|key| key.as_bytes() == word)
            .then_some(end);
        comment.into_iter().chain(name).min().unwrap_or(line.len())
    }
}

/// A text file's bytes as text without its byte-order mark. Bytes that are not UTF-8 are
/// replaced (by U+FFFD) where `free` allows them, and an error naming the line elsewhere.
fn decode_text<'a>(bytes: &'a [u8], free: &FreeText) -> Result<Cow<'a, str>> {
    let bytes = bytes.strip_prefix(BOM.as_bytes()).unwrap_or(bytes);
    if let Ok(text) = std::str::from_utf8(bytes) {
        return Ok(Cow::Borrowed(text));
    }
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        if let Err(e) = std::str::from_utf8(line) {
            if e.valid_up_to() < free.start(line) {
                return Err(parse_error(
                    i + 1,
                    format!(
                        "not valid UTF-8 text (other bytes are accepted only in {}; not a mesh \
                         file?)",
                        free.described
                    ),
                ));
            }
        }
    }
    Ok(String::from_utf8_lossy(bytes))
}

fn prefix_path(mut e: Error, path: &Path) -> Error {
    e.message = format!("{}: {}", path.display(), e.message);
    e
}

fn parse_error(line: usize, what: impl std::fmt::Display) -> Error {
    Error::invalid_mesh(format!("line {line}: {what}"))
}

/// Adds the line of the offending vertex to an error from `Mesh::new`.
fn with_vertex_line(mut e: Error, vertex_lines: &[usize]) -> Error {
    if let Some(&line) = e.vertex.and_then(|v| vertex_lines.get(v as usize)) {
        e.message = format!("line {line}: {}", e.message);
    }
    e
}

// ---------------------------------------------------------------------------------------
// OBJ

/// What a first pass over the OBJ text learns, plus the text handed to `tobj`.
struct ObjScan {
    /// Line number of each `v` statement, in order.
    vertex_lines: Vec<usize>,
    /// The OBJ body without `o`/`g`/`usemtl`/`mtllib`, comments and vertex colours.
    body: String,
    all_corners_have_vt: bool,
    /// `vt` and `vn` statements seen so far (relative indices count back from these).
    texcoord_count: usize,
    normal_count: usize,
    /// First line that is no OBJ statement, to explain a file without vertices.
    first_unknown: Option<(usize, String)>,
}

const OBJ_KEYWORDS: &[&str] = &[
    "v",
    "vt",
    "vn",
    "vp",
    "f",
    "l",
    "p",
    "o",
    "g",
    "s",
    "mg",
    "usemtl",
    "mtllib",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
    "call",
    "csh",
    "maplib",
    "usemap",
];

/// The first pass and tobj's parse of its output. From [`PIPE_FROM_BYTES`] on they run side
/// by side (see `chunk_pipe`): the ordering polygon needs the number of vertices up front,
/// which a quick count of `v` lines gives. When that count disagrees with the scan's
/// (blanks other than ASCII ones around a `v`), or no thread can be started, or the text
/// is short, the two passes run one after the other. A scan error comes first; tobj's
/// result is returned as is for the caller to rank.
fn scan_and_load(text: &str) -> Result<(ObjScan, Result<tobj::Mesh>)> {
    if text.len() >= PIPE_FROM_BYTES {
        let expected = count_vertex_statements(text);
        let piped = chunk_pipe::pipe(
            ordering_polygon(expected),
            |sink| scan_obj(text, |body| sink.send(body)),
            |reader| load_with_tobj(reader, text),
        );
        match piped {
            Some((Err(e), _)) => return Err(e),
            Some((Ok(scan), model)) if scan.vertex_lines.len() == expected => {
                return Ok((scan, model))
            }
            _ => {}
        }
    }
    let scan = scan_obj(text, |_| {})?;
    let mut input = ordering_polygon(scan.vertex_lines.len());
    input.push_str(&scan.body);
    let model = load_with_tobj(&mut input.as_bytes(), text);
    Ok((scan, model))
}

/// Texts from this size on are read through `chunk_pipe`; below, a thread costs more than
/// the overlap saves (the fuzzer, which feeds short texts, ran 650 inputs/s with a thread per
/// read and 3.6k/s without).
const PIPE_FROM_BYTES: usize = 4 * chunk_pipe::CHUNK_BYTES;

/// Lines whose first word is `v`, counted with ASCII blanks only (the scan's count, but
/// for other Unicode blanks, for which `scan_and_load` falls back).
fn count_vertex_statements(text: &str) -> usize {
    text.lines()
        .filter(|line| {
            let mut rest = line.bytes().skip_while(u8::is_ascii_whitespace);
            rest.next() == Some(b'v') && rest.next().map_or(true, |b| b.is_ascii_whitespace())
        })
        .count()
}

/// The first pass; `spill` is offered the rewritten body whenever it has grown past
/// `chunk_pipe::CHUNK_BYTES`, and once at the end (a no-op `spill` keeps it whole).
fn scan_obj(text: &str, mut spill: impl FnMut(&mut String)) -> Result<ObjScan> {
    let mut scan = ObjScan {
        vertex_lines: Vec::new(),
        // A streamed body holds one chunk at a time; a collected one the whole text.
        body: String::with_capacity(if text.len() >= PIPE_FROM_BYTES {
            chunk_pipe::CHUNK_BYTES + 256
        } else {
            text.len() + 16
        }),
        all_corners_have_vt: true,
        texcoord_count: 0,
        normal_count: 0,
        first_unknown: None,
    };
    for (i, raw) in text.lines().enumerate() {
        scan_obj_line(i + 1, raw, &mut scan)?;
        if scan.body.len() >= chunk_pipe::CHUNK_BYTES {
            spill(&mut scan.body);
        }
    }
    spill(&mut scan.body);
    Ok(scan)
}

fn scan_obj_line(line_no: usize, raw: &str, scan: &mut ObjScan) -> Result<()> {
    let line = strip_comment(raw);
    let mut words = line.split_whitespace();
    let Some(key) = words.next() else {
        return Ok(());
    };
    match key {
        // These would split tobj's output into separately numbered models.
        "o" | "g" | "usemtl" | "mtllib" => return Ok(()),
        "v" => {
            scan.vertex_lines.push(line_no);
            if words.clone().count() == 6 {
                // x y z r g b: drop the colours, which tobj would require on every vertex.
                scan.body.push('v');
                for w in words.take(3) {
                    scan.body.push(' ');
                    scan.body.push_str(w);
                }
                scan.body.push('\n');
                return Ok(());
            }
        }
        "f" => scan_face(line_no, words, scan)?,
        "vt" => scan.texcoord_count += 1,
        "vn" => scan.normal_count += 1,
        _ if OBJ_KEYWORDS.contains(&key) => {}
        _ => {
            if scan.first_unknown.is_none() {
                let shown: String = key.chars().take(20).collect();
                scan.first_unknown = Some((line_no, shown));
            }
        }
    }
    scan.body.push_str(line);
    scan.body.push('\n');
    Ok(())
}

/// The line up to its first `#`. A byte loop: the lines are short, and the `memchr`
/// searcher behind `str::split(char)` was among the largest costs of the first pass.
fn strip_comment(raw: &str) -> &str {
    match raw.bytes().position(|b| b == b'#') {
        Some(k) => &raw[..k],
        None => raw,
    }
}

/// The `/`-separated parts of a face corner (`v`, `v/vt`, `v//vn`, `v/vt/vn`). A char-array
/// pattern searches with a plain loop rather than `memchr`, for the reason given at
/// `strip_comment`.
fn index_parts(corner: &str) -> impl Iterator<Item = &str> {
    corner.split(['/'])
}

fn scan_face<'a>(
    line_no: usize,
    words: impl Iterator<Item = &'a str>,
    scan: &mut ObjScan,
) -> Result<()> {
    let mut n = 0;
    for w in words {
        n += 1;
        let has_vt = index_parts(w).nth(1).is_some_and(|t| !t.is_empty());
        scan.all_corners_have_vt &= has_vt;
        // tobj multiplies indices without overflow checks and resolves negative (relative)
        // ones by subtraction: refuse absurd positive ones and relative ones reaching back
        // past the first element here.
        let counts = [
            scan.vertex_lines.len(),
            scan.texcoord_count,
            scan.normal_count,
        ];
        for ((kind, count), part) in ["vertex", "texture", "normal"]
            .iter()
            .zip(counts)
            .zip(index_parts(w))
        {
            let Ok(i) = part.parse::<i64>() else { continue };
            if i.unsigned_abs() > u64::from(u32::MAX) || (i < 0 && i.unsigned_abs() > count as u64)
            {
                return Err(parse_error(
                    line_no,
                    format!("{kind} index {part} is out of range"),
                ));
            }
        }
    }
    if n < 3 {
        return Err(parse_error(
            line_no,
            format!("a face needs at least 3 vertices, found {n}"),
        ));
    }
    Ok(())
}

/// Triangles produced by the synthetic ordering polygon (padded to 3 corners when short).
fn injected_triangles(n: usize) -> usize {
    match n {
        0 => 0,
        1..=3 => 1,
        _ => n - 2,
    }
}

/// `f 1 2 ... N` (first use = file order), padded by repeating the last index if N < 3.
fn ordering_polygon(n: usize) -> String {
    if n == 0 {
        return String::new();
    }
    let mut s = String::with_capacity(8 * n + 8);
    s.push('f');
    for i in 1..=n.max(3) {
        // Writing into a String cannot fail.
        let _ = write!(s, " {}", i.min(n));
    }
    s.push('\n');
    s
}

/// tobj's parse of the rewritten input (ordering polygon, then the scan's body); `text` is
/// the original, to name the line of an error.
fn load_with_tobj(input: &mut impl std::io::BufRead, text: &str) -> Result<tobj::Mesh> {
    // tobj's optional `merging`/`reordering` features add fields; keep the default fill.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    // mtllib lines were removed, so the material loader is never called.
    let loaded = tobj::load_obj_buf(input, &options, |_| Err(tobj::LoadError::OpenFileFailed));
    match loaded {
        Ok((models, _)) => Ok(models
            .into_iter()
            .next()
            .map(|m| m.mesh)
            .unwrap_or_default()),
        Err(e) => Err(locate_obj_error(text, e)),
    }
}

/// Per-vertex uv from tobj's per-corner texcoord indices, if each vertex has one.
fn per_vertex_uv(model: &tobj::Mesh, injected: usize) -> Option<Vec<[f64; 2]>> {
    if model.texcoords.is_empty() || model.texcoord_indices.len() != model.indices.len() {
        return None;
    }
    let nv = model.positions.len() / 3;
    let mut tex = vec![u32::MAX; nv];
    for (&v, &t) in model
        .indices
        .iter()
        .zip(&model.texcoord_indices)
        .skip(injected)
    {
        let slot = tex.get_mut(v as usize)?;
        if *slot != u32::MAX && *slot != t {
            return None;
        }
        *slot = t;
    }
    let uv_of = |t: u32| -> Option<[f64; 2]> {
        if t == u32::MAX {
            return Some([0.0; 2]); // an unreferenced vertex: ignored, like the solvers do
        }
        let t = t as usize;
        Some([
            *model.texcoords.get(2 * t)?,
            *model.texcoords.get(2 * t + 1)?,
        ])
    };
    tex.into_iter().map(uv_of).collect()
}

/// An empty result from text that is not OBJ at all is better explained by its first line.
fn explain_empty(e: Error, scan: &ObjScan) -> Error {
    let e = with_vertex_line(e, &scan.vertex_lines);
    match (&scan.first_unknown, scan.vertex_lines.is_empty()) {
        (Some((line, word)), true) => parse_error(
            *line,
            format!("'{word}' is not an OBJ statement, and the file has no vertices"),
        ),
        _ => e,
    }
}

/// Rescans the text for the first line that explains `tobj`'s error.
fn locate_obj_error(text: &str, err: tobj::LoadError) -> Error {
    let totals = count_elements(text);
    let mut seen = [0usize; 3];
    let bounds_error = matches!(
        err,
        tobj::LoadError::FaceVertexOutOfBounds
            | tobj::LoadError::FaceTexCoordOutOfBounds
            | tobj::LoadError::FaceNormalOutOfBounds
    );
    for (i, raw) in text.lines().enumerate() {
        let line = strip_comment(raw);
        if let Some((is_bounds, what)) = check_obj_line(line, &mut seen, &totals) {
            if is_bounds == bounds_error {
                return parse_error(i + 1, what);
            }
        }
    }
    Error::invalid_mesh(format!("OBJ: {err}"))
}

/// Numbers of `v`, `vt`, `vn` statements.
fn count_elements(text: &str) -> [usize; 3] {
    let mut n = [0usize; 3];
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => n[0] += 1,
            Some("vt") => n[1] += 1,
            Some("vn") => n[2] += 1,
            _ => {}
        }
    }
    n
}

/// Mirrors tobj's rules for one line: `Some((is_bounds_error, description))` on a problem.
fn check_obj_line(
    line: &str,
    seen: &mut [usize; 3],
    totals: &[usize; 3],
) -> Option<(bool, String)> {
    let mut words = line.split_whitespace();
    let key = words.next()?;
    let rest: Vec<&str> = words.collect();
    let (slot, need) = match key {
        "v" => (0, 3),
        "vt" => (1, 2),
        "vn" => (2, 3),
        "f" => return check_face_refs(&rest, seen, totals),
        _ => return None,
    };
    seen[slot] += 1;
    check_numbers(key, &rest, need)
}

fn check_numbers(key: &str, rest: &[&str], need: usize) -> Option<(bool, String)> {
    if rest.len() < need {
        let msg = format!(
            "'{key}' needs {need} numbers, found {} (truncated line?)",
            rest.len()
        );
        return Some((false, msg));
    }
    let bad = rest.iter().take(need).find(|w| w.parse::<f64>().is_err());
    if let Some(w) = bad {
        return Some((false, format!("'{key}': '{}' is not a number", shorten(w))));
    }
    if key == "v" && rest.len() == 4 {
        return match rest[3].parse::<f64>() {
            // Matches -0 as well.
            Ok(0.0) => Some((
                false,
                "'v' has w = 0: a homogeneous weight must be non-zero".to_string(),
            )),
            Ok(_) => None,
            Err(_) => Some((
                false,
                format!("'v': the weight w '{}' is not a number", shorten(rest[3])),
            )),
        };
    }
    if key == "v" && (rest.len() == 5 || rest.len() > 6) {
        return Some((
            false,
            format!("'v' has {} values; expected 3, 4 or 6", rest.len()),
        ));
    }
    None
}

fn shorten(w: &str) -> String {
    w.chars().take(20).collect()
}

const ELEMENT_NAMES: [&str; 3] = ["vertex", "texture coordinate", "normal"];

fn check_face_refs(
    rest: &[&str],
    seen: &[usize; 3],
    totals: &[usize; 3],
) -> Option<(bool, String)> {
    for w in rest {
        let parts: Vec<&str> = w.split('/').collect();
        if parts.len() > 3 {
            return Some((false, format!("bad face corner '{}'", shorten(w))));
        }
        for (slot, part) in parts.iter().enumerate() {
            if part.is_empty() {
                if slot == 0 {
                    return Some((true, format!("face corner '{}' has no vertex", shorten(w))));
                }
                continue;
            }
            let Ok(x) = part.parse::<i64>() else {
                return Some((false, format!("bad face corner '{}'", shorten(w))));
            };
            // vt/vn references are ignored by tobj when the file has none of them.
            if slot > 0 && totals[slot] == 0 {
                continue;
            }
            let idx = if x < 0 { seen[slot] as i64 + x } else { x - 1 };
            if idx < 0 || idx >= totals[slot] as i64 {
                let msg = format!(
                    "face refers to {} {x}, but the file has {} of them",
                    ELEMENT_NAMES[slot], totals[slot]
                );
                return Some((true, msg));
            }
        }
    }
    None
}

// ---------------------------------------------------------------------------------------
// OFF

/// Whitespace tokens with their line numbers; `#` starts a comment.
struct Tokens<'a> {
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    current: std::str::SplitWhitespace<'a>,
    line: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Tokens<'a> {
        Tokens {
            lines: text.lines().enumerate(),
            current: "".split_whitespace(),
            line: 0,
        }
    }

    fn next_token(&mut self) -> Option<&'a str> {
        let t = self.peek()?;
        self.current.next();
        Some(t)
    }

    /// The next token without taking it.
    fn peek(&mut self) -> Option<&'a str> {
        loop {
            if let Some(t) = self.current.clone().next() {
                return Some(t);
            }
            let (i, raw) = self.lines.next()?;
            self.line = i + 1;
            self.current = strip_comment(raw).split_whitespace();
        }
    }

    /// Lines holding a token from here to the end (the current one included).
    fn lines_left(&mut self) -> usize {
        let current = usize::from(self.current.clone().next().is_some());
        let rest = (&mut self.lines)
            .filter(|(_, raw)| strip_comment(raw).split_whitespace().next().is_some())
            .count();
        current + rest
    }

    /// Drops what is left of the current line (colours, normals, the edge count).
    fn skip_line(&mut self) {
        self.current = "".split_whitespace();
    }

    /// The next token or an error saying what the truncated file lacks.
    fn expect(&mut self, what: &str) -> Result<&'a str> {
        self.next_token().ok_or_else(|| {
            parse_error(
                self.line.max(1),
                format!("the file ends where {what} was expected (truncated?)"),
            )
        })
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T> {
        let t = self.expect(what)?;
        t.parse().map_err(|_| {
            parse_error(
                self.line,
                format!("expected {what}, found '{}'", shorten(t)),
            )
        })
    }
}

fn read_off_header(tokens: &mut Tokens) -> Result<(usize, usize)> {
    let first = tokens.expect("the OFF header")?;
    let nv_token = if first.ends_with("OFF") {
        if first.contains('4') || first.starts_with('n') {
            return Err(parse_error(
                tokens.line,
                format!("unsupported OFF variant '{}'", shorten(first)),
            ));
        }
        tokens.expect("the vertex count")?
    } else {
        first
    };
    let nv: usize = nv_token.parse().map_err(|_| {
        parse_error(
            tokens.line,
            format!(
                "expected 'OFF' or the vertex count, found '{}'",
                shorten(nv_token)
            ),
        )
    })?;
    let nf: usize = tokens.number("the face count")?;
    if nv > u32::MAX as usize || nf > u32::MAX as usize {
        return Err(parse_error(
            tokens.line,
            format!("counts {nv} vertices / {nf} faces are too large"),
        ));
    }
    tokens.skip_line();
    Ok((nv, nf))
}

/// Positions and the line of each vertex; capacity is bounded by the text so a lying count
/// cannot allocate more than the file could hold.
fn read_off_vertices(tokens: &mut Tokens, nv: usize) -> Result<(Vec<[f64; 3]>, Vec<usize>)> {
    let mut positions = Vec::with_capacity(nv.min(1 << 20));
    let mut lines = Vec::with_capacity(nv.min(1 << 20));
    for v in 0..nv {
        if tokens.peek().is_none() {
            return Err(parse_error(
                tokens.line.max(1),
                format!(
                    "the file ends before vertex {v}: the header claims {nv} vertices, the file \
                     has {v} (truncated?)"
                ),
            ));
        }
        let what = format!("coordinate of vertex {v} (of {nv})");
        let p = [
            tokens.number(&what)?,
            tokens.number(&what)?,
            tokens.number(&what)?,
        ];
        positions.push(p);
        lines.push(tokens.line);
        tokens.skip_line();
    }
    Ok((positions, lines))
}

fn read_off_faces(tokens: &mut Tokens, nf: usize, nv: usize) -> Result<Vec<[u32; 3]>> {
    let mut triangles = Vec::with_capacity(nf.min(1 << 20));
    let mut corners = Vec::new();
    for f in 0..nf {
        if tokens.peek().is_none() {
            return Err(parse_error(
                tokens.line.max(1),
                format!(
                    "the file ends before face {f}: the header claims {nf} faces (and {nv} \
                     vertices), the file has {f} (truncated?)"
                ),
            ));
        }
        let n: usize = tokens.number(&format!("the corner count of face {f} (of {nf})"))?;
        if n < 3 {
            return Err(parse_error(
                tokens.line,
                format!("face {f} has {n} corners; at least 3 needed"),
            ));
        }
        corners.clear();
        for _ in 0..n {
            let i: usize = tokens.number(&format!("a vertex index of face {f}"))?;
            if i >= nv {
                return Err(parse_error(
                    tokens.line,
                    format!("face {f} refers to vertex {i}, but the file has {nv} vertices"),
                ));
            }
            corners.push(i as u32);
        }
        triangles.extend((1..n - 1).map(|k| [corners[0], corners[k], corners[k + 1]]));
        tokens.skip_line();
    }
    if tokens.peek().is_some() {
        let line = tokens.line;
        let found = nf + tokens.lines_left();
        return Err(parse_error(
            line,
            format!(
                "the header claims {nf} faces, but the file has {found} face lines: the rest \
                 would be ignored (is the header's count wrong?)"
            ),
        ));
    }
    Ok(triangles)
}

// ---------------------------------------------------------------------------------------
// STL

/// Binary STL: an 80-byte header, the facet count (u32, little-endian), then 50 bytes per
/// facet: the normal, three corners (f32 x, y, z each, little-endian), 2 attribute bytes.
const STL_HEADER: usize = 84;
const STL_FACET: usize = 50;

/// Facets to an indexed mesh (see the module docs).
#[derive(Default)]
struct Welder {
    index: HashMap<[u32; 3], u32>,
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

impl Welder {
    fn push(&mut self, corners: [[f32; 3]; 3]) -> Result<()> {
        // Vertex ids stay below 3 #F, which this keeps within u32.
        if self.triangles.len() >= (u32::MAX / 3) as usize {
            return Err(Error::invalid_mesh(format!(
                "the mesh is too large (more than {} triangles)",
                self.triangles.len()
            )));
        }
        let triangle = corners.map(|c| {
            // Adding +0 turns -0 into 0: one point, one key. The vertex keeps the
            // coordinates of its first appearance.
            let key = c.map(|x| (x + 0.0).to_bits());
            let next = self.positions.len() as u32;
            *self.index.entry(key).or_insert_with(|| {
                self.positions.push(c.map(f64::from));
                next
            })
        });
        self.triangles.push(triangle);
        Ok(())
    }
}

/// The header's facet count and the whole facets after it.
fn binary_stl_counts(bytes: &[u8]) -> Option<(u64, u64)> {
    let count = bytes.get(80..STL_HEADER)?;
    let claimed = u32::from_le_bytes([count[0], count[1], count[2], count[3]]);
    let held = (bytes.len() - STL_HEADER) / STL_FACET;
    Some((u64::from(claimed), held as u64))
}

/// ASCII when the file begins (after a byte-order mark and blanks) with the word `solid` and
/// has no NUL byte among its first 84. A binary header may begin with `solid` too, but below
/// 2^24 facets the high byte of its count is NUL; and a file whose size is exactly what its
/// count gives is binary whatever its header says.
fn is_ascii_stl(bytes: &[u8]) -> bool {
    let exact = binary_stl_counts(bytes).is_some_and(|(claimed, held)| {
        claimed > 0 && claimed == held && (bytes.len() - STL_HEADER) % STL_FACET == 0
    });
    let text = bytes.strip_prefix(BOM.as_bytes()).unwrap_or(bytes);
    let start = text
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(text.len());
    let solid = text[start..].starts_with(b"solid")
        && text
            .get(start + 5)
            .map_or(true, |b| b.is_ascii_whitespace());
    !exact && solid && !bytes[..bytes.len().min(STL_HEADER)].contains(&0)
}

fn read_binary_stl(bytes: &[u8], weld: &mut Welder) -> Result<()> {
    let size = bytes.len();
    let Some((claimed, held)) = binary_stl_counts(bytes) else {
        return Err(Error::invalid_mesh(format!(
            "STL of {size} bytes: not ASCII (which begins with 'solid') and shorter than the \
             84-byte header of a binary STL"
        )));
    };
    let claimed_size = STL_HEADER as u64 + STL_FACET as u64 * claimed;
    let partial = (size - STL_HEADER) % STL_FACET;
    if partial != 0 {
        return Err(Error::invalid_mesh(format!(
            "binary STL of {size} bytes, not 84 + 50·n: {held} whole facets and {partial} bytes \
             of another (truncated?); the header claims {claimed} facets ({claimed_size} bytes)"
        )));
    }
    if claimed > held {
        return Err(Error::invalid_mesh(format!(
            "binary STL: the header claims {claimed} facets ({claimed_size} bytes), but the file \
             ({size} bytes) holds {held} (truncated?)"
        )));
    }
    for (k, facet) in bytes[STL_HEADER..].chunks_exact(STL_FACET).enumerate() {
        let mut c = [0f32; 9];
        for (x, b) in c.iter_mut().zip(facet[12..48].chunks_exact(4)) {
            *x = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        }
        if let Some(x) = c.iter().find(|x| !x.is_finite()) {
            return Err(Error::invalid_mesh(format!(
                "binary STL: facet {k} has a coordinate that is not finite ({x})"
            ))
            .at_face(k as u32));
        }
        weld.push([[c[0], c[1], c[2]], [c[3], c[4], c[5]], [c[6], c[7], c[8]]])?;
    }
    Ok(())
}

/// The non-blank lines of an ASCII STL as words, and the number of the last one taken.
struct StlLines<'a> {
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    line: usize,
}

impl<'a> StlLines<'a> {
    fn next(&mut self) -> Option<Vec<&'a str>> {
        for (i, raw) in self.lines.by_ref() {
            let words: Vec<&str> = raw.split_whitespace().collect();
            if !words.is_empty() {
                self.line = i + 1;
                return Some(words);
            }
        }
        None
    }

    /// The next line, which must begin with the words of `statement`; the words after them.
    fn expect(&mut self, statement: &str, facet: usize) -> Result<Vec<&'a str>> {
        let Some(words) = self.next() else {
            return Err(parse_error(
                self.line.max(1),
                format!(
                    "the file ends inside facet {facet}, where '{statement}' was expected \
                     (truncated?)"
                ),
            ));
        };
        let want: Vec<&str> = statement.split_whitespace().collect();
        if !words.starts_with(&want) {
            return Err(parse_error(
                self.line,
                format!(
                    "expected '{statement}' in facet {facet}, found '{}'",
                    shorten(&words.join(" "))
                ),
            ));
        }
        Ok(words[want.len()..].to_vec())
    }

    /// The next line, which must be exactly `statement`.
    fn expect_only(&mut self, statement: &str, facet: usize) -> Result<()> {
        let rest = self.expect(statement, facet)?;
        match rest.first() {
            None => Ok(()),
            Some(w) => Err(parse_error(
                self.line,
                format!("'{}' after '{statement}' in facet {facet}", shorten(w)),
            )),
        }
    }

    /// `n` numbers, the words of a `what` statement in facet `facet`.
    fn numbers<const N: usize>(
        &self,
        words: &[&str],
        what: &str,
        facet: usize,
    ) -> Result<[f32; N]> {
        if words.len() != N {
            return Err(parse_error(
                self.line,
                format!(
                    "'{what}' needs {N} numbers, found {} (facet {facet})",
                    words.len()
                ),
            ));
        }
        let mut out = [0f32; N];
        for (x, w) in out.iter_mut().zip(words) {
            *x = w.parse().map_err(|_| {
                parse_error(
                    self.line,
                    format!("'{what}': '{}' is not a number (facet {facet})", shorten(w)),
                )
            })?;
        }
        Ok(out)
    }
}

/// `solid NAME`, then facets (`facet normal` n n n, `outer loop`, three `vertex` x y z,
/// `endloop`, `endfacet`), then `endsolid NAME`; further `solid` blocks may follow.
fn read_ascii_stl(text: &str, weld: &mut Welder) -> Result<()> {
    let mut lines = StlLines {
        lines: without_bom(text).lines().enumerate(),
        line: 0,
    };
    // The `solid` line (`is_ascii_stl` checked it); names are ignored.
    lines.next();
    let mut facets = 0;
    loop {
        let Some(words) = lines.next() else {
            return Err(parse_error(
                lines.line.max(1),
                format!("the file ends after {facets} facets without 'endsolid' (truncated?)"),
            ));
        };
        match words[0] {
            "facet" => {
                weld.push(read_stl_facet(&mut lines, &words, facets)?)?;
                facets += 1;
            }
            "endsolid" => match lines.next() {
                None => return Ok(()),
                Some(next) if next[0] == "solid" => {}
                Some(next) => {
                    return Err(parse_error(
                        lines.line,
                        format!(
                            "expected 'solid' or the end of the file after 'endsolid', found \
                             '{}'",
                            shorten(next[0])
                        ),
                    ))
                }
            },
            other => {
                return Err(parse_error(
                    lines.line,
                    format!(
                        "expected 'facet' or 'endsolid' (after {facets} facets), found '{}'",
                        shorten(other)
                    ),
                ))
            }
        }
    }
}

fn read_stl_facet(lines: &mut StlLines, header: &[&str], k: usize) -> Result<[[f32; 3]; 3]> {
    if header.get(1) != Some(&"normal") {
        return Err(parse_error(
            lines.line,
            format!(
                "expected 'facet normal' (facet {k}), found '{}'",
                shorten(&header.join(" "))
            ),
        ));
    }
    // The normal is not used, but must be there.
    lines.numbers::<3>(&header[2..], "facet normal", k)?;
    lines.expect_only("outer loop", k)?;
    let mut corners = [[0f32; 3]; 3];
    for corner in &mut corners {
        let words = lines.expect("vertex", k)?;
        *corner = lines.numbers(&words, "vertex", k)?;
        if let Some(x) = corner.iter().find(|x| !x.is_finite()) {
            return Err(parse_error(
                lines.line,
                format!("a vertex coordinate of facet {k} is not a finite f32 number ({x})"),
            ));
        }
    }
    lines.expect_only("endloop", k)?;
    lines.expect_only("endfacet", k)?;
    Ok(corners)
}
