//! Grain control: the draped (compass-net) start along the user's grain, same-u / same-v
//! lines seeding it, and the grain report.

use crate::common::*;
use crate::principal_axis::principal_axis;
use weft::{generate, Constraints, ErrorKind, Mesh, Method, Solver, SolverOptions};

/// The saddle z = (x² − y²)/400 (k = 1/200), meshed by its exact compass net with
/// yarn length 10: 21 × 21 nodes, about 200 × 200 mm.
fn saddle_net() -> (Mesh, Vec<[f64; 2]>) {
    generate::compass_saddle(10, 10.0, 1.0 / 200.0)
}

/// A fishnet on the unit sphere: 15 × 15 nodes, yarn length 0.1.
fn sphere_net() -> (Mesh, Vec<[f64; 2]>) {
    generate::sphere_fishnet(7, 0.1, 1.0)
}

fn grain(direction: [f64; 3]) -> Constraints {
    let mut c = Constraints::new();
    c.set_grain(direction, None);
    c
}

fn run(mesh: &Mesh, c: &Constraints, options: &SolverOptions) -> Solver {
    let mut s = Solver::new(mesh, c, options).expect("solver");
    s.flatten().expect("flatten");
    s
}

/// Iterates to the fixed point: the paper's stop rule at 1e-9.
fn fine() -> SolverOptions {
    tight(Method::Chebyshev, 1e-9, 5000)
}

/// Runs the implicit start and then iterations in rounds of 10 until error_avg is at most
/// `target` or 5000 iterations have run; returns the solver (its `iterations()` says how
/// many it took).
fn until(mesh: &Mesh, c: &Constraints, target: f64) -> Solver {
    let options = tight(Method::Chebyshev, 0.0, 5000);
    let mut s = Solver::new(mesh, c, &options).expect("solver");
    while s.iterations() < 5000 {
        s.step(10).expect("step");
        if s.error().error_avg <= target {
            break;
        }
    }
    s
}

/// The vertex of net node (i, j) in a `compass_net` of half-size n.
fn node(n: usize, i: i64, j: i64) -> u32 {
    generate::grid_index(2 * n, (i + n as i64) as usize, (j + n as i64) as usize)
}

#[test]
fn the_generated_nets_are_exact() {
    for (name, (mesh, truth)) in [("saddle", saddle_net()), ("sphere", sphere_net())] {
        let e = error_of(&mesh, &truth);
        println!(
            "{name}: truth error_avg {:e}, max shear {:.2}°",
            e.error_avg, e.max_shear_deg
        );
        assert!(e.error_avg < 1e-25 && e.flipped == 0, "{name}: {e:?}");
        assert!(
            e.max_shear_deg > 1.0,
            "{name}: the net must shear somewhere"
        );
    }
}

/// The saddle and the sphere fishnet, each meshed by its exact compass net, with the grain
/// along the x yarn at the centre: the exact net (error_avg ≤ 1e-8 within 5000 iterations,
/// the warp within 1° of x); without a grain the solver lands elsewhere (the LSCM
/// basin), printed for comparison.
#[test]
fn nets_with_grain_along_their_x_yarn_are_found() {
    for (name, (mesh, _), centre) in [
        ("saddle", saddle_net(), node(10, 0, 0)),
        ("sphere", sphere_net(), node(7, 0, 0)),
    ] {
        let s = until(&mesh, &grain([1.0, 0.0, 0.0]), 1e-8);
        let e = s.error();
        let r = s.grain_report().expect("a grain is set");
        println!(
            "{name}: {} iterations, error_avg {:e}, max shear {:.2}°, grain {r:?}",
            s.iterations(),
            e.error_avg,
            e.max_shear_deg
        );
        assert_eq!(
            r.vertex, centre,
            "{name}: the centre node is nearest the centroid"
        );
        assert!(e.error_avg <= 1e-8, "{name}: error_avg {:e}", e.error_avg);
        assert!(r.angle_deg <= 1.0, "{name}: warp {}° off x", r.angle_deg);
        let plain = run(&mesh, &Constraints::new(), &fine());
        println!(
            "{name} without grain: error_avg {:e}",
            plain.error().error_avg
        );
    }
}

