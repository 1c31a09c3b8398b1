//! The one error type of the library. Every failure names its kind (mapped 1:1 onto the C
//! `weft_status` codes) and a message that names the offending vertex or face when there is one.

use std::fmt;

/// What went wrong, as a closed set; the C ABI maps each kind to a `weft_status` value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// An option or argument is out of its documented range.
    InvalidArgument,
    /// The mesh is malformed (indices, coordinates, degenerate or non-manifold elements).
    InvalidMesh,
    /// The mesh is valid but not a topological disk (or has several components).
    NotDisk,
    /// A caller-provided buffer is too small.
    BufferTooSmall,
    /// The linear solve or factorisation failed or produced non-finite values.
    SolveFailed,
    /// Reading or writing a file failed.
    Io,
    /// A progress callback asked to stop.
    Cancelled,
    /// The constraints force two distinct vertices to the same uv (their same-u and
    /// same-v lines and pins together), which would collapse the faces between them.
    InvalidConstraints,
    /// The mesh is valid but its linear systems are too ill-conditioned for double
    /// precision (e.g. a strip or sliver faces far thinner than they are long): a result
    /// would be rounding noise, so none is returned.
    IllConditioned,
    /// A large buffer (a mesh copy, the solver's per-vertex or per-face state, the sparse
    /// system, its factor or a workspace) could not be allocated.
    OutOfMemory,
}

/// A failure with a human-readable message. `vertex` / `face` name the offending element
/// when the failure is about one.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    pub kind: ErrorKind,
    pub message: String,
    pub vertex: Option<u32>,
    pub face: Option<u32>,
}

impl Error {
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Error {
            kind,
            message: message.into(),
            vertex: None,
            face: None,
        }
    }
    pub fn invalid_argument(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidArgument, message)
    }
    pub fn invalid_mesh(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidMesh, message)
    }
    pub fn solve_failed(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::SolveFailed, message)
    }
    pub fn io(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Io, message)
    }
    /// Attach the offending vertex.
    pub fn at_vertex(mut self, v: u32) -> Self {
        self.vertex = Some(v);
        self
    }
    /// Attach the offending face.
    pub fn at_face(mut self, f: u32) -> Self {
        self.face = Some(f);
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// Result with the library's error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
