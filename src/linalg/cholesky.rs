//! Sparse symmetric (or Hermitian) positive-definite factorisation: the one place faer is
//! called. Real for the global step; complex Hermitian for LSCM, whose 2n real unknowns
//! (u, v) are n complex ones u + iv.
//!
//! Input: an `n by n` SPD matrix given as its upper triangle, in compressed columns
//! ([`UpperCsc`]) or as triplets (duplicates summed in a fixed order, so the values are
//! bit-identical for any thread count). Factor once with a fill-reducing ordering: faer's
//! AMD below [`RENUMBER_FROM`] unknowns, else a breadth-first renumbering then AMD (or an
//! order the caller computed, e.g. on the vertex graph while doing other work); every
//! later solve is two triangular solves on a preallocated workspace (no allocation per
//! iteration), optionally on right-hand sides already in elimination order. Solves run with
//! `Par::Seq`: faer's parallel triangular solves were measured 3.4x slower on 2 cores
//! (BENCHMARKS.md). Large systems (and simplicial ones with many entries) instead solve
//! their columns (u and v) side by side, one sequential solve per column (see
//! `solves_by_column`).

use crate::error::{Error, Result};
use crate::fallible::{ensure_available, out_of_memory, try_vec};
use crate::parallel::prelude::*;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::simplicial::SimplicialLltRef;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SymbolicSupernodalParams;
use faer::sparse::{FaerError, SparseColMatRef, SymbolicSparseColMatRef};
use faer::traits::ComplexField;
use faer::{c64, Conj, MatMut, Par, Side};
use std::ops::AddAssign;

/// The scalar types we factor: f64 and c64.
pub trait Scalar: ComplexField + Copy + Send + Sync + AddAssign + 'static {
    fn is_finite_value(&self) -> bool;
    fn zero_value() -> Self;
}

impl Scalar for f64 {
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
    fn zero_value() -> Self {
        0.0
    }
}

impl Scalar for c64 {
    fn is_finite_value(&self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn zero_value() -> Self {
        c64::new(0.0, 0.0)
    }
}

/// Seconds per stage of a factorisation.
#[derive(Debug, Clone, Copy, Default)]
pub struct FactorTimings {
    /// Triplets to compressed columns.
    pub compress: f64,
    /// Fill-reducing ordering (locality relabelling + AMD).
    pub order: f64,
    /// Symbolic analysis with that ordering (elimination tree, supernodes).
    pub symbolic: f64,
    /// Numeric factorisation.
    pub numeric: f64,
}

/// The upper triangle of a symmetric (Hermitian) `n by n` matrix in compressed columns:
/// rows ascending within each column, no duplicates.
#[derive(Debug, Clone, PartialEq)]
pub struct UpperCsc<T> {
    pub n: usize,
    pub col_ptr: Vec<u32>,
    pub row_idx: Vec<u32>,
    pub values: Vec<T>,
}

impl<T: Scalar> UpperCsc<T> {
    /// Sums duplicate triplets `(row, col, value)`, `row <= col`. Duplicates are added in
    /// input order (a stable counting sort by column, then a stable sort by row within
    /// each column), so the values do not depend on the thread count.
    pub fn from_triplets(n: usize, upper: Vec<(u32, u32, T)>) -> Self {
        let mut count = vec![0u32; n + 1];
        for &(r, c, _) in &upper {
            debug_assert!(r <= c && (c as usize) < n);
            count[c as usize + 1] += 1;
        }
        for j in 0..n {
            count[j + 1] += count[j];
        }
        let bucket_ptr = count.clone();
        let mut cursor = count;
        let mut bucket: Vec<(u32, T)> = vec![(0, T::zero_value()); upper.len()];
        for (r, c, v) in upper {
            let k = &mut cursor[c as usize];
            bucket[*k as usize] = (r, v);
            *k += 1;
        }
        drop(cursor);
        // Per column: stable sort by row, sum runs of equal rows in place; the unique
        // count of column j goes to unique[j].
        let mut unique = vec![0u32; n];
        let ptr = &bucket_ptr;
        crate::parallel::install(|| {
            split_by_columns(&mut bucket, ptr)
                .into_par_iter()
                .zip(unique.par_chunks_mut(COLUMN_CHUNK))
                .for_each(|((first_col, chunk), unique)| {
                    let base = ptr[first_col] as usize;
                    for (k, u) in unique.iter_mut().enumerate() {
                        let j = first_col + k;
                        let col = &mut chunk[ptr[j] as usize - base..ptr[j + 1] as usize - base];
                        col.sort_by_key(|e| e.0);
                        let mut m = 0;
                        for i in 0..col.len() {
                            if m > 0 && col[m - 1].0 == col[i].0 {
                                let v = col[i].1;
                                col[m - 1].1 += v;
                            } else {
                                col[m] = col[i];
                                m += 1;
                            }
                        }
                        *u = m as u32;
                    }
                })
        });
        let mut col_ptr = vec![0u32; n + 1];
        for j in 0..n {
            col_ptr[j + 1] = col_ptr[j] + unique[j];
        }
        let nnz = col_ptr[n] as usize;
        let (mut row_idx, mut values) = (Vec::with_capacity(nnz), Vec::with_capacity(nnz));
        for j in 0..n {
            let start = bucket_ptr[j] as usize;
            for &(r, v) in &bucket[start..start + unique[j] as usize] {
                row_idx.push(r);
                values.push(v);
            }
        }
        UpperCsc {
            n,
            col_ptr,
            row_idx,
            values,
        }
    }
}

/// From this many unknowns on, [`SparseCholesky::factor_csc`] renumbers breadth-first
/// before AMD (see [`fill_reducing_order`]).
pub const RENUMBER_FROM: usize = 50_000;

/// Supernode amalgamation with a precomputed ordering (large systems): merge only
/// supernodes of up to 4 columns (faer's default also merges up to 16 columns at 80%
/// explicit zeros and larger ones at 10% / 5%). At 1M faces this stores 8% fewer factor
/// entries, so the memory-bound triangular solves, run every iteration, are ~12% faster,
/// for a numeric factorisation within noise of the default.
const LARGE_RELAX: &[(usize, f64)] = &[(4, 1.0)];

/// Columns per parallel work item of the compression.
const COLUMN_CHUNK: usize = 4096;

/// Splits the bucketed entries into pieces of `COLUMN_CHUNK` whole columns each, with the
/// first column of each piece.
fn split_by_columns<'a, E>(mut rest: &'a mut [E], ptr: &[u32]) -> Vec<(usize, &'a mut [E])> {
    let n = ptr.len() - 1;
    let mut pieces = Vec::with_capacity(n.div_ceil(COLUMN_CHUNK));
    let mut j = 0;
    while j < n {
        let end = (j + COLUMN_CHUNK).min(n);
        let (piece, tail) = rest.split_at_mut((ptr[end] - ptr[j]) as usize);
        pieces.push((j, piece));
        rest = tail;
        j = end;
    }
    pieces
}

