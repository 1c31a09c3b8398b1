//! The outline of a pattern piece, its seam-allowance offset and the boundary report
//! (lengths of a boundary stretch on the surface and in the pattern), over a solver's
//! current uv or a mesh and a uv array (`crate::pattern`).
//!
//! The outline and seam-allowance functions are getters of the one protocol (docs/c-api.md,
//! "Getters"); their `_count` functions compute the outline (and the offset), so a query
//! followed by a fill computes it twice, with the same result (the computation is
//! deterministic).

use super::boundary::{check_capacity, ffi_call, output, write_array, Failure, Rows};
use super::export::{mesh_piece, put_count, solver_piece};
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

/// Writes the outline's vertex indices and uv points (either array may be NULL, not
/// wanted; both NULL is the size query, or `WEFT_ERR_NULL_ARGUMENT` with a capacity) by the
/// getter protocol with one `capacity` for both; both are checked before either is written.
fn outline_out(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    vertices_out: *mut u32,
    uv_out: *mut f64,
    capacity: usize,
    count: &'static str,
) -> Result<(), Failure> {
    let outline = pattern::outline(mesh, uv)?;
    let n = outline.vertices.len();
    let vertex_rows = Rows::new("vertices_out", 1, "points", count);
    let uv_rows = Rows::new("uv_out", 2, "points", count);
    if vertices_out.is_null() && uv_out.is_null() {
        check_capacity(vertices_out, capacity, n, &vertex_rows)?;
        return Ok(());
    }
    if !vertices_out.is_null() {
        check_capacity(vertices_out, capacity, n, &vertex_rows)?;
    }
    if !uv_out.is_null() {
        check_capacity(uv_out, capacity, n, &uv_rows)?;
    }
    if !vertices_out.is_null() {
        write_array(vertices_out, capacity, n, &vertex_rows, || {
            outline.vertices.iter().copied()
        })?;
    }
    if !uv_out.is_null() {
        write_array(uv_out, capacity, n, &uv_rows, || {
            outline.points.iter().flatten().copied()
        })?;
    }
    Ok(())
}

fn outline_count(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<usize, Failure> {
    Ok(pattern::outline(mesh, uv)?.vertices.len())
}

/// The outline of the piece of the solver's current uv: its boundary loop, counter-clockwise
/// in uv (the last point connects to the first and is not repeated), as mesh vertex indices
/// (`vertices_out`, `capacity` uint32) and uv points (`uv_out`, `capacity x 2` doubles),
/// `weft_outline_count` points. Either array may be NULL (not wanted); both NULL with
/// `capacity` 0 is the size query. One `capacity` for both: `WEFT_ERR_BUFFER_TOO_SMALL`
/// when it is below the count (neither array is written); `WEFT_ERR_NOT_DISK` for a mesh
/// without exactly one boundary loop; `WEFT_ERR_INVALID_ARGUMENT` before the solver has a uv.
/// Count: `weft_outline_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_outline(
    solver: *const weft_solver,
    vertices_out: *mut u32,
    uv_out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = solver_piece(solver)?;
        outline_out(
            mesh,
            uv,
            vertices_out,
            uv_out,
            capacity,
            "weft_outline_count",
        )
    })
}

/// The number of points of `weft_outline` into `*count` (computed: the outline is found;
/// errors as `weft_outline`, `WEFT_ERR_NULL_ARGUMENT` for a NULL `count`).
#[no_mangle]
pub unsafe extern "C" fn weft_outline_count(
    solver: *const weft_solver,
    count: *mut usize,
) -> weft_status {
    ffi_call(|| {
        put_count(count, || {
            let (mesh, uv) = solver_piece(solver)?;
            outline_count(mesh, uv)
        })
    })
}

/// As `weft_outline` for the flattening `uv` (`vertex_count x 2` doubles; `vertex_count`
/// must equal the mesh's and every value be finite, else `WEFT_ERR_INVALID_ARGUMENT` naming
/// the vertex) of `mesh`.
/// Count: `weft_outline_uv_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_outline_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    vertices_out: *mut u32,
    uv_out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
        outline_out(
            mesh,
            &uv,
            vertices_out,
            uv_out,
            capacity,
            "weft_outline_uv_count",
        )
    })
}

