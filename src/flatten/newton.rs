//! The Newton phase of the Chebyshev solver: Gauss–Newton steps with Levenberg–Marquardt
//! damping on the objective E(uv) = Σ_t A_t ‖B_t(uv) − P(B_t)‖² + the grain line's
//! penalty (`newton_system` builds and factors the system).
//!
//! Each step solves (H + μ D) d = −∇E, H the Gauss–Newton Hessian (per face 2N_t, N_t the
//! projector onto the Chebyshev set's normal space at P(B_t); exact at zero residual,
//! Nocedal & Wright Sec. 10.3), D the local–global matrix; the solver then cuts the step
//! by the flip-free bound (injective max step, Smith & Schaefer 2015) and accepts it by a
//! backtracking Armijo test on E, E evaluated by a local step at the trial point. μ is
//! adapted the Levenberg–Marquardt way (Levenberg 1944, Marquardt 1963; the update rule
//! of Nielsen 1999 in its simplest form): divided by [`MU_DOWN`] after an accepted step,
//! multiplied by [`MU_UP`] after a rejected one (the iteration then takes the plain
//! local–global step, which never increases E), so E is non-increasing.
//!
//! Where local–global steps creep along the valley of nets (the Gauss–Newton Hessian is
//! zero along the set's tangents, so moving within the nets costs nothing), a Gauss–Newton
//! step travels along it.
//!
//! Constraints: pins and the translation anchor are fixed unknowns, same-u / same-v lines
//! (the grain curve included) share one unknown, both by substitution as in the global
//! step; the grain line's penalty is an exact quadratic term. Not handled: the collapse and
//! outline barrier (its Hessian is not assembled), so barrier runs keep the plain
//! local–global iterations; and the ARAP and LSCM methods.

use super::face_hessian::{distance_hessian, Curvature};
use super::grain_line::GrainLine;
use super::layout::AxisLayout;
use super::local_step::YarnAngle;
use super::newton_system::{unknown_of, NewtonSystem};
use crate::error::Result;
use crate::geometry::FaceGeometry;
use crate::linalg::{Mat2, RefactorError};

/// The damping of the first step, relative to the Gauss–Newton curvature 2 of a face's
/// normal directions: a step halfway between a local–global and a Gauss–Newton step.
pub const MU_START: f64 = 1.0;
/// The damping never goes below this: H alone is only semi-definite (zero along the
/// tangents of the nets), so some μ D keeps the system definite and well conditioned.
pub const MU_MIN: f64 = 1e-6;
/// Above this the step is a local–global step in all but cost: the phase gives up.
pub const MU_MAX: f64 = 1e4;
/// Factor of μ after an accepted step.
pub const MU_DOWN: f64 = 3.0;
/// Factor of μ after a rejected step (or a system that was not positive definite).
pub const MU_UP: f64 = 10.0;

/// The system, the damping and the step's buffers.
pub struct NewtonPhase {
    system: NewtonSystem,
    pub mu: f64,
    /// ∇E on the unknowns.
    pub gradient: Vec<f64>,
    /// The step d on the unknowns.
    pub direction: Vec<f64>,
    /// The grain line's terms as extra entries: per extra entry its (face, i, j) corners.
    extra_source: Vec<(usize, usize, usize)>,
    extra_value: Vec<f64>,
    /// Seconds: assembly, refactorisation, solve.
    pub seconds: [f64; 3],
    /// Steps accepted.
    pub accepted: u32,
}

impl NewtonPhase {
    /// The phase for a piece with these layouts and grain line.
    pub fn new(
        triangles: &[[u32; 3]],
        layouts: [&AxisLayout; 2],
        grain_line: Option<&GrainLine>,
    ) -> Result<NewtonPhase> {
        let (mut extra, mut extra_source) = (Vec::new(), Vec::new());
        for (t, _) in grain_line.into_iter().flat_map(GrainLine::terms) {
            let tri = triangles[t];
            for i in 0..3 {
                for j in 0..3 {
                    let (Some(a), Some(b)) = (
                        unknown_of(layouts, tri[i], 1),
                        unknown_of(layouts, tri[j], 1),
                    ) else {
                        continue;
                    };
                    if a <= b {
                        extra.push((a, b));
                        extra_source.push((t, i, j));
                    }
                }
            }
        }
        let system = NewtonSystem::new(triangles, layouts, &extra)?;
        Ok(NewtonPhase {
            gradient: vec![0.0; system.dim()],
            direction: vec![0.0; system.dim()],
            extra_value: vec![0.0; extra.len()],
            system,
            mu: MU_START,
            extra_source,
            seconds: [0.0; 3],
            accepted: 0,
        })
    }

