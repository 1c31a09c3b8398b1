//! The checks a garment passes before it is solved. Every refusal is `InvalidArgument`
//! naming what is wrong: the seam (its name), the side and the piece, and the vertex (also
//! as `Error::vertex`).
//!
//! - at least one piece; names non-empty, unique and usable as a file name (no path
//!   separator, no leading dot, no control character), since the CLI writes `NAME.obj`;
//! - shrinkage percentages finite and in (−100, 100) (see [`super::shrinkage`]); a grain
//!   direction finite and non-zero;
//! - per seam side: the piece exists, at least two vertices, every vertex in range, no
//!   vertex twice (but the last may equal the first: a closed seam), consecutive vertices
//!   joined by a boundary edge of the mesh (a seam is sewn along a cut edge);
//! - no edge claimed twice, by two seams or by both sides of one;
//! - with `match_points`, both sides have the same number of vertices;
//! - the two sides' 3-D lengths within a factor 1.5 of each other (sides that far apart
//!   are a wrong vertex path, not ease: forcing them to one uv length would wreck both
//!   pieces). Sides closer than that are accepted: a longer side is often intended (a
//!   sleeve cap is eased into its armhole by a few per cent), and the solve sews both to
//!   one uv length, the longer side's fabric taking up the difference. The seam report
//!   gives both 3-D lengths (`length_3d_a`, `length_3d_b`) so that a program can tell
//!   ease from a mistake; `weft garment` prints a note for sides more than 1 % apart.

use super::{Garment, Seam, SeamSide};
use crate::error::{Error, Result};
use crate::geometry::{norm3, sub3};
use crate::mesh::Mesh;
use std::collections::HashMap;

/// The largest ratio of the two sides' 3-D lengths a seam may have.
pub const MAX_SIDE_RATIO: f64 = 1.5;

/// Checks `garment` (see the module docs).
pub fn validate(garment: &Garment) -> Result<()> {
    if garment.pieces.is_empty() {
        return Err(Error::invalid_argument("the garment has no pieces"));
    }
    check_shrinkage("the garment", garment.shrinkage)?;
    let mut names: HashMap<&str, usize> = HashMap::new();
    for (k, piece) in garment.pieces.iter().enumerate() {
        check_name(&piece.name, k)?;
        if let Some(first) = names.insert(piece.name.as_str(), k) {
            return Err(Error::invalid_argument(format!(
                "pieces {first} and {k} are both called {:?}: piece names must be unique",
                piece.name
            )));
        }
        if let Some(s) = piece.shrinkage {
            check_shrinkage(&format!("piece {:?}", piece.name), s)?;
        }
        if let Some(g) = piece.grain {
            let d = g.direction;
            if !d.iter().all(|x| x.is_finite()) || norm3(d) == 0.0 {
                return Err(Error::invalid_argument(format!(
                    "piece {:?}: the grain direction {d:?} is zero or not finite",
                    piece.name
                )));
            }
        }
    }
    let edge_faces: Vec<HashMap<[u32; 2], u32>> = garment
        .pieces
        .iter()
        .map(|p| edge_face_counts(&p.mesh))
        .collect();
    let mut claimed: HashMap<(usize, [u32; 2]), (usize, &str)> = HashMap::new();
    for (s, seam) in garment.seams.iter().enumerate() {
        for (label, side) in [("a", &seam.a), ("b", &seam.b)] {
            check_side(garment, seam, label, side, &edge_faces)?;
            for e in side.vertices.windows(2) {
                let key = (side.piece, [e[0].min(e[1]), e[0].max(e[1])]);
                if let Some((other, other_label)) = claimed.insert(key, (s, label)) {
                    return Err(Error::invalid_argument(format!(
                        "seam {:?} side {label} (piece {:?}) claims the edge {}–{}, which \
                         seam {:?} side {other_label} already claims: an edge is sewn once",
                        seam.name,
                        garment.pieces[side.piece].name,
                        e[0],
                        e[1],
                        garment.seams[other].name
                    ))
                    .at_vertex(e[0]));
                }
            }
        }
        if seam.match_points && seam.a.vertices.len() != seam.b.vertices.len() {
            return Err(Error::invalid_argument(format!(
                "seam {:?} matches points, but side a (piece {:?}) has {} vertices and side \
                 b (piece {:?}) {}: matched sides need equal counts",
                seam.name,
                garment.pieces[seam.a.piece].name,
                seam.a.vertices.len(),
                garment.pieces[seam.b.piece].name,
                seam.b.vertices.len()
            )));
        }
        let la = side_length_3d(&garment.pieces[seam.a.piece].mesh, &seam.a.vertices);
        let lb = side_length_3d(&garment.pieces[seam.b.piece].mesh, &seam.b.vertices);
        if la.max(lb) > MAX_SIDE_RATIO * la.min(lb) {
            return Err(Error::invalid_argument(format!(
                "seam {:?}: side a (piece {:?}, vertices {}…{}) is {la:.6} long in 3-D, side \
                 b (piece {:?}, vertices {}…{}) {lb:.6}: more than a factor {MAX_SIDE_RATIO} \
                 apart, so the vertex paths cannot be sewn to each other",
                seam.name,
                garment.pieces[seam.a.piece].name,
                seam.a.vertices[0],
                seam.a.vertices[seam.a.vertices.len() - 1],
                garment.pieces[seam.b.piece].name,
                seam.b.vertices[0],
                seam.b.vertices[seam.b.vertices.len() - 1],
            )));
        }
    }
    Ok(())
}