/// A cylinder part with the grain along the axis: the development with u along the axis,
/// exact, the warp parallel to the axis on every face (no spiral).
#[test]
fn cylinder_grain_along_the_axis_is_exact_and_straight() {
    let (mesh, _) = generate::cylinder_patch(12, 16, 1.0, 2.0, 3.0);
    let s = run(&mesh, &grain([0.0, 1.0, 0.0]), &fine());
    let e = s.error();
    let r = s.grain_report().unwrap();
    println!(
        "cylinder: {} iterations, error_avg {:e}, grain {r:?}",
        s.iterations(),
        e.error_avg
    );
    assert!(e.error_avg <= 1e-12, "error_avg {:e}", e.error_avg);
    let worst = warp_angles_to(&mesh, s.uv(), [0.0, 1.0, 0.0])
        .into_iter()
        .fold(0.0, f64::max);
    println!("cylinder: worst warp angle to the axis {worst:.2e}°");
    assert!(
        worst <= 0.5,
        "the warp is {worst}° off the axis on some face"
    );
    // Without a grain the development is just as exact but turned: the warp spirals.
    let plain = run(&mesh, &Constraints::new(), &fine());
    let spiral = warp_angles_to(&mesh, plain.uv(), [0.0, 1.0, 0.0])
        .into_iter()
        .fold(0.0, f64::max);
    println!("cylinder without grain: the warp up to {spiral:.1}° off the axis");
}

/// Per face, the angle in degrees between the warp (image of ∂/∂u) and the line `axis`.
fn warp_angles_to(mesh: &Mesh, uv: &[[f64; 2]], axis: [f64; 3]) -> Vec<f64> {
    let p = mesh.positions();
    mesh.triangles()
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| p[v as usize]);
            let [ua, ub, uc] = t.map(|v| uv[v as usize]);
            // X(uv) affine: [e1 e2] = J [f1 f2] with e the 3-D and f the uv edges.
            let (e1, e2) = (sub(b, a), sub(c, a));
            let (f1, f2) = (
                [ub[0] - ua[0], ub[1] - ua[1]],
                [uc[0] - ua[0], uc[1] - ua[1]],
            );
            let det = f1[0] * f2[1] - f1[1] * f2[0];
            // J e_u = (e1 f2[1] − e2 f1[1]) / det.
            let w: Vec<f64> = (0..3)
                .map(|k| (e1[k] * f2[1] - e2[k] * f1[1]) / det)
                .collect();
            let l = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            let cos = (w[0] * axis[0] + w[1] * axis[1] + w[2] * axis[2]) / l;
            cos.clamp(-1.0, 1.0).acos().to_degrees()
        })
        .collect()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// same_v along the saddle's x centre line (a warp yarn of the exact net) and same_u along
/// its y centre line (a weft yarn) each seed the draped start and reach the exact net.
#[test]
fn same_u_and_same_v_along_an_exact_yarn_reach_the_exact_net() {
    let (mesh, _) = saddle_net();
    let n = 10;
    let warp: Vec<u32> = (-10..=10).map(|i| node(n, i, 0)).collect();
    let weft: Vec<u32> = (-10..=10).map(|j| node(n, 0, j)).collect();
    let mut along_v = Constraints::new();
    along_v.same_v(&warp);
    let mut along_u = Constraints::new();
    along_u.same_u(&weft);
    for (name, c) in [("same_v", along_v), ("same_u", along_u)] {
        let s = until(&mesh, &c, 1e-8);
        let e = s.error();
        println!(
            "{name}: {} iterations, error_avg {:e}, max shear {:.2}°",
            s.iterations(),
            e.error_avg,
            e.max_shear_deg
        );
        assert!(e.error_avg <= 1e-8, "{name}: error_avg {:e}", e.error_avg);
        assert!(
            e.max_shear_deg < 20.0,
            "{name}: max shear {}",
            e.max_shear_deg
        );
        // The LSCM start with the same line lands in the wrong basin (the 79°).
        let mut lscm = Solver::new(&mesh, &c, &fine()).unwrap();
        lscm.init_lscm().unwrap();
        lscm.flatten().unwrap();
        println!("{name} from LSCM: error_avg {:e}", lscm.error().error_avg);
    }
}

