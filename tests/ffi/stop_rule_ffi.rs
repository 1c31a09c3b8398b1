//! `weft_solver_set_stop_rule`: the C ABI chooses the stop rule on a solver; results are
//! bit-identical to the Rust API's with the same rule; a value that is no
//! `weft_stop_rule` is refused, naming it.

use crate::ffi_common::last_error;
use std::ptr::{null, null_mut};
use weft::ffi::*;

/// The torus patch of the integration tests (tube radius 1 around radius 2, π × π), on
/// which the motion rule stops an accelerated run after 22 iterations.
fn torus_patch() -> (Vec<f64>, Vec<u32>) {
    let mesh = weft::generate::grid(64, 32, |s, t| {
        let (a, b) = (
            (s - 0.5) * std::f64::consts::PI,
            (t - 0.5) * std::f64::consts::PI,
        );
        let rho = 2.0 + b.cos();
        [rho * a.cos(), rho * a.sin(), b.sin()]
    });
    let p = mesh.positions().iter().flatten().copied().collect();
    let t = mesh.triangles().iter().flatten().copied().collect();
    (p, t)
}

#[test]
fn c_stop_rule_matches_the_rust_api() {
    let (p, t) = torus_patch();
    let rust_mesh = weft::Mesh::from_flat(&p, &t).unwrap();
    unsafe {
        let mut m = null_mut();
        assert_eq!(
            weft_mesh_new(p.as_ptr(), p.len() / 3, t.as_ptr(), t.len() / 3, &mut m),
            weft_status::WEFT_OK
        );
        for (rule, raw) in [
            (weft::StopRule::Quality, None),
            (weft::StopRule::Motion, Some(weft_stop_rule::Motion)),
            (weft::StopRule::Quality, Some(weft_stop_rule::Quality)),
        ] {
            let options = weft::SolverOptions {
                stop_rule: rule,
                ..Default::default()
            };
            let mut rust =
                weft::Solver::new(&rust_mesh, &weft::Constraints::new(), &options).unwrap();
            let expected = rust.flatten().unwrap();
            let mut s = null_mut();
            assert_eq!(
                weft_solver_new(m, null(), null(), &mut s),
                weft_status::WEFT_OK
            );
            if let Some(raw) = raw {
                assert_eq!(
                    weft_solver_set_stop_rule(s, RawStopRule(raw as u32)),
                    weft_status::WEFT_OK
                );
            }
            let mut report = weft_report::default();
            assert_eq!(weft_solver_flatten(s, &mut report), weft_status::WEFT_OK);
            println!("{rule:?}: {} iterations", report.iterations);
            assert_eq!(report.iterations, expected.iterations, "{rule:?}");
            assert_eq!(report.error_avg.to_bits(), expected.error_avg.to_bits());
            if rule == weft::StopRule::Motion {
                assert_eq!(report.iterations, 22);
            } else {
                assert!(report.iterations > 100, "{}", report.iterations);
            }
            weft_solver_free(s);
        }
        let mut s = null_mut();
        assert_eq!(
            weft_solver_new(m, null(), null(), &mut s),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_solver_set_stop_rule(s, RawStopRule(7)),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("stop rule 7"), "{}", last_error());
        assert_eq!(
            weft_solver_set_stop_rule(null_mut(), RawStopRule(0)),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        weft_solver_free(s);
        weft_mesh_free(m);
    }
}
