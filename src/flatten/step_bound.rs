//! A certificate that a linear step of the uv can neither collapse a face nor make the
//! outline touch itself, so that the exact tests of `injective` (the per-face maximal step
//! and the outline collision test) can be skipped where nothing is near collapse or contact.
//!
//! The technique is conservative advancement (Mirtich 1996, "Impulse-based dynamic
//! simulation of rigid body systems"; in the additive form of Li et al. 2021,
//! "Codimensional incremental potential contact", Sec. 5: a distance shrinks by at most the
//! sum of the two sides' displacements). Both exact tests measure against a *reference*
//! uv r, the last uv at which they ran, a separation:
//!
//! - faces: the smallest width (least altitude, 2·area / longest edge) w of the reference's
//!   uv triangles, all of which must be positive. If every corner stays within ρ of its
//!   reference position, a collapsed triangle (three collinear corners on a line L) would
//!   put the reference triangle inside the strip of half-width ρ about L, so w ≤ 2ρ;
//!   hence 2ρ < w proves that no face collapses, and by continuity none inverts;
//! - outline: the smallest distance L between a vertex of a loop and an edge of it that
//!   the vertex is not an end of (the pairs `outline_contact` tests), capped at a radius.
//!   A point–segment distance is 1-Lipschitz in each of the three points, so moving each
//!   by at most ρ lowers it by at most 2ρ: 2ρ < L proves that no vertex reaches an edge.
//!
//! Along uv + s·(to − uv), s ∈ [0, H], a vertex stays within
//! ρ_v = max(|uv_v − r_v|, |uv_v + H·(to_v − uv_v) − r_v|) of r_v (the norm is convex
//! along the segment, and the path from r to uv is covered by the same bound), so
//! ρ = max_v ρ_v is computed in one pass over the vertices. A factor-two margin (4ρ < w,
//! 4ρ < L) leaves the exact tests' rounding far from the certified region. When the
//! certificate holds, the exact tests would find no root in [0, H]: returning "no limit"
//! gives the same step, bit for bit. When it fails, the exact test runs and its uv becomes
//! the new reference.

use crate::parallel::prelude::*;

use crate::linalg::{CHUNK, SEQUENTIAL_SUM_BELOW};

/// The references and separations of the last exact tests (empty until they ran).
#[derive(Default)]
pub(crate) struct StepBound {
    /// The uv at which the faces were last tested exactly.
    face_reference: Vec<[f64; 2]>,
    /// The squared smallest face width there; 0 when a face was not positive.
    face_width_sq: f64,
    /// Per boundary loop: the loop's uv at its last exact test and the squared clearance.
    loops: Vec<(Vec<[f64; 2]>, f64)>,
}

/// max_k ρ² over the `count` vertices `at(k)` = (vertex, its reference position) (see the
/// module docs). A NaN anywhere gives NaN, which certifies nothing. Below
/// [`SEQUENTIAL_SUM_BELOW`] vertices on the calling thread: the pass is a few flops per
/// vertex, far less than a round trip to the pool, which the certificate would otherwise
/// pay on every candidate step; above it in parallel over fixed chunks (a maximum is
/// exact in any order, so the result is the same for any thread count).
fn drift_sq(
    at: impl Fn(usize) -> (usize, [f64; 2]) + Sync,
    count: usize,
    uv: &[[f64; 2]],
    to: &[[f64; 2]],
    horizon: f64,
) -> f64 {
    let one = |k: usize| {
        let (v, r) = at(k);
        let (p, q) = (uv[v], to[v]);
        let far = [
            p[0] + horizon * (q[0] - p[0]),
            p[1] + horizon * (q[1] - p[1]),
        ];
        let d0 = (p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2);
        let d1 = (far[0] - r[0]).powi(2) + (far[1] - r[1]).powi(2);
        [d0, d1]
    };
    if count < SEQUENTIAL_SUM_BELOW {
        return range_max(0..count, one);
    }
    crate::parallel::install(|| {
        (0..count.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| range_max(c * CHUNK..((c + 1) * CHUNK).min(count), one))
            .reduce(|| 0.0, nan_max)
    })
}

