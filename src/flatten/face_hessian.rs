//! Second derivatives of one face's Chebyshev distance, for Newton-type steps.
//!
//! The local–global objective per face is f(B) = ‖B − P(B)‖²_F, P(B) the closest
//! Chebyshev Jacobian (`chebyshev::project`), B the face's 2×2 Jacobian taken as the
//! 4-vector vec(B) = [b00, b01, b10, b11] (the `Mat2` order). Its gradient is 2 (B − P(B))
//! (the envelope theorem: P is a minimiser), and its Hessian is that of a squared distance
//! to a smooth surface (the target set 𝔅 is two-dimensional in the four-dimensional space
//! of Jacobians):
//!
//!   ∇²f = 2 (I − T M⁻¹ Tᵀ),  M = TᵀT − S,  S_ij = ⟨∂²Y/∂q_i∂q_j, B − Y⟩,
//!
//! where Y(q) = R Σ(α) V(φ)ᵀ is 𝔅's parametrisation by the yarn angle α and the rotation
//! angle φ, T = [∂Y/∂α, ∂Y/∂φ] (4 × 2) its tangent vectors at Y = P(B), and S the second
//! fundamental form against the residual. At the shear limit (α pinned at a bound of the
//! allowed range) only φ is free and T is the one column ∂Y/∂φ.
//!
//! Two forms are offered:
//! - [`Curvature::GaussNewton`]: S = 0, so ∇²f ≈ 2N with N the projector onto 𝔅's normal
//!   space at Y: positive semi-definite by construction, and exact in the limit of a zero
//!   residual (Nocedal & Wright, *Numerical Optimization*, 2nd ed., Sec. 10.3: Gauss–Newton
//!   on small-residual problems converges like Newton). It is zero along 𝔅's tangent
//!   directions: moving a face's Jacobian within the Chebyshev set costs nothing, which is
//!   what lets a Newton step travel along the valley of nets that local–global steps creep
//!   along.
//! - [`Curvature::Exact`]: the full Hessian, its negative eigenvalues clamped to zero
//!   (per-element definiteness fix of projected Newton, Teran, Sifakis, Irving & Fedkiw
//!   2005, "Robust quasistatic finite elements and flesh simulation"). Where M is not
//!   safely positive definite (B beyond the focal distance of 𝔅, where P is not smooth) it
//!   falls back to the Gauss–Newton form.
//!
//! The face term of an objective Σ_t w_t ‖B_t(uv) − P(B_t)‖² is then w_t Gᵀ H_t G with G the
//! 4 × 6 map from the face's corner uv to vec(B_t) (`FaceGeometry::grad`).

use super::chebyshev::rt_times;
use crate::linalg::small::sub;
use crate::linalg::Mat2;
use nalgebra::{Matrix4, SymmetricEigen};
use std::f64::consts::FRAC_1_SQRT_2;

/// A symmetric 4 × 4 matrix acting on vec(B) = [b00, b01, b10, b11].
pub type Mat4 = [[f64; 4]; 4];

/// Which second derivative [`distance_hessian`] returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Curvature {
    /// 2N, N the projector onto the target set's normal space (S = 0).
    GaussNewton,
    /// The full Hessian with negative eigenvalues clamped to zero.
    Exact,
}

/// M counts as safely positive definite when its smallest eigenvalue is at least this
/// fraction of TᵀT's: below it M⁻¹ amplifies rounding and the clamped Hessian is noise.
const MIN_CURVATURE_RATIO: f64 = 1e-6;

/// The Hessian of ‖B − P(B)‖² with respect to vec(`b`), positive semi-definite, where
/// `alpha` is the yarn angle of P(B) (`chebyshev::project`'s `alpha` for this `b`) and
/// `range` the allowed yarn angles (α equal to a bound means the shear limit holds it).
/// `alpha` must lie in (0, π).
pub fn distance_hessian(b: &Mat2, alpha: f64, range: (f64, f64), curvature: Curvature) -> Mat4 {
    let frame = TargetFrame::new(b, alpha);
    let at_limit = alpha <= range.0 || alpha >= range.1;
    let tangents: &[Mat2] = if at_limit {
        &frame.tangent[1..]
    } else {
        &frame.tangent
    };
    if curvature == Curvature::Exact {
        if let Some(m) = frame.curvature_matrix(b, at_limit) {
            return clamp_negative(&twice_identity_minus(tangents, &m));
        }
    }
    twice_identity_minus(tangents, &gram(tangents))
}

