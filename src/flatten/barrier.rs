//! A collapse and outline barrier for the local–global step: a per-face term that grows
//! without bound as a uv triangle collapses, and one per pair of an outline vertex and an
//! outline edge that grows as they meet ([`OutlineBarrier`]), so that the step direction
//! itself turns away from collapse and contact instead of only being cut short by the
//! flip-free line search (which alone stalls on pieces pressed on both, e.g. Octo_cut2
//! from its Tutte start). The solver uses it for runs from the Tutte start when the line
//! search alone stalled.
//!
//! The barrier is the clamped log barrier of Incremental Potential Contact (Li et al.
//! 2020, "Incremental potential contact"), applied to the area ratio d = det B_t of each
//! face: b(d) = −(d − d̂)² ln(d / d̂) for 0 < d < d̂, 0 for d ≥ d̂ (C² at d̂, infinite at
//! 0). The combined energy is
//!
//!   E_c(uv) = Σ_t A_t ‖B_t − Y_t‖² + μ Σ_t A_t b(det B_t),
//!
//! Y_t the local step's target. It enters the prefactored global step as a Sobolev
//! (Laplacian-preconditioned) gradient step, as in the accelerated quadratic proxy
//! (Kovalsky et al. 2016, "Accelerated quadratic proxy for geometric optimization"):
//! the half-gradient of face t's term with respect to B_t is
//! A_t [(B_t − Y_t) + (μ/2) b'(d) cof(B_t)], so the global step with the target
//! Y'_t = Y_t − (μ/2) b'(d) cof(B_t) moves uv by −L⁻¹ ∇E_c / 2, a descent direction of E_c
//! (L, the global step's matrix, is positive definite). With no face below d̂, Y' = Y
//! and the step is the paper's. The quadratic bound that makes the plain step monotone
//! does not hold for the barrier term, so a step is kept only when E_c does not increase
//! (the solver backtracks); the monotone quantity is E_c, with the outline term added
//! (whose half-gradient the global step takes as a per-vertex load).
//!
//! Shapes: `targets` and the face arrays have one entry per face, uv is `#V by 2`.
//! Precondition: every face of uv has d > 0 or does not take part (faces with d ≤ 0
//! get no barrier: the flip-free line search never lets a positive face reach 0).

use super::injective::{Box2, Grid};
use super::stop::{fell_at_most, QUALITY_WINDOW};
use crate::geometry::FaceGeometry;
use crate::linalg::{deterministic_sum, Mat2, CHUNK};
use crate::parallel::prelude::*;

/// The area ratio below which the barrier acts: 1, the smallest area ratio of any
/// Chebyshev Jacobian (unit yarns at angle α span sin α of 3D area per unit of uv area,
/// so det Y(α) = 1 / sin α ≥ 1). The barrier thus never acts on a face at a target of the
/// local step, and acts on every face squeezed below all of them, early enough that the
/// step direction turns before the flip-free line search has to cut it. A narrow barrier
/// (0.1) only saw a face once it was nearly collapsed: Octo_cut2's error_avg then
/// flickered between 0.06 and 1.9 as faces dipped towards collapse, and the run needed
/// about 450 iterations to stay below the authors' error; with this width it stays below
/// it from iteration 16 and falls steadily (docs/notes/2026-12-24-octo-barrier-run.md).
pub const BARRIER_WIDTH: f64 = 1.0;

/// μ, the barrier's weight against the Chebyshev term: equal weight. The barrier of width
/// 1 is (1 − d)² ln(1/d) ≈ the objective's own scale on a squeezed face; a heavier weight
/// (10, 100) held the faces further from collapse but slowed the descent of the
/// Chebyshev term (measured in the note above).
pub const BARRIER_WEIGHT: f64 = 1.0;

/// The barrier run's settled rate: its combined energy fell by at most this fraction over
/// the last [`QUALITY_WINDOW`] iterations (0.5 % per iteration on average; the quality
/// rule's [`QUALITY_DECREASE`](super::stop::QUALITY_DECREASE) is 2 %). The barrier run is
/// the fallback for pieces whose optimum folds, where the plain trajectory creeps: on
/// Octo_cut2 the energy falls by more than 2 % per window until iteration 728, while
/// error_avg goes from 4.3e-2 (iteration 219, where this rate holds) to 1.5e-2, both far
/// below the authors' 0.287; the run ends at the cuttable piece, not at the end of the
/// creep.
pub const BARRIER_RUN_DECREASE: f64 = 0.2;

