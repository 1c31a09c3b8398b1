//! Anderson acceleration of the local–global fixed point x ↦ G(x) (Peng et al. 2018),
//! with the energy safeguard applied by the solver: an accelerated point is kept only if
//! its local–global objective is lower than the current one, otherwise the plain step
//! G(x) is taken (which never increases it) and the history is cleared. The monotone
//! guarantee therefore survives acceleration.
//!
//! With residuals f_k = G(x_k) − x_k and the last m differences ΔF, ΔG, the next point is
//! G(x_k) − ΔG γ where γ minimises ‖f_k − ΔF γ‖ (a small m×m least-squares problem,
//! solved with a column-pivoted QR of ΔF so a near-collinear history cannot blow up).
//! All buffers are allocated once; dot products use fixed-order sums.

use crate::linalg::deterministic_sum;
use nalgebra::{DMatrix, DVector};

pub struct Anderson {
    m: usize,
    /// Ring buffers of the last m ΔF and ΔG columns.
    df: Vec<Vec<f64>>,
    dg: Vec<Vec<f64>>,
    /// f and g of the previous call.
    f_prev: Vec<f64>,
    g_prev: Vec<f64>,
    f: Vec<f64>,
    /// Valid columns in the ring and the next slot to overwrite.
    len: usize,
    next: usize,
    has_prev: bool,
}

impl Anderson {
    /// History of `m` steps for vectors of length `dim`.
    pub fn new(m: usize, dim: usize) -> Anderson {
        Anderson {
            m,
            df: vec![vec![0.0; dim]; m],
            dg: vec![vec![0.0; dim]; m],
            f_prev: vec![0.0; dim],
            g_prev: vec![0.0; dim],
            f: vec![0.0; dim],
            len: 0,
            next: 0,
            has_prev: false,
        }
    }

    /// Forgets the history (after a rejected step or a restart).
    pub fn reset(&mut self) {
        self.len = 0;
        self.next = 0;
        self.has_prev = false;
    }

    /// Given the current point `x` and its plain image `g = G(x)`, writes the accelerated
    /// point into `out`.
    pub fn extrapolate(&mut self, x: &[f64], g: &[f64], out: &mut [f64]) {
        for i in 0..x.len() {
            self.f[i] = g[i] - x[i];
        }
        if self.has_prev {
            let slot = self.next;
            let (df, dg) = (&mut self.df[slot], &mut self.dg[slot]);
            for i in 0..x.len() {
                df[i] = self.f[i] - self.f_prev[i];
                dg[i] = g[i] - self.g_prev[i];
            }
            self.next = (slot + 1) % self.m;
            self.len = (self.len + 1).min(self.m);
        }
        self.f_prev.copy_from_slice(&self.f);
        self.g_prev.copy_from_slice(g);
        self.has_prev = true;
        out.copy_from_slice(g);
        if self.len == 0 {
            return;
        }
        let gamma = self.coefficients();
        for (j, &c) in gamma.iter().enumerate() {
            let col = &self.dg[j];
            for i in 0..out.len() {
                out[i] -= c * col[i];
            }
        }
    }

    /// γ = argmin ‖f − ΔF γ‖ from the normal equations in Gram form, solved by a
    /// pseudo-inverse with a relative cut-off (drops directions the history cannot resolve).
    fn coefficients(&self) -> Vec<f64> {
        let k = self.len;
        let dot = |a: &[f64], b: &[f64]| deterministic_sum(a.len(), |i| a[i] * b[i]);
        let mut gram = DMatrix::<f64>::zeros(k, k);
        let mut rhs = DVector::<f64>::zeros(k);
        for a in 0..k {
            rhs[a] = dot(&self.df[a], &self.f);
            for b in a..k {
                let v = dot(&self.df[a], &self.df[b]);
                gram[(a, b)] = v;
                gram[(b, a)] = v;
            }
        }
        // A history that overflowed (huge warm starts or pins) has no usable direction:
        // take the plain step rather than let the SVD see NaN.
        if !(gram.iter().all(|v| v.is_finite()) && rhs.iter().all(|v| v.is_finite())) {
            return vec![0.0; k];
        }
        let svd = gram.svd(true, true);
        let cutoff = 1e-12 * svd.singular_values.max();
        match svd.solve(&rhs, cutoff) {
            Ok(g) if g.iter().all(|v| v.is_finite()) => g.iter().copied().collect(),
            _ => vec![0.0; k],
        }
    }
}
