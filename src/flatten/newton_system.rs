//! The Gauss–Newton / Levenberg–Marquardt system of the Chebyshev objective for one piece.
//!
//! Objective: E(uv) = Σ_t A_t ‖B_t(uv) − P(B_t)‖², P the projection onto Chebyshev
//! Jacobians (`chebyshev::project`), plus whatever quadratic terms the caller adds (the
//! grain line's penalty, seam terms). Its gradient is ∇E = 2 Σ_t A_t G_tᵀ (B_t − P(B_t))
//! (the envelope theorem) and its Hessian Σ_t A_t G_tᵀ H_t G_t, H_t the 4 × 4 Hessian of
//! one face's squared distance (`face_hessian::distance_hessian`: the Gauss–Newton normal
//! projector, or the exact one clamped per face as in projected Newton, Teran, Sifakis,
//! Irving & Fedkiw 2005). Levenberg–Marquardt (Levenberg 1944, Marquardt 1963) adds μ D,
//! D = Σ_t A_t G_tᵀ G_t the local–global step's matrix (the cotangent Laplacian for u and
//! for v): the natural scaling of the damping, since μ → ∞ turns the step into a short
//! local–global (Poisson) step and μ → 0 into a Gauss–Newton step.
//!
//! Shapes (libigl style):
//! - `triangles`: `#F by 3` vertex indices; `geometry`: the piece's `FaceGeometry`
//!   (`grad[t]`: 3 × 2, ∇φ_k per corner, `area[t]` = A_t).
//! - `layouts`: the u and v `AxisLayout`s. Unknowns are the free slots: u's free slot i
//!   is unknown i, v's free slot j is unknown `u_free + j`, `dim = u_free + v_free`.
//!   Fixed slots (pins, the translation anchor) do not move; vertices sharing a slot (a
//!   same-u or same-v yarn line) add into one unknown, which is the chain rule of the
//!   substitution.
//! - G_t: 4 × 6, corner coordinates (u0, v0, u1, v1, u2, v2) to vec(B_t) = [∂u/∂x,
//!   ∂u/∂y, ∂v/∂x, ∂v/∂y] (the `Mat2` order): row 2a + c, column 2k + a holds ∇φ_k[c].
//! - H = Σ_t A_t G_tᵀ (H_t + μ I₄) G_t + extras: `dim by dim`, upper triangle, one
//!   symbolic factorisation (fill-reducing ordering, elimination tree) at construction and
//!   a numeric refactorisation per [`NewtonSystem::factor`] (`SparseCholesky::refactor`).
//! - extras: upper triplets (row ≤ col, unknown numbering) whose pattern is given once at
//!   construction and whose values are given per assembly, in that order.
//!
//! Determinism: the per-face 6 × 6 blocks are computed in parallel into their own slots
//! and scattered into the matrix in face order on one thread, so the matrix, and every
//! solve, is bit-identical for any thread count. Not positive definite (μ too small for a
//! semi-definite H) is the specific [`RefactorError::NotPositiveDefinite`], never a panic.

use super::face_hessian::Mat4;
use super::layout::AxisLayout;
use crate::error::{Error, Result};
use crate::geometry::FaceGeometry;
use crate::linalg::{RefactorError, Slot, SparseCholesky, UpperCsc, CHUNK};
use crate::parallel::prelude::*;

/// No unknown: the coordinate is fixed or unused.
const NONE: u32 = u32::MAX;

/// The assembled and factored H + μ D of one piece.
pub struct NewtonSystem {
    /// Per vertex, the unknown of (u, v), or [`NONE`].
    unknown: Vec<[u32; 2]>,
    dim: usize,
    matrix: UpperCsc<f64>,
    /// Per face, for each ordered pair (p, q) of its six corner coordinates (p = 2k + a),
    /// the entry of `matrix.values` it adds to, or [`NONE`] (a fixed coordinate, or the
    /// pair of the lower triangle).
    face_entry: Vec<[u32; 36]>,
    /// The entry of each extra triplet.
    extra_entry: Vec<u32>,
    /// Per face, the 6 × 6 block of the last assembly (row-major).
    block: Vec<[f64; 36]>,
    chol: SparseCholesky,
}

