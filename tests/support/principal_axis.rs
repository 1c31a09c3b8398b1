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
    let c: [f64; 3] = std::array::from_fn(|k| p.iter().map(|q| q[k]).sum::<f64>() / n);
    let m: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| p.iter().map(|q| (q[i] - c[i]) * (q[j] - c[j])).sum())
    });
    let mut v = [1.0, 0.7, 0.3];
    for _ in 0..200 {
        let w: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| m[i][j] * v[j]).sum());
        let l = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        v = w.map(|x| x / l);
    }
    v
}
