//! Flattening: LSCM start, ARAP baseline and the Chebyshev local–global solver.
//!
//! - local step: `chebyshev` (exact projection onto Chebyshev Jacobians), applied to
//!   all faces by `local_step` (batched, SIMD fast path in `chebyshev_batch`)
//! - global step: `global` (prefactored Poisson solves, constraints eliminated by `layout`)
//! - the loop and the step API: `solver` ([`Solver`]); when it stops: `stop`
//!
//! Public here: [`flatten`], [`Solver`] and its options and reports. The steps themselves
//! are crate-private; the feature `bench-internals` makes `chebyshev`, `global`, `injective`,
//! `layout`, `lscm`, `pins`, `stop` and `tutte` public for the benches and tests that time or
//! check one step alone (no semver promise). Without the feature, the parts of `chebyshev`,
//! `global`, `layout` and `pins` that only those call are unused, and allowed to be.

/// One step's module: public with `bench-internals`, crate-private without, where the
/// parts only the benches and tests call are allowed to be unused (see above).
macro_rules! step_module {
    ($name:ident) => {
        #[cfg(feature = "bench-internals")]
        pub mod $name;
        #[cfg(not(feature = "bench-internals"))]
        #[allow(dead_code)]
        pub(crate) mod $name;
    };
}

pub(crate) mod anderson;
pub(crate) mod barrier;
step_module!(chebyshev);
mod chebyshev_batch;
pub(crate) mod conditioning;
pub(crate) mod drape;
pub(crate) mod face_hessian;
step_module!(global);
mod grain;
pub(crate) mod grain_line;
step_module!(injective);
step_module!(layout);
pub(crate) mod local_step;
pub(crate) mod newton;
pub(crate) mod newton_system;
step_module!(lscm);
mod options;
step_module!(pins);
pub(crate) mod quasi_newton;
mod solver;
mod step_bound;
step_module!(stop);
step_module!(tutte);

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
