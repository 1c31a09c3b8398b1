//! The grain the grain benchmarks and tests give a mesh without a natural axis: the
//! largest-variance direction of its vertex positions (the principal axis of their
//! covariance, by power iteration from a fixed start, so the same bits on every run).
//! Shared by `examples/grain_bench.rs`, `examples/grain_time.rs` (included by path) and
//! the integration tests (through `tests/support/mod.rs`).

use weft::Mesh;

/// The unit eigenvector of the largest eigenvalue of the vertices' covariance (200 power
/// iterations from (1, 0.7, 0.3)).
pub fn principal_axis(mesh: &Mesh) -> [f64; 3] {
    let p = mesh.positions();
    let n = p.len() as f64;
    let mut c = [0.0; 3];
    for q in p {
        (0..3).for_each(|k| c[k] += q[k] / n);
    }
    let mut m = [[0.0; 3]; 3];
    for q in p {
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += (q[i] - c[i]) * (q[j] - c[j]);
            }
        }
    }
    let mut v = [1.0, 0.7, 0.3];
    for _ in 0..200 {
        let w: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| m[i][j] * v[j]).sum())
            .collect();
        let l = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        v = [w[0] / l, w[1] / l, w[2] / l];
    }
    v
}
