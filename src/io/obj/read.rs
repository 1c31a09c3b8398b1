//! The OBJ mesh reader (through `tobj`): positions, triangles and, when consistent, a uv
//! per vertex; or the mesh split by its `vt` (see `crate::io` for the conventions shared
//! by every reader).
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

use crate::error::{Error, Result};
use crate::io::chunk_pipe;
use crate::io::text::{
    parse_error, read_file, shorten, strip_comment, with_vertex_line, without_bom, OBJ_TEXT,
};
use crate::mesh::Mesh;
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

/// Reads an OBJ file's text (decoded as the OBJ readers do) and hands it to `parse`; errors
/// of either name the file.
pub(crate) fn read_obj_file<T>(path: &Path, parse: impl FnOnce(&str) -> Result<T>) -> Result<T> {
    read_file(path, &OBJ_TEXT, parse)
}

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
/// is short, or weft is built without the `parallel` feature (which starts no thread), the
/// two passes run one after the other. A scan error comes first; tobj's
/// result is returned as is for the caller to rank.
fn scan_and_load(text: &str) -> Result<(ObjScan, Result<tobj::Mesh>)> {
    if cfg!(feature = "parallel") && text.len() >= PIPE_FROM_BYTES {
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
