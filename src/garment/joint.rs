//! The joint solve: block local–global iterations with seam length targets.
//!
//! Every piece first gets its own flattening ([`Solver`], with its grain: the draped
//! start and the grain line keep the warp where it was asked for). Then all pieces iterate
//! together on
//!
//!   E(uv, Y, t) = Σ_pieces Σ_faces A_f ‖B_f(uv) − Y_f‖² + w Σ_seams Σ_edges |e_i(uv) − t_i|²
//!
//! where e_i is the uv vector of seam edge i (on either side), Y_f ranges over the
//! Chebyshev Jacobians (the fabric) and the seam targets t over the set where each seam's
//! two sides have equal length, Σ_a |t| = Σ_b |t|. One iteration:
//!
//! 1. local step, uv fixed: Y_f the exact projection of each face (as in `Solver`), and per
//!    seam the exact minimiser of Σ |e_i − t_i|² over its set: t_i = l_i ê_i along the
//!    current edge directions with lengths minimising Σ (|e_i| − l_i)² subject to
//!    Σ_a l = Σ_b l, i.e. l_a,i = |e_a,i| − λ, l_b,j = |e_b,j| + λ,
//!    λ = (S_a − S_b)/(n_a + n_b) (S the side lengths, n the edge counts; one Lagrange
//!    multiplier). With `match_points` each edge pair k is its own seam:
//!    l_a,k = l_b,k = (|e_a,k| + |e_b,k|)/2.
//! 2. global step, (Y, t) fixed: the exact minimiser over uv. The seam term of edge (p, q)
//!    only adds w to the entries (p, p), (q, q) and −w to (p, q) of the piece's own
//!    cotangent system — fixed entries — so every piece keeps one prefactored matrix and
//!    the pieces are solved independently, in parallel, each exactly as on one thread:
//!    the result is bit-identical for any thread count. A seam between two parts of one
//!    piece (a sleeve sewn to itself) is just two edge sets in one system.
//! 3. with `seam_split`, the global step also solves for each seam's common length (a
//!    bordered system condensed onto the few lengths: see `seam_split`).
//!
//! Each step minimises E over its block of variables exactly (the face projection never
//! returns a worse target than the previous one), so E is non-increasing over the
//! iterations. It is the penalty form: the sides' uv lengths differ by O(1/w) of the forces
//! the faces exert on the seam. The weight is relative to the cotangent weights (both terms
//! are squared lengths, so w is scale-free); the default 1000 brings the mismatch of the
//! test garments to about 1e-5 relative (the target is 1e-3).
//!
//! Each piece's translation is fixed by holding its first used vertex where it is (E does
//! not change under translating one piece, so this costs nothing).

use super::report::{seam_reports, SeamReport};
use super::shrinkage;
use super::Garment;
use crate::constraints::Constraints;
use crate::error::{Error, Result};
use crate::flatten::grain_line::GrainLine;
use crate::flatten::local_step::{local_step, LocalOutputs, YarnAngle};
use crate::flatten::{GrainReport, Method, Report, Solver, SolverOptions};
use crate::geometry::FaceGeometry;
use crate::linalg::{deterministic_sum, Mat2, SparseCholesky};
use crate::mesh::Mesh;
use crate::metrics::ErrorSummary;
use crate::parallel::prelude::*;
use std::time::Instant;

mod local_global;
mod newton;
mod newton_block;
mod reweight;
mod seam_split;

pub use local_global::{HANDOVER_DECREASE, HANDOVER_WINDOW};
pub use reweight::LAWSON_ROUNDS;