/// The number of points of `weft_outline_uv` into `*count` (as `weft_outline_count`).
#[no_mangle]
pub unsafe extern "C" fn weft_outline_uv_count(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    count: *mut usize,
) -> weft_status {
    ffi_call(|| {
        put_count(count, || {
            let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
            outline_count(mesh, &uv)
        })
    })
}

/// The rows (x, y, bulge) of the seam-allowance offset.
fn seam_rows(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    distance: f64,
    max_angle_deg: f64,
) -> Result<Vec<[f64; 3]>, Failure> {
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
    Ok(rows)
}

fn seam_out(
    rows: &[[f64; 3]],
    out: *mut f64,
    capacity: usize,
    count: &'static str,
) -> Result<(), Failure> {
    let spec = Rows::new("out", 3, "rows", count);
    write_array(out, capacity, rows.len(), &spec, || {
        rows.iter().flatten().copied()
    })
}

/// The seam-allowance offset of the piece of the solver's current uv: the outline offset
/// outward by `distance` (uv units, positive and finite) with round corners, every point at
/// distance exactly `distance` from the outline: the cut line `weft_export_svg` and
/// `weft_export_dxf` draw. A closed counter-clockwise polyline of rows (x, y, bulge) in
/// `out` (`capacity x 3` doubles; the last row connects to the first): the segment from
/// row i to row i + 1 is straight for bulge 0, else a circular arc with bulge = tan(sweep / 4)
/// (the DXF convention). `max_angle_deg` 0 keeps the arcs as bulges; a positive value splits
/// every arc into points no more than that angle apart (all bulges 0), for readers without
/// arcs (`weft_export_dxf` uses 5 for the ASTM flavour). `weft_seam_allowance_count` rows
/// (same `distance` and `max_angle_deg`); `out` NULL with `capacity` 0 is the size query.
/// Errors as `weft_outline`, and `WEFT_ERR_INVALID_ARGUMENT` for a `distance` that is not
/// positive and finite or a negative or non-finite `max_angle_deg`.
/// Count: `weft_seam_allowance_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_seam_allowance(
    solver: *const weft_solver,
    distance: f64,
    max_angle_deg: f64,
    out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = solver_piece(solver)?;
        let rows = seam_rows(mesh, uv, distance, max_angle_deg)?;
        seam_out(&rows, out, capacity, "weft_seam_allowance_count")
    })
}

/// The number of rows of `weft_seam_allowance` with the same `distance` and
/// `max_angle_deg` into `*count` (computed: the offset is built; errors as
/// `weft_seam_allowance`, `WEFT_ERR_NULL_ARGUMENT` for a NULL `count`).
#[no_mangle]
pub unsafe extern "C" fn weft_seam_allowance_count(
    solver: *const weft_solver,
    distance: f64,
    max_angle_deg: f64,
    count: *mut usize,
) -> weft_status {
    ffi_call(|| {
        put_count(count, || {
            let (mesh, uv) = solver_piece(solver)?;
            Ok(seam_rows(mesh, uv, distance, max_angle_deg)?.len())
        })
    })
}

/// As `weft_seam_allowance` for the flattening `uv` (`vertex_count x 2` doubles) of `mesh`.
/// Count: `weft_seam_allowance_uv_count`.
#[no_mangle]
pub unsafe extern "C" fn weft_seam_allowance_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    distance: f64,
    max_angle_deg: f64,
    out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
        let rows = seam_rows(mesh, &uv, distance, max_angle_deg)?;
        seam_out(&rows, out, capacity, "weft_seam_allowance_uv_count")
    })
}

/// The number of rows of `weft_seam_allowance_uv` into `*count` (as
/// `weft_seam_allowance_count`).
#[no_mangle]
pub unsafe extern "C" fn weft_seam_allowance_uv_count(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    distance: f64,
    max_angle_deg: f64,
    count: *mut usize,
) -> weft_status {
    ffi_call(|| {
        put_count(count, || {
            let (mesh, uv) = mesh_piece(mesh, uv, vertex_count)?;
            Ok(seam_rows(mesh, &uv, distance, max_angle_deg)?.len())
        })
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
    out.write(weft_boundary_segment_report {
        length_3d,
        length_uv,
        edge_count: edges,
    });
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
