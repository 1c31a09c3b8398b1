//! `weft flatten --darts`: flatten, and where the piece is out of limits cut darts from the
//! outline into the worst region and flatten again ([`weft::darts`]).
//!
//! Output OBJ: the `--seams` format (the original `v`, one `vt` per cut vertex, `f
//! a/ta b/tb c/tc`: [`weft::io::obj::write_obj_cut`]); the `--svg` pattern draws the darts as
//! sew lines. Darts whose two sides differ by more than a seam may are sewn to equal
//! length ([`weft::darts::match_sides`]). The summary lists the darts; the JSON adds `darts` (per dart `path`,
//! `length_3d`, `uv_lengths` [left, right], `reason`) and `dart_limits`.

use crate::pipeline::{self, Outcome};
use crate::Failure;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;
use weft::darts::{flatten_with_darts_by, DartOptions, DartedPiece};
use weft::{Piece, PieceOptions, SolverOptions};

/// Reads `input`, runs the dart loop (each round through [`pipeline::flatten_mesh`]; the
/// outcome of the round whose darts were kept is returned) and has `write(piece, pattern)` write the outputs, `pattern`
/// making the SVG text with the darts drawn.
pub fn run(
    input: &Path,
    constraints: &weft::Constraints,
    options: &SolverOptions,
    darts: &DartOptions,
    progress: &mut dyn FnMut(u32, f64) -> ControlFlow<()>,
    write: impl FnOnce(&DartedPiece, &dyn Fn() -> Result<String, Failure>) -> Result<(), Failure>,
) -> Result<(Outcome, DartedPiece), Failure> {
    options.check().map_err(|e| Failure::from_weft(&e))?;
    darts.check().map_err(|e| Failure::from_weft(&e))?;
    let start = Instant::now();
    let mesh = pipeline::load(input)?;
    let t_read = start.elapsed().as_secs_f64();
    // Every round's outcome: the result is the round of the last dart kept.
    let mut outcomes: Vec<Outcome> = Vec::new();
    let mut failure: Option<Failure> = None;
    let result =
        flatten_with_darts_by(
            &mesh,
            darts,
            &mut |m: &weft::Mesh| match pipeline::flatten_mesh(
                m,
                input,
                constraints,
                options,
                progress,
            ) {
                Ok(o) => {
                    let done = (o.uv.clone(), o.report);
                    outcomes.push(o);
                    Ok(done)
                }
                Err(f) => {
                    let e = weft::Error::invalid_argument(f.message.clone());
                    failure = Some(f);
                    Err(e)
                }
            },
        );
    let mut piece = match (result, failure) {
        (_, Some(f)) => return Err(f),
        (r, None) => r.map_err(|e| Failure::from_weft(&e))?,
    };
    // Round k is the flattening with k darts.
    let mut outcome = outcomes.swap_remove(piece.darts.len());
    // The darts' sides sewn to equal length: the pattern's uv, error and grain become those
    // of the sewn piece.
    let sewn = weft::darts::match_sides(&mut piece, constraints, options, darts)
        .map_err(|e| Failure::from_weft(&e))?;
    if let Some(grain) = sewn {
        outcome.uv = piece.uv.clone();
        outcome.error = piece.error;
        outcome.grain = grain;
    }
    if let Some(g) = &mut outcome.grain {
        g.vertex = piece.cut.vertex_map()[g.vertex as usize];
    }
    let pattern = || {
        let mut p = Piece::new(piece.cut.mesh(), &piece.uv, &PieceOptions::default())
            .map_err(|e| Failure::from_weft(&e))?;
        p.darts = (0..piece.darts.len())
            .map(|i| piece.dart_sides(i))
            .collect();
        weft::export::pattern_svg(&p, &weft::export::SvgOptions::default())
            .map_err(|e| Failure::from_weft(&e))
    };
    let t_write = Instant::now();
    write(&piece, &pattern)?;
    outcome.timings.read = t_read;
    outcome.timings.write = t_write.elapsed().as_secs_f64();
    outcome.timings.total = start.elapsed().as_secs_f64();
    Ok((outcome, piece))
}

/// The summary lines added after the flatten summary.
pub fn summary(piece: &DartedPiece, options: &DartOptions) -> String {
    let mut s = format!(
        "  darts           {} cut (at most {}), {} after {} flattening(s): error_avg target \
         {:.1e}{}, {} outline crossing(s)\n",
        piece.darts.len(),
        options.max_darts,
        if piece.within_limits {
            "within the limits"
        } else {
            "NOT within the limits"
        },
        piece.rounds.len(),
        options.max_error,
        if options.shear_limit_deg > 0.0 {
            format!(", shear <= {}°", options.max_shear_deg())
        } else {
            String::new()
        },
        piece.overlaps
    );
    for (i, d) in piece.darts.iter().enumerate() {
        s += &format!(
            "  dart {i:<3} {:>7} point {} opening {} ({} edges)  3D {:.6}  uv sides {:.6} {:.6}\n",
            format!("{:?}", d.reason).to_lowercase(),
            d.path[0],
            d.path[d.path.len() - 1],
            d.path.len() - 1,
            d.length_3d,
            d.uv_lengths[0],
            d.uv_lengths[1]
        );
    }
    s
}

/// The JSON `darts` list and `dart_limits` object.
pub fn json(piece: &DartedPiece, options: &DartOptions) -> (serde_json::Value, serde_json::Value) {
    let limits = serde_json::json!({
        "max_error": options.max_error,
        "shear_limit_deg": options.shear_limit_deg,
        "max_darts": options.max_darts,
        "within_limits": piece.within_limits,
        "overlaps": piece.overlaps,
        "cut_vertices": piece.cut.mesh().vertex_count(),
        "rounds": piece.rounds,
    });
    (serde_json::json!(piece.darts), limits)
}
