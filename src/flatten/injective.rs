//! Injectivity safeguards of the local–global step: how far a linear motion of the uv
//! can go before a triangle inverts or the outline touches itself.
//!
//! A step moves every vertex along a straight line, uv(t) = uv + t·d, t ≥ 0.
//!
//! - Per face (Smith & Schaefer 2015, "Bijective parameterization with free boundaries",
//!   Sec. 4; also SLIM, Rabinovich et al. 2017): the signed double area of a uv triangle
//!   along the motion is a quadratic in t, det(t) = a t² + b t + c with c > 0 for a face
//!   that starts positive; the face first collapses at its smallest positive root
//!   ([`face_max_step`]). Faces that start collapsed or inverted do not limit the step
//!   (they can only recover), so the number of inverted faces never grows.
//! - Outline (continuous collision detection): two boundary edges that do not cross at
//!   t = 0 can only start crossing after a boundary vertex touches a boundary edge. For a
//!   vertex p(t) and an edge a(t)b(t), contact means cross(b − a, p − a) = 0 (again a
//!   quadratic in t) with p between a and b ([`vertex_edge_contact`]). A uniform grid
//!   over the swept boxes of the boundary edges makes the test O(boundary) per step for
//!   steps that are short against the piece ([`outline_contact`]).
//!
//! A locally injective map of a disk whose outline is a simple closed curve is globally
//! injective, so the two tests together keep the piece cuttable. Shapes: uv and d are
//! `#V by 2`, triangles `#F by 3`, the outline one boundary loop of vertex indices.

use crate::linalg::CHUNK;
use crate::parallel::prelude::*;