/// Options of [`Garment::solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct GarmentOptions {
    /// The per-piece solver settings (the separate flattening, and the method and shear
    /// limit of the joint local steps).
    pub solver: SolverOptions,
    /// Seam weight w relative to the cotangent weights (default 1000; > 0).
    pub seam_weight: f64,
    /// Most joint iterations (default 500).
    pub max_iterations: u32,
    /// Stop the local–global phase once every seam's relative length difference
    /// |S_a − S_b| / max(S_a, S_b) is at most this (default 1e-4, a tenth of a millimetre
    /// per metre of seam and ten times below the 0.1 % a seam is allowed) and the joint
    /// objective E has settled by the library's quality rule, `flatten::stop`'s
    /// `objective_settled`: the windowed relative-decrease test of quasi-Newton codes (E
    /// fell by at most 2 % over the last 40 iterations, 0.05 % per iteration on average)
    /// or E per unit of weighted area at rounding level. With the Newton polish after it
    /// (`newton_iterations` > 0, Chebyshev) the phase hands over earlier, once E no longer
    /// halves over 10 iterations (see `joint::local_global`). Both parts are needed: the
    /// seams match within the first tens of iterations while the faces are still giving up
    /// the separate solution's strain, and a settled E with open seams is the penalty's
    /// equilibrium for a too small seam weight, which more iterations do not close.
    pub seam_tolerance: f64,
    /// Balance the pieces' relative errors (default true): the faces of piece p are
    /// weighted by c_p = e_max / max(e_p, e_max / max_balance) (e_p its separate
    /// error_avg, e_max the largest), so E sums each piece's error relative to its own
    /// separate one — but a piece is never held to less than 1/max_balance of the worst
    /// piece's error. Without it (all c_p = 1, the least total error) the seams'
    /// compromise lands about equally on all pieces, which multiplies the error of a piece
    /// that is nearly exact on its own many times (the bodice's back: 34×); with weights
    /// 1/e_p unbounded the distorted pieces take all of it. These are the starting
    /// weights: the Newton polish adapts them where they leave a piece over
    /// `piece_error_ratio` (Lawson's rounds, see [`LAWSON_ROUNDS`]).
    pub balance: bool,
    /// The largest face weight the balance gives a piece, the bound on c_p above (default
    /// [`MAX_BALANCE`]; a finite number ≥ 1): how much more a nearly exact piece resists
    /// the seams' compromise than the worst piece.
    pub max_balance: f64,
    /// L-BFGS history of the joint iterations (default 0: Anderson acceleration with
    /// `solver.anderson_history`, as the separate flattening uses; at most 50). With m > 0
    /// each iteration tries the L-BFGS candidate with the pieces' global matrices as the
    /// initial inverse Hessian (Liu et al. 2017, "Quasi-Newton methods for real-time
    /// simulation of hyperelastic materials"; the two-loop recursion of
    /// `flatten::quasi_newton`) under a backtracking Armijo test, else the plain step, so E
    /// stays non-increasing. It reaches the joint optimum in far fewer iterations than
    /// Anderson's extrapolation, but the default stop rule fires before either has
    /// converged, so it pays only with a larger `max_iterations`.
    pub lbfgs_history: u32,
    /// Solve each seam's common length exactly in every global step (default false; the
    /// seams with `match_points` keep the plain step): the bordered global step of the
    /// module documentation, a static condensation costing one extra solve per seam side
    /// and iteration. Used with Anderson (`lbfgs_history` 0) only: the L-BFGS gradient is
    /// that of the plain step. Measured no nearer the optimum at the default stop.
    pub seam_split: bool,
    /// Most joint Newton steps after the local–global phase stops (default
    /// [`NEWTON_ITERATIONS`]; 0 turns the polish off; Chebyshev only): a
    /// Levenberg–Marquardt step on all pieces at once with the projected-Newton Hessian of
    /// the faces and the seams' rank-one coupling (see `joint::newton`), which moves the
    /// pieces' in-plane bending and the seams together where local–global steps creep.
    /// It runs only while some piece is off its quality (see `piece_error_ratio`) and
    /// stops earlier once a step lowers E by less than a 1e-12 fraction: this is a cap.
    /// It lowers the same objective as the local–global phase, whose default stop fires
    /// far from its optimum (the bodice from 2.79× / 13.3× of its own errors to 1.99× /
    /// 2.00×). At that optimum a piece sewn to a fuller one takes up the extra seam length
    /// by shearing its weave, as fabric eases, so its outline is wider than its separate
    /// flattening's; `solver.shear_limit_deg` bounds that shear.
    pub newton_iterations: u32,
    /// The quality the Newton polish works towards (default [`PIECE_ERROR_RATIO`]; a
    /// finite number ≥ 0, 0 = polish to the other stops): the joint phase asks for matched
    /// seams with every piece close to its own separate quality, so the polish runs while
    /// some piece's joint error_avg exceeds this factor of its reference
    /// max(e_p, e_max · [`EXACT_PIECE`]) — its own separate error, floored so that a piece
    /// exact to rounding on its own is not held to a multiple of its rounding error (the
    /// balance's floor e_max / max_balance was measured too lenient: the bodice's back,
    /// 13× its own error, is 1.35× of it) — and stops once every piece is within it.
    /// Where the polish under the balance's weights stops short of it (E settled, or the
    /// largest ratio no longer falling), it raises the weights of the pieces over it by
    /// Lawson's update and continues, at most [`LAWSON_ROUNDS`] times (see
    /// [`GarmentSolution::reweighted_at`]; 0 here turns the rounds off).
    pub piece_error_ratio: f64,
    /// The Newton polish's work budget (default [`NEWTON_WORK`]): the steps' face counts
    /// (the faces of the pieces each step moves, failed attempts included) sum to at most
    /// this. A step costs about its pieces' faces (their blocks' assembly, factorisation
    /// and line search), so this bounds the polish's time on a garment of large pieces
    /// where the step cap alone would not (a hundred steps on every piece of a garment of
    /// 10 pieces of 100k faces would take many minutes), while keeping the result
    /// independent of the machine and its load.
    pub newton_work: u64,
}

/// Why the Newton polish stopped ([`GarmentSolution::newton_stop`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewtonStop {
    /// It did not run (`newton_iterations` 0, or a method other than Chebyshev).
    Off,
    /// Every piece within [`GarmentOptions::piece_error_ratio`] of its reference.
    Quality,
    /// A step lowered E by less than a 1e-12 fraction, or no descent step was found, in
    /// the last Lawson round; or that round's largest ratio to the allowed error stopped
    /// falling (over `PLATEAU_WINDOW` steps) and it was not lower than the round before.
    Stalled,
    /// [`GarmentOptions::newton_iterations`] steps were taken.
    Cap,
    /// The next step would exceed [`GarmentOptions::newton_work`].
    Budget,
}

impl NewtonStop {
    /// The lower-case name reports use: "off", "quality", "stalled", "cap", "budget".
    pub fn name(self) -> &'static str {
        match self {
            NewtonStop::Off => "off",
            NewtonStop::Quality => "quality",
            NewtonStop::Stalled => "stalled",
            NewtonStop::Cap => "cap",
            NewtonStop::Budget => "budget",
        }
    }
}

/// The default of [`GarmentOptions::newton_work`]: a hundred steps on one piece of 20k
/// faces, a few seconds on one core.
pub const NEWTON_WORK: u64 = 2_000_000;

