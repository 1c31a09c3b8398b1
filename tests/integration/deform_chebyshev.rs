//! Chebyshev deformation (paper Sec. 5.3): properties with known answers, measured.

use weft::generate::{self, grid_index};
use weft::io::obj::read_obj_corner_uv;
use weft::{Collider, Deformer, DeformerOptions, Mesh, Solver, SolverOptions};

fn max_displacement(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max)
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn a_chebyshev_flattened_saddle_stays_put_without_handles_or_forces() {
    let mesh = generate::saddle(20, 1.0, 0.6);
    let mut solver = Solver::new(
        &mesh,
        &weft::Constraints::new(),
        &SolverOptions {
            tolerance: 1e-9,
            max_iterations: 3000,
            ..SolverOptions::default()
        },
    )
    .unwrap();
    solver.flatten().unwrap();
    let err = solver.error().error_avg;
    let uv = solver.uv().to_vec();
    let mut d = Deformer::new(&mesh, &uv, &DeformerOptions::default()).unwrap();
    let before = d.mean_stretch_error();
    let report = d.step(50).unwrap();
    let moved = max_displacement(d.positions(), mesh.positions());
    eprintln!(
        "saddle: flattening error_avg {err:.3e}, mean |‖J‖−1| {before:.3e} -> {:.3e}, \
         max displacement {moved:.3e} (size 1), {} iterations, change {:.3e}",
        d.mean_stretch_error(),
        report.iterations,
        report.change
    );
    assert!(moved < 1e-3, "moved {moved}");
    assert!(d.mean_stretch_error() <= before + 1e-12);
}

#[test]
fn a_square_with_two_corners_fixed_and_a_third_pulled_shears_into_a_diamond() {
    let n = 16;
    let (mesh, uv) = generate::plane(n, n, 1.0, 1.0);
    let mut d = Deformer::new(
        &mesh,
        &uv,
        &DeformerOptions {
            tolerance: 1e-10,
            max_iterations: 1000,
            ..DeformerOptions::default()
        },
    )
    .unwrap();
    let pulled = grid_index(n, 0, n);
    d.set_handles(&[
        (grid_index(n, 0, 0), [0.0, 0.0, 0.0]),
        (grid_index(n, n, 0), [1.0, 0.0, 0.0]),
        (pulled, [0.0, 1.0, 0.0]),
    ])
    .unwrap();
    // Drag the corner (0, 1) along the unit circle to 60° in 1° moves, as a user would, 20
    // iterations per move. (A single 30° jump lands in a local minimum: mean stretch error
    // 8e-4, mean shear 25°, fourth corner 0.13 off.)
    for k in 1..=30 {
        let a = (90.0 - k as f64).to_radians();
        d.move_handle(pulled, [a.cos(), a.sin(), 0.0]).unwrap();
        d.step(20).unwrap();
    }
    let report = d.deform().unwrap();
    let e2 = [60f64.to_radians().cos(), 60f64.to_radians().sin(), 0.0];
    let stretch = d.mean_stretch_error();
    let shear: Vec<f64> = d.shear_angles_deg();
    let mean_shear = shear.iter().sum::<f64>() / shear.len() as f64;
    let far = d.positions()[grid_index(n, n, n) as usize];
    let corner_error = dist(far, [1.0 + e2[0], e2[1], 0.0]);
    eprintln!(
        "diamond: {} iterations in all (converged {}), mean |‖J_i‖−1| {stretch:.3e}, mean shear \
         {mean_shear:.3}° (uniform shear: 30°), fourth corner off by {corner_error:.3e}",
        d.iterations(),
        report.converged
    );
    assert!(stretch < 1e-3, "mean stretch error {stretch}");
    assert!((mean_shear - 30.0).abs() < 0.1, "mean shear {mean_shear}");
    assert!(corner_error < 1e-3, "{far:?}");
    assert_eq!(d.factorizations(), 1);
}

