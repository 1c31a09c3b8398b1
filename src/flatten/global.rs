//! The global step: given per-face target Jacobians Y_t, the uv minimising
//! Σ_t A_t ‖B_t(uv) − Y_t‖²_F (paper Eq. 11).
//!
//! u and v decouple into two Poisson problems with the cotangent Laplacian. Each axis is
//! reduced by its constraint layout; when both layouts agree (always, without
//! constraints) one factorisation serves both with a 2-column solve. A grain line adds its
//! penalty to the v system only; with one layout for both axes that is a low-rank update
//! E C Eᵀ of the shared matrix on the line's few vertices, solved by the
//! Sherman–Morrison–Woodbury identity (`linalg::woodbury`): the one factor and its
//! 2-column solve for u and v, then a rank-k correction of v. Factored once per
//! constraint set; each call is a gather of the right-hand side, the triangular solves
//! and a write-back, with no allocation (every buffer, partial sums included, is kept
//! between calls).
//!
//! Data layout for the per-iteration passes: the corners of every vertex are stored once,
//! with their face, A_t and ∇φ_k, in the factor's elimination order (neighbouring
//! vertices together, whatever the mesh numbering). Without yarn lines the right-hand
//! side is gathered straight into that order, so the gather streams through the corners,
//! the solve needs no permutation, and each vertex's sum runs over its corners in
//! ascending order, the order of a per-vertex gather, bit for bit.

use super::conditioning::{
    check_condition, condition_lower_bound, factor_failure, largest_diagonal,
};
use super::grain_line::GrainLine;
use super::layout::{vertex_corners, AxisLayout, Unknowns};
use crate::error::Result;
use crate::geometry::FaceGeometry;
use crate::linalg::fixed_solve::Coupling;
use crate::linalg::{FixedSolve, LowRankUpdate, Mat2, Slot, CHUNK, RENUMBER_FROM};
use crate::parallel::prelude::*;
use std::time::Instant;

/// One factorisation and the axes it serves.
struct Block {
    /// The axes' shared slots eliminated, the free block factored.
    solve: FixedSolve,
    axes: Vec<usize>,
    /// Column-major right-hand sides, then solutions (`free_count` rows, one column per
    /// axis); in elimination order when `permuted`, else by slot.
    rhs: Vec<f64>,
    /// Every free slot has exactly one vertex (no yarn lines) and the gather order starts
    /// with this block's vertices in elimination order: its right-hand side is gathered
    /// straight into elimination order and the solve skips both permutations.
    permuted: bool,
    /// The grain line's penalty as a low-rank update of the v column (the second).
    grain: Option<GrainUpdate>,
}

/// A grain line's penalty on a block serving both axes: the Woodbury correction and the
/// penalty's couplings to fixed values, rows in the block's numbering.
struct GrainUpdate {
    update: LowRankUpdate,
    coupling: Vec<Coupling>,
}

/// Seconds spent per pass over all [`GlobalStep::solve`] calls (for benchmarks).
#[derive(Debug, Clone, Copy, Default)]
pub struct GlobalTimings {
    /// Means before the solve, right-hand side gather, couplings.
    pub rhs: f64,
    /// Triangular solves.
    pub solve: f64,
    /// Write-back to uv and restoring the means.
    pub write: f64,
}

