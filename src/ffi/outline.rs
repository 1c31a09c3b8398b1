//! The outline of a pattern piece, its seam-allowance offset and the boundary report
//! (lengths of a boundary stretch on the surface and in the pattern), over a solver's
//! current uv or a mesh and a uv array (`crate::pattern`).
//!
//! Arrays follow the size-query protocol of `src/ffi/export.rs`: all output arrays NULL
//! with `capacity` 0 asks for the count only (`*needed`); a capacity below it is
//! `WEFT_ERR_BUFFER_TOO_SMALL` and nothing is written.

use super::boundary::{check_capacity, ffi_call, output, write_array, Failure, Rows};
use super::export::{mesh_piece, solver_piece};
use super::mesh::weft_mesh;
use super::solver::weft_solver;
use super::status::weft_status;
use crate::mesh::Mesh;
use crate::pattern::{self, BoundarySegment};

/// A stretch of a piece's boundary (see `weft_boundary_segment`); lengths in mesh units.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_boundary_segment_report {
    /// The length on the surface: the sum of the 3D lengths of its edges.
    pub length_3d: f64,
    /// The length in the pattern: the sum of the uv lengths of its edges.
    pub length_uv: f64,
    /// The number of boundary edges it spans.
    pub edge_count: usize,
}

/// Checks `needed` and that every wanted array is there: all NULL with capacity 0 is the
/// size query (returns false), all NULL with a capacity is `WEFT_ERR_NULL_ARGUMENT`.
fn wanted(arrays: &[(bool, &str)], capacity: usize, needed: *mut usize) -> Result<bool, Failure> {
    output(needed, "needed")?;
    if arrays.iter().all(|(null, _)| *null) {
        if capacity != 0 {
            return Err(Failure::null(arrays[0].1));
        }
        return Ok(false);
    }
    Ok(true)
}

fn outline_out(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    vertices_out: *mut u32,
    uv_out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> Result<(), Failure> {
    // Misaligned arrays are refused before anything is written.
    if !vertices_out.is_null() {
        output(vertices_out, "vertices_out")?;
    }
    if !uv_out.is_null() {
        output(uv_out, "uv_out")?;
    }
    let fill = wanted(
        &[
            (vertices_out.is_null(), "vertices_out"),
            (uv_out.is_null(), "uv_out"),
        ],
        capacity,
        needed,
    )?;
    let outline = pattern::outline(mesh, uv)?;
    let n = outline.vertices.len();
    if fill {
        let vertex_rows = Rows::new("vertices_out", 1, "points", "the size query");
        let uv_rows = Rows::new("uv_out", 2, "points", "the size query");
        if !vertices_out.is_null() {
            check_capacity(vertices_out, capacity, n, &vertex_rows)?;
        }
        if !uv_out.is_null() {
            check_capacity(uv_out, capacity, n, &uv_rows)?;
        }
        if !vertices_out.is_null() {
            unsafe {
                write_array(vertices_out, capacity, n, &vertex_rows, || {
                    outline.vertices.iter().copied()
                })
            }?;
        }
        if !uv_out.is_null() {
            unsafe {
                write_array(uv_out, capacity, n, &uv_rows, || {
                    outline.points.iter().flatten().copied()
                })
            }?;
        }
    }
    // SAFETY: `needed` checked non-null and aligned by `wanted`.
    unsafe { needed.write(n) };
    Ok(())
}

/// The outline of the piece of the solver's current uv: its boundary loop, counter-clockwise
/// in uv (the last point connects to the first and is not repeated), as mesh vertex indices
/// (`vertices_out`, `capacity` uint32) and uv points (`uv_out`, `capacity x 2` doubles);
/// `*needed` receives the number of points. Either array may be NULL (not wanted); both
/// NULL with `capacity` 0 is the size query. `WEFT_ERR_BUFFER_TOO_SMALL` when `capacity` is
/// below the count; `WEFT_ERR_NOT_DISK` for a mesh without exactly one boundary loop;
/// `WEFT_ERR_INVALID_ARGUMENT` before the solver has a uv.
#[no_mangle]
pub unsafe extern "C" fn weft_outline(
    solver: *const weft_solver,
    vertices_out: *mut u32,
    uv_out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = solver_piece(solver)?;
        outline_out(mesh, uv, vertices_out, uv_out, capacity, needed)
    })
}

/// As `weft_outline` for the flattening `uv` (`vertex_count x 2` doubles; `vertex_count`
/// must equal the mesh's and every value be finite, else `WEFT_ERR_INVALID_ARGUMENT` naming
/// the vertex) of `mesh`.
#[no_mangle]
pub unsafe extern "C" fn weft_outline_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    vertices_out: *mut u32,
    uv_out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
        outline_out(mesh, &uv, vertices_out, uv_out, capacity, needed)
    })
}

