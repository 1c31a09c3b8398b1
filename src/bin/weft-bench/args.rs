//! The flags of `weft-bench`: the solver options of the runs, the meshes, and the scaling
//! series (`--series`) with its sizes, families and outputs.

use crate::solver_args::{MethodArg, StopRuleArg};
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
    /// Energy to minimise
    #[arg(long, value_enum, default_value_t = MethodArg::Chebyshev)]
    pub method: MethodArg,
    /// Most iterations per run
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1000,
        allow_negative_numbers = true
    )]
    pub max_iters: u32,
    /// When to stop iterating (see `weft flatten --help`)
    #[arg(long, value_enum, default_value_t = StopRuleArg::Quality)]
    pub stop_rule: StopRuleArg,
    /// The motion tolerance: with --stop-rule motion, stop when the relative uv change is
    /// below T; with the quality rule, T/1000 is its motion floor, applied once the objective
    /// falls by at most 0.05 % per iteration
    #[arg(
        long,
        value_name = "T",
        default_value_t = 1e-4,
        allow_negative_numbers = true
    )]
    pub tol: f64,
    /// Anderson acceleration history (0 = plain local–global iterations)
    #[arg(long, value_name = "N", default_value_t = SolverOptions::default().anderson_history, allow_negative_numbers = true)]
    pub anderson: u32,
    /// L-BFGS history (0 = off, the default; 1..=50 replaces Anderson acceleration): many
    /// fewer iterations on hard meshes, the objective still non-increasing, but there the
    /// final error depends on rounding (how the input is written); --tol 3e-4 is the
    /// rendering-independent way to stop sooner
    #[arg(long, value_name = "N", default_value_t = SolverOptions::default().lbfgs_history, allow_negative_numbers = true)]
    pub lbfgs: u32,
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
    let options = SolverOptions {
        method: args.method.into(),
        max_iterations: args.max_iters,
        stop_rule: args.stop_rule.into(),
        tolerance: args.tol,
        anderson_history: args.anderson,
        lbfgs_history: args.lbfgs,
        ..SolverOptions::default()
    };
    options.check().map_err(|e| Failure::from_weft(&e))?;
    Ok(options)
}
