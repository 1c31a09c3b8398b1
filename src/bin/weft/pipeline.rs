//! The flattening pipeline shared by `weft flatten` and `weft-bench`: read, validate, LSCM
//! start, iterate, write; each stage timed.

use crate::Failure;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;
use weft::{
    Constraints, ErrorKind, ErrorSummary, GrainReport, Mesh, Report, Solver, SolverOptions,
};

/// Wall-clock seconds of each stage.
#[derive(Debug, Clone, Copy, Default)]
pub struct Timings {
    /// Reading and parsing the input file.
    pub read: f64,
    /// Validation and per-face precomputation (`Solver::new`).
    pub setup: f64,
    /// The LSCM start.
    pub lscm: f64,
    /// The iterations (the flattening alone, as the paper times it).
    pub iterate: f64,
    /// Writing the outputs (the OBJ, and the SVG when asked for).
    pub write: f64,
    /// Everything, read to write.
    pub total: f64,
}

/// What one run produced.
pub struct Outcome {
    pub vertices: usize,
    pub faces: usize,
    pub unreferenced: usize,
    pub report: Report,
    /// The error of the start (LSCM, or the draped net when a grain is set).
    pub lscm_error: ErrorSummary,
    /// Where the warp ended up against the grain; `None` without a grain.
    pub grain: Option<GrainReport>,
    /// The error of the final uv.
    pub error: ErrorSummary,
    /// The objective of the first and the last iteration (None without iterations).
    pub objective_first: Option<f64>,
    pub objective_last: Option<f64>,
    pub timings: Timings,
    /// The solver's own cumulative phase times (`Solver::timings`: LSCM, factorisation,
    /// local and global steps), for `weft flatten --json` and `weft-bench --series`.
    pub phases: weft::flatten::Timings,
    /// The flattening, `#V by 2`.
    pub uv: Vec<[f64; 2]>,
}

/// Reads a mesh; every failure is bad input (exit 2): a missing or unreadable file too.
pub fn load(input: &Path) -> Result<Mesh, Failure> {
    Mesh::from_file(input).map_err(|e| match e.kind {
        // The reader's messages already name the path.
        ErrorKind::Io | ErrorKind::InvalidMesh | ErrorKind::NotDisk => Failure::input(e.message),
        _ => Failure::from_weft(&e),
    })
}

/// Runs the whole pipeline on `input` with `constraints`, the outputs written by
/// `write(mesh, uv)` (timed as the write stage); `progress(iteration, objective)` is called
/// after every iteration.
pub fn run_with(
    input: &Path,
    constraints: &Constraints,
    options: &SolverOptions,
    progress: &mut dyn FnMut(u32, f64) -> ControlFlow<()>,
    write: impl FnOnce(&Mesh, &[[f64; 2]]) -> Result<(), Failure>,
) -> Result<Outcome, Failure> {
    options.check().map_err(|e| Failure::from_weft(&e))?;
    let start = Instant::now();
    let mesh = load(input)?;
    let t_read = start.elapsed().as_secs_f64();
    let mut outcome = flatten_mesh(&mesh, input, constraints, options, progress)?;
    let t_write = Instant::now();
    write(&mesh, &outcome.uv)?;
    outcome.timings.read = t_read;
    outcome.timings.write = t_write.elapsed().as_secs_f64();
    outcome.timings.total = start.elapsed().as_secs_f64();
    Ok(outcome)
}

/// Validates, starts (from the draped net when `constraints` set a grain, else from LSCM)
/// and iterates; `name` labels mesh errors.
pub fn flatten_mesh(
    mesh: &Mesh,
    name: &Path,
    constraints: &Constraints,
    options: &SolverOptions,
    progress: &mut dyn FnMut(u32, f64) -> ControlFlow<()>,
) -> Result<Outcome, Failure> {
    let t = Instant::now();
    let mut solver = Solver::new(mesh, constraints, options).map_err(|e| {
        let mut f = Failure::from_weft(&e);
        if matches!(e.kind, ErrorKind::InvalidMesh | ErrorKind::NotDisk) {
            f.message = format!("{}: {}", name.display(), f.message);
        }
        f
    })?;
    let setup = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let grain = constraints.grain().is_some() || constraints.grain_curve().is_some();
    if grain && options.method != weft::Method::Lscm {
        solver.init_drape()
    } else {
        solver.init_lscm()
    }
    .map_err(|e| Failure::from_weft(&e))?;
    let lscm = t.elapsed().as_secs_f64();
    let lscm_error = solver.error();
    let t = Instant::now();
    let report = solver
        .flatten_with_progress(progress)
        .map_err(|e| Failure::from_weft(&e))?;
    let iterate = t.elapsed().as_secs_f64();
    let error = solver.error();
    let history = solver.objective_history();
    let mut referenced = vec![false; mesh.vertex_count()];
    for tri in mesh.triangles() {
        for &v in tri {
            referenced[v as usize] = true;
        }
    }
    let outcome = Outcome {
        vertices: mesh.vertex_count(),
        faces: mesh.triangle_count(),
        unreferenced: referenced.iter().filter(|&&r| !r).count(),
        report,
        lscm_error,
        error,
        grain: solver.grain_report().filter(|_| grain),
        objective_first: history.first().copied(),
        objective_last: history.last().copied(),
        uv: solver.uv().to_vec(),
        phases: solver.timings(),
        timings: Timings {
            setup,
            lscm,
            iterate,
            ..Timings::default()
        },
    };
    Ok(outcome)
}
