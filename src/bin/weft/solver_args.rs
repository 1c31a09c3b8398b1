//! The iteration flags `weft flatten` and `weft-bench` share (`--method`, `--max-iters`,
//! `--stop-rule`, `--tol`, `--anderson`, `--lbfgs`), one struct so their help cannot drift
//! apart, and the value enums they take by name.

use clap::{Args, ValueEnum};
use weft::{Method, SolverOptions, StopRule};

#[derive(Args, Debug, Clone)]
pub struct IterationArgs {
    /// Energy to minimise
    #[arg(long, value_enum, default_value_t = MethodArg::Chebyshev)]
    pub method: MethodArg,
    /// Most iterations
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1000,
        allow_negative_numbers = true
    )]
    pub max_iters: u32,
    /// When to stop iterating
    #[arg(long, value_enum, default_value_t = StopRuleArg::Quality)]
    pub stop_rule: StopRuleArg,
    /// The motion tolerance: with --stop-rule motion, stop when the relative uv change of
    /// one iteration, ‖ΔUV‖ / ‖UV − centroid‖, is below T; with the quality rule, T/1000 is
    /// its motion floor, applied once the objective falls by at most 0.05 % per iteration
    /// (0 = no motion test; with motion, 0 runs every iteration)
    #[arg(
        long,
        value_name = "T",
        default_value_t = 1e-4,
        allow_negative_numbers = true
    )]
    pub tol: f64,
    /// Anderson acceleration history (0 = plain local–global iterations; 0..=50)
    #[arg(long, value_name = "N", default_value_t = SolverOptions::default().anderson_history, allow_negative_numbers = true)]
    pub anderson: u32,
    /// L-BFGS history (0 = off, the default; 1..=50 replaces Anderson acceleration): many
    /// fewer iterations on hard meshes, the objective still non-increasing, but there the
    /// final error depends on rounding (how the input is written); --tol 3e-4 is the
    /// rendering-independent way to stop sooner
    #[arg(long, value_name = "N", default_value_t = SolverOptions::default().lbfgs_history, allow_negative_numbers = true)]
    pub lbfgs: u32,
}

impl IterationArgs {
    /// `options` with these flags' values (not yet checked).
    pub fn apply(&self, options: SolverOptions) -> SolverOptions {
        SolverOptions {
            method: self.method.into(),
            max_iterations: self.max_iters,
            stop_rule: self.stop_rule.into(),
            tolerance: self.tol,
            anderson_history: self.anderson,
            lbfgs_history: self.lbfgs,
            ..options
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Chebyshev net: yarns keep their length, the weave may shear (the default)
    Chebyshev,
    /// As-rigid-as-possible: the isometric baseline
    Arap,
    /// Least-squares conformal map only (no iterations)
    Lscm,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Chebyshev => Method::Chebyshev,
            MethodArg::Arap => Method::Arap,
            MethodArg::Lscm => Method::Lscm,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum StopRuleArg {
    /// When the result has settled (the default): the objective fell by at most 2 % over
    /// the last 40 iterations, or the objective per unit area is at rounding level
    /// (≤ 1e-20: an exact net or a developable piece), or the relative uv change is below
    /// --tol/1000 while the last iteration lowered the objective by at most the settled
    /// rate of 0.05 %
    Quality,
    /// The paper's rule: when the relative uv change of one iteration is below --tol
    Motion,
}

impl From<StopRuleArg> for StopRule {
    fn from(r: StopRuleArg) -> StopRule {
        match r {
            StopRuleArg::Quality => StopRule::Quality,
            StopRuleArg::Motion => StopRule::Motion,
        }
    }
}
