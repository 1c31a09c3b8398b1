//! The C ABI called directly from Rust: results bit-identical to the Rust API, the NULL /
//! short-buffer / bad-mesh paths, cancellation and continuation, options checking.

use crate::ffi_common::last_error;
use std::ffi::{c_int, c_void, CStr};
use std::ptr::{null, null_mut};
use weft::ffi::*;

/// A (nx+1) x (ny+1) vertex grid on z = f(x, y), two triangles per cell.
fn grid(nx: u32, ny: u32, f: impl Fn(f64, f64) -> [f64; 3]) -> (Vec<f64>, Vec<u32>) {
    let mut p = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            p.extend(f(i as f64 / nx as f64, j as f64 / ny as f64));
        }
    }
    let mut t = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let a = j * (nx + 1) + i;
            let (b, c, d) = (a + 1, a + nx + 1, a + nx + 2);
            t.extend([a, b, d, a, d, c]);
        }
    }
    (p, t)
}

fn cylinder(nx: u32, ny: u32) -> (Vec<f64>, Vec<u32>) {
    grid(nx, ny, |x, y| {
        let a = 2.0 * x; // 2 radians of a unit-radius cylinder: developable
        [a.cos(), a.sin(), 1.5 * y]
    })
}

unsafe fn mesh(p: &[f64], t: &[u32]) -> *mut weft_mesh {
    let mut m = null_mut();
    assert_eq!(
        weft_mesh_new(p.as_ptr(), p.len() / 3, t.as_ptr(), t.len() / 3, &mut m),
        weft_status::WEFT_OK,
        "{}",
        last_error()
    );
    m
}

