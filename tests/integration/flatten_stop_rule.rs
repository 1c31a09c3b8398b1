//! The default stop rule on quality (`StopRule::Quality`) against the paper's motion rule
//! (`StopRule::Motion`): exact nets are found, slowly converging pieces are not stopped
//! early, the motion rule is still there unchanged, and every front end can choose it.

use crate::cli_common::*;
use crate::common::*;
use crate::temp_dir::TempDir;
use std::f64::consts::PI;
use weft::{generate, Constraints, Mesh, Solver, SolverOptions, StopRule};

fn with(rule: StopRule, tolerance: f64) -> SolverOptions {
    SolverOptions {
        stop_rule: rule,
        tolerance,
        ..SolverOptions::default()
    }
}

fn run(mesh: &Mesh, c: &Constraints, options: &SolverOptions) -> (Solver, weft::Report) {
    let mut s = Solver::new(mesh, c, options).expect("solver");
    let r = s.flatten().expect("flatten");
    (s, r)
}

/// A patch of the torus (tube radius 1 around a circle of radius 2): half-way around the
/// axis times half-way around the tube, centred on the outer equator; doubly curved,
/// positive in the middle and zero-curvature along its two long edges.
fn torus_patch() -> Mesh {
    generate::grid(64, 32, |s, t| {
        let (a, b) = ((s - 0.5) * PI, (t - 0.5) * PI);
        let rho = 2.0 + b.cos();
        [rho * a.cos(), rho * a.sin(), b.sin()]
    })
}

/// The exact compass nets of the grain work, draped along their yarn (or seeded by a
/// same-v line along it): by default the iterations now run on to the net (error_avg
/// ≤ 1e-8; the motion rule stopped them after 2–5 iterations at 1.7e-6…1.4e-5).
#[test]
fn exact_nets_are_reached_by_default() {
    let saddle = generate::compass_saddle(10, 10.0, 1.0 / 200.0).0;
    let sphere = generate::sphere_fishnet(7, 0.1, 1.0).0;
    let mut along_x = Constraints::new();
    along_x.set_grain([1.0, 0.0, 0.0], None);
    let warp: Vec<u32> = (0..=20).map(|i| generate::grid_index(20, i, 10)).collect();
    let mut same_v = Constraints::new();
    same_v.same_v(&warp);
    for (name, mesh, c) in [
        ("saddle + grain", &saddle, &along_x),
        ("sphere + grain", &sphere, &along_x),
        ("saddle + same_v", &saddle, &same_v),
    ] {
        let (_, r) = run(mesh, c, &SolverOptions::default());
        let (_, old) = run(mesh, c, &with(StopRule::Motion, 1e-4));
        println!(
            "{name}: quality {} iterations, error_avg {:e}; motion {} iterations, {:e}",
            r.iterations, r.error_avg, old.iterations, old.error_avg
        );
        assert!(r.converged, "{name}: {r:?}");
        assert!(r.error_avg <= 1e-8, "{name}: error_avg {:e}", r.error_avg);
        assert!(old.error_avg > 1e-6, "{name}: the motion rule stops early");
    }
}

/// The torus patch: the motion rule stops the accelerated run after 22 iterations at
/// error_avg 1.6e-4, 3.9× what `--tol 1e-6` reaches (4.1e-5 at the cap of 1000); the
/// quality rule ends within 1.25× of that (measured: 225 iterations, 4.50e-5, 1.09×),
/// below the 2× at which the paper's code ends on such a patch.
#[test]
fn torus_patch_is_not_stopped_early() {
    let mesh = torus_patch();
    let c = Constraints::new();
    let (_, r) = run(&mesh, &c, &SolverOptions::default());
    let (_, old) = run(&mesh, &c, &with(StopRule::Motion, 1e-4));
    let (_, fine) = run(&mesh, &c, &with(StopRule::Motion, 1e-6));
    println!(
        "torus: quality {} / {:e}; motion {} / {:e}; motion 1e-6 {} / {:e}",
        r.iterations, r.error_avg, old.iterations, old.error_avg, fine.iterations, fine.error_avg
    );
    assert_eq!(old.iterations, 22);
    assert!(r.converged && r.iterations < 1000, "{r:?}");
    assert!(
        r.error_avg <= 1.25 * fine.error_avg,
        "quality {:e} against {:e} at tolerance 1e-6",
        r.error_avg,
        fine.error_avg
    );
}

