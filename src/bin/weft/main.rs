//! `weft`: the command-line tool. Flattens triangle-mesh patches into pieces of woven fabric
//! (Chebyshev nets), checks, exports and deforms them, and flattens garments. The benchmark
//! harness is the separate binary `weft-bench` (src/bin/weft-bench/, feature `bench`).
//!
//! Exit status: 0 success, 2 bad input (unreadable or malformed mesh, a mesh that is not a
//! disk, an ill-conditioned mesh, an option out of range or a usage error; the message names
//! the problem and the vertex or face), 3 (`weft flatten`) written but the piece folds,
//! unless --allow-overlap, 1 any other failure. Every error message starts with
//! `weft: error:`. A bug never prints a panic message or backtrace: the panic hook prints
//! one line and exits 1. A closed stdout (`weft check X | head -1`) is no error.

mod check;
mod deform;
mod export;
mod failure;
mod flatten;
mod garment;
mod isolines;
mod output;
mod pipeline;
mod solver_args;

use failure::Failure;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "weft",
    version,
    about = "Flatten 3D triangle-mesh patches into 2D pieces the way woven fabric behaves",
    long_about = "Flatten 3D triangle-mesh patches into 2D pieces the way woven fabric behaves.\n\n\
        The flattening's inverse is as close as possible to a Chebyshev net: unit length along \
        the warp (u) and the weft (v), shear allowed. uv is written at true scale (3D units).\n\n\
        Exit status: 0 success, 2 bad input, 3 written but the piece folds or its outline \
        crosses itself (flatten without --allow-overlap), 1 any other failure."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Flatten a disk-topology mesh and write OBJ with v = 3D positions, vt = uv
    Flatten(flatten::FlattenArgs),
    /// Print the validation report of a mesh, and of a flattened OBJ its flipped faces and
    /// outline crossings (exit 0 valid, 2 invalid)
    Check(check::CheckArgs),
    /// Write the u/v isolines (or the Chebyshev net) of a flattened OBJ as OBJ `l` lines
    Isolines(isolines::IsolinesArgs),
    /// Write a flattened OBJ as a pattern piece: SVG (true scale) and/or DXF for cutting
    Export(export::ExportArgs),
    /// Deform a flattened OBJ in 3D keeping yarn lengths (handles `vertex x y z`, 0-based)
    Deform(deform::DeformArgs),
    /// Flatten the pieces of a garment jointly (sewn seams of equal length); writes
    /// OUTDIR/NAME.obj per piece, OUTDIR/garment.svg and OUTDIR/garment.dxf
    Garment(garment::GarmentArgs),
}

fn main() -> ExitCode {
    failure::install_panic_hook("weft");
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return failure::usage("weft", e),
    };
    let result = match cli.command {
        Command::Flatten(args) => flatten::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Isolines(args) => isolines::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Deform(args) => deform::run(&args),
        Command::Garment(args) => garment::run(&args),
    };
    failure::exit("weft", result)
}
