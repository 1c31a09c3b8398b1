//! Per-corner uv from Wavefront OBJ (`f v/vt ...`), for meshes cut open only in uv.
//!
//! [`crate::io::read_obj_with_uv`] returns a per-vertex uv only when every corner of a
//! vertex names the same `vt`; a closed cylinder whose uv is a cut-open strip has seam
//! vertices with two `vt`. [`read_corner_uv_str`] reads the `vt` list and the `vt` index of
//! every face corner, fan-triangulating polygons the way the mesh reader does, and checks
//! that its triangles are the mesh's (`#F by 3` vertex indices), so corner k of face t of
//! the mesh gets `texcoords[corners[t][k]]`. [`write_obj_corner_uv`] writes positions with
//! that uv back (`v` per vertex, the `vt` list unchanged, `f v/vt`).
//!
//! Errors (`InvalidMesh`, naming the line): a face corner without `vt`, a `vt` index out of
//! range, a malformed number, faces that do not match the mesh.

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use std::io::Write;
use std::path::Path;

/// The `vt` list and the `vt` index of each face corner (`#F by 3`, 0-based).
#[derive(Debug, Clone, PartialEq)]
pub struct CornerUv {
    pub texcoords: Vec<[f64; 2]>,
    pub corners: Vec<[u32; 3]>,
}

impl CornerUv {
    /// The uv of every face corner, `#F` entries of 3 uv pairs.
    pub fn corner_uv(&self) -> Vec<[[f64; 2]; 3]> {
        self.corners
            .iter()
            .map(|c| c.map(|i| self.texcoords[i as usize]))
            .collect()
    }
}

fn bad(line: usize, what: impl std::fmt::Display) -> Error {
    Error::invalid_mesh(format!("line {line}: {what}"))
}

/// 0-based index from a 1-based (or negative, relative) OBJ index.
fn index(token: &str, count: usize, line: usize, what: &str) -> Result<u32> {
    let i: i64 = token
        .parse()
        .map_err(|_| bad(line, format!("'{token}' is not a {what} index")))?;
    let resolved = if i > 0 { i - 1 } else { count as i64 + i };
    if i == 0 || resolved < 0 || resolved >= count as i64 {
        return Err(bad(
            line,
            format!("{what} index {i} is out of range ({count} defined so far)"),
        ));
    }
    Ok(resolved as u32)
}

/// Reads the per-corner uv of OBJ text whose mesh (read by [`crate::io::read_obj_str`])
/// is `mesh`.
pub fn read_corner_uv_str(text: &str, mesh: &Mesh) -> Result<CornerUv> {
    let mut texcoords = Vec::new();
    let mut corners = Vec::with_capacity(mesh.triangle_count());
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(mesh.triangle_count());
    let mut vertices = 0usize;
    for (l, raw) in text.lines().enumerate() {
        let line = l + 1;
        let body = raw.split('#').next().unwrap_or("");
        let mut tokens = body.split_whitespace();
        match tokens.next() {
            Some("v") => vertices += 1,
            Some("vt") => {
                let mut c = [0.0; 2];
                for value in c.iter_mut() {
                    let t = tokens
                        .next()
                        .ok_or_else(|| bad(line, "a 'vt' line needs two numbers"))?;
                    *value = t
                        .parse()
                        .map_err(|_| bad(line, format!("'{t}' is not a number")))?;
                }
                texcoords.push(c);
            }
            Some("f") => {
                let mut poly = Vec::new();
                for corner in tokens {
                    let mut parts = corner.split('/');
                    let v = index(parts.next().unwrap_or(""), vertices, line, "vertex")?;
                    let vt = match parts.next() {
                        Some(t) if !t.is_empty() => index(t, texcoords.len(), line, "vt")?,
                        _ => {
                            return Err(bad(
                                line,
                                format!("face corner '{corner}' has no vt (expected v/vt)"),
                            ))
                        }
                    };
                    poly.push((v, vt));
                }
                if poly.len() < 3 {
                    return Err(bad(line, "a face needs at least 3 corners"));
                }
                for i in 1..poly.len() - 1 {
                    let (a, b, c) = (poly[0], poly[i], poly[i + 1]);
                    triangles.push([a.0, b.0, c.0]);
                    corners.push([a.1, b.1, c.1]);
                }
            }
            _ => {}
        }
    }
    if triangles != mesh.triangles() {
        return Err(Error::invalid_mesh(format!(
            "the OBJ faces ({} triangles) do not match the mesh ({} triangles)",
            triangles.len(),
            mesh.triangle_count()
        )));
    }
    Ok(CornerUv { texcoords, corners })
}

/// Reads a mesh and its per-corner uv from an OBJ file.
pub fn read_obj_corner_uv(path: &Path) -> Result<(Mesh, CornerUv)> {
    super::read::read_obj_file(path, |text| {
        let mesh = super::read::read_obj_str(text)?;
        let uv = read_corner_uv_str(text, &mesh)?;
        Ok((mesh, uv))
    })
}

/// Writes `positions` (`#V by 3`) with the triangles of `mesh` and the per-corner uv `uv`
/// as OBJ (`v`, `vt`, `f v/vt`, 1-based) to `path`, atomically
/// ([`crate::io::write_file`]: a failed write keeps the old file).
pub fn write_obj_corner_uv(
    path: &Path,
    mesh: &Mesh,
    positions: &[[f64; 3]],
    uv: &CornerUv,
) -> Result<()> {
    crate::io::write_file(path, |mut w| write_lines(&mut w, mesh, positions, uv))
}

/// [`write_obj_corner_uv`] to any writer (a `Vec<u8>`, stdout). A failed write is `Io`.
pub fn write_obj_corner_uv_to_writer<W: Write>(
    writer: &mut W,
    mesh: &Mesh,
    positions: &[[f64; 3]],
    uv: &CornerUv,
) -> Result<()> {
    write_lines(writer, mesh, positions, uv)
        .map_err(|e| Error::io(format!("cannot write OBJ output: {e}")))
}

fn write_lines<W: Write>(
    out: &mut W,
    mesh: &Mesh,
    positions: &[[f64; 3]],
    uv: &CornerUv,
) -> std::io::Result<()> {
    writeln!(out, "# weft {} deformation", env!("CARGO_PKG_VERSION"))?;
    for p in positions {
        writeln!(out, "v {} {} {}", p[0], p[1], p[2])?;
    }
    for t in &uv.texcoords {
        writeln!(out, "vt {} {}", t[0], t[1])?;
    }
    for (tri, c) in mesh.triangles().iter().zip(&uv.corners) {
        writeln!(
            out,
            "f {}/{} {}/{} {}/{}",
            tri[0] + 1,
            c[0] + 1,
            tri[1] + 1,
            c[1] + 1,
            tri[2] + 1,
            c[2] + 1
        )?;
    }
    Ok(())
}