impl NewtonSystem {
    /// Builds the pattern of the piece's system plus the `extra` upper pairs
    /// `(row, col)`, `row <= col < dim`, and its symbolic factorisation.
    pub fn new(
        triangles: &[[u32; 3]],
        layouts: [&AxisLayout; 2],
        extra: &[(u32, u32)],
    ) -> Result<NewtonSystem> {
        let dim = layouts[0].free_count + layouts[1].free_count;
        NewtonSystem::with_unknowns(triangles, numbering(layouts), dim, extra, 1)
    }

    /// [`new`](Self::new) on the caller's numbering: per vertex the unknowns of (u, v)
    /// (`u32::MAX`: fixed or unused; each below `dim`), with solves of up to `max_rhs`
    /// columns ([`solve_columns`](Self::solve_columns)). The garment's joint polish
    /// numbers each piece's unknowns its own way.
    pub(crate) fn with_unknowns(
        triangles: &[[u32; 3]],
        unknown: Vec<[u32; 2]>,
        dim: usize,
        extra: &[(u32, u32)],
        max_rhs: usize,
    ) -> Result<NewtonSystem> {
        if dim == 0 {
            return Err(Error::solve_failed("the Newton system has no unknowns"));
        }
        if let Some(v) = unknown
            .iter()
            .position(|u| u.iter().any(|&i| i != NONE && i as usize >= dim))
        {
            return Err(Error::invalid_argument(format!(
                "vertex {v} has an unknown beyond the system's {dim}"
            )));
        }
        if let Some(&(r, c)) = extra.iter().find(|&&(r, c)| r > c || c as usize >= dim) {
            return Err(Error::invalid_argument(format!(
                "extra Newton entry ({r}, {c}) is not in the upper triangle of {dim} unknowns"
            )));
        }
        let corner_unknowns = |t: &[u32; 3]| -> [u32; 6] {
            std::array::from_fn(|p| unknown[t[p / 2] as usize][p % 2])
        };
        let mut triplets = Vec::with_capacity(21 * triangles.len() + extra.len());
        for t in triangles {
            let u = corner_unknowns(t);
            for p in 0..6 {
                for q in 0..6 {
                    if u[p] != NONE && u[q] != NONE && u[p] <= u[q] {
                        triplets.push((u[p], u[q], 0.0));
                    }
                }
            }
        }
        triplets.extend(extra.iter().map(|&(r, c)| (r, c, 0.0)));
        let mut matrix = UpperCsc::from_triplets(dim, triplets);
        let entry = |r: u32, c: u32| -> u32 {
            let (start, end) = (
                matrix.col_ptr[c as usize] as usize,
                matrix.col_ptr[c as usize + 1] as usize,
            );
            let k = matrix.row_idx[start..end]
                .binary_search(&r)
                .expect("every triplet is in the pattern");
            (start + k) as u32
        };
        let face_entry: Vec<[u32; 36]> = triangles
            .iter()
            .map(|t| {
                let u = corner_unknowns(t);
                std::array::from_fn(|pq| {
                    let (p, q) = (pq / 6, pq % 6);
                    if u[p] != NONE && u[q] != NONE && u[p] <= u[q] {
                        entry(u[p], u[q])
                    } else {
                        NONE
                    }
                })
            })
            .collect();
        let extra_entry = extra.iter().map(|&(r, c)| entry(r, c)).collect();
        // The symbolic analysis depends on the pattern only: factor the identity on it
        // (always positive definite), then every `factor` is a numeric refactorisation.
        for j in 0..dim {
            let last = matrix.col_ptr[j + 1] as usize - 1;
            debug_assert_eq!(matrix.row_idx[last] as usize, j);
            matrix.values[last] = 1.0;
        }
        let (chol, _) = SparseCholesky::factor_csc(&matrix, None, max_rhs.max(1))?;
        Ok(NewtonSystem {
            unknown,
            dim,
            matrix,
            face_entry,
            extra_entry,
            block: vec![[0.0; 36]; triangles.len()],
            chol,
        })
    }

    /// Number of unknowns.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The unknown of vertex `v`'s coordinate `axis` (0 = u, 1 = v), `None` when fixed or
    /// unused: the numbering of the extra triplets and of every vector of length `dim`.
    pub fn unknown(&self, v: u32, axis: usize) -> Option<u32> {
        Some(self.unknown[v as usize][axis]).filter(|&u| u != NONE)
    }