/// The grain curve: the saddle's x centre line as the warp yarn, ordered backwards, with
/// the grain direction +x: u still increases along +x.
#[test]
fn grain_curve_is_one_warp_yarn() {
    let (mesh, _) = saddle_net();
    let n = 10;
    let curve: Vec<u32> = (-10..=10).rev().map(|i| node(n, i, 0)).collect();
    let mut c = Constraints::new();
    c.set_grain_curve(&curve).set_grain([1.0, 0.0, 0.0], None);
    let s = until(&mesh, &c, 1e-8);
    let e = s.error();
    let r = s.grain_report().unwrap();
    println!("curve: error_avg {:e}, grain {r:?}", e.error_avg);
    assert_eq!(r.vertex, node(n, 0, 0));
    assert!(e.error_avg <= 1e-8, "error_avg {:e}", e.error_avg);
    assert!(r.angle_deg <= 1.0, "{r:?}");
    let v0 = s.uv()[curve[0] as usize][1];
    for &v in &curve {
        assert_eq!(
            s.uv()[v as usize][1].to_bits(),
            v0.to_bits(),
            "vertex {v} left the yarn"
        );
    }
    let (first, last) = (s.uv()[curve[0] as usize][0], s.uv()[curve[20] as usize][0]);
    assert!(
        first > last,
        "u must increase along +x: {first} at x > 0, {last} at x < 0"
    );
}

/// Garment-like pieces: the grain along their natural axis at the seed within 0.5°, the
/// error at most twice that of the same piece without a grain.
#[test]
fn garment_like_pieces_keep_the_grain() {
    let bodice = generate::bodice_front(24, 5);
    let panel = generate::spline_panel(24, 9);
    for (name, mesh) in [("bodice", bodice), ("panel", panel)] {
        // The motion rule: under the quality rule the bodice's iterations go on to turn
        // the warp at the seed 2.9° off the grain (the grain is a start, not a constraint).
        let o = SolverOptions {
            stop_rule: weft::StopRule::Motion,
            ..SolverOptions::default()
        };
        let s = run(&mesh, &grain([0.0, 1.0, 0.0]), &o);
        let plain = run(&mesh, &Constraints::new(), &o);
        let r = s.grain_report().unwrap();
        let (e, e0) = (s.error().error_avg, plain.error().error_avg);
        println!(
            "{name}: grain {r:?}, error_avg {e:e} in {} iterations; without grain {e0:e} in {}",
            s.iterations(),
            plain.iterations()
        );
        assert!(
            r.angle_deg <= 0.5,
            "{name}: warp {}° off the grain",
            r.angle_deg
        );
        assert!(
            e <= 2.0 * e0,
            "{name}: {e:e} against {e0:e} without a grain"
        );
    }
}

#[test]
fn bad_grains_are_refused_naming_the_vertex() {
    let (mesh, _) = saddle_net();
    let centre = node(10, 0, 0);
    let cases: Vec<(Constraints, &str, Option<u32>)> = vec![
        (
            grain([0.0, 0.0, 0.0]),
            "must be finite and not zero",
            Some(centre),
        ),
        (
            grain([f64::NAN, 1.0, 0.0]),
            "must be finite and not zero",
            Some(centre),
        ),
        (
            grain([0.0, 0.0, 2.0]),
            "along the surface normal at vertex",
            Some(centre),
        ),
        (
            {
                let mut c = Constraints::new();
                c.set_grain([1.0, 0.0, 0.0], Some(10_000));
                c
            },
            "the grain names vertex 10000",
            Some(10_000),
        ),
        (
            {
                let mut c = Constraints::new();
                c.set_grain_curve(&[node(10, 0, 0), node(10, 2, 0)]);
                c
            },
            "is not an edge path",
            Some(node(10, 2, 0)),
        ),
        (
            {
                let mut c = Constraints::new();
                c.set_grain_curve(&[node(10, 0, 0), node(10, 1, 0)])
                    .set_grain([1.0, 0.0, 0.0], Some(node(10, 5, 5)));
                c
            },
            "is not on the grain curve",
            Some(node(10, 5, 5)),
        ),
    ];
    for (c, message, vertex) in cases {
        let e = Solver::new(&mesh, &c, &SolverOptions::default())
            .err()
            .unwrap_or_else(|| panic!("accepted {c:?}"));
        assert_eq!(e.kind, ErrorKind::InvalidArgument, "{e}");
        assert!(e.to_string().contains(message), "{e}");
        assert_eq!(e.vertex, vertex, "{e}");
    }
    // No grain: init_drape has nothing to follow.
    let mut s = Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    let e = s.init_drape().unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    assert!(s.grain_report().is_none());
}