/// The prefactored global step.
pub struct GlobalStep {
    layouts: [AxisLayout; 2],
    blocks: Vec<Block>,
    /// Vertex -> its position in the gather order: the vertices of the first block's
    /// unknowns in its elimination order (close in the mesh), then the rest by index.
    position: Vec<u32>,
    /// Per position, right-hand side (u, v); used only by blocks that are not `permuted`.
    vertex_rhs: Vec<[f64; 2]>,
    /// CSR over positions of the corners of their vertex: the face t and (A_t, ∇φ_k).
    corner_ptr: Vec<u32>,
    corner_face: Vec<u32>,
    corner_weight: Vec<[f64; 3]>,
    /// Per axis, the vertex holding the translation anchor (see `AxisLayout::anchor`).
    anchor_vertex: [Option<u32>; 2],
    /// Per axis, the vertices with a value (the means are over them).
    used_count: [f64; 2],
    /// Per chunk of `CHUNK` vertices, partial sums of (u, v) for the means.
    partial_sums: Vec<[f64; 2]>,
    /// Per position, Σ A_t M_t ∇φ_k for the per-face matrices of a [`Gradient`] request
    /// (sized on the first request).
    gradient_by_position: Vec<[f64; 2]>,
    timings: GlobalTimings,
}

/// A request to [`GlobalStep::solve`] for the objective's half-gradient at the current uv,
/// gathered in the same pass as the right-hand side: per vertex v, Σ over its corners
/// (t, k) of A_t M_t ∇φ_k with `residual[t]` = M_t = B_t − Y_t, into `out` (`#V by 2`;
/// unused vertices get 0).
pub struct Gradient<'a> {
    pub residual: &'a [Mat2],
    pub out: &'a mut [[f64; 2]],
}

impl GlobalStep {
    /// Assembles and factors the global step. `vertex_order`, a fill-reducing order of the
    /// vertex graph already computed (by `lscm_start`), orders the factorisation of large
    /// systems (from `RENUMBER_FROM` unknowns) instead of a fresh one; smaller systems and
    /// `None` are ordered as `SparseCholesky::factor_csc` does.
    pub fn new(
        geometry: &FaceGeometry,
        triangles: &[[u32; 3]],
        layouts: [AxisLayout; 2],
        vertex_order: Option<&[u32]>,
    ) -> Result<GlobalStep> {
        GlobalStep::with_grain_line(geometry, triangles, layouts, vertex_order, None)
    }

    /// [`new`](Self::new) with a grain line's penalty added to the v system (see
    /// `grain_line`). When u and v share their layout, the penalty is a Woodbury update of
    /// the shared factor; else it is assembled into v's own factorisation.
    pub fn with_grain_line(
        geometry: &FaceGeometry,
        triangles: &[[u32; 3]],
        layouts: [AxisLayout; 2],
        vertex_order: Option<&[u32]>,
        grain_line: Option<&GrainLine>,
    ) -> Result<GlobalStep> {
        GlobalStep::build(geometry, triangles, layouts, vertex_order, grain_line, true)
    }

