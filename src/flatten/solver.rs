//! The local–global loop (paper Sec. 4) with a precompute/solve split and a step API.
//!
//! `Solver::new` validates the mesh and the constraints and precomputes the per-face
//! geometry; the global system is factored once, on the first iteration. Each iteration:
//! local step (per face, in parallel: project B_t onto the method's target set, warm-started
//! from the previous yarn angle), then the global solve, optionally Anderson-accelerated
//! behind an energy safeguard. The objective of uv_k is Σ A_t ‖B_t(uv_k) − Y_t‖² right
//! after its local step; neither step nor the safeguarded acceleration increases it, so
//! the history is non-increasing.

use super::anderson::Anderson;
use super::barrier::{apply_barrier, barrier_run_settled, OutlineBarrier};
use super::drape::default_yarn_length;
use super::drape::Seed;
use super::global::{GlobalStep, Gradient};
use super::grain::{draped_uv, seed_for, turn_to_grain, GrainReport};
use super::grain_line::GrainLine;
use super::injective::{
    faces_max_step_and_width, outline_contact_and_clearance, FACE_HORIZON, STEP_FRACTION,
};
use super::layout::{check_no_collapse, check_no_forced_fold, AxisLayout};
use super::local_step::{local_step, local_step_and_max_step, LocalOutputs, YarnAngle};
use super::lscm::{lscm, lscm_assemble, lscm_start};
use super::newton::NewtonPhase;
use super::options::{Method, Report, SolverOptions, StopRule};
use super::pins::geometric_anchor;
use super::quasi_newton::QuasiNewton;
use super::step_bound::StepBound;
use super::stop::{motion_floor_allowed, objective_settled, MOTION_FLOOR};
use super::tutte::tutte_embedding;
use crate::constraints::Constraints;
use crate::error::{Error, ErrorKind, Result};
use crate::fallible::{ensure_available, try_vec};
use crate::geometry::{uv_signed_area, FaceGeometry};
use crate::linalg::{deterministic_sum, join_if, Mat2, CHUNK, PARALLEL_SETUP_FROM_FACES};
use crate::mesh::{validate_with, Mesh, Topology};
use crate::metrics::{face_metrics, summarize, ErrorSummary, FaceMetrics};
use crate::outline::{edge_crossings, outline_edges, Overlaps};
use crate::parallel::prelude::*;
use std::ops::ControlFlow;
use std::time::Instant;

/// A flattening in progress. One solver is used by one thread at a time; distinct solvers
/// are independent.
pub struct Solver {
    /// The mesh as given (what `mesh()` returns and uv and pins are measured in).
    mesh: Mesh,
    /// The mesh the solver works on: `mesh` scaled by `1 / scale`, held only when
    /// `scale != 1` (see [`normalising_scale`]).
    normalised: Option<Mesh>,
    /// Internal lengths times `scale` are lengths of `mesh`: a power of two, exact.
    scale: f64,
    /// `uv` times `scale` (what `uv()` returns), kept only when `scale != 1`.
    uv_out: Vec<[f64; 2]>,
    topology: Topology,
    geometry: FaceGeometry,
    constraints: Constraints,
    options: SolverOptions,
    /// Where the draped start begins (from the grain, the grain curve or a yarn line).
    seed: Option<Seed>,
    /// Keeps the warp through the grain vertex on the grain; set by a draped start from
    /// a grain (see [`Solver::init_drape`]); part of the global step and of the objective.
    grain_line: Option<GrainLine>,
    global: Option<GlobalStep>,
    uv: Vec<[f64; 2]>,
    has_uv: bool,
    previous_uv: Vec<[f64; 2]>,
    yarn: Vec<YarnAngle>,
    targets: Vec<Mat2>,
    distance: Vec<f64>,
    /// Objective of `uv` with the current targets; NaN until the first local step.
    energy: f64,
    /// Faces of `uv` with det B ≤ 0.
    flipped: u32,
    anderson: Option<Anderson>,
    quasi_newton: Option<QuasiNewton>,
    /// L-BFGS buffers: per face B_t − Y_t; per vertex the objective's half-gradient and
    /// the plain step's residual G(x) − x.
    face_residual: Vec<Mat2>,
    gradient: Vec<[f64; 2]>,
    residual: Vec<[f64; 2]>,
    plain: Vec<[f64; 2]>,
    accelerated: Vec<[f64; 2]>,
    saved_yarn: Vec<YarnAngle>,
    timings: Timings,
    /// Set when acceleration met a chaotic trajectory (see the safeguard); cleared on start.
    acceleration_off: bool,
    history: Vec<f64>,
    /// The same objectives in the solver's units, for the stop rule: far from unit scale
    /// `history` (the caller's units) can underflow.
    energies: Vec<f64>,
    iterations: u32,
    /// The line search's step along the plain global step of this iteration when it was
    /// taken (else 1).
    plain_step: f64,
    /// The collapse barrier (see `barrier`) is part of the objective: set when the start
    /// had to be replaced by the Tutte embedding while `barrier_wanted`; cleared on every
    /// other start.
    barrier: bool,
    /// Set by `flatten` for its second injective attempt, when the flip-free line search
    /// alone stalled.
    barrier_wanted: bool,
    /// The outline part of the barrier and its load on the global step (with `barrier`).
    outline_barrier: Option<OutlineBarrier>,
    load: Vec<[f64; 2]>,
    /// The outline load of the uv of the last local step, and that uv: the last local step
    /// is the accepted point's, so the next global step can reuse its load.
    trial_load: Vec<[f64; 2]>,
    trial_load_uv: Vec<[f64; 2]>,
    /// Scratch for the face barrier's per-face terms.
    barrier_energy: Vec<f64>,
    /// Where the line search's exact tests can be skipped (see `step_bound`).
    step_bound: StepBound,
    /// Whether the last line search took its full step: the next one then runs its exact
    /// face test together with a speculative local step (see `safe_step_speculating`).
    last_step_uncut: bool,
    /// The fraction of its candidate step that this iteration took (1 unless the line
    /// search cut it).
    step_taken: f64,
    /// Iterations since the start whose step the line search cut below [`SHORT_STEP`].
    short_steps: u32,
    /// Whether the last `step` call ended on a stop rule.
    stop_rule_held: bool,
    /// The Newton phase (with `options.newton`), built on its first step; dropped on
    /// every start and with the grain line.
    newton: Option<NewtonPhase>,
    /// Set when the Newton phase's damping grew past use; cleared on start.
    newton_off: bool,
}

/// What [`Solver::make_start_injective`] did with the start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Replaced {
    /// The start was injective, or may not be replaced.
    Kept,
    /// By the LSCM start turned onto the grain.
    Lscm,
    /// By the Tutte embedding.
    Tutte,
}

const PER_VERTEX: &str = "the solver's per-vertex state";
const PER_FACE: &str = "the solver's per-face state";

/// A lower bound of the memory `Solver::new` needs at its peak (topology, face geometry,
/// the LSCM start, the assembled systems and their factors): 512 bytes per face and 256 per
/// vertex, under the peaks measured for whole flattenings (BENCHMARKS.md, "peak MB").
/// Checked before construction starts, so that a mesh that cannot fit fails with
/// `OutOfMemory` before the stages' small, infallible allocations are reached.
fn construction_peak(mesh: &Mesh) -> usize {
    mesh.triangle_count()
        .saturating_mul(512)
        .saturating_add(mesh.vertex_count().saturating_mul(256))
}

