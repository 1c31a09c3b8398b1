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
//! **OBJ write-back** ([`write_obj_cut`]): the original mesh with the flattening as
//! per-corner texture coordinates. Layout: header comments; one `v x y z` per *original*
//! vertex (unchanged, input order); one `vt u v` per *cut* vertex (`vt` k is the uv of cut
//! vertex k−1, so a seam vertex has one `vt` per side); one `f a/ta b/tb c/tc` per face in
//! the original order, `a` the original vertex and `ta` the cut vertex of that corner
//! (1-based). Numbers use the shortest text that reads back to the same f64.

use crate::error::{Error, Result};
use crate::geometry::{norm3, sub3};
use crate::mesh::{CutMesh, SeamOrigin};
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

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

fn check_uv(cut: &CutMesh, uv: &[[f64; 2]]) -> Result<()> {
    let n = cut.mesh().vertex_count();
    if uv.len() != n {
        return Err(Error::invalid_argument(format!(
            "uv has {} rows, the cut mesh has {n} vertices",
            uv.len()
        )));
    }
    if let Some(v) = uv
        .iter()
        .position(|w| !(w[0].is_finite() && w[1].is_finite()))
    {
        return Err(Error::invalid_argument(format!(
            "uv of cut vertex {v} is not finite ({}, {})",
            uv[v][0], uv[v][1]
        ))
        .at_vertex(v as u32));
    }
    Ok(())
}

/// Writes the original mesh of `cut` with the per-corner flattening `uv` (of the cut mesh)
/// to the OBJ file `path`, atomically ([`crate::export::write_file`]: a failed write keeps
/// the old file). See the module docs for the layout.
pub fn write_obj_cut(path: impl AsRef<Path>, cut: &CutMesh, uv: &[[f64; 2]]) -> Result<()> {
    check_uv(cut, uv)?;
    crate::export::write_file(path, |mut w| write_lines(&mut w, cut, uv))
}

/// [`write_obj_cut`] to any writer.
pub fn write_obj_cut_to_writer<W: Write>(
    writer: &mut W,
    cut: &CutMesh,
    uv: &[[f64; 2]],
) -> Result<()> {
    check_uv(cut, uv)?;
    write_lines(writer, cut, uv).map_err(|e| Error::io(format!("cannot write OBJ output: {e}")))
}

/// The text of [`write_obj_cut`] as a string.
pub fn to_obj_cut_string(cut: &CutMesh, uv: &[[f64; 2]]) -> Result<String> {
    let mut bytes = Vec::new();
    write_obj_cut_to_writer(&mut bytes, cut, uv)?;
    Ok(String::from_utf8(bytes).expect("the OBJ writer emits ASCII only"))
}

fn write_lines<W: Write>(w: &mut W, cut: &CutMesh, uv: &[[f64; 2]]) -> std::io::Result<()> {
    let mesh = cut.mesh();
    let n0 = cut.original_vertex_count();
    writeln!(
        w,
        "# written by weft {} (Chebyshev-net flattening for woven fabric)",
        env!("CARGO_PKG_VERSION")
    )?;
    writeln!(
        w,
        "# original mesh: {n0} vertices, {} faces, cut open along {} seam(s) ({} edges)",
        mesh.triangle_count(),
        cut.seams().len(),
        cut.seam_edges().len()
    )?;
    writeln!(
        w,
        "# v = original 3D positions; vt = flattening per cut vertex ({}), f v/vt per corner",
        mesh.vertex_count()
    )?;
    writeln!(
        w,
        "# uv units = 3D units (true scale); u = warp / grain direction, v = weft"
    )?;
    // Cut vertex v < n0 is original vertex v at the same position.
    crate::export::obj::write_v_vt(w, &mesh.positions()[..n0], uv)?;
    let map = cut.vertex_map();
    crate::export::obj::write_formatted(w, mesh.triangles(), |line, t| {
        line.push('f');
        for &c in t {
            let _ = write!(line, " {}/{}", map[c as usize] as u64 + 1, c as u64 + 1);
        }
        line.push('\n');
    })
}
