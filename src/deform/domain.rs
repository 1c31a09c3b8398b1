//! The uv domain of a deformation: per-face gradient operators taken from per-corner uv.
//!
//! Input: a mesh (`#V by 3` positions, `#F by 3` triangles) and a uv per face corner
//! (`#F` entries of 3 uv pairs, corner k of face t in `corner_uv[t][k]`). A per-vertex uv
//! (`#V by 2`) is the special case where all corners of a vertex agree; a mesh cut open only
//! for its uv (OBJ `f v/vt`, a seam vertex having two `vt`) gives different uv to the corners
//! of one vertex. The unknowns stay one 3D position per original vertex, so seam vertices are
//! welded by construction: only the gradients come from the per-corner uv.
//!
//! Per face t with uv corners w0, w1, w2 and signed uv area A (≠ 0), the hat function of
//! corner k has the uv gradient ∇φ_k = (−(b_v − a_v), b_u − a_u) / (2A), a = w_{k+1},
//! b = w_{k+2} (valid for either orientation). J_t = ∂x/∂(u, v) = Σ_k x_k ∇φ_kᵀ (3×2), stored
//! as its two columns. Weights are |A| (the uv area A^uv_t).
//! Preconditions checked by [`UvDomain::new`]: one corner uv triple per face, finite values,
//! no face with zero uv area (the error names the face).

use crate::error::{Error, Result};
use crate::mesh::Mesh;

/// A 3×2 Jacobian as its two columns: `j[0]` = ∂x/∂u (warp), `j[1]` = ∂x/∂v (weft).
pub type Jacobian = [[f64; 3]; 2];

/// Per-face uv gradients and areas, per-vertex lumped uv areas.
#[derive(Debug, Clone)]
pub struct UvDomain {
    /// `grad[t][k]` = ∇φ_k in uv coordinates, corner k of face t.
    pub grad: Vec<[[f64; 2]; 3]>,
    /// |uv area| of each face.
    pub area: Vec<f64>,
    /// Σ area.
    pub total_area: f64,
    /// Lumped uv area per vertex (a third of each adjacent face), `#V` entries.
    pub lumped_area: Vec<f64>,
}

impl UvDomain {
    /// Builds the domain; refuses a wrong number of faces, non-finite uv or a face of zero
    /// uv area.
    pub fn new(mesh: &Mesh, corner_uv: &[[[f64; 2]; 3]]) -> Result<UvDomain> {
        let tris = mesh.triangles();
        if corner_uv.len() != tris.len() {
            return Err(Error::invalid_argument(format!(
                "corner uv has {} faces, the mesh has {}",
                corner_uv.len(),
                tris.len()
            )));
        }
        let mut grad = Vec::with_capacity(tris.len());
        let mut area = Vec::with_capacity(tris.len());
        let mut lumped_area = vec![0.0; mesh.vertex_count()];
        for (t, (w, tri)) in corner_uv.iter().zip(tris).enumerate() {
            if w.iter().flatten().any(|c| !c.is_finite()) {
                return Err(
                    Error::invalid_argument(format!("the uv of face {t} is not finite"))
                        .at_face(t as u32),
                );
            }
            let twice = (w[1][0] - w[0][0]) * (w[2][1] - w[0][1])
                - (w[1][1] - w[0][1]) * (w[2][0] - w[0][0]);
            if twice == 0.0 || !twice.is_finite() {
                return Err(Error::invalid_argument(format!(
                    "face {t} has zero area in uv: the uv does not define its yarn directions"
                ))
                .at_face(t as u32));
            }
            let mut g = [[0.0; 2]; 3];
            for (k, gk) in g.iter_mut().enumerate() {
                let a = w[(k + 1) % 3];
                let b = w[(k + 2) % 3];
                *gk = [-(b[1] - a[1]) / twice, (b[0] - a[0]) / twice];
            }
            let a = 0.5 * twice.abs();
            for &v in tri {
                lumped_area[v as usize] += a / 3.0;
            }
            grad.push(g);
            area.push(a);
        }
        let total_area = crate::linalg::deterministic_sum(area.len(), |i| area[i]);
        Ok(UvDomain {
            grad,
            area,
            total_area,
            lumped_area,
        })
    }

    /// J_t(x) for face `t` with corners `tri`, positions `x` (`#V by 3`).
    #[inline]
    pub fn jacobian(&self, t: usize, tri: &[u32; 3], x: &[[f64; 3]]) -> Jacobian {
        let g = &self.grad[t];
        let mut j = [[0.0; 3]; 2];
        for k in 0..3 {
            let p = x[tri[k] as usize];
            for c in 0..3 {
                j[0][c] += p[c] * g[k][0];
                j[1][c] += p[c] * g[k][1];
            }
        }
        j
    }

    /// Upper-triangle triplets (row <= col) of the uv-domain cotangent Laplacian
    /// L = Σ_t A_t G_tᵀ G_t over the original vertex indices (duplicates not summed).
    pub fn laplacian_triplets(&self, triangles: &[[u32; 3]]) -> Vec<(u32, u32, f64)> {
        let mut out = Vec::with_capacity(triangles.len() * 6);
        for (t, tri) in triangles.iter().enumerate() {
            let (a, g) = (self.area[t], &self.grad[t]);
            for i in 0..3 {
                for j in i..3 {
                    let v = a * (g[i][0] * g[j][0] + g[i][1] * g[j][1]);
                    let (r, c) = (tri[i].min(tri[j]), tri[i].max(tri[j]));
                    // Two corners of one vertex (a repeated corner) would be a diagonal
                    // entry counted once; validation refuses such faces.
                    out.push((r, c, if r == c && i != j { 2.0 * v } else { v }));
                }
            }
        }
        out
    }
}

/// The per-corner uv of a per-vertex uv (`#V by 2`); refuses a wrong row count.
pub fn corner_uv_from_vertex_uv(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<Vec<[[f64; 2]; 3]>> {
    if uv.len() != mesh.vertex_count() {
        return Err(Error::invalid_argument(format!(
            "uv has {} rows, the mesh has {} vertices",
            uv.len(),
            mesh.vertex_count()
        )));
    }
    Ok(mesh
        .triangles()
        .iter()
        .map(|t| t.map(|v| uv[v as usize]))
        .collect())
}