impl Solver {
    /// Checks the mesh (it must be a valid disk), the constraints and the options.
    pub fn new(mesh: &Mesh, constraints: &Constraints, options: &SolverOptions) -> Result<Solver> {
        options.check()?;
        ensure_available(construction_peak(mesh), "building the solver")?;
        let scale = normalising_scale(mesh);
        let normalised = (scale != 1.0).then(|| scaled_mesh(mesh, 1.0 / scale));
        let work = normalised.as_ref().unwrap_or(mesh);
        // The per-face geometry needs no valid topology (it is plain arithmetic on any
        // faces) and is discarded with an invalid mesh, so it is computed while the
        // mostly serial topology and validation run.
        let t = Instant::now();
        let parallel = mesh.triangle_count() >= PARALLEL_SETUP_FROM_FACES;
        let ((topology, report, validate), geometry) = join_if(
            parallel,
            || {
                let topology = Topology::new(work);
                let report = validate_with(work, &topology);
                (topology, report, t.elapsed().as_secs_f64())
            },
            || FaceGeometry::new(work),
        );
        if let Some(e) = report.first_error() {
            return Err(e);
        }
        let seed = seed_for(work, &topology, &geometry, constraints, options.method)?;
        // The grain curve is one warp yarn: its vertices share their v.
        let mut constraints = constraints.clone();
        if let Some(curve) = constraints.grain_curve().map(<[u32]>::to_vec) {
            constraints.same_v(&curve);
        }
        let n = mesh.vertex_count();
        let f = mesh.triangle_count();
        let mut solver = Solver {
            mesh: mesh.clone(),
            normalised,
            scale,
            uv_out: Vec::new(),
            topology,
            geometry,
            constraints,
            options: options.clone(),
            seed,
            grain_line: None,
            global: None,
            uv: try_vec(n, [0.0; 2], PER_VERTEX)?,
            has_uv: false,
            previous_uv: try_vec(n, [0.0; 2], PER_VERTEX)?,
            yarn: try_vec(f, [f64::NAN; 2], PER_FACE)?,
            targets: try_vec(f, [0.0; 4], PER_FACE)?,
            distance: try_vec(f, 0.0, PER_FACE)?,
            energy: f64::NAN,
            flipped: 0,
            anderson: (options.anderson_history > 0)
                .then(|| Anderson::new(options.anderson_history as usize, 2 * n)),
            quasi_newton: (options.lbfgs_history > 0)
                .then(|| QuasiNewton::new(options.lbfgs_history as usize, 2 * n)),
            face_residual: vec![[0.0; 4]; if options.lbfgs_history > 0 { f } else { 0 }],
            gradient: vec![[0.0; 2]; if options.lbfgs_history > 0 { n } else { 0 }],
            residual: vec![[0.0; 2]; if options.lbfgs_history > 0 { n } else { 0 }],
            plain: try_vec(n, [0.0; 2], PER_VERTEX)?,
            accelerated: try_vec(n, [0.0; 2], PER_VERTEX)?,
            saved_yarn: try_vec(f, [f64::NAN; 2], PER_FACE)?,
            timings: Timings {
                validate,
                ..Timings::default()
            },
            acceleration_off: false,
            history: Vec::new(),
            energies: Vec::new(),
            iterations: 0,
            plain_step: 1.0,
            barrier: false,
            barrier_wanted: false,
            outline_barrier: None,
            load: Vec::new(),
            trial_load: Vec::new(),
            trial_load_uv: Vec::new(),
            barrier_energy: Vec::new(),
            step_bound: StepBound::default(),
            last_step_uncut: true,
            step_taken: 1.0,
            short_steps: 0,
            stop_rule_held: false,
            newton: None,
            newton_off: false,
        };
        // Contradictions in the constraints surface here, not mid-run, with the values
        // as given; the solver then keeps the pins in its own units.
        solver.layouts(false)?;
        if scale != 1.0 {
            for pin in &mut solver.constraints.pins {
                pin.1 = [pin.1[0] / scale, pin.1[1] / scale];
            }
        }
        Ok(solver)
    }

    /// The mesh in the solver's units.
    fn work_mesh(&self) -> &Mesh {
        self.normalised.as_ref().unwrap_or(&self.mesh)
    }

    /// Refreshes what `uv()` returns after `uv` changed.
    fn publish_uv(&mut self) {
        if self.scale != 1.0 {
            let s = self.scale;
            self.uv_out.clear();
            self.uv_out
                .extend(self.uv.iter().map(|w| [w[0] * s, w[1] * s]));
        }
    }

    /// An internal objective (an area times a squared Jacobian difference) in the units
    /// of the mesh as given.
    fn objective_out(&self, e: f64) -> f64 {
        e * self.scale * self.scale
    }

    /// The layouts of both axes, checked; `forced_fold` also refuses constraints that
    /// force a face to fold (checked when the global step is built, so that
    /// `set_injective(false)` after `new` can still accept them).
    fn layouts(&self, forced_fold: bool) -> Result<[AxisLayout; 2]> {
        let anchor = geometric_anchor(self.work_mesh(), &self.topology);
        let r = &self.topology.referenced;
        let layouts = [
            AxisLayout::new(0, r, &self.constraints, &[], anchor)?,
            AxisLayout::new(1, r, &self.constraints, &[], anchor)?,
        ];
        check_no_collapse(
            [&layouts[0], &layouts[1]],
            &self.constraints,
            self.mesh.triangles(),
        )?;
        if forced_fold {
            check_no_forced_fold([&layouts[0], &layouts[1]], self.mesh.triangles())?;
        }
        Ok(layouts)
    }

    /// Sets the grain line; the global step is factored again when that changes its v
    /// system.
    fn set_grain_line(&mut self, line: Option<GrainLine>) {
        if line != self.grain_line {
            self.grain_line = line;
            self.global = None;
            self.newton = None;
        }
    }

    /// Whether a draped start from this solver's seed gets a grain line: a grain given
    /// as a direction (a grain curve is a same-v line already), for the Chebyshev method.
    fn wants_grain_line(&self) -> bool {
        self.constraints.grain().is_some()
            && self.constraints.grain_curve().is_none()
            && self.options.method == Method::Chebyshev
    }

    /// Starts from the LSCM flattening (honouring the constraints).
    ///
    /// With `injective` (the default; not for the LSCM method) and no pin or yarn line, a
    /// start whose faces invert or collapse or whose outline crosses itself is replaced
    /// by the Tutte embedding (see `tutte`), which does neither. Pins and yarn lines are
    /// honoured by the LSCM and draped starts but not by Tutte's, so a constrained start
    /// is kept as it is; the line search then never adds an inverted face to it.
    pub fn init_lscm(&mut self) -> Result<()> {
        self.set_grain_line(None);
        // LSCM's pin search and vertex ordering, then its (parallel) assembly, come first
        // with the whole machine; then LSCM's factorisation and solve and the global step's
        // factorisation, independent and each mostly serial, run side by side, the latter
        // reusing LSCM's vertex order (1M faces: both factors are alive at once, which the
        // 2 GB budget allows).
        let t = Instant::now();
        let start = lscm_start(self.work_mesh(), &self.topology, &self.constraints)?;
        let system = lscm_assemble(
            self.work_mesh(),
            &self.geometry,
            &self.topology,
            self.options.lscm_weighting,
            &start,
        );
        let before = t.elapsed().as_secs_f64();
        let factor_too = self.global.is_none() && self.options.method != Method::Lscm;
        let (uv, global) = crate::parallel::join(
            || {
                let t = Instant::now();
                let uv = system.solve(self.work_mesh(), &self.geometry, &self.constraints);
                (uv, t.elapsed().as_secs_f64())
            },
            || factor_too.then(|| self.factor_global(start.vertex_order.as_deref())),
        );
        if let Some((global, seconds)) = global {
            self.timings.factor += seconds;
            self.global = Some(global?);
        }
        self.timings.lscm += before + uv.1;
        self.start_from(uv.0?.0);
        self.make_start_injective(None).map(|_| ())
    }

