//! Fallible allocation of the large buffers (mesh copies, per-vertex and per-face solver
//! state, the sparse assembly, the factor), so that running out of memory is an
//! [`ErrorKind::OutOfMemory`] error instead of Rust's abort. The standard library's
//! infallible allocations (`vec!`, `collect`, `push`) abort the process on failure
//! (`handle_alloc_error`); `Vec::try_reserve_exact` returns an error instead.
//!
//! Small allocations inside std, rayon and faer stay infallible: they cannot be reached
//! from here. [`ensure_available`] lowers the chance that one of them is the one to fail:
//! before a stage whose peak is known in advance it reserves (and at once releases) that
//! many bytes, so a stage that cannot fit fails at its start, with nothing half-built.

use crate::error::{Error, ErrorKind, Result};

/// The error for `bytes` that could not be allocated for `what`.
pub fn out_of_memory(what: &str, bytes: usize) -> Error {
    Error::new(
        ErrorKind::OutOfMemory,
        format!(
            "out of memory: {what} needs {bytes} bytes ({:.1} MiB) that could not be allocated",
            bytes as f64 / (1024.0 * 1024.0)
        ),
    )
}

/// The bytes of `len` values of `T`, or the out-of-memory error when that overflows.
fn bytes_of<T>(len: usize, what: &str) -> Result<usize> {
    len.checked_mul(std::mem::size_of::<T>())
        .filter(|&b| b <= isize::MAX as usize)
        .ok_or_else(|| out_of_memory(what, usize::MAX))
}

/// An empty vector with room for exactly `len` values, or [`ErrorKind::OutOfMemory`]
/// naming `what`.
pub fn try_with_capacity<T>(len: usize, what: &str) -> Result<Vec<T>> {
    let bytes = bytes_of::<T>(len, what)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| out_of_memory(what, bytes))?;
    Ok(v)
}

/// `len` copies of `value` (the fallible `vec![value; len]`).
pub fn try_vec<T: Clone>(len: usize, value: T, what: &str) -> Result<Vec<T>> {
    let mut v = try_with_capacity(len, what)?;
    v.resize(len, value);
    Ok(v)
}

/// The values of `iter` (at most `len` of them) collected into a vector allocated
/// fallibly for `len`.
pub fn try_collect<T>(len: usize, iter: impl IntoIterator<Item = T>, what: &str) -> Result<Vec<T>> {
    let mut v = try_with_capacity(len, what)?;
    v.extend(iter.into_iter().take(len));
    Ok(v)
}

/// Checks that `bytes` can be allocated now, by reserving and releasing them: the check of
/// a stage's expected peak before the stage starts. The reservation is never touched, so
/// it costs an address-space reservation, not memory.
pub fn ensure_available(bytes: usize, what: &str) -> Result<()> {
    try_with_capacity::<u8>(bytes, what).map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_impossible_allocation_is_an_error_naming_what_and_how_much() {
        // 2^61 doubles overflow the byte count; 2^60 bytes are more than any machine maps.
        let e = try_vec(1usize << 61, 0.0f64, "the test buffer").unwrap_err();
        assert_eq!(e.kind, ErrorKind::OutOfMemory);
        assert!(e.message.contains("the test buffer"), "{}", e.message);
        let e = ensure_available(1usize << 60, "the peak").unwrap_err();
        assert_eq!(e.kind, ErrorKind::OutOfMemory);
        assert!(
            e.message.contains("the peak") && e.message.contains(&(1usize << 60).to_string()),
            "{}",
            e.message
        );
    }

    #[test]
    fn possible_allocations_hold_what_was_asked() {
        assert_eq!(try_vec(5, 7u32, "x").unwrap(), vec![7; 5]);
        assert_eq!(try_collect(3, 0..10, "x").unwrap(), vec![0, 1, 2]);
        assert!(try_with_capacity::<u64>(9, "x").unwrap().capacity() >= 9);
        ensure_available(1 << 20, "x").unwrap();
    }
}