/// A fill-reducing elimination order of the `n` unknowns of a matrix whose pattern
/// connects `i` and `j` when `j` is among `neighbors(i)` (symmetric, no diagonal):
/// `order[k]` is the unknown eliminated k-th. The graph is first renumbered
/// breadth-first, which makes AMD 2–3x faster on badly numbered (e.g. shuffled) meshes
/// and its ordering 10–15% sparser, then ordered by faer's AMD.
pub fn fill_reducing_order<'a>(
    n: usize,
    neighbors: impl Fn(usize) -> &'a [u32],
) -> Result<Vec<u32>> {
    let old_of_new = breadth_first_order(n, &neighbors);
    let mut new_of_old = vec![0u32; n];
    for (k, &v) in old_of_new.iter().enumerate() {
        new_of_old[v as usize] = k as u32;
    }
    // The renumbered upper triangle (rows < column, sorted): all AMD needs.
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::new();
    col_ptr.push(0u32);
    for (j, &v) in old_of_new.iter().enumerate() {
        let start = row_idx.len();
        for &w in neighbors(v as usize) {
            let i = new_of_old[w as usize];
            if (i as usize) < j {
                row_idx.push(i);
            }
        }
        row_idx[start..].sort_unstable();
        col_ptr.push(row_idx.len() as u32);
    }
    drop(new_of_old);
    let pattern = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
    let mut fwd = vec![0u32; n];
    let mut inv = vec![0u32; n];
    let amd_req = amd::order_scratch::<u32>(n, row_idx.len());
    let mut mem = MemBuffer::try_new(amd_req)
        .map_err(|_| out_of_memory("the fill-reducing ordering", amd_req.size_bytes()))?;
    amd::order(
        &mut fwd,
        &mut inv,
        pattern,
        Default::default(),
        MemStack::new(&mut mem),
    )
    .map_err(|e| Error::solve_failed(format!("fill-reducing ordering failed: {e:?}")))?;
    for f in &mut fwd {
        *f = old_of_new[*f as usize];
    }
    Ok(fwd)
}