    /// Starts from the draped net (see `grain`): a compass Chebyshev net walked on the
    /// surface from the seed along the grain (from a grain direction on a piece that is
    /// not developable, kept within `grain::DRAPE_CORE_RINGS` edge rings of the seed),
    /// LSCM filling the rest. The
    /// seed is the grain curve's, the grain's, or (Chebyshev method, no pins) the longest
    /// same-v or same-u edge path's; with none of them this is an `InvalidArgument`.
    ///
    /// With `injective` (the default; not for the LSCM method) and no pin or yarn line, a
    /// start whose faces invert or collapse or whose outline crosses itself is replaced
    /// by the LSCM start turned onto the grain when that one does neither (a slit piece
    /// whose legs cross in the net's start: see [`Solver::make_start_injective`]), else by
    /// the Tutte embedding (see `tutte`), which does neither; either gets the whole grain
    /// line. Pins and yarn lines are
    /// honoured by the draped start but not by Tutte's, so a constrained start
    /// is kept as it is; the line search then never adds an inverted face to it.
    pub fn init_drape(&mut self) -> Result<()> {
        let Some(seed) = self.seed.clone() else {
            return Err(Error::invalid_argument(
                "no grain to drape along: set a grain, a grain curve, or a same-u/same-v \
                 line that is an edge path",
            ));
        };
        let t = Instant::now();
        let with_line = self.wants_grain_line();
        let wants_factor = self.global.is_none() && self.options.method != Method::Lscm;
        // Without a grain line the global step does not depend on the start: it is
        // factored beside the drape. With one it depends on the net's reach only: it is
        // factored, for the line through the net, beside the LSCM fill, and kept when
        // the start is the net's (else the iterations factor it for the whole line).
        let factor_too = !with_line && wants_factor;
        let line_factor = (with_line && wants_factor).then_some(|reached: &[bool]| {
            let line = self.grain_line_through(&seed, reached);
            let global = self.factor_global_for(None, line.as_ref());
            (line, global)
        });
        let ((start, speculated), global) = crate::parallel::join(
            || {
                draped_uv(
                    self.work_mesh(),
                    &self.topology,
                    &self.geometry,
                    &self.constraints,
                    &seed,
                    &self.options,
                    line_factor,
                )
            },
            || factor_too.then(|| self.factor_global(None)),
        );
        let mut seconds = t.elapsed().as_secs_f64();
        if let Some((global, factor)) = global {
            self.timings.factor += factor;
            seconds -= factor.min(seconds);
            self.global = Some(global?);
        }
        let speculated = speculated.map(|(line, (global, factor))| {
            self.timings.factor += factor;
            seconds -= factor.min(seconds);
            (line, global)
        });
        let start = start?;
        self.timings.lscm += seconds;
        self.start_from(start.uv);
        // A start the net gave may be followed by the LSCM one; the drape's own fallback
        // is that start already.
        let next = start.net_reached.is_some().then_some(&seed);
        let replaced = self.make_start_injective(next)?;
        if replaced == Replaced::Tutte && self.constraints.pins().is_empty() {
            // The Tutte start, like the LSCM fallback, is turned onto the grain.
            let mesh = self.normalised.as_ref().unwrap_or(&self.mesh);
            turn_to_grain(mesh, &self.topology, &self.geometry, &seed, &mut self.uv);
            self.publish_uv();
        }
        let replaced = replaced != Replaced::Kept;
        if with_line {
            // A start the net gave has the line as its warp yarn as far as the net
            // reached; any other start (LSCM or Tutte turned onto the grain) gets the
            // whole line, which the iterations then make a warp yarn.
            let from_net = start.net_reached.filter(|_| !replaced);
            let reached = from_net.unwrap_or_else(|| vec![true; self.mesh.vertex_count()]);
            let line = self.grain_line_through(&seed, &reached);
            let same = matches!(&speculated, Some((guessed, _)) if *guessed == line);
            self.set_grain_line(line);
            // A factorisation that failed is left to the iterations, which report it.
            if let (true, Some((_, Ok(global)))) = (same, speculated) {
                self.global = Some(global);
            }
        }
        Ok(())
    }

    /// The grain line through the seed as far as the faces it enters have every corner
    /// `reached` (see [`GrainLine::new`]); `None` when it is empty.
    fn grain_line_through(&self, seed: &Seed, reached: &[bool]) -> Option<GrainLine> {
        let h = default_yarn_length(self.work_mesh(), &self.topology);
        let line = GrainLine::new(
            self.work_mesh(),
            &self.topology,
            &self.geometry,
            seed,
            h,
            reached,
        );
        (!line.is_empty()).then_some(line)
    }

    /// The start `step` and `flatten` make when no uv is set: [`Solver::init_drape`] when
    /// a grain, a grain curve or a seeding yarn line is set and the method iterates, else
    /// [`Solver::init_lscm`].
    pub fn init_start(&mut self) -> Result<()> {
        if self.seed.is_some() && self.options.method != Method::Lscm {
            self.init_drape()
        } else {
            self.init_lscm()
        }
    }

    /// With `injective` (not for the LSCM method), replaces a folding start when no
    /// constraint forbids it; returns by what.
    ///
    /// With `lscm_next` (a draped start, from that seed) the LSCM start turned onto the
    /// grain (as the drape's own fallback, [`turn_to_grain`]) is tried first and kept when
    /// it is injective: it keeps the piece's own outline, where Tutte's embedding maps
    /// the outline to a convex polygon and so opens every slit (a dart) into a wedge the
    /// iterations must close again. Only when that start folds too is the Tutte embedding
    /// taken (arming the barrier when it is wanted), which never folds (Tutte 1963;
    /// Floater 1997).
    fn make_start_injective(&mut self, lscm_next: Option<&Seed>) -> Result<Replaced> {
        if !self.options.injective || self.options.method == Method::Lscm {
            return Ok(Replaced::Kept);
        }
        let c = &self.constraints;
        let constrained = !c.pins().is_empty() || !c.lines(0).is_empty() || !c.lines(1).is_empty();
        if constrained || self.start_is_injective() {
            return Ok(Replaced::Kept);
        }
        if let Some(seed) = lscm_next {
            let t = Instant::now();
            // An LSCM system that cannot be solved leaves the choice to Tutte's.
            let uv = lscm(
                self.work_mesh(),
                &self.geometry,
                &self.topology,
                &self.constraints,
                self.options.lscm_weighting,
            );
            self.timings.lscm += t.elapsed().as_secs_f64();
            if let Ok(mut uv) = uv {
                let (mesh, topology) = (self.work_mesh(), &self.topology);
                turn_to_grain(mesh, topology, &self.geometry, seed, &mut uv);
                let draped = std::mem::replace(&mut self.uv, uv);
                if self.start_is_injective() {
                    let uv = std::mem::take(&mut self.uv);
                    self.start_from(uv);
                    return Ok(Replaced::Lscm);
                }
                self.uv = draped;
            }
        }
        let t = Instant::now();
        let uv = tutte_embedding(self.work_mesh(), &self.topology, self.geometry.total_area)?;
        self.timings.lscm += t.elapsed().as_secs_f64();
        self.start_from(uv);
        self.barrier = self.barrier_wanted;
        if self.barrier && self.outline_barrier.is_none() {
            self.outline_barrier = Some(OutlineBarrier::new(
                &self.topology.boundary_loops,
                self.work_mesh().positions(),
            ));
            self.load = vec![[0.0; 2]; self.mesh.vertex_count()];
        }
        Ok(Replaced::Tutte)
    }

    /// No face of `uv` is inverted or collapsed and no two outline edges meet (the count
    /// the solver reports, see `outline`).
    fn start_is_injective(&self) -> bool {
        let triangles = self.mesh.triangles();
        triangles.iter().all(|t| uv_signed_area(t, &self.uv) > 0.0) && self.overlaps().count == 0
    }

    /// Where the warp runs against the grain at the seed, for the current uv; `None` when
    /// no grain, grain curve or seeding yarn line is set.
    pub fn grain_report(&self) -> Option<GrainReport> {
        self.seed.as_ref().map(|seed| {
            super::grain::report(
                self.work_mesh(),
                &self.topology,
                &self.geometry,
                seed,
                &self.uv,
            )
        })
    }

    /// Assembles and factors the global step for the current constraints, with its time;
    /// `vertex_order` as for [`GlobalStep::new`].
    fn factor_global(&self, vertex_order: Option<&[u32]>) -> (Result<GlobalStep>, f64) {
        self.factor_global_for(vertex_order, self.grain_line.as_ref())
    }

    /// [`Solver::factor_global`] for the grain line `line` instead of the solver's.
    fn factor_global_for(
        &self,
        vertex_order: Option<&[u32]>,
        line: Option<&GrainLine>,
    ) -> (Result<GlobalStep>, f64) {
        let t = Instant::now();
        let global = self.layouts(self.options.injective).and_then(|layouts| {
            GlobalStep::with_grain_line(
                &self.geometry,
                self.mesh.triangles(),
                layouts,
                vertex_order,
                line,
            )
        });
        (global, t.elapsed().as_secs_f64())
    }

    /// Starts from a given uv (`#V by 2`), e.g. a previous result (warm start).
    pub fn set_uv(&mut self, uv: &[[f64; 2]]) -> Result<()> {
        if uv.len() != self.mesh.vertex_count() {
            return Err(Error::invalid_argument(format!(
                "uv has {} rows, the mesh has {} vertices",
                uv.len(),
                self.mesh.vertex_count()
            )));
        }
        if let Some(v) = uv
            .iter()
            .position(|w| !(w[0].is_finite() && w[1].is_finite()))
        {
            return Err(
                Error::invalid_argument(format!("uv of vertex {v} is not finite"))
                    .at_vertex(v as u32),
            );
        }
        let s = self.scale;
        let scaled: Vec<[f64; 2]> = uv.iter().map(|w| [w[0] / s, w[1] / s]).collect();
        // A finite uv can overflow when brought to the solver's normalised units.
        if let Some(v) = scaled
            .iter()
            .position(|w| !(w[0].is_finite() && w[1].is_finite()))
        {
            return Err(Error::invalid_argument(format!(
                "uv of vertex {v} is too large for this mesh (it overflows at the mesh's scale)"
            ))
            .at_vertex(v as u32));
        }
        self.start_from(scaled);
        Ok(())
    }