/// The default cap on [`GarmentOptions::newton_iterations`]: reached only by a polish that
/// keeps some piece over [`GarmentOptions::piece_error_ratio`] (the test garments stop on
/// their quality before it: the bodice after 46 steps, the three-piece garment after 95).
pub const NEWTON_ITERATIONS: u32 = 100;

/// The default of [`GarmentOptions::piece_error_ratio`]: below the 3× of its own error a
/// piece may reach in the joint solve, with margin.
pub const PIECE_ERROR_RATIO: f64 = 2.0;

/// The reference error of a piece for [`GarmentOptions::piece_error_ratio`] is at least
/// this fraction of the worst piece's separate error: a piece exact to rounding on its own
/// is not held to a multiple of its rounding error.
pub const EXACT_PIECE: f64 = 1e-3;

/// The largest face weight [`GarmentOptions::balance`] gives a piece.
pub const MAX_BALANCE: f64 = 4.0;

/// The per-piece face weights c_p (see [`GarmentOptions::balance`]).
fn piece_weights(separate: &[ErrorSummary], balance: bool, max_balance: f64) -> Vec<f64> {
    let largest = separate.iter().map(|e| e.error_avg).fold(0.0, f64::max);
    separate
        .iter()
        .map(|e| {
            if balance && largest > 0.0 && largest.is_finite() {
                largest / e.error_avg.max(largest / max_balance)
            } else {
                1.0
            }
        })
        .collect()
}

impl Default for GarmentOptions {
    fn default() -> GarmentOptions {
        GarmentOptions {
            solver: SolverOptions::default(),
            seam_weight: 1000.0,
            max_iterations: 500,
            seam_tolerance: 1e-4,
            balance: true,
            max_balance: MAX_BALANCE,
            lbfgs_history: 0,
            seam_split: false,
            newton_iterations: NEWTON_ITERATIONS,
            piece_error_ratio: PIECE_ERROR_RATIO,
            newton_work: NEWTON_WORK,
        }
    }
}

impl GarmentOptions {
    /// Refuses values out of range.
    pub fn check(&self) -> Result<()> {
        self.solver.check()?;
        if self.solver.method == Method::Lscm {
            return Err(Error::invalid_argument(
                "a garment needs an iterating method (chebyshev or arap), not lscm",
            ));
        }
        if !(self.seam_weight.is_finite() && self.seam_weight > 0.0) {
            return Err(Error::invalid_argument(format!(
                "the seam weight must be positive and finite, got {}",
                self.seam_weight
            )));
        }
        if !(self.max_balance.is_finite() && self.max_balance >= 1.0) {
            return Err(Error::invalid_argument(format!(
                "the largest balance weight must be a finite number >= 1, got {}",
                self.max_balance
            )));
        }
        if self.newton_iterations > 10_000 {
            return Err(Error::invalid_argument(format!(
                "newton_iterations must be at most 10000, got {}",
                self.newton_iterations
            )));
        }
        if !(self.piece_error_ratio.is_finite() && self.piece_error_ratio >= 0.0) {
            return Err(Error::invalid_argument(format!(
                "piece_error_ratio must be a finite number >= 0, got {}",
                self.piece_error_ratio
            )));
        }
        if self.lbfgs_history > 50 {
            return Err(Error::invalid_argument(format!(
                "lbfgs_history must be at most 50, got {}",
                self.lbfgs_history
            )));
        }
        if !(self.seam_tolerance.is_finite() && self.seam_tolerance >= 0.0) {
            return Err(Error::invalid_argument(format!(
                "the seam tolerance must be a finite number >= 0, got {}",
                self.seam_tolerance
            )));
        }
        Ok(())
    }
}

/// One piece of a solved garment.
#[derive(Debug, Clone)]
pub struct PieceSolution {
    pub name: String,
    /// The cut pattern: `finished_uv` scaled for shrinkage (see [`shrinkage`]).
    pub uv: Vec<[f64; 2]>,
    /// The flattening at finished size (what the errors and seam lengths measure).
    pub finished_uv: Vec<[f64; 2]>,
    /// The Chebyshev error of `finished_uv`, with its flips and outline overlaps.
    pub error: ErrorSummary,
    /// The piece flattened on its own (the joint solve's start): its uv, report and error.
    pub separate_uv: Vec<[f64; 2]>,
    pub separate_report: Report,
    pub separate_error: ErrorSummary,
    /// Where the warp runs against the piece's grain in `finished_uv` (None without one).
    pub grain: Option<GrainReport>,
    /// `[warp_pct, weft_pct]` applied.
    pub shrinkage: [f64; 2],
}

