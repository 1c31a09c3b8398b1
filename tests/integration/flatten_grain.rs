//! Grain control: the draped (compass-net) start along the user's grain, same-u / same-v
//! lines seeding it, and the grain report.

use crate::common::*;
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