#[test]
fn moving_handle_targets_does_not_refactor_but_changing_the_set_does() {
    let n = 8;
    let (mesh, uv) = generate::plane(n, n, 1.0, 1.0);
    let mut d = Deformer::new(&mesh, &uv, &DeformerOptions::default()).unwrap();
    let h = [
        (grid_index(n, 0, 0), [0.0, 0.0, 0.0]),
        (grid_index(n, n, 0), [1.0, 0.0, 0.0]),
    ];
    d.set_handles(&h).unwrap();
    d.step(2).unwrap();
    for k in 0..5 {
        d.move_handle(h[1].0, [1.0, 0.0, 0.05 * k as f64]).unwrap();
        d.step(1).unwrap();
    }
    d.set_handles(&[(h[0].0, [0.0, 0.0, 0.1]), (h[1].0, [1.0, 0.0, 0.0])])
        .unwrap();
    d.step(1).unwrap();
    assert_eq!(d.factorizations(), 1);
    assert_eq!(d.positions()[h[0].0 as usize], [0.0, 0.0, 0.1]);
    d.set_handles(&h[..1]).unwrap();
    d.step(1).unwrap();
    assert_eq!(d.factorizations(), 2);
    assert!(d.move_handle(h[1].0, [0.0; 3]).is_err());
}

fn hanging_cloth(options: DeformerOptions) -> (Deformer, weft::DeformReport, Mesh) {
    let n = 8;
    let (mesh, uv) = generate::plane(n, n, 1.0, 1.0);
    let mut d = Deformer::new(&mesh, &uv, &options).unwrap();
    let p = mesh.positions();
    let hs: Vec<(u32, [f64; 3])> = [
        grid_index(n, 0, n),
        grid_index(n, n, n),
        grid_index(n, n / 2, 0),
    ]
    .iter()
    .map(|&v| (v, p[v as usize]))
    .collect();
    d.set_handles(&hs).unwrap();
    let r = d.deform().unwrap();
    (d, r, mesh)
}

#[test]
fn hanging_from_three_vertices_under_gravity_it_settles() {
    let tolerance = 1e-7;
    let (d, r, mesh) = hanging_cloth(DeformerOptions {
        gravity: [0.0, 0.0, -9.81],
        time_step: 0.02,
        damping: 0.2,
        tolerance,
        max_iterations: 20000,
        ..DeformerOptions::default()
    });
    let sag = mesh
        .positions()
        .iter()
        .zip(d.positions())
        .map(|(a, b)| a[2] - b[2])
        .fold(0.0, f64::max);
    let speed = d
        .velocities()
        .iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        .fold(0.0, f64::max);
    eprintln!(
        "hanging (dynamic, h = 0.02): settled after {} steps (last change {:.2e}), sag {sag:.3}, \
         max speed {speed:.2e}, mean |‖J‖−1| {:.3e}",
        r.iterations,
        r.change,
        d.mean_stretch_error()
    );
    assert!(r.converged && r.change < tolerance);
    assert!(sag > 0.2, "the cloth should hang down, sag {sag}");
    // The quasi-static equilibrium is the same shape.
    let (s, rs, _) = hanging_cloth(DeformerOptions {
        gravity: [0.0, 0.0, -9.81],
        tolerance,
        max_iterations: 20000,
        ..DeformerOptions::default()
    });
    let gap = max_displacement(s.positions(), d.positions());
    eprintln!(
        "hanging (quasi-static): {} iterations, max distance to the dynamic rest shape {gap:.3e}",
        rs.iterations
    );
    assert!(rs.converged);
    assert!(gap < 1e-2, "gap {gap}");
}