    /// Assembles H = Σ_t A_t G_tᵀ (`hessian(t)` + μ I₄) G_t + extras; `hessian(t)` is the
    /// 4 × 4 Hessian of face t's squared distance in vec(B) (positive semi-definite for a
    /// positive definite H with μ > 0), `extra` the values of the extra triplets.
    pub fn assemble(
        &mut self,
        geometry: &FaceGeometry,
        hessian: impl Fn(usize) -> Mat4 + Sync,
        mu: f64,
        extra: &[f64],
    ) {
        assert_eq!(
            extra.len(),
            self.extra_entry.len(),
            "one value per extra entry"
        );
        crate::parallel::install(|| {
            self.block
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, blocks)| {
                    for (i, block) in blocks.iter_mut().enumerate() {
                        let t = c * CHUNK + i;
                        *block = face_block(&geometry.grad[t], geometry.area[t], &hessian(t), mu);
                    }
                })
        });
        let values = &mut self.matrix.values;
        values.iter_mut().for_each(|v| *v = 0.0);
        for (entries, block) in self.face_entry.iter().zip(&self.block) {
            for (&e, &x) in entries.iter().zip(block) {
                if e != NONE {
                    values[e as usize] += x;
                }
            }
        }
        for (&e, &x) in self.extra_entry.iter().zip(extra) {
            values[e as usize] += x;
        }
    }

    /// Numeric refactorisation of the last assembly.
    pub fn factor(&mut self) -> std::result::Result<(), RefactorError> {
        self.chol.refactor(&self.matrix)
    }

    /// Solves H x = `rhs` in place (`dim` entries) with the last factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) -> Result<()> {
        assert_eq!(rhs.len(), self.dim);
        self.chol.solve_in_place(rhs, 1)
    }

    /// Solves H X = `rhs` in place for `ncols` columns (column-major, `dim` entries each;
    /// at most the `max_rhs` of [`with_unknowns`](Self::with_unknowns)).
    pub(crate) fn solve_columns(&mut self, rhs: &mut [f64], ncols: usize) -> Result<()> {
        assert_eq!(rhs.len(), self.dim * ncols);
        self.chol.solve_in_place(rhs, ncols)
    }

    /// `out` = H x with the assembled matrix (`dim` entries each; symmetric product of
    /// the upper triangle). For checks of a step against the model (the tests; the
    /// single-piece solver does not need it).
    #[cfg(test)]
    pub fn apply(&self, x: &[f64], out: &mut [f64]) {
        assert!(x.len() == self.dim && out.len() == self.dim);
        out.iter_mut().for_each(|o| *o = 0.0);
        let m = &self.matrix;
        for j in 0..self.dim {
            for k in m.col_ptr[j] as usize..m.col_ptr[j + 1] as usize {
                let (i, a) = (m.row_idx[k] as usize, m.values[k]);
                out[i] += a * x[j];
                if i != j {
                    out[j] += a * x[i];
                }
            }
        }
    }

    /// The gradient of Σ_t A_t ‖B_t(uv) − Y_t‖² on the unknowns, 2 Σ_t A_t G_tᵀ (B_t − Y_t)
    /// with `targets[t]` = Y_t (`#F`), into `out` (`dim`), summed in face order.
    pub fn gradient(
        &self,
        triangles: &[[u32; 3]],
        geometry: &FaceGeometry,
        uv: &[[f64; 2]],
        targets: &[[f64; 4]],
        out: &mut [f64],
    ) {
        assert_eq!(out.len(), self.dim);
        out.iter_mut().for_each(|o| *o = 0.0);
        for (t, tri) in triangles.iter().enumerate() {
            let b = geometry.jacobian(t, tri, uv);
            let y = &targets[t];
            let r = [b[0] - y[0], b[1] - y[1], b[2] - y[2], b[3] - y[3]];
            let (g, w) = (&geometry.grad[t], 2.0 * geometry.area[t]);
            for (k, &v) in tri.iter().enumerate() {
                for a in 0..2 {
                    let u = self.unknown[v as usize][a];
                    if u != NONE {
                        out[u as usize] += w * (r[2 * a] * g[k][0] + r[2 * a + 1] * g[k][1]);
                    }
                }
            }
        }
    }

    /// `out` = `uv` moved by `step` times the unknowns' `direction` (fixed and unused
    /// coordinates copied).
    pub fn moved(&self, uv: &[[f64; 2]], direction: &[f64], step: f64, out: &mut [[f64; 2]]) {
        assert!(uv.len() == self.unknown.len() && out.len() == uv.len());
        assert_eq!(direction.len(), self.dim);
        for ((o, x), u) in out.iter_mut().zip(uv).zip(&self.unknown) {
            for a in 0..2 {
                o[a] = match u[a] {
                    NONE => x[a],
                    i => x[a] + step * direction[i as usize],
                };
            }
        }
    }
}

