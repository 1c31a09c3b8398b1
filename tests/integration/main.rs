//! weft's Rust integration tests of the Rust API and the `weft` command, as one test binary:
//! each file of this folder is a module (one subject each); the helpers they share are in
//! `tests/support/` (also used by `tests/ffi`). One binary instead of one per file because
//! every test binary links weft, faer and the rest, which was much of the build time of
//! `cargo test --release`.
//!
//! One file's tests: its module name as the filter, e.g.
//! `cargo test --release --test integration -- cli_bad_inputs::`; the ignored benchmarks and
//! timings with `-- --ignored --nocapture NAME`.
//!
//! A new test file goes here as a module (`mod name;` below) unless it needs a process of
//! its own: a global rayon pool (`build_global`), environment variables set in the test
//! process, or the C ABI. None of these modules does: the thread-count tests build their own
//! pools and set `RAYON_NUM_THREADS` only for the `weft` processes they start, the scratch
//! folders of `temp_dir` are numbered within the process. The tests that call the C ABI are
//! in `tests/ffi`: its first call installs a process-wide panic hook that keeps the message
//! of any panic on a rayon worker thread out of the output, which would hide why a test here
//! failed. `tests/robustness_miri.rs` is a binary of its own because `scripts/miri.sh` runs
//! exactly it under Miri.

#[path = "../support/mod.rs"]
mod support;
use support::{cli_common, common, cut_common, principal_axis, robustness_common, temp_dir};

// The benchmark binary's tests, with the feature that builds it (`weft-bench`).
#[cfg(feature = "bench")]
mod bench_catalogue;
#[cfg(feature = "bench")]
mod bench_series;
mod cli;
mod cli_bad_inputs;
mod cli_flatten_json;
mod cut_cli;
mod cut_topology;
mod deform_bench;
mod deform_chebyshev;
mod export;
mod flatten_conditioning;
mod flatten_constraints;
mod flatten_grain;
mod flatten_grain_cli;
mod flatten_injective;
mod flatten_invariance;
mod flatten_known_answers;
mod flatten_monotone;
mod flatten_shared_meshes;
mod flatten_step_api;
mod flatten_stop_rule;
mod garment;
mod garment_catalogue;
mod garment_cli;
mod generate_benchmark_meshes;
mod mesh_readers;
mod mesh_stl;
mod mesh_validation;
mod outline_overlaps;
mod robustness_catalogue;
mod robustness_concurrency;
mod robustness_determinism;
mod ruffle_darts;