    fn start_from(&mut self, uv: Vec<[f64; 2]>) {
        self.uv = uv;
        self.publish_uv();
        self.has_uv = true;
        self.yarn.iter_mut().for_each(|a| *a = [f64::NAN; 2]);
        self.energy = f64::NAN;
        if let Some(a) = &mut self.anderson {
            a.reset();
        }
        if let Some(q) = &mut self.quasi_newton {
            q.reset();
        }
        self.history.clear();
        self.energies.clear();
        self.iterations = 0;
        self.acceleration_off = false;
        self.barrier = false;
        self.short_steps = 0;
        self.newton = None;
        self.newton_off = false;
    }

    /// Runs up to `k` iterations, fewer when a stop rule is met. When no uv has been set,
    /// starts from the draped net if a grain (or seeding line) is set, else from LSCM. On failure (`SolveFailed`, `Cancelled`) the solver keeps the uv of
    /// the last completed iteration — never a non-finite one — and can continue.
    pub fn step(&mut self, k: u32) -> Result<Report> {
        self.step_with_progress(k, &mut |_, _| ControlFlow::Continue(()))
    }

    /// Iterates until a stop rule holds or `max_iterations` iterations have run.
    pub fn flatten(&mut self) -> Result<Report> {
        self.flatten_with_progress(&mut |_, _| ControlFlow::Continue(()))
    }

    /// `flatten` calling `progress(iteration, objective)` after every iteration; returning
    /// `Break` stops with `ErrorKind::Cancelled`, the solver keeping the last completed uv.
    ///
    /// With `injective` on, when the injective run ends at no fabric at all (error_avg
    /// non-finite or at least [`ERROR_AVG_LIMIT`]: the step limit stalled, e.g. Octo_cut2's
    /// faces and limbs pressed on collapse and on each other from the Tutte start), it
    /// starts again with the collapse and outline barrier (see `barrier`) on the runs
    /// from the Tutte start, whose step direction turns away from collapse (Octo_cut2:
    /// error_avg 4.3e-2, no fold). When that too ends at no fabric, the solver gives up on
    /// injectivity for this call: it starts again (as [`Solver::init_start`]) without the
    /// safeguards and returns that result with `injective_abandoned` set, its folds and
    /// overlaps in [`Solver::error`], rather than a piece at error_avg 1e5; when that
    /// result is not lower in error_avg, the injective one is kept. The option stays on.
    ///
    /// The first attempt is judged after `STALL_PROBE` (5) iterations: when every one of
    /// them had its step cut by the line search below a tenth of its length and the piece
    /// is no fabric there, the line search is pressed on collapse or contact from the
    /// start (Octo_cut2: every step cut to 1e-2 … 1e-5, error_avg 14 after five), and
    /// the barrier attempt starts at once instead of after the stalled run.
    pub fn flatten_with_progress(
        &mut self,
        progress: &mut dyn FnMut(u32, f64) -> ControlFlow<()>,
    ) -> Result<Report> {
        let safeguarded = self.options.injective && self.options.method != Method::Lscm;
        let probe = match safeguarded && !self.barrier {
            true => STALL_PROBE.min(self.options.max_iterations),
            false => self.options.max_iterations,
        };
        let mut first = self.step_with_progress(probe, progress)?;
        let stalled = self.short_steps == self.iterations && !is_fabric_error(first.error_avg);
        if probe < self.options.max_iterations && !self.stop_rule_held && !stalled {
            let rest = self.step_with_progress(self.options.max_iterations - probe, progress)?;
            first = Report {
                iterations: first.iterations + rest.iterations,
                seconds: first.seconds + rest.seconds,
                ..rest
            };
        }
        if !safeguarded || is_fabric_error(first.error_avg) {
            return Ok(first);
        }
        if !self.barrier {
            // Again from the start, with the barrier where the start is Tutte's.
            self.barrier_wanted = true;
            let again = self
                .init_start()
                .and_then(|()| self.step_with_progress(self.options.max_iterations, progress));
            self.barrier_wanted = false;
            let mut again = again?;
            again.iterations += first.iterations;
            again.seconds += first.seconds;
            if is_fabric_error(again.error_avg) {
                return Ok(again);
            }
            first = again;
        }
        let injective_uv = self.uv().to_vec();
        self.options.injective = false;
        // The same kind of start as an implicit one (the draped net with a grain).
        let second = self
            .init_start()
            .and_then(|()| self.step_with_progress(self.options.max_iterations, progress));
        self.options.injective = true;
        let mut report = second?;
        // NaN compares as not lower.
        let lower =
            report.error_avg.partial_cmp(&first.error_avg) == Some(std::cmp::Ordering::Less);
        if !lower {
            // No better without the safeguards (e.g. a closed surface with a pin hole):
            // the piece that does not fold is the answer.
            self.set_uv(&injective_uv)?;
            return Ok(first);
        }
        report.iterations += first.iterations;
        report.seconds += first.seconds;
        report.injective_abandoned = true;
        Ok(report)
    }

    /// `step` with a progress callback (see `flatten_with_progress`).
    pub fn step_with_progress(
        &mut self,
        k: u32,
        progress: &mut dyn FnMut(u32, f64) -> ControlFlow<()>,
    ) -> Result<Report> {
        let result = self.run_steps(k, progress);
        self.publish_uv();
        result
    }

    fn run_steps(
        &mut self,
        k: u32,
        progress: &mut dyn FnMut(u32, f64) -> ControlFlow<()>,
    ) -> Result<Report> {
        let start = Instant::now();
        let implicit_start = !self.has_uv;
        if implicit_start {
            self.init_start()?;
        }
        let mut report = Report::default();
        let mut stop_rule_met = self.options.method == Method::Lscm;
        if self.options.method != Method::Lscm {
            for _ in 0..k {
                let (objective, change) = match self.iterate() {
                    Ok(step) => step,
                    Err(e) => {
                        // A failed call leaves the solver as it found it, the start it made
                        // itself included.
                        if implicit_start && self.iterations == 0 {
                            self.uv.iter_mut().for_each(|w| *w = [0.0; 2]);
                            self.has_uv = false;
                        }
                        return Err(e);
                    }
                };
                report.iterations += 1;
                report.objective = objective;
                if progress(self.iterations, objective).is_break() {
                    return Err(Error::new(
                        ErrorKind::Cancelled,
                        format!(
                            "cancelled by the progress callback after iteration {}",
                            self.iterations
                        ),
                    ));
                }
                if self.stop_rule_met(change) {
                    stop_rule_met = true;
                    break;
                }
            }
        }
        self.stop_rule_held = stop_rule_met;
        let error = self.error();
        report.error_avg = error.error_avg;
        report.flipped = error.flipped;
        report.converged = stop_rule_met && is_fabric_error(error.error_avg);
        report.seconds = start.elapsed().as_secs_f64();
        Ok(report)
    }

    fn stop_rule_met(&self, change: f64) -> bool {
        let o = &self.options;
        let h = &self.history;
        let energy_stalled = o.energy_tolerance > 0.0
            && h.len() >= 2
            && (h[h.len() - 2] - h[h.len() - 1]) <= o.energy_tolerance * h[h.len() - 2];
        match o.stop_rule {
            StopRule::Motion => change < o.tolerance || energy_stalled,
            StopRule::Quality => {
                // In the solver's units, where neither the objectives nor the area underflow.
                let area = deterministic_sum(self.geometry.area.len(), |t| self.geometry.area[t]);
                // The barrier run settles at its own, coarser rate (see `barrier`).
                let settled = if self.barrier && o.injective {
                    barrier_run_settled(&self.energies)
                } else {
                    objective_settled(&self.energies, area)
                };
                (change < o.tolerance * MOTION_FLOOR && motion_floor_allowed(&self.energies))
                    || energy_stalled
                    || settled
            }
        }
    }

    /// Changes the stop rule for the following `step` / `flatten` calls.
    pub fn set_stop_rule(&mut self, rule: StopRule) {
        self.options.stop_rule = rule;
    }

