//! `weft_mesh`: construction from flat arrays and files, queries, validation.

use super::boundary::{
    self, ffi_call, ffi_value, free_handle, new_handle, output, query, reference, slice,
    write_array, Failure, Out, Rows,
};
use super::status::weft_status;
use crate::mesh::{MAX_TRIANGLES, MAX_VERTICES};
use crate::Mesh;
use std::ffi::c_char;

/// An immutable triangle mesh: `vertex_count x 3` double positions and
/// `triangle_count x 3` uint32 corner indices (counter-clockwise corners give the outward
/// normal). Create with `weft_mesh_new` / `weft_mesh_from_obj`, release with `weft_mesh_free`.
#[allow(non_camel_case_types)]
pub struct weft_mesh {
    pub(crate) inner: Mesh,
}

pub(super) fn mesh_out(mesh: Mesh, out: Out<*mut weft_mesh>) {
    out.write(new_handle(weft_mesh { inner: mesh }));
}

/// Builds a mesh from `positions` (`vertex_count x 3` doubles, x y z per vertex) and
/// `triangles` (`triangle_count x 3` vertex indices). The arrays are copied. Refused with
/// `WEFT_ERR_INVALID_ARGUMENT`, before anything is read or allocated: `vertex_count` above
/// 4294967295 or `triangle_count` above 1431655765 (vertex and corner ids are 32-bit; the
/// message names the count and the limit). Refused with `WEFT_ERR_INVALID_MESH`: an empty
/// mesh, an index out of range, a non-finite or huge coordinate (the message names the face
/// or vertex). Topological problems (degenerate, non-manifold, not a disk) are reported by
/// `weft_mesh_validate` and `weft_solver_new`.
/// On success `*out` receives a new handle to free with `weft_mesh_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_new(
    positions: *const f64,
    vertex_count: usize,
    triangles: *const u32,
    triangle_count: usize,
    out: *mut *mut weft_mesh,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let nv = values(vertex_count, MAX_VERTICES, "vertex_count", "vertices")?;
        let nt = values(triangle_count, MAX_TRIANGLES, "triangle_count", "triangles")?;
        let positions = slice(positions, nv, "positions")?;
        let triangles = slice(triangles, nt, "triangles")?;
        mesh_out(Mesh::from_flat(positions, triangles)?, out);
        Ok(())
    })
}

/// The number of values in `count` rows of 3, refused when `count` is above `limit` before
/// the arrays are touched (past the limit they would be read and copied only to be refused).
pub(super) fn values(count: usize, limit: usize, what: &str, unit: &str) -> Result<usize, Failure> {
    match count.checked_mul(3) {
        Some(n) if count <= limit => Ok(n),
        _ => Err(Failure::invalid(format!(
            "{what} {count} is above the limit of {limit} {unit}"
        ))),
    }
}

/// Reads a Wavefront OBJ file (NUL-terminated path; polygons are fan-triangulated, vertex
/// order is the file's). `WEFT_ERR_IO` when the file cannot be read, `WEFT_ERR_INVALID_MESH`
/// when it is malformed (the message names the line). On success `*out` receives a new
/// handle to free with `weft_mesh_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_from_obj(
    path: *const c_char,
    out: *mut *mut weft_mesh,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let path = boundary::path(path)?;
        mesh_out(crate::io::read_obj(&path)?, out);
        Ok(())
    })
}

/// Reads an OBJ, OFF or STL file, chosen by the extension (`.off` is OFF, `.stl` ASCII or
/// binary STL, anything else OBJ); otherwise as `weft_mesh_from_obj`.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_from_file(
    path: *const c_char,
    out: *mut *mut weft_mesh,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let path = boundary::path(path)?;
        mesh_out(Mesh::from_file(&path)?, out);
        Ok(())
    })
}

/// Releases a mesh. NULL is a no-op. Solvers built from the mesh stay valid (they own a copy).
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_free(mesh: *mut weft_mesh) {
    ffi_value((), || free_handle(mesh, "mesh"))
}

/// The number of vertices; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_vertex_count(mesh: *const weft_mesh) -> usize {
    query(mesh, "mesh", 0, |m| m.inner.vertex_count())
}

/// The number of triangles; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_triangle_count(mesh: *const weft_mesh) -> usize {
    query(mesh, "mesh", 0, |m| m.inner.triangle_count())
}

/// Checks that the mesh can be flattened: `WEFT_OK` for a valid disk; otherwise the status
/// of the first problem (`WEFT_ERR_INVALID_MESH` for degenerate, duplicate, non-manifold or
/// inconsistently oriented elements, `WEFT_ERR_NOT_DISK` for other topology) with a message
/// naming the offending vertex or face. Unreferenced vertices are allowed.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_validate(mesh: *const weft_mesh) -> weft_status {
    ffi_call(|| {
        let mesh = reference(mesh, "mesh")?;
        match mesh.inner.validate().first_error() {
            Some(e) => Err(e.into()),
            None => Ok(()),
        }
    })
}

/// Copies the positions into `positions_out` (`capacity x 3` doubles, x y z per vertex).
/// Count: `weft_mesh_vertex_count`. The getter protocol of the header's preamble: (NULL, 0)
/// is a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer untouched) below the count.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_get_positions(
    mesh: *const weft_mesh,
    positions_out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let m = &reference(mesh, "mesh")?.inner;
        let rows = Rows::new("positions_out", 3, "vertices", "weft_mesh_vertex_count");
        write_array(positions_out, capacity, m.vertex_count(), &rows, || {
            m.positions().iter().flatten().copied()
        })
    })
}

/// Copies the triangles into `triangles_out` (`capacity x 3` vertex indices).
/// Count: `weft_mesh_triangle_count`. Otherwise as `weft_mesh_get_positions`.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_get_triangles(
    mesh: *const weft_mesh,
    triangles_out: *mut u32,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let m = &reference(mesh, "mesh")?.inner;
        let rows = Rows::new("triangles_out", 3, "triangles", "weft_mesh_triangle_count");
        write_array(triangles_out, capacity, m.triangle_count(), &rows, || {
            m.triangles().iter().flatten().copied()
        })
    })
}