    /// [`with_grain_line`](Self::with_grain_line); without `woodbury` a grain line always
    /// gets v its own factorisation (the tests' reference).
    fn build(
        geometry: &FaceGeometry,
        triangles: &[[u32; 3]],
        layouts: [AxisLayout; 2],
        vertex_order: Option<&[u32]>,
        grain_line: Option<&GrainLine>,
        woodbury: bool,
    ) -> Result<GlobalStep> {
        let n = layouts[0].slots.len();
        let (vertex_ptr, corners) = vertex_corners(n, triangles);
        let corners_of =
            |v: u32| &corners[vertex_ptr[v as usize] as usize..vertex_ptr[v as usize + 1] as usize];
        let grain_line = grain_line.filter(|l| !l.is_empty());
        let shared = layouts[0].slots == layouts[1].slots;
        let low_rank_line = grain_line.filter(|_| shared && woodbury);
        let assembled_line = grain_line.filter(|_| low_rank_line.is_none());
        let groups: Vec<Vec<usize>> = if shared && assembled_line.is_none() {
            vec![vec![0, 1]]
        } else {
            vec![vec![0], vec![1]]
        };
        let mut blocks = Vec::new();
        let mut gather_order = Vec::new();
        for axes in groups {
            let layout = &layouts[axes[0]];
            let unknowns = Unknowns::new(&[layout]);
            let (matrix, coupling) =
                unknowns.assemble(triangles, corners_of, |t, [_, i], [_, j]| {
                    let g = &geometry.grad[t];
                    let laplacian = geometry.area[t] * (g[i][0] * g[j][0] + g[i][1] * g[j][1]);
                    Some(match assembled_line {
                        Some(line) if axes == [1] => laplacian + line.entry(t, i, j),
                        _ => laplacian,
                    })
                });
            let single_vertex = (0..unknowns.len()).all(|u| unknowns.vertices(u).len() == 1);
            let order = vertex_order
                .filter(|_| unknowns.len() >= RENUMBER_FROM)
                .map(|o| unknowns.order_from_vertices(o));
            let system = match axes.len() {
                2 => "global step's system",
                _ if axes[0] == 0 => "global step's u system",
                _ => "global step's v system",
            };
            // One layout: every coupling's fixed position is on this block's axis.
            let coupling = coupling.into_iter().map(|(r, _, f, w)| (r, f, w)).collect();
            let mut solve =
                FixedSolve::from_reduced(&matrix, coupling, order.as_deref(), axes.len())
                    .map_err(|e| factor_failure(e, system, geometry))?;
            let largest = largest_diagonal(&matrix);
            drop(matrix);
            let kappa = condition_lower_bound(solve.factor_mut(), largest);
            check_condition(kappa, system, geometry)?;
            let permuted = blocks.is_empty() && single_vertex;
            // The row of each free slot in this block's right-hand sides.
            let mut row_of_slot: Vec<u32> = (0..layout.free_count as u32).collect();
            if permuted {
                let order = solve.rows_in_elimination_order();
                for (k, &u) in order.iter().enumerate() {
                    row_of_slot[u as usize] = k as u32;
                }
                gather_order = order
                    .iter()
                    .map(|&u| unknowns.vertices(u as usize)[0])
                    .collect();
            }
            let grain = match low_rank_line {
                Some(line) if axes.len() == 2 => {
                    let (slots, c, coupling) = line.on_slots(triangles, &layout.slots);
                    let rows = slots.iter().map(|&i| row_of_slot[i as usize]).collect();
                    let m = layout.free_count;
                    let update = LowRankUpdate::new(m, rows, &c, |x| solve.solve_in_place(x, 1))?;
                    let coupling = coupling
                        .into_iter()
                        .map(|(i, f, w)| (row_of_slot[i as usize], f, w))
                        .collect();
                    Some(GrainUpdate { update, coupling })
                }
                _ => None,
            };
            let rhs = vec![0.0; layout.free_count * axes.len()];
            blocks.push(Block {
                solve,
                axes,
                rhs,
                permuted,
                grain,
            });
        }
        let mut position = vec![u32::MAX; n];
        for (p, &v) in gather_order.iter().enumerate() {
            position[v as usize] = p as u32;
        }
        for v in 0..n as u32 {
            if position[v as usize] == u32::MAX {
                position[v as usize] = gather_order.len() as u32;
                gather_order.push(v);
            }
        }
        let mut corner_ptr = Vec::with_capacity(n + 1);
        corner_ptr.push(0u32);
        for &v in &gather_order {
            corner_ptr.push(corner_ptr.last().unwrap() + corners_of(v).len() as u32);
        }
        let corner_face = crate::parallel::install(|| {
            gather_order
                .par_iter()
                .flat_map_iter(|&v| corners_of(v).iter().map(|&c| c / 3))
                .collect()
        });
        let corner_weight = crate::parallel::install(|| {
            gather_order
                .par_iter()
                .flat_map_iter(|&v| {
                    corners_of(v).iter().map(|&c| {
                        let (t, k) = ((c / 3) as usize, (c % 3) as usize);
                        let (a, g) = (geometry.area[t], geometry.grad[t][k]);
                        [a, g[0], g[1]]
                    })
                })
                .collect()
        });
        drop(corners);
        let anchor_vertex = std::array::from_fn(|axis| {
            let l = &layouts[axis];
            l.anchor
                .and_then(|a| l.slots.iter().position(|s| *s == Slot::Fixed(a)))
                .map(|v| v as u32)
        });
        let used_count = std::array::from_fn(|axis| {
            layouts[axis]
                .slots
                .iter()
                .filter(|s| **s != Slot::Unused)
                .count() as f64
        });
        let needs_vertex_rhs = blocks.iter().any(|b| !b.permuted);
        Ok(GlobalStep {
            layouts,
            blocks,
            position,
            vertex_rhs: vec![[0.0; 2]; if needs_vertex_rhs { n } else { 0 }],
            corner_ptr,
            corner_face,
            corner_weight,
            anchor_vertex,
            used_count,
            partial_sums: vec![[0.0; 2]; n.div_ceil(CHUNK)],
            gradient_by_position: Vec::new(),
            timings: GlobalTimings::default(),
        })
    }

