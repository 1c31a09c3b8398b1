//! `weft_polylines` (isolines of a flattening) and `weft_net` (the Chebyshev net of
//! isoline crossings): construction from (mesh, uv) or from a solver, queries, `_free`.

use super::boundary::{
    ffi_call, ffi_value, free_handle, new_handle, output, query, reference, uv_rows, write_array,
    Failure, Out, Rows,
};
use super::mesh::weft_mesh;
use super::solver::weft_solver;
use super::status::weft_status;
use crate::isolines::{self, Axis, Isoline, Net};
use crate::mesh::Mesh;

/// `axis` value of the isoline functions: lines of constant u (they follow weft yarns).
pub const WEFT_AXIS_U: u32 = 0;
/// `axis` value of the isoline functions: lines of constant v (they follow warp yarns).
pub const WEFT_AXIS_V: u32 = 1;
/// `axis` value of the isoline functions: the u-isolines, then the v-isolines.
pub const WEFT_AXIS_BOTH: u32 = 2;

/// Isolines of a flattening: polylines on the surface, each with its points in uv
/// (`length x 2` doubles) and 3D (`length x 3` doubles), its axis, level and an open/closed
/// flag (a closed polyline's last point connects to its first, which is not repeated).
/// Create with `weft_isolines_from_uv` / `weft_isolines_from_solver`, release with
/// `weft_polylines_free`.
#[allow(non_camel_case_types)]
pub struct weft_polylines {
    lines: Vec<Isoline>,
}

/// A Chebyshev net: nodes where u = i h + offset_u and v = j h + offset_v (uv
/// `node_count x 2`, 3D `node_count x 3`, labels i j `node_count x 2` int64) and edges
/// between neighbouring nodes along each isoline (`edge_count x 2` uint32 node indices).
/// Create with `weft_net_from_uv` / `weft_net_from_solver`, release with `weft_net_free`.
#[allow(non_camel_case_types)]
pub struct weft_net {
    net: Net,
}

fn compute_lines(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    axis: u32,
    spacing: f64,
    offset: f64,
) -> Result<Vec<Isoline>, Failure> {
    let axes: &[Axis] = match axis {
        WEFT_AXIS_U => &[Axis::U],
        WEFT_AXIS_V => &[Axis::V],
        WEFT_AXIS_BOTH => &[Axis::U, Axis::V],
        other => {
            return Err(Failure::invalid(format!(
                "axis {other} is not WEFT_AXIS_U, WEFT_AXIS_V or WEFT_AXIS_BOTH"
            )))
        }
    };
    let mut lines = Vec::new();
    for &a in axes {
        lines.extend(isolines::isolines(mesh, uv, a, spacing, offset)?);
    }
    Ok(lines)
}

fn lines_out(lines: Vec<Isoline>, out: Out<*mut weft_polylines>) {
    out.write(new_handle(weft_polylines { lines }));
}

/// Computes the isolines of `axis` (`WEFT_AXIS_U`, `WEFT_AXIS_V` or `WEFT_AXIS_BOTH`) at the
/// levels k * spacing + offset of the flattening `uv` (`vertex_count x 2` doubles, u v per
/// vertex; `vertex_count` must equal the mesh's) of `mesh`. A vertex whose value equals a
/// level counts as above it, so lines never branch. An offset beyond 2^20 spacings is
/// first reduced modulo the spacing (fmod, plus the spacing when negative: the same levels,
/// as precise as the offset's own double value); the levels reported are then the reduced
/// offset plus k * spacing. `WEFT_ERR_INVALID_ARGUMENT` for a spacing that is not positive
/// and finite, a non-finite offset or uv (naming the vertex), a bad axis, and for a spacing
/// too fine for the piece: more than 10^7 line segments per axis (the message gives the
/// count), or uv values more than 2^40 spacings from 0. On success `*out` receives a
/// handle to free with `weft_polylines_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_isolines_from_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    axis: u32,
    spacing: f64,
    offset: f64,
    out: *mut *mut weft_polylines,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let mesh = reference(mesh, "mesh")?;
        let expected = mesh.inner.vertex_count();
        let uv = uv_rows(uv, vertex_count, expected, "the mesh")?;
        lines_out(compute_lines(&mesh.inner, &uv, axis, spacing, offset)?, out);
        Ok(())
    })
}