/// The fraction of the largest safe step that is taken, t = min(1, 0.8·t_max): the value
/// of libigl's `flip_avoiding_line_search`, SLIM's reference implementation. Any factor
/// below 1 keeps every face strictly positive; 0.8 leaves room for rounding and still
/// covers most of the way to the barrier.
pub const STEP_FRACTION: f64 = 0.8;

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// The real roots of a t² + b t + c in ascending order (none, one or two), computed
/// without cancellation; a = 0 is the linear case.
fn quadratic_roots(a: f64, b: f64, c: f64) -> ([f64; 2], usize) {
    if a == 0.0 {
        if b == 0.0 {
            return ([0.0; 2], 0);
        }
        return ([-c / b, 0.0], 1);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return ([0.0; 2], 0);
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    if q == 0.0 {
        // b = 0 and c = 0: a double root at 0.
        return ([0.0, 0.0], 2);
    }
    let (r1, r2) = (q / a, c / q);
    if r1 <= r2 {
        ([r1, r2], 2)
    } else {
        ([r2, r1], 2)
    }
}

/// The largest t such that the uv triangle `p` moved by `d` (per corner) keeps a positive
/// signed area on [0, t): its smallest positive root, or infinity. A triangle that starts
/// with area ≤ 0 does not limit the step (infinity).
pub fn face_max_step(p: [[f64; 2]; 3], d: [[f64; 2]; 3]) -> f64 {
    match signed_area_polynomial(p, d) {
        Some([a, b, c]) => smallest_positive_root(a, b, c),
        None => f64::INFINITY,
    }
}

/// Twice the signed area of triangle `p + t d` as a t² + b t + c, `[a, b, c]`; None when
/// the triangle starts with area ≤ 0 (or NaN), which does not limit the step.
fn signed_area_polynomial(p: [[f64; 2]; 3], d: [[f64; 2]; 3]) -> Option<[f64; 3]> {
    let (e1, e2) = (sub(p[1], p[0]), sub(p[2], p[0]));
    let (f1, f2) = (sub(d[1], d[0]), sub(d[2], d[0]));
    let c = cross(e1, e2);
    if c.is_nan() || c <= 0.0 {
        return None;
    }
    Some([cross(f1, f2), cross(e1, f2) + cross(f1, e2), c])
}

/// The smallest positive root of a t² + b t + c, or infinity.
fn smallest_positive_root(a: f64, b: f64, c: f64) -> f64 {
    let (roots, n) = quadratic_roots(a, b, c);
    roots[..n]
        .iter()
        .copied()
        .filter(|&t| t > 0.0)
        .fold(f64::INFINITY, f64::min)
}

/// [`face_max_step`] where it may be below `horizon`; infinity for a triangle whose signed
/// area provably stays positive on [0, horizon], without solving the quadratic.
///
/// On [0, T] the quadratic a t² + b t + c is at least c + T·min(b, 0) + T²·min(a, 0). When
/// that bound exceeds a relative margin of the terms' magnitudes (far above their
/// rounding), the polynomial has no root in [0, T], and neither has the computed one: the
/// stable root formula of [`quadratic_roots`] gives each root the sign its coefficients'
/// signs imply (no cancellation), and moves a root by a relative rounding amount, so a
/// root it returns would lie in [0, T(1 + 1e-9)] only if the polynomial came within
/// rounding of zero there. Hence the smallest value over any set of faces equals the
/// smallest [`face_max_step`] whenever that is below `horizon` (up to rounding at the
/// horizon itself), and is at least about `horizon` otherwise. Most faces of a step far
/// from collapse take the cheap branch: no square root, no division.
pub(crate) fn face_max_step_within(p: [[f64; 2]; 3], d: [[f64; 2]; 3], horizon: f64) -> f64 {
    let Some([a, b, c]) = signed_area_polynomial(p, d) else {
        return f64::INFINITY;
    };
    let (tb, ta) = (horizon * b, horizon * horizon * a);
    let lower = c + tb.min(0.0) + ta.min(0.0);
    // NaN (a non-finite motion or horizon) fails the test and takes the exact path.
    if lower > PROVABLY_POSITIVE * (c + tb.abs() + ta.abs()) {
        return f64::INFINITY;
    }
    smallest_positive_root(a, b, c)
}

/// The relative margin of [`face_max_step_within`]'s lower bound: ten million times the
/// rounding of its few operations.
const PROVABLY_POSITIVE: f64 = 1e-9;

/// How far the line search's face test looks, in units of the candidate step: its result
/// matters only below 1 / [`STEP_FRACTION`] (beyond, the step is 1 and the outline test's
/// horizon 1 / STEP_FRACTION either way), and twice that leaves the rounding at the
/// horizon far from where it could matter.
pub(crate) const FACE_HORIZON: f64 = 2.0 / STEP_FRACTION;

/// The smallest face max step over all faces for the motion `to − from`, in parallel over
/// fixed chunks (a minimum is exact in any order, so the result is the same for any
/// thread count).
pub fn faces_max_step(triangles: &[[u32; 3]], from: &[[f64; 2]], to: &[[f64; 2]]) -> f64 {
    faces_max_step_and_width(triangles, from, to, f64::INFINITY).0
}

/// [`faces_max_step`] (exact below `horizon`, see [`face_max_step_within`]) and, from the
/// same pass, the squared smallest width (least altitude, 2·area / longest edge) of the uv
/// triangles at `from`, 0 when one of them is not positive: the separation of the step
/// certificate (see `step_bound`).
pub(crate) fn faces_max_step_and_width(
    triangles: &[[u32; 3]],
    from: &[[f64; 2]],
    to: &[[f64; 2]],
    horizon: f64,
) -> (f64, f64) {
    crate::parallel::install(|| {
        triangles
            .par_chunks(CHUNK)
            .map(|chunk| chunk_max_step_and_width(chunk, from, to, horizon))
            .reduce(|| NO_LIMIT, min_pair)
    })
}

/// The (max step, squared width) of no face: the identity of [`min_pair`].
pub(crate) const NO_LIMIT: (f64, f64) = (f64::INFINITY, f64::INFINITY);

/// The componentwise minimum of two (max step, squared width) pairs: exact in any order,
/// so chunks may be combined in any grouping.
pub(crate) fn min_pair(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0.min(b.0), a.1.min(b.1))
}

/// [`faces_max_step_and_width`] over one chunk of faces, on the calling thread: what the
/// local step's fused pass (`local_step::local_step_and_max_step`) computes per chunk.
pub(crate) fn chunk_max_step_and_width(
    triangles: &[[u32; 3]],
    from: &[[f64; 2]],
    to: &[[f64; 2]],
    horizon: f64,
) -> (f64, f64) {
    let step = |p, d| match horizon.is_finite() {
        true => face_max_step_within(p, d, horizon),
        false => face_max_step(p, d),
    };
    triangles.iter().fold(NO_LIMIT, |m, t| {
        let p = t.map(|v| from[v as usize]);
        let d = t.map(|v| sub(to[v as usize], from[v as usize]));
        min_pair(m, (step(p, d), width_sq(p)))
    })
}