    /// Solves for the uv best matching `targets` (one Y_t per face) and writes it into
    /// `uv`; with `gradient`, also gathers the half-gradient it asks for. On failure `uv`
    /// is left unchanged.
    pub fn solve(
        &mut self,
        targets: &[Mat2],
        uv: &mut [[f64; 2]],
        gradient: Option<Gradient<'_>>,
    ) -> Result<()> {
        self.solve_with_load(targets, uv, gradient, None)
    }

    /// [`solve`](Self::solve) with a per-vertex load (`#V by 2`) subtracted from the
    /// right-hand side at the free vertices: the minimiser of the global step's quadratic
    /// plus Σ_v 2 load_vᵀ uv_v (a half-gradient added to the targets' one).
    pub fn solve_with_load(
        &mut self,
        targets: &[Mat2],
        uv: &mut [[f64; 2]],
        mut gradient: Option<Gradient<'_>>,
        load: Option<&[[f64; 2]]>,
    ) -> Result<()> {
        let clock = Instant::now();
        let before = self.free_axis_means(uv);
        for (axis, (layout, vertex)) in self.layouts.iter_mut().zip(self.anchor_vertex).enumerate()
        {
            if let (Some(a), Some(v)) = (layout.anchor, vertex) {
                layout.fixed_values[a as usize] = uv[v as usize][axis];
            }
        }
        let gather = Gather {
            ptr: &self.corner_ptr,
            face: &self.corner_face,
            weight: &self.corner_weight,
            targets,
        };
        let n = self.position.len();
        if gradient.is_some() && self.gradient_by_position.len() != n {
            self.gradient_by_position = vec![[0.0; 2]; n];
        }
        let residual = gradient.as_ref().map(|g| g.residual);
        let residual_gather = residual.map(|r| Gather {
            targets: r,
            ..gather
        });
        // Positions whose gradient the fused passes below do not reach: all of them when
        // there is no request, else those past the first block's unknowns.
        let mut gathered = if residual.is_some() { 0 } else { n };
        if !self.vertex_rhs.is_empty() {
            let (vertex_rhs, gradient_by_position) =
                (&mut self.vertex_rhs, &mut self.gradient_by_position);
            crate::parallel::install(|| {
                let rhs = vertex_rhs.par_chunks_mut(CHUNK).enumerate();
                match &residual_gather {
                    Some(r) => rhs
                        .zip(gradient_by_position.par_chunks_mut(CHUNK))
                        .for_each(|((c, chunk), grad)| {
                            for (k, (b, g)) in chunk.iter_mut().zip(grad).enumerate() {
                                *b = gather.at(c * CHUNK + k);
                                *g = r.at(c * CHUNK + k);
                            }
                        }),
                    None => rhs.for_each(|(c, chunk)| {
                        for (k, b) in chunk.iter_mut().enumerate() {
                            *b = gather.at(c * CHUNK + k);
                        }
                    }),
                }
            });
            gathered = n;
        }
        for block in &mut self.blocks {
            let layout = &self.layouts[block.axes[0]];
            let m = layout.free_count;
            if block.permuted {
                // Position k holds the unknown eliminated k-th.
                let (ru, rv) = block.rhs.split_at_mut(m);
                let two = block.axes.len() == 2;
                let axis = block.axes[0];
                if two && gathered < n {
                    // The same pass over the corners gathers the gradient.
                    let r = residual_gather
                        .as_ref()
                        .expect("a request when not gathered");
                    let grad = &mut self.gradient_by_position[..m];
                    crate::parallel::install(|| {
                        ru.par_chunks_mut(CHUNK)
                            .zip(rv.par_chunks_mut(CHUNK))
                            .zip(grad.par_chunks_mut(CHUNK))
                            .enumerate()
                            .for_each(|(c, ((ru, rv), grad))| {
                                for (k, ((ru, rv), g)) in
                                    ru.iter_mut().zip(rv).zip(grad).enumerate()
                                {
                                    [*ru, *rv] = gather.at(c * CHUNK + k);
                                    *g = r.at(c * CHUNK + k);
                                }
                            })
                    });
                    gathered = m;
                } else if two {
                    // One gather per vertex fills both columns (it yields u and v at once).
                    crate::parallel::install(|| {
                        ru.par_chunks_mut(CHUNK)
                            .zip(rv.par_chunks_mut(CHUNK))
                            .enumerate()
                            .for_each(|(c, (ru, rv))| {
                                for (k, (ru, rv)) in ru.iter_mut().zip(rv).enumerate() {
                                    [*ru, *rv] = gather.at(c * CHUNK + k);
                                }
                            })
                    });
                } else {
                    crate::parallel::install(|| {
                        ru.par_chunks_mut(CHUNK).enumerate().for_each(|(c, r)| {
                            for (k, r) in r.iter_mut().enumerate() {
                                *r = gather.at(c * CHUNK + k)[axis];
                            }
                        })
                    });
                }
            } else {
                block.rhs.iter_mut().for_each(|r| *r = 0.0);
                for (col, &axis) in block.axes.iter().enumerate() {
                    let rhs = &mut block.rhs[col * m..(col + 1) * m];
                    for (v, slot) in layout.slots.iter().enumerate() {
                        if let Slot::Free(i) = slot {
                            rhs[*i as usize] += self.vertex_rhs[self.position[v] as usize][axis];
                        }
                    }
                }
            }
            if let Some(load) = load {
                for (col, &axis) in block.axes.iter().enumerate() {
                    let rhs = &mut block.rhs[col * m..(col + 1) * m];
                    for (v, slot) in layout.slots.iter().enumerate() {
                        if let Slot::Free(i) = slot {
                            let k = if block.permuted {
                                self.position[v] as usize
                            } else {
                                *i as usize
                            };
                            rhs[k] -= load[v][axis];
                        }
                    }
                }
            }
            let (layouts, axes) = (&self.layouts, &block.axes);
            block
                .solve
                .apply_fixed(&mut block.rhs, axes.len(), |f, col| {
                    layouts[axes[col]].fixed_values[f as usize]
                });
            if let Some(grain) = &block.grain {
                let fixed = &layouts[1].fixed_values;
                let v = &mut block.rhs[m..2 * m];
                for &(row, f, w) in &grain.coupling {
                    v[row as usize] -= w * fixed[f as usize];
                }
            }
        }
        if let (Some(r), Some(request)) = (&residual_gather, gradient.as_mut()) {
            // The few positions past the fused passes: pins, the translation anchor (its
            // gradient pairs with the steps' common shift), unused vertices.
            for (p, g) in self
                .gradient_by_position
                .iter_mut()
                .enumerate()
                .skip(gathered)
            {
                *g = r.at(p);
            }
            let (position, grad) = (&self.position, &self.gradient_by_position);
            crate::parallel::install(|| {
                request
                    .out
                    .par_chunks_mut(CHUNK)
                    .enumerate()
                    .for_each(|(c, out)| {
                        for (k, o) in out.iter_mut().enumerate() {
                            *o = grad[position[c * CHUNK + k] as usize];
                        }
                    })
            });
        }
        self.timings.rhs += clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        for block in &mut self.blocks {
            block
                .solve
                .solve_in_place(&mut block.rhs, block.axes.len())?;
            if let Some(grain) = &mut block.grain {
                let m = block.rhs.len() / 2;
                grain.update.correct(&mut block.rhs[m..]);
            }
        }
        self.timings.solve += clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        self.write_back(uv, before);
        self.timings.write += clock.elapsed().as_secs_f64();
        Ok(())
    }

