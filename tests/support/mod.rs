//! The helpers of the Rust integration-test crates (`tests/integration`, `tests/ffi`), in one
//! folder. A crate includes this file once and names the parts it uses at its root:
//!
//! ```ignore
//! #[path = "../support/mod.rs"]
//! mod support;
//! use support::{cli_common, common, temp_dir};
//! ```
//!
//! so that its test files write `crate::common::X`, `crate::temp_dir::TempDir` and so on.
//! `tests/robustness_miri.rs` and the fuzz targets stand alone and include single files.
#![allow(dead_code, unused_imports)]

/// Running the built `weft` (and, with the feature `bench`, `weft-bench`) binaries.
pub mod cli_common;
/// Meshes and checks shared by the `flatten_*` tests.
pub mod common;
/// Closed and tubular meshes for the cut tests, and the consistency check of a cut.
pub mod cut_common;
/// The C-API helpers of `tests/ffi`: the last error message, a mesh handle.
pub mod ffi_common;
/// The largest-variance direction of a mesh's vertices (the grain given to shared meshes).
pub mod principal_axis;
/// The bad-input catalogue (Rust API, CLI; the C tests hold the same cases).
pub mod robustness_common;
/// A fresh scratch folder per test.
pub mod temp_dir;
