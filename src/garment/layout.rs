//! The sheet: the cut pieces side by side, and the notches along the seams.
//!
//! Layout: pieces left to right in garment order, each translated so that its bounding
//! box starts where the previous one ended plus a gap (5 % of the tallest piece); the
//! boxes' u-intervals are disjoint, so no two pieces overlap. Rotation is never changed:
//! +u stays the warp (the grain) on every piece.
//!
//! Notches: a short tick into the piece across the seam line at both ends of each seam
//! side and every `spacing` along it (arc length at finished size from the side's first
//! vertex). Both sides get their notches at the same fractions of their length, so the
//! notches of the two sides meet when the seam is sewn.

use super::joint::GarmentSolution;
use super::report::path_length;
use super::{Garment, SeamSide};
use crate::error::Result;
use crate::pattern::{bounds, outline};

/// A notch on a piece's cut uv: the point on the seam line and the unit direction into
/// the piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Notch {
    pub piece: usize,
    pub seam: usize,
    pub at: [f64; 2],
    pub inward: [f64; 2],
}

/// Per piece the translation that puts `uvs` (each piece's uv) side by side.
pub fn sheet_layout(uvs: &[&[[f64; 2]]]) -> Vec<[f64; 2]> {
    let boxes: Vec<([f64; 2], [f64; 2])> = uvs.iter().map(|uv| bounds(uv)).collect();
    let tallest = boxes
        .iter()
        .map(|(lo, hi)| hi[1] - lo[1])
        .fold(0.0, f64::max);
    let gap = 0.05 * tallest;
    let mut x = 0.0;
    boxes
        .iter()
        .map(|(lo, hi)| {
            let shift = [x - lo[0], -lo[1]];
            x += hi[0] - lo[0] + gap;
            shift
        })
        .collect()
}

/// The notches of every seam of a solved garment, `spacing` apart (finished uv units).
pub fn notches(garment: &Garment, solution: &GarmentSolution, spacing: f64) -> Result<Vec<Notch>> {
    let mut out = Vec::new();
    for (s, seam) in garment.seams.iter().enumerate() {
        let finished =
            |side: &SeamSide| path_length(&solution.pieces[side.piece].finished_uv, &side.vertices);
        let length = 0.5 * (finished(&seam.a) + finished(&seam.b));
        let mut fractions = vec![0.0];
        if spacing > 0.0 && length > 0.0 {
            let mut k = 1.0;
            while k * spacing < length * (1.0 - 1e-9) {
                fractions.push(k * spacing / length);
                k += 1.0;
            }
        }
        fractions.push(1.0);
        for side in [&seam.a, &seam.b] {
            let piece = side.piece;
            let uv = &solution.pieces[piece].uv;
            let forward = forward_along_outline(garment, piece, uv)?;
            let total = path_length(uv, &side.vertices);
            for &f in &fractions {
                let (at, edge) = point_at(uv, &side.vertices, f * total);
                let (p, q) = (side.vertices[edge], side.vertices[edge + 1]);
                let d = [
                    uv[q as usize][0] - uv[p as usize][0],
                    uv[q as usize][1] - uv[p as usize][1],
                ];
                let len = d[0].hypot(d[1]).max(f64::MIN_POSITIVE);
                let left = [-d[1] / len, d[0] / len];
                // The outline runs counter-clockwise: the piece is on its left.
                let inward = if forward(p, q) {
                    left
                } else {
                    [-left[0], -left[1]]
                };
                out.push(Notch {
                    piece,
                    seam: s,
                    at,
                    inward,
                });
            }
        }
    }
    Ok(out)
}

/// Whether the boundary edge p → q runs along the counter-clockwise outline of `uv`.
fn forward_along_outline(
    garment: &Garment,
    piece: usize,
    uv: &[[f64; 2]],
) -> Result<impl Fn(u32, u32) -> bool> {
    let o = outline(&garment.pieces[piece].mesh, uv)?;
    let mut position = vec![usize::MAX; uv.len()];
    for (k, &v) in o.vertices.iter().enumerate() {
        position[v as usize] = k;
    }
    let count = o.vertices.len();
    Ok(move |p: u32, q: u32| {
        let (a, b) = (position[p as usize], position[q as usize]);
        a != usize::MAX && (a + 1) % count == b
    })
}

/// The point at arc length `s` along a vertex path of `uv`, and the index of its edge.
fn point_at(uv: &[[f64; 2]], path: &[u32], s: f64) -> ([f64; 2], usize) {
    let mut walked = 0.0;
    let last = path.len() - 2;
    for (k, e) in path.windows(2).enumerate() {
        let (a, b) = (uv[e[0] as usize], uv[e[1] as usize]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if walked + len >= s || k == last {
            let t = if len > 0.0 {
                ((s - walked) / len).clamp(0.0, 1.0)
            } else {
                0.0
            };
            return ([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])], k);
        }
        walked += len;
    }
    (uv[path[0] as usize], 0)
}
