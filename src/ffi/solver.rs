//! `weft_solver`: options, the step API, results and measures.

use super::boundary::{
    check_buffer, ffi_call, ffi_value, free_handle, new_handle, nullable, optional_output, output,
    query, reference, reference_mut, uv_rows, write_array, BusyGuard, Failure, Rows,
};
use super::constraints::weft_constraints;
use super::mesh::weft_mesh;
use super::status::weft_status;
use crate::{Constraints, LscmWeighting, Method, Report, Solver, SolverOptions, StopRule};
use std::ffi::{c_int, c_void};
use std::ops::ControlFlow;

/// The energy a solver minimises.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum weft_method {
    /// Chebyshev-net flattening (the default): yarns keep their length, the weave may shear.
    Chebyshev = 0,
    /// As-rigid-as-possible: the isometric baseline.
    Arap = 1,
    /// Least-squares conformal map only, no iterations.
    Lscm = 2,
}

/// Face weighting of the LSCM initialisation.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum weft_lscm_weighting {
    /// Faces weighted by their area (textbook LSCM; the default).
    Area = 0,
    /// Faces weighted by their squared area (as CGAL does).
    AreaSquared = 1,
}

/// When `weft_solver_flatten` stops iterating (set with `weft_solver_set_stop_rule`).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum weft_stop_rule {
    /// When the result has settled (the default): the objective fell by at most 2 % over
    /// the last 40 iterations, or the piece is exact to rounding, or the relative uv change
    /// is below a thousandth of `tolerance`.
    Quality = 0,
    /// The paper's rule: when the relative uv change of one iteration falls below
    /// `tolerance`.
    Motion = 1,
}

/// A `weft_stop_rule` as passed by C: any 32-bit value, checked by
/// `weft_solver_set_stop_rule`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawStopRule(pub u32);

/// A `weft_method` as stored by C: any 32-bit value, checked by `weft_solver_new`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawMethod(pub u32);

/// A `weft_lscm_weighting` as stored by C: any 32-bit value, checked by `weft_solver_new`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawLscmWeighting(pub u32);

/// Progress callback, called after every iteration with the number of iterations since the
/// last start and the local-global objective. Return 0 to continue; non-zero stops the call
/// with `WEFT_ERR_CANCELLED` (the solver keeps the uv of the last completed iteration and can
/// continue). It runs on the thread that called `weft_solver_step` / `weft_solver_flatten`;
/// it must not unwind (no C++ exception may leave it). Any weft call that is given the
/// solver being iterated from inside its callback does nothing and returns
/// `WEFT_ERR_BUSY` (`weft_solver_free` leaves it alive): the solver is mid-iteration. For a
/// live preview, call `weft_solver_step` in a loop and read the solver between the calls.
#[allow(non_camel_case_types)]
pub type weft_progress_fn =
    Option<unsafe extern "C" fn(iteration: u32, objective: f64, user_data: *mut c_void) -> c_int>;

/// Solver options. Always start from `weft_solver_options_default()` and change fields,
/// so that fields added in later versions get their defaults.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct weft_solver_options {
    /// The energy to minimise (default `WEFT_METHOD_CHEBYSHEV`).
    pub method: RawMethod,
    /// Most iterations one `weft_solver_flatten` call runs (default 1000; at least 1 unless
    /// the method is `WEFT_METHOD_LSCM`).
    pub max_iterations: u32,
    /// The motion tolerance (default 1e-4; 0 disables the motion test): with
    /// `WEFT_STOP_RULE_MOTION` (the paper's rule) stop when the relative uv change of one
    /// iteration falls below it; with the default `WEFT_STOP_RULE_QUALITY` a thousandth of it
    /// is the rule's motion floor. The rule itself: `weft_solver_set_stop_rule`.
    pub tolerance: f64,
    /// Stop when the objective's relative decrease in one iteration falls below this
    /// (default 0 = off).
    pub energy_tolerance: f64,
    /// Smallest allowed yarn angle in degrees, 0 to 90 (default 0 = no limit): shear stays
    /// at most 90 - shear_limit_deg degrees.
    pub shear_limit_deg: f64,
    /// Face weighting of the LSCM start (default `WEFT_LSCM_WEIGHTING_AREA`).
    pub lscm_weighting: RawLscmWeighting,
    /// Anderson acceleration history length, 0 to 50 (default 5; 0 = plain local-global
    /// iterations). The objective stays non-increasing either way.
    pub anderson_history: u32,
    /// Called after every iteration; NULL for none (the default).
    pub progress: weft_progress_fn,
    /// Passed unchanged to `progress` (default NULL).
    pub user_data: *mut c_void,
}