/// Breadth-first numbering of every component (each started at its lowest vertex):
/// returns the vertices in visiting order. Neighbours in a graph numbered this way are
/// close in memory, whatever the original numbering.
pub fn breadth_first_order<'a>(n: usize, neighbors: &impl Fn(usize) -> &'a [u32]) -> Vec<u32> {
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    for s in 0..n {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        let mut head = order.len();
        order.push(s as u32);
        while head < order.len() {
            let v = order[head] as usize;
            head += 1;
            for &w in neighbors(v) {
                if !seen[w as usize] {
                    seen[w as usize] = true;
                    order.push(w);
                }
            }
        }
    }
    order
}

/// The off-diagonal adjacency (CSR, both directions) of an upper-triangle pattern.
pub fn adjacency_of_upper(col_ptr: &[u32], row_idx: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let n = col_ptr.len() - 1;
    let mut ptr = vec![0u32; n + 1];
    for j in 0..n {
        for &i in &row_idx[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
            if i as usize != j {
                ptr[i as usize + 1] += 1;
                ptr[j + 1] += 1;
            }
        }
    }
    for j in 0..n {
        ptr[j + 1] += ptr[j];
    }
    let mut cursor = ptr.clone();
    let mut idx = vec![0u32; ptr[n] as usize];
    for j in 0..n {
        for &i in &row_idx[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
            if i as usize != j {
                idx[cursor[i as usize] as usize] = j as u32;
                cursor[i as usize] += 1;
                idx[cursor[j] as usize] = i;
                cursor[j] += 1;
            }
        }
    }
    (ptr, idx)
}

/// A factored SPD (Hermitian PD) matrix with a workspace sized for solves with up to
/// `max_rhs` columns.
pub struct SparseCholesky<T: Scalar = f64> {
    symbolic: SymbolicCholesky<u32>,
    values: Vec<T>,
    workspace: MemBuffer,
    column_workspaces: Vec<MemBuffer>,
    max_rhs: usize,
    /// Fingerprint of the factored pattern (see [`pattern_fingerprint`]): a
    /// [`refactor`](SparseCholesky::refactor) must present the same pattern.
    pattern: u64,
    /// The numeric factorisation's workspace, kept by the first refactorisation.
    factor_workspace: Option<MemBuffer>,
}

/// Why a numeric refactorisation ([`SparseCholesky::refactor`]) failed.
#[derive(Debug, Clone, PartialEq)]
pub enum RefactorError {
    /// A pivot was not positive: the matrix is not positive definite (`pivot` is its
    /// position in elimination order). The factor holds garbage until the next success.
    NotPositiveDefinite { pivot: usize },
    /// Anything else: a different pattern, non-finite values, no memory for the workspace.
    Failed(Error),
}

impl From<RefactorError> for Error {
    fn from(e: RefactorError) -> Error {
        match e {
            RefactorError::NotPositiveDefinite { pivot } => Error::solve_failed(format!(
                "the system matrix is not positive definite (pivot {pivot} of the elimination)"
            )),
            RefactorError::Failed(e) => e,
        }
    }
}

