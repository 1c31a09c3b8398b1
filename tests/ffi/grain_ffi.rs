//! Grain control through the C ABI: the report equals the Rust API's bit for bit; bad
//! values get statuses naming them and leave the outputs untouched.

use std::ffi::CStr;
use std::ptr::null_mut;
use weft::ffi::*;
use weft::{generate, Constraints, Solver, SolverOptions};

fn last_error() -> String {
    unsafe { CStr::from_ptr(weft_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

fn c_mesh(mesh: &weft::Mesh) -> *mut weft_mesh {
    let p: Vec<f64> = mesh.positions().iter().flatten().copied().collect();
    let t: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
    let mut out = null_mut();
    let s = unsafe { weft_mesh_new(p.as_ptr(), p.len() / 3, t.as_ptr(), t.len() / 3, &mut out) };
    assert_eq!(s, weft_status::WEFT_OK);
    out
}

fn fine() -> SolverOptions {
    SolverOptions {
        tolerance: 1e-9,
        max_iterations: 5000,
        ..SolverOptions::default()
    }
}

#[test]
fn grain_report_matches_the_rust_api() {
    let (mesh, _) = generate::cylinder_patch(12, 16, 1.0, 2.0, 3.0);
    let at = generate::grid_index(12, 3, 5);
    let mut c = Constraints::new();
    c.set_grain([0.0, 1.0, 0.0], Some(at));
    let mut rust = Solver::new(&mesh, &c, &fine()).unwrap();
    rust.flatten().unwrap();
    let want = rust.grain_report().unwrap();

    let m = c_mesh(&mesh);
    let mut cc = null_mut();
    let mut s = null_mut();
    let mut got = weft_grain_report::default();
    let mut options = weft_solver_options_default();
    options.tolerance = 1e-9;
    options.max_iterations = 5000;
    unsafe {
        assert_eq!(weft_constraints_new(&mut cc), weft_status::WEFT_OK);
        assert_eq!(
            weft_constraints_set_grain(cc, 0.0, 1.0, 0.0, at as i64),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_solver_new(m, cc, &options, &mut s),
            weft_status::WEFT_OK
        );
        assert_eq!(weft_solver_flatten(s, null_mut()), weft_status::WEFT_OK);
        assert_eq!(weft_solver_grain(s, &mut got), weft_status::WEFT_OK);
        let mut e = weft_error_summary::default();
        assert_eq!(weft_solver_error(s, &mut e), weft_status::WEFT_OK);
        println!("C grain {got:?}, error_avg {:e}", e.error_avg);
        assert!(e.error_avg <= 1e-12, "{e:?}");
        weft_solver_free(s);
        weft_constraints_free(cc);
        weft_mesh_free(m);
    }
    assert_eq!(got.vertex, at);
    assert_eq!(
        got.direction.map(f64::to_bits),
        want.direction.map(f64::to_bits)
    );
    assert_eq!(got.angle_deg.to_bits(), want.angle_deg.to_bits());
    assert!(got.angle_deg <= 0.5, "{got:?}");
}

#[test]
fn bad_grains_are_refused_naming_the_value() {
    let (mesh, _) = generate::cylinder_patch(4, 4, 1.0, 2.0, 3.0);
    let m = c_mesh(&mesh);
    let mut cc = null_mut();
    unsafe {
        assert_eq!(weft_constraints_new(&mut cc), weft_status::WEFT_OK);
        for (x, y, z, v, needle) in [
            (0.0, 0.0, 0.0, -1, "(0, 0, 0)"),
            (f64::INFINITY, 0.0, 1.0, -1, "inf"),
            (0.0, 1.0, 0.0, -7, "-7"),
            (0.0, 1.0, 0.0, 1 << 40, "1099511627776"),
        ] {
            assert_eq!(
                weft_constraints_set_grain(cc, x, y, z, v),
                weft_status::WEFT_ERR_INVALID_ARGUMENT
            );
            assert!(last_error().contains(needle), "{needle}: {}", last_error());
        }
        // The refused calls set nothing: the solver has no grain.
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, cc, std::ptr::null(), &mut s),
            weft_status::WEFT_OK
        );
        assert_eq!(weft_solver_flatten(s, null_mut()), weft_status::WEFT_OK);
        let mut r = weft_grain_report {
            vertex: 77,
            ..Default::default()
        };
        assert_eq!(
            weft_solver_grain(s, &mut r),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("no grain"), "{}", last_error());
        assert_eq!(r.vertex, 77);
        weft_solver_free(s);

        let curve = [0u32, 2];
        assert_eq!(
            weft_constraints_set_grain_curve(cc, curve.as_ptr(), 1),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert_eq!(
            weft_constraints_set_grain_curve(cc, curve.as_ptr(), 2),
            weft_status::WEFT_OK
        );
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, cc, std::ptr::null(), &mut s),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(
            last_error().contains("vertices 0 and 2 share no edge"),
            "{}",
            last_error()
        );
        assert!(s.is_null());
        weft_constraints_free(cc);
        weft_mesh_free(m);
    }
}