#[test]
fn no_vertex_ends_inside_a_sphere_collider() {
    let n = 20;
    let (flat, uv) = generate::plane(n, n, 1.0, 1.0);
    let p: Vec<[f64; 3]> = flat
        .positions()
        .iter()
        .map(|q| [q[0] - 0.5, q[1] - 0.5, 0.35])
        .collect();
    let mesh = Mesh::new(p, flat.triangles().to_vec()).unwrap();
    let (center, radius) = ([0.0, 0.0, 0.0], 0.3);
    let mut d = Deformer::new(
        &mesh,
        &uv,
        &DeformerOptions {
            gravity: [0.0, 0.0, -9.81],
            time_step: 0.01,
            damping: 0.02,
            tolerance: 0.0,
            ..DeformerOptions::default()
        },
    )
    .unwrap();
    d.add_collider(Collider::sphere(center, radius).unwrap());
    let mut worst = f64::INFINITY;
    let mut pushed = 0;
    for _ in 0..150 {
        let r = d.step(1).unwrap();
        pushed = pushed.max(r.pushed);
        let inside = d
            .positions()
            .iter()
            .map(|&q| dist(q, center))
            .fold(f64::INFINITY, f64::min);
        worst = worst.min(inside);
    }
    let lowest = d
        .positions()
        .iter()
        .map(|q| q[2])
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "sphere: smallest vertex distance to the centre over 150 steps {worst:.6} (radius \
         {radius}), up to {pushed} vertices pushed per step, lowest z {lowest:.3}"
    );
    assert!(worst >= radius * (1.0 - 1e-12), "{worst}");
    assert!(pushed > 0, "the cloth never reached the sphere");
    assert!(lowest < 0.0, "the cloth should drape down the sides");
}

#[test]
fn without_dynamics_the_objective_never_increases() {
    let mesh = generate::saddle(16, 1.0, 1.0);
    let (_, plane_uv) = generate::plane(16, 16, 1.0, 1.0);
    // A uv that is not a Chebyshev flattening of the saddle: the iterations have work to do.
    let uv: Vec<[f64; 2]> = plane_uv.iter().map(|w| [w[0] * 1.1, w[1] * 0.95]).collect();
    for (name, options) in [
        ("plain", DeformerOptions::default()),
        (
            "shear + bending + quasi-static gravity",
            DeformerOptions {
                shear_weight: 0.3,
                bending_weight: 1e-3,
                gravity: [0.0, 0.0, -9.81],
                ..DeformerOptions::default()
            },
        ),
    ] {
        let mut d = Deformer::new(&mesh, &uv, &options).unwrap();
        d.set_handles(&[
            (grid_index(16, 0, 0), [-0.5, -0.5, 0.0]),
            (grid_index(16, 16, 16), [0.5, 0.6, 0.2]),
        ])
        .unwrap();
        d.step(100).unwrap();
        let h = d.objective_history();
        let worst_rise = h
            .windows(2)
            .map(|w| (w[1] - w[0]) / w[0].abs().max(1e-300))
            .fold(f64::NEG_INFINITY, f64::max);
        eprintln!(
            "objective ({name}): {:.6e} -> {:.6e} over {} iterations, largest relative rise \
             {worst_rise:.2e}",
            h[0],
            h[h.len() - 1],
            h.len() - 1
        );
        assert!(h.len() > 10);
        assert!(worst_rise <= 1e-12, "{name}: rose by {worst_rise}");
        assert!(h[h.len() - 1] < h[0]);
    }
}