    /// Seconds per pass over all solves so far.
    pub fn timings(&self) -> GlobalTimings {
        self.timings
    }

    /// Writes the solutions into `uv`, shifting translation-free axes back to their
    /// previous mean: the solution no longer depends on which vertex anchored the
    /// translation, so neither do the stop rule and Anderson acceleration (both see uv
    /// differences).
    fn write_back(&mut self, uv: &mut [[f64; 2]], before: [Option<f64>; 2]) {
        // Per axis: the block column holding its solution, and whether it is in
        // elimination order (then vertex v's unknown is at row position[v]).
        let mut source: [(&[f64], &AxisLayout, bool); 2] = [(&[], &self.layouts[0], false); 2];
        for block in &self.blocks {
            let m = self.layouts[block.axes[0]].free_count;
            for (col, &axis) in block.axes.iter().enumerate() {
                let x = &block.rhs[col * m..(col + 1) * m];
                source[axis] = (x, &self.layouts[axis], block.permuted);
            }
        }
        let position = &self.position;
        let value = |v: usize, axis: usize| {
            let (x, layout, permuted) = source[axis];
            match layout.slots[v] {
                Slot::Free(_) if permuted => Some(x[position[v] as usize]),
                _ => layout.value(v, x),
            }
        };
        let partial_sums = &mut self.partial_sums;
        crate::parallel::install(|| {
            uv.par_chunks_mut(CHUNK)
                .zip(partial_sums.par_iter_mut())
                .enumerate()
                .for_each(|(c, (chunk, s))| {
                    *s = [0.0; 2];
                    for (k, w) in chunk.iter_mut().enumerate() {
                        for (axis, s) in s.iter_mut().enumerate() {
                            if let Some(x) = value(c * CHUNK + k, axis) {
                                w[axis] = x;
                                *s += x;
                            }
                        }
                    }
                })
        });
        let sums = &self.partial_sums;
        let mut shift = [0.0; 2];
        let mut any = false;
        for axis in 0..2 {
            if let Some(b) = before[axis] {
                let after = sums.iter().map(|s| s[axis]).sum::<f64>() / self.used_count[axis];
                shift[axis] = b - after;
                any = true;
            }
        }
        if any {
            let slots = [&self.layouts[0].slots, &self.layouts[1].slots];
            crate::parallel::install(|| {
                uv.par_chunks_mut(CHUNK).enumerate().for_each(|(c, chunk)| {
                    for (k, w) in chunk.iter_mut().enumerate() {
                        for axis in 0..2 {
                            if slots[axis][c * CHUNK + k] != Slot::Unused {
                                w[axis] += shift[axis];
                            }
                        }
                    }
                })
            });
        }
    }