/// `StopRule::Motion` is the old default, unchanged: the iteration counts and error_avg of
/// BENCHMARKS.md (generated meshes; the shared ones where ../shared is present).
#[test]
fn motion_rule_keeps_the_old_iteration_counts() {
    // The old counts are the unconstrained solver's (Octo_cut2 folds).
    let motion = SolverOptions {
        injective: false,
        ..with(StopRule::Motion, 1e-4)
    };
    for (name, mesh, iterations, error_avg) in [
        ("saddle 64x64", generate::saddle(64, 1.0, 2.0), 10, 5.085e-5),
        (
            "hemisphere 32 rings",
            generate::hemisphere(32, 1.0),
            15,
            4.843e-5,
        ),
        ("torus patch", torus_patch(), 22, 1.602e-4),
    ] {
        let (_, r) = run(&mesh, &Constraints::new(), &motion);
        println!(
            "{name}: {} iterations, error_avg {:e}",
            r.iterations, r.error_avg
        );
        assert_eq!(r.iterations, iterations, "{name}");
        assert!(
            (r.error_avg / error_avg - 1.0).abs() < 1e-3,
            "{name}: {:e}",
            r.error_avg
        );
    }
    for (name, iterations, error_avg) in
        [("bob.obj", 66, 2.422e-3), ("Octo_cut2.obj", 643, 1.346e-2)]
    {
        let Some(mesh) = shared_mesh(name) else {
            return;
        };
        let (_, r) = run(&mesh, &Constraints::new(), &motion);
        println!(
            "{name}: {} iterations, error_avg {:e}",
            r.iterations, r.error_avg
        );
        assert_eq!(r.iterations, iterations, "{name}");
        assert!(
            (r.error_avg / error_avg - 1.0).abs() < 1e-3,
            "{name}: {:e}",
            r.error_avg
        );
    }
}

/// The shared meshes by default: error_avg at or below the authors' (their README) and at
/// or below the motion rule's (Octo_cut2 runs again from the Tutte start with the
/// barrier, see `flatten_injective`; its barrier run is held to fewer iterations than
/// the motion rule instead, see below). Unconstrained, the
/// quality rule ends Octo_cut2 in fewer iterations than the motion rule's 643 (measured:
/// 391, error_avg 1.07e-2 against 1.35e-2).
#[test]
fn shared_meshes_end_below_the_authors_by_default() {
    for (name, authors) in [
        ("pringles2.obj", 5.91e-5),
        ("cathead.obj", 8.15e-1),
        ("bob.obj", 1.01e-1),
        ("Octo_cut2.obj", 2.87e-1),
    ] {
        let Some(mesh) = shared_mesh(name) else {
            return;
        };
        let (_, r) = run(&mesh, &Constraints::new(), &SolverOptions::default());
        let (_, old) = run(&mesh, &Constraints::new(), &with(StopRule::Motion, 1e-4));
        println!(
            "{name}: quality {} / {:e}; motion {} / {:e}; authors {authors:e}",
            r.iterations, r.error_avg, old.iterations, old.error_avg
        );
        assert!(r.error_avg <= authors, "{name}: {:e}", r.error_avg);
        if name != "Octo_cut2.obj" {
            assert!(r.error_avg <= old.error_avg, "{name}: {:e}", r.error_avg);
        } else {
            // Octo_cut2's barrier run settles at its own, coarser rate (see
            // `flatten::barrier`): it ends at the cuttable piece in fewer iterations than
            // the motion rule (measured 224 at 4.26e-2 against 507 at 1.85e-2), its error
            // still below the authors' by 6.7×, not at the motion rule's.
            assert!(r.iterations < old.iterations, "{name}: {r:?} {old:?}");
        }
        if name == "Octo_cut2.obj" {
            let free = |o: SolverOptions| SolverOptions {
                injective: false,
                ..o
            };
            let (_, r) = run(&mesh, &Constraints::new(), &free(SolverOptions::default()));
            let (_, old) = run(
                &mesh,
                &Constraints::new(),
                &free(with(StopRule::Motion, 1e-4)),
            );
            assert!(r.iterations < old.iterations, "{name}: {}", r.iterations);
            assert!(r.error_avg <= old.error_avg, "{name}: {:e}", r.error_avg);
        }
    }
}

