//! Benchmark (ignored by default): one deformation step on a 10k-face cloth.
//! `cargo test --release --test integration -- --ignored --nocapture deform_bench::`

use std::time::Instant;
use weft::generate::{self, grid_index};
use weft::{Collider, Deformer, DeformerOptions};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

#[test]
#[ignore]
fn one_step_on_a_10k_face_cloth() {
    let n = 71; // 2 · 71² = 10082 faces, 5184 vertices
    let (mesh, uv) = generate::plane(n, n, 1.0, 1.0);
    let cases: Vec<(&str, DeformerOptions, bool)> = vec![
        ("plain, 2 handles", DeformerOptions::default(), false),
        (
            "gravity + dynamics (h = 0.01)",
            DeformerOptions {
                gravity: [0.0, 0.0, -9.81],
                time_step: 0.01,
                ..Default::default()
            },
            false,
        ),
        (
            "dynamics + shear 0.1 + bending 1e-4 + sphere",
            DeformerOptions {
                gravity: [0.0, 0.0, -9.81],
                time_step: 0.01,
                shear_weight: 0.1,
                bending_weight: 1e-4,
                ..Default::default()
            },
            true,
        ),
    ];
    for (name, options, sphere) in cases {
        let mut d = Deformer::new(&mesh, &uv, &options).unwrap();
        d.set_handles(&[
            (grid_index(n, 0, n), [0.0, 1.0, 0.0]),
            (grid_index(n, n, n), [1.0, 1.0, 0.0]),
        ])
        .unwrap();
        if sphere {
            d.add_collider(Collider::sphere([0.5, 0.5, -0.3], 0.25).unwrap());
        }
        let t = Instant::now();
        d.step(1).unwrap(); // factorisation + first step
        let first = t.elapsed().as_secs_f64();
        let mut times = Vec::new();
        for k in 0..50 {
            d.move_handle(grid_index(n, n, n), [1.0, 1.0, 0.002 * k as f64])
                .unwrap();
            let t = Instant::now();
            d.step(1).unwrap();
            times.push(t.elapsed().as_secs_f64());
        }
        eprintln!(
            "| deform step, 10082-face cloth, {name} | {:.2} ms median of 50 (min {:.2}, max {:.2}) | first step incl. factorisation {:.1} ms | {} threads |",
            1e3 * median(times.clone()),
            1e3 * times.iter().cloned().fold(f64::INFINITY, f64::min),
            1e3 * times.iter().cloned().fold(0.0, f64::max),
            1e3 * first,
            rayon::current_num_threads()
        );
        assert_eq!(d.factorizations(), 1);
    }
}
