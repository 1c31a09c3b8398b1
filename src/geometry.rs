//! Per-face geometry of a mesh: areas, local orthonormal frames and the gradient operator,
//! and the cotangent Laplacian built from it.
//!
//! For face t with corners p0, p1, p2 the frame is t1 = (p1 - p0)/|p1 - p0|, n the unit
//! normal, t2 = n × t1; the corners then have 2-D coordinates q0 = (0, 0), q1 = (|e01|, 0),
//! q2 = (e02·t1, e02·t2) with positive y. The gradient of a piecewise-linear function f in
//! that frame is `Σ_k grad[k] f_k`, so the flattening Jacobian is B = [∇u; ∇v] (2x2).
//! Precondition: faces have non-zero area (validation refuses the others).

use crate::linalg::Mat2;
use crate::mesh::Mesh;
use crate::parallel::prelude::*;

/// Per-face data, `#F` entries each.
#[derive(Debug, Clone)]
pub struct FaceGeometry {
    /// 3-D area of each face.
    pub area: Vec<f64>,
    /// Gradient operator per face: `grad[t][k]` is ∇φ_k (in t's local frame) of the hat
    /// function of corner k.
    pub grad: Vec<[[f64; 2]; 3]>,
    /// Local 2-D corner coordinates per face (q0, q1, q2 above).
    pub local: Vec<[[f64; 2]; 3]>,
    /// Sum of the face areas.
    pub total_area: f64,
}

impl FaceGeometry {
    pub fn new(mesh: &Mesh) -> FaceGeometry {
        crate::parallel::install(|| FaceGeometry::compute(mesh))
    }

    fn compute(mesh: &Mesh) -> FaceGeometry {
        let p = mesh.positions();
        let per_face: Vec<FaceFrame> = mesh
            .triangles()
            .par_iter()
            .map(|t| face_frame(p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]))
            .collect();
        let area: Vec<f64> = per_face.par_iter().map(|f| f.0).collect();
        let total_area = crate::linalg::deterministic_sum(area.len(), |i| area[i]);
        FaceGeometry {
            grad: per_face.par_iter().map(|f| f.1).collect(),
            local: per_face.par_iter().map(|f| f.2).collect(),
            area,
            total_area,
        }
    }

    pub fn face_count(&self) -> usize {
        self.area.len()
    }

    /// The Jacobian B_t = [∇u; ∇v] of the flattening `uv` on face `t`.
    #[inline]
    pub fn jacobian(&self, t: usize, tri: &[u32; 3], uv: &[[f64; 2]]) -> Mat2 {
        let g = &self.grad[t];
        let mut b = [0.0; 4];
        for k in 0..3 {
            let w = uv[tri[k] as usize];
            b[0] += w[0] * g[k][0];
            b[1] += w[0] * g[k][1];
            b[2] += w[1] * g[k][0];
            b[3] += w[1] * g[k][1];
        }
        b
    }
}

/// (area, gradient operator, local corner coordinates) of one face.
type FaceFrame = (f64, [[f64; 2]; 3], [[f64; 2]; 3]);

fn face_frame(p0: [f64; 3], p1: [f64; 3], p2: [f64; 3]) -> FaceFrame {
    let e1 = sub3(p1, p0);
    let e2 = sub3(p2, p0);
    let l1 = norm3(e1);
    let t1 = scale3(e1, 1.0 / l1);
    let x2 = dot3(e2, t1);
    // Height of p2 over the line p0p1: |e1 × e2| / |e1|, exact up to rounding.
    let y2 = norm3(cross3(e1, e2)) / l1;
    let q = [[0.0, 0.0], [l1, 0.0], [x2, y2]];
    let twice_area = l1 * y2;
    let mut grad = [[0.0; 2]; 3];
    for k in 0..3 {
        // ∇φ_k = n × (q_{k+2} - q_{k+1}) / (2A), the opposite edge turned by +90°.
        let a = q[(k + 1) % 3];
        let b = q[(k + 2) % 3];
        grad[k] = [-(b[1] - a[1]) / twice_area, (b[0] - a[0]) / twice_area];
    }
    (0.5 * twice_area, grad, q)
}

pub(crate) fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// Euclidean norm that neither underflows nor overflows in the squares: a mesh at 1e-100 or
/// 1e100 scale (cross products of 1e-200 or 1e200) measures as exactly as one at 1.
pub(crate) fn norm3(a: [f64; 3]) -> f64 {
    let d = dot3(a, a);
    if d.is_normal() && d < 1e300 {
        return d.sqrt();
    }
    let m = a[0].abs().max(a[1].abs()).max(a[2].abs());
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    let b = scale3(a, 1.0 / m);
    m * dot3(b, b).sqrt()
}
pub(crate) fn scale3(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Signed area of the uv triangle of `tri`.
pub fn uv_signed_area(tri: &[u32; 3], uv: &[[f64; 2]]) -> f64 {
    let a = uv[tri[0] as usize];
    let b = uv[tri[1] as usize];
    let c = uv[tri[2] as usize];
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_reproduces_linear_functions() {
        let p = [[0.3, -1.0, 0.2], [1.7, 0.1, 0.9], [-0.4, 1.2, 1.5]];
        let (area, grad, q) = face_frame(p[0], p[1], p[2]);
        let expected = 0.5 * norm3(cross3(sub3(p[1], p[0]), sub3(p[2], p[0])));
        assert!((area - expected).abs() < 1e-14);
        // f = 2x - 3y + 1 in the local frame has gradient (2, -3).
        let f: Vec<f64> = q.iter().map(|c| 2.0 * c[0] - 3.0 * c[1] + 1.0).collect();
        let gx: f64 = (0..3).map(|k| grad[k][0] * f[k]).sum();
        let gy: f64 = (0..3).map(|k| grad[k][1] * f[k]).sum();
        assert!((gx - 2.0).abs() < 1e-13 && (gy + 3.0).abs() < 1e-13);
    }
}
