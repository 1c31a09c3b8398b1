//! "Fix some unknowns, solve for the rest": the minimiser of a quadratic with some of its
//! unknowns held at given values, prefactored once and solved many times. The model is
//! libigl's `min_quad_with_fixed` (precompute / solve), without its linear equality
//! constraints.
//!
//! Problem: minimise ½ xᵀ Q x − bᵀ x over x (`n` entries, per column of a multi-column
//! right-hand side) subject to x_k = y_k for the fixed k. Every index has a [`Slot`]: a
//! free unknown `Free(i)` (numbered 0..m densely), a fixed value `Fixed(f)` (numbered
//! 0..#fixed densely; y_f is supplied at solve time) or `Unused` (no entry of Q touches it;
//! it takes no part). Partitioning Q by free (F) and fixed (K) indices, the free unknowns
//! solve Q_FF x_F = b_F − Q_FK y_K.
//!
//! - Precompute ([`FixedSolve::new`] from the upper triangle of Q, or
//!   [`FixedSolve::from_reduced`] for callers that assemble Q_FF straight from their
//!   elements): the couplings Q_FK as `(free row, fixed index, entry)` and the Cholesky
//!   factorisation of Q_FF (`m by m`, must be positive definite, see
//!   [`super::SparseCholesky`]).
//! - Solve: [`FixedSolve::apply_fixed`] subtracts Q_FK y_K from a right-hand side holding
//!   b_F (column-major, `m by ncols`), couplings in their stored order, so every entry is
//!   updated by the same operations in the same order for any fixed values;
//!   [`FixedSolve::solve_in_place`] then overwrites it with x_F. Moving the fixed values
//!   never refactors; changing which indices are fixed means a new precompute.
//!
//! Solves allocate nothing. The right-hand side is either in free-slot numbering or, after
//! [`FixedSolve::rows_in_elimination_order`], in the factor's elimination order (a caller
//! that gathers it in that order saves both permutation passes).

use super::cholesky::{SparseCholesky, UpperCsc};
use crate::error::Result;

/// Where one index of a fixed-value problem comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// Free unknown number `i`.
    Free(u32),
    /// Fixed value number `i`.
    Fixed(u32),
    /// Not part of the system.
    Unused,
}

/// `(free row, fixed index, Q entry)`: row `row` of the right-hand side loses `entry`
/// times fixed value `fixed`.
pub type Coupling = (u32, u32, f64);

/// The precomputed partition and factorisation (see the module docs).
pub struct FixedSolve {
    chol: SparseCholesky,
    coupling: Vec<Coupling>,
    /// Right-hand sides (and coupling rows) are in elimination order.
    permuted: bool,
}

impl FixedSolve {
    /// Precomputes from Q's upper triangle: `upper` holds triplets `(i, j, q)` with
    /// `i <= j` over `slots.len()` indices (duplicates are summed, in their order);
    /// `max_rhs` is the most columns a solve will have. Couplings are kept sorted by
    /// (row, fixed index), stably, so the right-hand side is updated in an order that does
    /// not depend on the triplets' order. Fails when Q_FF is not positive definite.
    pub fn new(slots: &[Slot], upper: &[(u32, u32, f64)], max_rhs: usize) -> Result<FixedSolve> {
        let m = slots.iter().filter(|s| matches!(s, Slot::Free(_))).count();
        let mut reduced = Vec::with_capacity(upper.len());
        let mut coupling = Vec::new();
        for &(i, j, w) in upper {
            match (slots[i as usize], slots[j as usize]) {
                (Slot::Free(a), Slot::Free(b)) => reduced.push((a.min(b), a.max(b), w)),
                (Slot::Free(a), Slot::Fixed(f)) | (Slot::Fixed(f), Slot::Free(a)) => {
                    coupling.push((a, f, w))
                }
                _ => {}
            }
        }
        coupling.sort_by_key(|&(r, f, _)| ((r as u64) << 32) | f as u64);
        let chol = SparseCholesky::factor(m, reduced, max_rhs)?;
        Ok(FixedSolve::from_factor(chol, coupling))
    }

    /// Precomputes from Q_FF already assembled (`matrix`, `m by m` upper triangle) and its
    /// couplings, factored in `order` (as [`SparseCholesky::factor_csc`]; `None`: its own
    /// fill-reducing order).
    pub fn from_reduced(
        matrix: &UpperCsc<f64>,
        coupling: Vec<Coupling>,
        order: Option<&[u32]>,
        max_rhs: usize,
    ) -> Result<FixedSolve> {
        let (chol, _) = SparseCholesky::factor_csc(matrix, order, max_rhs)?;
        Ok(FixedSolve::from_factor(chol, coupling))
    }

    /// Wraps a factorisation of Q_FF and its couplings.
    pub fn from_factor(chol: SparseCholesky, coupling: Vec<Coupling>) -> FixedSolve {
        FixedSolve {
            chol,
            coupling,
            permuted: false,
        }
    }

    /// Number of free unknowns m.
    pub fn free_count(&self) -> usize {
        self.chol.dim()
    }

    /// The factorisation of Q_FF (e.g. for a condition estimate).
    pub fn factor_mut(&mut self) -> &mut SparseCholesky {
        &mut self.chol
    }

