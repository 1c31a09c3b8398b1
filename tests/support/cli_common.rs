//! Running the built `weft` binary as users do, in a folder of the test's choosing (the
//! `cli*` tests; their scratch folders come from `temp_dir`).
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

pub const BIN: &str = env!("CARGO_BIN_EXE_weft");

/// Runs `weft ARGS` in `dir`. Backtraces are switched on, so a panic would show its text
/// (which the tests then reject).
pub fn weft(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the weft binary runs")
}

/// Runs `weft-bench ARGS` in `dir` (only with the feature `bench`, which builds it).
#[cfg(feature = "bench")]
pub fn weft_bench(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_weft-bench"))
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the weft-bench binary runs")
}

/// `weft flatten INPUT -o OUTPUT -q` in `dir`.
pub fn flatten_quietly(dir: &Path, input: &Path, output: &Path) -> Output {
    let (input, output) = (input.to_str().unwrap(), output.to_str().unwrap());
    weft(dir, &["flatten", input, "-o", output, "-q"])
}

/// Everything a run printed: stdout, then stderr.
pub fn printed(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}
