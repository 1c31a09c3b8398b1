//! The joint Newton polish: a Levenberg–Marquardt step on all pieces at once.
//!
//! After eliminating the face targets and the seam targets (both are exact minimisers of
//! the local step) the joint objective is a function of uv alone:
//!
//!   E(uv) = Σ_p c_p [Σ_t A_t ‖B_t − P(B_t)‖² + grain_p(v)] + w Σ_j κ_j r_j²,
//!
//! where r_j = S_a − S_b is a seam's length difference (κ_j = 1/(n_a + n_b): the
//! minimum of Σ |e_i − t_i|² over the equal-length targets, see the local step in
//! `joint`), or for a `match_points` seam one edge pair's |a_k| − |b_k| (κ_j = 1/2). The
//! local–global iterations resolve the low-frequency in-plane bending the seams ask for
//! very slowly; a Newton-type step moves the pieces' interiors and the seams together.
//!
//! The model Hessian (projected Newton, Teran, Sifakis, Irving & Fedkiw 2005; each part
//! positive semi-definite):
//! - faces: c_p A_t Gᵀ H_t G with H_t = `face_hessian::distance_hessian` (u and v coupled),
//! - the grain line: its exact, constant Hessian 2 c_p Q on v,
//! - seams: the Gauss–Newton part 2wκ_j g_j g_jᵀ (g_j = ∇r_j, rank one, coupling the
//!   pieces) and of the second-order part 2wκ_j r_j ∇²r_j only the edges whose
//!   (I − ê êᵀ)/|e| enters with a positive sign,
//! - Levenberg–Marquardt damping μ · 2L_p, L_p the piece's local–global matrix (Moré 1978,
//!   "The Levenberg–Marquardt algorithm: implementation and theory": the damping metric is
//!   the one the local–global steps already precondition with).
//!
//! Each piece keeps its own sparse factor of its block; the seams' rank-one terms are
//! applied by the Sherman–Morrison–Woodbury identity over the block-diagonal factors
//! (Golub & Van Loan, "Matrix Computations", §2.1.4): Z = A⁻¹U (one solve per seam term
//! and piece), S = I + UᵀZ, d = x − Z S⁻¹ Uᵀ x for x = A⁻¹(−∇E). The step is cut to
//! `STEP_FRACTION` of the largest flip-free step (`injective::faces_max_step`) and then
//! backtracked until Armijo's sufficient decrease holds on E with no more flipped faces,
//! so E is non-increasing; a failed search raises μ. Every per-piece part runs on one
//! thread in a fixed order and the small dense parts run serially, so the result is
//! bit-identical for any thread count.
//!
//! The polish runs while some piece's error_avg exceeds its allowed value (see
//! `GarmentOptions::piece_error_ratio`), and each step moves only the pieces over it (and,
//! after a reweighting of `joint::reweight`, the `forced` ones: their seam neighbours): a
//! block (Gauss–Seidel–) Newton step on the principal submatrix of the model Hessian for
//! their unknowns, the other pieces held where they are (their gradient zeroed, their
//! blocks neither assembled nor factored, their faces not re-projected in the line
//! search), which still lowers E. A piece within its quality has nothing to gain for the
//! rule, and on a large garment only the few pieces over it pay for a factorisation.
//!
//! Each piece's block keeps its sparsity pattern and symbolic analysis from the first step
//! that moves it and is refactored numerically after that (`joint::newton_block`). The
//! polish's work is bounded by `GarmentOptions::newton_work`, counted in faces per step.

use super::newton_block::{row, PieceBlock};
use super::reweight;
use super::{Joint, NewtonStop, PieceSystem, SeamEdges};
use crate::error::{Error, Result};
use crate::flatten::face_hessian::Curvature;
use crate::flatten::injective::{faces_max_step, STEP_FRACTION};
use crate::flatten::local_step::YarnAngle;
use crate::metrics::{face_metrics, summarize};
use crate::parallel::prelude::*;
use nalgebra::{DMatrix, DVector};

/// The sufficient-decrease fraction of the backtracking test.
const ARMIJO: f64 = 1e-4;
/// The first damping factor, and its bounds.
const MU_START: f64 = 1e-3;
const MU_MIN: f64 = 1e-9;
const MU_MAX: f64 = 1e6;
/// Halvings of the step before the search gives up (and μ rises).
const BACKTRACKS: usize = 30;
/// The polish stops once an accepted step lowers E by less than this fraction.
const MIN_DECREASE: f64 = 1e-12;

/// One seam residual r_j = Σ sign · |e| over its edges, with its weight κ_j.
pub(super) struct SeamTerm {
    /// (piece, edge slot in the piece's system, sign).
    edges: Vec<(usize, usize, f64)>,
    kappa: f64,
}

/// The seam residuals of the eliminated objective (see the module docs).
pub(super) fn seam_terms(seams: &SeamEdges) -> Vec<SeamTerm> {
    let mut terms = Vec::new();
    for (pieces, slots, match_points) in &seams.seams {
        if *match_points {
            for (&a, &b) in slots[0].iter().zip(&slots[1]) {
                terms.push(SeamTerm {
                    edges: vec![(pieces[0], a, 1.0), (pieces[1], b, -1.0)],
                    kappa: 0.5,
                });
            }
        } else {
            let mut edges: Vec<(usize, usize, f64)> =
                slots[0].iter().map(|&e| (pieces[0], e, 1.0)).collect();
            edges.extend(slots[1].iter().map(|&e| (pieces[1], e, -1.0)));
            let kappa = 1.0 / (slots[0].len() + slots[1].len()) as f64;
            terms.push(SeamTerm { edges, kappa });
        }
    }
    terms
}

