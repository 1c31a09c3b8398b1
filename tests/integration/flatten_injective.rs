//! Injective by default: the per-face maximal step and the vertex–edge collision time of
//! `flatten::injective`, the Tutte start, and flattenings that neither invert a face nor
//! let the outline cross itself, with the objective still non-increasing; `injective:
//! false` is the unconstrained solver, bit for bit.

use crate::common::*;
use weft::flatten::injective::{face_max_step, outline_contact, vertex_edge_contact};
use weft::flatten::tutte::tutte_embedding;
use weft::geometry::FaceGeometry;
use weft::mesh::Topology;
use weft::{generate, Constraints, ErrorKind, Mesh, Solver, SolverOptions};

/// Signed double area of a uv triangle.
fn det(p: [[f64; 2]; 3]) -> f64 {
    (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])
}

/// Faces with signed area ≤ 0, counted independently of the solver.
fn flipped(mesh: &Mesh, uv: &[[f64; 2]]) -> usize {
    mesh.triangles()
        .iter()
        .filter(|t| {
            det(t.map(|v| uv[v as usize])).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        })
        .count()
}

/// Brute-force count of pairs of boundary edges that are not neighbours along the outline
/// and share a point (O(n²), exact orientation signs).
fn crossings(mesh: &Mesh, uv: &[[f64; 2]]) -> usize {
    let topology = Topology::new(mesh);
    let mut count = 0;
    for outline in &topology.boundary_loops {
        let n = outline.len();
        let seg = |i: usize| (uv[outline[i] as usize], uv[outline[(i + 1) % n] as usize]);
        let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            let d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            (d > 0.0) as i32 - (d < 0.0) as i32
        };
        let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            (0..2).all(|k| c[k] >= a[k].min(b[k]) && c[k] <= a[k].max(b[k]))
        };
        for i in 0..n {
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                let ((a, b), (c, d)) = (seg(i), seg(j));
                let (o1, o2, o3, o4) = (
                    orient(a, b, c),
                    orient(a, b, d),
                    orient(c, d, a),
                    orient(c, d, b),
                );
                let touch = (o1 * o2 < 0 && o3 * o4 < 0)
                    || (o1 == 0 && on(a, b, c))
                    || (o2 == 0 && on(a, b, d))
                    || (o3 == 0 && on(c, d, a))
                    || (o4 == 0 && on(c, d, b));
                count += touch as usize;
            }
        }
    }
    count
}

#[test]
fn face_max_step_is_the_collapse_time() {
    // The apex (0, 1) moves down by 1 per unit t: the triangle collapses at t = 1 exactly
    // when it reaches the base line, at t = 0.4 when it moves by 2.5.
    let p = [[0.0, 0.0], [1.0, 0.0], [0.3, 1.0]];
    for (speed, expected) in [(1.0, 1.0), (2.5, 0.4), (8.0, 0.125)] {
        let d = [[0.0, 0.0], [0.0, 0.0], [0.7, -speed]];
        let t = face_max_step(p, d);
        assert!(
            (t - expected).abs() <= 1e-12,
            "speed {speed}: t_max {t:e}, expected {expected}"
        );
        // Just before, the face is positive; just after, negative.
        let at = |t: f64| {
            det(std::array::from_fn(|k| {
                [p[k][0] + t * d[k][0], p[k][1] + t * d[k][1]]
            }))
        };
        assert!(at(0.999 * expected) > 0.0 && at(1.001 * expected) < 0.0);
    }
    // A quadratic case: two corners swap sides; det(t) = (1 − t)(1 − 3t) · 1, first root
    // t = 1/3.
    let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let d = [[0.0, 0.0], [-1.0, 0.0], [0.0, -3.0]];
    let t = face_max_step(p, d);
    assert!((t - 1.0 / 3.0).abs() <= 1e-12, "t_max {t:e}");
    // Moving away from collapse (growing) never limits; an inverted face does not either.
    assert_eq!(
        face_max_step(p, [[0.0; 2], [1.0, 0.0], [0.0, 1.0]]),
        f64::INFINITY
    );
    let inverted = [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]];
    assert_eq!(face_max_step(inverted, d), f64::INFINITY);
}

