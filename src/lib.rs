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
// Unsafe code is confined: the C ABI (`ffi`, whose pointer access is in `ffi/boundary.rs`)
// and the one call of the AVX2 copy of the Chebyshev projection (`flatten/chebyshev_batch.rs`,
// a `#[target_feature]` function, which is `unsafe` to call on the supported Rust versions)
// are the only places allowed it. Every unsafe block states, in a `// SAFETY:` comment, the
// precondition it relies on.
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

pub mod constraints;
pub mod darts;
pub mod deform;
pub mod error;
pub mod export;
pub mod fallible;
// The C ABI: `#[no_mangle]` and `unsafe extern "C"` functions, and the pointer helpers.
#[allow(unsafe_code)]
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
