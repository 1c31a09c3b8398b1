//! The ruffle (a developable cone annulus, cut open once) and darts: its exact development,
//! the default flattening of the ruffle whose development does not overlap, and
//! `weft flatten --darts` on the one whose development does.

use crate::common::*;
use std::f64::consts::PI;
use weft::generate;
use weft::Mesh;

/// The ruffle of the tests: 240 cells along the hem (40 per wave above 2π), 8 across.
fn ruffle(cone_angle: f64) -> (Mesh, Vec<[f64; 2]>) {
    generate::ruffle(cone_angle, 240, 8, 0.5, 1.0)
}

/// The pairs of boundary edges (in uv) that cross, by brute force over all pairs: edges
/// sharing a vertex are skipped, a crossing is a strict sign change on both segments
/// (independent of the library's own count).
fn crossings(mesh: &Mesh, uv: &[[f64; 2]]) -> usize {
    let mut count = std::collections::HashMap::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry([a.min(b), a.max(b)]).or_insert(0) += 1;
        }
    }
    let mut edges: Vec<[u32; 2]> = count
        .into_iter()
        .filter(|&(_, n)| n == 1)
        .map(|(e, _)| e)
        .collect();
    edges.sort();
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let mut n = 0;
    for (i, e) in edges.iter().enumerate() {
        for f in &edges[i + 1..] {
            if e.iter().any(|v| f.contains(v)) {
                continue;
            }
            let [a, b] = e.map(|v| uv[v as usize]);
            let [c, d] = f.map(|v| uv[v as usize]);
            let (o1, o2) = (orient(a, b, c), orient(a, b, d));
            let (o3, o4) = (orient(c, d, a), orient(c, d, b));
            if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn ruffle_development_is_isometric_and_overlaps_only_above_two_pi() {
    for (theta, overlapping) in [(1.9 * PI, false), (3.0 * PI, true)] {
        let (mesh, gt) = ruffle(theta);
        assert!(
            mesh.validate().is_valid(),
            "{:?}",
            mesh.validate().first_error()
        );
        assert_eq!(mesh.vertex_count(), 241 * 9);
        // The hem has arc length θ r along every ring: the curve on the unit sphere has
        // length θ, so the outer ring (r2 = 1) is θ long less the chord deficit, about
        // h²κ²/24 relative (h = θ / 240, κ up to ~7 on the flounces: under 2e-3).
        let p = mesh.positions();
        let ring: f64 = (0..240)
            .map(|i| {
                let (a, b) = (p[8 * 241 + i], p[8 * 241 + i + 1]);
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            })
            .sum();
        assert!(
            ring < theta && ring > theta * (1.0 - 2e-3),
            "θ = {theta}: outer ring {ring}"
        );
        // The two ends of the cut are separate vertices at the same point.
        assert_eq!(p[0], p[240]);
        let e = error_of(&mesh, &gt);
        println!(
            "θ = {theta}: exact development error_avg {:e}, face max {:e}",
            e.error_avg, e.face_max
        );
        assert!(
            e.error_avg < 1e-24 && e.face_max < 1e-22 && e.flipped == 0,
            "{e:?}"
        );
        let c = crossings(&mesh, &gt);
        println!("θ = {theta}: development outline crossings {c}");
        assert_eq!(c > 0, overlapping, "θ = {theta}: {c} crossings");
    }
}

#[test]
fn ruffle_below_two_pi_flattens_exactly_by_default() {
    let (mesh, _) = ruffle(1.9 * PI);
    let mut s = weft::Solver::new(
        &mesh,
        &weft::Constraints::new(),
        &weft::SolverOptions::default(),
    )
    .unwrap();
    let r = s.flatten().unwrap();
    let e = s.error();
    let c = crossings(&mesh, s.uv());
    println!(
        "ruffle 1.9π default: {} iterations, error_avg {:e}, flipped {}, crossings {c}",
        r.iterations, e.error_avg, e.flipped
    );
    assert!(
        e.error_avg <= 1e-6 && e.flipped == 0 && c == 0,
        "{e:?}, {c} crossings"
    );
}