    /// Per axis, the mean coordinate of the used vertices when the axis is free up to a
    /// translation (no user pin), else None.
    fn free_axis_means(&mut self, uv: &[[f64; 2]]) -> [Option<f64>; 2] {
        if self.layouts.iter().all(|l| l.anchor.is_none()) {
            return [None; 2];
        }
        let slots = [&self.layouts[0].slots, &self.layouts[1].slots];
        // Per fixed chunk, then in chunk order (as `linalg::deterministic_sum`), into a
        // buffer kept between calls.
        let partial_sums = &mut self.partial_sums;
        crate::parallel::install(|| {
            uv.par_chunks(CHUNK)
                .zip(partial_sums.par_iter_mut())
                .enumerate()
                .for_each(|(c, (chunk, s))| {
                    *s = [0.0; 2];
                    for (k, w) in chunk.iter().enumerate() {
                        for axis in 0..2 {
                            if slots[axis][c * CHUNK + k] != Slot::Unused {
                                s[axis] += w[axis];
                            }
                        }
                    }
                })
        });
        let mut sum = [0.0; 2];
        for p in &self.partial_sums {
            sum[0] += p[0];
            sum[1] += p[1];
        }
        std::array::from_fn(|axis| {
            self.layouts[axis]
                .anchor
                .map(|_| sum[axis] / self.used_count[axis])
        })
    }
}