/// A solved garment.
#[derive(Debug, Clone)]
pub struct GarmentSolution {
    pub pieces: Vec<PieceSolution>,
    pub seams: Vec<SeamReport>,
    /// Joint local–global iterations run.
    pub iterations: u32,
    /// Joint Newton steps accepted after them (see [`GarmentOptions::newton_iterations`]).
    pub newton_iterations: u32,
    /// Why the Newton polish stopped.
    pub newton_stop: NewtonStop,
    /// Whether the stop rule was met (else `max_iterations` ended the run).
    pub converged: bool,
    /// E after each iteration's local step: non-increasing except at `reweighted_at`.
    pub objective_history: Vec<f64>,
    /// Where the Newton polish changed the piece weights (Lawson's rounds, see
    /// [`LAWSON_ROUNDS`]): each k is the index into `objective_history` of E at the same
    /// uv as entry k − 1 under the new weights (an extra entry, no step). E is
    /// non-increasing between them.
    pub reweighted_at: Vec<usize>,
    /// The index into `objective_history` of the returned state: the last entry, unless
    /// the polish's last round did not lower the largest error ratio and its start (the
    /// previous round's end) was kept.
    pub kept_at: usize,
    /// The face weight c_p of each piece in the returned state (the balance's, or as the
    /// polish's rounds changed them).
    pub piece_weights: Vec<f64>,
    /// The largest relative seam length difference of the result.
    pub max_seam_mismatch: f64,
    /// Seconds of the separate flattenings and of the joint iterations.
    pub seconds_separate: f64,
    pub seconds_joint: f64,
}

/// Flattens `garment` (already validated) jointly: the separate phase, the local–global
/// phase, then the Newton polish.
pub fn solve(garment: &Garment, options: &GarmentOptions) -> Result<GarmentSolution> {
    options.check()?;
    let clock = Instant::now();
    let solvers = separate_phase(garment, options)?;
    let separate_error: Vec<ErrorSummary> = solvers.iter().map(|(s, _)| s.error()).collect();
    let seconds_separate = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let separate_uv: Vec<Vec<[f64; 2]>> = solvers.iter().map(|(s, _)| s.uv().to_vec()).collect();
    let seams = SeamEdges::new(garment);
    let piece_weight = piece_weights(&separate_error, options.balance, options.max_balance);
    let mut systems = piece_systems(garment, &solvers, &seams, &piece_weight, options)?;
    let joint = Joint {
        garment,
        seams: &seams,
        piece_weight: &piece_weight,
        seam_weight: options.seam_weight,
        method: options.solver.method,
        range: options.solver.yarn_angle_range(),
    };
    let polish = options.newton_iterations > 0 && options.solver.method == Method::Chebyshev;
    let (energy, flipped) = joint.local_step(&separate_uv, &mut systems);
    let mut state = State {
        uv: separate_uv.clone(),
        energy,
        flipped,
        history: vec![energy],
    };
    let (iterations, converged) =
        local_global::run(&joint, options, polish, &mut state, &mut systems)?;
    let rounds = if polish {
        polish_phase(&joint, options, &separate_error, &mut state, &mut systems)?
    } else {
        reweight::Rounds {
            iterations: 0,
            stop: NewtonStop::Off,
            reweighted_at: Vec::new(),
            weights: piece_weight.clone(),
            kept_at: state.history.len() - 1,
        }
    };
    let seconds_joint = clock.elapsed().as_secs_f64();
    let pieces = piece_solutions(garment, solvers, state.uv, separate_uv, &separate_error)?;
    let reports = seam_reports(garment, &pieces);
    let max_seam_mismatch = reports
        .iter()
        .map(|r| r.relative_difference)
        .fold(0.0, f64::max);
    Ok(GarmentSolution {
        pieces,
        seams: reports,
        iterations,
        newton_iterations: rounds.iterations,
        newton_stop: rounds.stop,
        converged,
        objective_history: state.history,
        reweighted_at: rounds.reweighted_at,
        kept_at: rounds.kept_at,
        piece_weights: rounds.weights,
        max_seam_mismatch,
        seconds_separate,
        seconds_joint,
    })
}

/// Every piece flattened on its own ([`Solver`], with its grain), in parallel: the joint
/// solve's start and the reference of each piece's quality.
fn separate_phase(garment: &Garment, options: &GarmentOptions) -> Result<Vec<(Solver, Report)>> {
    let separate: Vec<Result<(Solver, Report)>> = crate::parallel::install(|| {
        garment
            .pieces
            .par_iter()
            .map(|piece| {
                let mut constraints = Constraints::new();
                if let Some(g) = piece.grain {
                    constraints.set_grain(g.direction, g.at_vertex);
                }
                let mut solver = Solver::new(&piece.mesh, &constraints, &options.solver)?;
                let report = solver.flatten()?;
                Ok((solver, report))
            })
            .collect()
    });
    garment
        .pieces
        .iter()
        .zip(separate)
        .map(|(piece, result)| {
            result.map_err(|mut e| {
                e.message = format!("piece {:?}: {}", piece.name, e.message);
                e
            })
        })
        .collect()
}

/// Each piece's prefactored joint system (faces weighted by `piece_weight`, its seam
/// edges, the grain line of its separate solver).
fn piece_systems(
    garment: &Garment,
    solvers: &[(Solver, Report)],
    seams: &SeamEdges,
    piece_weight: &[f64],
    options: &GarmentOptions,
) -> Result<Vec<PieceSystem>> {
    crate::parallel::install(|| {
        garment
            .pieces
            .par_iter()
            .enumerate()
            .map(|(k, p)| {
                let line = solvers[k].0.grain_line();
                let (c, w) = (piece_weight[k], options.seam_weight);
                PieceSystem::new(&p.mesh, seams.edges_of(k), c, w, line)
            })
            .collect::<Result<Vec<_>>>()
    })
}