/// What one `weft_solver_step` or `weft_solver_flatten` call did.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_report {
    /// Iterations run by this call.
    pub iterations: u32,
    /// Whether a stop rule was met (always true for `WEFT_METHOD_LSCM`).
    pub converged: bool,
    /// The local-global objective after the last iteration.
    pub objective: f64,
    /// Area-weighted average Chebyshev error of the current uv.
    pub error_avg: f64,
    /// Wall time of the call in seconds.
    pub seconds: f64,
}

/// The Chebyshev error (paper Eq. 12) of the current uv; areas are 3D areas.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_error_summary {
    /// sum(A_t D_t^2).
    pub error_sum: f64,
    /// sum(A_t D_t^2) / sum(A_t) (the paper's "avg").
    pub error_avg: f64,
    /// Smallest per-face D^2.
    pub face_min: f64,
    /// Largest per-face D^2.
    pub face_max: f64,
    /// Faces whose uv triangle is inverted or collapsed.
    pub flipped: u32,
    /// Largest shear angle |90 deg - yarn angle| over the faces not flipped, degrees.
    pub max_shear_deg: f64,
}

/// Where the warp ended up against the requested grain (see `weft_solver_grain`).
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_grain_report {
    /// The grain direction used: projected onto the surface at `vertex`, unit length.
    pub direction: [f64; 3],
    /// The seed vertex: the grain's, else the one nearest the area centroid (or the middle
    /// of the grain curve or of the seeding yarn line).
    pub vertex: u32,
    /// Angle in degrees on the surface between the grain and the warp yarn through
    /// `vertex`, the line of constant v of the final uv: where it leaves `vertex` with u
    /// increasing (against the grain) and where it leaves with u decreasing (against the
    /// grain's straight continuation, half the vertex's total angle on), the larger of the
    /// two, measured in the vertex's polar chart; NaN when the uv is degenerate there.
    pub angle_deg: f64,
}

/// Fabric measures of one face of the current uv.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_face_metrics {
    /// Chebyshev error D^2 = (stretch_u - 1)^2 + (stretch_v - 1)^2.
    pub error: f64,
    /// Length on the surface of a unit step along u (warp stretch; 1 = none).
    pub stretch_u: f64,
    /// Length on the surface of a unit step along v (weft stretch; 1 = none).
    pub stretch_v: f64,
    /// Angle between warp and weft on the surface, degrees in [0, 180].
    pub yarn_angle_deg: f64,
    /// Shear angle |90 - yarn_angle_deg|.
    pub shear_deg: f64,
    /// True when the uv triangle is inverted or collapsed.
    pub flipped: bool,
}

/// A flattening in progress: a copy of the mesh and constraints, the options and the
/// current uv. Create with `weft_solver_new`, release with `weft_solver_free`.
#[allow(non_camel_case_types)]
pub struct weft_solver {
    pub(crate) inner: Solver,
    progress: weft_progress_fn,
    user_data: *mut c_void,
}

/// The default options: Chebyshev, 1000 iterations, motion tolerance 1e-4,
/// no energy tolerance, no shear limit, area-weighted LSCM start, Anderson history 5, no
/// progress callback.
#[no_mangle]
pub extern "C" fn weft_solver_options_default() -> weft_solver_options {
    let fallback = options_from(&SolverOptions::default());
    ffi_value(fallback, || options_from(&SolverOptions::default()))
}

fn options_from(o: &SolverOptions) -> weft_solver_options {
    weft_solver_options {
        method: RawMethod(match o.method {
            Method::Chebyshev => weft_method::Chebyshev,
            Method::Arap => weft_method::Arap,
            Method::Lscm => weft_method::Lscm,
        } as u32),
        max_iterations: o.max_iterations,
        tolerance: o.tolerance,
        energy_tolerance: o.energy_tolerance,
        shear_limit_deg: o.shear_limit_deg,
        lscm_weighting: RawLscmWeighting(match o.lscm_weighting {
            LscmWeighting::Area => weft_lscm_weighting::Area,
            LscmWeighting::AreaSquared => weft_lscm_weighting::AreaSquared,
        } as u32),
        anderson_history: o.anderson_history,
        progress: None,
        user_data: std::ptr::null_mut(),
    }
}

