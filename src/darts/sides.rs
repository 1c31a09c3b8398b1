//! Dart sides sewn to equal length: the two sides of a dart are sewn back together, so their
//! uv lengths must match like the two sides of a garment seam (within the 0.1 % a seam is
//! allowed). The dart loop flattens the cut piece with its sides free, and on a curved piece
//! they come out of different lengths (the fabric on either side of the slit shears
//! differently). [`match_sides`] then solves the cut piece as a one-piece garment with one
//! seam per dart, left side sewn to right side point by point (the garment's joint solve,
//! [`crate::garment`]: Chebyshev quality plus equal edge lengths along each seam), the way
//! garment CAD keeps seam symmetry.
//!
//! The joint solve has no injectivity safeguards, so its result is taken only when it has
//! no flipped face and no outline crossing; otherwise the piece keeps the free flattening
//! and its reported side lengths show the mismatch. The joint solve flattens the piece again
//! with the grain alone, so it runs only when the constraints are at most a grain (pins and
//! yarn lines are not garment input): with other constraints the sides stay as flattened.

use super::{side_vertices, violated, DartOptions, DartedPiece};
use crate::constraints::Constraints;
use crate::error::Result;
use crate::flatten::GrainReport;
use crate::garment::{Garment, GarmentOptions};
use crate::SolverOptions;

/// The relative difference |L_left − L_right| / max(L_left, L_right) above which a dart's
/// sides are sewn to equal length: the tolerance of a garment seam.
pub const SIDE_TOLERANCE: f64 = 1e-3;

/// A dart's relative side mismatch.
pub fn side_mismatch(uv_lengths: [f64; 2]) -> f64 {
    let [a, b] = uv_lengths;
    let longest = a.max(b);
    if longest > 0.0 {
        (a - b).abs() / longest
    } else {
        0.0
    }
}

/// Sews the sides of `piece`'s darts to equal length when one of them is off by more than
/// [`SIDE_TOLERANCE`] (see the module docs). Returns `Some(grain report of the new uv)`
/// when the piece's uv, error, overlaps, darts' side lengths and `within_limits` were
/// replaced, `None` when nothing needed or allowed it.
pub fn match_sides(
    piece: &mut DartedPiece,
    constraints: &Constraints,
    options: &SolverOptions,
    limits: &DartOptions,
) -> Result<Option<Option<GrainReport>>> {
    let needed = piece
        .darts
        .iter()
        .any(|d| side_mismatch(d.uv_lengths) > SIDE_TOLERANCE);
    let grain_only = constraints.pins().is_empty()
        && constraints.lines(0).is_empty()
        && constraints.lines(1).is_empty()
        && constraints.grain_curve().is_none();
    if !needed || !grain_only || options.method == crate::Method::Lscm {
        return Ok(None);
    }
    let mut garment = Garment::new();
    let k = garment.add_piece("piece", piece.cut.mesh().clone(), constraints.grain());
    for i in 0..piece.darts.len() {
        let [left, right] = side_vertices(&piece.cut, i);
        garment.add_seam((k, &left), (k, &right), true);
    }
    let solution = garment.solve(&GarmentOptions {
        solver: options.clone(),
        ..GarmentOptions::default()
    })?;
    let sewn = &solution.pieces[0];
    if sewn.error.flipped > 0 || sewn.error.overlaps > 0 {
        return Ok(None);
    }
    let lengths = crate::seams::seam_report(&piece.cut, &sewn.finished_uv)?;
    for (dart, s) in piece.darts.iter_mut().zip(lengths) {
        dart.uv_lengths = [s.left_uv, s.right_uv];
    }
    piece.uv = sewn.finished_uv.clone();
    piece.error = sewn.error;
    piece.overlaps = 0;
    piece.within_limits = violated(limits, &sewn.error, 0).is_none();
    Ok(Some(sewn.grain))
}
