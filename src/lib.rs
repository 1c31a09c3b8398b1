//! weft: flattening and deformation of triangle meshes as woven fabric.
//!
//! Woven yarns barely stretch while the weave shears, so the map from a flat piece to the
//! surface should be a Chebyshev net: unit length along warp (u) and weft (v), any angle
//! between them. weft computes such flattenings by local–global optimisation (LSCM start,
//! an exact per-face projection onto Chebyshev Jacobians, one prefactored sparse solve per
//! iteration).
//!
//! ```no_run
//! use weft::{Mesh, Solver, SolverOptions, Constraints};
//! let mesh = Mesh::from_file("piece.obj")?;
//! let mut solver = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default())?;
//! let report = solver.flatten()?;
//! println!("{} iterations, error_avg {:e}", report.iterations, solver.error().error_avg);
//! # Ok::<(), weft::Error>(())
//! ```

// A library embedded in CAD programs must not write to their terminal: every message goes
// into an `Error` or a report. Tests may print their measurements.
#![cfg_attr(
    not(test),
    deny(clippy::print_stdout, clippy::print_stderr, clippy::dbg_macro)
)]

pub mod constraints;
pub mod darts;
pub mod deform;
pub mod error;
pub mod export;
pub mod fallible;
pub mod ffi;
pub mod flatten;
pub mod garment;
// Test meshes (saddles, hemispheres, cut cylinders, ...) for the tests, examples, benches and
// fuzz targets: they panic on bad parameters by design, so they are no API for programs.
#[cfg(feature = "test-meshes")]
pub mod generate;
#[cfg(all(test, not(feature = "test-meshes")))]
pub(crate) mod generate;
pub mod geometry;
pub mod io;
pub mod isolines;
// Crate-private: the solver's algebra is no API. Its mod.rs re-exports `adjacency_of_upper`,
// which nothing in the crate uses any more.
#[allow(unused_imports)]
pub(crate) mod linalg;
pub mod mesh;
pub mod metrics;
pub mod outline;
mod parallel;
pub use parallel::{set_threads, threads, MAX_THREADS};
pub mod pattern;
pub mod seams;

pub use constraints::{Constraints, Grain};
pub use darts::{flatten_with_darts, Dart, DartOptions, DartedPiece};
pub use deform::{Collider, DeformReport, Deformer, DeformerOptions};
pub use error::{Error, ErrorKind, Result};
pub use flatten::{
    flatten, GrainReport, LscmWeighting, Method, Report, Solver, SolverOptions, StopRule,
};
pub use garment::{Garment, GarmentOptions, GarmentSolution};
pub use io::obj::write_obj_cut;
pub use isolines::{Axis, Isoline, Net};
pub use mesh::{cut_along, cut_to_disk, cut_to_disk_along, CutMesh, Mesh, ValidationReport};
pub use metrics::{ErrorSummary, FaceMetrics};
pub use pattern::{Piece, PieceOptions};
pub use seams::{seam_report, SeamLength};