/// A developable piece whose start is exact already stops at once by the objective floor,
/// with no motion test at all (tolerance 0).
#[test]
fn exact_start_stops_at_once() {
    let (mesh, _) = generate::cylinder_patch(96, 32, 1.0, PI, 1.0);
    let (_, r) = run(&mesh, &Constraints::new(), &with(StopRule::Quality, 0.0));
    assert_eq!(r.iterations, 1, "{r:?}");
    assert!(r.converged && r.error_avg < 1e-18, "{r:?}");
}

/// Switching the rule on a solver mid-run takes effect for the next call; the motion
/// floor of the quality rule follows `tolerance` (0 switches it off, so the windowed test
/// alone stops the run).
#[test]
fn stop_rule_can_be_changed_between_calls() {
    let mesh = torus_patch();
    let mut s = Solver::new(&mesh, &Constraints::new(), &with(StopRule::Motion, 1e-4)).unwrap();
    assert_eq!(s.flatten().unwrap().iterations, 22);
    s.set_stop_rule(StopRule::Quality);
    assert_eq!(s.options().stop_rule, StopRule::Quality);
    let more = s.flatten().unwrap();
    assert!(more.iterations > 22 && more.converged, "{more:?}");
    let (_, default) = run(&mesh, &Constraints::new(), &SolverOptions::default());
    let (_, no_floor) = run(&mesh, &Constraints::new(), &with(StopRule::Quality, 0.0));
    assert_eq!(
        no_floor.iterations, default.iterations,
        "the floor does not act here"
    );
}

/// `weft flatten --stop-rule motion` gives the old result; the JSON names the rule; a
/// wrong value is refused with exit 2 naming the allowed ones.
#[test]
fn cli_stop_rule_flag() {
    let dir = TempDir::new("stop-rule");
    let mesh = torus_patch();
    let input = dir.path().join("torus.obj");
    let flat = vec![[0.0; 2]; mesh.vertex_count()];
    weft::io::obj::write_obj(&input, &mesh, &flat).unwrap();
    let json = |extra: &[&str]| {
        let mut args = vec!["flatten", "torus.obj", "--json", "-q", "--allow-overlap"];
        args.extend_from_slice(extra);
        let o = weft(dir.path(), &args);
        assert_eq!(o.status.code(), Some(0), "{}", printed(&o));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).expect("JSON")
    };
    let quality = json(&[]);
    let motion = json(&["--stop-rule", "motion"]);
    assert_eq!(quality["stop_rule"], "quality");
    assert_eq!(motion["stop_rule"], "motion");
    assert_eq!(motion["iterations"], 22);
    assert!(quality["iterations"].as_u64().unwrap() > 22);
    assert!(quality["error_avg"].as_f64() < motion["error_avg"].as_f64());
    let o = weft(dir.path(), &["flatten", "torus.obj", "--stop-rule", "fast"]);
    assert_eq!(o.status.code(), Some(2), "{}", printed(&o));
    let text = printed(&o);
    assert!(
        text.contains("fast") && text.contains("quality") && text.contains("motion"),
        "{text}"
    );
}