/// The uv vector of edge `slot` of `piece`'s system.
fn edge_vector(
    systems: &[PieceSystem],
    uv: &[Vec<[f64; 2]>],
    piece: usize,
    slot: usize,
) -> [f64; 2] {
    let [p, q] = systems[piece].edges[slot];
    let (a, b) = (uv[piece][p as usize], uv[piece][q as usize]);
    [b[0] - a[0], b[1] - a[1]]
}

impl SeamTerm {
    /// r_j at `uv`.
    pub(super) fn residual(&self, systems: &[PieceSystem], uv: &[Vec<[f64; 2]>]) -> f64 {
        self.edges
            .iter()
            .map(|&(p, e, sign)| {
                let v = edge_vector(systems, uv, p, e);
                sign * v[0].hypot(v[1])
            })
            .sum()
    }

    /// ∇r_j as (piece, vertex, [∂/∂u, ∂/∂v]) entries, two per edge.
    pub(super) fn gradient(&self, systems: &[PieceSystem], uv: &[Vec<[f64; 2]>]) -> SeamGradient {
        let mut out = Vec::with_capacity(2 * self.edges.len());
        for &(p, e, sign) in &self.edges {
            let v = edge_vector(systems, uv, p, e);
            let len = v[0].hypot(v[1]);
            if len > 0.0 {
                let d = [sign * v[0] / len, sign * v[1] / len];
                let [a, b] = systems[p].edges[e];
                out.push((p, b, d));
                out.push((p, a, [-d[0], -d[1]]));
            }
        }
        out
    }
}

/// A seam residual's gradient: (piece, vertex, [∂/∂u, ∂/∂v]) entries.
type SeamGradient = Vec<(usize, u32, [f64; 2])>;

/// One piece's half of ∇E (faces and grain line; the seams are added by the caller), in
/// the reduced layout. The face targets must be the local step's at `uv`.
fn piece_gradient(system: &PieceSystem, triangles: &[[u32; 3]], uv: &[[f64; 2]]) -> Vec<f64> {
    let mut g = vec![0.0; system.rhs.len()];
    for (t, tri) in triangles.iter().enumerate() {
        let b = system.geometry.jacobian(t, tri, uv);
        let y = &system.targets[t];
        let s = 2.0 * system.faces * system.geometry.area[t];
        let r = [b[0] - y[0], b[1] - y[1], b[2] - y[2], b[3] - y[3]];
        let gr = &system.geometry.grad[t];
        for k in 0..3 {
            let du = s * (r[0] * gr[k][0] + r[1] * gr[k][1]);
            let dv = s * (r[2] * gr[k][0] + r[3] * gr[k][1]);
            if let Some(i) = row(system, tri[k], 0) {
                g[i] += du;
                g[i + 1] += dv;
            }
        }
    }
    if let Some(vs) = &system.v_system {
        for (t, form) in vs.line.terms() {
            let tri = triangles[t];
            for i in 0..3 {
                if let Some(ri) = row(system, tri[i], 1) {
                    for j in 0..3 {
                        g[ri] += 2.0 * system.faces * form[i][j] * uv[tri[j] as usize][1];
                    }
                }
            }
        }
    }
    g
}

/// The Newton direction's linear algebra: the pieces' factors and the seams' Woodbury
/// coupling.
struct JointSystem<'a> {
    /// None for a piece held fixed (its block removed from the system).
    factors: Vec<Option<&'a mut PieceBlock>>,
    /// Per seam term, the sparse column √(2wκ_j) ∇r_j as (piece, reduced row, value).
    columns: Vec<Vec<(usize, usize, f64)>>,
    /// Z = A⁻¹U per piece, column-major (reduced rows by seam terms).
    z: Vec<Vec<f64>>,
    capacitance: Option<nalgebra::Cholesky<f64, nalgebra::Dyn>>,
}

impl<'a> JointSystem<'a> {
    fn solve_blocks(&mut self, x: &mut [Vec<f64>], ncols: usize) -> Result<()> {
        let solved: Vec<Result<()>> = crate::parallel::install(|| {
            self.factors
                .par_iter_mut()
                .zip(x.par_iter_mut())
                .map(|(f, x)| match f {
                    Some(f) => f.solve_columns(x, ncols),
                    None => Ok(()),
                })
                .collect()
        });
        solved.into_iter().collect()
    }