    /// One local–global iteration; returns (objective, relative uv change).
    fn iterate(&mut self) -> Result<(f64, f64)> {
        if self.global.is_none() {
            let (global, seconds) = self.factor_global(None);
            self.timings.factor += seconds;
            self.global = Some(global?);
        }
        if self.energy.is_nan() {
            (self.energy, self.flipped) = self.local_step_at(Candidate::Current);
            self.history.push(self.objective_out(self.energy));
            self.energies.push(self.energy);
        }
        let t = Instant::now();
        self.previous_uv.copy_from_slice(&self.uv);
        self.plain.copy_from_slice(&self.uv);
        let gradient = match self.quasi_newton.is_some() {
            true => {
                self.face_residuals();
                Some(Gradient {
                    residual: &self.face_residual,
                    out: &mut self.gradient,
                })
            }
            false => None,
        };
        let load = match (
            &self.outline_barrier,
            self.barrier && self.options.injective,
        ) {
            (Some(outline), true) => {
                let same = self.trial_load_uv.len() == self.uv.len()
                    && self
                        .trial_load_uv
                        .iter()
                        .zip(&self.uv)
                        .all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits));
                if same && self.trial_load.len() == self.load.len() {
                    std::mem::swap(&mut self.load, &mut self.trial_load);
                    self.trial_load_uv.clear();
                } else {
                    outline.load(&self.uv, &mut self.load);
                }
                Some(&self.load[..])
            }
            _ => None,
        };
        let global = self.global.as_mut().expect("built above");
        global.solve_with_load(&self.targets, &mut self.plain, gradient, load)?;
        self.timings.global += t.elapsed().as_secs_f64();
        // The stop rule measures one plain local–global step, G(x) − x, whether or not the
        // accelerated point is taken: an accelerated step can be short far from the optimum.
        if self
            .plain
            .iter()
            .any(|w| !(w[0].is_finite() && w[1].is_finite()))
        {
            return Err(Error::solve_failed(
                "the global step produced non-finite uv; the previous uv is kept",
            ));
        }
        let mut change = relative_change(&self.previous_uv, &self.plain, &self.topology.referenced);
        self.plain_step = 1.0;
        self.step_taken = 1.0;
        (self.energy, self.flipped) = if self.newton_wanted() {
            self.accept_newton_or_plain()?
        } else if self.quasi_newton.is_some() {
            self.accept_quasi_newton_or_plain()
        } else if self.anderson.is_some() && !self.acceleration_off {
            self.accept_accelerated_or_plain()
        } else {
            self.take_plain()
        };
        // When the plain step was taken, the stop rule measures the part of it the line
        // search allowed: pieces pressed on each other or faces on collapse stop moving,
        // and the run ends.
        if self.plain_step < 1.0 {
            change *= self.plain_step;
        }
        if self.step_taken < SHORT_STEP {
            self.short_steps += 1;
        }
        self.history.push(self.objective_out(self.energy));
        self.energies.push(self.energy);
        self.iterations += 1;
        Ok((self.objective_out(self.energy), change))
    }

    /// The safeguard: keep the Anderson point only if it lowers the objective and flips no
    /// more faces than the current uv (the objective alone barely notices a uv triangle
    /// collapsing, whose Chebyshev error explodes); else take the plain step (never worse,
    /// from the saved warm start).
    ///
    /// A rejection keeps the history: its pairs are still true secants (x, G(x)) of the
    /// plain map, and the next extrapolation starts from the plain point. Clearing it
    /// instead left at most one secant on stiff problems, where about every other
    /// candidate is rejected: the sheared square with one constrained triangle (75°) was
    /// still 2.5° off after 20000 iterations, against 0.005° after 4500 when kept.
    ///
    /// A candidate that lowers the objective by flipping faces marks a mesh on which
    /// the accelerated trajectory is chaotic: on Octo_cut2, five renderings of the same
    /// input (float32 coordinates, rotated, relabelled, scaled) ended between error_avg
    /// 8.0e-2 and 2.5, while the plain iterations end at 1.344e-2…1.356e-2 on all five.
    /// Acceleration is then switched off until the next start.
    fn accept_accelerated_or_plain(&mut self) -> (f64, u32) {
        let aa = self.anderson.as_mut().expect("checked by the caller");
        aa.extrapolate(
            self.uv.as_flattened(),
            self.plain.as_flattened(),
            self.accelerated.as_flattened_mut(),
        );
        self.saved_yarn.copy_from_slice(&self.yarn);
        let finite = self
            .accelerated
            .iter()
            .all(|w| w[0].is_finite() && w[1].is_finite());
        let mut speculative = None;
        if self.options.injective && finite {
            let t;
            (t, speculative) = self.safe_step_speculating(Candidate::Accelerated, true);
            // With the barrier an extrapolation cut short by the step limit is dropped for
            // the plain step, whose direction the barrier turns away from collapse: kept,
            // such points advanced by 1e-5 of their length per iteration on Octo_cut2.
            if self.barrier && t < 1.0 {
                self.yarn.copy_from_slice(&self.saved_yarn);
                return self.take_plain();
            }
            if t < 1.0 {
                // The speculative local step (if any) was at the uncut point.
                self.yarn.copy_from_slice(&self.saved_yarn);
            }
            line_point(&self.uv, &mut self.accelerated, t);
            self.step_taken = t;
        }
        let (e, flipped) = match speculative {
            Some(flipped) => self.finish_local_step(Candidate::Accelerated, flipped),
            None => self.local_step_at(Candidate::Accelerated),
        };
        let lower = finite && e < self.energy;
        if lower && flipped <= self.flipped {
            std::mem::swap(&mut self.uv, &mut self.accelerated);
            return (e, flipped);
        }
        if lower {
            self.acceleration_off = true;
        }
        self.yarn.copy_from_slice(&self.saved_yarn);
        self.take_plain()
    }

    /// Takes the plain global step, cut by the line search (`plain_step`; not without
    /// `injective`), and runs its local step.
    ///
    /// The cut step never increases the objective. With the targets Y of uv fixed, the
    /// global step minimises the convex quadratic Q(x) = Σ A_t ‖B_t(x) − Y_t‖² over the
    /// uv the constraints allow, at x* (the plain point); Q(uv) is the current objective
    /// E(uv). On the segment x(t) = uv + t (x* − uv), Q is convex with its minimum at
    /// t = 1, hence non-increasing on [0, 1]: Q(x(t)) ≤ Q(uv). The local step then picks
    /// for each face the target nearest B_t(x(t)), so E(x(t)) ≤ Q(x(t)) ≤ E(uv). Pins and
    /// yarn lines hold on the segment, as they hold at both ends and are linear.
    ///
    /// A face driven towards collapse over many steps can still round to det ≤ 0; the
    /// step is then halved (at most `ROUNDING_RETRIES` times, then not taken), so the
    /// count of inverted faces never grows.
    fn take_plain(&mut self) -> (f64, u32) {
        if !self.options.injective {
            std::mem::swap(&mut self.uv, &mut self.plain);
            return self.local_step_at(Candidate::Current);
        }
        self.saved_yarn.copy_from_slice(&self.yarn);
        let mut speculative;
        (self.plain_step, speculative) = self.safe_step_speculating(Candidate::Plain, true);
        if speculative.is_none() {
            // A speculative local step at the uncut point may have moved the warm start.
            self.yarn.copy_from_slice(&self.saved_yarn);
        }
        self.accelerated.copy_from_slice(&self.plain);
        // With the barrier the plain step is a descent direction of the combined energy
        // but not its minimiser along the segment: backtrack until it does not increase.
        let retries = if self.barrier {
            BARRIER_RETRIES
        } else {
            ROUNDING_RETRIES
        };
        for retry in 0..=retries {
            if retry == retries {
                self.plain_step = 0.0;
            }
            line_point(&self.uv, &mut self.plain, self.plain_step);
            // The speculative local step is this point's only while the step is uncut.
            let (e, flipped) = match speculative.take().filter(|_| self.plain_step == 1.0) {
                Some(flipped) => self.finish_local_step(Candidate::Plain, flipped),
                None => self.local_step_at(Candidate::Plain),
            };
            let descent = !self.barrier || e <= self.energy;
            if (flipped <= self.flipped && descent) || self.plain_step == 0.0 {
                std::mem::swap(&mut self.uv, &mut self.plain);
                self.step_taken = self.plain_step;
                return (e, flipped);
            }
            self.yarn.copy_from_slice(&self.saved_yarn);
            self.plain.copy_from_slice(&self.accelerated);
            self.plain_step *= 0.5;
        }
        unreachable!("the last retry takes no step")
    }

    /// The step t = min(1, 0.8·t_max) from uv towards the candidate, t_max the first
    /// time a face that is positive in uv collapses or a vertex of the outline touches an
    /// edge of it (see `injective`).
    ///
    /// Each exact test is skipped when the certificate of `step_bound` proves it finds
    /// nothing on [0, 1 / STEP_FRACTION]: the step is then the same, bit for bit.
    fn safe_step(&mut self, which: Candidate) -> f64 {
        self.safe_step_speculating(which, false).0
    }

    /// [`Solver::safe_step`]; with `speculate`, when the exact face test runs, it runs in
    /// one pass with the local step at the full candidate (`local_step_and_max_step`).
    /// Returns the step and, when that local step is the one of the step's point (the
    /// step is 1), its count of flipped faces: the targets, yarn angles and distances then
    /// hold its results and [`Solver::finish_local_step`] completes it, with the same bits
    /// as `local_step_at` on the same point. Otherwise the yarn angles may hold the
    /// speculative ones, and the caller restores its saved warm start before the local
    /// step at the cut point.
    ///
    /// The speculation is wasted work when the step is cut, so it is tried only while the
    /// previous line search did not cut its step (a cut is rare where nothing folds, and
    /// comes in runs where something nearly does); the step is the same either way.
    fn safe_step_speculating(&mut self, which: Candidate, speculate: bool) -> (f64, Option<u32>) {
        let to = match which {
            Candidate::Plain => &self.plain,
            Candidate::Accelerated => &self.accelerated,
            Candidate::Current => return (1.0, None),
        };
        let (uv, bound) = (&self.uv, &mut self.step_bound);
        let reach = 1.0 / STEP_FRACTION;
        let mut speculative = None;
        let faces = if bound.faces_certified(uv, to, reach) {
            f64::INFINITY
        } else if speculate && self.last_step_uncut {
            let start = Instant::now();
            let (flipped, (t, width_sq)) = local_step_and_max_step(
                self.options.method,
                &self.geometry,
                self.mesh.triangles(),
                (uv, to, FACE_HORIZON),
                self.options.yarn_angle_range(),
                LocalOutputs {
                    targets: &mut self.targets,
                    yarn: &mut self.yarn,
                    distance_sq: &mut self.distance,
                },
            );
            self.timings.local += start.elapsed().as_secs_f64();
            bound.set_faces(uv, width_sq);
            speculative = Some(flipped);
            t
        } else {
            let (t, width_sq) =
                faces_max_step_and_width(self.mesh.triangles(), uv, to, FACE_HORIZON);
            bound.set_faces(uv, width_sq);
            t
        };
        let horizon = faces.min(reach);
        let mut contact = f64::INFINITY;
        for (k, outline) in self.topology.boundary_loops.iter().enumerate() {
            if bound.outline_certified(k, outline, uv, to, reach) {
                continue;
            }
            let (t, clearance_sq) = outline_contact_and_clearance(outline, uv, to, horizon);
            bound.set_outline(k, outline, uv, clearance_sq);
            contact = contact.min(t);
        }
        let step = (STEP_FRACTION * faces.min(contact)).min(1.0);
        self.last_step_uncut = step == 1.0;
        (step, speculative.filter(|_| step == 1.0))
    }

    /// The L-BFGS candidate (see `quasi_newton`) under the same safeguard as Anderson's,
    /// with a backtracking Armijo test: the full step, then half of it, is kept if it
    /// lowers the objective by at least 1e-4 of the decrease its slope promises and flips
    /// no more faces than the current uv; else the plain step, which never increases the
    /// objective. The history is kept either way: every pair is a true secant of the
    /// objective's gradient at points actually visited.
    fn accept_quasi_newton_or_plain(&mut self) -> (f64, u32) {
        let t = Instant::now();
        for ((r, p), x) in self.residual.iter_mut().zip(&self.plain).zip(&self.uv) {
            *r = [p[0] - x[0], p[1] - x[1]];
        }
        let qn = self.quasi_newton.as_mut().expect("checked by the caller");
        let slope = qn.candidate(
            self.uv.as_flattened(),
            self.gradient.as_flattened(),
            self.residual.as_flattened(),
            self.accelerated.as_flattened_mut(),
        );
        self.timings.acceleration += t.elapsed().as_secs_f64();
        if let Some(slope) = slope {
            self.saved_yarn.copy_from_slice(&self.yarn);
            // The line search's cut scales the decrease the slope promises.
            let mut cut = 1.0;
            if self.options.injective
                && self
                    .accelerated
                    .iter()
                    .all(|w| w[0].is_finite() && w[1].is_finite())
            {
                cut = self.safe_step(Candidate::Accelerated);
                line_point(&self.uv, &mut self.accelerated, cut);
                self.step_taken = cut;
            }
            let slope = if cut < 1.0 { cut * slope } else { slope };
            for step in [1.0, 0.5] {
                if step < 1.0 {
                    for (a, x) in self.accelerated.iter_mut().zip(&self.uv) {
                        *a = [0.5 * (a[0] + x[0]), 0.5 * (a[1] + x[1])];
                    }
                }
                let (e, flipped) = self.local_step_at(Candidate::Accelerated);
                let finite = self
                    .accelerated
                    .iter()
                    .all(|w| w[0].is_finite() && w[1].is_finite());
                // ∇E = 2g, so the decrease of E promised along step·d is 2·step·gᵀd.
                let sufficient = e <= self.energy + ARMIJO * 2.0 * step * slope;
                if finite && sufficient && flipped <= self.flipped {
                    std::mem::swap(&mut self.uv, &mut self.accelerated);
                    return (e, flipped);
                }
                self.yarn.copy_from_slice(&self.saved_yarn);
            }
        }
        self.take_plain()
    }

    /// Whether this iteration takes a Newton step (see `newton`): asked for, the Chebyshev
    /// method, not a barrier run (whose Hessian the system lacks), damping not given up.
    fn newton_wanted(&self) -> bool {
        self.options.newton
            && self.options.method == Method::Chebyshev
            && !(self.barrier && self.options.injective)
            && !self.newton_off
    }

    /// The Gauss–Newton / Levenberg–Marquardt candidate (see `newton`) cut by the
    /// flip-free bound, with the backtracking Armijo test of the L-BFGS candidate: the
    /// (cut) step, then half of it, is kept if it lowers E by at least `ARMIJO` of the
    /// decrease its slope promises and flips no more faces than the current uv; the
    /// damping then falls. Else the damping rises and the iteration takes the plain step,
    /// which never increases E.
    fn accept_newton_or_plain(&mut self) -> Result<(f64, u32)> {
        let clock = Instant::now();
        if self.newton.is_none() {
            let layouts = self.layouts(false)?;
            self.newton = Some(NewtonPhase::new(
                self.mesh.triangles(),
                [&layouts[0], &layouts[1]],
                self.grain_line.as_ref(),
            )?);
        }
        let range = self.options.yarn_angle_range();
        let phase = self.newton.as_mut().expect("built above");
        let triangles = self.mesh.triangles();
        let line = self.grain_line.as_ref();
        phase.gradient_at(triangles, &self.geometry, &self.uv, &self.targets, line);
        let slope =
            phase.direction_at(triangles, &self.geometry, &self.uv, &self.yarn, range, line)?;
        self.timings.acceleration += clock.elapsed().as_secs_f64();
        if let Some(slope) = slope {
            phase.moved(&self.uv, 1.0, &mut self.accelerated);
            let finite = self
                .accelerated
                .iter()
                .all(|w| w[0].is_finite() && w[1].is_finite());
            self.saved_yarn.copy_from_slice(&self.yarn);
            let mut cut = 1.0;
            if self.options.injective && finite {
                cut = self.safe_step(Candidate::Accelerated);
                line_point(&self.uv, &mut self.accelerated, cut);
                self.step_taken = cut;
            }
            for step in [1.0, 0.5] {
                if step < 1.0 {
                    for (a, x) in self.accelerated.iter_mut().zip(&self.uv) {
                        *a = [0.5 * (a[0] + x[0]), 0.5 * (a[1] + x[1])];
                    }
                }
                let (e, flipped) = self.local_step_at(Candidate::Accelerated);
                let sufficient = e <= self.energy + ARMIJO * cut * step * slope;
                if finite && sufficient && flipped <= self.flipped {
                    std::mem::swap(&mut self.uv, &mut self.accelerated);
                    self.newton.as_mut().expect("built above").accept();
                    return Ok((e, flipped));
                }
                self.yarn.copy_from_slice(&self.saved_yarn);
            }
            self.newton.as_mut().expect("built above").reject();
        }
        if self.newton.as_ref().is_some_and(NewtonPhase::given_up) {
            self.newton_off = true;
        }
        Ok(self.take_plain())
    }

    /// Seconds of the Newton phase since its start: assembly, refactorisation, solve.
    pub fn newton_seconds(&self) -> [f64; 3] {
        self.newton.as_ref().map_or([0.0; 3], |n| n.seconds)
    }

    /// B_t − Y_t per face for `uv` and its targets, from which the global step gathers the
    /// objective's half-gradient Σ_t A_t (B_t − Y_t) ∇φ (see `quasi_newton`).
    fn face_residuals(&mut self) {
        let t = Instant::now();
        let (geometry, triangles, uv, targets) = (
            &self.geometry,
            self.mesh.triangles(),
            &self.uv,
            &self.targets,
        );
        crate::parallel::install(|| {
            self.face_residual
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, chunk)| {
                    for (k, r) in chunk.iter_mut().enumerate() {
                        let t = c * CHUNK + k;
                        let b = geometry.jacobian(t, &triangles[t], uv);
                        let y = &targets[t];
                        *r = std::array::from_fn(|i| b[i] - y[i]);
                    }
                })
        });
        self.timings.acceleration += t.elapsed().as_secs_f64();
    }

    /// Projects every face Jacobian of the chosen uv onto the method's target set, in
    /// parallel over fixed chunks of faces; returns Σ A_t ‖B_t − Y_t‖² and the number of
    /// faces whose uv triangle is inverted or collapsed.
    fn local_step_at(&mut self, which: Candidate) -> (f64, u32) {
        let start = Instant::now();
        let uv = match which {
            Candidate::Current => &self.uv,
            Candidate::Plain => &self.plain,
            Candidate::Accelerated => &self.accelerated,
        };
        let flipped = local_step(
            self.options.method,
            &self.geometry,
            self.mesh.triangles(),
            uv,
            self.options.yarn_angle_range(),
            LocalOutputs {
                targets: &mut self.targets,
                yarn: &mut self.yarn,
                distance_sq: &mut self.distance,
            },
        );
        self.timings.local += start.elapsed().as_secs_f64();
        self.finish_local_step(which, flipped)
    }

    /// The rest of [`Solver::local_step_at`] once the per-face pass has filled the targets,
    /// yarn angles and distances for the uv of `which` (the pass found `flipped` inverted
    /// or collapsed faces): the objective, with the grain line's and the barrier's terms.
    fn finish_local_step(&mut self, which: Candidate, flipped: u32) -> (f64, u32) {
        let start = Instant::now();
        let uv = match which {
            Candidate::Current => &self.uv,
            Candidate::Plain => &self.plain,
            Candidate::Accelerated => &self.accelerated,
        };
        let (area, dist) = (&self.geometry.area, &self.distance);
        let mut e = deterministic_sum(dist.len(), |t| area[t] * dist[t]);
        if let Some(line) = &self.grain_line {
            e += line.energy(self.mesh.triangles(), uv);
        }
        if self.barrier && self.options.injective {
            self.barrier_energy.resize(self.targets.len(), 0.0);
            e += apply_barrier(
                &self.geometry,
                self.mesh.triangles(),
                uv,
                &mut self.targets,
                &mut self.barrier_energy,
            );
            if let Some(outline) = &self.outline_barrier {
                self.trial_load.resize(uv.len(), [0.0; 2]);
                e += outline.energy_and_load(uv, &mut self.trial_load);
                self.trial_load_uv.clear();
                self.trial_load_uv.extend_from_slice(uv);
            }
        }
        self.timings.local += start.elapsed().as_secs_f64();
        self.timings.local_steps += 1;
        (if e.is_finite() { e } else { f64::INFINITY }, flipped)
    }

    /// Seconds spent per phase over the solver's life.
    pub fn timings(&self) -> Timings {
        self.timings
    }

    /// The grain line the iterations hold (a draped start with a grain direction), in
    /// the working mesh's face indices; its forms do not depend on the mesh's scale.
    pub(crate) fn grain_line(&self) -> Option<&GrainLine> {
        self.grain_line.as_ref()
    }

    /// The current uv, `#V by 2` (unreferenced vertices at (0, 0)); all zeros until a start
    /// (see [`Solver::has_uv`]).
    pub fn uv(&self) -> &[[f64; 2]] {
        if self.scale != 1.0 {
            &self.uv_out
        } else {
            &self.uv
        }
    }

    /// Whether a uv exists: after `init_lscm`, `set_uv`, or a `step` / `flatten` (which
    /// start from LSCM when there is none).
    pub fn has_uv(&self) -> bool {
        self.has_uv
    }

    /// The local–global objective Σ A_t ‖B_t − Y_t‖² of the start uv (entry 0) and after
    /// every iteration since (entry k); non-increasing.
    pub fn objective_history(&self) -> &[f64] {
        &self.history
    }

    /// Iterations since the last start (LSCM or `set_uv`).
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// Switches the injectivity safeguards (see [`SolverOptions::injective`]) for the
    /// starts and iterations that follow; the current uv is kept.
    pub fn set_injective(&mut self, injective: bool) {
        self.options.injective = injective;
    }

    /// Per-face fabric measures of the current uv.
    pub fn face_metrics(&self) -> Vec<FaceMetrics> {
        face_metrics(self.work_mesh(), &self.geometry, &self.uv)
    }

    /// The Chebyshev error summary of the current uv, with the overlaps of its outline
    /// (none before a start: there is no layout yet).
    pub fn error(&self) -> ErrorSummary {
        let mut summary = summarize(&self.geometry, &self.face_metrics());
        let overlaps = self.overlaps();
        summary.overlaps = overlaps.count;
        summary.first_overlap = overlaps.first;
        summary
    }

    /// The pairs of outline edges of the current uv that cross or touch (see
    /// [`crate::outline`]); none before a start. The internal uv is the output scaled by a
    /// power of two, which changes no orientation or comparison.
    pub fn overlaps(&self) -> Overlaps {
        if !self.has_uv {
            return Overlaps::default();
        }
        let edges = outline_edges(self.work_mesh(), &self.topology);
        edge_crossings(&edges, &self.uv)
    }
}

