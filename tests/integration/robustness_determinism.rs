//! Determinism: the same input gives bit-identical output across runs and for any
//! thread count — the Rust API inside rayon pools of 1, 2 and 8 threads, and the `weft`
//! binary run with RAYON_NUM_THREADS=1, 2 and 8 (output files compared byte for byte).

use crate::robustness_common::*;
use std::process::Command;
use weft::{Constraints, Mesh, Solver, SolverOptions};

/// A doubly curved 40 x 40 patch (3362 faces): large enough that every parallel loop
/// splits into several chunks.
fn big_mesh() -> Mesh {
    let (mut p, t) = grid(40, 40);
    for q in &mut p {
        let (x, y) = (q[0] / 40.0, q[1] / 40.0);
        *q = [x, y, 0.3 * (x * x - y * y) + 0.05 * (7.0 * x).sin() * y];
    }
    Mesh::new(p, t).unwrap()
}

fn run_with(mesh: &Mesh, lbfgs_history: u32) -> (Vec<[u64; 2]>, Vec<u64>, u32) {
    let mut c = Constraints::new();
    c.same_u(&[0, 41, 82]);
    let options = SolverOptions {
        max_iterations: 60,
        lbfgs_history,
        ..SolverOptions::default()
    };
    let mut s = Solver::new(mesh, &c, &options).unwrap();
    let r = s.flatten().unwrap();
    let history = s.objective_history().iter().map(|x| x.to_bits()).collect();
    (bits(s.uv()), history, r.iterations)
}

#[test]
fn rust_api_is_bit_identical_in_pools_of_1_2_and_8_threads_and_across_runs() {
    check_thread_counts(0);
}

/// The same with L-BFGS: its gradient is gathered per vertex in a fixed corner order and
/// its vector algebra is serial, so it too must not depend on the thread count.
#[test]
fn lbfgs_is_bit_identical_in_pools_of_1_2_and_8_threads() {
    check_thread_counts(5);
}

fn check_thread_counts(lbfgs_history: u32) {
    let run = |mesh: &Mesh| run_with(mesh, lbfgs_history);
    let mesh = big_mesh();
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| run(&mesh));
    assert!(serial.2 > 1);
    for threads in [1, 2, 8, 2, 8] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let got = pool.install(|| run(&mesh));
        assert_eq!(got.2, serial.2, "{threads} threads: iterations differ");
        assert!(
            got.1 == serial.1,
            "{threads} threads: objective history differs"
        );
        assert!(got.0 == serial.0, "{threads} threads: uv differs");
    }
    assert!(run(&mesh) == serial, "global pool differs");
}

#[test]
fn cli_output_is_byte_identical_for_rayon_num_threads_1_2_and_8() {
    let dir = TempDir::new("determinism");
    let input = dir.write(
        "piece.obj",
        obj(big_mesh().positions(), big_mesh().triangles()).as_bytes(),
    );
    let mut outputs = Vec::new();
    for (k, threads) in ["1", "2", "8", "1", "8"].iter().enumerate() {
        let out = dir.path().join(format!("out{k}.obj"));
        let o = Command::new(env!("CARGO_BIN_EXE_weft"))
            .args([
                "flatten",
                input.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "-q",
                "--max-iters",
                "80",
            ])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outputs.push((threads, std::fs::read(&out).unwrap()));
    }
    let (_, first) = &outputs[0];
    assert!(first.windows(3).any(|w| w == b"vt "), "no uv written");
    for (threads, bytes) in &outputs[1..] {
        assert!(
            bytes == first,
            "RAYON_NUM_THREADS={threads}: output differs from RAYON_NUM_THREADS=1"
        );
    }
}
