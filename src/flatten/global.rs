//! The global step: given per-face target Jacobians Y_t, the uv minimising
//! Σ_t A_t ‖B_t(uv) − Y_t‖²_F (paper Eq. 11).
//!
//! u and v decouple into two Poisson problems with the cotangent Laplacian. Each axis is
//! reduced by its constraint layout; when both layouts agree (always, without
//! constraints) one factorisation serves both with a 2-column solve. Factored once per
//! constraint set; each call is a gather of the right-hand side and two triangular solves,
//! with no allocation.

use super::layout::{apply_coupling, AxisLayout, ReducedAssembly, Slot};
use crate::error::Result;
use crate::geometry::FaceGeometry;
use crate::linalg::{deterministic_sum, Mat2, SparseCholesky, CHUNK};
use crate::mesh::Topology;
use rayon::prelude::*;

/// One factorisation and the axes it serves.
struct Block {
    chol: SparseCholesky,
    axes: Vec<usize>,
    coupling: Vec<(u32, u8, u32, f64)>,
    rhs: Vec<f64>,
}

/// The prefactored global step.
pub struct GlobalStep {
    layouts: [AxisLayout; 2],
    blocks: Vec<Block>,
    vertex_rhs: Vec<[f64; 2]>,
}

impl GlobalStep {
    pub fn new(
        geometry: &FaceGeometry,
        triangles: &[[u32; 3]],
        layouts: [AxisLayout; 2],
    ) -> Result<GlobalStep> {
        let laplacian = geometry.laplacian_triplets(triangles, |_| 1.0);
        let groups: Vec<Vec<usize>> = if layouts[0].slots == layouts[1].slots {
            vec![vec![0, 1]]
        } else {
            vec![vec![0], vec![1]]
        };
        let mut blocks = Vec::new();
        for axes in groups {
            let layout = &layouts[axes[0]];
            let mut asm = ReducedAssembly::new([layout, layout], [0, 0], laplacian.len());
            for &(i, j, w) in &laplacian {
                asm.add((0, i), (0, j), w);
            }
            let chol = SparseCholesky::factor(layout.free_count, asm.upper, axes.len())?;
            let rhs = vec![0.0; layout.free_count * axes.len()];
            blocks.push(Block {
                chol,
                axes,
                coupling: asm.coupling,
                rhs,
            });
        }
        let n = layouts[0].slots.len();
        Ok(GlobalStep {
            layouts,
            blocks,
            vertex_rhs: vec![[0.0; 2]; n],
        })
    }

    /// Solves for the uv best matching `targets` (one Y_t per face) and writes it into
    /// `uv`. On failure `uv` is left unchanged.
    pub fn solve(
        &mut self,
        geometry: &FaceGeometry,
        topology: &Topology,
        targets: &[Mat2],
        uv: &mut [[f64; 2]],
    ) -> Result<()> {
        gather_rhs(geometry, topology, targets, &mut self.vertex_rhs);
        let before = self.free_axis_means(uv);
        for (axis, layout) in self.layouts.iter_mut().enumerate() {
            layout.follow_anchor(|v| uv[v as usize][axis]);
        }
        for block in &mut self.blocks {
            let layout = &self.layouts[block.axes[0]];
            let m = layout.free_count;
            block.rhs.iter_mut().for_each(|r| *r = 0.0);
            for (col, &axis) in block.axes.iter().enumerate() {
                let rhs = &mut block.rhs[col * m..(col + 1) * m];
                for (v, slot) in layout.slots.iter().enumerate() {
                    if let Slot::Free(i) = slot {
                        rhs[*i as usize] += self.vertex_rhs[v][axis];
                    }
                }
                let l = &self.layouts[axis];
                apply_coupling(rhs, &block.coupling, [l, l]);
            }
            block
                .chol
                .solve_in_place(&mut block.rhs, block.axes.len())?;
        }
        for block in &self.blocks {
            let m = self.layouts[block.axes[0]].free_count;
            for (col, &axis) in block.axes.iter().enumerate() {
                let x = &block.rhs[col * m..(col + 1) * m];
                let layout = &self.layouts[axis];
                uv.par_iter_mut().enumerate().for_each(|(v, w)| {
                    if let Some(value) = layout.value(v, x) {
                        w[axis] = value;
                    }
                });
            }
        }
        self.restore_means(uv, before);
        Ok(())
    }

    /// Per axis, the mean coordinate of the used vertices when the axis is free up to a
    /// translation (no user pin), else None.
    fn free_axis_means(&self, uv: &[[f64; 2]]) -> [Option<f64>; 2] {
        std::array::from_fn(|axis| {
            let layout = &self.layouts[axis];
            layout.anchor?;
            let used = |v: usize| layout.slots[v] != Slot::Unused;
            let count = (0..uv.len()).filter(|&v| used(v)).count() as f64;
            let sum = deterministic_sum(uv.len(), |v| if used(v) { uv[v][axis] } else { 0.0 });
            Some(sum / count)
        })
    }

    /// Shifts translation-free axes back to their previous mean: the solution no longer
    /// depends on which vertex anchored the translation, so neither do the stop rule and
    /// Anderson acceleration (both see uv differences).
    fn restore_means(&self, uv: &mut [[f64; 2]], before: [Option<f64>; 2]) {
        let after = self.free_axis_means(uv);
        for axis in 0..2 {
            let (Some(b), Some(a)) = (before[axis], after[axis]) else {
                continue;
            };
            let layout = &self.layouts[axis];
            uv.par_iter_mut().enumerate().for_each(|(v, w)| {
                if layout.slots[v] != Slot::Unused {
                    w[axis] += b - a;
                }
            });
        }
    }
}

/// b_i = Σ over the corners (t, k) of vertex i of A_t Y_t ∇φ_k, gathered per vertex so
/// the sum order is fixed (bit-identical for any thread count).
fn gather_rhs(
    geometry: &FaceGeometry,
    topology: &Topology,
    targets: &[Mat2],
    out: &mut [[f64; 2]],
) {
    out.par_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(c, chunk)| {
            for (k, b) in chunk.iter_mut().enumerate() {
                let v = (c * CHUNK + k) as u32;
                let mut acc = [0.0; 2];
                for &corner in topology.corners_of_vertex(v) {
                    let (t, k) = ((corner / 3) as usize, (corner % 3) as usize);
                    let g = geometry.grad[t][k];
                    let y = &targets[t];
                    let a = geometry.area[t];
                    acc[0] += a * (y[0] * g[0] + y[1] * g[1]);
                    acc[1] += a * (y[2] * g[0] + y[3] * g[1]);
                }
                *b = acc;
            }
        });
}