/// The Newton polish from `state` (see [`GarmentOptions::newton_iterations`]): each
/// piece's allowed error is `piece_error_ratio` times its reference
/// max(e_p, e_max · [`EXACT_PIECE`]), the piece weights adapted in Lawson rounds (see
/// `joint::reweight`).
fn polish_phase(
    joint: &Joint,
    options: &GarmentOptions,
    separate_error: &[ErrorSummary],
    state: &mut State,
    systems: &mut [PieceSystem],
) -> Result<reweight::Rounds> {
    let largest = separate_error
        .iter()
        .map(|e| e.error_avg)
        .fold(0.0, f64::max);
    let allowed: Vec<f64> = separate_error
        .iter()
        .map(|e| options.piece_error_ratio * e.error_avg.max(largest * EXACT_PIECE))
        .collect();
    reweight::polish_rounds(joint, options, &allowed, state, systems)
}

/// The pieces of the solution at the joint `uv`, with their separate flattenings.
fn piece_solutions(
    garment: &Garment,
    solvers: Vec<(Solver, Report)>,
    uv: Vec<Vec<[f64; 2]>>,
    separate_uv: Vec<Vec<[f64; 2]>>,
    separate_error: &[ErrorSummary],
) -> Result<Vec<PieceSolution>> {
    let mut pieces = Vec::with_capacity(garment.pieces.len());
    let finished = solvers.into_iter().zip(uv).zip(separate_uv);
    for (k, (((mut solver, report), uv), separate_uv)) in finished.enumerate() {
        solver.set_uv(&uv)?;
        let s = garment.shrinkage_of(k);
        pieces.push(PieceSolution {
            name: garment.pieces[k].name.clone(),
            uv: shrinkage::cut_uv(&uv, s),
            error: solver.error(),
            separate_uv,
            separate_report: report,
            separate_error: separate_error[k],
            grain: solver.grain_report(),
            finished_uv: uv,
            shrinkage: s,
        });
    }
    Ok(pieces)
}

/// The joint state: the pieces' uv, and the objective and flipped faces of the local step
/// the systems hold for it, with E's history.
struct State {
    uv: Vec<Vec<[f64; 2]>>,
    energy: f64,
    flipped: u32,
    history: Vec<f64>,
}

fn flatten_into(uv: &[Vec<[f64; 2]>], out: &mut [f64]) {
    let mut k = 0;
    for w in uv.iter().flatten() {
        out[k] = w[0];
        out[k + 1] = w[1];
        k += 2;
    }
}

fn unflatten_from(flat: &[f64], uv: &mut [Vec<[f64; 2]>]) {
    let mut k = 0;
    for w in uv.iter_mut().flatten() {
        *w = [flat[k], flat[k + 1]];
        k += 2;
    }
}

/// What every iteration needs besides the state.
struct Joint<'a> {
    garment: &'a Garment,
    seams: &'a SeamEdges,
    piece_weight: &'a [f64],
    seam_weight: f64,
    method: Method,
    range: (f64, f64),
}

impl Joint<'_> {
    /// The local step of seams and faces at `uv`: the objective E and the flipped faces.
    fn local_step(&self, uv: &[Vec<[f64; 2]>], systems: &mut [PieceSystem]) -> (f64, u32) {
        self.local_step_of(uv, systems, None)
    }

    /// [`local_step`](Self::local_step) redoing only the faces of the pieces `moved`
    /// marks (all with None): the others keep their last local step, which is theirs at
    /// `uv` when their uv has not changed since.
    fn local_step_of(
        &self,
        uv: &[Vec<[f64; 2]>],
        systems: &mut [PieceSystem],
        moved: Option<&[bool]>,
    ) -> (f64, u32) {
        let seam_energy = self.seams.local_step(uv, systems);
        let (method, range) = (self.method, self.range);
        let faces: Vec<(f64, u32)> = crate::parallel::install(|| {
            systems
                .par_iter_mut()
                .zip(self.garment.pieces.par_iter())
                .zip(uv.par_iter())
                .enumerate()
                .map(|(k, ((s, p), uv))| {
                    if moved.map_or(true, |m| m[k]) {
                        s.last_local = s.local_step(method, p.mesh.triangles(), uv, range);
                    }
                    s.last_local
                })
                .collect()
        });
        let face_energy: f64 = faces
            .iter()
            .zip(self.piece_weight)
            .map(|((e, _), c)| c * e)
            .sum();
        let flipped = faces.iter().map(|f| f.1).sum();
        (face_energy + self.seam_weight * seam_energy, flipped)
    }

    /// Every piece's global step, into `uv`.
    fn global_step(&self, uv: &mut [Vec<[f64; 2]>], systems: &mut [PieceSystem]) -> Result<()> {
        let solved: Vec<Result<()>> = crate::parallel::install(|| {
            systems
                .par_iter_mut()
                .zip(self.garment.pieces.par_iter())
                .zip(uv.par_iter_mut())
                .map(|((s, p), uv)| s.global_step(p.mesh.triangles(), uv))
                .collect()
        });
        for (piece, r) in self.garment.pieces.iter().zip(solved) {
            r.map_err(|mut e| {
                e.message = format!("piece {:?}: joint global step: {}", piece.name, e.message);
                e
            })?;
        }
        Ok(())
    }
}

impl Joint<'_> {
    /// The objective's half-gradient g = −L f at fixed targets (L each piece's global
    /// matrix, f = G(x) − x its plain step's residual), flattened like `residual`.
    fn half_gradient(&self, residual: &[f64], systems: &[PieceSystem], out: &mut [f64]) {
        let mut offset = 0;
        let mut ranges = Vec::with_capacity(systems.len());
        for s in systems {
            let len = 2 * s.unknown.len();
            ranges.push(offset..offset + len);
            offset += len;
        }
        let mut outs: Vec<&mut [f64]> = Vec::with_capacity(systems.len());
        let mut rest = out;
        for r in &ranges {
            let (head, tail) = rest.split_at_mut(r.len());
            outs.push(head);
            rest = tail;
        }
        crate::parallel::install(|| {
            systems
                .par_iter()
                .zip(ranges.par_iter())
                .zip(outs.par_iter_mut())
                .for_each(|((s, r), out)| s.half_gradient(&residual[r.clone()], out))
        });
    }
}