/// Cumulative wall time per phase, for benchmarks.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Topology and validation of the mesh (in `Solver::new`).
    pub validate: f64,
    /// The start: LSCM (assembly, factorisation, solve), or the draped net and its LSCM fill.
    pub lscm: f64,
    /// Assembly and factorisation of the global system.
    pub factor: f64,
    /// All local steps.
    pub local: f64,
    /// Number of local steps (one per iteration, two when an accelerated point is rejected).
    pub local_steps: u32,
    /// All global solves (right-hand side, triangular solves, write-back).
    pub global: f64,
    /// L-BFGS's own work: the gradient and the two-loop recursion (its candidates' local
    /// steps count under `local`).
    pub acceleration: f64,
}

/// How often the plain step is halved when rounding inverts a face (see `take_plain`).
const ROUNDING_RETRIES: u32 = 8;

/// Iterations after which `flatten` judges whether its first injective attempt has
/// stalled (see `flatten_with_progress`).
const STALL_PROBE: u32 = 5;

/// A step cut by the line search below this fraction of its candidate is short: the
/// candidate runs into a collapse or a contact within a tenth of its length.
const SHORT_STEP: f64 = 0.1;

/// How often the plain step is halved when it raises the combined energy of the barrier.
const BARRIER_RETRIES: u32 = 30;