/// The draped start (quadrants made side by side, vertices located in parallel) and the
/// iterations after it are bit-identical in pools of 1, 2 and 8 threads.
#[test]
fn draped_flattening_is_bit_identical_for_any_thread_count() {
    let mesh = generate::bodice_front(48, 5);
    let run = || {
        let s = run(&mesh, &grain([0.0, 1.0, 0.0]), &SolverOptions::default());
        let bits: Vec<u64> = s.uv().iter().flatten().map(|x| x.to_bits()).collect();
        (bits, s.iterations())
    };
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    for threads in [2, 8] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        assert!(pool.install(run) == serial, "{threads} threads: uv differs");
    }
}

/// On a dome the iterations turn the net towards the orientation the surface favours; the
/// grain line holds the warp through the seed on the grain (without it the shared
/// hemisphere ends 3.1° off along its principal axis). Within 0.5°, as the generated pieces,
/// at an error at most twice that without a grain.
#[test]
fn the_grain_line_holds_the_warp_on_a_dome() {
    let Some(mesh) = shared_mesh("hemisphere.obj") else {
        return;
    };
    let o = SolverOptions::default();
    let plain = run(&mesh, &Constraints::new(), &o);
    // Grains at 20°, 35° (its principal axis, as weft's grain benchmark takes it) and 60° to x.
    for deg in [20.0f64, 35.0, 60.0] {
        let direction = [deg.to_radians().cos(), deg.to_radians().sin(), 0.0];
        let s = run(&mesh, &grain(direction), &o);
        let r = s.grain_report().unwrap();
        let (e, e0) = (s.error().error_avg, plain.error().error_avg);
        println!("hemisphere grain at {deg}°: {r:?}, error_avg {e:e} (without {e0:e})");
        assert!(r.angle_deg <= 0.5, "{deg}°: warp {}° off", r.angle_deg);
        assert!(e <= 2.0 * e0, "{deg}°: {e:e} against {e0:e}");
    }
}

/// The cylinder part with the grain along the axis under the default options (the quality
/// stop rule): the exact development, the warp parallel to the axis on every face. The
/// quality rule's motion floor used to stop this run after 13 iterations at error_avg
/// 1.3e-11 while the objective still fell by a quarter per iteration.
#[test]
fn cylinder_grain_by_default_is_exact_and_parallel_to_the_axis() {
    let (mesh, _) = generate::cylinder_patch(12, 16, 1.0, 2.0, 3.0);
    let s = run(&mesh, &grain([0.0, 1.0, 0.0]), &SolverOptions::default());
    let e = s.error();
    let worst = warp_angles_to(&mesh, s.uv(), [0.0, 1.0, 0.0])
        .into_iter()
        .fold(0.0, f64::max);
    println!(
        "cylinder by default: {} iterations, error_avg {:e}, worst warp angle {worst:e}°",
        s.iterations(),
        e.error_avg
    );
    assert!(e.error_avg <= 1e-12, "error_avg {:e}", e.error_avg);
    assert!(
        worst <= 1e-4,
        "the warp is {worst}° off the axis on some face"
    );
}