/// As `weft_isolines_from_uv` with the mesh and the current uv of `solver`.
#[no_mangle]
pub unsafe extern "C" fn weft_isolines_from_solver(
    solver: *const weft_solver,
    axis: u32,
    spacing: f64,
    offset: f64,
    out: *mut *mut weft_polylines,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let solver = &reference(solver, "solver")?.inner;
        lines_out(
            compute_lines(solver.mesh(), solver.uv(), axis, spacing, offset)?,
            out,
        );
        Ok(())
    })
}

/// Releases polylines. NULL is a no-op.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_free(polylines: *mut weft_polylines) {
    ffi_value((), || free_handle(polylines, "polylines"))
}

/// `f` of polyline `index`, `fallback` for NULL or an index out of range (as [`query`]).
fn line_query<R: Copy>(
    polylines: *const weft_polylines,
    index: usize,
    fallback: R,
    f: impl FnOnce(&Isoline) -> R,
) -> R {
    query(polylines, "polylines", fallback, |p| {
        p.lines.get(index).map_or(fallback, f)
    })
}

/// The number of polylines; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_count(polylines: *const weft_polylines) -> usize {
    query(polylines, "polylines", 0, |p| p.lines.len())
}

/// The number of points of polyline `index` (the rows `weft_polylines_points_uv` and
/// `weft_polylines_points_3d` write); 0 for NULL or an index out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_point_count(
    polylines: *const weft_polylines,
    index: usize,
) -> usize {
    line_query(polylines, index, 0, |l| l.len())
}

/// The same as `weft_polylines_point_count` (the name of 0.1.0, kept for the ABI).
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_length(
    polylines: *const weft_polylines,
    index: usize,
) -> usize {
    line_query(polylines, index, 0, |l| l.len())
}

/// Whether polyline `index` is closed (a loop); false for NULL or an index out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_is_closed(
    polylines: *const weft_polylines,
    index: usize,
) -> bool {
    line_query(polylines, index, false, |l| l.closed)
}

/// The axis of polyline `index` (`WEFT_AXIS_U` or `WEFT_AXIS_V`); `WEFT_AXIS_BOTH` for NULL
/// or an index out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_axis(
    polylines: *const weft_polylines,
    index: usize,
) -> u32 {
    line_query(polylines, index, WEFT_AXIS_BOTH, |l| match l.axis {
        Axis::U => WEFT_AXIS_U,
        Axis::V => WEFT_AXIS_V,
    })
}

/// The level (the constant u or v) of polyline `index`; NaN for NULL or an index out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_level(
    polylines: *const weft_polylines,
    index: usize,
) -> f64 {
    line_query(polylines, index, f64::NAN, |l| l.level)
}

fn copy_points<const N: usize>(
    polylines: *const weft_polylines,
    index: usize,
    out: *mut f64,
    capacity: usize,
    pick: impl Fn(&Isoline) -> &[[f64; N]],
) -> weft_status {
    ffi_call(|| {
        let p = reference(polylines, "polylines")?;
        let line = p.lines.get(index).ok_or_else(|| {
            Failure::invalid(format!(
                "polyline index {index} is out of range (count {})",
                p.lines.len()
            ))
        })?;
        let points = pick(line);
        let rows = Rows::new("points_out", N, "points", "weft_polylines_point_count");
        write_array(out, capacity, points.len(), &rows, || {
            points.iter().flatten().copied()
        })
    })
}

/// Copies the uv points of polyline `index` into `points_out` (`capacity x 2` doubles).
/// Count: `weft_polylines_point_count`. The getter protocol of the header's preamble:
/// (NULL, 0) is a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer untouched) below the
/// count. `WEFT_ERR_INVALID_ARGUMENT` for an index out of range.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_points_uv(
    polylines: *const weft_polylines,
    index: usize,
    points_out: *mut f64,
    capacity: usize,
) -> weft_status {
    copy_points(polylines, index, points_out, capacity, |l| &l.uv)
}

/// Copies the 3D points of polyline `index` into `points_out` (`capacity x 3` doubles).
/// Count: `weft_polylines_point_count`. Otherwise as `weft_polylines_points_uv`.
#[no_mangle]
pub unsafe extern "C" fn weft_polylines_points_3d(
    polylines: *const weft_polylines,
    index: usize,
    points_out: *mut f64,
    capacity: usize,
) -> weft_status {
    copy_points(polylines, index, points_out, capacity, |l| &l.xyz)
}

fn net_out(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    spacing: f64,
    offsets: [f64; 2],
    out: Out<*mut weft_net>,
) -> Result<(), Failure> {
    let net = isolines::net(mesh, uv, spacing, offsets[0], offsets[1])?;
    out.write(new_handle(weft_net { net }));
    Ok(())
}

