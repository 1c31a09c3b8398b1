//! Sparse symmetric (or Hermitian) positive-definite factorisation: the one place faer is
//! called. Real for the global step; complex Hermitian for LSCM, whose 2n real unknowns
//! (u, v) are n complex ones u + iv.
//!
//! Input: an `n by n` SPD matrix given as triplets of its upper triangle (duplicates are
//! summed, in a fixed order so the values are bit-identical for any thread count).
//! Factor once with an AMD fill-reducing ordering; every later solve is two triangular
//! solves on a preallocated workspace (no allocation per iteration). Solves run with
//! `Par::Seq`: parallel triangular solves were measured 3.4x slower on 2 cores
//! (DESIGN.md §4); the per-face work is where threads pay.

use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::traits::ComplexField;
use faer::{c64, Conj, MatMut, Par, Side};
use rayon::prelude::*;
use std::ops::AddAssign;

/// The scalar types we factor: f64 and c64.
pub trait Scalar: ComplexField + Copy + Send + Sync + AddAssign + 'static {
    fn is_finite_value(&self) -> bool;
    fn zero_value() -> Self;
}

impl Scalar for f64 {
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
    fn zero_value() -> Self {
        0.0
    }
}

impl Scalar for c64 {
    fn is_finite_value(&self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn zero_value() -> Self {
        c64::new(0.0, 0.0)
    }
}

/// A factored SPD (Hermitian PD) matrix with a workspace sized for solves with up to
/// `max_rhs` columns.
pub struct SparseCholesky<T: Scalar = f64> {
    symbolic: SymbolicCholesky<u32>,
    values: Vec<T>,
    workspace: MemBuffer,
    max_rhs: usize,
}

impl<T: Scalar> SparseCholesky<T> {
    /// Factors the matrix whose upper-triangle entries are `(row, col, value)` with
    /// `row <= col` (for a Hermitian matrix, the entry of row `row`, column `col`).
    pub fn factor(n: usize, upper: Vec<(u32, u32, T)>, max_rhs: usize) -> Result<Self> {
        if n == 0 {
            return Err(Error::solve_failed("the linear system has no unknowns"));
        }
        let (col_ptr, row_idx, vals) = compress_upper(n, upper);
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Upper,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| Error::solve_failed(format!("symbolic factorisation failed: {e:?}")))?;
        let mut values = vec![T::zero_value(); symbolic.len_val()];
        let matrix = SparseColMatRef::new(pattern, &vals);
        let factor_req = symbolic.factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default());
        let mut factor_mem = MemBuffer::try_new(factor_req)
            .map_err(|_| Error::solve_failed("out of memory for the factorisation workspace"))?;
        symbolic
            .factorize_numeric_llt::<T>(
                &mut values,
                matrix,
                Side::Upper,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut factor_mem),
                Default::default(),
            )
            .map_err(|e| {
                Error::solve_failed(format!(
                    "the system matrix is not positive definite ({e:?}): a vertex is not \
                     connected to any pinned vertex"
                ))
            })?;
        let solve_req = symbolic.solve_in_place_scratch::<T>(max_rhs, Par::Seq);
        let workspace = MemBuffer::try_new(solve_req)
            .map_err(|_| Error::solve_failed("out of memory for the solve workspace"))?;
        Ok(SparseCholesky {
            symbolic,
            values,
            workspace,
            max_rhs,
        })
    }

    /// Number of unknowns.
    pub fn dim(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Solves `A X = B` in place; `rhs` holds `ncols` column-major columns of length `dim()`.
    /// Fails (leaving garbage in `rhs`) when the result is not finite.
    pub fn solve_in_place(&mut self, rhs: &mut [T], ncols: usize) -> Result<()> {
        let n = self.dim();
        assert!(ncols <= self.max_rhs && rhs.len() == n * ncols);
        let x = MatMut::from_column_major_slice_mut(rhs, n, ncols);
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            x,
            Par::Seq,
            MemStack::new(&mut self.workspace),
        );
        if rhs.iter().all(|v| v.is_finite_value()) {
            Ok(())
        } else {
            Err(Error::solve_failed(
                "the linear solve produced non-finite values",
            ))
        }
    }
}

/// Sums duplicate triplets and builds CSC arrays of the upper triangle. The stable sort
/// keeps duplicates in input order, so the sums do not depend on the thread count.
fn compress_upper<T: Scalar>(
    n: usize,
    mut upper: Vec<(u32, u32, T)>,
) -> (Vec<u32>, Vec<u32>, Vec<T>) {
    upper.par_sort_by_key(|&(r, c, _)| ((c as u64) << 32) | r as u64);
    let mut col_ptr = vec![0u32; n + 1];
    let mut row_idx = Vec::with_capacity(upper.len() / 2);
    let mut vals: Vec<T> = Vec::with_capacity(upper.len() / 2);
    let mut last: Option<(u32, u32)> = None;
    for (r, c, v) in upper {
        debug_assert!(r <= c);
        if last == Some((r, c)) {
            *vals.last_mut().unwrap() += v;
        } else {
            row_idx.push(r);
            vals.push(v);
            col_ptr[c as usize + 1] += 1;
            last = Some((r, c));
        }
    }
    for j in 0..n {
        col_ptr[j + 1] += col_ptr[j];
    }
    (col_ptr, row_idx, vals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_tridiagonal_system() {
        // 1-D Laplacian + identity: [3 -1; -1 3 -1; ...]
        let n = 50;
        let mut t = Vec::new();
        for i in 0..n as u32 {
            t.push((i, i, 3.0));
            if i + 1 < n as u32 {
                t.push((i, i + 1, -1.0));
            }
        }
        let mut chol = SparseCholesky::<f64>::factor(n, t, 2).unwrap();
        let x: Vec<f64> = (0..2 * n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; 2 * n];
        for c in 0..2 {
            for i in 0..n {
                let xi = |k: usize| x[c * n + k];
                let mut s = 3.0 * xi(i);
                if i > 0 {
                    s -= xi(i - 1);
                }
                if i + 1 < n {
                    s -= xi(i + 1);
                }
                b[c * n + i] = s;
            }
        }
        chol.solve_in_place(&mut b, 2).unwrap();
        for (a, e) in b.iter().zip(&x) {
            assert!((a - e).abs() < 1e-13);
        }
    }

    #[test]
    fn solves_a_hermitian_system() {
        // H = [[2, i], [-i, 2]] (upper entry (0,1) = i), x = (1 + 2i, -1), b = H x.
        let i = c64::new(0.0, 1.0);
        let t = vec![
            (0, 0, c64::new(2.0, 0.0)),
            (0, 1, i),
            (1, 1, c64::new(2.0, 0.0)),
        ];
        let mut chol = SparseCholesky::<c64>::factor(2, t, 1).unwrap();
        let x = [c64::new(1.0, 2.0), c64::new(-1.0, 0.0)];
        let mut b = [x[0] * 2.0 + i * x[1], -i * x[0] + x[1] * 2.0];
        chol.solve_in_place(&mut b, 1).unwrap();
        for k in 0..2 {
            assert!((b[k] - x[k]).norm() < 1e-14, "{:?}", b);
        }
    }

    #[test]
    fn refuses_an_indefinite_matrix() {
        let t = vec![(0, 0, 1.0), (0, 1, 2.0), (1, 1, 1.0)];
        let e = SparseCholesky::<f64>::factor(2, t, 1).err().unwrap();
        assert_eq!(e.kind, crate::ErrorKind::SolveFailed);
    }
}
