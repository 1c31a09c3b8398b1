//! L-BFGS on the local–global objective with the global step's Laplacian as the initial
//! inverse Hessian (Liu et al. 2017, "Quasi-Newton methods for real-time simulation of
//! hyperelastic materials"), behind the solver's energy safeguard.
//!
//! The objective E(x) = min_Y Σ_t A_t ‖B_t(x) − Y_t‖² has the half-gradient
//! g = Σ_t A_t (B_t − Y_t) ∇φ (Y the local step's targets at x), and the plain global step
//! is G(x) = x − L⁻¹ g with L the (constraint-reduced) cotangent Laplacian. So the plain
//! step's residual f = G(x) − x is −H₀ g for H₀ = L⁻¹, and H₀ applied to a gradient
//! difference is minus the residual difference. The two-loop recursion therefore needs
//! no solve of its own: with the pairs s_i = x_{i+1} − x_i, y_i = g_{i+1} − g_i and
//! Δf_i = f_{i+1} − f_i,
//!
//! ```text
//! q = g;  for i newest..oldest: α_i = ρ_i s_iᵀq,  q −= α_i y_i
//! r = H₀q = −f + Σ α_i Δf_i
//! for i oldest..newest: β = ρ_i y_iᵀr,  r += (α_i − β) s_i
//! candidate = x − r
//! ```
//!
//! (ρ_i = 1 / s_iᵀy_i). A pair enters the history only with clear positive curvature
//! (the objective is not convex). All vectors are `#V by 2` flattened; every vector a
//! gradient is paired with respects the constraints (pins do not move, vertices on a yarn
//! line move together), so full-length dot products equal the reduced ones.
//!
//! Nothing is allocated after `new`; everything here runs serially in a fixed order, so the
//! result does not depend on the thread count.

// Serial: a parallel sum's task overhead is larger than the work at the sizes of a piece
// (2 × #V), and a fixed order keeps the result independent of the thread count.
use crate::linalg::serial_dot as dot;

pub struct QuasiNewton {
    m: usize,
    /// Ring buffers of the last m pairs; slots 0..len are valid, `next` is written next.
    s: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    df: Vec<Vec<f64>>,
    rho: Vec<f64>,
    alpha: Vec<f64>,
    /// x, g and f of the previous call.
    x_prev: Vec<f64>,
    g_prev: Vec<f64>,
    f_prev: Vec<f64>,
    q: Vec<f64>,
    len: usize,
    next: usize,
    has_prev: bool,
}

/// s_iᵀy_i must exceed this fraction of ‖s_i‖‖y_i‖ for the pair to be kept.
const CURVATURE: f64 = 1e-8;

impl QuasiNewton {
    /// History of `m` pairs for vectors of length `dim`.
    pub fn new(m: usize, dim: usize) -> QuasiNewton {
        QuasiNewton {
            m,
            s: vec![vec![0.0; dim]; m],
            y: vec![vec![0.0; dim]; m],
            df: vec![vec![0.0; dim]; m],
            rho: vec![0.0; m],
            alpha: vec![0.0; m],
            x_prev: vec![0.0; dim],
            g_prev: vec![0.0; dim],
            f_prev: vec![0.0; dim],
            q: vec![0.0; dim],
            len: 0,
            next: 0,
            has_prev: false,
        }
    }

    /// Forgets the history (on a restart from a new uv).
    pub fn reset(&mut self) {
        self.len = 0;
        self.next = 0;
        self.has_prev = false;
    }

    /// Given the current point `x`, its half-gradient `g` and plain residual `f = G(x) − x`,
    /// records the pair from the previous call and writes the quasi-Newton candidate into
    /// `out`. Returns the directional half-derivative gᵀ(out − x), or None when the history
    /// is empty or the direction does not descend (then `out` is unspecified and the plain
    /// step is the move to make).
    pub fn candidate(&mut self, x: &[f64], g: &[f64], f: &[f64], out: &mut [f64]) -> Option<f64> {
        if self.has_prev {
            self.push_pair(x, g, f);
        }
        self.x_prev.copy_from_slice(x);
        self.g_prev.copy_from_slice(g);
        self.f_prev.copy_from_slice(f);
        self.has_prev = true;
        if self.len == 0 {
            return None;
        }
        let slot = |k: usize| (self.next + self.m - 1 - k) % self.m; // k = 0: newest
        self.q.copy_from_slice(g);
        for k in 0..self.len {
            let i = slot(k);
            let a = self.rho[i] * dot(&self.s[i], &self.q);
            self.alpha[i] = a;
            axpy(-a, &self.y[i], &mut self.q);
        }
        // r = −f + Σ α_i Δf_i, built in `out`.
        out.iter_mut().zip(f).for_each(|(r, f)| *r = -f);
        for k in 0..self.len {
            let i = slot(k);
            axpy(self.alpha[i], &self.df[i], out);
        }
        for k in (0..self.len).rev() {
            let i = slot(k);
            let b = self.rho[i] * dot(&self.y[i], out);
            axpy(self.alpha[i] - b, &self.s[i], out);
        }
        let slope = -dot(g, out);
        out.iter_mut().zip(x).for_each(|(r, x)| *r = x - *r);
        (slope < 0.0 && slope.is_finite()).then_some(slope)
    }