#[test]
fn vertex_edge_contact_time() {
    // The vertex (0.5, 1) falls at speed 2 onto the fixed edge (0,0)-(1,0): contact at 0.5.
    let t = vertex_edge_contact(
        [0.5, 1.0],
        [0.0, -2.0],
        [0.0, 0.0],
        [0.0; 2],
        [1.0, 0.0],
        [0.0; 2],
        10.0,
    );
    assert!((t - 0.5).abs() <= 1e-12, "contact {t:e}");
    // The edge rises at speed 1 to meet it: 1 / 3.
    let t = vertex_edge_contact(
        [0.5, 1.0],
        [0.0, -2.0],
        [0.0, 0.0],
        [0.0, 1.0],
        [1.0, 0.0],
        [0.0, 1.0],
        10.0,
    );
    assert!((t - 1.0 / 3.0).abs() <= 1e-12, "contact {t:e}");
    // Passing beside the edge's end is no contact; nor is a contact after the horizon.
    let t = vertex_edge_contact(
        [1.5, 1.0],
        [0.0, -2.0],
        [0.0, 0.0],
        [0.0; 2],
        [1.0, 0.0],
        [0.0; 2],
        10.0,
    );
    assert_eq!(t, f64::INFINITY);
    let t = vertex_edge_contact(
        [0.5, 1.0],
        [0.0, -2.0],
        [0.0, 0.0],
        [0.0; 2],
        [1.0, 0.0],
        [0.0; 2],
        0.4,
    );
    assert_eq!(t, f64::INFINITY);
    // An outline (a square with a notch) whose notch closes: vertex 5 of the notch at
    // (1, 0.5) moves right onto edge 1-2 at x = 2: contact at t = 0.5 of a motion of 2.
    let uv = vec![
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [0.0, 1.0],
        [0.0, 0.6],
        [1.0, 0.5],
        [0.0, 0.4],
    ];
    let mut to = uv.clone();
    to[5] = [3.0, 0.5];
    let outline: Vec<u32> = (0..7).collect();
    let t = outline_contact(&outline, &uv, &to, 2.0);
    assert!((t - 0.5).abs() <= 1e-12, "outline contact {t:e}");
    assert_eq!(outline_contact(&outline, &uv, &uv, 2.0), f64::INFINITY);
}

#[test]
fn tutte_start_is_injective_with_the_surface_area() {
    for (name, mesh) in catalogue() {
        let topology = Topology::new(&mesh);
        let geometry = FaceGeometry::new(&mesh);
        let uv = tutte_embedding(&mesh, &topology, geometry.total_area).unwrap();
        assert_eq!(flipped(&mesh, &uv), 0, "{name}: Tutte start flips");
        assert_eq!(crossings(&mesh, &uv), 0, "{name}: Tutte outline crosses");
        let area: f64 = mesh
            .triangles()
            .iter()
            .map(|t| 0.5 * det(t.map(|v| uv[v as usize])))
            .sum();
        // The polygon inscribed in the circle of the surface's area: a little less.
        let ratio = area / geometry.total_area;
        assert!(ratio > 0.9 && ratio <= 1.0, "{name}: area ratio {ratio}");
    }
}

/// Generated disks (doubly curved and developable) flattened by default: no inverted face,
/// no outline crossing, a non-increasing objective.
#[test]
fn generated_meshes_flatten_injectively() {
    let mut meshes = catalogue();
    meshes.push(("bodice_front", generate::bodice_front(24, 3)));
    meshes.push(("spline_panel", generate::spline_panel(24, 5)));
    meshes.push((
        "irregular_hemisphere",
        generate::irregular_hemisphere(1500, 11),
    ));
    for (name, mesh) in meshes {
        let mut s = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
        let report = s.flatten().unwrap();
        assert_eq!(flipped(&mesh, s.uv()), 0, "{name}: flipped faces");
        assert_eq!(report.flipped, 0, "{name}: reported flipped faces");
        assert_eq!(crossings(&mesh, s.uv()), 0, "{name}: outline crossings");
        assert_non_increasing(name, s.objective_history(), area(&mesh));
    }
}

/// A start that folds (a warm start with a face pushed across its neighbour) is never
/// made worse: the line search adds no inverted face, and the history does not rise.
#[test]
fn a_folded_warm_start_gains_no_flipped_face() {
    let mesh = generate::saddle(12, 1.0, 1.2);
    let mut s = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    s.flatten().unwrap();
    let mut uv = s.uv().to_vec();
    // Vertex 20 (interior) across vertex 21.
    let (a, b) = (uv[20], uv[21]);
    uv[20] = [b[0] + (b[0] - a[0]), b[1] + (b[1] - a[1])];
    let before = flipped(&mesh, &uv);
    assert!(before > 0);
    s.set_uv(&uv).unwrap();
    let mut last = before;
    for _ in 0..40 {
        s.step(1).unwrap();
        let now = flipped(&mesh, s.uv());
        assert!(now <= last, "flipped faces rose from {last} to {now}");
        last = now;
    }
    assert_non_increasing("folded start", s.objective_history(), area(&mesh));
}

