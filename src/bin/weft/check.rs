//! `weft check`: print the validation report of a mesh.

use crate::pipeline;
use crate::Failure;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Mesh to check (.obj, .off or .stl)
    pub input: PathBuf,
}

/// Prints the report on stdout; exit 0 when the mesh can be flattened as one piece, 2 when not.
pub fn run(args: &CheckArgs) -> Result<u8, Failure> {
    let mesh = pipeline::load(&args.input)?;
    let report = mesh.validate();
    let verdict = if report.is_valid() {
        "valid: can be flattened as one piece"
    } else {
        "invalid: cannot be flattened as it is"
    };
    let mut out = std::io::stdout().lock();
    write!(out, "{}: {verdict}\n{report}", args.input.display())
        .and_then(|_| out.flush())
        .map_err(|e| Failure::other(format!("cannot write the report to stdout: {e}")))?;
    Ok(if report.is_valid() { 0 } else { 2 })
}
