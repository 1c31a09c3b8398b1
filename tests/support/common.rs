//! Helpers shared by the `flatten_*` integration tests.
#![allow(dead_code)]

use weft::generate;
use weft::{Constraints, Mesh, Method, Solver, SolverOptions};

/// Machine epsilon.
pub const EPS: f64 = f64::EPSILON;

pub fn options(method: Method) -> SolverOptions {
    SolverOptions {
        method,
        ..SolverOptions::default()
    }
}

/// Options that iterate to (near) the fixed point: the motion rule, relative uv change
/// below `tol` (0: every iteration runs).
pub fn tight(method: Method, tol: f64, max_iterations: u32) -> SolverOptions {
    SolverOptions {
        method,
        stop_rule: weft::StopRule::Motion,
        tolerance: tol,
        max_iterations,
        ..SolverOptions::default()
    }
}

/// LSCM start, then `flatten()`; returns the solver.
pub fn solve(mesh: &Mesh, constraints: &Constraints, options: &SolverOptions) -> Solver {
    let mut s = Solver::new(mesh, constraints, options).expect("solver");
    s.init_lscm().expect("lscm");
    s.flatten().expect("flatten");
    s
}

/// The Chebyshev error summary of a given uv on `mesh`.
pub fn error_of(mesh: &Mesh, uv: &[[f64; 2]]) -> weft::ErrorSummary {
    let mut s = Solver::new(mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    s.set_uv(uv).unwrap();
    s.error()
}

/// Total 3-D area.
pub fn area(mesh: &Mesh) -> f64 {
    let p = mesh.positions();
    mesh.triangles()
        .iter()
        .map(|t| {
            let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
            let (e, f) = (
                [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
                [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
            );
            let n = [
                e[1] * f[2] - e[2] * f[1],
                e[2] * f[0] - e[0] * f[2],
                e[0] * f[1] - e[1] * f[0],
            ];
            0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
        })
        .sum()
}

/// Largest |d_ij(a) − d_ij(b)| / diameter(a) over all vertex pairs: 0 iff a and b are
/// congruent (rigid motion or reflection).
pub fn pairwise_distance_deviation(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
    let (mut worst, mut diam) = (0.0f64, 0.0f64);
    for i in 0..a.len() {
        for j in i + 1..a.len() {
            let (x, y) = (d(a[i], a[j]), d(b[i], b[j]));
            worst = worst.max((x - y).abs());
            diam = diam.max(x);
        }
    }
    worst / diam
}

/// Best proper rigid motion (rotation + translation, no reflection) taking `b` onto `a`
/// (2-D Procrustes); returns the largest point residual divided by the diameter of `a`.
pub fn rigid_residual(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let n = a.len() as f64;
    let ca = a
        .iter()
        .fold([0.0, 0.0], |s, p| [s[0] + p[0] / n, s[1] + p[1] / n]);
    let cb = b
        .iter()
        .fold([0.0, 0.0], |s, p| [s[0] + p[0] / n, s[1] + p[1] / n]);
    let (mut dot, mut cross) = (0.0, 0.0);
    for (p, q) in a.iter().zip(b) {
        let (x, y) = ([p[0] - ca[0], p[1] - ca[1]], [q[0] - cb[0], q[1] - cb[1]]);
        dot += x[0] * y[0] + x[1] * y[1];
        cross += y[0] * x[1] - y[1] * x[0];
    }
    let th = cross.atan2(dot);
    let (s, c) = th.sin_cos();
    let mut worst = 0.0f64;
    let mut diam = 0.0f64;
    for (p, q) in a.iter().zip(b) {
        let y = [q[0] - cb[0], q[1] - cb[1]];
        let r = [c * y[0] - s * y[1] + ca[0], s * y[0] + c * y[1] + ca[1]];
        worst = worst.max((r[0] - p[0]).hypot(r[1] - p[1]));
        diam = diam.max((p[0] - ca[0]).hypot(p[1] - ca[1]));
    }
    worst / (2.0 * diam)
}

/// Asserts the objective history never rises, allowing a relative 1e-12 for rounding plus
/// an absolute floor for the rounding noise of Σ A ‖B − Y‖² at a zero-distance minimum:
/// B is a sum of uv · ∇φ terms of size |uv| / h (≤ ~1e2 on the catalogue), so each entry
/// carries an error of ~1e2 ε; with a factor 10 of slack the floor is A (1e3 ε)².
pub fn assert_non_increasing(name: &str, history: &[f64], total_area: f64) {
    assert!(!history.is_empty(), "{name}: no iterations recorded");
    let floor = total_area * (1e3 * EPS).powi(2);
    for (k, w) in history.windows(2).enumerate() {
        assert!(
            w[1] <= w[0] * (1.0 + 1e-12) + floor,
            "{name}: objective rose at iteration {}: {:e} -> {:e} (relative {:e})",
            k + 1,
            w[0],
            w[1],
            (w[1] - w[0]) / w[0]
        );
    }
}

/// The catalogue of small generated meshes (name, mesh), ~200–1200 faces each.
pub fn catalogue() -> Vec<(&'static str, Mesh)> {
    let saddle_map = |s: f64, t: f64| {
        let (x, y) = (s - 0.5, t - 0.5);
        [x, y, 0.6 * (x * x - y * y)]
    };
    vec![
        ("plane", generate::plane(12, 9, 1.3, 1.0).0),
        (
            "irregular_plane",
            generate::irregular(14, 14, 0.35, 1, |s, t| [s, t, 0.0]).0,
        ),
        ("saddle", generate::saddle(20, 1.0, 1.2)),
        ("hemisphere", generate::hemisphere(8, 1.0)),
        (
            "cylinder",
            generate::cylinder_patch(16, 10, 1.0, 2.0, 1.5).0,
        ),
        ("cone", generate::cone_patch(16, 10, 0.5, 0.5, 1.5, 2.5).0),
        (
            "translational_dome",
            generate::translational_arcs(16, 1.0, 1.5).0,
        ),
        (
            "translational_saddle",
            generate::translational_arcs(16, 1.0, -1.2).0,
        ),
        ("sheared_square", generate::sheared_square(12, 60.0).0),
        ("wavy_plane", generate::wavy_plane(24, 8, 0.08, 1.5).0),
        ("egg_crate", generate::egg_crate(20, 0.08, 1.0)),
        (
            "noisy_saddle",
            generate::noisy(&generate::saddle(16, 1.0, 1.2), 0.01, 7),
        ),
        (
            "irregular_saddle",
            generate::irregular(20, 20, 0.4, 3, saddle_map).0,
        ),
    ]
}

/// `../shared/meshes/<name>` relative to the crate root, or `None` (with a note) when the
/// directory is absent.
pub fn shared_mesh(name: &str) -> Option<Mesh> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/meshes");
    if !dir.is_dir() {
        println!("note: {} is absent; skipping {name}", dir.display());
        return None;
    }
    Some(Mesh::from_file(dir.join(name)).expect("shared mesh reads"))
}
