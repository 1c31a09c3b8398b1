//! Status codes: the one `weft_status` enum, its names (derived from the variant identifiers,
//! never typed twice) and the single mapping from [`ErrorKind`].

use crate::error::ErrorKind;
use std::ffi::CStr;

/// What a weft call returned. `WEFT_OK` (0) is success; every other value is a failure whose
/// explanation `weft_last_error_message()` returns on the same thread. The numeric values are
/// part of the ABI and never change; new codes are only ever appended.
/// cbindgen:prefix-with-name=false
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum weft_status {
    /// Success.
    WEFT_OK = 0,
    /// A required pointer argument was NULL.
    WEFT_ERR_NULL_ARGUMENT = 1,
    /// An argument or option is outside its documented range (count, index, NaN, method).
    WEFT_ERR_INVALID_ARGUMENT = 2,
    /// The mesh is malformed: index out of range, non-finite coordinate, degenerate,
    /// duplicate or non-manifold element, inconsistent orientation.
    WEFT_ERR_INVALID_MESH = 3,
    /// The mesh is valid but not a single topological disk.
    WEFT_ERR_NOT_DISK = 4,
    /// A caller-provided buffer is too small; the message says how many entries are needed.
    WEFT_ERR_BUFFER_TOO_SMALL = 5,
    /// The factorisation or a linear solve failed or produced non-finite values.
    WEFT_ERR_SOLVE_FAILED = 6,
    /// Reading or writing a file failed.
    WEFT_ERR_IO = 7,
    /// The progress callback returned non-zero; the solver keeps the last completed
    /// iteration and can continue.
    WEFT_ERR_CANCELLED = 8,
    /// An internal error (a Rust panic) was caught at the API boundary. The handles passed
    /// to the failing call should be freed and not used further.
    WEFT_ERR_PANIC = 9,
    /// The constraints force two distinct vertices to the same uv (e.g. one same-u and one
    /// same-v line through both ends of an edge), which would collapse faces; the message
    /// names the two vertices.
    WEFT_ERR_INVALID_CONSTRAINTS = 10,
    /// The mesh is valid but too ill-conditioned to flatten in double precision (a strip
    /// or faces far thinner than they are long); the message names the worst face.
    WEFT_ERR_ILL_CONDITIONED = 11,
    /// The handle is in use by the weft call that is running the caller's callback (a
    /// progress callback used the solver it reports on, or freed it); nothing was done. For
    /// a live preview call `weft_solver_step` in a loop and read the solver between calls.
    WEFT_ERR_BUSY = 12,
    /// A large allocation (a mesh copy, the solver's per-vertex or per-face state, the
    /// sparse system, its factor or a workspace) failed; the message says what and how many
    /// bytes. Nothing was created; the handles passed in are unchanged and usable. Small
    /// allocations inside the Rust standard library, rayon and faer (bookkeeping, the
    /// messages themselves) cannot report failure and still abort the process when they
    /// fail: to make that unlikely, a stage whose peak is known (solver construction, the
    /// numeric factorisation) first checks that its peak can be allocated.
    WEFT_ERR_OUT_OF_MEMORY = 13,
}

/// Generates, from one list of the variants, the table of all statuses, their names (the C
/// identifiers, via `stringify!`) and the conversion from raw integers. The `match` in
/// `name` is exhaustive, so a variant added to the enum but not here fails to compile.
macro_rules! status_table {
    ($($variant:ident),* $(,)?) => {
        impl weft_status {
            /// Every status, in value order.
            pub const ALL: &'static [weft_status] = &[$(weft_status::$variant),*];

            /// The C identifier of the status, e.g. `WEFT_ERR_IO`.
            pub fn name(self) -> &'static CStr {
                match self {
                    $(weft_status::$variant => {
                        const NAME: &CStr =
                            match CStr::from_bytes_with_nul(concat!(stringify!($variant), "\0").as_bytes()) {
                                Ok(name) => name,
                                Err(_) => panic!("status names hold no NUL"),
                            };
                        NAME
                    })*
                }
            }

            /// The status with this numeric value, if any.
            pub fn from_raw(raw: u32) -> Option<weft_status> {
                $(if raw == weft_status::$variant as u32 {
                    return Some(weft_status::$variant);
                })*
                None
            }
        }
    };
}