fn options_to(o: &weft_solver_options) -> Result<SolverOptions, Failure> {
    let method = match o.method.0 {
        m if m == weft_method::Chebyshev as u32 => Method::Chebyshev,
        m if m == weft_method::Arap as u32 => Method::Arap,
        m if m == weft_method::Lscm as u32 => Method::Lscm,
        m => {
            return Err(Failure::invalid(format!(
                "options.method {m} is not a weft_method"
            )))
        }
    };
    let lscm_weighting = match o.lscm_weighting.0 {
        w if w == weft_lscm_weighting::Area as u32 => LscmWeighting::Area,
        w if w == weft_lscm_weighting::AreaSquared as u32 => LscmWeighting::AreaSquared,
        w => {
            return Err(Failure::invalid(format!(
                "options.lscm_weighting {w} is not a weft_lscm_weighting"
            )))
        }
    };
    // Fields the C struct does not have (added to the core later) keep their defaults.
    #[allow(clippy::needless_update)]
    Ok(SolverOptions {
        method,
        max_iterations: o.max_iterations,
        tolerance: o.tolerance,
        energy_tolerance: o.energy_tolerance,
        shear_limit_deg: o.shear_limit_deg,
        lscm_weighting,
        anderson_history: o.anderson_history,
        ..SolverOptions::default()
    })
}

/// Creates a solver for `mesh` (copied; it must be a valid disk) with `constraints` (NULL for
/// none; copied) and `options` (NULL for the defaults; copied, including the progress
/// callback). Fails with `WEFT_ERR_INVALID_MESH` / `WEFT_ERR_NOT_DISK` naming the offending
/// vertex or face, or `WEFT_ERR_INVALID_ARGUMENT` for bad options or contradictory
/// constraints. On success `*out` receives a handle to free with `weft_solver_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_new(
    mesh: *const weft_mesh,
    constraints: *const weft_constraints,
    options: *const weft_solver_options,
    out: *mut *mut weft_solver,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let mesh = reference(mesh, "mesh")?;
        let empty = Constraints::new();
        let constraints = nullable(constraints, "constraints")?.map_or(&empty, |c| &c.inner);
        let options = nullable(options, "options")?
            .copied()
            .unwrap_or_else(|| options_from(&SolverOptions::default()));
        let inner = Solver::new(&mesh.inner, constraints, &options_to(&options)?)?;
        out.write(new_handle(weft_solver {
            inner,
            progress: options.progress,
            user_data: options.user_data,
        }));
        Ok(())
    })
}

/// Releases a solver. NULL is a no-op.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_free(solver: *mut weft_solver) {
    ffi_value((), || free_handle(solver, "solver"))
}

/// Sets the stop rule of the following `weft_solver_step` / `weft_solver_flatten` calls
/// (the default is `WEFT_STOP_RULE_QUALITY`). `WEFT_ERR_INVALID_ARGUMENT` for a value that
/// is not a `weft_stop_rule`.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_set_stop_rule(
    solver: *mut weft_solver,
    rule: RawStopRule,
) -> weft_status {
    ffi_call(|| {
        let s = reference_mut(solver, "solver")?;
        let rule = match rule.0 {
            r if r == weft_stop_rule::Quality as u32 => StopRule::Quality,
            r if r == weft_stop_rule::Motion as u32 => StopRule::Motion,
            r => {
                return Err(Failure::invalid(format!(
                    "stop rule {r} is not a weft_stop_rule"
                )))
            }
        };
        s.inner.set_stop_rule(rule);
        Ok(())
    })
}

/// Replaces the progress callback and its user data (`progress` NULL for none).
#[no_mangle]
pub unsafe extern "C" fn weft_solver_set_progress(
    solver: *mut weft_solver,
    progress: weft_progress_fn,
    user_data: *mut c_void,
) -> weft_status {
    ffi_call(|| {
        let s = reference_mut(solver, "solver")?;
        s.progress = progress;
        s.user_data = user_data;
        Ok(())
    })
}