/// The Armijo constant of the L-BFGS line search.
const ARMIJO: f64 = 1e-4;

/// Which uv buffer a local step reads.
#[derive(Clone, Copy)]
enum Candidate {
    Current,
    Plain,
    Accelerated,
}

/// Moves `to` to the point `from + t (to − from)` of the segment between them; t = 1
/// leaves it untouched (bit for bit).
fn line_point(from: &[[f64; 2]], to: &mut [[f64; 2]], t: f64) {
    if t < 1.0 {
        for (w, x) in to.iter_mut().zip(from) {
            *w = [x[0] + t * (w[0] - x[0]), x[1] + t * (w[1] - x[1])];
        }
    }
}

/// ‖new − old‖_F / ‖old − centroid(old)‖_F over the `used` (referenced) vertices: the
/// paper's stop rule, made independent of where the piece sits in the plane and of
/// vertices no face uses.
fn relative_change(old: &[[f64; 2]], new: &[[f64; 2]], used: &[bool]) -> f64 {
    let count = used.iter().filter(|&&u| u).count().max(1) as f64;
    let cu = used_sum(used, |i| old[i][0]) / count;
    let cv = used_sum(used, |i| old[i][1]) / count;
    let num = used_sum(used, |i| {
        (new[i][0] - old[i][0]).powi(2) + (new[i][1] - old[i][1]).powi(2)
    });
    let den = used_sum(used, |i| {
        (old[i][0] - cu).powi(2) + (old[i][1] - cv).powi(2)
    });
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        f64::INFINITY
    }
}