/// FNV-1a over the dimension, column pointers and row indices of an upper-triangle
/// pattern: cheap next to a factorisation, and any change of the pattern changes it.
fn pattern_fingerprint(col_ptr: &[u32], row_idx: &[u32]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &x in std::iter::once(&(col_ptr.len() as u32))
        .chain(col_ptr)
        .chain(row_idx)
    {
        h = (h ^ u64::from(x)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl<T: Scalar> SparseCholesky<T> {
    /// Factors the matrix whose upper-triangle entries are `(row, col, value)` with
    /// `row <= col` (for a Hermitian matrix, the entry of row `row`, column `col`).
    pub fn factor(n: usize, upper: Vec<(u32, u32, T)>, max_rhs: usize) -> Result<Self> {
        Self::factor_timed(n, upper, max_rhs).map(|r| r.0)
    }

    /// [`factor`](Self::factor), also returning the seconds spent per stage.
    pub fn factor_timed(
        n: usize,
        upper: Vec<(u32, u32, T)>,
        max_rhs: usize,
    ) -> Result<(Self, FactorTimings)> {
        if n == 0 {
            return Err(Error::solve_failed("the linear system has no unknowns"));
        }
        let clock = std::time::Instant::now();
        let matrix = UpperCsc::from_triplets(n, upper);
        let compress = clock.elapsed().as_secs_f64();
        let (chol, mut timings) = Self::factor_csc(&matrix, None, max_rhs)?;
        timings.compress = compress;
        Ok((chol, timings))
    }

    /// Factors `matrix`, eliminating its unknowns in `order` (`order[k]` is the unknown
    /// eliminated k-th, see [`fill_reducing_order`]). When `None`: from [`RENUMBER_FROM`]
    /// unknowns on, [`fill_reducing_order`] of the matrix; below, faer's AMD on the matrix
    /// as numbered (cheap at that size, and the factor, hence every result, stays
    /// bit-identical to what weft computed before the renumbering existed: the slowly
    /// converging, Anderson-accelerated test problems are sensitive to the last bit).
    pub fn factor_csc(
        matrix: &UpperCsc<T>,
        order: Option<&[u32]>,
        max_rhs: usize,
    ) -> Result<(Self, FactorTimings)> {
        let n = matrix.n;
        if n == 0 {
            return Err(Error::solve_failed("the linear system has no unknowns"));
        }
        let mut timings = FactorTimings::default();
        let clock = std::time::Instant::now();
        let pattern =
            SymbolicSparseColMatRef::new_checked(n, n, &matrix.col_ptr, None, &matrix.row_idx);
        let computed;
        let order = match order {
            Some(o) => Some(o),
            None if n >= RENUMBER_FROM => {
                let (ptr, idx) = adjacency_of_upper(&matrix.col_ptr, &matrix.row_idx);
                computed = fill_reducing_order(n, |v| &idx[ptr[v] as usize..ptr[v + 1] as usize])?;
                Some(&computed[..])
            }
            None => None,
        };
        let mut inverse = Vec::new();
        if let Some(order) = order {
            assert_eq!(
                order.len(),
                n,
                "the elimination order must name every unknown once"
            );
            inverse = vec![u32::MAX; n];
            for (k, &v) in order.iter().enumerate() {
                assert!(
                    inverse[v as usize] == u32::MAX,
                    "unknown {v} is ordered twice"
                );
                inverse[v as usize] = k as u32;
            }
        }
        timings.order = clock.elapsed().as_secs_f64();
        let (ordering, params) = match order {
            Some(order) => (
                SymmetricOrdering::Custom(PermRef::new_checked(order, &inverse, n)),
                CholeskySymbolicParams {
                    supernodal_params: SymbolicSupernodalParams {
                        relax: Some(LARGE_RELAX),
                    },
                    ..Default::default()
                },
            ),
            None => (SymmetricOrdering::Amd, Default::default()),
        };
        let symbolic = factorize_symbolic_cholesky(pattern, Side::Upper, ordering, params)
            .map_err(|e| match e {
                FaerError::OutOfMemory => {
                    out_of_memory("the symbolic factorisation", n.saturating_mul(64))
                }
                e => Error::solve_failed(format!("symbolic factorisation failed: {e:?}")),
            })?;
        drop(inverse);
        timings.symbolic = clock.elapsed().as_secs_f64() - timings.order;
        // The symbolic analysis knows the factor's size: the numeric factorisation's peak
        // (factor, its workspace, the solve workspaces) is checked before any of it is
        // allocated, so a factor that cannot fit fails here with nothing half-built.
        let factor_req = symbolic.factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default());
        let per_column = max_rhs > 1 && solves_by_column(&symbolic);
        let solve_cols = if per_column { 1 } else { max_rhs };
        let solve_req = symbolic.solve_in_place_scratch::<T>(solve_cols, Par::Seq);
        let column_req = symbolic.solve_in_place_scratch::<T>(1, Par::Seq);
        let peak = symbolic
            .len_val()
            .saturating_mul(std::mem::size_of::<T>())
            .saturating_add(factor_req.size_bytes())
            .saturating_add(solve_req.size_bytes())
            .saturating_add(column_req.size_bytes().saturating_mul(max_rhs));
        ensure_available(peak, "the sparse Cholesky factor and its workspaces")?;
        let mut values = try_vec(
            symbolic.len_val(),
            T::zero_value(),
            "the sparse Cholesky factor",
        )?;
        let a = SparseColMatRef::new(pattern, &matrix.values);
        let mut factor_mem = MemBuffer::try_new(factor_req)
            .map_err(|_| out_of_memory("the factorisation workspace", factor_req.size_bytes()))?;
        symbolic
            .factorize_numeric_llt::<T>(
                &mut values,
                a,
                Side::Upper,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut factor_mem),
                Default::default(),
            )
            .map_err(|e| {
                Error::solve_failed(format!(
                    "the system matrix is not positive definite ({e:?}): a vertex is not \
                     connected to any pinned vertex"
                ))
            })?;
        drop(factor_mem);
        // Factors solved by column need the multi-column workspace for one column only,
        // plus one one-column workspace per column.
        let workspace = MemBuffer::try_new(solve_req)
            .map_err(|_| out_of_memory("the solve workspace", solve_req.size_bytes()))?;
        let column_workspaces = (0..if per_column { max_rhs } else { 0 })
            .map(|_| MemBuffer::try_new(column_req))
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|_| out_of_memory("the solve workspace", column_req.size_bytes()))?;
        timings.numeric = clock.elapsed().as_secs_f64() - timings.order - timings.symbolic;
        Ok((
            SparseCholesky {
                symbolic,
                values,
                workspace,
                column_workspaces,
                max_rhs,
                pattern: pattern_fingerprint(&matrix.col_ptr, &matrix.row_idx),
                factor_workspace: None,
            },
            timings,
        ))
    }

    /// Numeric refactorisation: factors `matrix`, which must have the pattern this factor
    /// was made from (same `col_ptr` and `row_idx`, new values), reusing the symbolic
    /// analysis (ordering, elimination tree, supernodes) and, from the second call on, the
    /// workspace: no allocation. The symbolic/numeric split of sparse Cholesky (George &
    /// Liu 1981; faer's `SymbolicCholesky` / `factorize_numeric_llt`). The arithmetic is
    /// that of a fresh [`factor_csc`](Self::factor_csc) with the same ordering, so the
    /// factor has the same bits. A non-positive pivot is
    /// [`RefactorError::NotPositiveDefinite`]; never a panic.
    pub fn refactor(&mut self, matrix: &UpperCsc<T>) -> std::result::Result<(), RefactorError> {
        if matrix.n != self.dim()
            || matrix.col_ptr.len() != matrix.n + 1
            || matrix.values.len() != matrix.row_idx.len()
            || pattern_fingerprint(&matrix.col_ptr, &matrix.row_idx) != self.pattern
        {
            return Err(RefactorError::Failed(Error::solve_failed(
                "refactorisation with a pattern other than the factored one",
            )));
        }
        if !matrix.values.iter().all(|v| v.is_finite_value()) {
            return Err(RefactorError::Failed(Error::solve_failed(
                "the system matrix has non-finite entries",
            )));
        }
        if self.factor_workspace.is_none() {
            let req = self
                .symbolic
                .factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default());
            let mem = MemBuffer::try_new(req).map_err(|_| {
                RefactorError::Failed(out_of_memory(
                    "the factorisation workspace",
                    req.size_bytes(),
                ))
            })?;
            self.factor_workspace = Some(mem);
        }
        let n = matrix.n;
        let pattern =
            SymbolicSparseColMatRef::new_checked(n, n, &matrix.col_ptr, None, &matrix.row_idx);
        let a = SparseColMatRef::new(pattern, &matrix.values);
        let workspace = self.factor_workspace.as_mut().expect("allocated above");
        self.symbolic
            .factorize_numeric_llt::<T>(
                &mut self.values,
                a,
                Side::Upper,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(workspace),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|e| match e {
                faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => {
                    RefactorError::NotPositiveDefinite { pivot: index }
                }
            })
    }

    /// Number of unknowns.
    pub fn dim(&self) -> usize {
        self.symbolic.nrows()
    }

    /// The elimination order: `order[k]` is the unknown eliminated k-th (`None`: as
    /// numbered). Consecutive unknowns of this order are close in the matrix graph (AMD
    /// postorders its elimination tree).
    pub fn elimination_order(&self) -> Option<&[u32]> {
        self.symbolic.perm().map(|p| p.arrays().0)
    }

    /// [`solve_in_place`](Self::solve_in_place) for right-hand sides already permuted
    /// to [`elimination_order`](Self::elimination_order) (row k belongs to unknown
    /// `order[k]`), returning the solution in that order: skips the two permutation
    /// passes. The arithmetic is exactly that of `solve_in_place`.
    pub fn solve_permuted_in_place(&mut self, x: &mut [T], ncols: usize) -> Result<()> {
        self.solve_columns(x, ncols, true)
    }

    /// Solves `A X = B` in place; `rhs` holds `ncols` column-major columns of length `dim()`.
    /// Fails (leaving garbage in `rhs`) when the result is not finite.
    pub fn solve_in_place(&mut self, rhs: &mut [T], ncols: usize) -> Result<()> {
        self.solve_columns(rhs, ncols, false)
    }

    /// The two triangular solves, on `x` in elimination order when `permuted`. For the
    /// factors of `solves_by_column`, each column is its own rayon task with its own
    /// workspace: faer's solve is sequential, and two one-column solves side by side beat
    /// one two-column solve (by 20–30% from 100k unknowns on). Which path runs depends on
    /// the factor only, and every column's arithmetic on nothing else, so the result is
    /// the same for any thread count.
    fn solve_columns(&mut self, x: &mut [T], ncols: usize, permuted: bool) -> Result<()> {
        let n = self.dim();
        assert!(ncols <= self.max_rhs && x.len() == n * ncols);
        let (symbolic, values) = (&self.symbolic, &self.values[..]);
        if ncols > 1 && !self.column_workspaces.is_empty() {
            let workspaces = &mut self.column_workspaces;
            crate::parallel::install(|| {
                x.par_chunks_mut(n).zip(workspaces.par_iter_mut()).for_each(
                    |(column, workspace)| {
                        triangular_solves(symbolic, values, column, 1, permuted, workspace)
                    },
                )
            });
        } else {
            triangular_solves(symbolic, values, x, ncols, permuted, &mut self.workspace);
        }
        if x.iter().all(|v| v.is_finite_value()) {
            Ok(())
        } else {
            Err(Error::solve_failed(
                "the linear solve produced non-finite values",
            ))
        }
    }
}