/// Switches the injectivity safeguards for the starts and iterations that follow (on by
/// default): a flip-free start (when no pin or yarn line is set: for a draped start that
/// folds, the LSCM start turned onto the grain if that one does not fold, else the Tutte
/// embedding; the Tutte embedding when the LSCM start folds) and a line search that never lets a face invert or
/// the outline cross itself. `false` gives the paper's unconstrained iterations, which
/// may fold (the `--allow-overlap` of the CLI). Kept out of `weft_solver_options`, whose
/// layout is fixed within 0.1.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_set_injective(
    solver: *mut weft_solver,
    injective: bool,
) -> weft_status {
    ffi_call(|| {
        let s = reference_mut(solver, "solver")?;
        s.inner.set_injective(injective);
        Ok(())
    })
}

/// Starts (again) from the LSCM flattening, honouring the constraints. Optional: the first
/// step starts from LSCM when no uv was set.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_init_lscm(solver: *mut weft_solver) -> weft_status {
    ffi_call(|| {
        let s = reference_mut(solver, "solver")?;
        s.inner.init_lscm()?;
        Ok(())
    })
}

/// Starts (again) from the draped net: a Chebyshev net walked on the surface from the grain
/// vertex along the grain, LSCM filling what it does not reach. Optional: the first step
/// starts from it when a grain is set. `WEFT_ERR_INVALID_ARGUMENT` when there is no grain,
/// grain curve or same-u/same-v edge path to drape along.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_init_drape(solver: *mut weft_solver) -> weft_status {
    ffi_call(|| {
        let s = reference_mut(solver, "solver")?;
        s.inner.init_drape()?;
        Ok(())
    })
}

/// Starts from the given uv (warm start): `vertex_count x 2` doubles, u v per vertex;
/// `vertex_count` must equal the mesh's and every value must be finite
/// (`WEFT_ERR_INVALID_ARGUMENT`, naming the vertex).
#[no_mangle]
pub unsafe extern "C" fn weft_solver_set_uv(
    solver: *mut weft_solver,
    uv: *const f64,
    vertex_count: usize,
) -> weft_status {
    ffi_call(|| {
        let s = reference_mut(solver, "solver")?;
        let expected = s.inner.mesh().vertex_count();
        let rows = uv_rows(uv, vertex_count, expected, "the mesh")?;
        s.inner.set_uv(&rows)?;
        Ok(())
    })
}

fn report_from(report: Report) -> weft_report {
    weft_report {
        iterations: report.iterations,
        converged: report.converged,
        objective: report.objective,
        error_avg: report.error_avg,
        seconds: report.seconds,
    }
}

fn run(
    solver: *mut weft_solver,
    report: *mut weft_report,
    body: impl FnOnce(&mut Solver, &mut dyn FnMut(u32, f64) -> ControlFlow<()>) -> crate::Result<Report>,
) -> weft_status {
    ffi_call(|| {
        let s = reference_mut(solver, "solver")?;
        let report = optional_output(report, "report")?;
        // The callback may hand the solver back to weft: such calls are refused while `s`
        // is borrowed here.
        let _busy = BusyGuard::mark(solver);
        let (progress, user_data) = (s.progress, s.user_data);
        let mut callback = |iteration: u32, objective: f64| match progress {
            // SAFETY: a non-NULL `progress` is a function of the `weft_progress_fn` type,
            // registered by the caller with this `user_data`, that does not unwind (header:
            // the progress callback's contract); nothing of weft's is borrowed by it, since
            // re-entry with this solver is refused while the call runs (`BusyGuard`).
            Some(f) if unsafe { f(iteration, objective, user_data) } != 0 => ControlFlow::Break(()),
            _ => ControlFlow::Continue(()),
        };
        let r = body(&mut s.inner, &mut callback)?;
        if let Some(out) = report {
            out.write(report_from(r));
        }
        Ok(())
    })
}

/// Runs up to `iterations` iterations (fewer when a stop rule is met), starting from LSCM
/// when no uv was set. `report` (nullable) receives what the call did, on success only.
/// `WEFT_ERR_CANCELLED` when the progress callback stopped it; `WEFT_ERR_SOLVE_FAILED` when a
/// solve failed or was not finite. After either, the solver keeps the uv of the last
/// completed iteration and can continue.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_step(
    solver: *mut weft_solver,
    iterations: u32,
    report: *mut weft_report,
) -> weft_status {
    run(solver, report, |s, progress| {
        s.step_with_progress(iterations, progress)
    })
}