/// The largest of the pairs `one(k)` over `range` (at least 0), NaN when any is: the same
/// value as folding them with [`nan_max`] (a maximum is exact in any order), kept in
/// [`LANES`] running maxima and one NaN flag, so that consecutive vertices do not wait on
/// each other's comparison.
fn range_max(range: std::ops::Range<usize>, one: impl Fn(usize) -> [f64; 2]) -> f64 {
    let mut lanes = [0.0f64; LANES];
    let mut nan = false;
    let mut visit = |lane: &mut f64, k: usize| {
        let [d0, d1] = one(k);
        nan |= d0.is_nan() | d1.is_nan();
        *lane = lane.max(d0).max(d1);
    };
    let full = range.start + (range.len() / LANES) * LANES;
    for k in (range.start..full).step_by(LANES) {
        for (j, lane) in lanes.iter_mut().enumerate() {
            visit(lane, k + j);
        }
    }
    for k in full..range.end {
        visit(&mut lanes[0], k);
    }
    match nan {
        true => f64::NAN,
        false => lanes.into_iter().fold(0.0, f64::max),
    }
}

/// The running maxima of [`range_max`].
const LANES: usize = 4;

/// The maximum, NaN when either is (f64::max drops a NaN): a non-finite motion is never
/// certified.
fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

impl StepBound {
    /// Does the certificate prove that no face of `uv` collapses on uv + s·(to − uv),
    /// s ∈ [0, horizon]?
    pub(crate) fn faces_certified(&self, uv: &[[f64; 2]], to: &[[f64; 2]], horizon: f64) -> bool {
        if self.face_reference.len() != uv.len()
            || self.face_width_sq.is_nan()
            || self.face_width_sq <= 0.0
        {
            return false;
        }
        let reference = &self.face_reference;
        let rho_sq = drift_sq(|v| (v, reference[v]), uv.len(), uv, to, horizon);
        16.0 * rho_sq < self.face_width_sq
    }

    /// Records the exact face test's uv and its squared smallest face width.
    pub(crate) fn set_faces(&mut self, uv: &[[f64; 2]], width_sq: f64) {
        self.face_reference.clear();
        self.face_reference.extend_from_slice(uv);
        self.face_width_sq = width_sq;
    }

    /// Does the certificate prove that no vertex of boundary loop `k` (`outline`) touches
    /// an edge of it on uv + s·(to − uv), s ∈ [0, horizon]?
    pub(crate) fn outline_certified(
        &self,
        k: usize,
        outline: &[u32],
        uv: &[[f64; 2]],
        to: &[[f64; 2]],
        horizon: f64,
    ) -> bool {
        let Some((reference, clearance_sq)) = self.loops.get(k) else {
            return false;
        };
        if reference.len() != outline.len() || clearance_sq.is_nan() || *clearance_sq <= 0.0 {
            return false;
        }
        let at = |i: usize| (outline[i] as usize, reference[i]);
        let rho_sq = drift_sq(at, outline.len(), uv, to, horizon);
        16.0 * rho_sq < *clearance_sq
    }

