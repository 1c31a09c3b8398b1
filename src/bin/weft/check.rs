//! `weft check`: print the validation report of a mesh.

use crate::pipeline;
use crate::Failure;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Mesh to check (.obj, .off or .stl)
    pub input: PathBuf,
}

/// Prints the report on stdout; exit 0 when the mesh can be flattened as one piece, 2 when
/// not (also when stdout is closed before the report is written).
pub fn run(args: &CheckArgs) -> Result<u8, Failure> {
    let mesh = pipeline::load(&args.input)?;
    let report = mesh.validate();
    let verdict = if report.is_valid() {
        "valid: can be flattened as one piece"
    } else {
        "invalid: cannot be flattened as it is"
    };
    let text = format!("{}: {verdict}\n{report}", args.input.display());
    crate::output::print("the report", &text)?;
    Ok(if report.is_valid() { 0 } else { 2 })
}
