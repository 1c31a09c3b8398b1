//! The global step of the deformation: min over x of xᵀ Q x − 2 bᵀ x per coordinate, with
//! the fixed vertices (handles, translation anchors) eliminated by substitution
//! ([`FixedSolve`]); Q is assembled by [`system_matrix`], b by [`gather_rhs`].
//!
//! Q (`#V by #V`, symmetric, given as upper-triangle triplets over the original vertices) is
//! the same for x, y and z, so one factorisation serves a 3-column solve. Each vertex is
//! [`Slot::Free`] (an unknown), [`Slot::Fixed`] (its position is read from `x` at solve
//! time: handle targets and anchors are written into `x` before the solve; fixed indices
//! are numbered in vertex order) or [`Slot::Unused`] (no face uses it; it never moves). The
//! couplings Q_fh x_h move to the right-hand side at every solve, so moving handle targets
//! never refactors; changing which vertices are fixed means building a new
//! [`GlobalSystem`]. Solves allocate nothing.

use super::bending::{self, Csr};
use super::domain::{Jacobian, UvDomain};
use super::dynamics;
use super::options::DeformerOptions;
use crate::error::Result;
use crate::linalg::{FixedSolve, Slot, CHUNK};
use crate::mesh::Topology;
use crate::parallel::prelude::*;

/// The factored reduced system.
pub struct GlobalSystem {
    slots: Vec<Slot>,
    free_vertices: Vec<u32>,
    /// The vertex of each fixed index.
    fixed_vertices: Vec<u32>,
    solve: FixedSolve,
    /// 3 column-major columns of length `free_vertices.len()`.
    rhs: Vec<f64>,
}

impl GlobalSystem {
    /// Reduces and factors Q (`upper`: triplets with row <= col over `slots.len()` vertices;
    /// duplicates are summed). `slots` numbers the free and the fixed vertices each in
    /// ascending vertex order. Fails when the reduced matrix is not positive definite (a
    /// component with nothing fixed and no inertia).
    pub fn new(slots: Vec<Slot>, upper: &[(u32, u32, f64)]) -> Result<GlobalSystem> {
        let free_vertices: Vec<u32> = (0..slots.len() as u32)
            .filter(|&v| matches!(slots[v as usize], Slot::Free(_)))
            .collect();
        let fixed_vertices: Vec<u32> = (0..slots.len() as u32)
            .filter(|&v| matches!(slots[v as usize], Slot::Fixed(_)))
            .collect();
        let solve = FixedSolve::new(&slots, upper, 3)?;
        let n = free_vertices.len();
        Ok(GlobalSystem {
            slots,
            free_vertices,
            fixed_vertices,
            solve,
            rhs: vec![0.0; 3 * n],
        })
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
        let fixed = &self.fixed_vertices;
        self.solve
            .apply_fixed(&mut self.rhs, 3, |f, c| x[fixed[f as usize] as usize][c]);
        self.solve.solve_in_place(&mut self.rhs, 3)?;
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

/// Q = (1 + w_s) L + w_b Lᵀ M⁻¹ L (+ M/h² with dynamics) as upper-triangle triplets over
/// the vertices: L's (`laplacian_upper`), then the bending term's, then the mass diagonal.
pub fn system_matrix(
    laplacian_upper: &[(u32, u32, f64)],
    laplacian: &Csr,
    lumped_area: &[f64],
    interior: &[bool],
    mass: &[f64],
    o: &DeformerOptions,
) -> Vec<(u32, u32, f64)> {
    let mut q: Vec<(u32, u32, f64)> = laplacian_upper
        .iter()
        .map(|&(i, j, w)| (i, j, (1.0 + o.shear_weight) * w))
        .collect();
    if o.bending_weight > 0.0 {
        let b = bending::bilaplacian_triplets(laplacian, lumped_area, interior);
        q.extend(b.into_iter().map(|(i, j, w)| (i, j, o.bending_weight * w)));
    }
    if o.dynamic() {
        let inv_h2 = 1.0 / (o.time_step * o.time_step);
        q.extend(
            mass.iter()
                .enumerate()
                .filter(|(_, &m)| m > 0.0)
                .map(|(v, &m)| (v as u32, v as u32, m * inv_h2)),
        );
    }
    q
}

/// b_i = (1 + w_s) Σ_{corners (t, k) of i} A_t T_t ∇φ_k + forces, gathered per vertex in
/// a fixed order (bit-identical for any thread count), into `vertex_rhs` (`#V by 3`).
/// `targets` are the local step's T_t, `predicted` the dynamics' predicted positions.
pub fn gather_rhs(
    topo: &Topology,
    dom: &UvDomain,
    targets: &[Jacobian],
    mass: &[f64],
    predicted: &[[f64; 3]],
    o: &DeformerOptions,
    vertex_rhs: &mut [[f64; 3]],
) {
    let scale = 1.0 + o.shear_weight;
    let (dynamic, h, g) = (o.dynamic(), o.time_step, o.gravity);
    let forces = dynamic || g != [0.0; 3];
    crate::parallel::install(|| {
        vertex_rhs
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, chunk)| {
                for (k, b) in chunk.iter_mut().enumerate() {
                    let v = c * CHUNK + k;
                    let mut acc = [0.0; 3];
                    for &corner in topo.corners_of_vertex(v as u32) {
                        let (t, kk) = ((corner / 3) as usize, (corner % 3) as usize);
                        let gk = dom.grad[t][kk];
                        let y = &targets[t];
                        let a = dom.area[t] * scale;
                        for d in 0..3 {
                            acc[d] += a * (y[0][d] * gk[0] + y[1][d] * gk[1]);
                        }
                    }
                    if forces && mass[v] > 0.0 {
                        let f = dynamics::force_rhs(mass[v], h, g, dynamic.then(|| predicted[v]));
                        for d in 0..3 {
                            acc[d] += f[d];
                        }
                    }
                    *b = acc;
                }
            })
    });
}
