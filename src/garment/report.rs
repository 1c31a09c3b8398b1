//! The seam report: per seam its 3-D length and the uv length of each side.
//!
//! The uv lengths are those of the finished-size flattening (what is sewn, after the
//! fabric shrank); the cut lengths are those of the cut pattern, which differ from them by
//! the shrinkage compensation (and from each other when the two pieces' fabrics shrink
//! differently, or the sides run in different directions on the weave).

use super::joint::PieceSolution;
use super::validate::side_length_3d;
use super::Garment;

/// One seam of a solved garment.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SeamReport {
    pub name: String,
    /// The pieces of sides a and b.
    pub piece_a: String,
    pub piece_b: String,
    /// 3-D lengths of the two sides (equal when both are the same curve of the garment).
    pub length_3d_a: f64,
    pub length_3d_b: f64,
    /// The larger of the two (the seam's 3-D length).
    pub length_3d: f64,
    /// uv lengths of the sides at finished size.
    pub uv_length_a: f64,
    pub uv_length_b: f64,
    /// uv_length_a − uv_length_b.
    pub difference: f64,
    /// |difference| / max(uv_length_a, uv_length_b).
    pub relative_difference: f64,
    /// Lengths of the sides on the cut pattern (shrinkage applied).
    pub cut_length_a: f64,
    pub cut_length_b: f64,
}

/// The uv length of a vertex path.
pub fn path_length(uv: &[[f64; 2]], path: &[u32]) -> f64 {
    path.windows(2)
        .map(|e| {
            let (a, b) = (uv[e[0] as usize], uv[e[1] as usize]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum()
}

/// The reports of every seam of `garment` for its solved `pieces`.
pub fn seam_reports(garment: &Garment, pieces: &[PieceSolution]) -> Vec<SeamReport> {
    garment
        .seams
        .iter()
        .map(|seam| {
            let (a, b) = (&seam.a, &seam.b);
            let length_3d_a = side_length_3d(&garment.pieces[a.piece].mesh, &a.vertices);
            let length_3d_b = side_length_3d(&garment.pieces[b.piece].mesh, &b.vertices);
            let uv_length_a = path_length(&pieces[a.piece].finished_uv, &a.vertices);
            let uv_length_b = path_length(&pieces[b.piece].finished_uv, &b.vertices);
            let difference = uv_length_a - uv_length_b;
            SeamReport {
                name: seam.name.clone(),
                piece_a: garment.pieces[a.piece].name.clone(),
                piece_b: garment.pieces[b.piece].name.clone(),
                length_3d_a,
                length_3d_b,
                length_3d: length_3d_a.max(length_3d_b),
                uv_length_a,
                uv_length_b,
                difference,
                relative_difference: difference.abs() / uv_length_a.max(uv_length_b),
                cut_length_a: path_length(&pieces[a.piece].uv, &a.vertices),
                cut_length_b: path_length(&pieces[b.piece].uv, &b.vertices),
            }
        })
        .collect()
}