/// Flattens with and without `grain` by default and checks the grain's targets: the warp
/// yarn through the seed within 0.5° of the grain, error_avg at most twice that without a
/// grain, and no fold or outline crossing where the piece without a grain has none.
/// The grain is held at the seed (≤ 0.5°), the error stays within `bound` and a piece that
/// neither folds nor overlaps without the grain does not with it.
fn check_grain_kept(name: &str, mesh: &Mesh, direction: [f64; 3], bound: ErrorBound) {
    let o = SolverOptions::default();
    let s = run(mesh, &grain(direction), &o);
    let plain = run(mesh, &Constraints::new(), &o);
    let r = s.grain_report().unwrap();
    let (e, e0) = (s.error(), plain.error());
    println!(
        "{name}: grain {r:?}, error_avg {:e} in {} iterations (flipped {}, overlaps {}); \
         without grain {:e} in {} (flipped {}, overlaps {})",
        e.error_avg,
        s.iterations(),
        e.flipped,
        e.overlaps,
        e0.error_avg,
        plain.iterations(),
        e0.flipped,
        e0.overlaps
    );
    assert!(r.angle_deg <= 0.5, "{name}: warp {}° off", r.angle_deg);
    let limit = match bound {
        ErrorBound::TwiceWithout => 2.0 * e0.error_avg,
        ErrorBound::Authors(authors) => authors,
    };
    assert!(
        e.error_avg <= limit,
        "{name}: {:e} against {:e} without grain (limit {limit:e})",
        e.error_avg,
        e0.error_avg
    );
    if e0.flipped == 0 && e0.overlaps == 0 {
        assert_eq!((e.flipped, e.overlaps), (0, 0), "{name}");
    }
}

/// How far the error with a grain may be from the error without.
#[derive(Clone, Copy)]
enum ErrorBound {
    /// At most twice the piece's error without a grain (the garment-like and generated
    /// pieces).
    TwiceWithout,
    /// At most the authors' code's error on that mesh: pieces whose injective flattening
    /// runs the barrier from the Tutte start with and without the grain (Octo_cut2), where
    /// the two runs end in different basins (measured: 0.217 with, 0.082 without).
    Authors(f64),
}

/// Pieces on which the draped start falls back to LSCM turned onto the grain (the net's
/// fill folds: cathead, Octo_cut2; the egg crates did with the whole net and keep its core
/// since `DRAPE_CORE_RINGS`, see the unit test in `grain`): the grain line along the warp
/// generator still holds the yarn through the seed on the grain. Without it the warp at the
/// seed drifted off the grain during the iterations.
#[test]
fn fallback_starts_keep_the_grain_at_the_seed() {
    check_grain_kept(
        "egg crate 0.3",
        &generate::egg_crate(32, 0.3, 1.0),
        [0.0, 1.0, 0.0],
        ErrorBound::TwiceWithout,
    );
    check_grain_kept(
        "egg crate 0.15 × 2",
        &generate::egg_crate(32, 0.15, 2.0),
        [0.0, 1.0, 0.0],
        ErrorBound::TwiceWithout,
    );
    let shared = [
        ("cathead.obj", ErrorBound::TwiceWithout),
        ("Octo_cut2.obj", ErrorBound::Authors(0.287)),
    ];
    for (name, bound) in shared {
        let Some(mesh) = shared_mesh(name) else {
            return;
        };
        check_grain_kept(name, &mesh, principal_axis(&mesh), bound);
    }
}

/// pringles2, whose ring at the seed folds by ±9° (its faces' warps disagree by 3.6°):
/// the warp yarn through the seed (the line of constant v) follows the grain.
#[test]
fn pringles2_yarn_through_the_seed_follows_the_grain() {
    let Some(mesh) = shared_mesh("pringles2.obj") else {
        return;
    };
    check_grain_kept(
        "pringles2",
        &mesh,
        principal_axis(&mesh),
        ErrorBound::TwiceWithout,
    );
}

/// A B-spline-like panel (0.5 × 0.5, gently doubly curved; also as 300 × 200 mm) with the
/// grain along its side edges (y), as a FreeCAD user sets it: the warp runs along the two
/// side edges at every height and along y on every face, within the piece's total absolute
/// curvature (the sum of |angle defect| over its interior vertices, 1.2° / 1.3°): on a
/// plane the net is the square grid and the warp is exactly parallel to the edges, and it
/// is the curvature that turns the yarns of a Chebyshev net away from the seed's direction
/// (the yarn angles of a net quadrilateral change by its integral curvature, Hazzidakis's
/// formula); against a side edge, that edge's own geodesic turning (Σ |π − angle sum|
/// along it) is added, since the edge is not a yarn and turns on the surface by that much.
/// Without a grain the warp runs at 45° (56° in millimetres) to the edges.
#[test]
fn spline_panel_warp_runs_along_its_edges() {
    let panel = generate::spline_panel(24, 9);
    // The same shape as a 300 × 200 mm panel with 40 mm of rise (FreeCAD's units).
    let millimetres = Mesh::new(
        panel
            .positions()
            .iter()
            .map(|p| [600.0 * p[0], 400.0 * p[1], 500.0 * p[2]])
            .collect(),
        panel.triangles().to_vec(),
    )
    .unwrap();
    for (name, mesh) in [
        ("spline panel 0.5 × 0.5", panel),
        ("spline panel 300 × 200 mm", millimetres),
    ] {
        check_warp_along_side_edges(name, &mesh);
    }
}

