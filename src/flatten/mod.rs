//! Flattening: LSCM start, ARAP baseline and the Chebyshev local–global solver.
//!
//! - local step: [`chebyshev`] (exact projection onto Chebyshev Jacobians), applied to
//!   all faces by `local_step` (batched, SIMD fast path in `chebyshev_batch`)
//! - global step: [`global`] (prefactored Poisson solves, constraints eliminated by [`layout`])
//! - the loop and the step API: [`solver`]; when it stops: [`stop`]

pub(crate) mod anderson;
pub mod barrier;
pub mod chebyshev;
mod chebyshev_batch;
pub mod conditioning;
pub mod drape;
pub mod global;
mod grain;
mod grain_line;
pub mod injective;
pub mod layout;
pub(crate) mod local_step;
pub mod lscm;
mod options;
pub mod pins;
mod quasi_newton;
mod solver;
mod step_bound;
pub mod stop;
pub mod tutte;

pub use grain::GrainReport;
pub use lscm::LscmWeighting;
pub use options::{Method, Report, SolverOptions, StopRule};
pub use solver::{is_fabric_error, Solver, Timings, ERROR_AVG_LIMIT};

use crate::constraints::Constraints;
use crate::error::Result;
use crate::mesh::Mesh;

/// One call: flattens `mesh` with `options` and no constraints; returns the uv
/// (`#V by 2`), the report and the error summary.
pub fn flatten(
    mesh: &Mesh,
    options: &SolverOptions,
) -> Result<(Vec<[f64; 2]>, Report, crate::metrics::ErrorSummary)> {
    let mut solver = Solver::new(mesh, &Constraints::new(), options)?;
    let report = solver.flatten()?;
    let summary = solver.error();
    Ok((solver.uv().to_vec(), report, summary))
}