/// Σ f(i) over the used indices, as `deterministic_sum` (a generic closure: a dynamic call
/// per term cost more than the term).
fn used_sum(used: &[bool], f: impl Fn(usize) -> f64 + Sync) -> f64 {
    deterministic_sum(used.len(), |i| if used[i] { f(i) } else { 0.0 })
}

/// The power of two the solver divides the mesh by before it works on it: 1 for every
/// mesh whose bounding box (of the vertices faces use) has its largest side in [2^-32, 2^32) (about 2.3e-10 to 4.3e9,
/// every unit a mesh is likely written in), which therefore runs untouched; else the power
/// of two that brings that side into [1, 2).
///
/// The Chebyshev problem is scale-equivariant: scaling the mesh by s scales the optimal uv
/// by s, leaves the Jacobians (hence every error measure) unchanged and scales the
/// objective by s². Scaling by a power of two is exact in floating point (only exponents
/// change) and commutes with every operation the solver performs as long as nothing
/// under- or overflows, so a mesh scaled by 2^k flattens to exactly 2^k times the uv of
/// the original, bit for bit. Far from 1 something does: at 1e-160 the face areas
/// (~1e-320) are subnormal and have lost their digits, and the Laplacian's entries (area
/// × gradient², of order 1) with them; near 1e150 squared lengths overflow. Normalised,
/// the areas of faces down to 2^-400 of the mesh's size stay normal.
fn normalising_scale(mesh: &Mesh) -> f64 {
    // Over the vertices faces use: the solver ignores the others, wherever they are.
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let p = mesh.positions();
    for &v in mesh.triangles().iter().flatten() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[v as usize][k]);
            hi[k] = hi[k].max(p[v as usize][k]);
        }
    }
    let side = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    if !side.is_normal() {
        return 1.0; // a single point or subnormal extent: validation refuses its faces
    }
    // side = m · 2^e with m in [1, 2).
    let e = ((side.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    if (-32..32).contains(&e) {
        1.0
    } else {
        f64::from_bits(((e + 1023) as u64) << 52)
    }
}

/// `mesh` with every coordinate multiplied by `factor` (a power of two: exact).
fn scaled_mesh(mesh: &Mesh, factor: f64) -> Mesh {
    let positions = mesh
        .positions()
        .iter()
        .map(|p| [p[0] * factor, p[1] * factor, p[2] * factor])
        .collect();
    Mesh::new(positions, mesh.triangles().to_vec()).expect("the same arrays, scaled exactly")
}

/// Whether an error_avg describes a piece of fabric at all. Per face the Chebyshev error
/// is D² = (‖J1‖ − 1)² + (‖J2‖ − 1)², ‖Ji‖ the length on the surface of a unit step along
/// a yarn; D² ≥ 1 needs a yarn stretched to at least twice its length (or collapsed to
/// nothing), which no woven fabric does. An area-weighted average of 1 or more, or a
/// non-finite one, is therefore never the result of a converged flattening, whatever the
/// stop rule says: it is a stalled iteration or a degenerate result.
pub fn is_fabric_error(error_avg: f64) -> bool {
    error_avg < ERROR_AVG_LIMIT
}

/// The smallest error_avg that is not a piece of fabric (see [`is_fabric_error`]).
pub const ERROR_AVG_LIMIT: f64 = 1.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::Constraints;

    /// With the Newton phase on, a grain run (grain line, draped start, translation pin)
    /// and a pinned run with a yarn line never increase the objective, take Newton steps,
    /// reach the default run's objective within a factor 2, and give the same bits on 1
    /// and 2 threads.
    #[test]
    fn newton_phase_descends_and_is_reproducible() {
        let mesh = crate::generate::spline_panel(16, 9);
        let mut grain = Constraints::new();
        grain.set_grain([0.0, 1.0, 0.0], None);
        let mut pinned = Constraints::new();
        pinned.pin_uv(0, 0.0, 0.0).same_u(&[1, 2]);
        for constraints in [grain, pinned] {
            let run = |newton: bool, threads: usize| {
                let options = SolverOptions {
                    newton,
                    ..SolverOptions::default()
                };
                crate::parallel::in_pool(threads, || {
                    let mut s = Solver::new(&mesh, &constraints, &options).unwrap();
                    s.flatten().unwrap();
                    let accepted = s.newton.as_ref().map_or(0, |n| n.accepted);
                    (s.uv().to_vec(), s.objective_history().to_vec(), accepted)
                })
            };
            let (uv, history, accepted) = run(true, 2);
            assert!(accepted > 0, "no Newton step was taken");
            for w in history.windows(2) {
                assert!(w[1] <= w[0], "the objective rose: {} -> {}", w[0], w[1]);
            }
            let (uv1, history1, _) = run(true, 1);
            assert!(uv
                .iter()
                .zip(&uv1)
                .all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits)));
            assert_eq!(history.len(), history1.len());
            let (_, plain, _) = run(false, 2);
            let (e, e0) = (history[history.len() - 1], plain[plain.len() - 1]);
            assert!(e <= 2.0 * e0, "Newton {e:e} against default {e0:e}");
        }
    }

    /// The half-gradient L-BFGS pairs with its steps must be that of the objective: by the
    /// envelope theorem, d/dε E(x + εd) = 2 gᵀd where the projection is unique. Checked
    /// by central differences along a smooth direction, with and without pins (a pinned
    /// vertex's component of d is zero, as for every step the solver takes).
    #[test]
    fn half_gradient_is_half_the_objective_gradient() {
        let mesh = crate::generate::saddle(12, 1.0, 1.5);
        let mut pinned = Constraints::new();
        pinned.pin_uv(0, 0.0, 0.0).pin_uv(12, 1.0, 0.0);
        let mut line = Constraints::new();
        line.same_u(&[40, 53, 66, 79]);
        for constraints in [Constraints::new(), pinned, line] {
            let options = SolverOptions {
                lbfgs_history: 5,
                ..SolverOptions::default()
            };
            let mut s = Solver::new(&mesh, &constraints, &options).unwrap();
            s.step(3).unwrap();
            // The next iteration gathers the gradient at the current uv, which it keeps in
            // `previous_uv`.
            s.step(1).unwrap();
            s.uv.copy_from_slice(&s.previous_uv);
            // A smooth direction the constraints allow: zero at pins, one u along a line.
            let smooth = |v: usize| {
                let p = mesh.positions()[v];
                [(3.0 * p[1]).sin(), (2.0 * p[0] + p[2]).cos()]
            };
            let mut d: Vec<[f64; 2]> = (0..mesh.vertex_count()).map(smooth).collect();
            for &(v, _) in constraints.pins() {
                d[v as usize] = [0.0; 2];
            }
            for line in constraints.lines(0) {
                let u = d[line[0] as usize][0];
                line.iter().for_each(|&v| d[v as usize][0] = u);
            }
            let slope: f64 = (0..d.len())
                .map(|v| s.gradient[v][0] * d[v][0] + s.gradient[v][1] * d[v][1])
                .sum();
            let energy_at = |s: &mut Solver, eps: f64| {
                let uv = s.uv.clone();
                for (a, (x, d)) in s.accelerated.iter_mut().zip(uv.iter().zip(&d)) {
                    *a = [x[0] + eps * d[0], x[1] + eps * d[1]];
                }
                s.local_step_at(Candidate::Accelerated).0
            };
            let h = 1e-6;
            let difference = (energy_at(&mut s, h) - energy_at(&mut s, -h)) / (2.0 * h);
            let relative = (difference - 2.0 * slope).abs() / difference.abs();
            assert!(
                relative < 1e-5,
                "dE/dε {difference:e} against 2gᵀd {:e}",
                2.0 * slope
            );
        }
    }
}