/// A sail lofted between two cubic B-splines (FreeCAD's ruled Loft: foot and head with
/// different camber and a twisted head; 0.5 × 0.5, also as a 3 × 4 m sail in millimetres)
/// with the grain along its luff (y): the warp runs along the luff and the leech, the
/// straight rulings bounding it, within the same curvature tolerance as the spline panel
/// (see [`spline_panel_warp_runs_along_its_edges`]): the sail's total absolute curvature,
/// plus, against a side, that side's discrete geodesic turning. Measured: warp to the luff
/// and leech ≤ 0.68° / 0.95° against 1.38° (in mm 0.54° / 0.68° against 1.03°), on every
/// face ≤ 0.68° against 1.32° (in mm: 0.54° against
/// 0.99°); without a grain 46° / 38°.
#[test]
fn lofted_sail_warp_runs_along_its_luff_and_leech() {
    let sail = generate::lofted_sail(24, 5);
    let millimetres = Mesh::new(
        sail.positions()
            .iter()
            .map(|p| [6000.0 * p[0], 8000.0 * p[1], 6000.0 * p[2]])
            .collect(),
        sail.triangles().to_vec(),
    )
    .unwrap();
    for (name, mesh) in [
        ("sail 0.5 × 0.5", sail),
        ("sail 3 × 4 m in mm", millimetres),
    ] {
        check_warp_along_side_edges(name, &mesh);
    }
}