    fn new(
        factors: Vec<Option<&'a mut PieceBlock>>,
        columns: Vec<Vec<(usize, usize, f64)>>,
        dims: &[usize],
    ) -> Result<JointSystem<'a>> {
        let r = columns.len();
        // Per piece, the seam terms touching it: only those columns of Z are non-zero.
        let mut touching: Vec<Vec<usize>> = vec![Vec::new(); dims.len()];
        for (j, column) in columns.iter().enumerate() {
            for &(p, _, _) in column {
                if touching[p].last() != Some(&j) {
                    touching[p].push(j);
                }
            }
        }
        let mut local: Vec<Vec<f64>> = dims
            .iter()
            .zip(&touching)
            .map(|(&n, t)| vec![0.0; n * t.len()])
            .collect();
        for (j, column) in columns.iter().enumerate() {
            for &(p, i, value) in column {
                let k = touching[p].binary_search(&j).expect("a touching term");
                local[p][k * dims[p] + i] += value;
            }
        }
        let mut system = JointSystem {
            factors,
            columns,
            z: Vec::new(),
            capacitance: None,
        };
        let mut z: Vec<Vec<f64>> = dims.iter().map(|&n| vec![0.0; n * r]).collect();
        if r > 0 {
            let solved: Vec<Result<()>> = crate::parallel::install(|| {
                system
                    .factors
                    .par_iter_mut()
                    .zip(local.par_iter_mut())
                    .zip(touching.par_iter())
                    .map(|((f, x), t)| match (f, t.len()) {
                        (Some(f), k) if k > 0 => f.solve_columns(x, k),
                        _ => Ok(()),
                    })
                    .collect()
            });
            solved.into_iter().collect::<Result<()>>()?;
            for p in 0..dims.len() {
                let n = dims[p];
                for (k, &j) in touching[p].iter().enumerate() {
                    z[p][j * n..(j + 1) * n].copy_from_slice(&local[p][k * n..(k + 1) * n]);
                }
            }
            let mut s = DMatrix::<f64>::identity(r, r);
            for a in 0..r {
                for b in 0..r {
                    let dot: f64 = system.columns[a]
                        .iter()
                        .map(|&(p, i, value)| value * z[p][b * dims[p] + i])
                        .sum();
                    s[(a, b)] += dot;
                }
            }
            let s = (&s + s.transpose()) * 0.5;
            system.capacitance = Some(nalgebra::Cholesky::new(s).ok_or_else(|| {
                Error::solve_failed("the seams' capacitance matrix is not positive definite")
            })?);
        }
        system.z = z;
        Ok(system)
    }

    /// (A + U Uᵀ)⁻¹ `x`, in place.
    fn solve(&mut self, x: &mut [Vec<f64>]) -> Result<()> {
        self.solve_blocks(x, 1)?;
        if let Some(c) = &self.capacitance {
            let r = self.columns.len();
            let mut t = DVector::from_iterator(
                r,
                self.columns
                    .iter()
                    .map(|col| col.iter().map(|&(p, i, v)| v * x[p][i]).sum::<f64>()),
            );
            c.solve_mut(&mut t);
            for (p, x) in x.iter_mut().enumerate() {
                let n = x.len();
                for (j, &tj) in t.iter().enumerate() {
                    let z = &self.z[p][j * n..(j + 1) * n];
                    for (x, z) in x.iter_mut().zip(z) {
                        *x -= z * tj;
                    }
                }
            }
        }
        Ok(())
    }
}

/// ∇E at `uv` in the pieces' reduced layouts; the systems must hold the local step at
/// `uv`. Returns it with the seam residuals' gradients (for the Hessian).
pub(super) fn gradient(
    joint: &Joint,
    terms: &[SeamTerm],
    uv: &[Vec<[f64; 2]>],
    systems: &[PieceSystem],
) -> (Vec<Vec<f64>>, Vec<(f64, SeamGradient)>) {
    let mut g: Vec<Vec<f64>> = crate::parallel::install(|| {
        systems
            .par_iter()
            .zip(joint.garment.pieces.par_iter())
            .zip(uv.par_iter())
            .map(|((s, p), uv)| piece_gradient(s, p.mesh.triangles(), uv))
            .collect()
    });
    let w = joint.seam_weight;
    let mut residuals = Vec::with_capacity(terms.len());
    for term in terms {
        let r = term.residual(systems, uv);
        let dr = term.gradient(systems, uv);
        let s = 2.0 * w * term.kappa * r;
        for &(p, v, d) in &dr {
            for (axis, d) in d.iter().enumerate() {
                if let Some(i) = row(&systems[p], v, axis) {
                    g[p][i] += s * d;
                }
            }
        }
        residuals.push((r, dr));
    }
    (g, residuals)
}

/// What the polish did.
pub(super) struct Polish {
    pub iterations: u32,
    pub stop: NewtonStop,
    /// The work spent (face counts of the steps, failed attempts included).
    pub work: u64,
    /// Each piece's error_avg at the final uv.
    pub errors: Vec<f64>,
}

/// Which pieces a polish moves and when it may end early (see `joint::reweight`).
pub(super) struct Moving<'a> {
    /// Pieces that move with those over their allowed error while any is over.
    pub forced: &'a [bool],
    /// Stop (as [`NewtonStop::Stalled`]) once the largest error over allowed fell by at
    /// most `PLATEAU_GAIN` over the last `PLATEAU_WINDOW` accepted steps.
    pub plateau: bool,
    /// The polish stops on quality only once every seam also matches within this
    /// (`GarmentOptions::seam_tolerance`); while one does not and every piece is within
    /// its quality, every piece moves (the local–global phase may hand over with seams
    /// still closing, see `local_global`).
    pub seam_tolerance: f64,
}

/// Into `errors`, the error_avg at `uv` (the measure of `Solver::error`, so the rule sees
/// what the solution reports) of the pieces `moved` marks.
fn piece_errors(
    joint: &Joint,
    systems: &[PieceSystem],
    uv: &[Vec<[f64; 2]>],
    moved: &[bool],
    errors: &mut [f64],
) {
    let pieces = systems.iter().zip(&joint.garment.pieces).zip(uv);
    for ((((s, p), uv), e), _) in pieces.zip(errors).zip(moved).filter(|x| *x.1) {
        *e = summarize(&s.geometry, &face_metrics(&p.mesh, &s.geometry, uv)).error_avg;
    }
}

