//! A symmetric positive semidefinite low-rank update of a prefactored system, solved by
//! the Sherman–Morrison–Woodbury identity (Woodbury 1950; Hager, "Updating the inverse of
//! a matrix", SIAM Review 31, 1989; Golub & Van Loan, "Matrix Computations", §2.1.4).
//!
//! The system is (A + E C Eᵀ) x = r: A (`m by m`) has a factorisation the caller solves
//! with, E selects the `k` rows the update touches and C (`k by k`) is symmetric positive
//! semidefinite. With the eigendecomposition C = Q Λ Qᵀ cut to its `rank` positive
//! eigenvalues, U = E Q Λ^½ (`m by rank`) and E C Eᵀ = U Uᵀ, so
//!
//! (A + U Uᵀ)⁻¹ r = x − Z S⁻¹ Uᵀ x,   x = A⁻¹ r,   Z = A⁻¹ U,   S = I + Uᵀ Z.
//!
//! Precompute: `rank` solves with A's factor (the columns of Z) and the Cholesky
//! factorisation of the capacitance matrix S (`rank by rank`, symmetric positive definite
//! with eigenvalues ≥ 1, so it never fails). Per solve, after the caller's solve with A:
//! `rank` dot products of length `k` (Uᵀ x), one small triangular solve pair, and
//! x −= Z t (`m · rank` multiply-adds). All of it runs on the calling thread in a fixed
//! order, so the result does not depend on the thread count, and allocates nothing.
//!
//! Accuracy: besides the error of the solves with A, the small solve adds a relative error
//! of about ε κ(S) to t (ε the unit roundoff), which reaches x through Z t. S has its
//! eigenvalues in [1, 1 + λ_max(Uᵀ A⁻¹ U)], so κ(S) ≤ 1 + ‖C‖ ‖A⁻¹‖: it grows with the
//! update's stiffness against A's softest mode.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// The precomputed update (see the module docs).
#[derive(Debug, Clone)]
pub struct LowRankUpdate {
    /// The rows of the system E selects, `k` of them.
    rows: Vec<u32>,
    /// Q Λ^½: `k by rank`, row-major (row i belongs to `rows[i]`).
    basis: Vec<f64>,
    rank: usize,
    /// Z = A⁻¹ U, `m by rank`, row-major (the per-solve update reads one row at a time).
    z: Vec<f64>,
    /// The Cholesky factor of S.
    capacitance: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    /// Uᵀ x, then S⁻¹ Uᵀ x.
    work: DVector<f64>,
}

impl LowRankUpdate {
    /// Precomputes the update `rows`, `c` (`k by k`, row-major, symmetric positive
    /// semidefinite: its eigenvalues below `k ε` times the largest are taken as the zeros
    /// of rounding) of a system with `m` unknowns; `solve(column)` overwrites a right-hand
    /// side of length `m` with A⁻¹ times it. Fails when a row is out of range, `c` is not
    /// finite, or a solve fails.
    pub fn new(
        m: usize,
        rows: Vec<u32>,
        c: &[f64],
        mut solve: impl FnMut(&mut [f64]) -> Result<()>,
    ) -> Result<LowRankUpdate> {
        let k = rows.len();
        assert_eq!(c.len(), k * k, "the update is k by k");
        if let Some(r) = rows.iter().find(|&&r| r as usize >= m) {
            return Err(Error::invalid_argument(format!(
                "low-rank update row {r} out of range ({m} unknowns)"
            )));
        }
        if !c.iter().all(|x| x.is_finite()) {
            return Err(Error::invalid_argument(
                "low-rank update with a non-finite entry",
            ));
        }
        let eigen = SymmetricEigen::new(DMatrix::from_row_slice(k, k, c));
        let largest = eigen.eigenvalues.iter().fold(0.0f64, |a, &l| a.max(l));
        let floor = k as f64 * f64::EPSILON * largest;
        let kept: Vec<usize> = (0..k).filter(|&j| eigen.eigenvalues[j] > floor).collect();
        let rank = kept.len();
        let mut basis = vec![0.0; k * rank];
        for (col, &j) in kept.iter().enumerate() {
            let s = eigen.eigenvalues[j].sqrt();
            for i in 0..k {
                basis[i * rank + col] = eigen.eigenvectors[(i, j)] * s;
            }
        }
        let mut z = vec![0.0; m * rank];
        let mut column = vec![0.0; m];
        for col in 0..rank {
            column.iter_mut().for_each(|x| *x = 0.0);
            for (i, &r) in rows.iter().enumerate() {
                column[r as usize] = basis[i * rank + col];
            }
            solve(&mut column)?;
            for (row, &x) in column.iter().enumerate() {
                z[row * rank + col] = x;
            }
        }
        // S = I + Uᵀ Z = I + (Q Λ^½)ᵀ (rows of Z that E selects), symmetrised.
        let mut s = DMatrix::<f64>::identity(rank, rank);
        for a in 0..rank {
            for b in 0..rank {
                let mut sum = 0.0;
                for (i, &r) in rows.iter().enumerate() {
                    sum += basis[i * rank + a] * z[r as usize * rank + b];
                }
                s[(a, b)] += sum;
            }
        }
        let s = (&s + s.transpose()) * 0.5;
        let capacitance = nalgebra::Cholesky::new(s).ok_or_else(|| {
            Error::solve_failed("the low-rank update's capacitance matrix is not positive definite")
        })?;
        Ok(LowRankUpdate {
            rows,
            basis,
            rank,
            z,
            capacitance,
            work: DVector::zeros(rank),
        })
    }

