//! How the command-line programs (`weft`, and `weft-bench`, which compiles this file too)
//! fail: an exit status and a one-line message `PROGRAM: error: ...`, a panic as one line
//! and exit 1, clap's usage errors in the same form.

use std::process::ExitCode;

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

/// A panic prints one line naming the program and the place, and exits 1: no panic message
/// or backtrace reaches the user.
pub fn install_panic_hook(program: &'static str) {
    std::panic::set_hook(Box::new(move |info| {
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
            "{program}: internal error{place}: {} (this is a bug in weft; please report it)",
            what.replace('\n', " ")
        );
        std::process::exit(1);
    }));
}

/// Help and version on stdout (exit 0); a usage error as `PROGRAM: error: ...` on stderr
/// with clap's exit status (2).
pub fn usage(program: &str, e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    let text = e.render().to_string();
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            if let Err(f) = crate::output::print("the help", &text) {
                eprintln!("{program}: error: {}", f.message);
                return ExitCode::from(f.code);
            }
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            eprint!("{program}: error: a command is required\n\n{text}");
        }
        _ => {
            let body = text.strip_prefix("error: ").unwrap_or(&text);
            eprint!("{program}: error: {body}");
        }
    }
    ExitCode::from(e.exit_code().clamp(0, 255) as u8)
}

/// The exit status of a command's result, printing its failure.
pub fn exit(program: &str, result: Result<u8, Failure>) -> ExitCode {
    match result {
        Ok(code) => ExitCode::from(code),
        Err(f) => {
            eprintln!("{program}: error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
