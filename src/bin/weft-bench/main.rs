//! `weft-bench`: the benchmark harness of weft (feature `bench`; not part of the `weft`
//! program users install, and the only binary that links plotters).
//!
//! - `weft-bench [--runs N] [--meshes DIR] ...`: the catalogue, in process: per mesh the
//!   medians of the whole pipeline and of the flattening alone (catalogue.rs).
//! - `weft-bench --series ...`: the scaling series, one child `weft flatten --json` process
//!   per run, with per-phase medians, peak memory and growth exponents (series.rs).
//!
//! A markdown report goes to stdout; exit status 0, 2 bad input (a missing --meshes folder,
//! options out of range, usage), 1 a run that failed. Errors read `weft-bench: error: ...`.

mod args;
mod catalogue;
mod series;

// `weft`'s own pipeline, output rules, failure type and option enums, compiled into this
// binary as well: the catalogue times exactly the code `weft flatten` runs, and the flags mean
// the same. Two binaries of one package share code through the library or by path; these
// files are the command line's, not library API. Each binary uses a part of them.
#[allow(dead_code)]
#[path = "../weft/failure.rs"]
mod failure;
#[allow(dead_code)]
#[path = "../weft/output.rs"]
mod output;
#[allow(dead_code)]
#[path = "../weft/pipeline.rs"]
mod pipeline;
#[path = "../weft/solver_args.rs"]
mod solver_args;

use clap::Parser;
use failure::Failure;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "weft-bench",
    version,
    about = "Time weft's flattening on the shared and generated meshes (markdown on stdout); \
             --series: how the time grows with the mesh size"
)]
struct Cli {
    #[command(flatten)]
    args: args::BenchArgs,
}

fn main() -> ExitCode {
    failure::install_panic_hook("weft-bench");
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return failure::usage("weft-bench", e),
    };
    let result = if cli.args.series {
        series::run(&cli.args)
    } else {
        catalogue::run(&cli.args)
    };
    failure::exit("weft-bench", result)
}