    /// Records loop `k`'s uv at its exact test and its squared clearance.
    pub(crate) fn set_outline(
        &mut self,
        k: usize,
        outline: &[u32],
        uv: &[[f64; 2]],
        clearance_sq: f64,
    ) {
        if self.loops.len() <= k {
            self.loops.resize_with(k + 1, Default::default);
        }
        let (reference, c) = &mut self.loops[k];
        reference.clear();
        reference.extend(outline.iter().map(|&v| uv[v as usize]));
        *c = clearance_sq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flatten::injective::{
        faces_max_step, faces_max_step_and_width, outline_contact, outline_contact_and_clearance,
    };
    use crate::generate::{plane, SplitMix64};
    use crate::mesh::Topology;

    /// Random motions of a planar grid, from tiny to collapsing: whenever the certificate
    /// holds, the exact tests find nothing on [0, horizon]; and it holds for the small
    /// motions (it is not vacuous) and not for the large ones.
    #[test]
    fn a_certified_step_has_no_collapse_and_no_contact() {
        let (mesh, uv) = plane(12, 9, 1.2, 0.9);
        let topology = Topology::new(&mesh);
        let outline = &topology.boundary_loops[0];
        let triangles = mesh.triangles();
        let horizon = 1.25;
        let mut rng = SplitMix64::new(7);
        let (mut certified, mut refused) = (0, 0);
        for round in 0..400 {
            let mut bound = StepBound::default();
            let (t, width_sq) = faces_max_step_and_width(triangles, &uv, &uv, horizon);
            assert_eq!(t, f64::INFINITY);
            // The grid's cells are 0.1 × 0.1 right triangles: width 0.1 / √2.
            assert!((width_sq - 0.005).abs() < 1e-12, "{width_sq}");
            bound.set_faces(&uv, width_sq);
            let (c, clearance_sq) = outline_contact_and_clearance(outline, &uv, &uv, horizon);
            assert_eq!(c, f64::INFINITY);
            // A corner vertex is 0.1 from the edge after next.
            assert!((clearance_sq - 0.01).abs() < 1e-12, "{clearance_sq}");
            bound.set_outline(0, outline, &uv, clearance_sq);
            // Drifted away from the reference, then a step: amplitudes 1e-4 … 1.
            let amplitude = 10f64.powf(-4.0 + 4.0 * (round as f64 / 400.0));
            let mut moved = |a: f64| -> Vec<[f64; 2]> {
                uv.iter()
                    .map(|p| [p[0] + a * rng.symmetric(), p[1] + a * rng.symmetric()])
                    .collect()
            };
            let from = moved(0.5 * amplitude);
            let to: Vec<[f64; 2]> = moved(amplitude)
                .iter()
                .zip(&from)
                .zip(&uv)
                .map(|((m, f), p)| [f[0] + m[0] - p[0], f[1] + m[1] - p[1]])
                .collect();
            if bound.faces_certified(&from, &to, horizon) {
                certified += 1;
                assert!(
                    faces_max_step(triangles, &from, &to) > horizon,
                    "round {round}"
                );
            } else {
                refused += 1;
            }
            if bound.outline_certified(0, outline, &from, &to, horizon) {
                assert_eq!(
                    outline_contact(outline, &from, &to, horizon),
                    f64::INFINITY,
                    "round {round}"
                );
            }
        }
        assert!(certified > 100 && refused > 100, "{certified} / {refused}");
    }

    /// The clearance variant of the contact test gives the same contact bits.
    #[test]
    fn the_clearance_pass_keeps_the_contact() {
        let (mesh, uv) = plane(10, 10, 1.0, 1.0);
        let topology = Topology::new(&mesh);
        let outline = &topology.boundary_loops[0];
        let mut rng = SplitMix64::new(3);
        let mut contacts = 0;
        for _ in 0..50 {
            let to: Vec<[f64; 2]> = uv
                .iter()
                .map(|p| [p[0] + 0.3 * rng.symmetric(), p[1] + 0.3 * rng.symmetric()])
                .collect();
            let exact = outline_contact(outline, &uv, &to, 1.25);
            let (with, _) = outline_contact_and_clearance(outline, &uv, &to, 1.25);
            assert_eq!(exact.to_bits(), with.to_bits());
            contacts += usize::from(exact.is_finite());
        }
        assert!(contacts > 10, "{contacts}");
    }

    /// The lane maxima give the value of the sequential NaN-keeping fold, for ranges of
    /// every length and start (the tail after the last full group of lanes included).
    #[test]
    fn range_max_is_the_sequential_maximum() {
        let mut rng = SplitMix64::new(11);
        let values: Vec<[f64; 2]> = (0..40)
            .map(|_| [rng.next_f64(), 3.0 * rng.next_f64()])
            .collect();
        for start in 0..9 {
            for end in start..values.len() {
                let fold = (start..end)
                    .map(|k| nan_max(values[k][0], values[k][1]))
                    .fold(0.0, nan_max);
                let lanes = range_max(start..end, |k| values[k]);
                assert_eq!(lanes.to_bits(), fold.to_bits(), "{start}..{end}");
                let mut with_nan = values.clone();
                if end > start {
                    with_nan[end - 1][end % 2] = f64::NAN;
                    assert!(range_max(start..end, |k| with_nan[k]).is_nan());
                }
            }
        }
    }

    /// NaN in the motion certifies nothing; an inverted face disables the face certificate.
    #[test]
    fn nan_and_inverted_faces_certify_nothing() {
        let (mesh, uv) = plane(4, 4, 1.0, 1.0);
        let mut bound = StepBound::default();
        let (_, w) = faces_max_step_and_width(mesh.triangles(), &uv, &uv, 1.25);
        bound.set_faces(&uv, w);
        assert!(bound.faces_certified(&uv, &uv, 1.25));
        let mut to = uv.clone();
        to[5][0] = f64::NAN;
        assert!(!bound.faces_certified(&uv, &to, 1.25));
        let mut flipped = uv.clone();
        flipped[6] = [flipped[6][0] + 10.0, flipped[6][1]];
        let (_, w) = faces_max_step_and_width(mesh.triangles(), &flipped, &flipped, 1.25);
        assert_eq!(w, 0.0);
        bound.set_faces(&flipped, w);
        assert!(!bound.faces_certified(&flipped, &flipped, 1.25));
    }
}
