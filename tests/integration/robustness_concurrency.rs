//! Concurrency (header "Thread safety"): distinct handles are independent — 8
//! threads each flattening with their own solver give results bit-identical to a serial run;
//! a const handle may be read by several threads at once — 8 threads reading one solver and
//! one mesh concurrently get exactly what a single reader gets.

use crate::robustness_common::*;
use weft::{Constraints, Mesh, Solver, SolverOptions};

fn meshes() -> Vec<Mesh> {
    (0..8)
        .map(|k| {
            let (mut p, t) = grid(12 + k, 10);
            for q in &mut p {
                q[2] = 0.02 * (k as f64 + 1.0) * q[0] * q[1] / 10.0;
            }
            Mesh::new(p, t).unwrap()
        })
        .collect()
}

fn flatten(m: &Mesh) -> Vec<[u64; 2]> {
    let mut s = Solver::new(m, &Constraints::new(), &SolverOptions::default()).unwrap();
    s.flatten().unwrap();
    bits(s.uv())
}

#[test]
fn eight_threads_with_independent_solvers_match_serial_bit_for_bit() {
    let ms = meshes();
    let serial: Vec<_> = ms.iter().map(flatten).collect();
    for _round in 0..3 {
        let parallel: Vec<_> = std::thread::scope(|s| {
            let hs: Vec<_> = ms.iter().map(|m| s.spawn(move || flatten(m))).collect();
            hs.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (k, (a, b)) in parallel.iter().zip(&serial).enumerate() {
            assert!(a == b, "mesh {k}: concurrent result differs from serial");
        }
    }
}

#[test]
fn eight_threads_reading_one_const_solver_and_mesh_see_the_serial_values() {
    let m = &meshes()[3];
    let mut s = Solver::new(m, &Constraints::new(), &SolverOptions::default()).unwrap();
    s.step(20).unwrap();
    let s = &s;
    let read = || {
        let e = s.error();
        let fm: Vec<u64> = s.face_metrics().iter().map(|f| f.error.to_bits()).collect();
        (
            bits(s.uv()),
            e.error_sum.to_bits(),
            e.face_max.to_bits(),
            fm,
            m.validate(),
            s.objective_history().to_vec(),
        )
    };
    let expected = read();
    std::thread::scope(|sc| {
        let hs: Vec<_> = (0..8)
            .map(|_| sc.spawn(|| (0..20).map(|_| read()).collect::<Vec<_>>()))
            .collect();
        for h in hs {
            for got in h.join().unwrap() {
                assert!(got == expected, "a concurrent reader saw different values");
            }
        }
    });
}