/// Iterates until a stop rule holds or `max_iterations` iterations have run; otherwise as
/// `weft_solver_step`.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_flatten(
    solver: *mut weft_solver,
    report: *mut weft_report,
) -> weft_status {
    run(solver, report, |s, progress| {
        s.flatten_with_progress(progress)
    })
}

/// The mesh's vertex count (the rows of the uv); 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_vertex_count(solver: *const weft_solver) -> usize {
    query(solver, "solver", 0, |s| s.inner.mesh().vertex_count())
}

/// The mesh's triangle count (the length of per-face outputs); 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_triangle_count(solver: *const weft_solver) -> usize {
    query(solver, "solver", 0, |s| s.inner.mesh().triangle_count())
}

/// Iterations since the last start (LSCM or `weft_solver_set_uv`); 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_iterations(solver: *const weft_solver) -> u32 {
    query(solver, "solver", 0, |s| s.inner.iterations())
}

/// Copies the current uv into `uv_out` (`capacity x 2` doubles, u v per vertex;
/// unreferenced vertices at (0, 0)). Count: `weft_solver_vertex_count`. The getter protocol
/// of the header's preamble: (NULL, 0) is a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer
/// untouched) below the count. `WEFT_ERR_INVALID_ARGUMENT` before the solver has a uv, i.e.
/// before the first `weft_solver_init_lscm`, `weft_solver_set_uv`, `weft_solver_step` or
/// `weft_solver_flatten` (the message says so).
#[no_mangle]
pub unsafe extern "C" fn weft_solver_get_uv(
    solver: *const weft_solver,
    uv_out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let s = reference(solver, "solver")?;
        check_buffer(uv_out, capacity, "uv_out")?;
        if !s.inner.has_uv() {
            return Err(Failure::invalid(
                "the solver has no uv yet: call weft_solver_init_lscm, weft_solver_set_uv, \
                 weft_solver_step or weft_solver_flatten first",
            ));
        }
        let uv = s.inner.uv();
        let rows = Rows::new("uv_out", 2, "vertices", "weft_solver_vertex_count");
        write_array(uv_out, capacity, uv.len(), &rows, || {
            uv.iter().flatten().copied()
        })
    })
}

/// Writes to `*out` where the warp of the current uv runs against the grain.
/// `WEFT_ERR_INVALID_ARGUMENT` (`*out` untouched) when the solver has no grain, grain curve
/// or seeding yarn line, or no uv yet (the message says which).
#[no_mangle]
pub unsafe extern "C" fn weft_solver_grain(
    solver: *const weft_solver,
    out: *mut weft_grain_report,
) -> weft_status {
    ffi_call(|| {
        let s = reference(solver, "solver")?;
        let out = output(out, "out")?;
        let Some(g) = s.inner.grain_report() else {
            return Err(Failure::invalid(
                "the solver has no grain: set one with weft_constraints_set_grain or \
                 weft_constraints_set_grain_curve before weft_solver_new",
            ));
        };
        require_uv(s)?;
        let report = weft_grain_report {
            direction: g.direction,
            vertex: g.vertex,
            angle_deg: g.angle_deg,
        };
        out.write(report);
        Ok(())
    })
}

/// Writes the Chebyshev error summary of the current uv to `*out`.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_error(
    solver: *const weft_solver,
    out: *mut weft_error_summary,
) -> weft_status {
    ffi_call(|| {
        let s = reference(solver, "solver")?;
        let out = output(out, "out")?;
        let e = s.inner.error();
        let summary = weft_error_summary {
            error_sum: e.error_sum,
            error_avg: e.error_avg,
            face_min: e.face_min,
            face_max: e.face_max,
            flipped: e.flipped,
            max_shear_deg: e.max_shear_deg,
        };
        out.write(summary);
        Ok(())
    })
}

/// Refuses a solver that has no uv yet (before any start).
fn require_uv(s: &weft_solver) -> Result<(), Failure> {
    if s.inner.has_uv() {
        return Ok(());
    }
    Err(Failure::invalid(
        "the solver has no uv yet: call weft_solver_init_drape, weft_solver_init_lscm, \
         weft_solver_set_uv, weft_solver_step or weft_solver_flatten first",
    ))
}

