//! The bending regulariser: w_b Σ_k |(L x)_k|² / m_k over the interior vertices k, with L
//! the uv-domain cotangent Laplacian and m_k the lumped uv area (a discrete bi-Laplacian
//! Lᵀ M⁻¹ L restricted to interior rows, so a flat boundary costs nothing: the rows of
//! boundary vertices carry the free-boundary flux, not curvature).
//!
//! Shapes: `#V` vertices; L given as upper-triangle triplets (duplicates allowed). The
//! energy is quadratic with a constant matrix, so it only changes Q (once) and never the
//! right-hand side. Units: w_b has the units of uv length² (L is dimensionless in 2D).

/// A symmetric sparse matrix in CSR form (both triangles stored, duplicates summed).
#[derive(Debug, Clone)]
pub struct Csr {
    offsets: Vec<usize>,
    cols: Vec<u32>,
    vals: Vec<f64>,
}

impl Csr {
    /// Builds the full symmetric matrix from its upper-triangle triplets.
    pub fn from_upper(n: usize, upper: &[(u32, u32, f64)]) -> Csr {
        let mut entries: Vec<(u32, u32, f64)> = Vec::with_capacity(2 * upper.len());
        for &(i, j, w) in upper {
            entries.push((i, j, w));
            if i != j {
                entries.push((j, i, w));
            }
        }
        entries.sort_by_key(|&(i, j, _)| ((i as u64) << 32) | j as u64);
        let mut offsets = vec![0usize; n + 1];
        let mut cols = Vec::with_capacity(entries.len());
        let mut vals: Vec<f64> = Vec::with_capacity(entries.len());
        let mut last = None;
        for (i, j, w) in entries {
            if last == Some((i, j)) {
                *vals.last_mut().expect("a previous entry") += w;
            } else {
                cols.push(j);
                vals.push(w);
                offsets[i as usize + 1] += 1;
                last = Some((i, j));
            }
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        Csr {
            offsets,
            cols,
            vals,
        }
    }

    /// The (column, value) entries of row `i`.
    pub fn row(&self, i: usize) -> impl Iterator<Item = (u32, f64)> + '_ {
        let r = self.offsets[i]..self.offsets[i + 1];
        self.cols[r.clone()]
            .iter()
            .copied()
            .zip(self.vals[r].iter().copied())
    }

    /// (A x)_i for a `#V by 3` x.
    pub fn row_times(&self, i: usize, x: &[[f64; 3]]) -> [f64; 3] {
        let mut s = [0.0; 3];
        for (j, w) in self.row(i) {
            let p = x[j as usize];
            for c in 0..3 {
                s[c] += w * p[c];
            }
        }
        s
    }
}

/// Upper-triangle triplets of Σ_{k interior} L_k:ᵀ L_k: / m_k (`interior[k]` and
/// `mass[k] > 0` select the rows).
pub fn bilaplacian_triplets(
    laplacian: &Csr,
    lumped_area: &[f64],
    interior: &[bool],
) -> Vec<(u32, u32, f64)> {
    let mut out = Vec::new();
    for k in 0..lumped_area.len() {
        if !interior[k] || lumped_area[k] <= 0.0 {
            continue;
        }
        let inv = 1.0 / lumped_area[k];
        for (i, a) in laplacian.row(k) {
            for (j, b) in laplacian.row(k) {
                if i <= j {
                    out.push((i, j, a * b * inv));
                }
            }
        }
    }
    out
}

/// Σ_{k interior} |(L x)_k|² / m_k (without the weight).
pub fn bending_energy(
    laplacian: &Csr,
    lumped_area: &[f64],
    interior: &[bool],
    x: &[[f64; 3]],
) -> f64 {
    crate::linalg::deterministic_sum(lumped_area.len(), |k| {
        if !interior[k] || lumped_area[k] <= 0.0 {
            return 0.0;
        }
        let l = laplacian.row_times(k, x);
        (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) / lumped_area[k]
    })
}