/// b_v = Σ over the corners (t, k) of vertex v of A_t Y_t ∇φ_k, in ascending corner
/// order, so the sum does not depend on the thread count.
#[derive(Clone, Copy)]
struct Gather<'a> {
    ptr: &'a [u32],
    face: &'a [u32],
    weight: &'a [[f64; 3]],
    targets: &'a [Mat2],
}

impl Gather<'_> {
    #[inline]
    fn at(&self, v: usize) -> [f64; 2] {
        let range = self.ptr[v] as usize..self.ptr[v + 1] as usize;
        let mut acc = [0.0; 2];
        for (&t, &[a, g0, g1]) in self.face[range.clone()].iter().zip(&self.weight[range]) {
            let y = &self.targets[t as usize];
            acc[0] += a * (y[0] * g0 + y[1] * g1);
            acc[1] += a * (y[2] * g0 + y[3] * g1);
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::Constraints;
    use crate::generate;
    use crate::linalg::woodbury::tests::condition;
    use nalgebra::DMatrix;

    /// The Woodbury global step against v's own factorisation of the Laplacian plus the
    /// penalty, on a saddle with a stiff grain-like line of three faces around a pinned
    /// vertex (so the penalty also couples to a fixed value). The tolerance is the one
    /// derived in `linalg::woodbury`'s test, 8 ε (κ(A_v) + (κ(A) (‖x‖ + ‖Z t‖) + κ(S)
    /// ‖Z t‖) / ‖x_v‖), with x the solve without the line (A⁻¹ r up to the coupling) and
    /// Z t ≈ x − x_v; u, untouched by the line, agrees to the rounding of a 2-column solve
    /// against a 1-column one, within the same bound with κ(A).
    #[test]
    fn the_woodbury_update_matches_the_separate_v_factor() {
        let mesh = generate::saddle(14, 1.0, 0.6);
        let triangles = mesh.triangles();
        let geometry = FaceGeometry::new(&mesh);
        let n = mesh.vertex_count();
        let centre = (n / 2) as u32;
        let line_faces: Vec<u32> = (0..triangles.len() as u32)
            .filter(|&t| triangles[t as usize].contains(&centre))
            .take(3)
            .collect();
        assert_eq!(line_faces.len(), 3);
        let line = GrainLine::from_forms(
            line_faces
                .iter()
                .map(|&t| {
                    let c = geometry.grad[t as usize].map(|g| 0.8 * g[0] + 0.6 * g[1]);
                    let w = 1e4 * geometry.area[t as usize];
                    let form = std::array::from_fn(|i| std::array::from_fn(|j| w * c[i] * c[j]));
                    (t, form)
                })
                .collect(),
        );
        let mut constraints = Constraints::new();
        constraints.pin_uv(centre, 0.1, -0.2);
        let referenced = vec![true; n];
        let layouts =
            || [0, 1].map(|axis| AxisLayout::new(axis, &referenced, &constraints, &[], 0).unwrap());
        let targets: Vec<Mat2> = (0..triangles.len())
            .map(|t| {
                let (a, b) = ((t as f64 * 0.37).sin(), (t as f64 * 0.11).cos());
                [1.0 + 0.1 * a, 0.05 * b, -0.05 * b, 1.0 - 0.1 * a]
            })
            .collect();
        let solve = |line: Option<&GrainLine>, woodbury: bool| {
            let mut step =
                GlobalStep::build(&geometry, triangles, layouts(), None, line, woodbury).unwrap();
            let mut uv = vec![[0.0; 2]; n];
            step.solve(&targets, &mut uv, None).unwrap();
            (step, uv)
        };
        let (woodbury_step, woodbury) = solve(Some(&line), true);
        let (separate_step, separate) = solve(Some(&line), false);
        let (_, plain) = solve(None, true);
        assert_eq!(woodbury_step.blocks.len(), 1);
        assert!(woodbury_step.blocks[0].permuted);
        assert_eq!(separate_step.blocks.len(), 2);
        let kappa_s = woodbury_step.blocks[0]
            .grain
            .as_ref()
            .unwrap()
            .update
            .capacitance_condition();

        let layout = &layouts()[1];
        let m = layout.free_count;
        let mut a = DMatrix::<f64>::zeros(m, m);
        let mut a_v = DMatrix::<f64>::zeros(m, m);
        for (t, tri) in triangles.iter().enumerate() {
            let g = &geometry.grad[t];
            for i in 0..3 {
                for j in 0..3 {
                    if let (Slot::Free(p), Slot::Free(q)) =
                        (layout.slots[tri[i] as usize], layout.slots[tri[j] as usize])
                    {
                        let l = geometry.area[t] * (g[i][0] * g[j][0] + g[i][1] * g[j][1]);
                        a[(p as usize, q as usize)] += l;
                        a_v[(p as usize, q as usize)] += l + line.entry(t, i, j);
                    }
                }
            }
        }
        let (kappa_a, kappa_v) = (condition(&a), condition(&a_v));
        let norm = |uv: &[[f64; 2]], axis: usize, other: Option<&[[f64; 2]]>| {
            let d = |k: usize| uv[k][axis] - other.map_or(0.0, |o| o[k][axis]);
            (0..n).map(|k| d(k) * d(k)).sum::<f64>().sqrt()
        };
        let eps = f64::EPSILON;
        let x = norm(&plain, 1, None);
        let x_v = norm(&separate, 1, None);
        let zt = norm(&plain, 1, Some(&woodbury));
        let tolerance = 8.0 * eps * (kappa_v + (kappa_a * (x + zt) + kappa_s * zt) / x_v);
        let relative = norm(&woodbury, 1, Some(&separate)) / x_v;
        println!(
            "v: relative difference {relative:e}, tolerance {tolerance:e} (κ(A) {kappa_a:e}, \
             κ(A_v) {kappa_v:e}, κ(S) {kappa_s:e}, ‖Zt‖/‖x_v‖ {:e})",
            zt / x_v
        );
        assert!(
            relative <= tolerance,
            "v: relative difference {relative:e} above {tolerance:e} \
             (κ(A) {kappa_a:e}, κ(A_v) {kappa_v:e}, κ(S) {kappa_s:e})"
        );
        // The line is stiff: v moved by far more than the tolerance.
        assert!(zt / x_v > 1e3 * tolerance, "{}", zt / x_v);
        let relative_u = norm(&woodbury, 0, Some(&separate)) / norm(&separate, 0, None);
        assert!(relative_u <= 16.0 * eps * kappa_a, "u: {relative_u:e}");
        // The pinned vertex keeps its value in both.
        assert_eq!(woodbury[centre as usize], [0.1, -0.2]);
    }
}
