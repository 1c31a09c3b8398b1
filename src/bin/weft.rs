//! `weft`: the command-line tool. Flattens triangle-mesh patches into pieces of woven fabric
//! (Chebyshev nets), checks meshes, and benchmarks the solver.
//!
//! Exit status: 0 success, 2 bad input (unreadable or malformed mesh, a mesh that is not a
//! disk, an ill-conditioned mesh, an option out of range or a usage error; the message names
//! the problem and the vertex or face), 3 (`weft flatten`) written but the piece folds,
//! unless --allow-overlap, 1 any other failure. Every error message starts with
//! `weft: error:`. A bug never prints a panic message or backtrace: the panic hook prints
//! one line and exits 1. A closed stdout (`weft check X | head -1`) is no error.

// The modules live in src/bin/weft/ (a file directly in src/bin/ would be a binary of its own).
#[path = "weft/bench.rs"]
mod bench;
#[path = "weft/check.rs"]
mod check;
#[path = "weft/deform.rs"]
mod deform;
#[path = "weft/export.rs"]
mod export;
#[path = "weft/flatten.rs"]
mod flatten;
#[path = "weft/garment.rs"]
mod garment;
#[path = "weft/isolines.rs"]
mod isolines;
#[path = "weft/output.rs"]
mod output;
#[path = "weft/pipeline.rs"]
mod pipeline;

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
    /// Time the whole pipeline and the flattening on test meshes; markdown table on stdout
    Bench(bench::BenchArgs),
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

/// A failure the binary reports: the exit status and a one-line message.
#[derive(Debug)]
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    /// Bad input: exit status 2.
    pub fn input(message: impl Into<String>) -> Failure {
        Failure {
            code: 2,
            message: message.into(),
        }
    }

    /// Any other failure: exit status 1.
    pub fn other(message: impl Into<String>) -> Failure {
        Failure {
            code: 1,
            message: message.into(),
        }
    }

    /// Maps a library error: argument, mesh, topology, constraint and conditioning errors
    /// are bad input (2), everything else (solve failures, output I/O, cancellation) is 1.
    pub fn from_weft(e: &weft::Error) -> Failure {
        use weft::ErrorKind::*;
        match e.kind {
            InvalidArgument | InvalidMesh | NotDisk | InvalidConstraints | IllConditioned => {
                Failure::input(e.message.clone())
            }
            _ => Failure::other(e.message.clone()),
        }
    }
}

fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".to_string());
        let place = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "weft: internal error{place}: {} (this is a bug in weft; please report it)",
            what.replace('\n', " ")
        );
        std::process::exit(1);
    }));
}

/// Help and version on stdout (exit 0); a usage error as `weft: error: ...` on stderr with
/// clap's exit status (2).
fn usage(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    let text = e.render().to_string();
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            if let Err(f) = output::print("the help", &text) {
                eprintln!("weft: error: {}", f.message);
                return ExitCode::from(f.code);
            }
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            eprint!("weft: error: a command is required\n\n{text}");
        }
        _ => {
            let body = text.strip_prefix("error: ").unwrap_or(&text);
            eprint!("weft: error: {body}");
        }
    }
    ExitCode::from(e.exit_code().clamp(0, 255) as u8)
}

fn main() -> ExitCode {
    install_panic_hook();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage(e),
    };
    let result = match cli.command {
        Command::Flatten(args) => flatten::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Isolines(args) => isolines::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Deform(args) => deform::run(&args),
        Command::Garment(args) => garment::run(&args),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(f) => {
            eprintln!("weft: error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