/// The unclamped Hessian 2 (I − T M⁻¹ Tᵀ), or `None` where M is not safely positive
/// definite (for the finite-difference tests).
#[cfg(test)]
pub(crate) fn exact_hessian(b: &Mat2, alpha: f64, range: (f64, f64)) -> Option<Mat4> {
    let frame = TargetFrame::new(b, alpha);
    let at_limit = alpha <= range.0 || alpha >= range.1;
    let m = frame.curvature_matrix(b, at_limit)?;
    let tangents = if at_limit {
        &frame.tangent[1..]
    } else {
        &frame.tangent[..]
    };
    Some(twice_identity_minus(tangents, &m))
}

/// 𝔅's parametrisation at P(B): the target, its tangents and second derivatives.
struct TargetFrame {
    target: Mat2,
    /// [∂Y/∂α, ∂Y/∂φ].
    tangent: [Mat2; 2],
    /// [∂²Y/∂α², ∂²Y/∂α∂φ, ∂²Y/∂φ²].
    second: [Mat2; 3],
}

impl TargetFrame {
    fn new(b: &Mat2, alpha: f64) -> TargetFrame {
        let (st, ct) = (0.5 * alpha).sin_cos();
        let (tan, cot) = (st / ct, ct / st);
        let (l1, l2) = (FRAC_1_SQRT_2 / ct, FRAC_1_SQRT_2 / st);
        // d/dα of λ1 = 1/(√2 cos(α/2)) and λ2 = 1/(√2 sin(α/2)), first and second.
        let (d1, d2) = (0.5 * l1 * tan, -0.5 * l2 * cot);
        let (dd1, dd2) = (
            0.25 * l1 * (2.0 * tan * tan + 1.0),
            0.25 * l2 * (2.0 * cot * cot + 1.0),
        );
        let (cp, sp) = procrustes_rotation(b, l1, l2);
        TargetFrame {
            target: compose(l1, l2, cp, sp),
            tangent: [compose(d1, d2, cp, sp), compose(l1, l2, -sp, cp)],
            second: [
                compose(dd1, dd2, cp, sp),
                compose(d1, d2, -sp, cp),
                compose(l1, l2, -cp, -sp),
            ],
        }
    }

    /// M = TᵀT − S for the free parameters (both, or φ alone at the shear limit), or
    /// `None` where it is not safely positive definite.
    fn curvature_matrix(&self, b: &Mat2, at_limit: bool) -> Option<Vec<Vec<f64>>> {
        let r = sub(b, &self.target);
        let s = |k: usize| dot(&self.second[k], &r);
        let tangents = if at_limit {
            &self.tangent[1..]
        } else {
            &self.tangent[..]
        };
        let mut m = gram(tangents);
        let reference = smallest_eigenvalue(&m);
        if at_limit {
            m[0][0] -= s(2);
        } else {
            m[0][0] -= s(0);
            m[0][1] -= s(1);
            m[1][0] -= s(1);
            m[1][1] -= s(2);
        }
        (smallest_eigenvalue(&m) >= MIN_CURVATURE_RATIO * reference).then_some(m)
    }
}

/// (cos φ, sin φ) of the Procrustes-optimal V for the singular values (λ1, λ2): the same
/// rotation `chebyshev::target_for` builds its target with.
fn procrustes_rotation(b: &Mat2, l1: f64, l2: f64) -> (f64, f64) {
    let c = rt_times(b);
    let (x, y) = (c[0] * l1 + c[3] * l2, c[1] * l1 - c[2] * l2);
    let r = x.hypot(y);
    if r > 0.0 {
        (x / r, y / r)
    } else {
        (1.0, 0.0)
    }
}

/// R_{π/4} diag(a1, a2) Vᵀ with V the rotation whose first column is (c, s); linear in
/// (a1, a2) and in (c, s), which is how the derivatives reuse it.
fn compose(a1: f64, a2: f64, c: f64, s: f64) -> Mat2 {
    let k = FRAC_1_SQRT_2;
    [
        k * (a1 * c + a2 * s),
        k * (a1 * s - a2 * c),
        k * (a1 * c - a2 * s),
        k * (a1 * s + a2 * c),
    ]
}

