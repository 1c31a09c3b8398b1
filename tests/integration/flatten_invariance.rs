//! Invariance: a rigid motion of the 3-D mesh, or a relabelling of its vertices, changes
//! neither the error nor (up to a rigid motion of the plane) the flattening.

use crate::common::*;
use weft::{generate, Constraints, Mesh, Method};

fn test_mesh() -> Mesh {
    // Irregular, so no two boundary vertices tie for "farthest" (LSCM's pins).
    generate::irregular(22, 18, 0.4, 17, |s, t| {
        let (x, y) = (s - 0.5, t - 0.5);
        [x, 0.9 * y, 0.7 * x * x - 0.4 * y * y + 0.2 * x * y]
    })
    .0
}

/// The default options but the motion stop rule: its 8 accelerated iterations keep the
/// amplified rounding far below the bounds below. The quality rule runs this piece 53
/// iterations, after which the same rounding has grown to 1.9e-4 relative in error_avg
/// (3e-5 for the rigid motion): a property of long accelerated runs, not of the labels.
fn motion(method: Method) -> weft::SolverOptions {
    weft::SolverOptions {
        stop_rule: weft::StopRule::Motion,
        ..options(method)
    }
}

#[test]
fn rigid_motion_of_the_mesh_gives_the_same_error_and_a_congruent_uv() {
    let mesh = test_mesh();
    let moved = generate::rigid_motion(&mesh, [0.3, -1.0, 0.7], 2.1, [10.0, -3.0, 7.5]);
    for method in [Method::Chebyshev, Method::Arap] {
        let o = motion(method);
        let a = solve(&mesh, &Constraints::new(), &o);
        let b = solve(&moved, &Constraints::new(), &o);
        let (ea, eb) = (a.error().error_avg, b.error().error_avg);
        let rel = (ea - eb).abs() / ea;
        let dev = pairwise_distance_deviation(a.uv(), b.uv());
        let rig = rigid_residual(a.uv(), b.uv());
        println!(
            "{method:?}: iterations {} / {}, error_avg {ea:e} / {eb:e} (rel {rel:e}), pairwise {dev:e}, rigid {rig:e}",
            a.iterations(),
            b.iterations()
        );
        // Rounding amplified by the accelerated iterations, as for relabelling below.
        assert!(rel < 1e-7, "{method:?}: error_avg {ea:e} vs {eb:e}");
        assert!(
            dev < 1e-7 && rig < 1e-7,
            "{method:?}: uv not congruent ({dev:e}, {rig:e})"
        );
    }
}

fn relabelled(options: &weft::SolverOptions) -> (f64, f64, f64, u32, u32) {
    let mesh = test_mesh();
    let (shuffled, old_to_new) = generate::shuffle_vertices(&mesh, 99);
    let a = solve(&mesh, &Constraints::new(), options);
    let b = solve(&shuffled, &Constraints::new(), options);
    let back: Vec<[f64; 2]> = (0..mesh.vertex_count())
        .map(|v| b.uv()[old_to_new[v] as usize])
        .collect();
    let (ea, eb) = (a.error().error_avg, b.error().error_avg);
    let dev = pairwise_distance_deviation(a.uv(), &back);
    println!(
        "{:?} (anderson {}, tolerance {:e}): iterations {} / {}, error_avg {ea:e} / {eb:e} (rel {:e}), pairwise {dev:e}",
        options.method,
        options.anderson_history,
        options.tolerance,
        a.iterations(),
        b.iterations(),
        (ea - eb).abs() / ea
    );
    (ea, eb, dev, a.iterations(), b.iterations())
}

/// Relabelling with the default options (Anderson acceleration, stop rule). The anchor and
/// the LSCM pins are chosen from the geometry and the global step keeps the piece's
/// centroid, so both labellings run the same iterations; only summation order differs, and
/// the iterations amplify that rounding (measured 2.4e-9 relative after 8 iterations). The
/// bound 1e-7 leaves 40x margin while a real label dependence (measured 3.8e-3 before the
/// fix) fails it.
#[test]
fn relabelling_the_vertices_gives_the_same_error_and_a_congruent_uv() {
    for method in [Method::Chebyshev, Method::Arap] {
        let (ea, eb, dev, _, _) = relabelled(&motion(method));
        assert!(
            (ea - eb).abs() <= 1e-7 * ea,
            "{method:?}: error_avg {ea:e} vs {eb:e}"
        );
        assert!(dev < 1e-7, "{method:?}: uv not congruent ({dev:e})");
    }
}

/// The companion: with plain local-global iterations and a fixed iteration count (no stop
/// rule, no acceleration), the maths is label-invariant to rounding.
#[test]
fn relabelling_with_a_fixed_iteration_count_gives_the_same_error_and_uv() {
    for method in [Method::Chebyshev, Method::Arap] {
        let o = weft::SolverOptions {
            method,
            tolerance: 0.0,
            max_iterations: 40,
            anderson_history: 0,
            ..Default::default()
        };
        let (ea, eb, dev, ia, ib) = relabelled(&o);
        assert_eq!((ia, ib), (40, 40));
        assert!(
            (ea - eb).abs() <= 1e-9 * ea,
            "{method:?}: error_avg {ea:e} vs {eb:e}"
        );
        assert!(dev < 1e-9, "{method:?}: uv not congruent ({dev:e})");
    }
}