/// Computes the Chebyshev net of the flattening `uv` (`vertex_count x 2` doubles) of `mesh`
/// at spacing `spacing` with level offsets `offset_u`, `offset_v` (each reduced as in
/// `weft_isolines_from_uv`; the labels count from the reduced offsets). Errors as
/// `weft_isolines_from_uv`, and `WEFT_ERR_INVALID_ARGUMENT` for a spacing that would make
/// more than 10^7 nodes. On success `*out` receives a handle to free with `weft_net_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_net_from_uv(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    spacing: f64,
    offset_u: f64,
    offset_v: f64,
    out: *mut *mut weft_net,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let mesh = reference(mesh, "mesh")?;
        let expected = mesh.inner.vertex_count();
        let uv = uv_rows(uv, vertex_count, expected, "the mesh")?;
        net_out(&mesh.inner, &uv, spacing, [offset_u, offset_v], out)
    })
}

/// As `weft_net_from_uv` with the mesh and the current uv of `solver`.
#[no_mangle]
pub unsafe extern "C" fn weft_net_from_solver(
    solver: *const weft_solver,
    spacing: f64,
    offset_u: f64,
    offset_v: f64,
    out: *mut *mut weft_net,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let solver = &reference(solver, "solver")?.inner;
        net_out(
            solver.mesh(),
            solver.uv(),
            spacing,
            [offset_u, offset_v],
            out,
        )
    })
}

/// Releases a net. NULL is a no-op.
#[no_mangle]
pub unsafe extern "C" fn weft_net_free(net: *mut weft_net) {
    ffi_value((), || free_handle(net, "net"))
}

/// The number of nodes; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_net_node_count(net: *const weft_net) -> usize {
    query(net, "net", 0, |n| n.net.xyz.len())
}

/// The number of edges; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_net_edge_count(net: *const weft_net) -> usize {
    query(net, "net", 0, |n| n.net.edges.len())
}

fn net_array<T: Copy, const N: usize>(
    net: *const weft_net,
    out: *mut T,
    capacity: usize,
    (unit, count): (&'static str, &'static str),
    pick: impl Fn(&Net) -> &[[T; N]],
) -> weft_status {
    ffi_call(|| {
        let n = reference(net, "net")?;
        let values = pick(&n.net);
        let rows = Rows::new("out", N, unit, count);
        write_array(out, capacity, values.len(), &rows, || {
            values.iter().flatten().copied()
        })
    })
}

const NODES: (&str, &str) = ("nodes", "weft_net_node_count");

/// Copies the 3D node positions into `out` (`capacity x 3` doubles).
/// Count: `weft_net_node_count`. The getter protocol of the header's preamble: (NULL, 0) is
/// a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer untouched) below the count.
#[no_mangle]
pub unsafe extern "C" fn weft_net_nodes_3d(
    net: *const weft_net,
    out: *mut f64,
    capacity: usize,
) -> weft_status {
    net_array(net, out, capacity, NODES, |n| &n.xyz)
}

/// Copies the uv node positions into `out` (`capacity x 2` doubles).
/// Count: `weft_net_node_count`. Otherwise as `weft_net_nodes_3d`.
#[no_mangle]
pub unsafe extern "C" fn weft_net_nodes_uv(
    net: *const weft_net,
    out: *mut f64,
    capacity: usize,
) -> weft_status {
    net_array(net, out, capacity, NODES, |n| &n.uv)
}

/// Copies the node labels (i, j) into `out` (`capacity x 2` int64): node (i, j) lies where
/// u = i h + offset_u and v = j h + offset_v. Count: `weft_net_node_count`. Otherwise as
/// `weft_net_nodes_3d`.
#[no_mangle]
pub unsafe extern "C" fn weft_net_node_labels(
    net: *const weft_net,
    out: *mut i64,
    capacity: usize,
) -> weft_status {
    net_array(net, out, capacity, NODES, |n| &n.ij)
}

/// Copies the edges into `out` (`capacity x 2` node indices). Count: `weft_net_edge_count`.
/// Otherwise as `weft_net_nodes_3d`.
#[no_mangle]
pub unsafe extern "C" fn weft_net_edges(
    net: *const weft_net,
    out: *mut u32,
    capacity: usize,
) -> weft_status {
    net_array(net, out, capacity, ("edges", "weft_net_edge_count"), |n| {
        &n.edges
    })
}
