//! Anderson acceleration of the local–global fixed point x ↦ G(x) (Peng et al. 2018),
//! with the energy safeguard applied by the solver: an accelerated point is kept only if
//! its local–global objective is lower than the current one, otherwise the plain step
//! G(x) is taken (which never increases it). The monotone guarantee therefore survives
//! acceleration. A rejection keeps the history (its pairs are secants of G at points
//! actually visited); only a restart clears it.
//!
//! With residuals f_k = G(x_k) − x_k and the last m differences ΔF, ΔG (vectors of length
//! `dim`, m ≤ 50), the next point is G(x_k) − ΔG γ where γ minimises ‖f_k − ΔF γ‖: the
//! m×m normal equations ΔFᵀΔF γ = ΔFᵀ f, solved by a Cholesky factorisation with diagonal
//! pivoting that stops at the first pivot below 1e-12 of the largest Gram diagonal, so
//! directions a near-collinear history cannot resolve get γ = 0 instead of blowing up.
//!
//! Nothing is allocated after `new`: the Gram matrix is kept between calls and only the
//! new column's dot products are computed; dot products use fixed-order sums, so the
//! result does not depend on the thread count.

use crate::linalg::deterministic_dot as dot;

pub struct Anderson {
    m: usize,
    /// Ring buffers of the last m ΔF and ΔG columns; slots 0..len are valid.
    df: Vec<Vec<f64>>,
    dg: Vec<Vec<f64>>,
    /// f and g of the previous call.
    f_prev: Vec<f64>,
    g_prev: Vec<f64>,
    f: Vec<f64>,
    /// Gram matrix ΔFᵀΔF by ring slot, m×m row-major.
    gram: Vec<f64>,
    /// The small solve's buffers: ΔFᵀ f, γ, the factor (m×m) and the pivot order.
    small: SmallLeastSquares,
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
            gram: vec![0.0; m * m],
            small: SmallLeastSquares::new(m),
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

    /// Given the current point `x` and its plain image `g = G(x)`, writes the accelerated
    /// point into `out`.
    pub fn extrapolate(&mut self, x: &[f64], g: &[f64], out: &mut [f64]) {
        for i in 0..x.len() {
            self.f[i] = g[i] - x[i];
        }
        if self.has_prev {
            self.push_difference(g);
        }
        self.f_prev.copy_from_slice(&self.f);
        self.g_prev.copy_from_slice(g);
        self.has_prev = true;
        out.copy_from_slice(g);
        if self.len == 0 {
            return;
        }
        let k = self.len;
        for a in 0..k {
            self.small.rhs[a] = dot(&self.df[a], &self.f);
        }
        let gamma = self.small.solve(&self.gram, self.m, k);
        for (j, &c) in gamma.iter().enumerate() {
            if c != 0.0 {
                let col = &self.dg[j];
                for i in 0..out.len() {
                    out[i] -= c * col[i];
                }
            }
        }
    }

    /// Stores ΔF, ΔG of this call in the next ring slot and refreshes that slot's row and
    /// column of the Gram matrix.
    fn push_difference(&mut self, g: &[f64]) {
        let slot = self.next;
        let (df, dg) = (&mut self.df[slot], &mut self.dg[slot]);
        for i in 0..g.len() {
            df[i] = self.f[i] - self.f_prev[i];
            dg[i] = g[i] - self.g_prev[i];
        }
        self.next = (slot + 1) % self.m;
        self.len = (self.len + 1).min(self.m);
        for b in 0..self.len {
            let v = dot(&self.df[slot], &self.df[b]);
            self.gram[slot * self.m + b] = v;
            self.gram[b * self.m + slot] = v;
        }
    }
}

/// min ‖f − ΔF γ‖ from the Gram form, for at most m columns, without allocating.
struct SmallLeastSquares {
    rhs: Vec<f64>,
    gamma: Vec<f64>,
    factor: Vec<f64>,
    order: Vec<usize>,
    y: Vec<f64>,
}

