//! Gravity and implicit dynamics (ARAP-style, paper Sec. 5.3 after Jacobson et al.).
//!
//! Mass: m_i = ρ · (lumped uv area of vertex i), ρ the density (mass per unit uv area,
//! relative to unit stretch stiffness). With time step h > 0, each iteration is one implicit
//! Euler step: predict y = xₙ + h vₙ + h² g, minimise E(x) + (1/h²) Σ m_i ‖x_i − y_i‖² by
//! one local–global iteration (M/h² on Q's diagonal, (M/h²) y on the right-hand side), then
//! vₙ₊₁ = (1 − damping)(xₙ₊₁ − xₙ)/h. With h = 0 (quasi-static) gravity is the potential
//! −2 Σ m_i g·x_i (the same scale as E, whose gradient is 2(Qx − b)), i.e. M g on the
//! right-hand side, and the iterations descend to the static equilibrium.
//!
//! Shapes: all per-vertex arrays are `#V by 3`; `mass` has `#V` entries (0 for unused).

use crate::linalg::CHUNK;
use crate::parallel::prelude::*;

/// The state carried between time steps.
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// vₙ, `#V by 3`.
    pub velocity: Vec<[f64; 3]>,
    /// yₙ of the current step, `#V by 3`.
    pub predicted: Vec<[f64; 3]>,
}

impl Dynamics {
    pub fn new(n: usize) -> Dynamics {
        Dynamics {
            velocity: vec![[0.0; 3]; n],
            predicted: vec![[0.0; 3]; n],
        }
    }

    /// Sets every velocity to zero.
    pub fn stop(&mut self) {
        self.velocity.iter_mut().for_each(|v| *v = [0.0; 3]);
    }

    /// y = x + h v + h² g.
    pub fn predict(&mut self, x: &[[f64; 3]], h: f64, gravity: [f64; 3]) {
        let (v, predicted) = (&self.velocity, &mut self.predicted);
        crate::parallel::install(|| {
            predicted
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, chunk)| {
                    for (k, y) in chunk.iter_mut().enumerate() {
                        let i = c * CHUNK + k;
                        for d in 0..3 {
                            y[d] = x[i][d] + h * v[i][d] + h * h * gravity[d];
                        }
                    }
                })
        });
    }

    /// v = (1 − damping)(x_new − x_old)/h.
    pub fn update_velocity(&mut self, old: &[[f64; 3]], new: &[[f64; 3]], h: f64, damping: f64) {
        let s = (1.0 - damping) / h;
        crate::parallel::install(|| {
            self.velocity
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, chunk)| {
                    for (k, v) in chunk.iter_mut().enumerate() {
                        let i = c * CHUNK + k;
                        for d in 0..3 {
                            v[d] = s * (new[i][d] - old[i][d]);
                        }
                    }
                })
        });
    }
}

/// The forces' term of the right-hand side b_i of one vertex: quasi-static m_i g, dynamic
/// (m_i/h²) y_i (the matching M/h² is on Q's diagonal).
#[inline]
pub fn force_rhs(mass: f64, h: f64, gravity: [f64; 3], predicted: Option<[f64; 3]>) -> [f64; 3] {
    match predicted {
        Some(y) if h > 0.0 => {
            let w = mass / (h * h);
            [w * y[0], w * y[1], w * y[2]]
        }
        _ => [mass * gravity[0], mass * gravity[1], mass * gravity[2]],
    }
}

/// The forces' part of the objective: dynamic (1/h²) Σ m ‖x − y‖², quasi-static
/// −2 Σ m g·x.
pub fn force_energy(
    mass: &[f64],
    x: &[[f64; 3]],
    h: f64,
    gravity: [f64; 3],
    predicted: Option<&[[f64; 3]]>,
) -> f64 {
    crate::linalg::deterministic_sum(mass.len(), |i| {
        let m = mass[i];
        if m == 0.0 {
            return 0.0;
        }
        match predicted {
            Some(y) if h > 0.0 => {
                let d = [x[i][0] - y[i][0], x[i][1] - y[i][1], x[i][2] - y[i][2]];
                m / (h * h) * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
            }
            _ => -2.0 * m * (gravity[0] * x[i][0] + gravity[1] * x[i][1] + gravity[2] * x[i][2]),
        }
    })
}
