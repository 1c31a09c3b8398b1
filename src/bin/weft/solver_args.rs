//! The solver options `weft flatten` and `weft-bench` take by name (`--method`,
//! `--stop-rule`), as clap value enums.

use clap::ValueEnum;
use weft::{Method, StopRule};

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