/// The seams as edge lists: per seam and side, the (piece, slot) of each edge, where the
/// slot indexes the piece's [`PieceSystem::edges`].
struct SeamEdges {
    /// Per piece, its seam edges `[p, q]` in path order.
    edges: Vec<Vec<[u32; 2]>>,
    /// Per seam: the piece of each side, the slots of each side's edges, match_points.
    seams: Vec<([usize; 2], [Vec<usize>; 2], bool)>,
}

impl SeamEdges {
    fn new(garment: &Garment) -> SeamEdges {
        let mut edges = vec![Vec::new(); garment.pieces.len()];
        let seams = garment
            .seams
            .iter()
            .map(|seam| {
                let mut slots = [Vec::new(), Vec::new()];
                for (side, slots) in [&seam.a, &seam.b].into_iter().zip(&mut slots) {
                    for e in side.vertices.windows(2) {
                        slots.push(edges[side.piece].len());
                        edges[side.piece].push([e[0], e[1]]);
                    }
                }
                ([seam.a.piece, seam.b.piece], slots, seam.match_points)
            })
            .collect();
        SeamEdges { edges, seams }
    }

    fn edges_of(&self, piece: usize) -> &[[u32; 2]] {
        &self.edges[piece]
    }

    /// The uv vector of edge `slot` of `piece`.
    fn vector(&self, uv: &[Vec<[f64; 2]>], piece: usize, slot: usize) -> [f64; 2] {
        let [p, q] = self.edges[piece][slot];
        let (a, b) = (uv[piece][p as usize], uv[piece][q as usize]);
        [b[0] - a[0], b[1] - a[1]]
    }

    /// The uv lengths of both sides of seam `s`.
    fn side_lengths(&self, uv: &[Vec<[f64; 2]>], s: usize) -> [f64; 2] {
        let (pieces, slots, _) = &self.seams[s];
        std::array::from_fn(|side| {
            slots[side]
                .iter()
                .map(|&e| norm(self.vector(uv, pieces[side], e)))
                .sum()
        })
    }

    /// The largest relative length difference over the seams.
    fn max_mismatch(&self, uv: &[Vec<[f64; 2]>]) -> f64 {
        (0..self.seams.len())
            .map(|s| {
                let [a, b] = self.side_lengths(uv, s);
                (a - b).abs() / a.max(b)
            })
            .fold(0.0, f64::max)
    }

    /// The seams' local step: writes every edge's target into its piece's system and
    /// returns Σ |e − t|² over all seam edges.
    fn local_step(&self, uv: &[Vec<[f64; 2]>], systems: &mut [PieceSystem]) -> f64 {
        let mut energy = 0.0;
        for (s, (pieces, slots, match_points)) in self.seams.iter().enumerate() {
            // Per side, the new length of each edge.
            let lengths: [Vec<f64>; 2] = std::array::from_fn(|side| {
                slots[side]
                    .iter()
                    .map(|&e| norm(self.vector(uv, pieces[side], e)))
                    .collect()
            });
            let targets: [Vec<f64>; 2] = if *match_points {
                let mean: Vec<f64> = lengths[0]
                    .iter()
                    .zip(&lengths[1])
                    .map(|(a, b)| 0.5 * (a + b))
                    .collect();
                [mean.clone(), mean]
            } else {
                let [sa, sb] = self.side_lengths(uv, s);
                let lambda = (sa - sb) / (lengths[0].len() + lengths[1].len()) as f64;
                [
                    lengths[0].iter().map(|l| l - lambda).collect(),
                    lengths[1].iter().map(|l| l + lambda).collect(),
                ]
            };
            for side in 0..2 {
                let piece = pieces[side];
                for (k, &e) in slots[side].iter().enumerate() {
                    let v = self.vector(uv, piece, e);
                    let (len, target) = (lengths[side][k], targets[side][k].max(0.0));
                    let (t, dir) = if len > 0.0 {
                        (
                            [v[0] * target / len, v[1] * target / len],
                            [v[0] / len, v[1] / len],
                        )
                    } else {
                        ([0.0, 0.0], [0.0, 0.0])
                    };
                    systems[piece].edge_target[e] = t;
                    systems[piece].edge_dir[e] = dir;
                    energy += (v[0] - t[0]).powi(2) + (v[1] - t[1]).powi(2);
                }
            }
        }
        energy
    }
}

fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

/// The v system of a piece with a grain line: its factor, its anchor column and the line.
struct VSystem {
    chol: SparseCholesky,
    /// The upper triangle of its matrix (for the half-gradient).
    upper: Vec<(u32, u32, f64)>,
    anchor_column: Vec<(u32, f64)>,
    line: GrainLine,
}