/// Each piece's uv moved by `step` times its `motion`.
fn moved_by(uv: &[Vec<[f64; 2]>], motion: &[Vec<[f64; 2]>], step: f64) -> Vec<Vec<[f64; 2]>> {
    uv.iter()
        .zip(motion)
        .map(|(x, m)| {
            x.iter()
                .zip(m)
                .map(|(a, d)| [a[0] + step * d[0], a[1] + step * d[1]])
                .collect()
        })
        .collect()
}

/// Runs at most `max_iterations` Newton steps from `uv` (whose local step the systems
/// hold, with objective `energy` and `flipped` faces) while some piece's error_avg
/// exceeds its `allowed` value, appending each accepted E to `history`; the pieces over
/// it move, and with them those `moving.forced` marks.
///
/// Its work is bounded deterministically (never by a clock: the result stays the same
/// bits on any machine): a step costs about the moved pieces' face count (assembly,
/// factorisation, line search), and the steps' face counts, failed attempts included,
/// sum to at most `work_budget`.
#[allow(clippy::too_many_arguments)]
pub(super) fn polish(
    joint: &Joint,
    curvature: Curvature,
    (max_iterations, work_budget, allowed): (u32, u64, &[f64]),
    moving: &Moving,
    uv: &mut Vec<Vec<[f64; 2]>>,
    systems: &mut [PieceSystem],
    (energy, flipped): (&mut f64, &mut u32),
    history: &mut Vec<f64>,
) -> Result<Polish> {
    let terms = seam_terms(joint.seams);
    let mut blocks = Blocks::new(&terms, systems.len());
    let faces: Vec<u64> = joint
        .garment
        .pieces
        .iter()
        .map(|p| p.mesh.triangle_count() as u64)
        .collect();
    let mut mu = MU_START;
    let mut iterations = 0;
    let mut work = 0u64;
    let mut errors = vec![0.0; systems.len()];
    piece_errors(joint, systems, uv, &vec![true; systems.len()], &mut errors);
    // Set once a block step has stalled: from then on every piece moves.
    let mut move_all = false;
    // The largest error over allowed after each accepted step (the plateau test).
    let mut worst = Vec::new();
    let stop = loop {
        if iterations >= max_iterations {
            break NewtonStop::Cap;
        }
        let over: Vec<bool> = errors.iter().zip(allowed).map(|(e, a)| e > a).collect();
        let any_over = over.contains(&true);
        // With every piece within its quality but a seam open, all pieces move.
        let seams_only = !any_over && joint.seams.max_mismatch(uv) > moving.seam_tolerance;
        if !any_over && !seams_only {
            break NewtonStop::Quality;
        }
        let active: Vec<bool> = over
            .iter()
            .zip(moving.forced)
            .map(|(o, f)| o | f | move_all | seams_only)
            .collect();
        let step_work: u64 = faces
            .iter()
            .zip(&active)
            .filter(|x| *x.1)
            .map(|x| x.0)
            .sum();
        if work + step_work > work_budget {
            break NewtonStop::Budget;
        }
        work += step_work;
        let (mut g, residuals) = gradient(joint, &terms, uv, systems);
        // The pieces within their quality are held: a block Newton step on the others
        // (the principal submatrix of the model Hessian, the gradient restricted to them).
        for (g, _) in g.iter_mut().zip(&active).filter(|(_, &a)| !a) {
            g.iter_mut().for_each(|v| *v = 0.0);
        }
        let direction = match newton_direction(
            joint,
            curvature,
            (mu, &active),
            &terms,
            uv,
            (systems, &mut blocks),
            &g,
            &residuals,
        ) {
            Ok(d) => d,
            Err(_) if mu < MU_MAX => {
                mu *= 10.0;
                continue;
            }
            Err(e) => return Err(e),
        };
        let slope: f64 = g
            .iter()
            .zip(&direction)
            .map(|(g, d)| g.iter().zip(d).map(|(g, d)| g * d).sum::<f64>())
            .sum();
        if slope.is_nan() || slope >= 0.0 {
            break NewtonStop::Stalled;
        }
        // Per piece, the uv motion of the full step.
        let motion: Vec<Vec<[f64; 2]>> = systems
            .iter()
            .zip(&direction)
            .map(|(s, d)| {
                s.unknown
                    .iter()
                    .map(|&i| match i {
                        u32::MAX => [0.0; 2],
                        i => [d[2 * i as usize], d[2 * i as usize + 1]],
                    })
                    .collect()
            })
            .collect();
        let mut bound = f64::INFINITY;
        for ((piece, x), m) in joint.garment.pieces.iter().zip(uv.iter()).zip(&motion) {
            let to: Vec<[f64; 2]> = x
                .iter()
                .zip(m)
                .map(|(a, d)| [a[0] + d[0], a[1] + d[1]])
                .collect();
            bound = bound.min(STEP_FRACTION * faces_max_step(piece.mesh.triangles(), x, &to));
        }
        let mut step = bound.min(1.0);
        let saved: Vec<Vec<YarnAngle>> = systems.iter().map(|s| s.yarn.clone()).collect();
        let mut accepted = None;
        for _ in 0..BACKTRACKS {
            let candidate = moved_by(uv, &motion, step);
            let (e, f) = joint.local_step_of(&candidate, systems, Some(&active));
            if e <= *energy + ARMIJO * step * slope && f <= *flipped {
                accepted = Some((candidate, e, f));
                break;
            }
            for (s, y) in systems.iter_mut().zip(&saved) {
                s.yarn.clone_from(y);
            }
            step *= 0.5;
        }
        if let (Some(best), true) = (&mut accepted, step >= 1.0) {
            // The full step passed: try longer ones along the same direction while E keeps
            // falling (the model's curvature overestimates the clamped directions').
            let mut longer = 2.0 * step;
            while longer <= bound {
                let best_yarn: Vec<Vec<YarnAngle>> =
                    systems.iter().map(|s| s.yarn.clone()).collect();
                let candidate = moved_by(uv, &motion, longer);
                let (e, f) = joint.local_step_of(&candidate, systems, Some(&active));
                if e < best.1 && f <= *flipped {
                    *best = (candidate, e, f);
                    step = longer;
                    longer *= 2.0;
                } else {
                    for (s, y) in systems.iter_mut().zip(&best_yarn) {
                        s.yarn.clone_from(y);
                    }
                    joint.local_step_of(&best.0, systems, Some(&active));
                    break;
                }
            }
        }
        match accepted {
            Some((candidate, e, f)) => {
                let decrease = *energy - e;
                *uv = candidate;
                piece_errors(joint, systems, uv, &active, &mut errors);
                (*energy, *flipped) = (e, f);
                history.push(e);
                iterations += 1;
                worst.push(reweight::worst_ratio(&errors, allowed));
                if moving.plateau && reweight::plateaued(&worst) {
                    break NewtonStop::Stalled;
                }
                mu = if step >= 1.0 {
                    (mu * 0.25).max(MU_MIN)
                } else {
                    mu
                };
                if decrease <= MIN_DECREASE * e {
                    // A block step stalls when the held pieces fix the seams the
                    // moving ones must match: move every piece before giving up.
                    if active.contains(&false) {
                        move_all = true;
                        continue;
                    }
                    break NewtonStop::Stalled;
                }
            }
            None => {
                // Restore the systems' local step at the unchanged uv.
                joint.local_step_of(uv, systems, Some(&active));
                if mu >= MU_MAX {
                    break NewtonStop::Stalled;
                }
                mu *= 10.0;
            }
        }
    };
    Ok(Polish {
        iterations,
        stop,
        work,
        errors,
    })
}

