//! The cut C API called from Rust: a tube cut to a disk and flattened through the C calls
//! (developable, seams matching), the vertex map and seam pairs equal to the Rust API's,
//! user seams, bad seams naming the pair, NULL / short-buffer paths, the OBJ write-back.

use crate::cut_common::*;
use crate::ffi_common::{c_mesh, last_error};
use std::ffi::CString;
use std::ptr::{null, null_mut};
use weft::ffi::*;

#[test]
fn tube_cut_and_flattened_through_the_c_api() {
    let (n, m, h) = (20, 6, 1.5);
    let tube = tube(n, m, 1.0, h);
    let mesh = c_mesh(&tube);
    assert_eq!(
        unsafe { weft_mesh_validate(mesh) },
        weft_status::WEFT_ERR_NOT_DISK
    );
    assert!(last_error().contains("--auto-cut"), "{}", last_error());

    let mut cut = null_mut();
    assert_eq!(
        unsafe { weft_mesh_cut_to_disk(mesh, &mut cut) },
        weft_status::WEFT_OK
    );
    let nv = unsafe { weft_cut_vertex_count(cut) };
    assert_eq!(nv, n * (m + 1) + m + 1);
    assert_eq!(unsafe { weft_cut_original_vertex_count(cut) }, n * (m + 1));

    // Same as the Rust API.
    let rust = weft::mesh::cut_to_disk(&tube).unwrap();
    let mut map = vec![0u32; nv];
    assert_eq!(
        unsafe { weft_cut_get_vertex_map(cut, map.as_mut_ptr(), nv) },
        weft_status::WEFT_OK
    );
    assert_eq!(map, rust.vertex_map());
    let pairs = unsafe { weft_cut_seam_pair_count(cut) };
    assert_eq!(pairs, m);
    let mut flat = vec![0u32; 6 * pairs];
    assert_eq!(
        unsafe { weft_cut_get_seam_pairs(cut, flat.as_mut_ptr(), pairs) },
        weft_status::WEFT_OK
    );
    for (row, e) in flat.chunks_exact(6).zip(rust.seam_edges()) {
        assert_eq!(row, [e.original, e.left, e.right].concat().as_slice());
        assert_eq!(map[row[2] as usize], row[0]);
        assert_eq!(map[row[4] as usize], row[0]);
        assert_eq!(map[row[3] as usize], row[1]);
        assert_eq!(map[row[5] as usize], row[1]);
    }
    let seams = unsafe { weft_cut_seam_count(cut) };
    assert_eq!(seams, 1);
    let mut ranges = [9usize; 2];
    let mut user = [true; 1];
    assert_eq!(
        unsafe { weft_cut_get_seams(cut, ranges.as_mut_ptr(), user.as_mut_ptr(), 1) },
        weft_status::WEFT_OK
    );
    assert_eq!((ranges, user), ([0, m], [false]));

    // Flatten the cut mesh with the solver API.
    let mut cut_mesh = null_mut();
    assert_eq!(
        unsafe { weft_cut_get_mesh(cut, &mut cut_mesh) },
        weft_status::WEFT_OK
    );
    assert_eq!(
        unsafe { weft_mesh_validate(cut_mesh) },
        weft_status::WEFT_OK
    );
    let mut options = weft_solver_options_default();
    options.tolerance = 1e-10;
    options.max_iterations = 2000;
    let mut solver = null_mut();
    assert_eq!(
        unsafe { weft_solver_new(cut_mesh, null(), &options, &mut solver) },
        weft_status::WEFT_OK
    );
    assert_eq!(
        unsafe { weft_solver_flatten(solver, null_mut()) },
        weft_status::WEFT_OK
    );
    let mut uv = vec![0.0; 2 * nv];
    assert_eq!(
        unsafe { weft_solver_get_uv(solver, uv.as_mut_ptr(), nv) },
        weft_status::WEFT_OK
    );
    let mut report = [0.0; 4];
    assert_eq!(
        unsafe { weft_cut_seam_report(cut, uv.as_ptr(), nv, report.as_mut_ptr(), 1) },
        weft_status::WEFT_OK
    );
    assert!((report[0] - h).abs() < 1e-12, "{report:?}");
    assert!(
        (report[1] - h).abs() < 1e-6 && (report[2] - h).abs() < 1e-6,
        "{report:?}"
    );
    assert!(report[3].abs() < 1e-6, "{report:?}");

    // Short buffers and bad arguments leave the outputs alone.
    let mut small = [7.0; 4];
    assert_eq!(
        unsafe { weft_cut_seam_report(cut, uv.as_ptr(), nv, small.as_mut_ptr(), 0) },
        weft_status::WEFT_ERR_BUFFER_TOO_SMALL
    );
    assert_eq!(
        unsafe { weft_cut_seam_report(cut, uv.as_ptr(), nv - 1, small.as_mut_ptr(), 1) },
        weft_status::WEFT_ERR_INVALID_ARGUMENT
    );
    assert_eq!(small, [7.0; 4]);
    let mut short = vec![5u32; nv - 1];
    assert_eq!(
        unsafe { weft_cut_get_vertex_map(cut, short.as_mut_ptr(), nv - 1) },
        weft_status::WEFT_ERR_BUFFER_TOO_SMALL
    );
    assert!(short.iter().all(|&x| x == 5));

    // Write back on the original mesh.
    let dir = std::env::temp_dir().join(format!("weft-cut-ffi-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tube.obj");
    let c_path = CString::new(path.to_str().unwrap()).unwrap();
    assert_eq!(
        unsafe { weft_cut_write_obj(cut, uv.as_ptr(), nv, c_path.as_ptr()) },
        weft_status::WEFT_OK
    );
    let back = weft::io::read_obj(&path).unwrap();
    assert_eq!(back.triangles(), tube.triangles());
    std::fs::remove_dir_all(dir).unwrap();

    unsafe {
        weft_solver_free(solver);
        weft_mesh_free(cut_mesh);
        weft_cut_free(cut);
        weft_mesh_free(mesh);
    }
}

#[test]
fn user_seams_through_the_c_api() {
    let (n, m) = (10, 4);
    let tube = tube(n, m, 1.0, 1.0);
    let mesh = c_mesh(&tube);
    // Two seams: a straight generator at i = 0 (m edges) and a 2-edge slit away from the
    // boundary (rings 1 to 3 at i = 5).
    let generator: Vec<u32> = (0..=m).map(|j| (j * n) as u32).collect();
    let slit = [(n + 5) as u32, (2 * n + 5) as u32, (3 * n + 5) as u32];
    let vertices: Vec<u32> = generator.iter().chain(&slit).copied().collect();
    let lengths = [generator.len(), slit.len()];
    let mut cut = null_mut();
    assert_eq!(
        unsafe {
            weft_mesh_cut_along(
                mesh,
                vertices.as_ptr(),
                lengths.as_ptr(),
                2,
                false,
                &mut cut,
            )
        },
        weft_status::WEFT_OK
    );
    assert_eq!(unsafe { weft_cut_seam_pair_count(cut) }, m + 2);
    let mut ranges = [0usize; 4];
    assert_eq!(
        unsafe { weft_cut_get_seams(cut, ranges.as_mut_ptr(), null_mut(), 2) },
        weft_status::WEFT_OK
    );
    assert_eq!(ranges, [0, m, m, 2]);
    // The slit is a hole: cut exactly, not yet a disk.
    let mut cut_mesh = null_mut();
    assert_eq!(
        unsafe { weft_cut_get_mesh(cut, &mut cut_mesh) },
        weft_status::WEFT_OK
    );
    assert_eq!(
        unsafe { weft_mesh_validate(cut_mesh) },
        weft_status::WEFT_ERR_NOT_DISK
    );
    // complete_to_disk joins it to the boundary.
    let mut whole = null_mut();
    assert_eq!(
        unsafe {
            weft_mesh_cut_along(
                mesh,
                vertices.as_ptr(),
                lengths.as_ptr(),
                2,
                true,
                &mut whole,
            )
        },
        weft_status::WEFT_OK
    );
    let mut whole_mesh = null_mut();
    assert_eq!(
        unsafe { weft_cut_get_mesh(whole, &mut whole_mesh) },
        weft_status::WEFT_OK
    );
    assert_eq!(
        unsafe { weft_mesh_validate(whole_mesh) },
        weft_status::WEFT_OK
    );
    assert!(unsafe { weft_cut_seam_count(whole) } >= 3);

    // A pair that shares no edge is named; *out is untouched.
    let bad = [0u32, 1, 25];
    let mut untouched = 0x1 as *mut weft_cut;
    assert_eq!(
        unsafe {
            weft_mesh_cut_along(
                mesh,
                bad.as_ptr(),
                [3usize].as_ptr(),
                1,
                false,
                &mut untouched,
            )
        },
        weft_status::WEFT_ERR_INVALID_ARGUMENT
    );
    assert_eq!(untouched, 0x1 as *mut weft_cut);
    assert!(
        last_error().contains("vertices 1 and 25"),
        "{}",
        last_error()
    );
    // NULL arrays with seams, NULL mesh, NULL out.
    assert_eq!(
        unsafe { weft_mesh_cut_along(mesh, null(), lengths.as_ptr(), 2, false, &mut untouched) },
        weft_status::WEFT_ERR_NULL_ARGUMENT
    );
    assert_eq!(
        unsafe { weft_mesh_cut_to_disk(null(), &mut untouched) },
        weft_status::WEFT_ERR_NULL_ARGUMENT
    );
    assert_eq!(
        unsafe { weft_mesh_cut_to_disk(mesh, null_mut()) },
        weft_status::WEFT_ERR_NULL_ARGUMENT
    );
    // No seams at all: allowed with NULL arrays (an identity cut).
    let mut none = null_mut();
    assert_eq!(
        unsafe { weft_mesh_cut_along(mesh, null(), null(), 0, false, &mut none) },
        weft_status::WEFT_OK
    );
    assert_eq!(unsafe { weft_cut_seam_pair_count(none) }, 0);
    assert_eq!(unsafe { weft_cut_vertex_count(null()) }, 0);
    unsafe {
        weft_cut_free(null_mut());
        weft_cut_free(none);
        weft_mesh_free(whole_mesh);
        weft_cut_free(whole);
        weft_mesh_free(cut_mesh);
        weft_cut_free(cut);
        weft_mesh_free(mesh);
    }
}