#[test]
fn a_cylinder_cut_open_only_in_uv_deforms_on_its_original_vertices() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/meshes/deform/scaled_cyl.obj");
    if !path.exists() {
        eprintln!("note: {} not found; cylinder test skipped", path.display());
        return;
    }
    let (mesh, corner_uv) = read_obj_corner_uv(&path).unwrap();
    assert!(weft::io::read_obj_with_uv(&path).unwrap().1.is_none());
    // Seam vertices: corners of one vertex name different vt.
    let mut first_vt = vec![u32::MAX; mesh.vertex_count()];
    let mut seam = vec![false; mesh.vertex_count()];
    for (tri, c) in mesh.triangles().iter().zip(&corner_uv.corners) {
        for k in 0..3 {
            let v = tri[k] as usize;
            if first_vt[v] == u32::MAX {
                first_vt[v] = c[k];
            } else if first_vt[v] != c[k] {
                seam[v] = true;
            }
        }
    }
    let seam_count = seam.iter().filter(|&&s| s).count();
    assert!(seam_count > 0);
    // Hold the bottom ring, turn the top ring by 30° about the axis.
    let p = mesh.positions();
    let (zmin, zmax) = p
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q[2]), b.max(q[2]))
        });
    let n = p.len() as f64;
    let c = [
        p.iter().map(|q| q[0]).sum::<f64>() / n,
        p.iter().map(|q| q[1]).sum::<f64>() / n,
    ];
    let (s, co) = 30f64.to_radians().sin_cos();
    let eps = 1e-3 * (zmax - zmin);
    let mut handles = Vec::new();
    for (v, q) in p.iter().enumerate() {
        if q[2] < zmin + eps {
            handles.push((v as u32, *q));
        } else if q[2] > zmax - eps {
            let (dx, dy) = (q[0] - c[0], q[1] - c[1]);
            handles.push((
                v as u32,
                [c[0] + co * dx - s * dy, c[1] + s * dx + co * dy, q[2]],
            ));
        }
    }
    let mut d =
        Deformer::with_corner_uv(&mesh, &corner_uv.corner_uv(), &DeformerOptions::default())
            .unwrap();
    let before = d.mean_stretch_error();
    d.set_handles(&handles).unwrap();
    let mut r = d.step(20).unwrap();
    let halfway = d.mean_stretch_error();
    r.iterations += d.step(20).unwrap().iterations;
    let x = d.positions();
    assert_eq!(x.len(), mesh.vertex_count());
    // Welded: every edge (seam edges included) stays short; a torn seam would open a gap of
    // the order of the circumference.
    let max_edge = |pos: &[[f64; 3]]| {
        mesh.triangles()
            .iter()
            .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
            .map(|(a, b)| dist(pos[a as usize], pos[b as usize]))
            .fold(0.0, f64::max)
    };
    let seam_edge = mesh
        .triangles()
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .filter(|&(a, b)| seam[a as usize] && seam[b as usize])
        .map(|(a, b)| dist(x[a as usize], x[b as usize]))
        .fold(0.0, f64::max);
    let (e0, e1) = (max_edge(p), max_edge(x));
    // Stretch next to the seam vs everywhere: a seam treated as a cut (or per-corner
    // gradients gone wrong) shows up as a band of stretched faces along it.
    let stretch = d.face_stretch();
    let err = |t: usize| (stretch[t][0] - 1.0).abs() + (stretch[t][1] - 1.0).abs();
    let seam_faces: Vec<usize> = (0..mesh.triangle_count())
        .filter(|&t| mesh.triangles()[t].iter().any(|&v| seam[v as usize]))
        .collect();
    let seam_mean = seam_faces.iter().map(|&t| err(t)).sum::<f64>() / seam_faces.len() as f64;
    let all_mean = (0..stretch.len()).map(err).sum::<f64>() / stretch.len() as f64;
    eprintln!(
        "cylinder: {} vertices ({seam_count} on the seam), {} handles, {} iterations; mean \
         |‖J‖−1| {before:.3e} -> {halfway:.3e} (20 iterations) -> {:.3e}; per face |‖J1‖−1|+|‖J2‖−1| mean {all_mean:.3e}, next \
         to the seam {seam_mean:.3e}; longest edge {e0:.4} -> {e1:.4}, longest seam edge \
         {seam_edge:.4}",
        mesh.vertex_count(),
        handles.len(),
        r.iterations,
        d.mean_stretch_error()
    );
    assert!(e1 < 1.5 * e0, "an edge opened: {e1} vs {e0}");
    assert!(
        seam_mean < 2.0 * all_mean + 1e-3,
        "{seam_mean} vs {all_mean}"
    );
    assert!(
        d.mean_stretch_error() < halfway,
        "the iterations should reduce the stretch"
    );
    for &(v, t) in &handles {
        assert_eq!(x[v as usize], t);
    }
}
