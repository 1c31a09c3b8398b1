//! Washing shrinkage: the cut piece is made larger so that it has its 3-D size after the
//! fabric has shrunk.
//!
//! A fabric that shrinks by p % along a yarn turns a cut length L into L (1 − p/100). For
//! the shrunk piece to have the flattened (3-D) length L₃, the cut length must be
//! L₃ / (1 − p/100), so u (the warp) is scaled by 1 / (1 − warp/100) and v (the weft) by
//! 1 / (1 − weft/100). (Scaling by 1 + p/100 would be short by p²/(100 − p) %: 3 % warp
//! shrinkage then leaves a 100 cm seam 0.09 cm short.) Negative percentages are fabric
//! that grows; the factor is valid for any p in (−100, 100).

/// The factors `[su, sv]` by which u and v of the finished piece are multiplied to give
/// the cut piece.
pub fn factors(shrinkage_pct: [f64; 2]) -> [f64; 2] {
    shrinkage_pct.map(|p| 1.0 / (1.0 - p / 100.0))
}

/// The cut uv of a finished-size uv for these shrinkage percentages.
pub fn cut_uv(uv: &[[f64; 2]], shrinkage_pct: [f64; 2]) -> Vec<[f64; 2]> {
    let [su, sv] = factors(shrinkage_pct);
    uv.iter().map(|w| [su * w[0], sv * w[1]]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shrunk_cut_length_is_the_finished_length() {
        let [su, sv] = factors([3.0, 5.0]);
        // A 1 m warp yarn cut at su m, shrunk by 3 %, is 1 m again.
        assert!((su * (1.0 - 0.03) - 1.0).abs() < 1e-15);
        assert!((sv * (1.0 - 0.05) - 1.0).abs() < 1e-15);
        assert_eq!(factors([0.0, 0.0]), [1.0, 1.0]);
    }
}