fn dot(a: &Mat2, b: &Mat2) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// TᵀT for the columns `tangents` (one or two).
fn gram(tangents: &[Mat2]) -> Vec<Vec<f64>> {
    tangents
        .iter()
        .map(|a| tangents.iter().map(|b| dot(a, b)).collect())
        .collect()
}

/// The smallest eigenvalue of a symmetric 1 × 1 or 2 × 2 matrix.
fn smallest_eigenvalue(m: &[Vec<f64>]) -> f64 {
    if m.len() == 1 {
        return m[0][0];
    }
    let (mean, half_gap) = (0.5 * (m[0][0] + m[1][1]), 0.5 * (m[0][0] - m[1][1]));
    mean - half_gap.hypot(m[0][1])
}

/// 2 (I − T M⁻¹ Tᵀ) for the tangent columns T and an invertible M (1 × 1 or 2 × 2).
fn twice_identity_minus(tangents: &[Mat2], m: &[Vec<f64>]) -> Mat4 {
    let inverse: Vec<Vec<f64>> = if m.len() == 1 {
        vec![vec![1.0 / m[0][0]]]
    } else {
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        vec![
            vec![m[1][1] / det, -m[0][1] / det],
            vec![-m[1][0] / det, m[0][0] / det],
        ]
    };
    let mut h = [[0.0; 4]; 4];
    for (r, row) in h.iter_mut().enumerate() {
        for (c, entry) in row.iter_mut().enumerate() {
            let mut projected = 0.0;
            for (i, ti) in tangents.iter().enumerate() {
                for (j, tj) in tangents.iter().enumerate() {
                    projected += ti[r] * inverse[i][j] * tj[c];
                }
            }
            *entry = 2.0 * (f64::from(u8::from(r == c)) - projected);
        }
    }
    h
}

