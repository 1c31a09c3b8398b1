//! The C ABI (rules in include/weft.h): opaque handles, status codes, the thread-local last error and
//! the panic boundary. This layer converts pointers to slices, calls the Rust API and maps
//! errors to status codes; no algorithm lives here. `include/weft.h` is generated from this
//! module by `build.rs` (cbindgen); the conventions and the thread-safety rules are stated in
//! the header's preamble (`cbindgen.toml`).
//!
//! Every exported body runs inside `boundary::ffi_call` / `boundary::ffi_value`, and every
//! access through a pointer it receives goes through the checked helpers of
//! `boundary.rs` (handles, input arrays, outputs, strings): the exported functions hold no
//! unsafe code of their own but for the call of the progress callback.

// The pointer contract of every export is the one stated once in the header's preamble
// (pointers are NULL or valid for the documented lengths); repeating it per function as a
// `# Safety` section would only add noise to the generated header.
#![allow(clippy::missing_safety_doc)]

// The panic boundary is public only for the tests that call it directly (a panic inside
// an exported body); its pointer helpers stay private to `ffi` either way.
#[cfg(feature = "bench-internals")]
pub mod boundary;
#[cfg(not(feature = "bench-internals"))]
pub(crate) mod boundary;
mod constraints;
mod cut;
mod deformer;
mod export;
mod garment;
mod garment_options;
mod garment_report;
mod last_error;
mod mesh;
mod mesh_desc;
mod outline;
mod polylines;
mod solver;
mod status;

pub use constraints::*;
pub use cut::*;
pub use deformer::*;
pub use export::*;
pub use garment::*;
pub use garment_options::*;
pub use garment_report::*;
pub use last_error::weft_last_error_message;
pub use mesh::*;
pub use mesh_desc::*;
pub use outline::*;
pub use polylines::*;
pub use solver::*;
pub use status::{weft_status, weft_status_name, RawStatus};

use std::ffi::c_char;

/// The library version as `"MAJOR.MINOR.PATCH"` (equal to the `WEFT_VERSION_*` macros of the
/// header the program was compiled with, if it matches the library it runs with). Static;
/// never NULL.
#[no_mangle]
pub extern "C" fn weft_version() -> *const c_char {
    const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");
    boundary::ffi_value(c"".as_ptr(), || VERSION.as_ptr().cast())
}

/// Sets the number of threads weft computes with, for every later call in this process:
/// 0 = automatic (the default: `RAYON_NUM_THREADS`, else one per core), 1 = the calling
/// thread only (no worker thread is started at all), n = a pool of n worker threads (the
/// calling thread waits while they work). Calls already running finish with the count they
/// started with; a pool of an earlier count is stopped once they return. Results are bit for
/// bit the same for every count. Above 4096: WEFT_ERR_INVALID_ARGUMENT, nothing changed.
/// Beside a host's own pool (TBB, OpenMP) 1 avoids oversubscription.
#[no_mangle]
pub extern "C" fn weft_set_threads(threads: usize) -> weft_status {
    boundary::ffi_call(|| Ok(crate::parallel::set_threads(threads)?))
}

/// The number of threads the next call computes with: the count given to
/// `weft_set_threads`, or for 0 the automatic count. Never 0.
#[no_mangle]
pub extern "C" fn weft_threads() -> usize {
    boundary::ffi_value(1, crate::parallel::threads)
}
