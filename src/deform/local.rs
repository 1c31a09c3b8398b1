//! The local step of the deformation (paper Sec. 5.3, Eq. 14): per face, the Chebyshev
//! target C_t (the two columns of J_t normalised) and, for the shear regulariser, the
//! nearest 3×2 matrix with orthonormal columns R_t.
//!
//! Shapes: Jacobians are 3×2, stored as two columns ([`Jacobian`]). For fixed J both
//! projections are exact minimisers of their term (‖J − C‖² over unit-column C, ‖J − R‖²
//! over orthonormal-column R), which makes the local–global objective non-increasing.
//! The two terms combine into one target: ‖J − C‖² + w_s ‖J − R‖²
//! = (1 + w_s) ‖J − (C + w_s R)/(1 + w_s)‖² + const, so the global step solves with the
//! matrix (1 + w_s) L and the right-hand side of C + w_s R.

use super::domain::{Jacobian, UvDomain};
use crate::geometry::{cross3, dot3, norm3, scale3, sub3};
use crate::linalg::CHUNK;
use crate::parallel::prelude::*;

/// Unit vector along `a`, or `fallback` when `a` is zero / not finite.
fn unit_or(a: [f64; 3], fallback: [f64; 3]) -> [f64; 3] {
    let n = norm3(a);
    if n > 0.0 && n.is_finite() {
        scale3(a, 1.0 / n)
    } else {
        fallback
    }
}

/// C = J with both columns normalised (a zero column becomes the matching axis).
pub fn normalize_columns(j: &Jacobian) -> Jacobian {
    [
        unit_or(j[0], [1.0, 0.0, 0.0]),
        unit_or(j[1], [0.0, 1.0, 0.0]),
    ]
}

/// The 3×2 matrix with orthonormal columns nearest to J in the Frobenius norm: the polar
/// factor J (JᵀJ)^{-1/2}; for rank-deficient J, an orthonormal completion of its first
/// non-zero column.
pub fn nearest_orthonormal(j: &Jacobian) -> Jacobian {
    let (a, b, d) = (dot3(j[0], j[0]), dot3(j[0], j[1]), dot3(j[1], j[1]));
    let det = a * d - b * b;
    let tr = a + d;
    if det > 1e-24 * tr * tr && det.is_finite() {
        // sqrt(S) = (S + √det I) / √(tr + 2√det) for the 2×2 SPD S = JᵀJ.
        let s = det.sqrt();
        let k = 1.0 / (tr + 2.0 * s).sqrt();
        let (p, q, r) = ((a + s) * k, b * k, (d + s) * k);
        let dq = p * r - q * q;
        let (ip, iq, ir) = (r / dq, -q / dq, p / dq);
        let col = |c0: f64, c1: f64| {
            [
                j[0][0] * c0 + j[1][0] * c1,
                j[0][1] * c0 + j[1][1] * c1,
                j[0][2] * c0 + j[1][2] * c1,
            ]
        };
        return [col(ip, iq), col(iq, ir)];
    }
    // Rank ≤ 1: keep the longer column's direction, complete orthogonally.
    let (first, swap) = if a >= d { (j[0], false) } else { (j[1], true) };
    let e1 = unit_or(first, [1.0, 0.0, 0.0]);
    let other = if swap { j[0] } else { j[1] };
    let mut e2 = sub3(other, scale3(e1, dot3(other, e1)));
    if norm3(e2) <= 1e-12 * norm3(first).max(1e-300) {
        let axis = if e1[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        e2 = cross3(e1, axis);
    }
    let e2 = unit_or(e2, [0.0, 0.0, 1.0]);
    if swap {
        [e2, e1]
    } else {
        [e1, e2]
    }
}

fn dist_sq(a: &Jacobian, b: &Jacobian) -> f64 {
    let d0 = sub3(a[0], b[0]);
    let d1 = sub3(a[1], b[1]);
    dot3(d0, d0) + dot3(d1, d1)
}

/// Runs the local step on positions `x` (`#V by 3`): writes the combined target
/// (C + w_s R)/(1 + w_s) of every face into `targets` (`#F` entries) and the face's term
/// ‖J − C‖² + w_s ‖J − R‖² (not yet area-weighted) into `face_energy`.
pub fn local_step(
    domain: &UvDomain,
    triangles: &[[u32; 3]],
    x: &[[f64; 3]],
    shear_weight: f64,
    targets: &mut [Jacobian],
    face_energy: &mut [f64],
) {
    let inv = 1.0 / (1.0 + shear_weight);
    crate::parallel::install(|| {
        targets
            .par_chunks_mut(CHUNK)
            .zip(face_energy.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, (targets, energies))| {
                for (i, (target, energy)) in targets.iter_mut().zip(energies).enumerate() {
                    let t = c * CHUNK + i;
                    let j = domain.jacobian(t, &triangles[t], x);
                    let cheb = normalize_columns(&j);
                    let mut e = dist_sq(&j, &cheb);
                    if shear_weight > 0.0 {
                        let r = nearest_orthonormal(&j);
                        e += shear_weight * dist_sq(&j, &r);
                        for k in 0..2 {
                            for d in 0..3 {
                                target[k][d] = (cheb[k][d] + shear_weight * r[k][d]) * inv;
                            }
                        }
                    } else {
                        *target = cheb;
                    }
                    *energy = e;
                }
            })
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_factor_has_orthonormal_columns_and_is_nearest() {
        let j: Jacobian = [[1.3, 0.2, -0.4], [0.5, 0.9, 0.1]];
        let r = nearest_orthonormal(&j);
        assert!((dot3(r[0], r[0]) - 1.0).abs() < 1e-14);
        assert!((dot3(r[1], r[1]) - 1.0).abs() < 1e-14);
        assert!(dot3(r[0], r[1]).abs() < 1e-14);
        // No small rotation of R within span(J) gets closer.
        let best = dist_sq(&j, &r);
        for k in 1..20 {
            let a = 0.01 * k as f64 - 0.1;
            let (s, c) = a.sin_cos();
            let q = [
                sub3(scale3(r[0], c), scale3(r[1], -s)),
                sub3(scale3(r[1], c), scale3(r[0], s)),
            ];
            assert!(dist_sq(&j, &q) >= best - 1e-14);
        }
    }

    #[test]
    fn rank_deficient_jacobian_gets_an_orthonormal_completion() {
        let j: Jacobian = [[2.0, 0.0, 0.0], [4.0, 0.0, 0.0]];
        let r = nearest_orthonormal(&j);
        assert!((norm3(r[0]) - 1.0).abs() < 1e-14 && (norm3(r[1]) - 1.0).abs() < 1e-14);
        assert!(dot3(r[0], r[1]).abs() < 1e-14);
    }
}