/// One piece's part of the joint solve: its prefactored system and per-face state.
///
/// A piece flattened with a grain direction keeps its separate solve's grain line (see
/// `flatten::grain_line`): the same penalty on ∂v/∂s along the warp generator through the
/// grain vertex, weighted like the piece's faces by c_p, so the seams cannot turn the warp
/// off the grain there. It only enters the v system, which then has its own factorisation.
struct PieceSystem {
    geometry: FaceGeometry,
    /// Per vertex its unknown, or `u32::MAX` (the anchor, unused vertices).
    unknown: Vec<u32>,
    anchor: u32,
    /// The anchor's column of the full matrix: (unknown, value).
    anchor_column: Vec<(u32, f64)>,
    chol: SparseCholesky,
    /// The upper triangle of `chol`'s matrix, duplicates summed by the factorisation (for
    /// the half-gradient).
    upper: Vec<(u32, u32, f64)>,
    /// With a grain line: the v system (`chol` then solves u alone), its anchor column and
    /// the line.
    v_system: Option<VSystem>,
    /// The piece's face weight c_p and the seam weight w.
    faces: f64,
    weight: f64,
    edges: Vec<[u32; 2]>,
    edge_target: Vec<[f64; 2]>,
    /// The unit direction ê of each edge's target (zero for a zero-length edge).
    edge_dir: Vec<[f64; 2]>,
    targets: Vec<Mat2>,
    yarn: Vec<YarnAngle>,
    distance: Vec<f64>,
    /// Per vertex right-hand side (u, v), then the column-major system right-hand side.
    vertex_rhs: Vec<[f64; 2]>,
    rhs: Vec<f64>,
    /// What the last local step returned (its face energy and flipped faces).
    last_local: (f64, u32),
}

impl PieceSystem {
    fn new(
        mesh: &Mesh,
        edges: &[[u32; 2]],
        faces: f64,
        weight: f64,
        line: Option<&GrainLine>,
    ) -> Result<PieceSystem> {
        let geometry = FaceGeometry::new(mesh);
        let n = mesh.vertex_count();
        let mut used = vec![false; n];
        for t in mesh.triangles() {
            t.iter().for_each(|&v| used[v as usize] = true);
        }
        let anchor = used.iter().position(|&u| u).unwrap_or(0) as u32;
        let mut unknown = vec![u32::MAX; n];
        let mut m = 0u32;
        for v in 0..n {
            if used[v] && v as u32 != anchor {
                unknown[v] = m;
                m += 1;
            }
        }
        let mut upper: Vec<(u32, u32, f64)> = Vec::with_capacity(6 * mesh.triangle_count());
        let mut anchor_column = Vec::new();
        type Column = Vec<(u32, f64)>;
        let add = |a: u32, b: u32, value: f64, (upper, column): (&mut Vec<_>, &mut Column)| {
            let (ia, ib) = (unknown[a as usize], unknown[b as usize]);
            match (ia == u32::MAX, ib == u32::MAX) {
                (false, false) if ia <= ib => upper.push((ia, ib, value)),
                (false, true) if b == anchor => column.push((ia, value)),
                _ => {}
            }
        };
        for (t, tri) in mesh.triangles().iter().enumerate() {
            let g = &geometry.grad[t];
            let a = geometry.area[t];
            for i in 0..3 {
                for j in 0..3 {
                    let value = faces * a * (g[i][0] * g[j][0] + g[i][1] * g[j][1]);
                    add(tri[i], tri[j], value, (&mut upper, &mut anchor_column));
                }
            }
        }
        for &[p, q] in edges {
            for (a, b, value) in [
                (p, p, weight),
                (q, q, weight),
                (p, q, -weight),
                (q, p, -weight),
            ] {
                add(a, b, value, (&mut upper, &mut anchor_column));
            }
        }
        let line = line.filter(|l| !l.is_empty());
        let v_system = match line {
            Some(line) => {
                let mut upper_v = upper.clone();
                let mut anchor_v = anchor_column.clone();
                for (t, form) in line.terms() {
                    let tri = mesh.triangles()[t];
                    for i in 0..3 {
                        for j in 0..3 {
                            let value = faces * form[i][j];
                            add(tri[i], tri[j], value, (&mut upper_v, &mut anchor_v));
                        }
                    }
                }
                let chol_v = SparseCholesky::factor(m as usize, upper_v.clone(), 1)?;
                Some(VSystem {
                    chol: chol_v,
                    upper: upper_v,
                    anchor_column: anchor_v,
                    line: line.clone(),
                })
            }
            None => None,
        };
        let columns = if line.is_some() { 1 } else { 2 };
        let chol = SparseCholesky::factor(m as usize, upper.clone(), columns)?;
        let f = mesh.triangle_count();
        Ok(PieceSystem {
            geometry,
            unknown,
            anchor,
            anchor_column,
            chol,
            upper,
            v_system,
            faces,
            weight,
            edges: edges.to_vec(),
            edge_target: vec![[0.0; 2]; edges.len()],
            edge_dir: vec![[0.0; 2]; edges.len()],
            targets: vec![[0.0; 4]; f],
            yarn: vec![[f64::NAN; 2]; f],
            distance: vec![0.0; f],
            vertex_rhs: vec![[0.0; 2]; n],
            rhs: vec![0.0; 2 * m as usize],
            last_local: (0.0, 0),
        })
    }

