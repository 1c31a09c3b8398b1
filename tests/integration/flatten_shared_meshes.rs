//! The authors' meshes (BENCHMARKS.md): weft must match or beat the paper's code's error and
//! flip no more faces. Skipped, with a note, where ../shared/meshes is absent.

use crate::common::*;
use weft::{Constraints, Method};

fn check(name: &str, authors_error_avg: f64, authors_flipped: u32) {
    let Some(mesh) = shared_mesh(name) else {
        return;
    };
    let t = std::time::Instant::now();
    let s = solve(
        &mesh,
        &Constraints::new(),
        &unconstrained_on_octo(name, options(Method::Chebyshev)),
    );
    let e = s.error();
    println!(
        "{name}: {} faces, {} iterations, {:.2} s, error_avg {:e} (authors {authors_error_avg:e}), flipped {} (authors {authors_flipped})",
        mesh.triangle_count(),
        s.iterations(),
        t.elapsed().as_secs_f64(),
        e.error_avg,
        e.flipped
    );
    assert!(
        e.error_avg <= authors_error_avg,
        "{name}: error_avg {:e} > authors' {authors_error_avg:e}",
        e.error_avg
    );
    assert!(
        e.flipped <= authors_flipped,
        "{name}: {} flipped faces > authors' {authors_flipped}",
        e.flipped
    );
    assert_non_increasing(name, s.objective_history(), area(&mesh));
}

#[test]
fn pringles2_matches_the_authors() {
    check("pringles2.obj", 5.91e-5, 0);
}

#[test]
fn cathead_matches_the_authors() {
    check("cathead.obj", 8.15e-1, 1);
}

#[test]
fn octo_cut2_matches_the_authors() {
    check("Octo_cut2.obj", 2.87e-1, 26);
}

#[test]
fn bob_matches_the_authors() {
    check("bob.obj", 1.01e-1, 0);
}

/// Five renderings of Octo_cut2: float32 coordinates, rotated, relabelled, in mm, as read.
pub(crate) fn octo_cut2_renderings() -> Option<Vec<(&'static str, weft::Mesh)>> {
    let mesh = shared_mesh("Octo_cut2.obj")?;
    let p = mesh.positions();
    let t = mesh.triangles().to_vec();
    let remap = |f: &dyn Fn([f64; 3]) -> [f64; 3]| {
        weft::Mesh::new(p.iter().map(|&q| f(q)).collect(), t.clone()).unwrap()
    };
    let (c, s) = (0.6, 0.8);
    Some(vec![
        ("float32", remap(&|q| q.map(|x| x as f32 as f64))),
        (
            "rotated",
            remap(&|q| [c * q[0] - s * q[1], s * q[0] + c * q[1], q[2]]),
        ),
        ("relabelled", weft::generate::shuffle_vertices(&mesh, 9).0),
        ("in mm", remap(&|q| q.map(|x| 1000.0 * x))),
        ("as read", mesh),
    ])
}

/// Flattens every rendering with `o`; each must end at or below the authors' error_avg
/// and flipped faces, and all within `spread` (max / min error_avg) of each other.
/// Octo_cut2's optimum folds, and there the injectivity safeguards stall far from it; these
/// tests measure the paper's unconstrained iterations on it (`injective: false`).
fn unconstrained_on_octo(name: &str, o: weft::SolverOptions) -> weft::SolverOptions {
    weft::SolverOptions {
        injective: !name.starts_with("Octo_cut2"),
        ..o
    }
}

fn check_octo_cut2_renderings(o: &weft::SolverOptions, spread: f64) {
    let o = &unconstrained_on_octo("Octo_cut2", o.clone());
    let Some(variants) = octo_cut2_renderings() else {
        return;
    };
    let errors: Vec<f64> = variants
        .iter()
        .map(|(name, m)| {
            let s = solve(m, &Constraints::new(), o);
            let e = s.error();
            println!(
                "Octo_cut2 {name} (tol {:e}): {} iterations, error_avg {:e}, flipped {}",
                o.tolerance,
                s.iterations(),
                e.error_avg,
                e.flipped
            );
            assert!(e.error_avg <= 2.87e-1 && e.flipped <= 26, "{name}");
            e.error_avg
        })
        .collect();
    let (lo, hi) = errors
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
    assert!(hi <= spread * lo, "error_avg spread {lo:e}…{hi:e}");
}

/// The result must not hinge on how the input happens to be written. Octo_cut2 is the
/// mesh on which accelerated iterations once ended anywhere between error_avg 8e-2 and 2.5
/// depending on float32 rounding, a rotation, a relabelling or a change of units (a nearly
/// collapsed uv triangle dominates the average). Five renderings of the mesh must end
/// within 5% of each other and below the authors.
#[test]
fn octo_cut2_result_does_not_depend_on_how_the_input_is_written() {
    check_octo_cut2_renderings(&options(Method::Chebyshev), 1.05);
}

/// The README's faster setting for hard pieces, `--stop-rule motion --tol 3e-4`, stops the same plain
/// trajectory earlier (131 iterations instead of 643 on Octo_cut2): it must be as
/// independent of the rendering (measured over 16 renderings: 3.07e-2…3.16e-2) and still
/// below the authors' error.
#[test]
fn octo_cut2_at_tolerance_3e_4_is_as_independent_of_the_rendering() {
    let o = weft::SolverOptions {
        stop_rule: weft::StopRule::Motion,
        tolerance: 3e-4,
        ..options(Method::Chebyshev)
    };
    check_octo_cut2_renderings(&o, 1.05);
}

/// L-BFGS (opt-in, `lbfgs_history`) on the authors' meshes: the same bars as the default
/// (error_avg and flipped faces at or below the authors', the objective non-increasing),
/// and on Octo_cut2, where Anderson switches itself off and the plain iterations need 643,
/// at most a quarter of those. Measured (history 5): Octo_cut2 90 iterations, error_avg
/// 2.76e-2; bob 56, 2.00e-3; cathead 136, 9.41e-3; pringles2 20, 4.16e-5.
#[test]
fn lbfgs_matches_the_authors_and_cuts_octo_cut2s_iterations() {
    // Under the motion rule, as measured (the quality rule lets L-BFGS run on: 324
    // iterations on Octo_cut2).
    let o = weft::SolverOptions {
        stop_rule: weft::StopRule::Motion,
        lbfgs_history: 5,
        ..options(Method::Chebyshev)
    };
    let cases = [
        ("Octo_cut2.obj", 2.87e-1, 26, 643 / 4),
        ("bob.obj", 1.01e-1, 0, 1000),
        ("cathead.obj", 8.15e-1, 1, 1000),
        ("pringles2.obj", 5.91e-5, 0, 1000),
    ];
    for (name, authors_error_avg, authors_flipped, most_iterations) in cases {
        let Some(mesh) = shared_mesh(name) else {
            return;
        };
        let s = solve(
            &mesh,
            &Constraints::new(),
            &unconstrained_on_octo(name, o.clone()),
        );
        let e = s.error();
        println!(
            "{name} L-BFGS: {} iterations, error_avg {:e}, flipped {}",
            s.iterations(),
            e.error_avg,
            e.flipped
        );
        assert!(
            e.error_avg <= authors_error_avg,
            "{name}: {:e}",
            e.error_avg
        );
        assert!(
            e.flipped <= authors_flipped,
            "{name}: {} flipped",
            e.flipped
        );
        assert!(
            s.iterations() <= most_iterations,
            "{name}: {}",
            s.iterations()
        );
        assert_non_increasing(name, s.objective_history(), area(&mesh));
    }
}
