//! Whether a factored system still resolves its solution in double precision.
//!
//! A Cholesky solve is backward stable: the computed solution solves a system whose matrix
//! differs from the assembled one by a few ε‖A‖ (and the assembled matrix is itself only
//! ε-accurate per entry), so its relative forward error is up to about κ(A)·ε in the
//! direction of the smallest eigenvalue. On a strip 1e7 times longer than it is wide, or
//! with sliver faces whose cotangent weights span ten orders of magnitude, that direction
//! (the strip bending or kinking in the plane, which the energies barely penalise) is
//! rounding noise: LSCM returns a kinked, folded strip, and the iterations, which move that
//! direction by about its own tiny eigenvalue per step, stall there while the stop rule
//! sees no change.
//!
//! The solver bounds κ after every factorisation with one extra solve and refuses with
//! [`ErrorKind::IllConditioned`] from [`MAX_CONDITION`] = 0.1/ε ≈ 4.5e14 on: from there
//! the softest component of the solution is not guaranteed one correct digit. Measured:
//! ordinary meshes stay far below (irregular 1M-face sheet: LSCM 2.5e11, global step
//! 1.6e7; LSCM's κ grows like the face count squared, the global step's like the face
//! count, so the margin holds to tens of millions of faces), the thin strips that came out
//! folded reach 7e15 and more, or a pivot that is not positive. The bound is a lower bound
//! of κ₂ (λ_max ≥ the largest diagonal entry; ‖A⁻¹‖₂ ≥ ‖A⁻¹p‖/‖p‖ for the probe p = 1,
//! whose response is a smooth field that overlaps the softest modes of these
//! Laplacian-like systems), so a system is refused on evidence only. A pivot that is not
//! positive, although the systems of a validated (connected, pinned) mesh are positive
//! definite in exact arithmetic, is the same failure past any estimate.

use crate::error::{Error, ErrorKind, Result};
use crate::geometry::FaceGeometry;
use crate::linalg::{Scalar, SparseCholesky, UpperCsc};
use faer::c64;

/// Condition numbers from which a system is refused: its solution's softest component
/// would not keep one correct digit (see the module doc).
pub const MAX_CONDITION: f64 = 0.1 / f64::EPSILON;

/// The entries the estimate needs of a scalar type.
pub trait Entry: Scalar {
    fn one() -> Self;
    /// Squared modulus.
    fn norm_sq(&self) -> f64;
    /// Real part (the diagonal of a Hermitian matrix is real).
    fn real(&self) -> f64;
}

impl Entry for f64 {
    fn one() -> Self {
        1.0
    }
    fn norm_sq(&self) -> f64 {
        self * self
    }
    fn real(&self) -> f64 {
        *self
    }
}

impl Entry for c64 {
    fn one() -> Self {
        c64::new(1.0, 0.0)
    }
    fn norm_sq(&self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    fn real(&self) -> f64 {
        self.re
    }
}

/// The largest diagonal entry of a symmetric (Hermitian) matrix given by its upper
/// triangle: a lower bound of its largest eigenvalue. Read before the matrix is dropped.
pub fn largest_diagonal<T: Entry>(matrix: &UpperCsc<T>) -> f64 {
    let mut best = 0.0f64;
    for c in 0..matrix.n {
        for k in matrix.col_ptr[c] as usize..matrix.col_ptr[c + 1] as usize {
            if matrix.row_idx[k] as usize == c {
                best = best.max(matrix.values[k].real());
            }
        }
    }
    best
}

/// A lower bound of κ₂ of the factored matrix (`largest_diagonal` of it given): one solve
/// with the all-ones probe. Infinite when that solve is not finite.
pub fn condition_lower_bound<T: Entry>(chol: &mut SparseCholesky<T>, largest_diagonal: f64) -> f64 {
    let n = chol.dim();
    let mut z = vec![T::one(); n];
    if chol.solve_in_place(&mut z, 1).is_err() {
        return f64::INFINITY;
    }
    let norm = z.iter().map(|x| x.norm_sq()).sum::<f64>().sqrt();
    largest_diagonal * norm / (n as f64).sqrt()
}

/// Refuses a system whose condition number bound reaches [`MAX_CONDITION`].
pub fn check_condition(kappa: f64, system: &str, geometry: &FaceGeometry) -> Result<()> {
    if kappa < MAX_CONDITION {
        return Ok(());
    }
    let how = format!(
        "has a condition number of at least {kappa:.1e} (the limit is {MAX_CONDITION:.1e} = \
         0.1/ε)"
    );
    Err(ill_conditioned(system, &how, geometry))
}

/// Maps a factorisation that met a non-positive pivot onto [`ErrorKind::IllConditioned`]:
/// the systems are positive definite in exact arithmetic for every validated mesh, so
/// such a pivot is rounding. Other failures pass through.
pub fn factor_failure(e: Error, system: &str, geometry: &FaceGeometry) -> Error {
    if e.kind == ErrorKind::SolveFailed && e.message.contains("not positive definite") {
        ill_conditioned(
            system,
            "is not positive definite in double precision (a pivot rounded to zero or \
             below)",
            geometry,
        )
    } else {
        e
    }
}

fn ill_conditioned(system: &str, how: &str, geometry: &FaceGeometry) -> Error {
    let (face, aspect) = worst_face(geometry);
    Error::new(
        ErrorKind::IllConditioned,
        format!(
            "the mesh is too ill-conditioned to flatten in double precision: the {system} \
             {how}; the worst face is face {face}, whose longest edge is {aspect:.1e} times \
             its height (a piece far longer than it is wide, or sliver faces, cause this; \
             remesh with better-shaped faces)"
        ),
    )
    .at_face(face as u32)
}

/// The face with the largest ratio of its longest edge to the height onto it, and that
/// ratio (√3/2 for an equilateral face).
pub fn worst_face(geometry: &FaceGeometry) -> (usize, f64) {
    let mut worst = (0, 0.0);
    for (t, q) in geometry.local.iter().enumerate() {
        let sq = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
        let longest = sq(q[0], q[1]).max(sq(q[1], q[2])).max(sq(q[2], q[0]));
        let ratio = longest / (2.0 * geometry.area[t]);
        if ratio > worst.1 {
            worst = (t, ratio);
        }
    }
    worst
}