/// The pieces' model Hessian blocks, each built on the first step that moves its piece
/// and kept (pattern and symbolic analysis) for the later ones.
pub(super) struct Blocks {
    blocks: Vec<Option<PieceBlock>>,
    /// Per piece, the seam terms touching it: the most columns of its Woodbury solve.
    max_rhs: Vec<usize>,
}

impl Blocks {
    pub(super) fn new(terms: &[SeamTerm], pieces: usize) -> Blocks {
        let mut max_rhs = vec![0usize; pieces];
        for term in terms {
            let mut touched: Vec<usize> = term.edges.iter().map(|e| e.0).collect();
            touched.sort_unstable();
            touched.dedup();
            touched.iter().for_each(|&p| max_rhs[p] += 1);
        }
        Blocks {
            blocks: (0..pieces).map(|_| None).collect(),
            max_rhs: max_rhs.into_iter().map(|k| k.max(1)).collect(),
        }
    }
}

/// −H⁻¹ ∇E for the model Hessian with damping `mu`, in the reduced layouts.
#[allow(clippy::too_many_arguments)]
fn newton_direction(
    joint: &Joint,
    curvature: Curvature,
    (mu, active): (f64, &[bool]),
    terms: &[SeamTerm],
    uv: &[Vec<[f64; 2]>],
    (systems, blocks): (&[PieceSystem], &mut Blocks),
    g: &[Vec<f64>],
    residuals: &[(f64, SeamGradient)],
) -> Result<Vec<Vec<f64>>> {
    let w = joint.seam_weight;
    // Per piece and seam edge, the coefficient of the second-order term where it keeps
    // the block positive semi-definite (zero elsewhere).
    let mut coefficient: Vec<Vec<f64>> = systems.iter().map(|s| vec![0.0; s.edges.len()]).collect();
    for (term, (r, _)) in terms.iter().zip(residuals) {
        for &(p, e, sign) in &term.edges {
            let c = 2.0 * w * term.kappa * r * sign;
            if c > 0.0 && active[p] {
                coefficient[p][e] += c;
            }
        }
    }
    let range = joint.range;
    let max_rhs = &blocks.max_rhs;
    let factored: Vec<Result<()>> = crate::parallel::install(|| {
        blocks
            .blocks
            .par_iter_mut()
            .zip(systems.par_iter().zip(joint.garment.pieces.par_iter()))
            .zip(uv.par_iter().zip(active.par_iter()))
            .zip(coefficient.par_iter().zip(max_rhs.par_iter()))
            .map(
                |(((block, (s, p)), (uv, &active)), (coefficient, &max_rhs))| {
                    if !active || s.rhs.is_empty() {
                        return Ok(());
                    }
                    let triangles = p.mesh.triangles();
                    if block.is_none() {
                        *block = Some(PieceBlock::new(s, triangles, max_rhs)?);
                    }
                    let block = block.as_mut().expect("built above");
                    block.factor(s, triangles, uv, (range, curvature, mu), coefficient)
                },
            )
            .collect()
    });
    factored.into_iter().collect::<Result<()>>()?;
    let factors: Vec<Option<&mut PieceBlock>> = blocks
        .blocks
        .iter_mut()
        .zip(systems.iter().zip(active))
        .map(|(b, (s, &active))| b.as_mut().filter(|_| active && !s.rhs.is_empty()))
        .collect();
    let columns: Vec<Vec<(usize, usize, f64)>> = terms
        .iter()
        .zip(residuals)
        .map(|(term, (_, dr))| {
            let s = (2.0 * w * term.kappa).sqrt();
            let mut col = Vec::with_capacity(2 * dr.len());
            for &(p, v, d) in dr.iter().filter(|e| active[e.0]) {
                for (axis, d) in d.iter().enumerate() {
                    if let Some(i) = row(&systems[p], v, axis) {
                        col.push((p, i, s * d));
                    }
                }
            }
            col
        })
        .collect();
    let dims: Vec<usize> = systems.iter().map(|s| s.rhs.len()).collect();
    let mut system = JointSystem::new(factors, columns, &dims)?;
    let mut x: Vec<Vec<f64>> = g.iter().map(|g| g.iter().map(|v| -v).collect()).collect();
    system.solve(&mut x)?;
    if x.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::solve_failed("the joint Newton step is not finite"));
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::super::{piece_weights, Joint, PieceSystem, SeamEdges};
    use super::*;
    use crate::constraints::Constraints;
    use crate::flatten::face_hessian::distance_hessian;
    use crate::flatten::local_step::YarnAngle;
    use crate::flatten::{Solver, SolverOptions};
    use crate::garment::Garment;
    use crate::generate;

    /// A small bodice (both seams sewn, grain y), its separate flattenings, and the joint
    /// parts `solve` builds from them; `match_points` sews the first seam point to point.
    fn small_bodice(match_points: bool) -> (Garment, Vec<Vec<[f64; 2]>>, SeamEdges, Vec<f64>) {
        let (nx, ny) = (4, 6);
        let [front, back] = generate::bodice_tube(nx, ny);
        let mut g = Garment::new();
        let grain = crate::constraints::Grain {
            direction: [0.0, 1.0, 0.0],
            at_vertex: None,
        };
        g.add_piece("front", front, Some(grain));
        g.add_piece("back", back, Some(grain));
        let column =
            |i: usize| -> Vec<u32> { (0..=ny).map(|j| generate::grid_index(nx, i, j)).collect() };
        g.add_seam((0, &column(nx)), (1, &column(0)), match_points);
        g.add_seam((1, &column(nx)), (0, &column(0)), false);
        let mut uv = Vec::new();
        let mut errors = Vec::new();
        for p in &g.pieces {
            let mut c = Constraints::new();
            c.set_grain([0.0, 1.0, 0.0], None);
            let mut s = Solver::new(&p.mesh, &c, &SolverOptions::default()).unwrap();
            s.flatten().unwrap();
            uv.push(s.uv().to_vec());
            errors.push(s.error());
        }
        let seams = SeamEdges::new(&g);
        let weights = piece_weights(&errors, true, 4.0);
        (g, uv, seams, weights)
    }

    fn systems_of(g: &Garment, seams: &SeamEdges, weights: &[f64]) -> Vec<PieceSystem> {
        // The grain line of a fresh solver of each piece (the one `solve` keeps).
        g.pieces
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let mut c = Constraints::new();
                c.set_grain([0.0, 1.0, 0.0], None);
                let s = Solver::new(&p.mesh, &c, &SolverOptions::default()).unwrap();
                PieceSystem::new(
                    &p.mesh,
                    seams.edges_of(k),
                    weights[k],
                    1000.0,
                    s.grain_line(),
                )
                .unwrap()
            })
            .collect()
    }

    fn joint<'a>(g: &'a Garment, seams: &'a SeamEdges, weights: &'a [f64]) -> Joint<'a> {
        let options = SolverOptions::default();
        Joint {
            garment: g,
            seams,
            piece_weight: weights,
            seam_weight: 1000.0,
            method: options.method,
            range: options.yarn_angle_range(),
        }
    }

    /// A state off the separate flattenings, so that the seams pull (a smooth bend of
    /// each piece that changes its seam lengths).
    fn perturbed(uv: &[Vec<[f64; 2]>]) -> Vec<Vec<[f64; 2]>> {
        uv.iter()
            .enumerate()
            .map(|(k, uv)| {
                let s = 0.02 * (k as f64 + 1.0);
                uv.iter()
                    .map(|w| [w[0] * (1.0 + s * w[1]), w[1] + s * w[0] * w[0]])
                    .collect()
            })
            .collect()
    }

    /// The seams' positive second-order edges (slot, coefficient) per piece of the
    /// bodice, as the step uses them.
    fn positive_seam_edges(
        terms: &[SeamTerm],
        residuals: &[(f64, SeamGradient)],
    ) -> Vec<Vec<(usize, f64)>> {
        let mut seam_edges: Vec<Vec<(usize, f64)>> = vec![Vec::new(); 2];
        for (term, (r, _)) in terms.iter().zip(residuals) {
            for &(p, e, sign) in &term.edges {
                let c = 2000.0 * term.kappa * r * sign;
                if c > 0.0 {
                    seam_edges[p].push((e, c));
                }
            }
        }
        seam_edges
    }

    /// The symmetric product of upper triplets with `x`.
    fn apply_upper(upper: &[(u32, u32, f64)], x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; x.len()];
        for &(i, j, v) in upper {
            let (i, j) = (i as usize, j as usize);
            y[i] += v * x[j];
            if i != j {
                y[j] += v * x[i];
            }
        }
        y
    }

    /// The yarn angle α of a face's (cos α, sin α) and the curvature form to use there: where
    /// the local step has given the face no projection (α unset or outside (0, π)), the
    /// unsheared net with the Gauss–Newton form, which needs only the target set's tangent
    /// plane and not the residual against a projection.
    fn reference_yarn_alpha(y: &YarnAngle, curvature: Curvature) -> (f64, Curvature) {
        let a = y[1].atan2(y[0]);
        if a.is_finite() && a > 0.0 && a < std::f64::consts::PI {
            (a, curvature)
        } else {
            (std::f64::consts::FRAC_PI_2, Curvature::GaussNewton)
        }
    }

    /// One piece's block of the model Hessian (faces, grain line, the seams' positive
    /// second-order edges `seam_edges` as (edge slot, coefficient), damping μ·2L) as upper
    /// triplets of the reduced layout.
    fn reference_hessian(
        system: &PieceSystem,
        triangles: &[[u32; 3]],
        uv: &[[f64; 2]],
        (range, curvature, mu): ((f64, f64), Curvature, f64),
        seam_edges: &[(usize, f64)],
    ) -> Vec<(u32, u32, f64)> {
        let mut upper = Vec::with_capacity(21 * triangles.len() + 3 * system.upper.len());
        let mut push = |a: Option<usize>, b: Option<usize>, value: f64| {
            if let (Some(a), Some(b)) = (a, b) {
                if a <= b {
                    upper.push((a as u32, b as u32, value));
                }
            }
        };
        for (t, tri) in triangles.iter().enumerate() {
            let b = system.geometry.jacobian(t, tri, uv);
            let (alpha, form) = reference_yarn_alpha(&system.yarn[t], curvature);
            let h = distance_hessian(&b, alpha, range, form);
            let s = system.faces * system.geometry.area[t];
            let gr = &system.geometry.grad[t];
            for k in 0..3 {
                for x in 0..2 {
                    for l in 0..3 {
                        for y in 0..2 {
                            let mut value = 0.0;
                            for i in 0..2 {
                                for j in 0..2 {
                                    value += gr[k][i] * h[2 * x + i][2 * y + j] * gr[l][j];
                                }
                            }
                            push(row(system, tri[k], x), row(system, tri[l], y), s * value);
                        }
                    }
                }
            }
        }
        if let Some(vs) = &system.v_system {
            for (t, form) in vs.line.terms() {
                let tri = triangles[t];
                for i in 0..3 {
                    for j in 0..3 {
                        let value = 2.0 * system.faces * form[i][j];
                        push(row(system, tri[i], 1), row(system, tri[j], 1), value);
                    }
                }
            }
        }
        for &(slot, coefficient) in seam_edges {
            let [p, q] = system.edges[slot];
            let (a, b) = (uv[p as usize], uv[q as usize]);
            let v = [b[0] - a[0], b[1] - a[1]];
            let len = v[0].hypot(v[1]);
            if len <= 0.0 {
                continue;
            }
            let e = [v[0] / len, v[1] / len];
            for x in 0..2 {
                for y in 0..2 {
                    let identity = if x == y { 1.0 } else { 0.0 };
                    let value = coefficient * (identity - e[x] * e[y]) / len;
                    for (r, c, sign) in [(p, p, 1.0), (q, q, 1.0), (p, q, -1.0), (q, p, -1.0)] {
                        push(row(system, r, x), row(system, c, y), sign * value);
                    }
                }
            }
        }
        for &(i, j, value) in &system.upper {
            for axis in 0..2 {
                let (a, b) = (2 * i as usize + axis, 2 * j as usize + axis);
                upper.push((a as u32, b as u32, 2.0 * mu * value));
            }
        }
        upper
    }

    /// The fixed-pattern block (assembled into the pattern analysed once, refactored per
    /// step) is the matrix of the triplet assembly, for two damping values in a row (the
    /// second a refactorisation): products with a vector agree to rounding.
    #[test]
    fn piece_block_matches_the_triplet_assembly() {
        for match_points in [false, true] {
            let (g, uv, seams, weights) = small_bodice(match_points);
            let mut systems = systems_of(&g, &seams, &weights);
            let joint = joint(&g, &seams, &weights);
            let terms = seam_terms(&seams);
            let uv = perturbed(&uv);
            joint.local_step(&uv, &mut systems);
            let (_, residuals) = gradient(&joint, &terms, &uv, &systems);
            let seam_edges = positive_seam_edges(&terms, &residuals);
            assert!(seam_edges.iter().any(|e| !e.is_empty()), "a real test");
            for p in 0..2 {
                let s = &systems[p];
                let triangles = g.pieces[p].mesh.triangles();
                let mut block = PieceBlock::new(s, triangles, 1).unwrap();
                let mut coefficient = vec![0.0; s.edges.len()];
                for &(e, c) in &seam_edges[p] {
                    coefficient[e] += c;
                }
                for mu in [1e-2, 1e-5] {
                    let params = (joint.range, Curvature::Exact, mu);
                    block
                        .factor(s, triangles, &uv[p], params, &coefficient)
                        .unwrap();
                    let upper = reference_hessian(s, triangles, &uv[p], params, &seam_edges[p]);
                    let x: Vec<f64> = (0..s.rhs.len()).map(|i| (0.37 * i as f64).sin()).collect();
                    let expected = apply_upper(&upper, &x);
                    let mut got = vec![0.0; x.len()];
                    block.apply(&x, &mut got);
                    let scale = expected.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    let worst = got
                        .iter()
                        .zip(&expected)
                        .fold(0.0f64, |a, (g, e)| a.max((g - e).abs()));
                    // The same sums in another order: a few ulps of the largest entry.
                    assert!(
                        worst <= 1e-12 * scale,
                        "piece {p}, mu {mu}: {worst} of {scale}"
                    );
                }
            }
        }
    }

    /// ∇E against central differences of E (the local step's objective: faces with their
    /// exact projections, the grain line, the eliminated seam targets), for whole-length
    /// and point-matched seams.
    #[test]
    fn gradient_matches_finite_differences_of_the_joint_objective() {
        for match_points in [false, true] {
            let (g, uv, seams, weights) = small_bodice(match_points);
            let mut systems = systems_of(&g, &seams, &weights);
            let joint = joint(&g, &seams, &weights);
            let terms = seam_terms(&seams);
            let uv = perturbed(&uv);
            let (e0, _) = joint.local_step(&uv, &mut systems);
            let (grad, _) = gradient(&joint, &terms, &uv, &systems);
            let scale = grad.iter().flatten().fold(0.0f64, |a, g| a.max(g.abs()));
            assert!(scale > 1e-3 * e0.max(1e-12), "a real test: {scale} {e0}");
            let h = 1e-6;
            let mut worst = 0.0f64;
            for p in 0..2 {
                for (v, &i) in systems[p].unknown.clone().iter().enumerate().step_by(3) {
                    if i == u32::MAX {
                        continue;
                    }
                    for axis in 0..2 {
                        let mut at = |delta: f64| {
                            let mut x = uv.clone();
                            x[p][v][axis] += delta;
                            joint.local_step(&x, &mut systems).0
                        };
                        let fd = (at(h) - at(-h)) / (2.0 * h);
                        worst = worst.max((fd - grad[p][2 * i as usize + axis]).abs());
                    }
                }
            }
            // Central differences err by O(h²)·E''' plus the rounding of E over h (measured
            // 2e-10 of the largest entry).
            assert!(
                worst <= 1e-8 * scale,
                "match_points {match_points}: {worst} of {scale}"
            );
        }
    }

    /// The seams' Gauss–Newton coupling applied by Woodbury solves the full system: for a
    /// right-hand side r, the direction d satisfies (A + Σ 2wκ gᵀg) d = r, checked by
    /// applying the blocks and the rank-one terms explicitly.
    #[test]
    fn woodbury_step_solves_the_coupled_system() {
        let (g, uv, seams, weights) = small_bodice(false);
        let mut systems = systems_of(&g, &seams, &weights);
        let joint = joint(&g, &seams, &weights);
        let terms = seam_terms(&seams);
        let uv = perturbed(&uv);
        joint.local_step(&uv, &mut systems);
        let (grad, residuals) = gradient(&joint, &terms, &uv, &systems);
        let mu = 1e-3;
        let mut blocks = Blocks::new(&terms, 2);
        let d = newton_direction(
            &joint,
            Curvature::Exact,
            (mu, &[true, true]),
            &terms,
            &uv,
            (&systems, &mut blocks),
            &grad,
            &residuals,
        )
        .unwrap();
        // H d, block by block (the independent triplet assembly of the same blocks) ...
        let seam_edges = positive_seam_edges(&terms, &residuals);
        let mut hd: Vec<Vec<f64>> = Vec::new();
        for p in 0..2 {
            let upper = reference_hessian(
                &systems[p],
                g.pieces[p].mesh.triangles(),
                &uv[p],
                (joint.range, Curvature::Exact, mu),
                &seam_edges[p],
            );
            hd.push(apply_upper(&upper, &d[p]));
        }
        // ... plus the rank-one seam terms across the pieces.
        let mut coupled = 0.0f64;
        for (term, (_, dr)) in terms.iter().zip(&residuals) {
            let c = 2000.0 * term.kappa;
            let mut dot = 0.0;
            for &(p, v, gr) in dr {
                for (axis, gr) in gr.iter().enumerate() {
                    if let Some(i) = row(&systems[p], v, axis) {
                        dot += gr * d[p][i];
                    }
                }
            }
            coupled = coupled.max((c * dot).abs());
            for &(p, v, gr) in dr {
                for (axis, gr) in gr.iter().enumerate() {
                    if let Some(i) = row(&systems[p], v, axis) {
                        hd[p][i] += c * dot * gr;
                    }
                }
            }
        }
        let scale = grad.iter().flatten().fold(0.0f64, |a, g| a.max(g.abs()));
        assert!(
            coupled > 1e-3 * scale,
            "the seams couple: {coupled} of {scale}"
        );
        let worst = hd
            .iter()
            .flatten()
            .zip(grad.iter().flatten())
            .fold(0.0f64, |a, (hd, g)| a.max((hd + g).abs()));
        // A direct solve's backward error: a few hundred ulps of the matrix times d (measured
        // 2e-13 of the largest entry).
        assert!(worst <= 1e-11 * scale, "{worst} of {scale}");
    }
}