#[test]
fn c_api_uv_is_bit_identical_to_the_rust_api() {
    let (p, t) = cylinder(24, 12);
    let rust_mesh = weft::Mesh::from_flat(&p, &t).unwrap();
    let options = weft::SolverOptions {
        max_iterations: 200,
        ..Default::default()
    };
    let mut rust = weft::Solver::new(&rust_mesh, &weft::Constraints::new(), &options).unwrap();
    let rust_report = rust.flatten().unwrap();
    let rust_uv: Vec<f64> = rust.uv().iter().flatten().copied().collect();

    unsafe {
        let m = mesh(&p, &t);
        let mut o = weft_solver_options_default();
        o.max_iterations = 200;
        let mut s = null_mut();
        assert_eq!(weft_solver_new(m, null(), &o, &mut s), weft_status::WEFT_OK);
        let mut report = weft_report::default();
        assert_eq!(weft_solver_flatten(s, &mut report), weft_status::WEFT_OK);
        let mut uv = vec![f64::NAN; 2 * weft_solver_vertex_count(s)];
        assert_eq!(
            weft_solver_get_uv(s, uv.as_mut_ptr(), uv.len() / 2),
            weft_status::WEFT_OK
        );
        assert_eq!(
            uv.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            rust_uv.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(report.iterations, rust_report.iterations);
        assert_eq!(report.objective.to_bits(), rust_report.objective.to_bits());
        let mut e = weft_error_summary::default();
        assert_eq!(weft_solver_error(s, &mut e), weft_status::WEFT_OK);
        assert_eq!(e.error_avg.to_bits(), rust.error().error_avg.to_bits());
        assert!(
            e.error_avg < 1e-8,
            "developable cylinder patch: error_avg {}",
            e.error_avg
        );
        assert_eq!(e.flipped, 0);
        let history_len = weft_solver_objective_history_length(s);
        assert!(history_len > weft_solver_iterations(s) as usize);
        let mut history = vec![0.0; history_len];
        assert_eq!(
            weft_solver_objective_history(s, history.as_mut_ptr(), history.len()),
            weft_status::WEFT_OK
        );
        assert_eq!(history, rust.objective_history());
        weft_solver_free(s);
        weft_mesh_free(m);
    }
}

#[test]
fn struct_layouts_match_the_c_test() {
    use std::mem::{offset_of, size_of};
    // The same numbers are asserted by tests/c/test_weft.c against the header.
    assert_eq!(
        (
            size_of::<weft_report>(),
            offset_of!(weft_report, converged),
            offset_of!(weft_report, seconds)
        ),
        (32, 4, 24)
    );
    assert_eq!(
        (
            size_of::<weft_error_summary>(),
            offset_of!(weft_error_summary, flipped),
            offset_of!(weft_error_summary, max_shear_deg)
        ),
        (48, 32, 40)
    );
    assert_eq!(
        (
            size_of::<weft_face_metrics>(),
            offset_of!(weft_face_metrics, flipped)
        ),
        (48, 40)
    );
    if size_of::<usize>() == 8 {
        assert_eq!(
            (
                size_of::<weft_solver_options>(),
                offset_of!(weft_solver_options, tolerance),
                offset_of!(weft_solver_options, anderson_history),
                offset_of!(weft_solver_options, progress),
                offset_of!(weft_solver_options, user_data)
            ),
            (56, 8, 36, 40, 48)
        );
    }
    assert_eq!((size_of::<weft_status>(), size_of::<RawMethod>()), (4, 4));
}

#[test]
fn flat_grid_is_a_perfect_chebyshev_map() {
    let (p, t) = grid(10, 7, |x, y| [2.0 * x, y, 0.0]);
    unsafe {
        let m = mesh(&p, &t);
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, null(), null(), &mut s),
            weft_status::WEFT_OK
        );
        weft_mesh_free(m); // the solver owns a copy
        let mut r = weft_report::default();
        assert_eq!(weft_solver_flatten(s, &mut r), weft_status::WEFT_OK);
        assert!(r.converged && r.error_avg < 1e-12, "{r:?}");
        let n = weft_solver_triangle_count(s);
        let mut shear = vec![f64::NAN; n];
        assert_eq!(
            weft_solver_shear_angles(s, shear.as_mut_ptr(), n),
            weft_status::WEFT_OK
        );
        assert!(shear.iter().all(|&a| a < 1e-5), "{shear:?}");
        let mut metrics = vec![weft_face_metrics::default(); n];
        assert_eq!(
            weft_solver_face_metrics(s, metrics.as_mut_ptr(), n),
            weft_status::WEFT_OK
        );
        assert!(metrics.iter().all(|f| (f.stretch_u - 1.0).abs() < 1e-6
            && !f.flipped
            && (f.yarn_angle_deg - 90.0).abs() < 1e-5));
        weft_solver_free(s);
    }
}

