//! Linear algebra: the sparse Cholesky wrapper, 2x2 matrix helpers and deterministic
//! parallel reductions.

mod cholesky;
pub mod small;

pub use cholesky::{
    adjacency_of_upper, breadth_first_order, fill_reducing_order, FactorTimings, Scalar,
    SparseCholesky, UpperCsc, RENUMBER_FROM,
};
pub use small::Mat2;

use rayon::prelude::*;

/// Faces (or vertices) per parallel work item. Fixed, so that reductions add the same
/// partial sums in the same order whatever the number of threads.
pub const CHUNK: usize = 2048;

/// Σ f(i) for i in 0..len, bit-identical for any thread count: per-chunk partial sums in
/// parallel, then added in chunk order. Up to `STACK_CHUNKS` chunks (2M terms) the partial
/// sums live on the stack, so the iterations' reductions allocate nothing.
pub fn deterministic_sum(len: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    const STACK_CHUNKS: usize = 1024;
    let chunks = len.div_ceil(CHUNK);
    let chunk_sum = |c: usize| (c * CHUNK..((c + 1) * CHUNK).min(len)).map(&f).sum::<f64>();
    if chunks <= STACK_CHUNKS {
        let mut partial = [0.0; STACK_CHUNKS];
        partial[..chunks]
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, p)| *p = chunk_sum(c));
        return partial[..chunks].iter().sum();
    }
    let partial: Vec<f64> = (0..chunks).into_par_iter().map(chunk_sum).collect();
    partial.iter().sum()
}