    /// The rank of the update (the solves with A made at precompute time).
    #[cfg(test)]
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// κ₂(S), the capacitance matrix's condition number (from S = L Lᵀ rebuilt).
    #[cfg(test)]
    pub fn capacitance_condition(&self) -> f64 {
        if self.rank == 0 {
            return 1.0;
        }
        let l = self.capacitance.l();
        let e = SymmetricEigen::new(&l * l.transpose()).eigenvalues;
        let (low, high) = e
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        high / low
    }

    /// Turns `x` = A⁻¹ r into (A + E C Eᵀ)⁻¹ r.
    pub fn correct(&mut self, x: &mut [f64]) {
        let rank = self.rank;
        if rank == 0 {
            return;
        }
        debug_assert_eq!(x.len() * rank, self.z.len());
        for col in 0..rank {
            let mut sum = 0.0;
            for (i, &r) in self.rows.iter().enumerate() {
                sum += self.basis[i * rank + col] * x[r as usize];
            }
            self.work[col] = sum;
        }
        self.capacitance.solve_mut(&mut self.work);
        let t = self.work.as_slice();
        for (x, z) in x.iter_mut().zip(self.z.chunks_exact(rank)) {
            let mut sum = 0.0;
            for (z, t) in z.iter().zip(t) {
                sum += z * t;
            }
            *x -= sum;
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::linalg::SparseCholesky;

    /// A grid Laplacian plus a small diagonal (so it is positive definite), `side²`
    /// unknowns, as upper-triangle triplets.
    fn grid(side: u32) -> Vec<(u32, u32, f64)> {
        let id = |i: u32, j: u32| i * side + j;
        let mut upper = Vec::new();
        for i in 0..side {
            for j in 0..side {
                upper.push((id(i, j), id(i, j), 1e-3));
                let mut edge = |a: u32, b: u32| {
                    upper.push((a, a, 1.0));
                    upper.push((b, b, 1.0));
                    upper.push((a.min(b), a.max(b), -1.0));
                };
                if i + 1 < side {
                    edge(id(i, j), id(i + 1, j));
                }
                if j + 1 < side {
                    edge(id(i, j), id(i, j + 1));
                }
            }
        }
        upper
    }

    fn dense(n: usize, upper: &[(u32, u32, f64)]) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(n, n);
        for &(i, j, w) in upper {
            a[(i as usize, j as usize)] += w;
            if i != j {
                a[(j as usize, i as usize)] += w;
            }
        }
        a
    }

    /// The 2-norm condition number of a symmetric positive definite matrix.
    pub(crate) fn condition(a: &DMatrix<f64>) -> f64 {
        let e = SymmetricEigen::new(a.clone()).eigenvalues;
        let (l, h) = e
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
        h / l
    }

    /// The grain line's kind of update: a sum of stiff rank-one terms w c cᵀ on the three
    /// corners of a few faces (here four terms on six rows, rank 4, w = 1e4 times the
    /// Laplacian's scale). The Woodbury solution against a factorisation of A + E C Eᵀ
    /// itself: both are backward stable, so each is within c ε κ of the exact solution,
    /// the Woodbury one with κ(A) from x and Z and κ(S) from the small solve (amplified by
    /// ‖Z t‖ / ‖x_v‖), the direct one with κ(A + E C Eᵀ). The tolerance is that sum with
    /// c = 8 (faer's and nalgebra's backward errors are a small multiple of ε for these
    /// sizes); the measured difference is far below it.
    #[test]
    fn matches_the_factor_of_the_updated_matrix() {
        let side = 12u32;
        let n = (side * side) as usize;
        let upper = grid(side);
        let rows: Vec<u32> = vec![13, 14, 26, 27, 40, 41];
        let terms: [([usize; 3], [f64; 3]); 4] = [
            ([0, 1, 2], [-1.0, 0.7, 0.3]),
            ([1, 2, 3], [0.2, -0.9, 0.7]),
            ([2, 3, 4], [-0.4, -0.6, 1.0]),
            ([3, 4, 5], [0.5, 0.5, -1.0]),
        ];
        let k = rows.len();
        let mut c = vec![0.0; k * k];
        for (idx, g) in &terms {
            for a in 0..3 {
                for b in 0..3 {
                    c[idx[a] * k + idx[b]] += 1e4 * g[a] * g[b];
                }
            }
        }
        let mut factor = SparseCholesky::factor(n, upper.clone(), 1).unwrap();
        let mut update =
            LowRankUpdate::new(n, rows.clone(), &c, |x| factor.solve_in_place(x, 1)).unwrap();
        assert_eq!(update.rank(), 4);
        let mut updated = upper.clone();
        for a in 0..k {
            for b in a..k {
                let (ra, rb) = (rows[a], rows[b]);
                updated.push((ra.min(rb), ra.max(rb), c[a * k + b]));
            }
        }
        let mut direct = SparseCholesky::factor(n, updated.clone(), 1).unwrap();
        let r: Vec<f64> = (0..n).map(|i| ((i * 37 % 11) as f64 - 5.0) / 3.0).collect();
        let mut x = r.clone();
        factor.solve_in_place(&mut x, 1).unwrap();
        let x_norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut woodbury = x.clone();
        update.correct(&mut woodbury);
        let mut reference = r.clone();
        direct.solve_in_place(&mut reference, 1).unwrap();

        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let x_v = norm(&reference);
        let zt: Vec<f64> = x.iter().zip(&woodbury).map(|(a, b)| a - b).collect();
        let (kappa_a, kappa_v) = (condition(&dense(n, &upper)), condition(&dense(n, &updated)));
        let kappa_s = update.capacitance_condition();
        let eps = f64::EPSILON;
        let tolerance =
            8.0 * eps * (kappa_v + (kappa_a * (x_norm + norm(&zt)) + kappa_s * norm(&zt)) / x_v);
        let difference: Vec<f64> = woodbury
            .iter()
            .zip(&reference)
            .map(|(a, b)| a - b)
            .collect();
        let relative = norm(&difference) / x_v;
        println!(
            "relative difference {relative:e}, tolerance {tolerance:e} (κ(A) {kappa_a:e}, \
             κ(A+UUᵀ) {kappa_v:e}, κ(S) {kappa_s:e}, ‖Zt‖/‖x_v‖ {:e})",
            norm(&zt) / x_v
        );
        assert!(
            relative <= tolerance,
            "relative difference {relative:e} above {tolerance:e} \
             (κ(A) {kappa_a:e}, κ(A+UUᵀ) {kappa_v:e}, κ(S) {kappa_s:e})"
        );
        // The update is far from negligible: the corrected solution moved.
        assert!(norm(&zt) > 1e-3 * x_v);
        // And the Woodbury solution satisfies the updated system to the same order.
        let a_v = dense(n, &updated);
        let residual =
            &a_v * DVector::from_column_slice(&woodbury) - DVector::from_column_slice(&r);
        assert!(
            residual.norm() <= tolerance * a_v.norm() * x_v,
            "{}",
            residual.norm()
        );
    }

    /// A zero update has rank 0 and changes nothing; a singular one (two equal rank-one
    /// terms on the same rows) keeps only its positive eigenvalue.
    #[test]
    fn drops_the_null_space_of_the_update() {
        let n = 16usize;
        let upper = grid(4);
        let mut factor = SparseCholesky::factor(n, upper, 1).unwrap();
        let mut zero =
            LowRankUpdate::new(n, vec![1, 2], &[0.0; 4], |x| factor.solve_in_place(x, 1)).unwrap();
        assert_eq!(zero.rank(), 0);
        let mut x = vec![1.5; n];
        zero.correct(&mut x);
        assert_eq!(x, vec![1.5; n]);
        let c = [1.0, -1.0, -1.0, 1.0];
        let one = LowRankUpdate::new(n, vec![1, 2], &c, |x| factor.solve_in_place(x, 1)).unwrap();
        assert_eq!(one.rank(), 1);
        assert!(LowRankUpdate::new(n, vec![16], &[1.0], |x| factor.solve_in_place(x, 1)).is_err());
    }
}