    fn push_pair(&mut self, x: &[f64], g: &[f64], f: &[f64]) {
        let i = self.next;
        for k in 0..x.len() {
            self.s[i][k] = x[k] - self.x_prev[k];
            self.y[i][k] = g[k] - self.g_prev[k];
            self.df[i][k] = f[k] - self.f_prev[k];
        }
        let sy = dot(&self.s[i], &self.y[i]);
        let scale = (dot(&self.s[i], &self.s[i]) * dot(&self.y[i], &self.y[i])).sqrt();
        if !(sy > CURVATURE * scale && sy.is_finite()) {
            // Slot i held the oldest pair when the history was full: it is gone now.
            self.len = self.len.min(self.m - 1);
            return;
        }
        self.rho[i] = 1.0 / sy;
        self.next = (i + 1) % self.m;
        self.len = (self.len + 1).min(self.m);
    }
}

fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(y, x)| *y += a * x);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// E(x) = ½xᵀAx − bᵀx on a path graph Laplacian plus a small shift: condition number
    /// ~4e4, the kind of stiffness the local–global iterations meet along a long piece.
    struct Quadratic {
        dim: usize,
        b: Vec<f64>,
    }

    impl Quadratic {
        fn new(dim: usize) -> Quadratic {
            let b = (0..dim).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
            Quadratic { dim, b }
        }
        fn apply(&self, x: &[f64]) -> Vec<f64> {
            (0..self.dim)
                .map(|i| {
                    let left = if i > 0 { x[i - 1] } else { 0.0 };
                    let right = if i + 1 < self.dim { x[i + 1] } else { 0.0 };
                    2.001 * x[i] - left - right
                })
                .collect()
        }
        fn gradient(&self, x: &[f64]) -> Vec<f64> {
            self.apply(x)
                .iter()
                .zip(&self.b)
                .map(|(a, b)| a - b)
                .collect()
        }
        /// The plain step's residual with H₀ = 1/4 I (4 bounds A's largest eigenvalue, so
        /// x + f is a contraction, as the plain local–global step is).
        fn residual(&self, g: &[f64]) -> Vec<f64> {
            g.iter().map(|g| -0.25 * g).collect()
        }
        fn gradient_norm(&self, x: &[f64]) -> f64 {
            dot(&self.gradient(x), &self.gradient(x)).sqrt()
        }
    }

    /// Iterations until ‖g‖ < 1e-9‖b‖, taking every candidate (or the plain step when
    /// there is none), at most `cap`.
    fn iterations_to_converge(q: &Quadratic, history: usize, cap: usize) -> usize {
        let mut qn = QuasiNewton::new(history.max(1), q.dim);
        let mut x = vec![0.0; q.dim];
        let mut next = vec![0.0; q.dim];
        let target = 1e-9 * dot(&q.b, &q.b).sqrt();
        for k in 0..cap {
            if q.gradient_norm(&x) < target {
                return k;
            }
            let g = q.gradient(&x);
            let f = q.residual(&g);
            let candidate = if history > 0 {
                qn.candidate(&x, &g, &f, &mut next)
            } else {
                None
            };
            if candidate.is_none() {
                next.iter_mut()
                    .zip(x.iter().zip(&f))
                    .for_each(|(n, (x, f))| *n = x + f);
            }
            std::mem::swap(&mut x, &mut next);
        }
        cap
    }

    #[test]
    fn solves_a_stiff_quadratic_far_faster_than_the_plain_steps() {
        let q = Quadratic::new(200);
        let lbfgs = iterations_to_converge(&q, 5, 5000);
        let plain = iterations_to_converge(&q, 0, 200_000);
        println!("L-BFGS(5): {lbfgs} iterations, plain: {plain}");
        // Measured: 1488 against 39768.
        assert!(lbfgs <= 2000, "L-BFGS took {lbfgs} iterations");
        assert!(plain > 20 * lbfgs, "plain {plain} against L-BFGS {lbfgs}");
    }

    /// The textbook two-loop recursion with H₀ applied explicitly (H₀ = I/4), over the
    /// pairs (s_i, y_i) oldest first: the candidate x − H g.
    fn reference_candidate(pairs: &[(Vec<f64>, Vec<f64>)], x: &[f64], g: &[f64]) -> Vec<f64> {
        let mut q = g.to_vec();
        let mut alpha = vec![0.0; pairs.len()];
        for (i, (s, y)) in pairs.iter().enumerate().rev() {
            alpha[i] = dot(s, &q) / dot(s, y);
            axpy(-alpha[i], y, &mut q);
        }
        let mut r: Vec<f64> = q.iter().map(|q| 0.25 * q).collect();
        for (i, (s, y)) in pairs.iter().enumerate() {
            let beta = dot(y, &r) / dot(s, y);
            axpy(alpha[i] - beta, s, &mut r);
        }
        x.iter().zip(&r).map(|(x, r)| x - r).collect()
    }

    #[test]
    fn matches_the_two_loop_recursion_with_the_initial_hessian_applied_explicitly() {
        // Only the plain residuals f = −H₀g are given: H₀ applied to the y_i must come out
        // of their differences exactly.
        let q = Quadratic::new(40);
        let mut qn = QuasiNewton::new(3, q.dim);
        let mut pairs: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        let mut out = vec![0.0; q.dim];
        let mut x = vec![0.0; q.dim];
        let mut previous: Option<(Vec<f64>, Vec<f64>)> = None;
        for k in 0..8 {
            let g = q.gradient(&x);
            if let Some((xp, gp)) = previous.take() {
                let s = x.iter().zip(&xp).map(|(a, b)| a - b).collect();
                let y = g.iter().zip(&gp).map(|(a, b)| a - b).collect();
                pairs.push((s, y));
                if pairs.len() > 3 {
                    pairs.remove(0);
                }
            }
            let slope = qn.candidate(&x, &g, &q.residual(&g), &mut out);
            if k == 0 {
                assert!(slope.is_none(), "no history yet");
                out = x.iter().zip(q.residual(&g)).map(|(x, f)| x + f).collect();
            } else {
                let expected = reference_candidate(&pairs, &x, &g);
                let scale = dot(&expected, &expected).sqrt();
                for (a, b) in out.iter().zip(&expected) {
                    assert!(
                        (a - b).abs() <= 1e-12 * scale,
                        "iteration {k}: {a} against {b}"
                    );
                }
                let d: Vec<f64> = out.iter().zip(&x).map(|(o, x)| o - x).collect();
                let slope = slope.expect("a descent direction on a convex quadratic");
                assert!((slope - dot(&g, &d)).abs() <= 1e-12 * slope.abs() && slope < 0.0);
            }
            previous = Some((x.clone(), g));
            std::mem::swap(&mut x, &mut out);
        }
    }

    #[test]
    fn a_pair_without_positive_curvature_is_not_used() {
        let dim = 4;
        let mut qn = QuasiNewton::new(2, dim);
        let mut out = vec![0.0; dim];
        let (x0, g0) = (vec![0.0; dim], vec![1.0; dim]);
        assert!(qn.candidate(&x0, &g0, &[-1.0; 4], &mut out).is_none());
        // s = (1,1,1,1), y = g1 − g0 = (−1,…): sᵀy < 0, a concave direction.
        let (x1, g1) = (vec![1.0; dim], vec![0.0; dim]);
        assert!(qn.candidate(&x1, &g1, &[0.0; 4], &mut out).is_none());
        assert_eq!(qn.len, 0);
    }

    #[test]
    fn a_full_history_forgets_only_its_oldest_pair_on_a_refusal() {
        let q = Quadratic::new(30);
        let mut qn = QuasiNewton::new(2, q.dim);
        let mut x = vec![0.0; q.dim];
        let mut out = vec![0.0; q.dim];
        for _ in 0..4 {
            let g = q.gradient(&x);
            let f = q.residual(&g);
            if qn.candidate(&x, &g, &f, &mut out).is_none() {
                out = x.iter().zip(&f).map(|(x, f)| x + f).collect();
            }
            std::mem::swap(&mut x, &mut out);
        }
        assert_eq!(qn.len, 2);
        // Revisit the previous point with a gradient that makes sᵀy negative.
        let g = q.gradient(&x);
        let bad: Vec<f64> = qn.g_prev.iter().zip(&g).map(|(p, g)| 2.0 * p - g).collect();
        let f = q.residual(&bad);
        let _ = qn.candidate(&x, &bad, &f, &mut out);
        assert_eq!(qn.len, 1, "the refused pair's slot held the oldest pair");
    }
}
