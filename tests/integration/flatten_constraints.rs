//! Pins, yarn lines, contradictions and warm starts.

use crate::common::*;
use weft::{generate, Constraints, ErrorKind, Method, Solver};

fn saddle() -> weft::Mesh {
    generate::irregular(16, 16, 0.35, 21, |s, t| {
        let (x, y) = (s - 0.5, t - 0.5);
        [x, y, 0.8 * (x * x - y * y)]
    })
    .0
}

#[test]
fn pins_and_yarn_lines_hold_exactly() {
    let mesh = saddle();
    let n = 16;
    let g = |i, j| generate::grid_index(n, i, j);
    let bottom: Vec<u32> = (0..=n).map(|i| g(i, 0)).collect(); // a boundary row: same v
    let middle: Vec<u32> = (0..=n).map(|j| g(8, j)).collect(); // an interior column: same u
    let mut c = Constraints::new();
    c.pin_uv(g(0, 0), 0.25, -0.5)
        .pin_uv(g(n, n), 1.3, 0.6)
        .same_v(&bottom)
        .same_u(&middle);
    for method in [Method::Chebyshev, Method::Arap] {
        let s = solve(&mesh, &c, &options(method));
        let uv = s.uv();
        assert_eq!(
            uv[g(0, 0) as usize],
            [0.25, -0.5],
            "{method:?}: first pin moved"
        );
        assert_eq!(
            uv[g(n, n) as usize],
            [1.3, 0.6],
            "{method:?}: second pin moved"
        );
        for &v in &bottom {
            assert_eq!(
                uv[v as usize][1].to_bits(),
                (-0.5f64).to_bits(),
                "{method:?}: vertex {v} left the same-v line"
            );
        }
        let u0 = uv[middle[0] as usize][0];
        for &v in &middle {
            assert_eq!(
                uv[v as usize][0].to_bits(),
                u0.to_bits(),
                "{method:?}: vertex {v} left the same-u line"
            );
        }
        let e = s.error();
        println!(
            "{method:?}: {} iterations, error_avg {:e}, flipped {}",
            s.iterations(),
            e.error_avg,
            e.flipped
        );
        assert!(e.error_avg.is_finite());
    }
}

#[test]
fn contradictory_constraints_are_refused_naming_the_vertex() {
    let mesh = saddle();
    let o = options(Method::Chebyshev);
    let mut twice = Constraints::new();
    twice.pin_uv(5, 0.0, 0.0).pin_uv(5, 1.0, 0.0);
    let mut via_line = Constraints::new();
    via_line
        .pin_uv(3, 0.0, 0.0)
        .same_u(&[3, 40, 41])
        .pin_uv(41, 2.0, 1.0);
    let mut out_of_range = Constraints::new();
    out_of_range.same_v(&[1, 2, 100_000]);
    for (c, v) in [(twice, 5u32), (via_line, 41), (out_of_range, 100_000)] {
        let err = Solver::new(&mesh, &c, &o)
            .err()
            .expect("contradiction must be refused");
        println!("{}", err.message);
        assert_eq!(err.kind, ErrorKind::InvalidArgument);
        assert_eq!(err.vertex, Some(v), "{}", err.message);
        assert!(
            err.message.contains(&format!("vertex {v}")),
            "{}",
            err.message
        );
    }
}

#[test]
fn warm_start_from_a_converged_result_converges_at_once_and_keeps_the_error() {
    let mesh = saddle();
    for method in [Method::Chebyshev, Method::Arap] {
        let first = solve(&mesh, &Constraints::new(), &options(method));
        let e1 = first.error().error_avg;
        let mut second = Solver::new(&mesh, &Constraints::new(), &options(method)).unwrap();
        second.set_uv(first.uv()).unwrap();
        let r = second.flatten().unwrap();
        let e2 = second.error().error_avg;
        println!(
            "{method:?}: cold {} iterations -> {e1:e}; warm {} iterations -> {e2:e}",
            first.iterations(),
            r.iterations
        );
        assert!(
            r.converged && r.iterations <= 3,
            "{method:?}: warm start took {} iterations",
            r.iterations
        );
        // Chebyshev: the error tracks the objective, which only falls, so it must not get
        // worse. ARAP minimises the distance to rotations, not the Chebyshev error, which may
        // then move by the order of the stop rule's last relative step (< 1e-4) times the
        // slow-convergence factor: allow 1e-3 relative.
        match method {
            Method::Chebyshev => assert!(
                e2 <= e1 * (1.0 + 1e-9),
                "warm start worsened the error {e1:e} -> {e2:e}"
            ),
            _ => assert!(
                (e2 - e1).abs() <= 1e-3 * e1,
                "{method:?}: warm start moved the error {e1:e} -> {e2:e}"
            ),
        }
    }
}