/// The squared width (2·area / longest edge) of the triangle `p`; 0 when its signed area
/// is not positive (or NaN).
fn width_sq(p: [[f64; 2]; 3]) -> f64 {
    let (e1, e2, e3) = (sub(p[1], p[0]), sub(p[2], p[0]), sub(p[2], p[1]));
    let c = cross(e1, e2);
    if c.is_nan() || c <= 0.0 {
        return 0.0;
    }
    let len_sq = |e: [f64; 2]| e[0] * e[0] + e[1] * e[1];
    c * c / len_sq(e1).max(len_sq(e2)).max(len_sq(e3))
}

/// The first t in [0, horizon] at which the point p + t·dp lies on the segment from
/// a + t·da to b + t·db, or infinity. A point that starts on the segment's line outside
/// the segment is not a contact.
pub fn vertex_edge_contact(
    p: [f64; 2],
    dp: [f64; 2],
    a: [f64; 2],
    da: [f64; 2],
    b: [f64; 2],
    db: [f64; 2],
    horizon: f64,
) -> f64 {
    let (q0, dq) = (sub(p, a), sub(dp, da));
    let (e0, de) = (sub(b, a), sub(db, da));
    let c = cross(e0, q0);
    let bb = cross(e0, dq) + cross(de, q0);
    let aa = cross(de, dq);
    let (roots, n) = quadratic_roots(aa, bb, c);
    for &t in &roots[..n] {
        if !(0.0..=horizon).contains(&t) {
            continue;
        }
        let q = [q0[0] + t * dq[0], q0[1] + t * dq[1]];
        let e = [e0[0] + t * de[0], e0[1] + t * de[1]];
        let s = q[0] * e[0] + q[1] * e[1];
        if s >= 0.0 && s <= e[0] * e[0] + e[1] * e[1] {
            return t;
        }
    }
    f64::INFINITY
}

/// A uniform grid over boxes: each box is entered into every cell it overlaps.
pub(crate) struct Grid {
    lo: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    offsets: Vec<u32>,
    items: Vec<u32>,
}

pub(crate) type Box2 = [[f64; 2]; 2];

