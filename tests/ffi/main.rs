//! weft's C ABI called from Rust, as one test binary: each file of this folder is a module.
//! Apart from `tests/integration` because the first C call installs a process-wide panic
//! hook (src/ffi/boundary.rs) that keeps the message of a panic on a rayon worker thread out
//! of the output; here that is what the tests expect, there it would hide why a test failed.
//!
//! One file's tests: its module name as the filter, e.g.
//! `cargo test --release --test ffi -- ffi_api::`; the ignored timings with
//! `-- --ignored --nocapture NAME`.

#[path = "../support/mod.rs"]
mod support;
// Every helper under its usual name (`crate::common::X`), whether or not a file here uses it.
#[allow(unused_imports)]
use support::{cli_common, common, cut_common, ffi_common, robustness_common, temp_dir};

mod conditioning_ffi;
mod cut_ffi;
mod deform_cli_ffi;
mod export_ffi;
mod ffi_api;
mod ffi_header;
mod garment_ffi;
mod getters_walk;
mod grain_ffi;
mod isolines;
mod mesh_desc_ffi;
mod stop_rule_ffi;