/// Pivots below this fraction of the largest Gram diagonal end the factorisation: the
/// Gram matrix squares ΔF's condition number, so this keeps directions resolved to about
/// 1e-6 of the history's scale.
const RANK_CUTOFF: f64 = 1e-12;

impl SmallLeastSquares {
    fn new(m: usize) -> SmallLeastSquares {
        SmallLeastSquares {
            rhs: vec![0.0; m],
            gamma: vec![0.0; m],
            factor: vec![0.0; m * m],
            order: vec![0; m],
            y: vec![0.0; m],
        }
    }

    /// γ for the leading k×k block of `gram` (row stride `stride`) and `self.rhs[..k]`;
    /// all zeros (the plain step) when anything is non-finite.
    fn solve(&mut self, gram: &[f64], stride: usize, k: usize) -> &[f64] {
        let gamma = &mut self.gamma[..k];
        gamma.iter_mut().for_each(|g| *g = 0.0);
        let finite = (0..k)
            .all(|a| self.rhs[a].is_finite() && (0..k).all(|b| gram[a * stride + b].is_finite()));
        if !finite {
            return &self.gamma[..k];
        }
        let a = &mut self.factor[..k * k];
        for r in 0..k {
            a[r * k..(r + 1) * k].copy_from_slice(&gram[r * stride..r * stride + k]);
        }
        let order = &mut self.order[..k];
        order.iter_mut().enumerate().for_each(|(i, o)| *o = i);
        let rank = pivoted_cholesky(a, k, order);
        // Forward then backward substitution on the first `rank` pivots.
        let y = &mut self.y[..k];
        for i in 0..rank {
            let mut s = self.rhs[order[i]];
            for j in 0..i {
                s -= a[i * k + j] * y[j];
            }
            y[i] = s / a[i * k + i];
        }
        for i in (0..rank).rev() {
            let mut s = y[i];
            for j in i + 1..rank {
                s -= a[j * k + i] * y[j];
            }
            y[i] = s / a[i * k + i];
        }
        if y[..rank].iter().all(|v| v.is_finite()) {
            for i in 0..rank {
                gamma[order[i]] = y[i];
            }
        }
        &self.gamma[..k]
    }
}