/// `injective: false` is the solver without the safeguards, bit for bit: here on a mesh
/// whose unconstrained iterations fold (a wavy, strongly curved strip).
#[test]
fn injective_false_is_the_unconstrained_solver() {
    let (name, mesh) = ("saddle", generate::saddle(20, 1.0, 1.2));
    let off = SolverOptions {
        injective: false,
        ..SolverOptions::default()
    };
    let mut a = Solver::new(&mesh, &Constraints::new(), &off).unwrap();
    a.flatten().unwrap();
    let mut b = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    b.set_injective(false);
    b.flatten().unwrap();
    let bits = |s: &Solver| {
        s.uv()
            .iter()
            .map(|w| [w[0].to_bits(), w[1].to_bits()])
            .collect::<Vec<_>>()
    };
    assert_eq!(
        bits(&a),
        bits(&b),
        "{name}: set_injective(false) differs from the option"
    );
    assert_eq!(a.objective_history().len(), b.objective_history().len());
}

#[test]
fn pins_that_invert_a_face_are_refused() {
    let mesh = generate::saddle(6, 1.0, 1.0);
    let t = mesh.triangles()[0];
    let mut pins = Constraints::new();
    // The face's corners pinned clockwise.
    pins.pin_uv(t[0], 0.0, 0.0)
        .pin_uv(t[1], 0.0, 1.0)
        .pin_uv(t[2], 1.0, 0.0);
    let refusal = |c: &Constraints| {
        let mut s = Solver::new(&mesh, c, &SolverOptions::default()).unwrap();
        s.flatten().expect_err("refused")
    };
    let e = refusal(&pins);
    assert_eq!(e.kind, ErrorKind::InvalidConstraints);
    assert!(
        e.message.contains("face 0") && e.message.contains("inverted"),
        "{}",
        e.message
    );
    // Without the safeguards they are honoured as before.
    let mut s = Solver::new(&mesh, &pins, &SolverOptions::default()).unwrap();
    s.set_injective(false);
    let report = s.flatten().unwrap();
    assert!(report.flipped > 0);
    // Three corners of one face on one same-u line collapse it.
    let mut line = Constraints::new();
    line.same_u(&[t[0], t[1], t[2]]);
    let e = refusal(&line);
    assert!(
        e.message.contains("face 0") && e.message.contains("collapse"),
        "{}",
        e.message
    );
}

/// The shared meshes: no flips, no crossings, error at or below the authors' code.
#[test]
fn shared_meshes_flatten_injectively() {
    check_shared(&[
        ("cathead.obj", 0.815),
        ("bob.obj", 0.101),
        ("pringles2.obj", 5.91e-5),
    ]);
}

/// Octo_cut2: its LSCM start's outline crosses itself, so the run starts from Tutte's
/// embedding; the flip-free line search alone stalls there at error_avg ~2e5, and
/// `flatten` runs again with the collapse and outline barrier (see `flatten::barrier`)
/// instead of falling back to the unconstrained result (5 flips, 27 crossings).
#[test]
fn octo_cut2_flattens_injectively() {
    check_shared(&[("Octo_cut2.obj", 0.287)]);
}

fn check_shared(meshes: &[(&str, f64)]) {
    for &(name, authors) in meshes {
        let Some(mesh) = shared_mesh(name) else {
            return;
        };
        let mut s = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
        let report = s.flatten().unwrap();
        assert!(!report.injective_abandoned, "{name}: {report:?}");
        assert_eq!(flipped(&mesh, s.uv()), 0, "{name}: flipped");
        assert_eq!(crossings(&mesh, s.uv()), 0, "{name}: crossings");
        assert!(
            report.error_avg <= authors,
            "{name}: error_avg {:e} above the authors' {authors}",
            report.error_avg
        );
        assert_non_increasing(name, s.objective_history(), area(&mesh));
    }
}