/// From this many unknowns on, solves with several right-hand sides run one column per
/// rayon task (see `SparseCholesky::solve_columns`).
pub const COLUMNS_IN_PARALLEL_FROM: usize = RENUMBER_FROM;

/// A simplicial factor with this many entries solves its columns side by side whatever
/// its size: there a one-column solve has exactly the arithmetic of its column in a
/// multi-column one (results bit-identical), and the rayon worker, kept busy, is awake for
/// the next local step. Below this size the hand-off to the worker costs more than it saves
/// (measured in docs/notes/2026-12-17-overlapping-the-pipeline.md).
pub const SIMPLICIAL_COLUMNS_IN_PARALLEL_FROM_ENTRIES: usize = 150_000;

/// Whether solves with several right-hand sides run one column per task: large systems,
/// and simplicial factors big enough to pay for the hand-off. Smaller supernodal ones keep
/// the multi-column solve, whose last bits differ, so their results stay as they were.
fn solves_by_column(symbolic: &SymbolicCholesky<u32>) -> bool {
    let simplicial = matches!(symbolic.raw(), SymbolicCholeskyRaw::Simplicial(_));
    symbolic.nrows() >= COLUMNS_IN_PARALLEL_FROM
        || (simplicial && symbolic.len_val() >= SIMPLICIAL_COLUMNS_IN_PARALLEL_FROM_ENTRIES)
}