/// In-place Cholesky A = P L Lᵀ Pᵀ of a symmetric positive semi-definite k×k matrix
/// (row-major, full storage) with the largest remaining diagonal as pivot; L ends in the
/// lower triangle, `order[i]` is the original index of pivot i. Returns the rank: the
/// number of pivots above `RANK_CUTOFF` times the largest diagonal.
fn pivoted_cholesky(a: &mut [f64], k: usize, order: &mut [usize]) -> usize {
    let largest = (0..k).map(|i| a[i * k + i]).fold(0.0, f64::max);
    let cutoff = RANK_CUTOFF * largest;
    for j in 0..k {
        let q = (j..k)
            .max_by(|&x, &y| a[x * k + x].total_cmp(&a[y * k + y]))
            .expect("j < k");
        // NaN pivots end the factorisation too.
        if a[q * k + q].partial_cmp(&cutoff) != Some(std::cmp::Ordering::Greater) {
            return j;
        }
        if q != j {
            for c in 0..k {
                a.swap(j * k + c, q * k + c);
            }
            for r in 0..k {
                a.swap(r * k + j, r * k + q);
            }
            order.swap(j, q);
        }
        let d = a[j * k + j].sqrt();
        a[j * k + j] = d;
        for i in j + 1..k {
            a[i * k + j] /= d;
        }
        for i in j + 1..k {
            for c in j + 1..=i {
                let v = a[i * k + c] - a[i * k + j] * a[c * k + j];
                a[i * k + c] = v;
                a[c * k + i] = v;
            }
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Residual ‖f − ΔF γ‖² of the small problem for explicit columns.
    fn residual(cols: &[Vec<f64>], f: &[f64], gamma: &[f64]) -> f64 {
        (0..f.len())
            .map(|i| {
                let fit: f64 = cols.iter().zip(gamma).map(|(c, g)| c[i] * g).sum();
                (f[i] - fit).powi(2)
            })
            .sum()
    }

    fn gram_of(cols: &[Vec<f64>]) -> Vec<f64> {
        let k = cols.len();
        let mut g = vec![0.0; k * k];
        for a in 0..k {
            for b in 0..k {
                g[a * k + b] = dot(&cols[a], &cols[b]);
            }
        }
        g
    }

    fn solve(cols: &[Vec<f64>], f: &[f64]) -> Vec<f64> {
        let k = cols.len();
        let mut s = SmallLeastSquares::new(k);
        for (r, c) in s.rhs.iter_mut().zip(cols) {
            *r = dot(c, f);
        }
        s.solve(&gram_of(cols), k, k).to_vec()
    }

    #[test]
    fn full_rank_history_gives_the_least_squares_coefficients() {
        // f = 2 c0 − 3 c1 + 0.5 c2 exactly: γ must be (2, −3, 0.5) to rounding.
        let cols = vec![
            vec![1.0, 0.0, 2.0, 1.0, -1.0],
            vec![0.5, 1.0, 0.0, 3.0, 2.0],
            vec![-2.0, 1.0, 1.0, 0.0, 4.0],
        ];
        let f: Vec<f64> = (0..5)
            .map(|i| 2.0 * cols[0][i] - 3.0 * cols[1][i] + 0.5 * cols[2][i])
            .collect();
        let g = solve(&cols, &f);
        for (got, want) in g.iter().zip([2.0, -3.0, 0.5]) {
            assert!((got - want).abs() < 1e-12, "{g:?}");
        }
    }

    #[test]
    fn collinear_history_drops_the_dependent_direction_and_still_fits() {
        // c1 = 2 c0: any γ0 + 2 γ1 = 1 fits f = c0; the pivoted factor keeps one column.
        let c0 = vec![1.0, 2.0, -1.0, 0.5];
        let c1: Vec<f64> = c0.iter().map(|v| 2.0 * v).collect();
        let c2 = vec![0.0, 1.0, 1.0, 1.0];
        let f: Vec<f64> = c0.iter().zip(&c2).map(|(a, b)| a + 0.25 * b).collect();
        let cols = vec![c0, c1, c2];
        let g = solve(&cols, &f);
        assert!(g.iter().all(|v| v.is_finite()));
        assert_eq!(g.iter().filter(|v| **v == 0.0).count(), 1, "{g:?}");
        assert!(residual(&cols, &f, &g) < 1e-24, "{g:?}");
    }

    #[test]
    fn non_finite_history_falls_back_to_the_plain_step() {
        let cols = vec![vec![1.0, f64::INFINITY], vec![0.0, 1.0]];
        assert_eq!(solve(&cols, &[1.0, 1.0]), vec![0.0, 0.0]);
    }

    #[test]
    fn accelerates_a_linear_contraction_to_its_fixed_point() {
        // G(x) = M x + b with spectral radius 0.99: 400 plain steps leave ~2% of the
        // error, while Anderson(m ≥ dim) is GMRES-like and solves it in dim + 1 steps.
        let dim = 4;
        let m = [
            [0.99, 0.0, 0.0, 0.0],
            [0.1, 0.95, 0.0, 0.0],
            [0.0, 0.2, 0.9, 0.05],
            [0.0, 0.0, -0.1, 0.5],
        ];
        let b = [1.0, -2.0, 0.5, 3.0];
        let g_of = |x: &[f64]| -> Vec<f64> {
            (0..dim)
                .map(|i| b[i] + (0..dim).map(|j| m[i][j] * x[j]).sum::<f64>())
                .collect()
        };
        let mut aa = Anderson::new(dim, dim);
        let mut x = vec![0.0; dim];
        for _ in 0..dim + 2 {
            let g = g_of(&x);
            let mut out = vec![0.0; dim];
            aa.extrapolate(&x, &g, &mut out);
            x = out;
        }
        let gx = g_of(&x);
        let r: f64 = x.iter().zip(&gx).map(|(a, b)| (a - b).powi(2)).sum();
        assert!(r.sqrt() < 1e-8, "residual {}", r.sqrt());
    }
}