/// Octo_cut2's barrier run must not hinge on how the input is written: the narrow
/// barrier of before let error_avg flicker between 0.06 and 1.9 along the run, so where
/// it stopped decided the result. With the barrier acting below area ratio 1 the error
/// falls steadily; five renderings (float32, rotated, relabelled, in mm, as read) must
/// all end injective (independent counts), below the authors' 0.287, within a factor 3
/// of each other, in at most 400 iterations (the quality rule alone needed 733; the
/// narrow barrier 928). Measured: 173–224 iterations, error_avg 2.98e-2 … 5.66e-2.
#[test]
fn octo_cut2_barrier_run_does_not_depend_on_how_the_input_is_written() {
    let Some(variants) = crate::flatten_shared_meshes::octo_cut2_renderings() else {
        return;
    };
    let mut errors = Vec::new();
    for (name, mesh) in &variants {
        let mut s = Solver::new(mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
        let report = s.flatten().unwrap();
        println!(
            "Octo_cut2 {name}: {} iterations, error_avg {:e}",
            report.iterations, report.error_avg
        );
        assert!(!report.injective_abandoned, "{name}: {report:?}");
        assert_eq!(flipped(mesh, s.uv()), 0, "{name}: flipped");
        assert_eq!(crossings(mesh, s.uv()), 0, "{name}: crossings");
        assert!(report.error_avg <= 0.287, "{name}: {report:?}");
        assert!(report.iterations <= 400, "{name}: {report:?}");
        errors.push(report.error_avg);
    }
    let (lo, hi) = errors
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
    assert!(hi <= 3.0 * lo, "error_avg spread {lo:e}…{hi:e}");
}

/// Where nothing folds, the safeguards change nothing measurable.
#[test]
fn non_folding_shared_meshes_are_unchanged() {
    for name in ["bob.obj", "pringles2.obj"] {
        let Some(mesh) = shared_mesh(name) else {
            return;
        };
        let run = |injective: bool| {
            let o = SolverOptions {
                injective,
                ..SolverOptions::default()
            };
            let mut s = Solver::new(&mesh, &Constraints::new(), &o).unwrap();
            s.flatten().unwrap()
        };
        let (on, off) = (run(true), run(false));
        let relative = (on.error_avg - off.error_avg).abs() / off.error_avg;
        assert!(
            relative <= 1e-6,
            "{name}: error_avg {:e} against {:e}",
            on.error_avg,
            off.error_avg
        );
    }
}

/// Octo_cut2's unconstrained optimum folds (its limbs lie on each other); the default
/// result does not, and it is the injective run's own, not a fallback.
#[test]
fn octo_cut2_folds_only_without_the_safeguards() {
    let Some(mesh) = shared_mesh("Octo_cut2.obj") else {
        return;
    };
    let unconstrained = SolverOptions {
        injective: false,
        ..SolverOptions::default()
    };
    let mut u = Solver::new(&mesh, &Constraints::new(), &unconstrained).unwrap();
    let plain = u.flatten().unwrap();
    assert!(flipped(&mesh, u.uv()) > 0, "{plain:?}");
    assert!(crossings(&mesh, u.uv()) > 0, "{plain:?}");
    let mut s = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    let report = s.flatten().unwrap();
    assert!(!report.injective_abandoned, "{report:?}");
    assert!(report.converged, "{report:?}");
    assert_eq!(report.flipped, 0);
    assert_eq!(s.error().overlaps, 0);
    assert!(report.error_avg <= 0.287, "{report:?}");
}

/// Octo_cut2's first injective attempt (the flip-free line search alone from the Tutte
/// start) has every step cut below a tenth from its first iteration: `flatten` gives it up
/// after its 5 probe iterations and starts the barrier attempt (the progress callback's
/// iteration count starts again at 1 with each start), instead of running it to its stall
/// (61 iterations).
#[test]
fn octo_cut2_gives_up_the_stalled_attempt_after_the_probe() {
    let Some(mesh) = shared_mesh("Octo_cut2.obj") else {
        return;
    };
    let mut s = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    let mut runs: Vec<u32> = Vec::new();
    let report = s
        .flatten_with_progress(&mut |iteration, _| {
            if iteration == 1 {
                runs.push(0);
            }
            *runs.last_mut().unwrap() += 1;
            std::ops::ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(runs.len(), 2, "{runs:?}");
    assert_eq!(runs[0], 5, "{runs:?}");
    assert_eq!(report.iterations, runs[0] + runs[1], "{report:?}");
    assert!(
        !report.injective_abandoned && report.error_avg <= 0.287,
        "{report:?}"
    );
}

/// The ruffle of cone angle 3π (a circle-skirt hem): its isometric development winds 1.5
/// times round; by default the piece shears instead, with no flip and no crossing, at
/// error_avg ≤ 1e-3 (the target); the 1.9π one stays exact.
#[test]
fn ruffles_flatten_without_overlap_by_default() {
    for (angle, target) in [(3.0, 1e-3), (1.9, 1e-6)] {
        let (mesh, _) = weft::generate::ruffle(angle * std::f64::consts::PI, 240, 8, 0.5, 1.0);
        let mut s = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
        let report = s.flatten().unwrap();
        println!("ruffle {angle}π: {report:?}");
        assert!(!report.injective_abandoned);
        assert_eq!(flipped(&mesh, s.uv()), 0, "{angle}π");
        assert_eq!(crossings(&mesh, s.uv()), 0, "{angle}π");
        assert!(
            report.error_avg <= target,
            "{angle}π: {:e}",
            report.error_avg
        );
    }
}