/// Writes to `*out_count` the number of pairs of outline (boundary) edges of the current
/// uv that cross or touch: the piece overlaps itself in the plane and cannot be cut as it
/// is. Edges sharing a vertex count only when they overlap along a stretch; the counting
/// stops at 2^24 pairs. `*out_count` is written only on success;
/// `WEFT_ERR_INVALID_ARGUMENT` before the solver has a uv (the message says so).
#[no_mangle]
pub unsafe extern "C" fn weft_solver_overlaps(
    solver: *const weft_solver,
    out_count: *mut u32,
) -> weft_status {
    ffi_call(|| {
        let s = reference(solver, "solver")?;
        let out = output(out_count, "out_count")?;
        require_uv(s)?;
        let count = s.inner.overlaps().count;
        out.write(count);
        Ok(())
    })
}

/// Fills `out[0 .. weft_solver_triangle_count)` with `f(metrics of face t)` (the getter
/// protocol; the metrics are computed only when there is a buffer to fill).
fn per_face<T: Copy>(
    solver: *const weft_solver,
    out: *mut T,
    capacity: usize,
    buffer: &'static str,
    f: impl Fn(&crate::FaceMetrics) -> T,
) -> weft_status {
    ffi_call(|| {
        let s = reference(solver, "solver")?;
        let n = s.inner.mesh().triangle_count();
        let rows = Rows::new(buffer, 1, "triangles", "weft_solver_triangle_count");
        write_array(out, capacity, n, &rows, || {
            s.inner.face_metrics().iter().map(&f).collect::<Vec<_>>()
        })
    })
}

/// Writes the Chebyshev error D^2 of every face (`capacity` doubles, infinite for a
/// collapsed face). Count: `weft_solver_triangle_count`. Otherwise as `weft_solver_get_uv`'s
/// protocol.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_face_errors(
    solver: *const weft_solver,
    out: *mut f64,
    capacity: usize,
) -> weft_status {
    per_face(solver, out, capacity, "out", |m| m.error)
}

/// Writes the shear angle |90 deg - yarn angle| of every face in degrees (`capacity`
/// doubles). Count: `weft_solver_triangle_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_shear_angles(
    solver: *const weft_solver,
    out_deg: *mut f64,
    capacity: usize,
) -> weft_status {
    per_face(solver, out_deg, capacity, "out_deg", |m| m.shear_deg())
}

/// Writes the fabric measures of every face (`capacity` entries).
/// Count: `weft_solver_triangle_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_face_metrics(
    solver: *const weft_solver,
    out: *mut weft_face_metrics,
    capacity: usize,
) -> weft_status {
    per_face(solver, out, capacity, "out", |m| weft_face_metrics {
        error: m.error,
        stretch_u: m.stretch_u,
        stretch_v: m.stretch_v,
        yarn_angle_deg: m.yarn_angle.to_degrees(),
        shear_deg: m.shear_deg(),
        flipped: m.flipped,
    })
}

/// The number of entries `weft_solver_objective_history` writes: the objective of the start
/// uv, then one per iteration since the last start (0 before the first iteration); 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_objective_history_count(solver: *const weft_solver) -> usize {
    history_count(solver)
}

fn history_count(solver: *const weft_solver) -> usize {
    query(solver, "solver", 0, |s| s.inner.objective_history().len())
}

/// The same as `weft_solver_objective_history_count` (the name of 0.1.0, kept for the ABI).
#[no_mangle]
pub unsafe extern "C" fn weft_solver_objective_history_length(solver: *const weft_solver) -> usize {
    history_count(solver)
}

/// Writes the local-global objective history since the last start (`capacity` doubles,
/// non-increasing). Count: `weft_solver_objective_history_count`. The getter protocol of the
/// header's preamble: (NULL, 0) is a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer
/// untouched) below the count.
#[no_mangle]
pub unsafe extern "C" fn weft_solver_objective_history(
    solver: *const weft_solver,
    out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let s = reference(solver, "solver")?;
        let history = s.inner.objective_history();
        let rows = Rows::new("out", 1, "entries", "weft_solver_objective_history_count");
        write_array(out, capacity, history.len(), &rows, || {
            history.iter().copied()
        })
    })
}
