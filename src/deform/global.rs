//! The global step of the deformation: min over x of xᵀ Q x − 2 bᵀ x per coordinate, with
//! the fixed vertices (handles, translation anchors) eliminated by substitution.
//!
//! Q (`#V by #V`, symmetric, given as upper-triangle triplets over the original vertices) is
//! the same for x, y and z, so one factorisation serves a 3-column solve. Each vertex is
//! [`Slot::Free`] (an unknown), [`Slot::Fixed`] (its position is read from `x` at solve
//! time: handle targets and anchors are written into `x` before the solve) or
//! [`Slot::Unused`] (no face uses it; it never moves). The couplings Q_fh x_h move to the
//! right-hand side at every solve, so moving handle targets never refactors; changing which
//! vertices are fixed means building a new [`GlobalSystem`]. Solves allocate nothing.

use crate::error::Result;
use crate::linalg::{SparseCholesky, CHUNK};
use rayon::prelude::*;

/// Where a vertex's position comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    Free(u32),
    Fixed,
    Unused,
}

/// The factored reduced system.
pub struct GlobalSystem {
    slots: Vec<Slot>,
    free_vertices: Vec<u32>,
    chol: SparseCholesky,
    /// (free row, fixed vertex, Q entry): rhs[row] −= w · x[vertex].
    coupling: Vec<(u32, u32, f64)>,
    /// 3 column-major columns of length `free_vertices.len()`.
    rhs: Vec<f64>,
}

impl GlobalSystem {
    /// Reduces and factors Q (`upper`: triplets with row <= col over `slots.len()` vertices;
    /// duplicates are summed). Fails when the reduced matrix is not positive definite (a
    /// component with nothing fixed and no inertia).
    pub fn new(slots: Vec<Slot>, upper: &[(u32, u32, f64)]) -> Result<GlobalSystem> {
        let free_vertices: Vec<u32> = (0..slots.len() as u32)
            .filter(|&v| matches!(slots[v as usize], Slot::Free(_)))
            .collect();
        let mut reduced = Vec::with_capacity(upper.len());
        let mut coupling = Vec::new();
        for &(i, j, w) in upper {
            match (slots[i as usize], slots[j as usize]) {
                (Slot::Free(a), Slot::Free(b)) => reduced.push((a.min(b), a.max(b), w)),
                (Slot::Free(a), Slot::Fixed) => coupling.push((a, j, w)),
                (Slot::Fixed, Slot::Free(b)) => coupling.push((b, i, w)),
                _ => {}
            }
        }
        // Coupling order does not change the sums' inputs, but sort so the rhs is
        // assembled in a fixed order whatever the triplet order was.
        coupling.sort_by_key(|&(r, v, _)| ((r as u64) << 32) | v as u64);
        let n = free_vertices.len();
        let chol = SparseCholesky::factor(n, reduced, 3)?;
        Ok(GlobalSystem {
            slots,
            free_vertices,
            chol,
            coupling,
            rhs: vec![0.0; 3 * n],
        })
    }

    pub fn slots(&self) -> &[Slot] {
        &self.slots
    }

    /// Solves Q x = b for the free vertices, `vertex_rhs` holding b per vertex (`#V by 3`);
    /// fixed vertices keep (and are read from) their entries of `x`. On failure `x` is
    /// unchanged.
    pub fn solve(&mut self, vertex_rhs: &[[f64; 3]], x: &mut [[f64; 3]]) -> Result<()> {
        let n = self.free_vertices.len();
        for (i, &v) in self.free_vertices.iter().enumerate() {
            for (c, b) in vertex_rhs[v as usize].iter().enumerate() {
                self.rhs[c * n + i] = *b;
            }
        }
        for &(row, v, w) in &self.coupling {
            for (c, p) in x[v as usize].iter().enumerate() {
                self.rhs[c * n + row as usize] -= w * p;
            }
        }
        self.chol.solve_in_place(&mut self.rhs, 3)?;
        let (slots, rhs) = (&self.slots, &self.rhs);
        crate::parallel::install(|| {
            x.par_chunks_mut(CHUNK).enumerate().for_each(|(c, chunk)| {
                for (k, p) in chunk.iter_mut().enumerate() {
                    if let Slot::Free(i) = slots[c * CHUNK + k] {
                        let i = i as usize;
                        *p = [rhs[i], rhs[n + i], rhs[2 * n + i]];
                    }
                }
            })
        });
        Ok(())
    }
}
