//! `weft_cut`: a mesh cut open into a disk (automatically or along user seams), its vertex
//! map, seam pairs, seam report and OBJ write-back. Thin wrappers over `crate::mesh::cut`
//! and `crate::seams`.

use super::boundary::{
    self, check_capacity, ffi_call, ffi_value, free_handle, new_handle, output, query, reference,
    slice, uv_rows, write_array, Failure, Out, Rows,
};
use super::mesh::weft_mesh;
use super::status::weft_status;
use crate::mesh::{cut_along, cut_to_disk, cut_to_disk_along, CutMesh};
use std::ffi::c_char;

/// A mesh cut open, with the way back to the original. Its cut mesh (from
/// `weft_cut_get_mesh`) has the original faces in the original order with renumbered
/// corners; cut vertex v < original vertex count is original vertex v, extra copies of seam
/// vertices follow. Create with `weft_mesh_cut_to_disk` / `weft_mesh_cut_along`, release
/// with `weft_cut_free`.
#[allow(non_camel_case_types)]
pub struct weft_cut {
    inner: CutMesh,
}

fn cut_out(cut: CutMesh, out: Out<*mut weft_cut>) {
    out.write(new_handle(weft_cut { inner: cut }));
}

/// Cuts `mesh` open into a topological disk automatically: several boundary loops (a tube)
/// are joined by shortest edge paths, a closed genus-0 surface is slit along the shortest
/// edge path between two far vertices, handles are cut along a minimal tree-cotree cut
/// graph. A disk comes back uncut (no seams). `WEFT_ERR_INVALID_MESH` for malformed input
/// (degenerate, non-manifold, inconsistently oriented; the message names the element),
/// `WEFT_ERR_NOT_DISK` for several components. On success `*out` receives a handle to free
/// with `weft_cut_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_cut_to_disk(
    mesh: *const weft_mesh,
    out: *mut *mut weft_cut,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let mesh = reference(mesh, "mesh")?;
        cut_out(cut_to_disk(&mesh.inner)?, out);
        Ok(())
    })
}

/// Cuts `mesh` open along user seams. Seam i is the edge path of `seam_lengths[i]` (at least
/// 2) vertex indices taken in turn from `seam_vertices` (the sum of the lengths in all);
/// consecutive vertices must share an edge, a closed seam repeats its first vertex at the
/// end. `seam_vertices` and `seam_lengths` may be NULL when `seam_count` is 0. With
/// `complete_to_disk` false the cut is exactly the seams (the result may not be a disk; the
/// solver then fails with `WEFT_ERR_NOT_DISK`); with true, automatic cuts as in
/// `weft_mesh_cut_to_disk` are added after the seams until the mesh is a disk
/// (`WEFT_ERR_NOT_DISK` when the seams split it into pieces). A bad seam is
/// `WEFT_ERR_INVALID_ARGUMENT`; the message names the seam, the position and the vertex pair.
/// On success `*out` receives a handle to free with `weft_cut_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_cut_along(
    mesh: *const weft_mesh,
    seam_vertices: *const u32,
    seam_lengths: *const usize,
    seam_count: usize,
    complete_to_disk: bool,
    out: *mut *mut weft_cut,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let mesh = reference(mesh, "mesh")?;
        let mut seams = Vec::with_capacity(seam_count.min(1 << 20));
        if seam_count > 0 {
            let lengths = slice(seam_lengths, seam_count, "seam_lengths")?;
            let total = lengths
                .iter()
                .try_fold(0usize, |s, &l| s.checked_add(l))
                .ok_or_else(|| Failure::invalid("the seam lengths overflow"))?;
            let vertices = slice(seam_vertices, total, "seam_vertices")?;
            let mut start = 0;
            for &l in lengths {
                seams.push(vertices[start..start + l].to_vec());
                start += l;
            }
        }
        let cut = if complete_to_disk {
            cut_to_disk_along(&mesh.inner, &seams)?
        } else {
            cut_along(&mesh.inner, &seams)?
        };
        cut_out(cut, out);
        Ok(())
    })
}

/// Releases a cut. NULL is a no-op. Meshes obtained from it stay valid.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_free(cut: *mut weft_cut) {
    ffi_value((), || free_handle(cut, "cut"))
}

/// The cut mesh as a new mesh handle (a copy; free it with `weft_mesh_free`): flatten it
/// with `weft_solver_new`, query errors and isolines on it like any mesh.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_get_mesh(
    cut: *const weft_cut,
    out: *mut *mut weft_mesh,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let cut = reference(cut, "cut")?;
        out.write(new_handle(weft_mesh {
            inner: cut.inner.mesh().clone(),
        }));
        Ok(())
    })
}

/// The number of vertices of the cut mesh; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_vertex_count(cut: *const weft_cut) -> usize {
    query(cut, "cut", 0, |c| c.inner.mesh().vertex_count())
}

/// The number of vertices of the original mesh; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_original_vertex_count(cut: *const weft_cut) -> usize {
    query(cut, "cut", 0, |c| c.inner.original_vertex_count())
}

/// Copies the vertex map into `map_out` (`capacity` uint32: per cut vertex, its original
/// vertex). Count: `weft_cut_vertex_count`. The getter protocol of the header's preamble:
/// (NULL, 0) is a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer untouched) below the count.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_get_vertex_map(
    cut: *const weft_cut,
    map_out: *mut u32,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let map = reference(cut, "cut")?.inner.vertex_map();
        let rows = Rows::new("map_out", 1, "vertices", "weft_cut_vertex_count");
        write_array(map_out, capacity, map.len(), &rows, || map.iter().copied())
    })
}

