//! The step API (resumable, cancellable) and determinism across runs and thread pools.

use crate::common::*;
use std::ops::ControlFlow;
use weft::{generate, Constraints, ErrorKind, Method, Solver, SolverOptions};

fn mesh() -> weft::Mesh {
    // > 2 chunks of 2048 faces, so the per-face work really is split between threads.
    generate::irregular(50, 50, 0.4, 8, |s, t| {
        let (x, y) = (s - 0.5, t - 0.5);
        [x, y, 0.7 * (x * x - y * y) + 0.1 * (6.0 * x).sin()]
    })
    .0
}

fn bits(uv: &[[f64; 2]]) -> Vec<[u64; 2]> {
    uv.iter()
        .map(|w| [w[0].to_bits(), w[1].to_bits()])
        .collect()
}

/// tolerance 0 so no stop rule cuts a call short.
fn no_stop(method: Method) -> SolverOptions {
    SolverOptions {
        method,
        tolerance: 0.0,
        ..SolverOptions::default()
    }
}

#[test]
fn two_steps_of_five_equal_one_step_of_ten_bit_for_bit() {
    let mesh = mesh();
    for method in [Method::Chebyshev, Method::Arap] {
        let mut a = Solver::new(&mesh, &Constraints::new(), &no_stop(method)).unwrap();
        assert_eq!(a.step(5).unwrap().iterations, 5);
        assert_eq!(a.step(5).unwrap().iterations, 5);
        let mut b = Solver::new(&mesh, &Constraints::new(), &no_stop(method)).unwrap();
        assert_eq!(b.step(10).unwrap().iterations, 10);
        assert_eq!(a.iterations(), 10);
        assert_eq!(bits(a.uv()), bits(b.uv()), "{method:?}");
        assert_eq!(a.objective_history(), b.objective_history(), "{method:?}");
    }
}

#[test]
fn cancel_stops_with_cancelled_and_the_solver_continues() {
    let mesh = mesh();
    let o = no_stop(Method::Chebyshev);
    let mut a = Solver::new(&mesh, &Constraints::new(), &o).unwrap();
    let mut calls = 0;
    let err = a
        .step_with_progress(10, &mut |it, objective| {
            calls += 1;
            assert!(objective.is_finite());
            if it == 3 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap_err();
    assert_eq!(err.kind, ErrorKind::Cancelled);
    assert_eq!(calls, 3);
    assert_eq!(
        a.iterations(),
        3,
        "the solver keeps the last completed iteration"
    );
    assert_eq!(
        a.objective_history().len(),
        4,
        "the start and three iterations"
    );
    let r = a.step(7).unwrap();
    assert_eq!(r.iterations, 7);
    let mut b = Solver::new(&mesh, &Constraints::new(), &o).unwrap();
    b.step(10).unwrap();
    assert_eq!(
        bits(a.uv()),
        bits(b.uv()),
        "cancel + resume differs from an uninterrupted run"
    );
}

#[test]
fn flattening_is_bit_identical_across_runs_and_thread_pools() {
    let mesh = mesh();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let s = solve(&mesh, &Constraints::new(), &options(Method::Chebyshev));
                (bits(s.uv()), s.error().error_avg.to_bits(), s.iterations())
            })
    };
    let one = run(1);
    let again = run(1);
    let two = run(2);
    println!(
        "{} faces, {} iterations, error_avg {:e}",
        mesh.triangle_count(),
        one.2,
        f64::from_bits(one.1)
    );
    assert!(one == again, "two runs on one thread differ");
    assert!(one == two, "1 thread and 2 threads differ");
}