impl Grid {
    /// About one cell per box, the cell side the mean box extent.
    pub(crate) fn new(boxes: &[Box2]) -> Grid {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut extent = 0.0;
        for b in boxes {
            for k in 0..2 {
                lo[k] = lo[k].min(b[0][k]);
                hi[k] = hi[k].max(b[1][k]);
            }
            extent += (b[1][0] - b[0][0]).max(b[1][1] - b[0][1]);
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        // At least as large as the mean box and at most 2^20 cells.
        let limit = span / 1024.0;
        // Long thin outlines leave most cells of a mean-box grid empty, and allocating and
        // clearing those dominates; at most about two cells per box keeps the grid small.
        let sparse = ((hi[0] - lo[0]) * (hi[1] - lo[1]) / (2 * boxes.len().max(1)) as f64).sqrt();
        // The area overflows for spans near f64::MAX; the other bounds still hold then.
        let sparse = if sparse.is_finite() { sparse } else { 0.0 };
        let mut cell = (extent / boxes.len().max(1) as f64).max(limit).max(sparse);
        if !(cell > 0.0 && cell.is_finite()) {
            cell = 1.0;
        }
        // Clamped before the cast: a span of inf (or one far above the cell) must give the
        // 1024-cell limit, not usize::MAX + 1.
        let dims = [0, 1].map(|k| ((hi[k] - lo[k]) / cell).min(1023.0) as usize + 1);
        let mut grid = Grid {
            lo,
            cell,
            dims,
            offsets: vec![0; dims[0] * dims[1] + 1],
            items: Vec::new(),
        };
        let offsets = &mut grid.offsets;
        for b in boxes {
            cells_of(lo, cell, dims, b, |c| offsets[c + 1] += 1);
        }
        for i in 1..grid.offsets.len() {
            grid.offsets[i] += grid.offsets[i - 1];
        }
        // fill[c + 1] starts at the end of cell c's range.
        let mut fill = grid.offsets.clone();
        grid.items = vec![0; *grid.offsets.last().expect("dims > 0") as usize];
        // Each cell's range is filled from its end, boxes in reverse, so each cell
        // lists its boxes in ascending order.
        let items = &mut grid.items;
        for (i, b) in boxes.iter().enumerate().rev() {
            cells_of(lo, cell, dims, b, |c| {
                fill[c + 1] -= 1;
                items[fill[c + 1] as usize] = i as u32;
            });
        }
        grid
    }

    pub(crate) fn for_cells(&self, b: &Box2, f: impl FnMut(usize)) {
        cells_of(self.lo, self.cell, self.dims, b, f)
    }

    pub(crate) fn cell_items(&self, c: usize) -> &[u32] {
        &self.items[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }
}

fn cells_of(lo: [f64; 2], cell: f64, dims: [usize; 2], b: &Box2, mut f: impl FnMut(usize)) {
    let index = |x: f64, k: usize| (((x - lo[k]) / cell).max(0.0) as usize).min(dims[k] - 1);
    let (i0, i1) = (index(b[0][0], 0), index(b[1][0], 0));
    let (j0, j1) = (index(b[0][1], 1), index(b[1][1], 1));
    for j in j0..=j1 {
        for i in i0..=i1 {
            f(j * dims[0] + i);
        }
    }
}

fn swept_box(points: &[[f64; 2]], margin: f64) -> Box2 {
    let mut b = [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]];
    for p in points {
        for k in 0..2 {
            b[0][k] = b[0][k].min(p[k] - margin);
            b[1][k] = b[1][k].max(p[k] + margin);
        }
    }
    b
}

fn overlap(a: &Box2, b: &Box2) -> bool {
    (0..2).all(|k| a[0][k] <= b[1][k] && b[0][k] <= a[1][k])
}

/// The first t in [0, horizon] at which a vertex of the closed `outline` touches an edge
/// of it that it is not an end of, for the motion uv + t·(to − uv); infinity when none.
/// Deterministic: the earliest contact over all pairs, found through a grid over the
/// swept boxes of the edges.
pub fn outline_contact(outline: &[u32], uv: &[[f64; 2]], to: &[[f64; 2]], horizon: f64) -> f64 {
    contact_and_clearance(outline, uv, to, horizon, false).0
}

/// [`outline_contact`] and, from the same pass, the squared smallest distance at `uv`
/// between a vertex of the outline and an edge it is not an end of, capped at the squared
/// mean outline edge length: the separation of the step certificate (see `step_bound`).
/// The contact is the same, bit for bit: the pairs searched for the clearance only add
/// pairs whose swept boxes do not meet.
pub(crate) fn outline_contact_and_clearance(
    outline: &[u32],
    uv: &[[f64; 2]],
    to: &[[f64; 2]],
    horizon: f64,
) -> (f64, f64) {
    contact_and_clearance(outline, uv, to, horizon, true)
}

fn point_segment_distance_sq(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (q, e) = (sub(p, a), sub(b, a));
    let ee = e[0] * e[0] + e[1] * e[1];
    let s = if ee > 0.0 {
        ((q[0] * e[0] + q[1] * e[1]) / ee).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let r = [q[0] - s * e[0], q[1] - s * e[1]];
    r[0] * r[0] + r[1] * r[1]
}

fn contact_and_clearance(
    outline: &[u32],
    uv: &[[f64; 2]],
    to: &[[f64; 2]],
    horizon: f64,
    clearance: bool,
) -> (f64, f64) {
    let n = outline.len();
    if n < 3 {
        return (f64::INFINITY, 0.0);
    }
    let at = |v: u32, t: f64| {
        let (p, q) = (uv[v as usize], to[v as usize]);
        [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
    };
    let motion = |v: u32| sub(to[v as usize], uv[v as usize]);
    let edge_boxes: Vec<Box2> = (0..n)
        .map(|i| {
            let (a, b) = (outline[i], outline[(i + 1) % n]);
            swept_box(
                &[
                    uv[a as usize],
                    uv[b as usize],
                    at(a, horizon),
                    at(b, horizon),
                ],
                0.0,
            )
        })
        .collect();
    // The clearance is searched within one mean edge length: a vertex is never farther
    // than its own edges' length from the edge after next, so the cap rarely binds.
    let radius = match clearance {
        true => {
            (0..n)
                .map(|i| {
                    let d = sub(uv[outline[(i + 1) % n] as usize], uv[outline[i] as usize]);
                    (d[0] * d[0] + d[1] * d[1]).sqrt()
                })
                .sum::<f64>()
                / n as f64
        }
        false => 0.0,
    };
    let mut clear_sq = radius * radius;
    let grid = Grid::new(&edge_boxes);
    let mut first = f64::INFINITY;
    let mut seen: Vec<u32> = Vec::new();
    for i in 0..n {
        let v = outline[i];
        let vbox = swept_box(&[uv[v as usize], at(v, horizon)], 0.0);
        let query = match clearance {
            true => swept_box(&[uv[v as usize], at(v, horizon)], radius),
            false => vbox,
        };
        seen.clear();
        grid.for_cells(&query, |c| seen.extend_from_slice(grid.cell_items(c)));
        seen.sort_unstable();
        seen.dedup();
        for &e in &seen {
            let e = e as usize;
            // The two edges v is an end of.
            if e == i || (e + 1) % n == i {
                continue;
            }
            let (a, b) = (outline[e], outline[(e + 1) % n]);
            if clearance {
                let d = point_segment_distance_sq(uv[v as usize], uv[a as usize], uv[b as usize]);
                // A NaN, once met, is kept: it certifies nothing.
                if !clear_sq.is_nan() && (d.is_nan() || d < clear_sq) {
                    clear_sq = d;
                }
            }
            if !overlap(&vbox, &edge_boxes[e]) {
                continue;
            }
            let t = vertex_edge_contact(
                uv[v as usize],
                motion(v),
                uv[a as usize],
                motion(a),
                uv[b as usize],
                motion(b),
                first.min(horizon),
            );
            first = first.min(t);
        }
    }
    (first, clear_sq)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::SplitMix64;

    /// Random triangles and motions, from tiny to collapsing many times over, including
    /// near-double roots and roots just past the horizon: the bounded test returns the
    /// exact step wherever that is below the horizon, and never a value well below the
    /// horizon where the exact step is not.
    #[test]
    fn face_max_step_within_is_exact_below_the_horizon() {
        let mut rng = SplitMix64::new(21);
        let horizon = FACE_HORIZON;
        let (mut below, mut skipped) = (0, 0);
        for round in 0..20_000 {
            let scale = 10f64.powf(-3.0 + 4.0 * rng.next_f64());
            let p: [[f64; 2]; 3] = std::array::from_fn(|_| [rng.symmetric(), rng.symmetric()]);
            let mut d: [[f64; 2]; 3] =
                std::array::from_fn(|_| [scale * rng.symmetric(), scale * rng.symmetric()]);
            if round % 4 == 0 {
                // The apex moves onto the opposite edge's line at a time near the horizon.
                let t0 = horizon * (0.9 + 0.2 * rng.next_f64());
                let (e, q) = (sub(p[1], p[0]), sub(p[2], p[0]));
                let len_sq = e[0] * e[0] + e[1] * e[1];
                let s = (q[0] * e[0] + q[1] * e[1]) / len_sq;
                let foot = [p[0][0] + s * e[0], p[0][1] + s * e[1]];
                d = [[0.0; 2], [0.0; 2], [(foot[0] - p[2][0]) / t0, (foot[1] - p[2][1]) / t0]];
            }
            let exact = face_max_step(p, d);
            let within = face_max_step_within(p, d, horizon);
            if exact < horizon {
                below += 1;
                assert_eq!(within.to_bits(), exact.to_bits(), "round {round}");
            } else {
                assert!(within >= horizon * (1.0 - 1e-9), "round {round}: {within}");
                skipped += usize::from(within == f64::INFINITY && exact.is_finite());
            }
        }
        // Both branches are exercised: collapses before the horizon, and collapses after it
        // that the bound dismisses without solving.
        assert!(below > 1000 && skipped > 1000, "{below} / {skipped}");
        // Non-finite motion: the exact path, which limits nothing here.
        let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let d = [[f64::NAN, 0.0], [0.0; 2], [0.0; 2]];
        assert_eq!(face_max_step_within(p, d, horizon), face_max_step(p, d));
    }
}