/// The number of seam pairs (cut edges); 0 for NULL or an uncut mesh.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_seam_pair_count(cut: *const weft_cut) -> usize {
    query(cut, "cut", 0, |c| c.inner.seam_edges().len())
}

/// Copies the seam pairs into `pairs_out` (`capacity x 6` uint32 per pair: the original
/// edge a b in the seam's direction, the left side's cut vertices of a and b, the right
/// side's cut vertices of a and b). The left side is the face whose edge runs a -> b, the
/// right side the face running b -> a. Pairs are listed seam by seam, in path order.
/// Count: `weft_cut_seam_pair_count`. Otherwise as `weft_cut_get_vertex_map`.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_get_seam_pairs(
    cut: *const weft_cut,
    pairs_out: *mut u32,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let pairs = reference(cut, "cut")?.inner.seam_edges();
        let rows = Rows::new("pairs_out", 6, "pairs", "weft_cut_seam_pair_count");
        let values = || {
            pairs.iter().flat_map(|e| {
                [
                    e.original[0],
                    e.original[1],
                    e.left[0],
                    e.left[1],
                    e.right[0],
                    e.right[1],
                ]
            })
        };
        write_array(pairs_out, capacity, pairs.len(), &rows, values)
    })
}

/// The number of seams (user seams first, then automatic ones); 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_seam_count(cut: *const weft_cut) -> usize {
    query(cut, "cut", 0, |c| c.inner.seams().len())
}

/// Copies, per seam, its range of seam pairs into `ranges_out` (`capacity x 2` size_t:
/// first pair index, pair count) and whether it is a user seam into `is_user_out`
/// (`capacity` bools; may be NULL). Count: `weft_cut_seam_count`. Otherwise as
/// `weft_cut_get_vertex_map` (both buffers are checked before either is written).
#[no_mangle]
pub unsafe extern "C" fn weft_cut_get_seams(
    cut: *const weft_cut,
    ranges_out: *mut usize,
    is_user_out: *mut bool,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let seams = reference(cut, "cut")?.inner.seams();
        let n = seams.len();
        let ranges = Rows::new("ranges_out", 2, "seams", "weft_cut_seam_count");
        let user = Rows::new("is_user_out", 1, "seams", "weft_cut_seam_count");
        check_capacity(ranges_out, capacity, n, &ranges)?;
        if !is_user_out.is_null() {
            check_capacity(is_user_out, capacity, n, &user)?;
        }
        write_array(ranges_out, capacity, n, &ranges, || {
            seams.iter().flat_map(|s| [s.edges.start, s.edges.len()])
        })?;
        if is_user_out.is_null() {
            return Ok(());
        }
        write_array(is_user_out, capacity, n, &user, || {
            seams
                .iter()
                .map(|s| s.origin == crate::mesh::SeamOrigin::User)
        })
    })
}

/// The seam report of a flattening `uv` of the cut mesh (`vertex_count x 2` doubles;
/// `vertex_count` must equal `weft_cut_vertex_count`, checked before `uv` is read): per
/// seam 4 doubles in `report_out` (`capacity x 4`): the 3D length, the uv length of the
/// left side, of the right side, and left minus right. Sewn seams match when the
/// difference is 0. Count: `weft_cut_seam_count`. `WEFT_ERR_INVALID_ARGUMENT` for a wrong
/// vertex count or a non-finite uv (naming the vertex, also for a size query); otherwise
/// as `weft_cut_get_vertex_map`.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_seam_report(
    cut: *const weft_cut,
    uv: *const f64,
    vertex_count: usize,
    report_out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let cut = reference(cut, "cut")?;
        let expected = cut.inner.mesh().vertex_count();
        let uv = uv_rows(uv, vertex_count, expected, "the cut mesh")?;
        let report = crate::seams::seam_report(&cut.inner, &uv)?;
        let rows = Rows::new("report_out", 4, "seams", "weft_cut_seam_count");
        write_array(report_out, capacity, report.len(), &rows, || {
            report
                .iter()
                .flat_map(|s| [s.length_3d, s.left_uv, s.right_uv, s.difference])
        })
    })
}

/// Writes the original mesh with the flattening `uv` of the cut mesh (`vertex_count x 2`
/// doubles, `vertex_count` = `weft_cut_vertex_count`) as per-corner texture coordinates to
/// the OBJ file `path` (NUL-terminated): one `v` per original vertex, one `vt` per cut
/// vertex, faces `f a/ta b/tb c/tc` in the original order. `WEFT_ERR_INVALID_ARGUMENT` for
/// a bad uv, `WEFT_ERR_IO` when the file cannot be written.
#[no_mangle]
pub unsafe extern "C" fn weft_cut_write_obj(
    cut: *const weft_cut,
    uv: *const f64,
    vertex_count: usize,
    path: *const c_char,
) -> weft_status {
    ffi_call(|| {
        let cut = reference(cut, "cut")?;
        let path = boundary::path(path)?;
        let expected = cut.inner.mesh().vertex_count();
        let uv = uv_rows(uv, vertex_count, expected, "the cut mesh")?;
        crate::io::obj::write_obj_cut(&path, &cut.inner, &uv)?;
        Ok(())
    })
}
