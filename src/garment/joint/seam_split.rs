//! The bordered global step of `GarmentOptions::seam_split`: each seam's common length L_s
//! (the length both sides' targets sum to) becomes a variable of the global step.
//!
//! The targets become t_i + ê_i ΔL_s / n_side (ê_i the target's direction, every edge of a
//! side shifted alike, so both sides still sum to one length) and (uv, ΔL) minimise E
//! jointly. This is a bordered system solved by static condensation (the Schur complement
//! on the few ΔL): per seam side σ one extra solve z_σ = A_p⁻¹ (w / n_σ) d_σ with the
//! piece's factor (d_σ the right-hand side's derivative in ΔL), then the small dense system
//! of the seams' stationarity, Σ_σ∈s (1/n_σ) Σ_i∈σ ê_i·(e_i − t_i) = 0, and
//! uv = uv⁰ + Σ ΔL z.
//!
//! With t fixed, the penalty pins each seam at its current common length with weight w,
//! so the split of a seam's length change between its two sides moves by about (the
//! pieces' stiffness along it) / w per plain iteration; with L_s a variable of the global
//! step it is solved exactly each iteration (primal decomposition on the seam lengths,
//! the inner solve one linear step). Off by default: on the test garments it does not
//! bring the default stop nearer the joint optimum, whose slow approach is a change of the
//! seams' lengths against each other that the pieces' interiors have to follow
//! (docs/notes/2026-12-24-garment-split.md).

use super::{norm, Joint, PieceSystem, SeamEdges};
use crate::error::Result;
use crate::parallel::prelude::*;
use nalgebra::{DMatrix, DVector};

/// One side of a seam whose common length is a variable of the bordered global step.
pub(super) struct SplitSide {
    variable: usize,
    piece: usize,
    slots: Vec<usize>,
}

impl SeamEdges {
    /// The sides of the seams whose common length the bordered global step solves for
    /// (those without `match_points`), each with its seam's variable index.
    pub(super) fn split_sides(&self) -> (usize, Vec<SplitSide>) {
        let mut sides = Vec::new();
        let mut count = 0;
        for (pieces, slots, match_points) in &self.seams {
            if *match_points {
                continue;
            }
            for side in 0..2 {
                sides.push(SplitSide {
                    variable: count,
                    piece: pieces[side],
                    slots: slots[side].clone(),
                });
            }
            count += 1;
        }
        (count, sides)
    }
}