    /// The faces' local step; returns Σ A_f ‖B_f − Y_f‖² (plus the grain line's penalty,
    /// which the local step does not change) and the flipped faces.
    fn local_step(
        &mut self,
        method: Method,
        triangles: &[[u32; 3]],
        uv: &[[f64; 2]],
        range: (f64, f64),
    ) -> (f64, u32) {
        let flipped = local_step(
            method,
            &self.geometry,
            triangles,
            uv,
            range,
            LocalOutputs {
                targets: &mut self.targets,
                yarn: &mut self.yarn,
                distance_sq: &mut self.distance,
            },
        );
        let (area, distance) = (&self.geometry.area, &self.distance);
        let mut energy = deterministic_sum(distance.len(), |t| area[t] * distance[t]);
        if let Some(v) = &self.v_system {
            energy += v.line.energy(triangles, uv);
        }
        (energy, flipped)
    }

    /// −L f for this piece's residual `f` (vertex-interleaved u, v), into `out` in the same
    /// layout; zero at the anchor and unused vertices, which do not move.
    fn half_gradient(&self, f: &[f64], out: &mut [f64]) {
        let m = self.rhs.len() / 2;
        let reduced = |axis: usize| {
            let mut x = vec![0.0; m];
            for (v, &i) in self.unknown.iter().enumerate() {
                if i != u32::MAX {
                    x[i as usize] = f[2 * v + axis];
                }
            }
            x
        };
        let apply = |upper: &[(u32, u32, f64)], x: &[f64]| {
            let mut y = vec![0.0; m];
            for &(i, j, value) in upper {
                let (i, j) = (i as usize, j as usize);
                y[i] += value * x[j];
                if i != j {
                    y[j] += value * x[i];
                }
            }
            y
        };
        let gu = apply(&self.upper, &reduced(0));
        let gv = match &self.v_system {
            Some(system) => apply(&system.upper, &reduced(1)),
            None => apply(&self.upper, &reduced(1)),
        };
        for (v, &i) in self.unknown.iter().enumerate() {
            let (u, w) = match i {
                u32::MAX => (0.0, 0.0),
                i => (-gu[i as usize], -gv[i as usize]),
            };
            out[2 * v] = u;
            out[2 * v + 1] = w;
        }
    }

    /// The exact minimiser of E over this piece's uv for the current targets, into `uv`
    /// (left unchanged on failure).
    fn global_step(&mut self, triangles: &[[u32; 3]], uv: &mut [[f64; 2]]) -> Result<()> {
        self.vertex_rhs.iter_mut().for_each(|b| *b = [0.0; 2]);
        for (t, tri) in triangles.iter().enumerate() {
            let a = self.faces * self.geometry.area[t];
            let (g, y) = (&self.geometry.grad[t], &self.targets[t]);
            for k in 0..3 {
                let b = &mut self.vertex_rhs[tri[k] as usize];
                b[0] += a * (y[0] * g[k][0] + y[1] * g[k][1]);
                b[1] += a * (y[2] * g[k][0] + y[3] * g[k][1]);
            }
        }
        for (&[p, q], t) in self.edges.iter().zip(&self.edge_target) {
            for (axis, t) in t.iter().enumerate() {
                self.vertex_rhs[q as usize][axis] += self.weight * t;
                self.vertex_rhs[p as usize][axis] -= self.weight * t;
            }
        }
        self.solve_vertex_rhs(Some(uv[self.anchor as usize]))?;
        let m = self.rhs.len() / 2;
        for (v, &i) in self.unknown.iter().enumerate() {
            if i != u32::MAX {
                uv[v] = [self.rhs[i as usize], self.rhs[m + i as usize]];
            }
        }
        Ok(())
    }

    /// Solves the piece's system for `vertex_rhs` into `rhs` (u column, then v), the
    /// anchor held at `anchor` (None: at zero, for a response to a right-hand side
    /// change).
    fn solve_vertex_rhs(&mut self, anchor: Option<[f64; 2]>) -> Result<()> {
        let m = self.rhs.len() / 2;
        for (v, &i) in self.unknown.iter().enumerate() {
            if i != u32::MAX {
                self.rhs[i as usize] = self.vertex_rhs[v][0];
                self.rhs[m + i as usize] = self.vertex_rhs[v][1];
            }
        }
        if let Some(fixed) = anchor {
            for &(i, value) in &self.anchor_column {
                self.rhs[i as usize] -= value * fixed[0];
            }
            let v_column = match &self.v_system {
                Some(v) => &v.anchor_column,
                None => &self.anchor_column,
            };
            for &(i, value) in v_column {
                self.rhs[m + i as usize] -= value * fixed[1];
            }
        }
        match &mut self.v_system {
            Some(system) => {
                let (u, v) = self.rhs.split_at_mut(m);
                self.chol.solve_in_place(u, 1)?;
                system.chol.solve_in_place(v, 1)?;
            }
            None => self.chol.solve_in_place(&mut self.rhs, 2)?,
        }
        if let Some(k) = self.rhs.iter().position(|x| !x.is_finite()) {
            return Err(Error::solve_failed(format!(
                "the solution of unknown {} is not finite",
                k % m.max(1)
            )));
        }
        Ok(())
    }

    /// The response of the piece's uv to the right-hand side `load` (per vertex), into
    /// `out` (zero at the anchor and unused vertices).
    fn response(&mut self, load: &[[f64; 2]], out: &mut [[f64; 2]]) -> Result<()> {
        self.vertex_rhs.copy_from_slice(load);
        self.solve_vertex_rhs(None)?;
        let m = self.rhs.len() / 2;
        for (v, &i) in self.unknown.iter().enumerate() {
            out[v] = match i {
                u32::MAX => [0.0; 2],
                i => [self.rhs[i as usize], self.rhs[m + i as usize]],
            };
        }
        Ok(())
    }
}
