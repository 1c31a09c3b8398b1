//! Quality of a flattening as a Chebyshev net (paper Eq. 12) and the fabric quantities a
//! cutting room reads from it.
//!
//! Per face, J = B⁻¹ maps the u (warp) and v (weft) axes onto the surface: its columns J1,
//! J2 are the yarn directions, ‖J1‖ and ‖J2‖ the yarn stretch (1 = no stretch), the angle
//! between them the yarn angle α, |90° − α| the shear angle, and the Chebyshev error is
//! D² = (‖J1‖ − 1)² + (‖J2‖ − 1)². A face whose uv triangle is inverted or collapsed
//! (det B ≤ 0) counts as flipped; a collapsed face has infinite error.

use crate::geometry::FaceGeometry;
use crate::linalg::{deterministic_sum, small, Mat2};
use crate::mesh::Mesh;
use crate::parallel::prelude::*;

/// Fabric measures of one face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceMetrics {
    /// Chebyshev error D² (Eq. 12).
    pub error: f64,
    /// ‖J1‖: length on the surface of a unit step along u (warp stretch).
    pub stretch_u: f64,
    /// ‖J2‖: length on the surface of a unit step along v (weft stretch).
    pub stretch_v: f64,
    /// Angle between the warp and weft yarns on the surface, radians in (0, π).
    pub yarn_angle: f64,
    /// True when the uv triangle is inverted or collapsed.
    pub flipped: bool,
}

impl FaceMetrics {
    /// Shear angle |π/2 − α| in degrees.
    pub fn shear_deg(&self) -> f64 {
        (std::f64::consts::FRAC_PI_2 - self.yarn_angle)
            .abs()
            .to_degrees()
    }

    /// Measures a face from its flattening Jacobian B.
    pub fn from_jacobian(b: &Mat2) -> FaceMetrics {
        let det = small::det(b);
        let flipped = det.is_nan() || det <= 0.0;
        let Some(j) = small::inverse(b) else {
            return FaceMetrics {
                error: f64::INFINITY,
                stretch_u: f64::INFINITY,
                stretch_v: f64::INFINITY,
                yarn_angle: 0.0,
                flipped: true,
            };
        };
        let (c1, c2) = ([j[0], j[2]], [j[1], j[3]]);
        let n1 = c1[0].hypot(c1[1]);
        let n2 = c2[0].hypot(c2[1]);
        let cross = c1[0] * c2[1] - c1[1] * c2[0];
        let dot = c1[0] * c2[0] + c1[1] * c2[1];
        FaceMetrics {
            error: (n1 - 1.0).powi(2) + (n2 - 1.0).powi(2),
            stretch_u: n1,
            stretch_v: n2,
            yarn_angle: cross.abs().atan2(dot),
            flipped,
        }
    }
}

/// Summary over a mesh (areas are 3-D areas).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ErrorSummary {
    /// Σ A_t D²_t.
    pub error_sum: f64,
    /// Σ A_t D²_t / Σ A_t — the paper's "avg".
    pub error_avg: f64,
    /// Smallest per-face D².
    pub face_min: f64,
    /// Largest per-face D².
    pub face_max: f64,
    /// Faces with det B ≤ 0.
    pub flipped: u32,
    /// The lowest-numbered face with det B ≤ 0, if any.
    pub first_flipped: Option<u32>,
    /// Largest shear angle |90° − α| over the faces that are not flipped, degrees.
    pub max_shear_deg: f64,
    /// Pairs of outline edges that cross or touch in uv (see [`crate::outline`]): the
    /// piece overlaps itself in the plane. Filled by `Solver::error`; 0 from [`summarize`].
    pub overlaps: u32,
    /// The first such pair, each edge as its two vertex indices (see
    /// [`crate::outline::Overlaps::first`]).
    pub first_overlap: Option<[[u32; 2]; 2]>,
}

/// Per-face metrics of the flattening `uv` (`#V by 2`).
pub fn face_metrics(mesh: &Mesh, geometry: &FaceGeometry, uv: &[[f64; 2]]) -> Vec<FaceMetrics> {
    crate::parallel::install(|| {
        mesh.triangles()
            .par_iter()
            .enumerate()
            .map(|(t, tri)| FaceMetrics::from_jacobian(&geometry.jacobian(t, tri, uv)))
            .collect()
    })
}

/// The summary of per-face metrics.
pub fn summarize(geometry: &FaceGeometry, faces: &[FaceMetrics]) -> ErrorSummary {
    let error_sum = deterministic_sum(faces.len(), |t| geometry.area[t] * faces[t].error);
    let mut s = ErrorSummary {
        error_sum,
        error_avg: error_sum / geometry.total_area,
        face_min: f64::INFINITY,
        face_max: 0.0,
        flipped: 0,
        first_flipped: None,
        max_shear_deg: 0.0,
        overlaps: 0,
        first_overlap: None,
    };
    for (t, f) in faces.iter().enumerate() {
        s.face_min = s.face_min.min(f.error);
        s.face_max = s.face_max.max(f.error);
        s.flipped += f.flipped as u32;
        if f.flipped && s.first_flipped.is_none() {
            s.first_flipped = Some(t as u32);
        }
        if !f.flipped {
            s.max_shear_deg = s.max_shear_deg.max(f.shear_deg());
        }
    }
    if faces.is_empty() {
        s.face_min = 0.0;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sheared_unit_rhombus_has_zero_error_and_its_shear() {
        // J with unit columns at 60°: B = J⁻¹.
        let a = 60f64.to_radians();
        let j = [1.0, a.cos(), 0.0, a.sin()];
        let b = small::inverse(&j).unwrap();
        let m = FaceMetrics::from_jacobian(&b);
        assert!(m.error < 1e-28);
        assert!((m.shear_deg() - 30.0).abs() < 1e-12);
        assert!(!m.flipped);
    }

    #[test]
    fn stretch_is_measured_along_each_yarn() {
        let m = FaceMetrics::from_jacobian(&[0.5, 0.0, 0.0, 1.0]); // u shrunk by 2 on the surface
        assert!((m.stretch_u - 2.0).abs() < 1e-15 && (m.stretch_v - 1.0).abs() < 1e-15);
        assert!((m.error - 1.0).abs() < 1e-15);
        assert!(FaceMetrics::from_jacobian(&[1.0, 0.0, 0.0, -1.0]).flipped);
    }
}