/// Whether the barrier run's energy history (`energies[0]` its start's, one entry per
/// iteration after it, non-increasing) has settled: a full window of [`QUALITY_WINDOW`]
/// iterations (the run always starts afresh from the Tutte embedding, whose first steps
/// the line search cuts to 1e-4 of their length) in which it fell by at most
/// [`BARRIER_RUN_DECREASE`] of its value: the windowed relative-decrease test of
/// [`objective_settled`](super::stop::objective_settled) at a coarser rate.
pub fn barrier_run_settled(energies: &[f64]) -> bool {
    if energies.len() <= QUALITY_WINDOW {
        return false;
    }
    fell_at_most(energies, QUALITY_WINDOW, BARRIER_RUN_DECREASE)
}

/// b(d) and b'(d) of the clamped log barrier (see the module) of width [`BARRIER_WIDTH`].
pub fn barrier(d: f64) -> (f64, f64) {
    log_barrier(d, BARRIER_WIDTH)
}

/// b(d) and b'(d) of the clamped log barrier of width h.
pub fn log_barrier(d: f64, h: f64) -> (f64, f64) {
    if d >= h || d.is_nan() {
        return (0.0, 0.0);
    }
    if d <= 0.0 {
        return (0.0, 0.0);
    }
    let (r, l) = (d - h, (d / h).ln());
    (-r * r * l, -2.0 * r * l - r * r / d)
}

/// Adds the barrier to the local step's targets of `uv` (Y' of the module, in place) and
/// returns μ Σ A_t b(det B_t), summed in fixed chunks (the same for any thread count).
/// `face_energy` (one entry per face) is scratch for the terms A_t b(det B_t), so that
/// each Jacobian is formed once.
pub fn apply_barrier(
    geometry: &FaceGeometry,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    targets: &mut [Mat2],
    face_energy: &mut [f64],
) -> f64 {
    let area = &geometry.area;
    crate::parallel::install(|| {
        targets
            .par_chunks_mut(CHUNK)
            .zip(face_energy.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, (chunk, energies))| {
                for (k, (y, energy)) in chunk.iter_mut().zip(energies.iter_mut()).enumerate() {
                    let t = c * CHUNK + k;
                    let b = geometry.jacobian(t, &triangles[t], uv);
                    let d = b[0] * b[3] - b[1] * b[2];
                    let (value, slope) = barrier(d);
                    *energy = area[t] * value;
                    if slope != 0.0 {
                        let s = 0.5 * BARRIER_WEIGHT * slope;
                        let cofactor = [b[3], -b[2], -b[1], b[0]];
                        for i in 0..4 {
                            y[i] -= s * cofactor[i];
                        }
                    }
                }
            })
    });
    BARRIER_WEIGHT * deterministic_sum(triangles.len(), |t| face_energy[t])
}

/// The outline barrier (Smith & Schaefer 2015, Sec. 5: a barrier on the distance of every
/// outline vertex to every outline edge it is not next to, zero beyond a width ε): here
/// the same clamped log barrier, κ Σ b_ε(dist(p, ab)), over pairs closer than ε. It enters
/// the global step as a load (its half-gradient) at the outline vertices; the pairs
/// within ε are found through a grid over the edges' boxes grown by ε.
pub struct OutlineBarrier {
    loops: Vec<Vec<u32>>,
    width: f64,
    weight: f64,
}

/// ε as a multiple of the mean 3D length of the outline's edges.
pub const OUTLINE_WIDTH: f64 = 0.5;

/// κ, the outline barrier's weight.
pub const OUTLINE_WEIGHT: f64 = 1.0;

impl OutlineBarrier {
    /// For the boundary `loops` of a mesh with 3D `positions`.
    pub fn new(loops: &[Vec<u32>], positions: &[[f64; 3]]) -> OutlineBarrier {
        let (mut total, mut count) = (0.0, 0usize);
        for outline in loops {
            for i in 0..outline.len() {
                let (a, b) = (
                    positions[outline[i] as usize],
                    positions[outline[(i + 1) % outline.len()] as usize],
                );
                total +=
                    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
                count += 1;
            }
        }
        OutlineBarrier {
            loops: loops.to_vec(),
            width: OUTLINE_WIDTH * total / count.max(1) as f64,
            weight: OUTLINE_WEIGHT,
        }
    }

