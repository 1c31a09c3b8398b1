//! The benchmark meshes of `weft-bench --series` (`generate::irregular_hemisphere`,
//! `generate::irregular_sheet`): the requested size, disk topology, well-shaped triangles,
//! the hemisphere on the unit sphere, determinism in the seed.

use weft::generate::{irregular_hemisphere, irregular_sheet};
use weft::{Constraints, Mesh, Solver, SolverOptions};

/// The smallest corner angle of any triangle, in degrees, measured in 3D.
fn min_angle_deg(mesh: &Mesh) -> f64 {
    let p = mesh.positions();
    let mut min = f64::INFINITY;
    for t in mesh.triangles() {
        for c in 0..3 {
            let (a, b, o) = (
                p[t[(c + 1) % 3] as usize],
                p[t[(c + 2) % 3] as usize],
                p[t[c] as usize],
            );
            let u = [a[0] - o[0], a[1] - o[1], a[2] - o[2]];
            let v = [b[0] - o[0], b[1] - o[1], b[2] - o[2]];
            let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
            let cross = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let sin = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
            min = min.min(sin.atan2(dot).to_degrees());
        }
    }
    min
}

/// Every triangle's normal agrees with `up(centroid)` (no fold in the generated surface).
fn all_facing(mesh: &Mesh, up: impl Fn([f64; 3]) -> [f64; 3]) -> bool {
    let p = mesh.positions();
    mesh.triangles().iter().all(|t| {
        let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let g = [
            (a[0] + b[0] + c[0]) / 3.0,
            (a[1] + b[1] + c[1]) / 3.0,
            (a[2] + b[2] + c[2]) / 3.0,
        ];
        let d = up(g);
        n[0] * d[0] + n[1] * d[1] + n[2] * d[2] > 0.0
    })
}

fn assert_size_and_disk(name: &str, mesh: &Mesh, target: usize) {
    let faces = mesh.triangle_count() as f64;
    assert!(
        (faces / target as f64 - 1.0).abs() <= 0.10,
        "{name} {target}: {faces} faces, more than 10% off"
    );
    let report = mesh.validate();
    assert!(report.is_valid(), "{name} {target}: {report}");
    Solver::new(mesh, &Constraints::new(), &SolverOptions::default())
        .unwrap_or_else(|e| panic!("{name} {target}: the solver refuses it: {e}"));
}

const SIZES: [usize; 5] = [3_000, 6_000, 10_000, 30_000, 100_000];

#[test]
fn hemisphere_has_the_size_shape_and_place_asked_for() {
    for target in SIZES {
        let mesh = irregular_hemisphere(target, 1);
        assert_size_and_disk("hemisphere", &mesh, target);
        let angle = min_angle_deg(&mesh);
        assert!(angle > 10.0, "hemisphere {target}: min angle {angle:.2}°");
        for (v, p) in mesh.positions().iter().enumerate() {
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!((r - 1.0).abs() < 1e-12, "vertex {v} at radius {r}");
            assert!(p[2] >= 0.0, "vertex {v} below the equator: z = {}", p[2]);
        }
        assert!(
            all_facing(&mesh, |g| g),
            "hemisphere {target}: an inward face"
        );
    }
}

#[test]
fn sheet_has_the_size_and_shape_asked_for() {
    for target in SIZES {
        let mesh = irregular_sheet(target, 1);
        assert_size_and_disk("sheet", &mesh, target);
        let angle = min_angle_deg(&mesh);
        assert!(angle > 10.0, "sheet {target}: min angle {angle:.2}°");
        assert!(
            all_facing(&mesh, |_| [0.0, 0.0, 1.0]),
            "sheet {target}: a face down"
        );
    }
}

#[test]
fn the_sizes_of_the_full_series_stay_within_ten_percent() {
    // Only the counts: the 300k and 1M meshes themselves are left to the benchmark.
    for target in [3_000usize, 10_000, 30_000, 100_000, 300_000, 1_000_000] {
        let rings = (target as f64 / 6.0).sqrt().round();
        let n = (target as f64 / 2.0).sqrt().round();
        for faces in [6.0 * rings * rings, 2.0 * n * n] {
            assert!(
                (faces / target as f64 - 1.0).abs() <= 0.10,
                "{target}: {faces}"
            );
        }
    }
    assert_eq!(irregular_hemisphere(3_000, 1).triangle_count(), 6 * 22 * 22);
    assert_eq!(irregular_sheet(3_000, 1).triangle_count(), 2 * 39 * 39);
}

#[test]
fn triangle_sizes_vary_and_vertices_are_shuffled() {
    let mesh = irregular_hemisphere(10_000, 1);
    let p = mesh.positions();
    let areas: Vec<f64> = mesh
        .triangles()
        .iter()
        .map(|t| {
            let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let n = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
        })
        .collect();
    let max = areas.iter().cloned().fold(0.0, f64::max);
    let min = areas.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(max / min > 2.0, "areas too uniform: {min:e}..{max:e}");
    // The pole is not vertex 0 and the first triangle does not start at the centre.
    assert!(p[0][2] < 0.999, "vertex 0 is still the pole");
}

#[test]
fn generators_are_deterministic_in_the_seed() {
    for f in [irregular_hemisphere, irregular_sheet] {
        let (a, b, c) = (f(3_000, 5), f(3_000, 5), f(3_000, 6));
        assert_eq!(a.positions(), b.positions());
        assert_eq!(a.triangles(), b.triangles());
        assert_ne!(a.positions(), c.positions());
    }
}