/// Per vertex, the unknowns of (u, v) in a system on `layouts` ([`NONE`]: fixed or
/// unused): u's free slot i is unknown i, v's free slot j is unknown `u_free + j`.
fn numbering(layouts: [&AxisLayout; 2]) -> Vec<[u32; 2]> {
    let offset = [0, layouts[0].free_count as u32];
    (0..layouts[0].slots.len())
        .map(|v| {
            [0, 1].map(|a| match layouts[a].slots[v] {
                Slot::Free(i) => offset[a] + i,
                _ => NONE,
            })
        })
        .collect()
}

/// The unknown of vertex `v`'s coordinate `axis` in a system on `layouts` (what
/// [`NewtonSystem::unknown`] will say), for building its extra triplets before it exists.
pub fn unknown_of(layouts: [&AxisLayout; 2], v: u32, axis: usize) -> Option<u32> {
    match layouts[axis].slots[v as usize] {
        Slot::Free(i) => Some(
            i + if axis == 1 {
                layouts[0].free_count as u32
            } else {
                0
            },
        ),
        _ => None,
    }
}

/// A_t G_tᵀ (H_t + μ I₄) G_t, row-major over the corner coordinates p = 2k + a: entry
/// ((k, a), (l, b)) is A_t Σ_{c,d} ∇φ_k[c] (H[2a+c][2b+d] + μ δ_ab δ_cd) ∇φ_l[d].
fn face_block(grad: &[[f64; 2]; 3], area: f64, h: &Mat4, mu: f64) -> [f64; 36] {
    // HG: 4 × 6, column (l, b) = Σ_d (H + μ I)[·][2b+d] ∇φ_l[d].
    let mut hg = [[0.0; 6]; 4];
    for (r, row) in hg.iter_mut().enumerate() {
        for (q, x) in row.iter_mut().enumerate() {
            let (l, b) = (q / 2, q % 2);
            *x = (0..2)
                .map(|d| {
                    let s = 2 * b + d;
                    (h[r][s] + if r == s { mu } else { 0.0 }) * grad[l][d]
                })
                .sum();
        }
    }
    std::array::from_fn(|pq| {
        let (p, q) = (pq / 6, pq % 6);
        let (k, a) = (p / 2, p % 2);
        area * (grad[k][0] * hg[2 * a][q] + grad[k][1] * hg[2 * a + 1][q])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::Constraints;
    use crate::flatten::chebyshev::{project, MIN_YARN_ANGLE};
    use crate::flatten::face_hessian::{distance_hessian, exact_hessian, Curvature};
    use std::f64::consts::PI;

    const FULL: (f64, f64) = (MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE);

    struct Piece {
        triangles: Vec<[u32; 3]>,
        geometry: FaceGeometry,
        layouts: [AxisLayout; 2],
        uv: Vec<[f64; 2]>,
    }

    /// A 6 × 5 grid on a saddle, flattened to its parameter square sheared and bent: a
    /// residual of a few percent, inside the focal distance of every face.
    fn piece(constraints: &Constraints) -> Piece {
        let (nx, ny) = (6, 5);
        let mesh = crate::generate::grid(nx, ny, |x, y| [x, y, 0.3 * (x * x - y * y)]);
        let triangles = mesh.triangles().to_vec();
        let geometry = FaceGeometry::new(&mesh);
        let referenced = vec![true; mesh.vertex_count()];
        let layouts = [0, 1].map(|a| {
            AxisLayout::new(a, &referenced, constraints, &[], 0).expect("valid constraints")
        });
        let uv = crate::generate::grid_params(nx, ny)
            .iter()
            .map(|p| [p[0] + 0.1 * p[1], p[1] + 0.05 * (3.0 * p[0]).sin()])
            .collect();
        Piece {
            triangles,
            geometry,
            layouts,
            uv,
        }
    }

    /// Per face P(B_t) and its yarn angle, warm-started at `warm` (NaN: cold).
    fn targets_and_alpha(p: &Piece, uv: &[[f64; 2]], warm: &[f64]) -> (Vec<[f64; 4]>, Vec<f64>) {
        p.triangles
            .iter()
            .enumerate()
            .map(|(t, tri)| {
                let b = p.geometry.jacobian(t, tri, uv);
                let pr = project(&b, warm[t], FULL.0, FULL.1);
                (pr.target, pr.alpha)
            })
            .unzip()
    }

    fn cold(p: &Piece) -> Vec<f64> {
        vec![f64::NAN; p.triangles.len()]
    }

    fn system(p: &Piece) -> NewtonSystem {
        NewtonSystem::new(&p.triangles, [&p.layouts[0], &p.layouts[1]], &[]).unwrap()
    }

    fn gradient_at(p: &Piece, sys: &NewtonSystem, uv: &[[f64; 2]], warm: &[f64]) -> Vec<f64> {
        let (targets, _) = targets_and_alpha(p, uv, warm);
        let mut g = vec![0.0; sys.dim()];
        sys.gradient(&p.triangles, &p.geometry, uv, &targets, &mut g);
        g
    }

    /// H x (exact per-face Hessians, μ = 0) equals the central difference of the gradient
    /// along x. The limit is the projection's own accuracy: `face_hessian`'s tests match
    /// its differences to 1e-6 per entry of unit-size Jacobians, and here |G_t x| reaches
    /// about 10 (cells of 1/6), so single faces differ by up to ~1e-5 of the product's
    /// size; a wrong index or a missing term would be of the product's size itself.
    #[test]
    fn hessian_matches_finite_differences_of_the_gradient() {
        let mut constraints = Constraints::new();
        constraints.same_u(&[3, 9]);
        constraints.pin_uv(14, 0.4, 0.4);
        for c in [Constraints::new(), constraints] {
            let p = piece(&c);
            let mut sys = system(&p);
            let (_, alpha) = targets_and_alpha(&p, &p.uv, &cold(&p));
            let hessian = |t: usize| {
                let b = p.geometry.jacobian(t, &p.triangles[t], &p.uv);
                exact_hessian(&b, alpha[t], FULL).expect("inside the focal distance")
            };
            sys.assemble(&p.geometry, hessian, 0.0, &[]);
            let x: Vec<f64> = (0..sys.dim()).map(|i| (i as f64 * 0.83).sin()).collect();
            let mut hx = vec![0.0; sys.dim()];
            sys.apply(&x, &mut hx);
            let h = 1e-5;
            let (mut plus, mut minus) = (p.uv.clone(), p.uv.clone());
            sys.moved(&p.uv, &x, h, &mut plus);
            sys.moved(&p.uv, &x, -h, &mut minus);
            let (gp, gm) = (
                gradient_at(&p, &sys, &plus, &alpha),
                gradient_at(&p, &sys, &minus, &alpha),
            );
            let size = hx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(size > 1e-3, "a product of size {size:e} tests nothing");
            for i in 0..sys.dim() {
                let fd = (gp[i] - gm[i]) / (2.0 * h);
                assert!(
                    (fd - hx[i]).abs() < 2e-5 * size,
                    "unknown {i}: H x {} against {fd}",
                    hx[i]
                );
            }
        }
    }

    /// The damping is μ D with D x = Σ A_t G_tᵀ B_t(x), half the gradient of Σ A_t ‖B_t‖²
    /// (targets zero), the local–global step's matrix.
    #[test]
    fn damping_is_the_local_global_matrix() {
        let p = piece(&Constraints::new());
        let mut sys = system(&p);
        let (_, alpha) = targets_and_alpha(&p, &p.uv, &cold(&p));
        let hessian = |t: usize| {
            let b = p.geometry.jacobian(t, &p.triangles[t], &p.uv);
            distance_hessian(&b, alpha[t], FULL, Curvature::GaussNewton)
        };
        let x: Vec<f64> = (0..sys.dim()).map(|i| (i as f64 * 0.41).cos()).collect();
        let (mut h0, mut h1) = (vec![0.0; sys.dim()], vec![0.0; sys.dim()]);
        sys.assemble(&p.geometry, hessian, 0.0, &[]);
        sys.apply(&x, &mut h0);
        let mu = 0.7;
        sys.assemble(&p.geometry, hessian, mu, &[]);
        sys.apply(&x, &mut h1);
        let mut xuv = vec![[0.0; 2]; p.uv.len()];
        sys.moved(&vec![[0.0; 2]; p.uv.len()], &x, 1.0, &mut xuv);
        let zero = vec![[0.0; 4]; p.triangles.len()];
        let mut dx = vec![0.0; sys.dim()];
        sys.gradient(&p.triangles, &p.geometry, &xuv, &zero, &mut dx);
        for i in 0..sys.dim() {
            let expected = mu * 0.5 * dx[i];
            assert!(
                (h1[i] - h0[i] - expected).abs() < 1e-12 * (1.0 + expected.abs()),
                "unknown {i}"
            );
        }
    }

    /// The solve inverts the assembled matrix; a refactorisation gives the bits of a
    /// fresh system's factorisation; any thread count gives the same bits; an indefinite
    /// assembly (μ < 0) is reported as such.
    #[test]
    fn factor_solve_and_refactor_are_reproducible() {
        let p = piece(&Constraints::new());
        let (_, alpha) = targets_and_alpha(&p, &p.uv, &cold(&p));
        let hessian = |t: usize| {
            let b = p.geometry.jacobian(t, &p.triangles[t], &p.uv);
            distance_hessian(&b, alpha[t], FULL, Curvature::GaussNewton)
        };
        let run = |sys: &mut NewtonSystem, mu: f64| {
            sys.assemble(&p.geometry, hessian, mu, &[]);
            sys.factor().unwrap();
            let mut x = gradient_at(&p, sys, &p.uv, &alpha);
            sys.solve(&mut x).unwrap();
            x
        };
        let mut sys = system(&p);
        let _ = run(&mut sys, 3.0);
        let refactored = run(&mut sys, 0.1);
        let fresh = run(&mut system(&p), 0.1);
        assert!(refactored
            .iter()
            .zip(&fresh)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        for threads in [1, 4] {
            let x = crate::parallel::in_pool(threads, || run(&mut system(&p), 0.1));
            assert!(x
                .iter()
                .zip(&fresh)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
        let g = gradient_at(&p, &sys, &p.uv, &alpha);
        let mut hx = vec![0.0; sys.dim()];
        sys.apply(&fresh, &mut hx);
        let size = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(hx.iter().zip(&g).all(|(a, b)| (a - b).abs() < 1e-10 * size));
        sys.assemble(&p.geometry, hessian, -1.0, &[]);
        assert!(matches!(
            sys.factor(),
            Err(RefactorError::NotPositiveDefinite { .. })
        ));
    }

    /// Extra triplets add into the matrix at their unknowns; a pair outside the upper
    /// triangle is refused.
    #[test]
    fn extra_triplets_add_to_the_matrix() {
        let p = piece(&Constraints::new());
        let layouts = [&p.layouts[0], &p.layouts[1]];
        let bad = NewtonSystem::new(&p.triangles, layouts, &[(3, 2)]);
        assert_eq!(bad.err().unwrap().kind, crate::ErrorKind::InvalidArgument);
        let far = (0, (p.uv.len() - 1) as u32 + 20);
        let extra = [(2, 2), far];
        let mut with = NewtonSystem::new(&p.triangles, layouts, &extra).unwrap();
        let mut without = system(&p);
        let hessian = |_: usize| [[0.0; 4]; 4];
        with.assemble(&p.geometry, hessian, 1.0, &[0.5, 0.25]);
        without.assemble(&p.geometry, hessian, 1.0, &[]);
        let x: Vec<f64> = (0..with.dim()).map(|i| 1.0 + i as f64).collect();
        let (mut a, mut b) = (vec![0.0; with.dim()], vec![0.0; with.dim()]);
        with.apply(&x, &mut a);
        without.apply(&x, &mut b);
        for i in 0..with.dim() {
            let mut expected = b[i];
            if i == 2 {
                expected += 0.5 * x[2];
            }
            if i == far.0 as usize {
                expected += 0.25 * x[far.1 as usize];
            }
            if i == far.1 as usize {
                expected += 0.25 * x[far.0 as usize];
            }
            assert!(
                (a[i] - expected).abs() < 1e-12 * (1.0 + expected.abs()),
                "unknown {i}"
            );
        }
    }
}
