//! Linear algebra: the sparse Cholesky wrapper, the fixed-value solve built on it
//! ([`FixedSolve`]), low-rank updates of a factored system ([`LowRankUpdate`]), 2x2
//! matrix helpers and deterministic parallel reductions.

mod cholesky;
pub mod fixed_solve;
pub mod small;
pub mod woodbury;

pub use cholesky::{
    adjacency_of_upper, breadth_first_order, fill_reducing_order, FactorTimings, RefactorError,
    Scalar, SparseCholesky, UpperCsc, RENUMBER_FROM,
};
pub use fixed_solve::{FixedSolve, Slot};
pub use small::Mat2;
pub use woodbury::LowRankUpdate;

use crate::parallel::install;
use crate::parallel::prelude::*;

/// Faces (or vertices) per parallel work item. Fixed, so that reductions add the same
/// partial sums in the same order whatever the number of threads.
pub const CHUNK: usize = 2048;

/// Below this many terms a sum runs on the calling thread. Handing a job to the rayon pool
/// from outside it and waiting for it costs tens of microseconds (a futex wake-up and a
/// sleep), more than summing 64k products; the Anderson history's ten dot products per
/// iteration cost bob (3.7k vertices) as much as its local step that way.
pub const SEQUENTIAL_SUM_BELOW: usize = 1 << 16;

/// Meshes with fewer faces than this build their topology, validate and precompute on the
/// calling thread: the work is under a millisecond, less than a round trip to the rayon
/// pool, and small inputs (the Miri tests, most C API calls) never start the pool.
pub const PARALLEL_SETUP_FROM_FACES: usize = 1 << 14;

/// `a` and `b` side by side on weft's pool when `parallel`, else `(a(), b())` on the calling
/// thread. Either way the results are the same: use it only for independent closures.
pub fn join_if<RA: Send, RB: Send>(
    parallel: bool,
    a: impl FnOnce() -> RA + Send,
    b: impl FnOnce() -> RB + Send,
) -> (RA, RB) {
    if parallel {
        crate::parallel::join(a, b)
    } else {
        (a(), b())
    }
}

/// Σ f(i) for i in 0..len, bit-identical for any thread count: per-chunk partial sums
/// (in parallel from [`SEQUENTIAL_SUM_BELOW`] terms on), then added in chunk order. Up to
/// `STACK_CHUNKS` chunks (2M terms) the partial sums live on the stack, so the iterations'
/// reductions allocate nothing.
pub fn deterministic_sum(len: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    chunked_sum(len, |c| {
        (c * CHUNK..((c + 1) * CHUNK).min(len)).map(&f).sum::<f64>()
    })
}

/// aᵀb, bit-identical for any thread count: [`serial_dot`] per chunk of [`CHUNK`] terms,
/// then the chunks' sums in order, as [`deterministic_sum`]. Its four independent chains
/// and the absent bounds checks let it vectorise, which a closure summed term by term does
/// not: with it and the sequential threshold, Anderson's extrapolation on bob's 7.3k
/// unknowns went from 207 to 58–78 µs.
pub fn deterministic_dot(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(
        a.len(),
        b.len(),
        "dot product of vectors of different lengths"
    );
    chunked_sum(a.len(), |c| {
        let range = c * CHUNK..((c + 1) * CHUNK).min(a.len());
        serial_dot(&a[range.clone()], &b[range])
    })
}

/// aᵀb on the calling thread in a fixed order: four interleaved running sums (term i to
/// sum i mod 4) combined as (s0 + s1) + (s2 + s3), plus the last len mod 4 terms' sum.
/// Reproducible, and four independent dependency chains instead of one.
pub fn serial_dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Σ over the `len.div_ceil(CHUNK)` chunks of `chunk_sum(c)`, added in chunk order.
fn chunked_sum(len: usize, chunk_sum: impl Fn(usize) -> f64 + Sync) -> f64 {
    const STACK_CHUNKS: usize = 1024;
    let chunks = len.div_ceil(CHUNK);
    if len < SEQUENTIAL_SUM_BELOW {
        // The same partial sums added in the same order as the parallel branches.
        return (0..chunks).map(chunk_sum).sum();
    }
    if chunks <= STACK_CHUNKS {
        let mut partial = [0.0; STACK_CHUNKS];
        install(|| {
            partial[..chunks]
                .par_iter_mut()
                .enumerate()
                .for_each(|(c, p)| *p = chunk_sum(c))
        });
        return partial[..chunks].iter().sum();
    }
    let partial: Vec<f64> = install(|| (0..chunks).into_par_iter().map(&chunk_sum).collect());
    partial.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both sides of the sequential threshold, lengths that are not multiples of 4 or of
    /// CHUNK, and a call from inside pools of 1, 2 and 8 threads: the same bits every time,
    /// and within rounding (n ε Σ|aᵢbᵢ|) of a plain left-to-right sum.
    #[test]
    fn dot_and_sum_are_reproducible_and_accurate() {
        for len in [
            0,
            3,
            4,
            2047,
            2049,
            SEQUENTIAL_SUM_BELOW - 1,
            SEQUENTIAL_SUM_BELOW + 5,
        ] {
            let a: Vec<f64> = (0..len).map(|i| ((i as f64) * 0.731).sin()).collect();
            let b: Vec<f64> = (0..len).map(|i| ((i as f64) * 0.117).cos()).collect();
            let dot = deterministic_dot(&a, &b);
            let sum = deterministic_sum(len, |i| a[i] * b[i]);
            for threads in [1, 2, 8] {
                let (d, s) = crate::parallel::in_pool(threads, || {
                    (
                        deterministic_dot(&a, &b),
                        deterministic_sum(len, |i| a[i] * b[i]),
                    )
                });
                assert_eq!(
                    d.to_bits(),
                    dot.to_bits(),
                    "dot, len {len}, {threads} threads"
                );
                assert_eq!(
                    s.to_bits(),
                    sum.to_bits(),
                    "sum, len {len}, {threads} threads"
                );
            }
            let naive: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let scale: f64 = a.iter().zip(&b).map(|(x, y)| (x * y).abs()).sum();
            let bound = 2.0 * len as f64 * f64::EPSILON * scale;
            assert!(
                (dot - naive).abs() <= bound,
                "dot {dot} vs {naive}, len {len}"
            );
            assert!(
                (sum - naive).abs() <= bound,
                "sum {sum} vs {naive}, len {len}"
            );
        }
    }
}
