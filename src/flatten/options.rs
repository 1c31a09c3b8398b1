//! Options and reports of the flattening solvers.

use super::lscm::LscmWeighting;
use crate::error::{Error, Result};

/// Which energy the iterations minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Chebyshev-net flattening (the paper): yarns keep their length, the weave may shear.
    #[default]
    Chebyshev,
    /// As-rigid-as-possible (Liu et al. 2008): the isometric baseline.
    Arap,
    /// Least-squares conformal map only (no iterations).
    Lscm,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Chebyshev => "chebyshev",
            Method::Arap => "arap",
            Method::Lscm => "lscm",
        }
    }
}

/// When `flatten` stops iterating.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StopRule {
    /// When the result has settled (the default): the objective fell by at most 2 % over
    /// the last 40 iterations (a windowed relative function-value test), or the objective
    /// per unit area is at rounding level (an exact piece), or the relative uv change is
    /// below a thousandth of `tolerance` while the objective fell by at most 0.05 % in the
    /// last iteration (nothing moves any more). See `flatten::stop`. The barrier run of
    /// `Solver::flatten` (for pieces whose optimum folds) settles at 20 % over the 40
    /// iterations instead (see `flatten::barrier`).
    #[default]
    Quality,
    /// The paper's rule: when the relative uv change of one iteration falls below
    /// `tolerance`. It ends accelerated runs early on some pieces.
    Motion,
}

impl StopRule {
    pub fn name(self) -> &'static str {
        match self {
            StopRule::Quality => "quality",
            StopRule::Motion => "motion",
        }
    }
}

/// Solver options; `Default` gives the paper's settings but for the stop rule (see
/// [`StopRule`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SolverOptions {
    pub method: Method,
    /// Most iterations one `flatten()` call runs (default 1000).
    pub max_iterations: u32,
    /// The stop rule (default [`StopRule::Quality`]).
    pub stop_rule: StopRule,
    /// The motion tolerance: with [`StopRule::Motion`], stop when
    /// ‖UV_k − UV_{k−1}‖_F / ‖UV_{k−1} − centroid‖_F falls below this (default 1e-4, the
    /// paper's rule; 0 disables it); with [`StopRule::Quality`], a thousandth of it is the
    /// rule's motion floor.
    pub tolerance: f64,
    /// Stop when the objective's relative decrease in one iteration falls below this
    /// (default 0 = off).
    pub energy_tolerance: f64,
    /// Smallest allowed yarn angle α0 in degrees (paper Sec. 5.2): yarn angles are kept in
    /// [α0, 180° − α0], i.e. shear at most 90° − α0. 0 = no limit; at most 90.
    pub shear_limit_deg: f64,
    /// Face weighting of the LSCM start.
    pub lscm_weighting: LscmWeighting,
    /// Anderson acceleration history length (0 = plain local–global iterations).
    pub anderson_history: u32,
    /// L-BFGS history length (default 0 = off). When above 0, L-BFGS with the global
    /// step's Laplacian as initial Hessian replaces Anderson acceleration: many fewer
    /// iterations on hard meshes (Octo_cut2: 643 → 47–90), the objective still
    /// non-increasing, but there the final error depends on how the input is written
    /// (Octo_cut2 over 16 renderings: error_avg 1.4e-2…35, against 1.34e-2…1.35e-2 for
    /// the default). See `quasi_newton` for the method and BENCHMARKS.md for the
    /// measurements.
    pub lbfgs_history: u32,
    /// Keep the piece cuttable (default true): a flip-free start (the Tutte embedding when
    /// the LSCM or draped start folds or its outline crosses itself, and no pin or yarn
    /// line constrains the start; a draped start is first replaced by the LSCM start
    /// turned onto the grain when that one does neither) and a line search that stops every step short of a
    /// face inverting or the outline touching itself (see `injective`). False gives the
    /// paper's unconstrained iterations, which may fold.
    pub injective: bool,
    /// Gauss–Newton steps with Levenberg–Marquardt damping (see `flatten::newton`) in
    /// place of Anderson's extrapolation, for the Chebyshev method (default false). Each
    /// iteration then also assembles and refactors a 2n × 2n system; barrier runs keep
    /// the plain local–global steps. Measurements: BENCHMARKS.md, grain rows.
    pub newton: bool,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            method: Method::Chebyshev,
            max_iterations: 1000,
            stop_rule: StopRule::Quality,
            tolerance: 1e-4,
            energy_tolerance: 0.0,
            shear_limit_deg: 0.0,
            lscm_weighting: LscmWeighting::Area,
            anderson_history: 5,
            lbfgs_history: 0,
            injective: true,
            newton: false,
        }
    }
}

impl SolverOptions {
    /// Refuses values outside their documented ranges (NaN included).
    pub fn check(&self) -> Result<()> {
        if !(self.tolerance >= 0.0 && self.tolerance.is_finite()) {
            return Err(Error::invalid_argument(format!(
                "tolerance must be a finite number >= 0, got {}",
                self.tolerance
            )));
        }
        if !(self.energy_tolerance >= 0.0 && self.energy_tolerance.is_finite()) {
            return Err(Error::invalid_argument(format!(
                "energy tolerance must be a finite number >= 0, got {}",
                self.energy_tolerance
            )));
        }
        if !(0.0..=90.0).contains(&self.shear_limit_deg) {
            return Err(Error::invalid_argument(format!(
                "shear limit (smallest yarn angle) must be between 0 and 90 degrees, got {}",
                self.shear_limit_deg
            )));
        }
        if self.anderson_history > 50 {
            return Err(Error::invalid_argument(format!(
                "anderson_history must be at most 50, got {}",
                self.anderson_history
            )));
        }
        if self.lbfgs_history > 50 {
            return Err(Error::invalid_argument(format!(
                "lbfgs_history must be at most 50, got {}",
                self.lbfgs_history
            )));
        }
        if self.max_iterations == 0 && self.method != Method::Lscm {
            return Err(Error::invalid_argument(
                "max_iterations must be at least 1 (use method lscm for no iterations)",
            ));
        }
        Ok(())
    }

    /// The allowed yarn-angle interval in radians.
    pub fn yarn_angle_range(&self) -> (f64, f64) {
        use super::chebyshev::MIN_YARN_ANGLE;
        let a0 = self.shear_limit_deg.to_radians().max(MIN_YARN_ANGLE);
        (a0, std::f64::consts::PI - a0)
    }
}

/// What one `step` or `flatten` call did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Report {
    /// Iterations run by this call.
    pub iterations: u32,
    /// Whether a stop rule was met and the result is a piece of fabric at all: false,
    /// whatever the stop rule says, when `error_avg` is non-finite or at least
    /// [`ERROR_AVG_LIMIT`](super::ERROR_AVG_LIMIT) (see `is_fabric_error`). A converged
    /// result may still fold: check `flipped`.
    pub converged: bool,
    /// The local–global objective Σ A_t ‖B_t − Y_t‖² after the last iteration's local step.
    pub objective: f64,
    /// Σ A_t D²_t / Σ A_t of the current uv.
    pub error_avg: f64,
    /// Faces of the current uv that are inverted or collapsed (det B ≤ 0): the piece
    /// folds over itself when this is not 0. The call still succeeds; callers that need a
    /// cuttable piece must check it.
    pub flipped: u32,
    /// Wall time of the call.
    pub seconds: f64,
    /// `flatten` found no injective result at fabric error and returned the unconstrained
    /// one instead (see `Solver::flatten_with_progress`); `flipped` and the outline's
    /// overlaps then say how it folds.
    pub injective_abandoned: bool,
}