    /// Calls `f(p, a, b, s, d, n)` for every outline vertex p closer than ε to an outline
    /// edge ab that p is not an end of (see the exception for the next edges): the closest point
    /// a + s (b − a), the distance d > 0 and the unit direction n from it to p. In a fixed
    /// order.
    fn visit(&self, uv: &[[f64; 2]], mut f: impl FnMut(u32, u32, u32, f64, f64, [f64; 2])) {
        let eps = self.width;
        let mut seen: Vec<u32> = Vec::new();
        for outline in &self.loops {
            let n = outline.len();
            if n < 5 {
                continue;
            }
            let boxes: Vec<Box2> = (0..n)
                .map(|i| {
                    let (a, b) = (uv[outline[i] as usize], uv[outline[(i + 1) % n] as usize]);
                    [
                        [a[0].min(b[0]) - eps, a[1].min(b[1]) - eps],
                        [a[0].max(b[0]) + eps, a[1].max(b[1]) + eps],
                    ]
                })
                .collect();
            let grid = Grid::new(&boxes);
            for i in 0..n {
                let p = uv[outline[i] as usize];
                seen.clear();
                grid.for_cells(&[p, p], |c| seen.extend_from_slice(grid.cell_items(c)));
                seen.sort_unstable();
                seen.dedup();
                for &e in &seen {
                    let e = e as usize;
                    // The edges p is an end of; the next ones (i + 1 and i − 2) share a
                    // neighbour of p and count only when p's nearest point on them is
                    // not that shared end: a notch closing at the neighbour.
                    let (after, before) = ((e + n - i) % n, (i + n - e) % n);
                    if after == 0 || before == 1 {
                        continue;
                    }
                    let (ia, ib) = (outline[e], outline[(e + 1) % n]);
                    let (a, b) = (uv[ia as usize], uv[ib as usize]);
                    let ab = [b[0] - a[0], b[1] - a[1]];
                    let ap = [p[0] - a[0], p[1] - a[1]];
                    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
                    let s = if len2 > 0.0 {
                        ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    if (after == 1 && s <= 0.0) || (before == 2 && s >= 1.0) {
                        continue;
                    }
                    let q = [ap[0] - s * ab[0], ap[1] - s * ab[1]];
                    let d = (q[0] * q[0] + q[1] * q[1]).sqrt();
                    if d > 0.0 && d < eps {
                        f(outline[i], ia, ib, s, d, [q[0] / d, q[1] / d]);
                    }
                }
            }
        }
    }

    /// κ Σ b_ε(d) over the pairs closer than ε (the solver uses [`Self::energy_and_load`]).
    #[cfg(test)]
    pub fn energy(&self, uv: &[[f64; 2]]) -> f64 {
        let mut e = 0.0;
        self.visit(uv, |_, _, _, _, d, _| e += log_barrier(d, self.width).0);
        self.weight * e
    }

    /// Writes the half-gradient of the energy (κ Σ b_ε(d)) into `load` (`#V by 2`).
    pub fn load(&self, uv: &[[f64; 2]], load: &mut [[f64; 2]]) {
        self.energy_and_load(uv, load);
    }

    /// [`energy`](Self::energy), writing [`load`](Self::load) into `load` from the same
    /// pass over the pairs.
    pub fn energy_and_load(&self, uv: &[[f64; 2]], load: &mut [[f64; 2]]) -> f64 {
        load.iter_mut().for_each(|l| *l = [0.0; 2]);
        let mut e = 0.0;
        self.visit(uv, |p, a, b, s, d, n| {
            let (value, slope) = log_barrier(d, self.width);
            e += value;
            let g = 0.5 * self.weight * slope;
            for (v, w) in [(p, 1.0), (a, -(1.0 - s)), (b, -s)] {
                let l = &mut load[v as usize];
                l[0] += g * w * n[0];
                l[1] += g * w * n[1];
            }
        });
        self.weight * e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn barrier_is_c1_at_the_width_and_its_slope_is_the_derivative() {
        let h = BARRIER_WIDTH;
        assert_eq!(barrier(h), (0.0, 0.0));
        let (v, s) = barrier(h * (1.0 - 1e-9));
        assert!(v.abs() < 1e-18 && s.abs() < 1e-9, "{v:e} {s:e}");
        for d in [1e-6, 1e-3, 0.03, 0.09, 0.5, 0.95] {
            let e = 1e-7 * d;
            let numeric = (barrier(d + e).0 - barrier(d - e).0) / (2.0 * e);
            let (_, slope) = barrier(d);
            assert!(
                ((numeric - slope) / slope).abs() < 1e-6,
                "d {d}: {numeric:e} against {slope:e}"
            );
            assert!(slope < 0.0, "the barrier falls towards d̂");
        }
        assert!(barrier(1e-300).0 > barrier(1e-3).0);
    }

    /// The barrier run's rule needs a full window and holds at a decrease of at most
    /// 20 % over it: a stall from the start does not stop it, 0.6 % per iteration
    /// (21 % per window) does not settle, 0.4 % (15 %) does.
    #[test]
    fn barrier_run_settles_over_a_full_window_only() {
        let flat = vec![1.0; QUALITY_WINDOW];
        assert!(!barrier_run_settled(&flat));
        let flat = vec![1.0; QUALITY_WINDOW + 1];
        assert!(barrier_run_settled(&flat));
        let geometric = |rate: f64| -> Vec<f64> {
            (0..=2 * QUALITY_WINDOW)
                .map(|k| rate.powi(k as i32))
                .collect()
        };
        assert!(!barrier_run_settled(&geometric(0.994)));
        assert!(barrier_run_settled(&geometric(0.996)));
    }

    /// Every Chebyshev Jacobian is outside the barrier: unit yarns at angle α (J with
    /// columns (1, 0) and (cos α, sin α)) give B = J⁻¹ with det B = 1 / sin α ≥ 1, where
    /// the barrier and its slope are zero; a face squeezed just below (det 0.99) is
    /// inside it.
    #[test]
    fn barrier_leaves_every_chebyshev_jacobian_alone() {
        for k in 1..180 {
            let alpha = (k as f64).to_radians();
            let (c, s) = (alpha.cos(), alpha.sin());
            // B = J⁻¹ = [[1, −c/s], [0, 1/s]].
            let b = [1.0, -c / s, 0.0, 1.0 / s];
            let d = b[0] * b[3] - b[1] * b[2];
            assert!(d >= 1.0, "α {k}°: det {d}");
            assert_eq!(barrier(d), (0.0, 0.0), "α {k}°");
        }
        let (v, s) = barrier(0.99);
        assert!(v > 0.0 && s < 0.0, "{v:e} {s:e}");
    }

    /// A notch about to close: outline vertex 3 at (1, 0.1) hangs just above edge 0-1 of
    /// a loop of unit edges; its load is half the gradient of the energy (central
    /// differences), and it pushes vertex 3 up, away from the edge.
    #[test]
    fn outline_load_is_half_the_energy_gradient() {
        let positions: Vec<[f64; 3]> = (0..6).map(|i| [i as f64, 0.0, 0.0]).collect();
        let loops = vec![(0..6).collect::<Vec<u32>>()];
        let barrier = OutlineBarrier::new(&loops, &positions);
        assert!((barrier.width - 0.5 * 10.0 / 6.0).abs() < 1e-12);
        let uv = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.5, 1.0],
            [1.0, 0.1],
            [0.5, 1.5],
            [-0.5, 1.0],
        ];
        assert!(barrier.energy(&uv) > 0.0);
        let mut load = vec![[0.0; 2]; 6];
        barrier.load(&uv, &mut load);
        assert!(
            load[3][1] < 0.0,
            "the energy falls as vertex 3 rises: {load:?}"
        );
        let h = 1e-7;
        for v in 0..6 {
            for k in 0..2 {
                let mut at = uv.clone();
                at[v][k] += h;
                let up = barrier.energy(&at);
                at[v][k] -= 2.0 * h;
                let down = barrier.energy(&at);
                let half = 0.25 * (up - down) / h;
                assert!(
                    (half - load[v][k]).abs() <= 1e-5 * (1.0 + half.abs()),
                    "vertex {v} axis {k}: {half:e} against {:e}",
                    load[v][k]
                );
            }
        }
    }
}