/// faer's forward and backward substitution on `ncols` column-major columns; `permuted`:
/// `x` is already in elimination order, so both permutation passes are skipped (the
/// arithmetic is the same).
fn triangular_solves<T: Scalar>(
    symbolic: &SymbolicCholesky<u32>,
    values: &[T],
    x: &mut [T],
    ncols: usize,
    permuted: bool,
    workspace: &mut MemBuffer,
) {
    let n = symbolic.nrows();
    let m = MatMut::from_column_major_slice_mut(x, n, ncols);
    let stack = MemStack::new(workspace);
    if !permuted {
        LltRef::new(symbolic, values).solve_in_place_with_conj(Conj::No, m, Par::Seq, stack);
        return;
    }
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(sym) => SimplicialLltRef::new(sym, values)
            .solve_in_place_with_conj(Conj::No, m, Par::Seq, stack),
        SymbolicCholeskyRaw::Supernodal(sym) => SupernodalLltRef::new(sym, values)
            .solve_in_place_with_conj(Conj::No, m, Par::Seq, stack),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_tridiagonal_system() {
        // 1-D Laplacian + identity: [3 -1; -1 3 -1; ...]
        let n = 50;
        let mut t = Vec::new();
        for i in 0..n as u32 {
            t.push((i, i, 3.0));
            if i + 1 < n as u32 {
                t.push((i, i + 1, -1.0));
            }
        }
        let mut chol = SparseCholesky::<f64>::factor(n, t, 2).unwrap();
        let x: Vec<f64> = (0..2 * n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; 2 * n];
        for c in 0..2 {
            for i in 0..n {
                let xi = |k: usize| x[c * n + k];
                let mut s = 3.0 * xi(i);
                if i > 0 {
                    s -= xi(i - 1);
                }
                if i + 1 < n {
                    s -= xi(i + 1);
                }
                b[c * n + i] = s;
            }
        }
        chol.solve_in_place(&mut b, 2).unwrap();
        for (a, e) in b.iter().zip(&x) {
            assert!((a - e).abs() < 1e-13);
        }
    }

    #[test]
    fn solves_a_hermitian_system() {
        // H = [[2, i], [-i, 2]] (upper entry (0,1) = i), x = (1 + 2i, -1), b = H x.
        let i = c64::new(0.0, 1.0);
        let t = vec![
            (0, 0, c64::new(2.0, 0.0)),
            (0, 1, i),
            (1, 1, c64::new(2.0, 0.0)),
        ];
        let mut chol = SparseCholesky::<c64>::factor(2, t, 1).unwrap();
        let x = [c64::new(1.0, 2.0), c64::new(-1.0, 0.0)];
        let mut b = [x[0] * 2.0 + i * x[1], -i * x[0] + x[1] * 2.0];
        chol.solve_in_place(&mut b, 1).unwrap();
        for k in 0..2 {
            assert!((b[k] - x[k]).norm() < 1e-14, "{:?}", b);
        }
    }

    type Triplets = Vec<(u32, u32, f64)>;

    /// The upper triplets of a 5-point grid Laplacian shifted by 0.5 (eigenvalues in
    /// [0.5, 8.5]) on `rows` x `cols` unknowns, unknown (i, j) = i cols + j.
    fn grid_triplets(rows: usize, cols: usize) -> Triplets {
        let id = |i: usize, j: usize| (i * cols + j) as u32;
        let mut t = Vec::new();
        for i in 0..rows {
            for j in 0..cols {
                t.push((id(i, j), id(i, j), 4.5));
                if j + 1 < cols {
                    t.push((id(i, j), id(i, j + 1), -1.0));
                }
                if i + 1 < rows {
                    t.push((id(i, j), id(i + 1, j), -1.0));
                }
            }
        }
        t
    }

    /// [`grid_triplets`] of a `side²` square and its product with `x` (column-major).
    fn grid_system(side: usize) -> (Triplets, impl Fn(&[f64]) -> Vec<f64>) {
        let id = move |i: usize, j: usize| (i * side + j) as u32;
        let t = grid_triplets(side, side);
        let n = side * side;
        let apply = move |x: &[f64]| {
            let mut b = vec![0.0; x.len()];
            for (xc, bc) in x.chunks(n).zip(b.chunks_mut(n)) {
                for i in 0..side {
                    for j in 0..side {
                        let k = id(i, j) as usize;
                        let mut s = 4.5 * xc[k];
                        for (di, dj) in [(0i64, 1i64), (0, -1), (1, 0), (-1, 0)] {
                            let (a, b) = (i as i64 + di, j as i64 + dj);
                            if (0..side as i64).contains(&a) && (0..side as i64).contains(&b) {
                                s -= xc[id(a as usize, b as usize) as usize];
                            }
                        }
                        bc[k] = s;
                    }
                }
            }
            b
        };
        (t, apply)
    }

    #[test]
    fn large_multi_column_solves_are_single_column_solves_for_any_thread_count() {
        let side = 224; // 50176 unknowns: the per-column path
        let n = side * side;
        assert!(n >= COLUMNS_IN_PARALLEL_FROM);
        let (t, apply) = grid_system(side);
        let mut chol = SparseCholesky::<f64>::factor(n, t, 2).unwrap();
        let x: Vec<f64> = (0..2 * n).map(|i| (i as f64 * 0.37).sin()).collect();
        let b = apply(&x);
        let solve = |chol: &mut SparseCholesky, threads: usize, ncols: usize, b: &[f64]| {
            let mut y = b.to_vec();
            crate::parallel::in_pool(threads, || chol.solve_in_place(&mut y, ncols)).unwrap();
            y
        };
        let two = solve(&mut chol, 2, 2, &b);
        for threads in [1, 8] {
            let y = solve(&mut chol, threads, 2, &b);
            assert!(y.iter().zip(&two).all(|(a, c)| a.to_bits() == c.to_bits()));
        }
        for c in 0..2 {
            let single = solve(&mut chol, 1, 1, &b[c * n..(c + 1) * n]);
            let column = &two[c * n..(c + 1) * n];
            assert!(single
                .iter()
                .zip(column)
                .all(|(a, c)| a.to_bits() == c.to_bits()));
        }
        // Backward-stable Cholesky on a matrix of condition number <= 17.
        let err = two
            .iter()
            .zip(&x)
            .map(|(a, e)| (a - e).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "largest error {err:e}");
    }

    #[test]
    fn simplicial_factors_solve_by_column_with_the_bits_of_the_multi_column_solve() {
        // A long 16 x 2000 grid: little fill, so faer keeps it simplicial, with enough
        // entries for the per-column path.
        let (rows, cols) = (16, 2000);
        let n = rows * cols;
        let t = grid_triplets(rows, cols);
        let mut chol = SparseCholesky::<f64>::factor(n, t, 2).unwrap();
        assert!(matches!(
            chol.symbolic.raw(),
            SymbolicCholeskyRaw::Simplicial(_)
        ));
        assert!(
            n < COLUMNS_IN_PARALLEL_FROM && solves_by_column(&chol.symbolic),
            "{n} unknowns, {} entries",
            chol.symbolic.len_val()
        );
        let b: Vec<f64> = (0..2 * n).map(|i| (i as f64 * 0.61).cos()).collect();
        let mut together = b.clone();
        let (symbolic, values) = (&chol.symbolic, &chol.values[..]);
        let mut two_columns =
            MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(2, Par::Seq)).unwrap();
        triangular_solves(symbolic, values, &mut together, 2, false, &mut two_columns);
        for threads in [1, 2, 8] {
            let mut x = b.clone();
            crate::parallel::in_pool(threads, || chol.solve_in_place(&mut x, 2)).unwrap();
            assert!(x
                .iter()
                .zip(&together)
                .all(|(a, c)| a.to_bits() == c.to_bits()));
        }
    }

    /// A refactorisation has the bits of a fresh factorisation of the same matrix, and
    /// reports an indefinite one as such (then recovers on the next SPD values).
    #[test]
    fn refactor_matches_a_fresh_factor_bit_for_bit() {
        let n = 30 * 30;
        let first = UpperCsc::from_triplets(n, grid_triplets(30, 30));
        let (mut chol, _) = SparseCholesky::<f64>::factor_csc(&first, None, 1).unwrap();
        let mut second = first.clone();
        for (k, v) in second.values.iter_mut().enumerate() {
            *v *= 1.0 + 0.25 * (k as f64 * 0.7).sin().abs();
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.29).cos()).collect();
        let solve = |chol: &mut SparseCholesky| {
            let mut x = b.clone();
            chol.solve_in_place(&mut x, 1).unwrap();
            x
        };
        chol.refactor(&second).unwrap();
        let refactored = solve(&mut chol);
        let (mut fresh, _) = SparseCholesky::<f64>::factor_csc(&second, None, 1).unwrap();
        assert!(chol
            .values
            .iter()
            .zip(&fresh.values)
            .all(|(a, c)| a.to_bits() == c.to_bits()));
        let fresh_x = solve(&mut fresh);
        assert!(refactored
            .iter()
            .zip(&fresh_x)
            .all(|(a, c)| a.to_bits() == c.to_bits()));
        // Negating the diagonal makes it negative definite.
        let mut indefinite = first.clone();
        for j in 0..n {
            let last = first.col_ptr[j + 1] as usize - 1;
            indefinite.values[last] = -indefinite.values[last];
        }
        assert!(matches!(
            chol.refactor(&indefinite),
            Err(RefactorError::NotPositiveDefinite { .. })
        ));
        chol.refactor(&second).unwrap();
        assert!(solve(&mut chol)
            .iter()
            .zip(&fresh_x)
            .all(|(a, c)| a.to_bits() == c.to_bits()));
        // Another pattern is refused, not factored.
        let other = UpperCsc::from_triplets(n, grid_triplets(20, 45));
        assert!(matches!(
            chol.refactor(&other),
            Err(RefactorError::Failed(_))
        ));
    }

    #[test]
    fn refuses_an_indefinite_matrix() {
        let t = vec![(0, 0, 1.0), (0, 1, 2.0), (1, 1, 1.0)];
        let e = SparseCholesky::<f64>::factor(2, t, 1).err().unwrap();
        assert_eq!(e.kind, crate::ErrorKind::SolveFailed);
    }
}
