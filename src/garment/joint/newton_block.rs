//! One piece's block of the joint polish's model Hessian (see `joint::newton`) on a fixed
//! sparsity pattern.
//!
//! The block's entries change every step but its pattern does not: the faces' 6 × 6
//! blocks, every seam edge's 2 × 2 vertex pairs (its second-order term is present or zero
//! by its sign, the damping's seam part always) and the grain line's constant terms. So
//! the pattern is built and analysed once per piece ([`NewtonSystem`]: fill-reducing
//! ordering, elimination tree, supernodes) and each step assembles the values into it and
//! refactors numerically — the symbolic/numeric split of sparse Cholesky (George & Liu
//! 1981, "Computer Solution of Large Sparse Positive Definite Systems").
//!
//! The piece's unknowns are interleaved: unknown i of `PieceSystem::unknown` owns rows
//! 2i (u) and 2i + 1 (v) (see [`row`]).

use super::PieceSystem;
use crate::error::Result;
use crate::flatten::face_hessian::{distance_hessian, Curvature, Mat4};
use crate::flatten::local_step::YarnAngle;
use crate::flatten::newton_system::NewtonSystem;

/// The reduced layout of one piece: unknown i of `PieceSystem::unknown` owns rows 2i (u)
/// and 2i + 1 (v).
pub(super) fn row(system: &PieceSystem, vertex: u32, axis: usize) -> Option<usize> {
    match system.unknown[vertex as usize] {
        u32::MAX => None,
        i => Some(2 * i as usize + axis),
    }
}

/// The yarn angle α of a face's (cos α, sin α) and the curvature form to use there: where
/// the local step has given the face no projection (α unset or outside (0, π)), the
/// unsheared net with the Gauss–Newton form, which needs only the target set's tangent
/// plane and not the residual against a projection.
fn yarn_alpha(y: &YarnAngle, curvature: Curvature) -> (f64, Curvature) {
    let a = y[1].atan2(y[0]);
    if a.is_finite() && a > 0.0 && a < std::f64::consts::PI {
        (a, curvature)
    } else {
        (std::f64::consts::FRAC_PI_2, Curvature::GaussNewton)
    }
}

/// One extra (seam) entry of the pattern: edge `slot`'s vertex pair with `sign` (+1 for
/// (p, p) and (q, q), −1 for (p, q) and (q, p)) at axes (x, y).
struct SeamEntry {
    slot: usize,
    axes: [usize; 2],
    sign: f64,
}

/// One piece's model Hessian block, its pattern analysed once.
pub(super) struct PieceBlock {
    system: NewtonSystem,
    /// The seam entries of the extra triplets, in their order; the grain line's follow.
    seam_entries: Vec<SeamEntry>,
    /// The grain line's 2 c_p Q entries (constant).
    grain_values: Vec<f64>,
    /// The extra triplets' values of the current assembly.
    extra_values: Vec<f64>,
}

impl PieceBlock {
    /// The pattern of `system`'s block on `triangles`, with solves of up to `max_rhs`
    /// columns.
    pub(super) fn new(
        system: &PieceSystem,
        triangles: &[[u32; 3]],
        max_rhs: usize,
    ) -> Result<PieceBlock> {
        let unknown: Vec<[u32; 2]> = system
            .unknown
            .iter()
            .map(|&i| match i {
                u32::MAX => [u32::MAX; 2],
                i => [2 * i, 2 * i + 1],
            })
            .collect();
        let mut pattern = Vec::new();
        let mut seam_entries = Vec::new();
        let upper = |a: Option<usize>, b: Option<usize>| match (a, b) {
            (Some(a), Some(b)) if a <= b => Some((a as u32, b as u32)),
            _ => None,
        };
        for (slot, &[p, q]) in system.edges.iter().enumerate() {
            for x in 0..2 {
                for y in 0..2 {
                    for (r, c, sign) in [(p, p, 1.0), (q, q, 1.0), (p, q, -1.0), (q, p, -1.0)] {
                        if let Some(pair) = upper(row(system, r, x), row(system, c, y)) {
                            pattern.push(pair);
                            seam_entries.push(SeamEntry {
                                slot,
                                axes: [x, y],
                                sign,
                            });
                        }
                    }
                }
            }
        }
        let mut grain_values = Vec::new();
        if let Some(vs) = &system.v_system {
            for (t, form) in vs.line.terms() {
                let tri = triangles[t];
                for i in 0..3 {
                    for j in 0..3 {
                        if let Some(pair) = upper(row(system, tri[i], 1), row(system, tri[j], 1)) {
                            pattern.push(pair);
                            grain_values.push(2.0 * system.faces * form[i][j]);
                        }
                    }
                }
            }
        }
        let dim = system.rhs.len();
        let system = NewtonSystem::with_unknowns(triangles, unknown, dim, &pattern, max_rhs)?;
        Ok(PieceBlock {
            system,
            extra_values: vec![0.0; pattern.len()],
            seam_entries,
            grain_values,
        })
    }

    /// Assembles and numerically factors the block at `uv` (the systems' yarn angles those
    /// of the local step there): faces c_p A_t Gᵀ H_t G, the grain line's 2 c_p Q, the
    /// seams' second-order edges with their positive `coefficient` per edge slot (zero
    /// for the others), and the damping μ · 2L_p (L_p the piece's local–global matrix,
    /// faces and seam edges).
    pub(super) fn factor(
        &mut self,
        system: &PieceSystem,
        triangles: &[[u32; 3]],
        uv: &[[f64; 2]],
        (range, curvature, mu): ((f64, f64), Curvature, f64),
        coefficient: &[f64],
    ) -> Result<()> {
        let c = system.faces;
        let hessian = |t: usize| -> Mat4 {
            let b = system.geometry.jacobian(t, &triangles[t], uv);
            let (alpha, form) = yarn_alpha(&system.yarn[t], curvature);
            distance_hessian(&b, alpha, range, form).map(|r| r.map(|h| c * h))
        };
        let damping = 2.0 * mu * system.weight;
        let (seam, grain) = self.extra_values.split_at_mut(self.seam_entries.len());
        for (value, entry) in seam.iter_mut().zip(&self.seam_entries) {
            let [x, y] = entry.axes;
            let mut v = if x == y { damping } else { 0.0 };
            let k = coefficient[entry.slot];
            if k > 0.0 {
                let [p, q] = system.edges[entry.slot];
                let (a, b) = (uv[p as usize], uv[q as usize]);
                let e = [b[0] - a[0], b[1] - a[1]];
                let len = e[0].hypot(e[1]);
                if len > 0.0 {
                    let identity = if x == y { 1.0 } else { 0.0 };
                    v += k * (identity - e[x] / len * e[y] / len) / len;
                }
            }
            *value = entry.sign * v;
        }
        grain.copy_from_slice(&self.grain_values);
        self.system
            .assemble(&system.geometry, hessian, 2.0 * mu * c, &self.extra_values);
        self.system.factor().map_err(Into::into)
    }

    /// Solves the last factored block for `ncols` columns of `x` in place.
    pub(super) fn solve_columns(&mut self, x: &mut [f64], ncols: usize) -> Result<()> {
        self.system.solve_columns(x, ncols)
    }

    /// `out` = block × `x` (the test of the Woodbury coupling).
    #[cfg(test)]
    pub(super) fn apply(&self, x: &[f64], out: &mut [f64]) {
        self.system.apply(x, out)
    }
}