    /// ∇E at `uv` with its local step's `targets`, the grain line's penalty included.
    pub fn gradient_at(
        &mut self,
        triangles: &[[u32; 3]],
        geometry: &FaceGeometry,
        uv: &[[f64; 2]],
        targets: &[Mat2],
        grain_line: Option<&GrainLine>,
    ) {
        self.system
            .gradient(triangles, geometry, uv, targets, &mut self.gradient);
        // The penalty Σ vᵀ M v has gradient 2 M v on the v of each face's corners.
        for (t, m) in grain_line.into_iter().flat_map(GrainLine::terms) {
            let tri = triangles[t];
            for i in 0..3 {
                if let Some(a) = self.system.unknown(tri[i], 1) {
                    let mv: f64 = (0..3).map(|j| m[i][j] * uv[tri[j] as usize][1]).sum();
                    self.gradient[a as usize] += 2.0 * mv;
                }
            }
        }
    }

    /// Solves (H + μ D) d = −∇E at `uv` (yarn angles `yarn` of its local step, yarn-angle
    /// `range`) into `direction`; returns the slope ∇Eᵀd (negative), or `None` when the
    /// system is not positive definite (μ is raised).
    #[allow(clippy::too_many_arguments)]
    pub fn direction_at(
        &mut self,
        triangles: &[[u32; 3]],
        geometry: &FaceGeometry,
        uv: &[[f64; 2]],
        yarn: &[YarnAngle],
        range: (f64, f64),
        grain_line: Option<&GrainLine>,
    ) -> Result<Option<f64>> {
        let clock = std::time::Instant::now();
        for (value, &(t, i, j)) in self.extra_value.iter_mut().zip(&self.extra_source) {
            *value = 2.0 * grain_line.map_or(0.0, |l| l.entry(t, i, j));
        }
        let hessian = |t: usize| {
            let b = geometry.jacobian(t, &triangles[t], uv);
            let alpha = yarn[t][1].atan2(yarn[t][0]).clamp(range.0, range.1);
            distance_hessian(&b, alpha, range, Curvature::GaussNewton)
        };
        self.system
            .assemble(geometry, hessian, self.mu, &self.extra_value);
        self.seconds[0] += clock.elapsed().as_secs_f64();
        let clock = std::time::Instant::now();
        let factored = self.system.factor();
        self.seconds[1] += clock.elapsed().as_secs_f64();
        match factored {
            Ok(()) => {}
            Err(RefactorError::NotPositiveDefinite { .. }) => {
                self.reject();
                return Ok(None);
            }
            Err(RefactorError::Failed(e)) => return Err(e),
        }
        self.solve_for_direction()
    }

    /// d = −(factored matrix)⁻¹ ∇E; the slope ∇Eᵀd when negative.
    fn solve_for_direction(&mut self) -> Result<Option<f64>> {
        let clock = std::time::Instant::now();
        for (d, g) in self.direction.iter_mut().zip(&self.gradient) {
            *d = -g;
        }
        self.system.solve(&mut self.direction)?;
        self.seconds[2] += clock.elapsed().as_secs_f64();
        let slope = crate::linalg::deterministic_dot(&self.gradient, &self.direction);
        Ok((slope < 0.0).then_some(slope))
    }

    /// `out` = `uv` + `step` d.
    pub fn moved(&self, uv: &[[f64; 2]], step: f64, out: &mut [[f64; 2]]) {
        self.system.moved(uv, &self.direction, step, out);
    }

    /// An accepted step: less damping.
    pub fn accept(&mut self) {
        self.mu = (self.mu / MU_DOWN).max(MU_MIN);
        self.accepted += 1;
    }

    /// A rejected step: more damping.
    pub fn reject(&mut self) {
        self.mu *= MU_UP;
    }

    /// Whether the damping has grown past use.
    pub fn given_up(&self) -> bool {
        self.mu > MU_MAX
    }
}