fn seam_out(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    distance: f64,
    max_angle_deg: f64,
    out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> Result<(), Failure> {
    let fill = wanted(&[(out.is_null(), "out")], capacity, needed)?;
    if !(max_angle_deg.is_finite() && max_angle_deg >= 0.0) {
        return Err(Failure::invalid(format!(
            "max_angle_deg must be 0 (arcs as bulges) or a positive angle, got {max_angle_deg}"
        )));
    }
    let outline = pattern::outline(mesh, uv)?;
    let mut rows = pattern::seam_allowance(&outline.points, distance)?;
    if max_angle_deg > 0.0 {
        rows = pattern::sample_bulge_polyline(&rows, max_angle_deg.to_radians())
            .into_iter()
            .map(|p| [p[0], p[1], 0.0])
            .collect();
    }
    if fill {
        let spec = Rows::new("out", 3, "rows", "the size query");
        unsafe {
            write_array(out, capacity, rows.len(), &spec, || {
                rows.iter().flatten().copied()
            })
        }?;
    }
    // SAFETY: `needed` checked non-null and aligned by `wanted`.
    unsafe { needed.write(rows.len()) };
    Ok(())
}

/// The seam-allowance offset of the piece of the solver's current uv: the outline offset
/// outward by `distance` (uv units, positive and finite) with round corners, every point at
/// distance exactly `distance` from the outline: the cut line `weft_export_svg` and
/// `weft_export_dxf` draw. A closed counter-clockwise polyline of rows (x, y, bulge) in
/// `out` (`capacity x 3` doubles; the last row connects to the first): the segment from
/// row i to row i + 1 is straight for bulge 0, else a circular arc with bulge = tan(sweep / 4)
/// (the DXF convention). `max_angle_deg` 0 keeps the arcs as bulges; a positive value splits
/// every arc into points no more than that angle apart (all bulges 0), for readers without
/// arcs (`weft_export_dxf` uses 5 for the ASTM flavour). `*needed` receives the row count;
/// `out` NULL with `capacity` 0 is the size query. Errors as `weft_outline`, and
/// `WEFT_ERR_INVALID_ARGUMENT` for a `distance` that is not positive and finite or a
/// negative or non-finite `max_angle_deg`.
#[no_mangle]
pub unsafe extern "C" fn weft_seam_allowance(
    solver: *const weft_solver,
    distance: f64,
    max_angle_deg: f64,
    out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = solver_piece(solver)?;
        seam_out(mesh, uv, distance, max_angle_deg, out, capacity, needed)
    })
}

/// As `weft_seam_allowance` for the flattening `uv` (`vertex_count x 2` doubles) of `mesh`.
#[no_mangle]
pub unsafe extern "C" fn weft_seam_allowance_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    distance: f64,
    max_angle_deg: f64,
    out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
        seam_out(mesh, &uv, distance, max_angle_deg, out, capacity, needed)
    })
}

fn segment_out(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    from: u32,
    to: u32,
    out: *mut weft_boundary_segment_report,
) -> Result<(), Failure> {
    let out = output(out, "out")?;
    let BoundarySegment {
        length_3d,
        length_uv,
        edges,
    } = pattern::boundary_segment(mesh, uv, from, to)?;
    // SAFETY: `out` checked non-null and aligned.
    unsafe {
        out.write(weft_boundary_segment_report {
            length_3d,
            length_uv,
            edge_count: edges,
        })
    };
    Ok(())
}

/// The boundary report of an uncut piece: the stretch of its boundary from vertex
/// `from_vertex` to vertex `to_vertex`, following the outline (counter-clockwise in uv, the
/// order of `weft_outline`), with its length on the surface (3D) and in the pattern (uv)
/// and the number of edges, so a CAD tool can check the lengths of sides to be sewn.
/// `from_vertex == to_vertex` is the whole loop. Each length is the sum of its edge lengths,
/// so the lengths of adjacent stretches add up. `WEFT_ERR_INVALID_ARGUMENT` naming the
/// vertex when either is out of range or not on the boundary; otherwise errors as
/// `weft_outline`. On success `*out` receives the report.
#[no_mangle]
pub unsafe extern "C" fn weft_boundary_segment(
    solver: *const weft_solver,
    from_vertex: u32,
    to_vertex: u32,
    out: *mut weft_boundary_segment_report,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = solver_piece(solver)?;
        segment_out(mesh, uv, from_vertex, to_vertex, out)
    })
}

/// As `weft_boundary_segment` for the flattening `uv` (`vertex_count x 2` doubles) of `mesh`.
#[no_mangle]
pub unsafe extern "C" fn weft_boundary_segment_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    from_vertex: u32,
    to_vertex: u32,
    out: *mut weft_boundary_segment_report,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
        segment_out(mesh, &uv, from_vertex, to_vertex, out)
    })
}
