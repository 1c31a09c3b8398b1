//! The C ABI's statuses for constraints that collapse vertices and for meshes too
//! ill-conditioned to flatten: specific codes, messages naming the vertices or face.

use std::ffi::CStr;
use std::ptr::{null, null_mut};
use weft::ffi::*;

fn last_error() -> String {
    unsafe { CStr::from_ptr(weft_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

/// A flat `cells` × 1 strip, `width` wide and 1 long, split along the (i, 0)–(i + 1, 1)
/// diagonals.
fn strip(cells: u32, width: f64) -> (Vec<f64>, Vec<u32>) {
    let mut p = Vec::new();
    for j in 0..2 {
        for i in 0..=cells {
            p.extend([i as f64 / cells as f64, width * j as f64, 0.0]);
        }
    }
    let n = cells + 1;
    let mut t = Vec::new();
    for i in 0..cells {
        t.extend([i, i + 1, i + n + 1, i, i + n + 1, i + n]);
    }
    (p, t)
}

unsafe fn mesh(p: &[f64], t: &[u32]) -> *mut weft_mesh {
    let mut m = null_mut();
    assert_eq!(
        weft_mesh_new(p.as_ptr(), p.len() / 3, t.as_ptr(), t.len() / 3, &mut m),
        weft_status::WEFT_OK
    );
    m
}

/// Before, same_u and same_v on both ends of an edge were accepted and collapsed a face.
#[test]
fn collapsing_constraints_are_weft_err_invalid_constraints() {
    let (p, t) = strip(4, 1.0);
    unsafe {
        let m = mesh(&p, &t);
        let mut c = null_mut();
        assert_eq!(weft_constraints_new(&mut c), weft_status::WEFT_OK);
        // Vertices 1 and 2 are the two ends of the edge of faces 0 and 2.
        let ends = [1u32, 2];
        assert_eq!(
            weft_constraints_same_u(c, ends.as_ptr(), 2),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_constraints_same_v(c, ends.as_ptr(), 2),
            weft_status::WEFT_OK
        );
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, c, null(), &mut s),
            weft_status::WEFT_ERR_INVALID_CONSTRAINTS
        );
        assert!(s.is_null());
        let message = last_error();
        assert!(message.contains("vertices 1 and 2"), "{message}");
        assert!(message.contains("conflicting constraints"), "{message}");
        assert_eq!(
            CStr::from_ptr(weft_status_name(RawStatus(10))).to_str(),
            Ok("WEFT_ERR_INVALID_CONSTRAINTS")
        );
        weft_constraints_free(c);
        weft_mesh_free(m);
    }
}

/// Before, this strip flattened to "converged" garbage (error_avg 7.2e15) with WEFT_OK.
#[test]
fn a_thin_strip_is_weft_err_ill_conditioned() {
    let (p, t) = strip(100, 1e-7);
    unsafe {
        let m = mesh(&p, &t);
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, null(), null(), &mut s),
            weft_status::WEFT_OK
        );
        let mut r = weft_report::default();
        assert_eq!(
            weft_solver_flatten(s, &mut r),
            weft_status::WEFT_ERR_ILL_CONDITIONED
        );
        let message = last_error();
        assert!(message.contains("too ill-conditioned"), "{message}");
        assert!(
            message.contains("whose longest edge is 1.0e5 times its height"),
            "{message}"
        );
        assert_eq!(
            CStr::from_ptr(weft_status_name(RawStatus(11))).to_str(),
            Ok("WEFT_ERR_ILL_CONDITIONED")
        );
        weft_solver_free(s);
        weft_mesh_free(m);
    }
}
