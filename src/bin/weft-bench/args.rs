//! The flags of `weft-bench`: the solver options of the runs, the meshes, and the scaling
//! series (`--series`) with its sizes, families and outputs.

use crate::solver_args::IterationArgs;
use crate::Failure;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use weft::SolverOptions;

/// The meshes directory used when --meshes is not given, relative to the current directory.
pub const DEFAULT_MESHES: &str = "../shared/meshes";

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Runs per mesh; the table shows medians
    #[arg(long, value_name = "N", default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..), allow_negative_numbers = true)]
    pub runs: u32,
    /// Directory of *.obj meshes [default: ../shared/meshes when it exists]
    #[arg(long, value_name = "DIR")]
    pub meshes: Option<PathBuf>,
    #[command(flatten)]
    pub iteration: IterationArgs,
    /// Leave out the generated meshes
    #[arg(long)]
    pub no_generated: bool,
    /// Scaling series instead of the catalogue: generated meshes of --sizes faces, each
    /// flattened --runs times by a child `weft flatten --json` process; per-phase medians,
    /// peak memory, fitted growth exponents. With --meshes DIR, that folder's meshes are
    /// added as single points
    #[arg(long)]
    pub series: bool,
    /// --series: target face counts, comma-separated
    #[arg(
        long,
        value_name = "N,N,..",
        value_delimiter = ',',
        default_value = "3000,10000,30000,100000,300000,1000000",
        value_parser = clap::value_parser!(u64).range(1..),
        requires = "series"
    )]
    pub sizes: Vec<u64>,
    /// --series: which generated meshes (`all` = hemisphere and sheet)
    #[arg(long, value_enum, default_value_t = Family::All, requires = "series")]
    pub family: Family,
    /// --series: write a log–log SVG plot of seconds against faces
    #[arg(long, value_name = "FILE.svg", requires = "series")]
    pub plot: Option<PathBuf>,
    /// --series: save every run's raw numbers (the child's JSON) and the medians as JSON
    #[arg(long, value_name = "FILE", requires = "series")]
    pub json_out: Option<PathBuf>,
}

/// The generated families of `weft-bench --series`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Family {
    /// `generate::irregular_hemisphere`: the unit hemisphere, rings, jittered, shuffled
    Hemisphere,
    /// `generate::irregular_sheet`: a jittered grid on a gentle saddle, shuffled
    Sheet,
    /// Both
    All,
}

/// The solver options the bench flags select, checked.
pub fn solver_options(args: &BenchArgs) -> Result<SolverOptions, Failure> {
    let options = args.iteration.apply(SolverOptions::default());
    options.check().map_err(|e| Failure::from_weft(&e))?;
    Ok(options)
}