fn check_name(name: &str, k: usize) -> Result<()> {
    let bad = name.trim().is_empty()
        || name.starts_with('.')
        || name
            .chars()
            .any(|c| c == '/' || c == '\\' || c.is_control());
    if bad {
        return Err(Error::invalid_argument(format!(
            "piece {k} is called {name:?}: a piece name must be non-empty and usable as a \
             file name (no '/' or '\\', no leading '.', no control characters)"
        )));
    }
    Ok(())
}

fn check_shrinkage(what: &str, s: [f64; 2]) -> Result<()> {
    for (axis, p) in ["warp", "weft"].iter().zip(s) {
        if !(p.is_finite() && p > -100.0 && p < 100.0) {
            return Err(Error::invalid_argument(format!(
                "{what}: {axis} shrinkage {p} % is out of range: it must be above -100 and \
                 below 100 (a percentage of the cut length)"
            )));
        }
    }
    Ok(())
}

fn check_side(
    garment: &Garment,
    seam: &Seam,
    label: &str,
    side: &SeamSide,
    edge_faces: &[HashMap<[u32; 2], u32>],
) -> Result<()> {
    let Some(piece) = garment.pieces.get(side.piece) else {
        return Err(Error::invalid_argument(format!(
            "seam {:?} side {label} names piece {}, but the garment has {} pieces",
            seam.name,
            side.piece,
            garment.pieces.len()
        )));
    };
    let at = format!("seam {:?} side {label} (piece {:?})", seam.name, piece.name);
    let path = &side.vertices;
    if path.len() < 2 {
        return Err(Error::invalid_argument(format!(
            "{at} has {} vertices: a seam side needs at least two",
            path.len()
        )));
    }
    let n = piece.mesh.vertex_count();
    if let Some(&v) = path.iter().find(|&&v| v as usize >= n) {
        return Err(Error::invalid_argument(format!(
            "{at}: vertex {v} is out of range: the mesh has {n} vertices"
        ))
        .at_vertex(v));
    }
    let closed = path.len() > 3 && path[0] == path[path.len() - 1];
    let open = if closed {
        &path[..path.len() - 1]
    } else {
        &path[..]
    };
    let mut seen = HashMap::new();
    for (k, &v) in open.iter().enumerate() {
        if let Some(first) = seen.insert(v, k) {
            return Err(Error::invalid_argument(format!(
                "{at}: vertex {v} appears twice (positions {first} and {k}): a seam side is \
                 a simple path"
            ))
            .at_vertex(v));
        }
    }
    let faces = &edge_faces[side.piece];
    for (k, e) in path.windows(2).enumerate() {
        let key = [e[0].min(e[1]), e[0].max(e[1])];
        match faces.get(&key) {
            None => {
                return Err(Error::invalid_argument(format!(
                    "{at} is not an edge path: vertices {} and {} (positions {k} and {}) \
                     share no mesh edge",
                    e[0],
                    e[1],
                    k + 1
                ))
                .at_vertex(e[0]))
            }
            Some(&c) if c != 1 => {
                return Err(Error::invalid_argument(format!(
                    "{at}: the edge {}–{} (positions {k} and {}) is inside the piece, not on \
                     its boundary: a seam is sewn along a cut edge",
                    e[0],
                    e[1],
                    k + 1
                ))
                .at_vertex(e[0]))
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// Per undirected edge `[lo, hi]` of `mesh`, the number of faces using it.
fn edge_face_counts(mesh: &Mesh) -> HashMap<[u32; 2], u32> {
    let mut counts = HashMap::with_capacity(3 * mesh.triangle_count());
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *counts.entry([a.min(b), a.max(b)]).or_insert(0) += 1;
        }
    }
    counts
}

/// The 3-D length of a vertex path of `mesh`.
pub fn side_length_3d(mesh: &Mesh, path: &[u32]) -> f64 {
    let p = mesh.positions();
    path.windows(2)
        .map(|e| norm3(sub3(p[e[1] as usize], p[e[0] as usize])))
        .sum()
}
