//! The local–global objective never rises (each block step is an exact
//! minimisation), on every catalogue mesh, for Chebyshev, ARAP and Chebyshev with a shear
//! limit; and the shear limit acts.

use crate::common::*;
use weft::{generate, Constraints, Method, Solver, SolverOptions};

fn run_history(mesh: &weft::Mesh, options: &SolverOptions) -> Vec<f64> {
    let mut s = Solver::new(mesh, &Constraints::new(), options).unwrap();
    s.init_lscm().unwrap();
    s.flatten().unwrap();
    s.objective_history().to_vec()
}

fn check_all(method: Method, shear_limit_deg: f64) {
    check_all_with(method, shear_limit_deg, 0);
}

fn check_all_with(method: Method, shear_limit_deg: f64, lbfgs_history: u32) {
    // The motion rule at tolerance 0: run the full 150 iterations so the late, tiny
    // decreases are checked too.
    let o = SolverOptions {
        method,
        stop_rule: weft::StopRule::Motion,
        tolerance: 0.0,
        max_iterations: 150,
        shear_limit_deg,
        lbfgs_history,
        ..SolverOptions::default()
    };
    for (name, mesh) in catalogue() {
        let h = run_history(&mesh, &o);
        assert_eq!(h.len(), 151, "{name}: the start plus 150 iterations");
        println!(
            "{name} {method:?} limit {shear_limit_deg}: objective {:e} -> {:e}",
            h[0],
            h[h.len() - 1]
        );
        assert_non_increasing(
            &format!("{name} {method:?} limit {shear_limit_deg}"),
            &h,
            area(&mesh),
        );
    }
}

#[test]
fn chebyshev_objective_is_non_increasing_on_the_catalogue() {
    check_all(Method::Chebyshev, 0.0);
}

#[test]
fn arap_objective_is_non_increasing_on_the_catalogue() {
    check_all(Method::Arap, 0.0);
}

#[test]
fn shear_limited_objective_is_non_increasing_on_the_catalogue() {
    check_all(Method::Chebyshev, 60.0);
}

/// L-BFGS steps are kept only when they lower the objective (else the plain step is
/// taken): the history must not rise either, for Chebyshev, ARAP and a shear limit.
#[test]
fn lbfgs_objective_is_non_increasing_on_the_catalogue() {
    check_all_with(Method::Chebyshev, 0.0, 5);
    check_all_with(Method::Arap, 0.0, 5);
    check_all_with(Method::Chebyshev, 60.0, 3);
}

/// With α0 = 60° the local step only proposes yarn angles in [60°, 120°] (shear ≤ 30°).
/// The global step is a least-squares fit to those targets and does not enforce the bound
/// (paper Sec. 5.2), so the final per-face shear may exceed 30° somewhat, but it must be
/// much lower than without the limit.
#[test]
fn shear_limit_lowers_the_shear_on_a_saddle() {
    let mesh = generate::saddle(24, 2.0, 2.5);
    let free = solve(&mesh, &Constraints::new(), &options(Method::Chebyshev));
    let o = SolverOptions {
        shear_limit_deg: 60.0,
        ..SolverOptions::default()
    };
    let limited = solve(&mesh, &Constraints::new(), &o);
    let (ef, el) = (free.error(), limited.error());
    let over = |s: &Solver, limit: f64| {
        s.face_metrics()
            .iter()
            .filter(|f| f.shear_deg() > limit)
            .count()
    };
    println!(
        "saddle: free max shear {:.2} deg ({} faces > 30, error_avg {:e}); limited max shear {:.2} deg ({} faces > 30, {} > 31, error_avg {:e})",
        ef.max_shear_deg,
        over(&free, 30.0),
        ef.error_avg,
        el.max_shear_deg,
        over(&limited, 30.0),
        over(&limited, 31.0),
        el.error_avg
    );
    assert!(
        ef.max_shear_deg > 35.0,
        "the test saddle must shear more than the limit without it"
    );
    assert!(el.max_shear_deg < ef.max_shear_deg - 5.0);
    assert!(over(&limited, 30.0) < over(&free, 30.0));
    // Limiting the shear costs stretch: the limited optimum cannot be better.
    assert!(el.error_avg >= ef.error_avg);
}