    /// From now on right-hand sides are given (and solutions returned) in elimination
    /// order: row k holds the free unknown `order[k]`. Returns that order (the identity
    /// when the factorisation kept the numbering).
    pub fn rows_in_elimination_order(&mut self) -> Vec<u32> {
        let order: Vec<u32> = match self.chol.elimination_order() {
            Some(o) => o.to_vec(),
            None => (0..self.free_count() as u32).collect(),
        };
        if !self.permuted {
            let mut inverse = vec![0u32; order.len()];
            for (k, &u) in order.iter().enumerate() {
                inverse[u as usize] = k as u32;
            }
            self.coupling
                .iter_mut()
                .for_each(|c| c.0 = inverse[c.0 as usize]);
            self.permuted = true;
        }
        order
    }

    /// rhs −= Q_FK y_K: `rhs` holds `ncols` column-major columns of m rows, `fixed(f, col)`
    /// is y_f of column `col`. Per column, the couplings in their stored order.
    pub fn apply_fixed(&self, rhs: &mut [f64], ncols: usize, fixed: impl Fn(u32, usize) -> f64) {
        let m = self.free_count();
        debug_assert_eq!(rhs.len(), m * ncols);
        for col in 0..ncols {
            let column = &mut rhs[col * m..(col + 1) * m];
            for &(row, f, w) in &self.coupling {
                column[row as usize] -= w * fixed(f, col);
            }
        }
    }

    /// Overwrites `rhs` (`m by ncols`, column-major, b_F − Q_FK y_K) with x_F.
    pub fn solve_in_place(&mut self, rhs: &mut [f64], ncols: usize) -> Result<()> {
        if self.permuted {
            self.chol.solve_permuted_in_place(rhs, ncols)
        } else {
            self.chol.solve_in_place(rhs, ncols)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path graph's Laplacian plus a small diagonal, on 6 indices with the ends fixed
    /// and one unused: the solution satisfies the full system's free rows to rounding, and
    /// elimination-order right-hand sides give the same bits as slot-ordered ones.
    #[test]
    fn solves_the_free_rows_of_the_full_system() {
        let n = 6usize;
        // Index 5 is unused; 0 and 4 are fixed.
        let slots = [
            Slot::Fixed(0),
            Slot::Free(0),
            Slot::Free(1),
            Slot::Free(2),
            Slot::Fixed(1),
            Slot::Unused,
        ];
        let mut upper = Vec::new();
        for i in 0..4u32 {
            upper.push((i, i, 1.0));
            upper.push((i + 1, i + 1, 1.0));
            upper.push((i, i + 1, -1.0));
        }
        for i in 0..5u32 {
            upper.push((i, i, 0.1));
        }
        let q = |i: usize, j: usize| -> f64 {
            upper
                .iter()
                .filter(|t| (t.0 as usize, t.1 as usize) == (i.min(j), i.max(j)))
                .map(|t| t.2)
                .sum()
        };
        let y = [[2.0, -1.0], [5.0, 3.0]]; // per fixed index, per column
        let b = [
            [0.0; 2],
            [1.0, 0.5],
            [-2.0, 0.25],
            [0.5, 1.0],
            [0.0; 2],
            [0.0; 2],
        ];
        let mut solve = FixedSolve::new(&slots, &upper, 2).unwrap();
        assert_eq!(solve.free_count(), 3);
        let m = 3;
        let free = [1usize, 2, 3];
        let mut rhs = vec![0.0; 2 * m];
        for col in 0..2 {
            for (i, &v) in free.iter().enumerate() {
                rhs[col * m + i] = b[v][col];
            }
        }
        solve.apply_fixed(&mut rhs, 2, |f, col| y[f as usize][col]);
        solve.solve_in_place(&mut rhs, 2).unwrap();
        for col in 0..2 {
            let x = |v: usize| match slots[v] {
                Slot::Free(i) => rhs[col * m + i as usize],
                Slot::Fixed(f) => y[f as usize][col],
                Slot::Unused => 0.0,
            };
            for &v in &free {
                let row: f64 = (0..n - 1).map(|j| q(v, j) * x(j)).sum();
                // Q is well conditioned (diagonal dominance 0.1): rounding level residuals.
                assert!((row - b[v][col]).abs() < 1e-12, "row {v}, column {col}");
            }
        }
        let mut permuted = FixedSolve::new(&slots, &upper, 2).unwrap();
        let order = permuted.rows_in_elimination_order();
        let mut prhs = vec![0.0; 2 * m];
        for col in 0..2 {
            for (k, &u) in order.iter().enumerate() {
                prhs[col * m + k] = b[free[u as usize]][col];
            }
        }
        permuted.apply_fixed(&mut prhs, 2, |f, col| y[f as usize][col]);
        permuted.solve_in_place(&mut prhs, 2).unwrap();
        for col in 0..2 {
            for (k, &u) in order.iter().enumerate() {
                assert_eq!(
                    prhs[col * m + k].to_bits(),
                    rhs[col * m + u as usize].to_bits()
                );
            }
        }
    }

    /// Q_FF singular (a free index coupled to nothing but itself with weight 0 is absent
    /// from the factor's diagonal): refused, not a NaN solution.
    #[test]
    fn refuses_a_singular_free_block() {
        let slots = [Slot::Free(0), Slot::Free(1), Slot::Fixed(0)];
        let upper = [(0, 0, 1.0), (0, 1, 1.0), (1, 1, 1.0), (1, 2, -1.0)];
        assert!(FixedSolve::new(&slots, &upper, 1).is_err());
    }
}
