//! `weft check`: print the validation report of a mesh and, for a flattened OBJ, how its
//! uv (the `vt`) overlaps itself.

use crate::pipeline;
use crate::Failure;
use clap::Args;
use std::path::{Path, PathBuf};
use weft::Mesh;

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Mesh to check (.obj, .off or .stl); an OBJ with vt is also checked as a flattening
    pub input: PathBuf,
}

/// Prints the report on stdout; exit 0 when the mesh can be flattened as one piece, 2 when
/// not (also when stdout is closed before the report is written). The uv findings are
/// reported, not judged: a folded or self-overlapping flattening still exits 0.
pub fn run(args: &CheckArgs) -> Result<u8, Failure> {
    let mesh = pipeline::load(&args.input)?;
    let report = mesh.validate();
    let verdict = if report.is_valid() {
        "valid: can be flattened as one piece"
    } else {
        "invalid: cannot be flattened as it is"
    };
    let mut text = format!("{}: {verdict}\n{report}", args.input.display());
    if let Some((flat, uv)) = flattening(&args.input) {
        text += &uv_report(&flat, &uv)?;
    }
    crate::output::print("the report", &text)?;
    Ok(if report.is_valid() { 0 } else { 2 })
}

/// The mesh and uv of an OBJ whose every face corner names a vt (a piece cut open along
/// seams comes back as the cut disk); `None` for other files.
fn flattening(input: &Path) -> Option<(Mesh, Vec<[f64; 2]>)> {
    let ext = input.extension().and_then(|e| e.to_str()).unwrap_or("");
    if ext.eq_ignore_ascii_case("off") || ext.eq_ignore_ascii_case("stl") {
        return None;
    }
    crate::export::load_flat(input).ok()
}

/// Flipped faces and outline crossings of the uv (vertex numbers of the flattened piece).
fn uv_report(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<String, Failure> {
    let geometry = weft::geometry::FaceGeometry::new(mesh);
    let metrics = weft::metrics::face_metrics(mesh, &geometry, uv);
    let flipped = metrics.iter().filter(|m| m.flipped).count();
    let first_flipped = metrics.iter().position(|m| m.flipped);
    let overlaps = weft::outline::outline_crossings(mesh.triangles(), uv)
        .map_err(|e| Failure::from_weft(&e))?;
    let mut s = String::from("uv (vt):\n");
    s += &match first_flipped {
        Some(f) => format!("  flipped   {flipped} (the piece folds over itself; first face {f})\n"),
        None => "  flipped   0\n".to_string(),
    };
    s += &match overlaps.first {
        Some(pair) => format!(
            "  overlaps  {} (the outline crosses itself; first {})\n",
            overlaps.count,
            crate::flatten::edge_pair(pair)
        ),
        None => "  overlaps  0\n".to_string(),
    };
    Ok(s)
}
