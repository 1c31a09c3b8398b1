//! The OBJ write-back of a cut mesh: the original mesh with the flattening as per-corner
//! texture coordinates. Layout: header comments; one `v x y z` per *original* vertex
//! (unchanged, input order); one `vt u v` per *cut* vertex (`vt` k is the uv of cut vertex
//! k−1, so a seam vertex has one `vt` per side); one `f a/ta b/tb c/tc` per face in the
//! original order, `a` the original vertex and `ta` the cut vertex of that corner
//! (1-based). Numbers use the shortest text that reads back to the same f64. Errors: a uv
//! of the wrong length or with non-finite values is `InvalidArgument` naming the vertex; a
//! failed write is `Io`.

use super::write::{write_formatted, write_v_vt};
use crate::error::{Error, Result};
use crate::mesh::CutMesh;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// Refuses a uv (`#V_cut by 2`) of the wrong length or with a non-finite value.
pub(crate) fn check_cut_uv(cut: &CutMesh, uv: &[[f64; 2]]) -> Result<()> {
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
/// to the OBJ file `path`, atomically ([`crate::io::write_file`]: a failed write keeps
/// the old file). See the module docs for the layout.
pub fn write_obj_cut(path: impl AsRef<Path>, cut: &CutMesh, uv: &[[f64; 2]]) -> Result<()> {
    check_cut_uv(cut, uv)?;
    crate::io::write_file(path, |mut w| write_lines(&mut w, cut, uv))
}

/// [`write_obj_cut`] to any writer.
pub fn write_obj_cut_to_writer<W: Write>(
    writer: &mut W,
    cut: &CutMesh,
    uv: &[[f64; 2]],
) -> Result<()> {
    check_cut_uv(cut, uv)?;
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
    write_v_vt(w, &mesh.positions()[..n0], uv)?;
    let map = cut.vertex_map();
    write_formatted(w, mesh.triangles(), |line, t| {
        line.push('f');
        for &c in t {
            let _ = write!(line, " {}/{}", map[c as usize] as u64 + 1, c as u64 + 1);
        }
        line.push('\n');
    })
}