impl Joint<'_> {
    /// The bordered part of the global step (module documentation, step 3): from `uv`, the
    /// plain global step's result for the last local step's targets, moves every split
    /// seam's common length by the ΔL that minimises E jointly with uv (static
    /// condensation of the bordered system onto the ΔL). Leaves `uv` as it is when the
    /// small system is singular or a target length would turn negative: the plain step
    /// is then the exact block minimiser it always was.
    pub(super) fn split_step(
        &self,
        (variables, sides): (usize, &[SplitSide]),
        uv: &mut [Vec<[f64; 2]>],
        systems: &mut [PieceSystem],
    ) -> Result<()> {
        if variables == 0 {
            return Ok(());
        }
        let mut of_piece: Vec<Vec<usize>> = vec![Vec::new(); systems.len()];
        for (k, side) in sides.iter().enumerate() {
            of_piece[side.piece].push(k);
        }
        // z_σ = A_p⁻¹ (w / n_σ) d_σ: how the piece's uv follows a unit change of the
        // seam's length, d_σ putting +ê at each edge's end and −ê at its start.
        let solved: Vec<Result<Vec<Vec<[f64; 2]>>>> = crate::parallel::install(|| {
            systems
                .par_iter_mut()
                .zip(of_piece.par_iter())
                .map(|(system, own)| {
                    let n = system.vertex_rhs.len();
                    let mut load = vec![[0.0; 2]; n];
                    own.iter()
                        .map(|&k| {
                            let side = &sides[k];
                            let scale = system.weight / side.slots.len() as f64;
                            load.iter_mut().for_each(|b| *b = [0.0; 2]);
                            for &e in &side.slots {
                                let [p, q] = system.edges[e];
                                let d = system.edge_dir[e];
                                for axis in 0..2 {
                                    load[q as usize][axis] += scale * d[axis];
                                    load[p as usize][axis] -= scale * d[axis];
                                }
                            }
                            let mut z = vec![[0.0; 2]; n];
                            system.response(&load, &mut z)?;
                            Ok(z)
                        })
                        .collect()
                })
                .collect()
        });
        let mut responses: Vec<Vec<[f64; 2]>> = vec![Vec::new(); sides.len()];
        for ((piece, own), r) in self.garment.pieces.iter().zip(&of_piece).zip(solved) {
            let r = r.map_err(|mut e| {
                e.message = format!("piece {:?}: joint seam split: {}", piece.name, e.message);
                e
            })?;
            for (&k, z) in own.iter().zip(r) {
                responses[k] = z;
            }
        }
        // Per seam s: Σ_σ∈s (1/n_σ) (h_σ + Σ_σ' K_σσ' ΔL_s(σ') − ΔL_s) = 0, with
        // h_σ = Σ_i ê_i·(e_i − t_i) at uv and K_σσ' = Σ_i∈σ ê_i·(z_σ'(q_i) − z_σ'(p_i))
        // over the sides σ' of σ's piece.
        let along = |system: &PieceSystem, slots: &[usize], x: &[[f64; 2]], minus_target| {
            let mut sum = 0.0;
            for &e in slots {
                let [p, q] = system.edges[e];
                let (a, b) = (x[p as usize], x[q as usize]);
                let (d, t) = (system.edge_dir[e], system.edge_target[e]);
                let (tx, ty) = if minus_target {
                    (t[0], t[1])
                } else {
                    (0.0, 0.0)
                };
                sum += d[0] * (b[0] - a[0] - tx) + d[1] * (b[1] - a[1] - ty);
            }
            sum
        };
        let mut matrix = vec![0.0; variables * variables];
        let mut rhs = vec![0.0; variables];
        for side in sides {
            let system = &systems[side.piece];
            let inv_n = 1.0 / side.slots.len() as f64;
            let row = side.variable * variables;
            rhs[side.variable] -= inv_n * along(system, &side.slots, &uv[side.piece], true);
            matrix[row + side.variable] -= inv_n;
            for &j in &of_piece[side.piece] {
                let k = along(system, &side.slots, &responses[j], false);
                matrix[row + sides[j].variable] += inv_n * k;
            }
        }
        let Some(delta) = solve_small(variables, &matrix, &rhs) else {
            return Ok(());
        };
        for side in sides {
            let shift = delta[side.variable] / side.slots.len() as f64;
            let system = &systems[side.piece];
            if side
                .slots
                .iter()
                .any(|&e| norm(system.edge_target[e]) + shift < 0.0)
            {
                return Ok(());
            }
        }
        for (side, z) in sides.iter().zip(&responses) {
            let dl = delta[side.variable];
            for (w, z) in uv[side.piece].iter_mut().zip(z) {
                w[0] += dl * z[0];
                w[1] += dl * z[1];
            }
        }
        Ok(())
    }
}

/// Solves the `n × n` system `matrix x = rhs` (row-major) by LU with partial pivoting;
/// None when it is singular or the result is not finite (the caller then keeps the plain
/// step, which is always a block minimiser).
fn solve_small(n: usize, matrix: &[f64], rhs: &[f64]) -> Option<Vec<f64>> {
    let lu = DMatrix::from_row_slice(n, n, matrix).lu();
    // A pivot at rounding level of the matrix's scale: the condensed system has no
    // trustworthy solution, though LU would return one.
    let scale = matrix.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let smallest = lu
        .u()
        .diagonal()
        .iter()
        .fold(f64::INFINITY, |m, x| m.min(x.abs()));
    if !(scale.is_finite() && smallest > 1e-13 * scale) {
        return None;
    }
    let x = lu.solve(&DVector::from_column_slice(rhs))?;
    x.iter()
        .all(|v| v.is_finite())
        .then(|| x.as_slice().to_vec())
}

#[cfg(test)]
mod tests {
    use super::solve_small;

    /// A system that needs row exchanges (zero leading pivot), solved to rounding.
    #[test]
    fn dense_solve_pivots() {
        let a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [1.0, -2.0, 0.5];
        let b: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|c| a[3 * r + c] * x[c]).sum())
            .collect();
        let got = solve_small(3, &a, &b).expect("regular");
        for (g, x) in got.iter().zip(x) {
            assert!((g - x).abs() <= 1e-14, "{got:?}");
        }
    }

    #[test]
    fn dense_solve_refuses_a_singular_system() {
        assert!(solve_small(2, &[1.0, 2.0, 2.0, 4.0], &[1.0, 2.0]).is_none());
        assert!(solve_small(2, &[0.0; 4], &[1.0, 2.0]).is_none());
    }
}