/// The nearest positive semi-definite matrix: negative eigenvalues set to zero.
fn clamp_negative(h: &Mat4) -> Mat4 {
    let m = Matrix4::from_fn(|r, c| 0.5 * (h[r][c] + h[c][r]));
    let eigen = SymmetricEigen::new(m);
    if eigen.eigenvalues.iter().all(|&l| l >= 0.0) {
        return *h;
    }
    let clamped = eigen.eigenvalues.map(|l| l.max(0.0));
    let q = eigen.eigenvectors;
    let fixed = q * Matrix4::from_diagonal(&clamped) * q.transpose();
    std::array::from_fn(|r| std::array::from_fn(|c| fixed[(r, c)]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flatten::chebyshev::{project, MIN_YARN_ANGLE};
    use std::f64::consts::PI;

    const FULL: (f64, f64) = (MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE);

    /// The local step's gradient 2 (B − P(B)), P warm-started at `warm`.
    fn gradient(b: &Mat2, warm: f64, range: (f64, f64)) -> Mat2 {
        let y = project(b, warm, range.0, range.1).target;
        let r = sub(b, &y);
        [2.0 * r[0], 2.0 * r[1], 2.0 * r[2], 2.0 * r[3]]
    }

    /// Central differences of the gradient: truncation O(h²) and rounding O(ε/h) of
    /// entries of size one, so h = 1e-5 leaves about 1e-10.
    fn finite_difference_hessian(b: &Mat2, warm: f64, range: (f64, f64)) -> Mat4 {
        let h = 1e-5;
        let mut out = [[0.0; 4]; 4];
        for c in 0..4 {
            let (mut plus, mut minus) = (*b, *b);
            plus[c] += h;
            minus[c] -= h;
            let (gp, gm) = (gradient(&plus, warm, range), gradient(&minus, warm, range));
            for r in 0..4 {
                out[r][c] = (gp[r] - gm[r]) / (2.0 * h);
            }
        }
        out
    }

    fn max_abs_difference(a: &Mat4, b: &Mat4) -> f64 {
        (0..16)
            .map(|k| (a[k / 4][k % 4] - b[k / 4][k % 4]).abs())
            .fold(0.0, f64::max)
    }

    /// Jacobians at residuals from 1e-3 to about 0.3 of their size, sheared and rotated.
    fn samples() -> Vec<Mat2> {
        vec![
            [0.9, 0.1, -0.2, 1.1],
            [0.75, 0.3, 0.05, 0.8],
            [1.3, -0.4, 0.2, 0.9],
            [0.2, 1.0, -1.05, 0.1],
            [0.72, 0.71, -0.70, 0.715],
        ]
    }

    /// The exact form matches the gradient's finite differences to the differences' own
    /// accuracy (1e-6 leaves a wide margin over their 1e-10 and is far below the curvature
    /// terms, which are of the residual's size, 1e-3 to 0.3).
    #[test]
    fn exact_hessian_matches_finite_differences() {
        for b in samples() {
            let p = project(&b, f64::NAN, FULL.0, FULL.1);
            let exact = exact_hessian(&b, p.alpha, FULL).expect("inside the focal distance");
            let fd = finite_difference_hessian(&b, p.alpha, FULL);
            let err = max_abs_difference(&exact, &fd);
            assert!(err < 1e-6, "{b:?}: |H − H_fd| = {err:e}");
        }
    }

    /// With the shear limit holding α, only φ moves P(B): the one-parameter formula is the
    /// Hessian then.
    #[test]
    fn exact_hessian_at_the_shear_limit() {
        let range = (80f64.to_radians(), 100f64.to_radians());
        // A yarn angle of about 57°, far outside the allowed 80°–100°.
        let y = crate::flatten::chebyshev::target_for(&[0.8, 0.3, -0.4, 0.9], 1.0);
        let b = [y[0] + 0.01, y[1] - 0.02, y[2] + 0.015, y[3]];
        let p = project(&b, f64::NAN, range.0, range.1);
        assert!(p.alpha == range.0 || p.alpha == range.1, "α {}", p.alpha);
        let exact = exact_hessian(&b, p.alpha, range).expect("inside the focal distance");
        let fd = finite_difference_hessian(&b, p.alpha, range);
        let err = max_abs_difference(&exact, &fd);
        assert!(err < 1e-6, "|H − H_fd| = {err:e}");
    }

    /// On the target set (zero residual) both forms are 2N: twice a rank-2 projector, zero
    /// on the tangents, eigenvalue 2 on the normals.
    #[test]
    fn on_the_target_set_both_forms_are_the_normal_projector() {
        for alpha in [0.6, PI / 2.0, 2.2] {
            let y = crate::flatten::chebyshev::target_for(&[0.8, 0.3, -0.4, 0.9], alpha);
            let frame = TargetFrame::new(&y, alpha);
            for curvature in [Curvature::GaussNewton, Curvature::Exact] {
                let h = distance_hessian(&y, alpha, FULL, curvature);
                for t in &frame.tangent {
                    let ht: Vec<f64> = (0..4).map(|r| dot(&h[r], t)).collect();
                    let size = dot(t, t).sqrt();
                    assert!(ht.iter().all(|x| x.abs() < 1e-12 * size), "{ht:?}");
                }
                let trace: f64 = (0..4).map(|k| h[k][k]).sum();
                assert!((trace - 4.0).abs() < 1e-12, "trace {trace}");
            }
        }
    }

    /// Far from 𝔅 the exact Hessian can be indefinite; the returned one never is, and it
    /// equals the exact one wherever that is already semi-definite.
    #[test]
    fn returned_hessians_are_positive_semi_definite() {
        let mut indefinite = 0;
        for k in 0..200 {
            let t = k as f64;
            let b = [
                (0.37 * t).sin() * 1.5,
                (0.91 * t).cos(),
                (1.3 * t).sin() * 0.7,
                (0.53 * t).cos() * 1.2 + 0.3,
            ];
            let p = project(&b, f64::NAN, FULL.0, FULL.1);
            let h = distance_hessian(&b, p.alpha, FULL, Curvature::Exact);
            let eigen = SymmetricEigen::new(Matrix4::from_fn(|r, c| h[r][c]));
            assert!(eigen.eigenvalues.iter().all(|&l| l > -1e-12), "{b:?}");
            if let Some(raw) = exact_hessian(&b, p.alpha, FULL) {
                let raw_eigen = SymmetricEigen::new(Matrix4::from_fn(|r, c| raw[r][c]));
                if raw_eigen.eigenvalues.iter().all(|&l| l >= 0.0) {
                    assert!(max_abs_difference(&h, &raw) < 1e-12);
                } else {
                    indefinite += 1;
                }
            }
        }
        assert!(
            indefinite > 0,
            "the samples should reach an indefinite case"
        );
    }
}
