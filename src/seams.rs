//! Results of a cut mesh on the original: the seam report and the OBJ write-back.
//!
//! Inputs: a [`CutMesh`] and a flattening `uv` of its cut mesh (`#V_cut by 2`, e.g.
//! `Solver::uv()` of a solver built on `cut.mesh()`). Errors: a uv of the wrong length or
//! with non-finite values is `InvalidArgument` naming the vertex; a failed write is `Io`.
//!
//! **Seam report** ([`seam_report`]): sewn seams must match, so per seam it gives the 3D
//! length and the uv lengths of both sides (left / right as in [`crate::mesh::SeamEdge`])
//! and their difference `left − right`. For a developable surface flattened without stretch
//! both sides equal the 3D length.
//!
//! **OBJ write-back** ([`write_obj_cut`]): written by `crate::io::obj` (its `cut` file
//! has the layout), re-exported here.

use crate::error::Result;
use crate::geometry::{norm3, sub3};
use crate::io::obj::check_cut_uv as check_uv;
use crate::mesh::{CutMesh, SeamOrigin};

/// The lengths of one seam.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SeamLength {
    /// Index into `CutMesh::seams()`.
    pub seam: usize,
    pub origin: SeamOrigin,
    /// Number of cut edges.
    pub edges: usize,
    /// Length on the surface (both sides are equal in 3D).
    pub length_3d: f64,
    /// Length of the left side in uv.
    pub left_uv: f64,
    /// Length of the right side in uv.
    pub right_uv: f64,
    /// `left_uv − right_uv`.
    pub difference: f64,
}

/// Per seam of `cut`, its 3D length and the uv lengths of both sides (see the module docs).
pub fn seam_report(cut: &CutMesh, uv: &[[f64; 2]]) -> Result<Vec<SeamLength>> {
    check_uv(cut, uv)?;
    let p = cut.mesh().positions();
    let uv_len = |[a, b]: [u32; 2]| {
        let (x, y) = (uv[a as usize], uv[b as usize]);
        (x[0] - y[0]).hypot(x[1] - y[1])
    };
    Ok(cut
        .seams()
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let edges = &cut.seam_edges()[s.edges.clone()];
            let length_3d = edges
                .iter()
                .map(|e| norm3(sub3(p[e.left[0] as usize], p[e.left[1] as usize])))
                .sum();
            let left_uv: f64 = edges.iter().map(|e| uv_len(e.left)).sum();
            let right_uv: f64 = edges.iter().map(|e| uv_len(e.right)).sum();
            SeamLength {
                seam: i,
                origin: s.origin,
                edges: edges.len(),
                length_3d,
                left_uv,
                right_uv,
                difference: left_uv - right_uv,
            }
        })
        .collect())
}
