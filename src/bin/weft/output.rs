//! Where the commands write, and the checks made before anything is read or written.
//!
//! - A file path goes to the library's writers, which write atomically
//!   ([`weft::io::write_file`]: a failed write keeps the old file) and write devices and
//!   pipes (`/dev/null`, a FIFO) in place.
//! - `-`, or a path that is this process's own stdout (`/dev/stdout`, `/dev/fd/1`), is
//!   written through the stdout handle.
//! - A reader that has gone away (`weft ... | head -1`) is no failure: the rest of the
//!   output is dropped and the command goes on, so its exit status says what happened to
//!   the work, not to the pipe.
//! - Before anything is read: an output that is one of the inputs is refused (exit 2)
//!   unless `--force`, two outputs naming one file are refused, and at most one output may
//!   be stdout.

use crate::Failure;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// True when `path` means stdout: `-`, or the very file, pipe or terminal stdout is.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-" || same_as_stdout(path)
}

#[cfg(unix)]
fn same_as_stdout(path: &Path) -> bool {
    use std::os::fd::AsFd;
    use std::os::unix::fs::MetadataExt;
    let Ok(fd) = io::stdout().as_fd().try_clone_to_owned() else {
        return false;
    };
    let (Ok(out), Ok(meta)) = (std::fs::File::from(fd).metadata(), std::fs::metadata(path)) else {
        return false;
    };
    (out.dev(), out.ino()) == (meta.dev(), meta.ino())
}

#[cfg(not(unix))]
fn same_as_stdout(_: &Path) -> bool {
    false
}

/// Stdout that remembers whether its reader has gone.
struct Stdout<'a> {
    inner: BufWriter<io::StdoutLock<'a>>,
    closed: bool,
}

impl Stdout<'_> {
    fn seen<T>(&mut self, r: io::Result<T>) -> io::Result<T> {
        if matches!(&r, Err(e) if e.kind() == io::ErrorKind::BrokenPipe) {
            self.closed = true;
        }
        r
    }
}

impl Write for Stdout<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.inner.write(buf);
        self.seen(r)
    }
    fn flush(&mut self) -> io::Result<()> {
        let r = self.inner.flush();
        self.seen(r)
    }
}

/// Runs `write` on stdout and flushes; a closed pipe ends the output quietly. Other
/// failures are exit 1 naming `what` (the library's message, or the I/O error).
fn to_stdout<E: std::fmt::Display>(
    what: &str,
    write: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), Failure> {
    let mut out = Stdout {
        inner: BufWriter::with_capacity(1 << 16, io::stdout().lock()),
        closed: false,
    };
    let written = write(&mut out).map_err(|e| e.to_string());
    let flushed = out.flush().map_err(|e| e.to_string());
    if out.closed {
        return Ok(());
    }
    written
        .and(flushed)
        .map_err(|e| Failure::other(format!("cannot write {what} to stdout: {e}")))
}

/// Writes one output at `path`: `to_file` for a file, `to_writer` for stdout.
pub fn emit(
    path: &Path,
    what: &str,
    to_file: impl FnOnce(&Path) -> weft::Result<()>,
    to_writer: impl FnOnce(&mut dyn Write) -> weft::Result<()>,
) -> Result<(), Failure> {
    if is_stdout(path) {
        to_stdout(what, to_writer)
    } else {
        to_file(path).map_err(|e| Failure::from_weft(&e))
    }
}

/// Writes `text` to `path` (a file, atomically, or stdout).
pub fn write_text(path: &Path, what: &str, text: &str) -> Result<(), Failure> {
    emit(
        path,
        what,
        |p| weft::io::write_file(p, |w| w.write_all(text.as_bytes())),
        |w| {
            w.write_all(text.as_bytes())
                .map_err(|e| weft::Error::io(e.to_string()))
        },
    )
}

/// Prints `text` on stdout (reports, JSON, help); a closed pipe is no failure.
pub fn print(what: &str, text: &str) -> Result<(), Failure> {
    to_stdout(what, |w| w.write_all(text.as_bytes()))
}

/// One output of a command: the option that names it and the path.
pub struct Out<'a> {
    pub option: &'static str,
    pub path: &'a Path,
}

/// The checks made before a command reads anything (see the module docs); `stdout_used`
/// names an option that prints on stdout (`--json`), if any.
pub fn check(
    inputs: &[&Path],
    outputs: &[Out],
    stdout_used: Option<&str>,
    force: bool,
) -> Result<(), Failure> {
    let mut on_stdout: Vec<String> = stdout_used.map(str::to_string).into_iter().collect();
    for (k, out) in outputs.iter().enumerate() {
        if is_stdout(out.path) {
            on_stdout.push(format!("{} {}", out.option, out.path.display()));
            continue;
        }
        if !force {
            if let Some(input) = inputs.iter().find(|i| same_file(i, out.path)) {
                return Err(Failure::input(format!(
                    "{} {} is the input {}: writing it would destroy the input; \
                     pass --force to replace it",
                    out.option,
                    out.path.display(),
                    input.display()
                )));
            }
        }
        if let Some(other) = outputs[..k].iter().find(|o| same_output(o.path, out.path)) {
            return Err(Failure::input(format!(
                "{} {} and {} {} name the same file: one output would replace the other",
                other.option,
                other.path.display(),
                out.option,
                out.path.display()
            )));
        }
    }
    if on_stdout.len() > 1 {
        return Err(Failure::input(format!(
            "{} all write to stdout: give at most one of them `-` (or /dev/stdout)",
            on_stdout.join(", ")
        )));
    }
    Ok(())
}

/// Whether two existing paths are one regular file (a hard link or a symbolic link too).
fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    if !(ma.is_file() && mb.is_file()) {
        return false;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        (ma.dev(), ma.ino()) == (mb.dev(), mb.ino())
    }
    #[cfg(not(unix))]
    {
        matches!(
            (std::fs::canonicalize(a), std::fs::canonicalize(b)),
            (Ok(x), Ok(y)) if x == y
        )
    }
}

/// Whether two outputs would land in one file: the same existing file, or the same path
/// when it does not exist yet. Devices and pipes (`/dev/null` twice) are no clash.
fn same_output(a: &Path, b: &Path) -> bool {
    if same_file(a, b) {
        return true;
    }
    let special = |p: &Path| std::fs::metadata(p).is_ok_and(|m| !m.is_file());
    if special(a) || special(b) {
        return false;
    }
    absolute(a) == absolute(b)
}

fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}