status_table!(
    WEFT_OK,
    WEFT_ERR_NULL_ARGUMENT,
    WEFT_ERR_INVALID_ARGUMENT,
    WEFT_ERR_INVALID_MESH,
    WEFT_ERR_NOT_DISK,
    WEFT_ERR_BUFFER_TOO_SMALL,
    WEFT_ERR_SOLVE_FAILED,
    WEFT_ERR_IO,
    WEFT_ERR_CANCELLED,
    WEFT_ERR_PANIC,
    WEFT_ERR_INVALID_CONSTRAINTS,
    WEFT_ERR_ILL_CONDITIONED,
    WEFT_ERR_BUSY,
    WEFT_ERR_OUT_OF_MEMORY,
);

impl From<ErrorKind> for weft_status {
    /// The single mapping of the library's error kinds onto status codes.
    fn from(kind: ErrorKind) -> weft_status {
        match kind {
            ErrorKind::InvalidArgument => weft_status::WEFT_ERR_INVALID_ARGUMENT,
            ErrorKind::InvalidMesh => weft_status::WEFT_ERR_INVALID_MESH,
            ErrorKind::NotDisk => weft_status::WEFT_ERR_NOT_DISK,
            ErrorKind::BufferTooSmall => weft_status::WEFT_ERR_BUFFER_TOO_SMALL,
            ErrorKind::SolveFailed => weft_status::WEFT_ERR_SOLVE_FAILED,
            ErrorKind::Io => weft_status::WEFT_ERR_IO,
            ErrorKind::Cancelled => weft_status::WEFT_ERR_CANCELLED,
            ErrorKind::InvalidConstraints => weft_status::WEFT_ERR_INVALID_CONSTRAINTS,
            ErrorKind::IllConditioned => weft_status::WEFT_ERR_ILL_CONDITIONED,
            ErrorKind::OutOfMemory => weft_status::WEFT_ERR_OUT_OF_MEMORY,
        }
    }
}

/// A `weft_status` as received from C: any 32-bit value, checked before use (a C caller can
/// pass a value outside the enum, which a Rust enum parameter must never hold). It appears
/// as `weft_status` in the header.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawStatus(pub u32);

/// The name of a status code, e.g. `"WEFT_ERR_INVALID_MESH"`; `"WEFT_UNKNOWN_STATUS"` for a
/// value that is not a status. Never NULL; the string is static.
#[no_mangle]
pub extern "C" fn weft_status_name(status: RawStatus) -> *const std::ffi::c_char {
    super::boundary::ffi_value(
        c"WEFT_UNKNOWN_STATUS".as_ptr(),
        || match weft_status::from_raw(status.0) {
            Some(s) => s.name().as_ptr(),
            None => c"WEFT_UNKNOWN_STATUS".as_ptr(),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn every_status_has_a_distinct_name_and_values_are_dense() {
        let names: HashSet<_> = weft_status::ALL.iter().map(|s| s.name()).collect();
        assert_eq!(names.len(), weft_status::ALL.len());
        for (i, s) in weft_status::ALL.iter().enumerate() {
            assert_eq!(*s as u32, i as u32, "{:?}", s);
            assert_eq!(weft_status::from_raw(i as u32), Some(*s));
            assert!(s.name().to_str().unwrap().starts_with("WEFT_"));
            assert_eq!(s.name().to_str().unwrap(), format!("{s:?}"));
        }
        assert_eq!(weft_status::from_raw(weft_status::ALL.len() as u32), None);
        assert_eq!(weft_status::WEFT_ERR_PANIC as u32, 9);
    }

    #[test]
    fn every_error_kind_maps_to_a_distinct_failure() {
        use ErrorKind::*;
        let kinds = [
            InvalidArgument,
            InvalidMesh,
            NotDisk,
            BufferTooSmall,
            SolveFailed,
            Io,
            Cancelled,
            InvalidConstraints,
            IllConditioned,
            OutOfMemory,
        ];
        let codes: HashSet<weft_status> = kinds.iter().map(|&k| k.into()).collect();
        assert_eq!(codes.len(), kinds.len());
        assert!(!codes.contains(&weft_status::WEFT_OK));
    }
}
