//! The options of a deformation and the report of a `step` or `deform` call.

use crate::error::{Error, Result};

/// Deformation options; `Default` gives plain Chebyshev deformation (no regularisers, no
/// forces).
#[derive(Debug, Clone, PartialEq)]
pub struct DeformerOptions {
    /// Shear regulariser weight w_s ≥ 0 (0 = off): adds w_s Σ A ‖J − R‖², pulling the yarn
    /// angle towards 90°.
    pub shear_weight: f64,
    /// Bending weight w_b ≥ 0 (0 = off), in uv length²: adds w_b Σ_interior |L x|² / m.
    pub bending_weight: f64,
    /// Gravity acceleration (default 0).
    pub gravity: [f64; 3],
    /// Mass per unit uv area, relative to unit stretch stiffness (> 0, default 1e-3): under
    /// its own weight a piece of height H strains by about density·|g|·H.
    pub density: f64,
    /// Implicit Euler time step h ≥ 0; 0 = quasi-static (default): iterations descend to the
    /// equilibrium. With h > 0 each iteration is one time step.
    pub time_step: f64,
    /// Velocity damping per time step in [0, 1) (default 0).
    pub damping: f64,
    /// Most iterations one [`Deformer::deform`] call runs (default 200, at least 1).
    pub max_iterations: u32,
    /// Stop when no vertex moved more than tolerance × √(uv area) in an iteration
    /// (default 1e-6; 0 disables it).
    pub tolerance: f64,
    /// Distance colliders keep the vertices from their surface (≥ 0, default 0).
    pub collision_margin: f64,
}

impl Default for DeformerOptions {
    fn default() -> Self {
        DeformerOptions {
            shear_weight: 0.0,
            bending_weight: 0.0,
            gravity: [0.0; 3],
            density: 1e-3,
            time_step: 0.0,
            damping: 0.0,
            max_iterations: 200,
            tolerance: 1e-6,
            collision_margin: 0.0,
        }
    }
}

impl DeformerOptions {
    /// Refuses values outside their documented ranges (NaN included).
    pub fn check(&self) -> Result<()> {
        let nonneg = |name: &str, v: f64| {
            if v >= 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(Error::invalid_argument(format!(
                    "{name} must be a finite number >= 0, got {v}"
                )))
            }
        };
        nonneg("shear_weight", self.shear_weight)?;
        nonneg("bending_weight", self.bending_weight)?;
        nonneg("time_step", self.time_step)?;
        nonneg("tolerance", self.tolerance)?;
        nonneg("collision_margin", self.collision_margin)?;
        if !(self.density > 0.0 && self.density.is_finite()) {
            return Err(Error::invalid_argument(format!(
                "density must be a finite number > 0, got {}",
                self.density
            )));
        }
        if !(0.0..1.0).contains(&self.damping) {
            return Err(Error::invalid_argument(format!(
                "damping must be in [0, 1), got {}",
                self.damping
            )));
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::invalid_argument("gravity must be finite"));
        }
        if self.max_iterations == 0 {
            return Err(Error::invalid_argument("max_iterations must be at least 1"));
        }
        Ok(())
    }

    pub(super) fn dynamic(&self) -> bool {
        self.time_step > 0.0
    }

    /// Whether changing from `self` to `other` changes the system matrix.
    pub(super) fn same_matrix(&self, other: &DeformerOptions) -> bool {
        self.shear_weight == other.shear_weight
            && self.bending_weight == other.bending_weight
            && self.time_step == other.time_step
            && self.density == other.density
    }
}

/// What one `step` or `deform` call did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct DeformReport {
    /// Iterations run by this call.
    pub iterations: u32,
    /// Whether the stop rule was met.
    pub converged: bool,
    /// The objective after the last iteration's local step (see the module docs).
    pub objective: f64,
    /// Largest vertex displacement of the last iteration divided by √(uv area).
    pub change: f64,
    /// Vertices the colliders moved in the last iteration.
    pub pushed: u32,
    /// Wall time of the call.
    pub seconds: f64,
}