/// See [`spline_panel_warp_runs_along_its_edges`].
fn check_warp_along_side_edges(name: &str, mesh: &Mesh) {
    let mesh = mesh.clone();
    let (curvature, turning) = absolute_curvature_deg(&mesh);
    let tolerance = [curvature + turning[0], curvature + turning[1]];
    for with in [true, false] {
        let c = if with {
            grain([0.0, 1.0, 0.0])
        } else {
            Constraints::new()
        };
        let s = run(&mesh, &c, &SolverOptions::default());
        // Per face touching a side edge (x = 0 or x = 0.5) with an edge on it: the angle
        // between the warp and that boundary edge, oriented along +y.
        let mut sides = [Vec::new(), Vec::new()];
        for (side, y, angle) in warp_angles_to_edges(&mesh, s.uv()).into_iter().flatten() {
            sides[side].push((y, angle));
        }
        // On every face, the angle to y projected onto the face's plane.
        let worst_face = mesh
            .triangles()
            .iter()
            .map(|&t| warp_angle_in_face(&mesh, s.uv(), t, [0.0, 1.0, 0.0]))
            .fold(0.0, f64::max);
        for side in &mut sides {
            side.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let samples: Vec<Vec<(f64, f64)>> = sides
            .iter()
            .map(|side| {
                let k = side.len();
                [0, k / 4, k / 2, 3 * k / 4, k - 1]
                    .map(|i| side[i])
                    .to_vec()
            })
            .collect();
        let worst_side = sides
            .clone()
            .map(|side| side.iter().map(|x| x.1).fold(0.0, f64::max));
        println!(
            "{name}, grain {with}: warp to the side edges at (y, °) x = min {:.3?}, \
             x = max {:.3?}; worst on the edges {worst_side:.3?}° (tolerance {tolerance:.3?}°), \
             worst face to y {worst_face:.3}° (tolerance {curvature:.3}°)",
            samples[0], samples[1]
        );
        assert!(sides.iter().all(|s| s.len() >= 24), "side faces found");
        if with {
            assert!(s.grain_report().unwrap().angle_deg <= 0.5);
            for k in 0..2 {
                assert!(
                    worst_side[k] <= tolerance[k],
                    "side {k}: {}°",
                    worst_side[k]
                );
            }
            assert!(worst_face <= curvature, "{worst_face}° on a face");
        } else {
            assert!(worst_side[0] > 10.0, "without a grain: {worst_side:?}°");
        }
    }
}

/// Per face: for a face with an edge on the side x = min (side 0) or x = max (side 1) of
/// the piece, (side, y of the edge's middle, angle in degrees between the warp and the
/// edge oriented along +y); `None` for the other faces.
fn warp_angles_to_edges(mesh: &Mesh, uv: &[[f64; 2]]) -> Vec<Option<(usize, f64, f64)>> {
    let p = mesh.positions();
    let xs = p.iter().map(|q| q[0]);
    let (lo, hi) = (
        xs.clone().fold(f64::INFINITY, f64::min),
        xs.fold(f64::NEG_INFINITY, f64::max),
    );
    mesh.triangles()
        .iter()
        .map(|t| {
            let (side, a, b) = (0..3).find_map(|k| {
                let (a, b) = (p[t[k] as usize], p[t[(k + 1) % 3] as usize]);
                [lo, hi]
                    .iter()
                    .position(|&x| a[0] == x && b[0] == x)
                    .map(|side| (side, a, b))
            })?;
            let edge = if b[1] > a[1] { sub(b, a) } else { sub(a, b) };
            Some((
                side,
                0.5 * (a[1] + b[1]),
                warp_angle_in_face(mesh, uv, *t, edge),
            ))
        })
        .collect()
}

/// The angle in degrees between the warp of face `t` and `d` projected onto its plane.
fn warp_angle_in_face(mesh: &Mesh, uv: &[[f64; 2]], t: [u32; 3], d: [f64; 3]) -> f64 {
    let p = mesh.positions();
    let [a, b, c] = t.map(|v| p[v as usize]);
    let (e, f) = (sub(b, a), sub(c, a));
    let n = [
        e[1] * f[2] - e[2] * f[1],
        e[2] * f[0] - e[0] * f[2],
        e[0] * f[1] - e[1] * f[0],
    ];
    let k = (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    let d = [d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let face = Mesh::new(p.to_vec(), vec![t]).expect("one face");
    warp_angles_to(&face, uv, d.map(|x| x / l))[0]
}

/// The piece's discrete curvature in degrees: Σ |2π − angle sum| over the interior
/// vertices, and per side x = min / x = max, Σ |π − angle sum| over the boundary
/// vertices strictly inside that side (the side's geodesic turning).
fn absolute_curvature_deg(mesh: &Mesh) -> (f64, [f64; 2]) {
    let p = mesh.positions();
    let n = p.len();
    let mut angle = vec![0.0; n];
    let mut edges = std::collections::HashMap::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let (e, f) = (
                sub(p[b as usize], p[a as usize]),
                sub(p[c as usize], p[a as usize]),
            );
            let cross = [
                e[1] * f[2] - e[2] * f[1],
                e[2] * f[0] - e[0] * f[2],
                e[0] * f[1] - e[1] * f[0],
            ];
            let s = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
            angle[a as usize] += s.atan2(e[0] * f[0] + e[1] * f[1] + e[2] * f[2]);
            *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut boundary = vec![false; n];
    for ((a, b), count) in edges {
        if count == 1 {
            boundary[a as usize] = true;
            boundary[b as usize] = true;
        }
    }
    let pi = std::f64::consts::PI;
    let interior: f64 = (0..n)
        .filter(|&v| !boundary[v])
        .map(|v| (2.0 * pi - angle[v]).abs())
        .sum();
    let (xs, ys) = (p.iter().map(|q| q[0]), p.iter().map(|q| q[1]));
    let (lo, hi) = (
        xs.clone().fold(f64::INFINITY, f64::min),
        xs.fold(f64::NEG_INFINITY, f64::max),
    );
    let (bottom, top) = (
        ys.clone().fold(f64::INFINITY, f64::min),
        ys.fold(f64::NEG_INFINITY, f64::max),
    );
    let side = |x: f64| {
        (0..n)
            .filter(|&v| boundary[v] && p[v][0] == x && p[v][1] != bottom && p[v][1] != top)
            .map(|v| (pi - angle[v]).abs())
            .sum::<f64>()
            .to_degrees()
    };
    (interior.to_degrees(), [side(lo), side(hi)])
}