#[test]
fn null_arguments_are_reported_and_outputs_untouched() {
    let (p, t) = grid(3, 3, |x, y| [x, y, 0.0]);
    unsafe {
        let sentinel = 0x1234usize as *mut weft_mesh;
        let mut out = sentinel;
        assert_eq!(
            weft_mesh_new(null(), 16, t.as_ptr(), 18, &mut out),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        assert!(last_error().contains("positions"), "{}", last_error());
        assert_eq!(out, sentinel);
        assert_eq!(
            weft_mesh_new(p.as_ptr(), 16, t.as_ptr(), 18, null_mut()),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        assert_eq!(
            weft_mesh_from_obj(null(), &mut out),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        assert_eq!(
            weft_solver_new(null(), null(), null(), &mut null_mut()),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        assert_eq!(
            weft_solver_step(null_mut(), 1, null_mut()),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        assert_eq!(
            weft_solver_error(null(), null_mut()),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        assert_eq!(
            weft_constraints_pin_uv(null_mut(), 0, 0.0, 0.0),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        assert_eq!(weft_mesh_vertex_count(null()), 0);
        assert_eq!(weft_solver_iterations(null()), 0);
        weft_mesh_free(null_mut());
        weft_solver_free(null_mut());
        weft_constraints_free(null_mut());
    }
}

#[test]
fn bad_meshes_name_the_face_or_vertex() {
    let (mut p, mut t) = grid(3, 3, |x, y| [x, y, 0.0]);
    unsafe {
        let mut out = null_mut();
        t[3 * 5 + 1] = 99;
        assert_eq!(
            weft_mesh_new(p.as_ptr(), 16, t.as_ptr(), 18, &mut out),
            weft_status::WEFT_ERR_INVALID_MESH
        );
        assert!(last_error().contains("face 5"), "{}", last_error());
        assert!(out.is_null());
        t[3 * 5 + 1] = 6;
        p[3 * 7 + 2] = f64::NAN;
        assert_eq!(
            weft_mesh_new(p.as_ptr(), 16, t.as_ptr(), 18, &mut out),
            weft_status::WEFT_ERR_INVALID_MESH
        );
        assert!(last_error().contains("vertex 7"), "{}", last_error());
        p[3 * 7 + 2] = 0.0;
        // Face 4 degenerate: all three corners equal.
        t[12..15].copy_from_slice(&[2, 2, 2]);
        let m = mesh(&p, &t);
        assert_eq!(weft_mesh_validate(m), weft_status::WEFT_ERR_INVALID_MESH);
        assert!(last_error().contains("face 4"), "{}", last_error());
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, null(), null(), &mut s),
            weft_status::WEFT_ERR_INVALID_MESH
        );
        assert!(s.is_null());
        weft_mesh_free(m);
    }
}

#[test]
fn short_buffers_say_what_is_needed() {
    let (p, t) = grid(4, 4, |x, y| [x, y, 0.0]);
    unsafe {
        let m = mesh(&p, &t);
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, null(), null(), &mut s),
            weft_status::WEFT_OK
        );
        assert_eq!(weft_solver_step(s, 2, null_mut()), weft_status::WEFT_OK);
        let mut uv = vec![-7.0; 2 * 25];
        assert_eq!(
            weft_solver_get_uv(s, uv.as_mut_ptr(), 24),
            weft_status::WEFT_ERR_BUFFER_TOO_SMALL
        );
        assert!(last_error().contains("25"), "{}", last_error());
        assert!(uv.iter().all(|&x| x == -7.0), "written on failure");
        let mut f = vec![0.0; 32];
        assert_eq!(
            weft_solver_face_errors(s, f.as_mut_ptr(), 31),
            weft_status::WEFT_ERR_BUFFER_TOO_SMALL
        );
        assert!(last_error().contains("32"), "{}", last_error());
        let k = weft_solver_objective_history_length(s);
        assert!(k >= 1);
        let mut h = vec![0.0; k];
        assert_eq!(
            weft_solver_objective_history(s, h.as_mut_ptr(), k - 1),
            weft_status::WEFT_ERR_BUFFER_TOO_SMALL
        );
        assert_eq!(
            weft_solver_objective_history(s, h.as_mut_ptr(), k),
            weft_status::WEFT_OK
        );
        weft_solver_free(s);
        weft_mesh_free(m);
    }
}

unsafe extern "C" fn cancel_at_3(iteration: u32, _objective: f64, user_data: *mut c_void) -> c_int {
    *(user_data as *mut u32) += 1;
    (iteration == 3) as c_int
}

#[test]
fn cancel_from_the_callback_then_continue() {
    let (p, t) = cylinder(12, 6);
    unsafe {
        let m = mesh(&p, &t);
        let mut calls = 0u32;
        let mut o = weft_solver_options_default();
        o.progress = Some(cancel_at_3);
        o.user_data = &mut calls as *mut u32 as *mut c_void;
        o.tolerance = 0.0;
        o.max_iterations = 10;
        let mut s = null_mut();
        assert_eq!(weft_solver_new(m, null(), &o, &mut s), weft_status::WEFT_OK);
        // The motion rule at tolerance 0 never stops: every iteration runs (the quality
        // rule would stop this exact cylinder at once).
        assert_eq!(
            weft_solver_set_stop_rule(s, RawStopRule(weft_stop_rule::Motion as u32)),
            weft_status::WEFT_OK
        );
        let mut r = weft_report {
            iterations: 777,
            ..Default::default()
        };
        assert_eq!(
            weft_solver_flatten(s, &mut r),
            weft_status::WEFT_ERR_CANCELLED
        );
        assert_eq!(r.iterations, 777, "report written on failure");
        assert!(
            last_error().contains("after iteration 3"),
            "{}",
            last_error()
        );
        assert_eq!((calls, weft_solver_iterations(s)), (3, 3));
        assert_eq!(weft_solver_flatten(s, &mut r), weft_status::WEFT_OK);
        assert_eq!((r.iterations, weft_solver_iterations(s)), (10, 13));
        assert_eq!(
            weft_solver_set_progress(s, None, null_mut()),
            weft_status::WEFT_OK
        );
        assert_eq!(weft_solver_step(s, 2, &mut r), weft_status::WEFT_OK);
        assert_eq!(calls, 13);
        weft_solver_free(s);
        weft_mesh_free(m);
    }
}

#[test]
fn bad_options_and_constraints_are_invalid_arguments() {
    let (p, t) = grid(3, 3, |x, y| [x, y, 0.0]);
    unsafe {
        let m = mesh(&p, &t);
        let mut s = null_mut();
        let mut o = weft_solver_options_default();
        o.method = RawMethod(42);
        assert_eq!(
            weft_solver_new(m, null(), &o, &mut s),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("42"));
        o = weft_solver_options_default();
        o.tolerance = f64::NAN;
        assert_eq!(
            weft_solver_new(m, null(), &o, &mut s),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        let mut c = null_mut();
        assert_eq!(weft_constraints_new(&mut c), weft_status::WEFT_OK);
        assert_eq!(
            weft_constraints_pin_uv(c, 1, f64::INFINITY, 0.0),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert_eq!(
            weft_constraints_same_u(c, [1u32].as_ptr(), 0),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert_eq!(
            weft_constraints_pin_uv(c, 99, 0.0, 0.0),
            weft_status::WEFT_OK
        ); // checked by the solver
        assert_eq!(
            weft_solver_new(m, c, null(), &mut s),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("99"), "{}", last_error());
        assert!(s.is_null());
        weft_constraints_free(c);
        weft_mesh_free(m);
        assert_eq!(
            CStr::from_ptr(weft_status_name(RawStatus(3))).to_str(),
            Ok("WEFT_ERR_INVALID_MESH")
        );
        assert_eq!(
            CStr::from_ptr(weft_status_name(RawStatus(1000))).to_str(),
            Ok("WEFT_UNKNOWN_STATUS")
        );
    }
}

#[test]
fn a_panic_inside_an_exported_body_is_weft_err_panic() {
    let status = weft::ffi::boundary::ffi_call(|| {
        let v: Vec<u32> = Vec::new();
        let _ = v[3]; // index out of bounds
        Ok(())
    });
    assert_eq!(status, weft_status::WEFT_ERR_PANIC);
    assert!(
        last_error().contains("index out of bounds"),
        "{}",
        last_error()
    );
}

/// Call overhead of the C API against the Rust API at ~3k faces (a saddle, 3040 faces):
/// `cargo test --release --test ffi -- --ignored --nocapture overhead`.
#[test]
#[ignore]
fn overhead_c_api_vs_rust_api() {
    use std::time::Instant;
    let (p, t) = grid(40, 38, |x, y| {
        let (x, y) = (x - 0.5, y - 0.5);
        [x, y, 0.3 * (x * x - y * y)]
    });
    let rust_mesh = weft::Mesh::from_flat(&p, &t).unwrap();
    let runs = 15;
    let (mut rust_best, mut c_best) = (f64::INFINITY, f64::INFINITY);
    let mut uv_c = vec![0.0; p.len() / 3 * 2];
    for _ in 0..runs {
        let t0 = Instant::now();
        let mut s =
            weft::Solver::new(&rust_mesh, &weft::Constraints::new(), &Default::default()).unwrap();
        s.flatten().unwrap();
        let uv: Vec<f64> = s.uv().iter().flatten().copied().collect();
        rust_best = rust_best.min(t0.elapsed().as_secs_f64());
        std::hint::black_box(uv);
        unsafe {
            let t0 = Instant::now();
            let m = mesh(&p, &t);
            let mut s = null_mut();
            assert_eq!(
                weft_solver_new(m, null(), null(), &mut s),
                weft_status::WEFT_OK
            );
            assert_eq!(weft_solver_flatten(s, null_mut()), weft_status::WEFT_OK);
            assert_eq!(
                weft_solver_get_uv(s, uv_c.as_mut_ptr(), uv_c.len() / 2),
                weft_status::WEFT_OK
            );
            weft_solver_free(s);
            weft_mesh_free(m);
            c_best = c_best.min(t0.elapsed().as_secs_f64());
        }
    }
    let n = 2_000_000;
    let m = unsafe { mesh(&p, &t) };
    let t0 = Instant::now();
    for _ in 0..n {
        std::hint::black_box(unsafe { weft_mesh_vertex_count(std::hint::black_box(m)) });
    }
    let call_ns = t0.elapsed().as_secs_f64() / n as f64 * 1e9;
    unsafe { weft_mesh_free(m) };
    println!(
        "{} faces: Rust API {:.3} ms, C API (mesh_new+solver_new+flatten+get_uv+frees) {:.3} ms, \
         difference {:+.2}% (best of {runs}); one boundary crossing {call_ns:.1} ns",
        t.len() / 3,
        rust_best * 1e3,
        c_best * 1e3,
        (c_best / rust_best - 1.0) * 100.0
    );
}

/// `weft_solver_set_injective`: pins that invert a face are refused by default, naming
/// the face; switched off, the same pins are honoured and the piece folds.
#[test]
fn set_injective_switches_the_forced_fold_refusal() {
    let (p, t) = grid(3, 3, |x, y| [x, y, 0.0]);
    let f = [t[0], t[1], t[2]];
    unsafe {
        let m = mesh(&p, &t);
        let mut c = null_mut();
        assert_eq!(weft_constraints_new(&mut c), weft_status::WEFT_OK);
        for (v, u, w) in [(f[0], 0.0, 0.0), (f[1], 0.0, 1.0), (f[2], 1.0, 0.0)] {
            assert_eq!(weft_constraints_pin_uv(c, v, u, w), weft_status::WEFT_OK);
        }
        for injective in [true, false] {
            let mut s = null_mut();
            assert_eq!(weft_solver_new(m, c, null(), &mut s), weft_status::WEFT_OK);
            assert_eq!(
                weft_solver_set_injective(s, injective),
                weft_status::WEFT_OK
            );
            let mut r = weft_report::default();
            let status = weft_solver_flatten(s, &mut r);
            if injective {
                assert_eq!(status, weft_status::WEFT_ERR_INVALID_CONSTRAINTS);
                assert!(last_error().contains("face 0"), "{}", last_error());
            } else {
                assert_eq!(status, weft_status::WEFT_OK);
                let mut e = weft_error_summary::default();
                assert_eq!(weft_solver_error(s, &mut e), weft_status::WEFT_OK);
                assert!(e.flipped > 0, "{e:?}");
            }
            weft_solver_free(s);
        }
        assert_eq!(
            weft_solver_set_injective(null_mut(), true),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        weft_constraints_free(c);
        weft_mesh_free(m);
    }
}
