//! The panic boundary every exported body runs in, the failure type it converts to a status,
//! and the pointer helpers: the only code in `ffi` that reads or writes through a pointer
//! received from C (handles, input arrays, outputs, strings), each access checked first.
//!
//! A panic must never unwind into C (that is undefined behaviour) and must never abort the
//! host program: [`ffi_call`] and [`ffi_value`] catch it, record its message as the thread's
//! last error and return `WEFT_ERR_PANIC` (or a documented fallback value). While a weft
//! call runs, the panic hook records the message instead of printing it: the library never
//! writes to stdout or stderr. Outside weft calls the previously installed hook runs as
//! before.

use super::last_error;
use super::status::weft_status;
use std::cell::{Cell, RefCell};
use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::Once;

/// A failed call: the status to return and the message for `weft_last_error_message`.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub status: weft_status,
    pub message: String,
}

impl Failure {
    pub fn new(status: weft_status, message: impl Into<String>) -> Failure {
        Failure {
            status,
            message: message.into(),
        }
    }

    /// A required pointer argument `what` was NULL.
    pub fn null(what: &str) -> Failure {
        Failure::new(
            weft_status::WEFT_ERR_NULL_ARGUMENT,
            format!("argument `{what}` is NULL"),
        )
    }

    pub fn invalid(message: impl Into<String>) -> Failure {
        Failure::new(weft_status::WEFT_ERR_INVALID_ARGUMENT, message)
    }
}

impl From<crate::Error> for Failure {
    /// Maps the kind to its status and keeps the message, making sure it names the
    /// offending vertex / face the error carries.
    fn from(e: crate::Error) -> Failure {
        let mut message = e.message.clone();
        if let Some(v) = e.vertex {
            if !message.contains(&format!("vertex {v}")) {
                message.push_str(&format!(" (vertex {v})"));
            }
        }
        if let Some(f) = e.face {
            if !message.contains(&format!("face {f}")) {
                message.push_str(&format!(" (face {f})"));
            }
        }
        Failure::new(e.kind.into(), message)
    }
}

thread_local! {
    /// How many weft calls are running on this thread (a progress callback may call back in).
    static DEPTH: Cell<u32> = const { Cell::new(0) };
    /// The message the panic hook captured for the panic being unwound.
    static PANIC_MESSAGE: RefCell<Option<String>> = const { RefCell::new(None) };
}

static HOOK: Once = Once::new();

fn install_hook() {
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let inside = DEPTH.try_with(|d| d.get() > 0).unwrap_or(false);
            // A panic on a rayon worker is re-raised (with its payload, without the hook) on the
            // thread that called into weft, where the boundary reports it; in a C program the
            // rayon pool is weft's own, so its workers only ever run weft code.
            let worker = crate::parallel::current_thread_index().is_some();
            if !inside && !worker {
                return previous(info);
            }
            let payload = info.payload();
            let text = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown payload".to_string());
            let location = info
                .location()
                .map(|l| format!(" at {}:{}", l.file(), l.line()))
                .unwrap_or_default();
            let _ = PANIC_MESSAGE.try_with(|m| *m.borrow_mut() = Some(format!("{text}{location}")));
        }));
    });
}

struct DepthGuard;

impl DepthGuard {
    fn enter() -> DepthGuard {
        DEPTH.with(|d| d.set(d.get() + 1));
        DepthGuard
    }
}

impl Drop for DepthGuard {
    fn drop(&mut self) {
        let _ = DEPTH.try_with(|d| d.set(d.get().saturating_sub(1)));
    }
}

/// Runs `body` inside the panic boundary; the `Err` or panic is recorded as the last error.
fn guarded<T>(body: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    install_hook();
    let outcome = {
        let _depth = DepthGuard::enter();
        catch_unwind(AssertUnwindSafe(body))
    };
    let result = match outcome {
        Ok(result) => result,
        Err(payload) => {
            // The hook's message (with location) when the panic happened on this thread;
            // otherwise (re-raised from a rayon worker) the payload's text.
            let captured = PANIC_MESSAGE
                .with(|m| m.borrow_mut().take())
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .or_else(|| payload.downcast_ref::<String>().cloned());
            Err(Failure::new(
                weft_status::WEFT_ERR_PANIC,
                format!(
                    "internal error (panic) caught at the API boundary: {}",
                    captured.unwrap_or_else(|| "no message".to_string())
                ),
            ))
        }
    };
    if let Err(f) = &result {
        last_error::set(&f.message);
    }
    result
}

/// The body of every status-returning export: `WEFT_OK` on `Ok`, the failure's status
/// otherwise (message recorded), `WEFT_ERR_PANIC` when `body` panics.
pub fn ffi_call(body: impl FnOnce() -> Result<(), Failure>) -> weft_status {
    match guarded(body) {
        Ok(()) => weft_status::WEFT_OK,
        Err(f) => f.status,
    }
}

/// The body of an export that returns a value instead of a status (counts, names, `_free`):
/// `fallback` when `body` panics (the panic message is recorded as the last error).
pub fn ffi_value<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    guarded(|| Ok(body())).unwrap_or(fallback)
}

// ---------------------------------------------------------------------------------------
// The pointer helpers: every read or write through a pointer received from C.
//
// They are safe functions, visible in `ffi` only, and the exported functions call them with
// their own arguments and nothing else. Those functions are `unsafe extern "C"`: their
// safety contract is the header's preamble, which every caller (C, or Rust through
// `weft::ffi`) accepts: a pointer argument is NULL or valid for reads (writes, for an
// output) of its documented length and type; a handle is live (made by its `_new`, not yet
// freed); a handle passed as const is not modified by another thread during the call, a
// handle passed as non-const is not used by another thread at all; a string is
// NUL-terminated. What that contract leaves to weft is checked here before any access:
// NULL, alignment, lengths whose byte size overflows `isize`, and handles that are busy
// (in use by the call that is running the caller's callback, so that an exclusive borrow
// is never aliased). The casts live in one place, as in rustls-ffi's `ffi.rs`.
// ---------------------------------------------------------------------------------------

/// A new handle for C: `value` moved to the heap, owned by the caller until its `_free`
/// passes it to [`free_handle`].
pub(super) fn new_handle<T>(value: T) -> *mut T {
    Box::into_raw(Box::new(value))
}

/// Releases a handle made by [`new_handle`]; NULL is a no-op. A busy handle is not freed
/// (its call is still using it): the call records `WEFT_ERR_BUSY`'s message instead.
pub(super) fn free_handle<T>(ptr: *mut T, what: &str) {
    if ptr.is_null() {
        return;
    }
    match check_not_busy(ptr, what) {
        // SAFETY: a non-NULL handle argument is live and came from `new_handle`
        // (`Box::into_raw`; header: handles are released once by their `_free`); not busy,
        // so no running call holds a reference to it.
        Ok(()) => drop(unsafe { Box::from_raw(ptr) }),
        Err(f) => last_error::set(&f.message),
    }
}

/// A handle argument as a shared reference; NULL is `WEFT_ERR_NULL_ARGUMENT`, a handle in
/// use by the call running the current callback `WEFT_ERR_BUSY`.
pub(super) fn reference<'a, T>(ptr: *const T, what: &str) -> Result<&'a T, Failure> {
    nullable(ptr, what)?.ok_or_else(|| Failure::null(what))
}

/// A nullable pointer argument (a handle, an options struct) as an optional shared
/// reference; a busy handle is `WEFT_ERR_BUSY`.
pub(super) fn nullable<'a, T>(ptr: *const T, what: &str) -> Result<Option<&'a T>, Failure> {
    check_not_busy(ptr, what)?;
    if !ptr.is_aligned() {
        return Err(Failure::invalid(format!("argument `{what}` is misaligned")));
    }
    // SAFETY: aligned (checked); a non-NULL argument points to a live `T` that nothing
    // modifies during the call (header: pointers are NULL or valid, a const handle is not
    // modified by another thread meanwhile); not busy, so no exclusive borrow of it exists.
    Ok(unsafe { ptr.as_ref() })
}

/// A handle argument as an exclusive reference; NULL is `WEFT_ERR_NULL_ARGUMENT`, a busy
/// handle `WEFT_ERR_BUSY`.
pub(super) fn reference_mut<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    check_not_busy(ptr, what)?;
    if !ptr.is_aligned() {
        return Err(Failure::invalid(format!("argument `{what}` is misaligned")));
    }
    // SAFETY: aligned (checked); a non-NULL handle argument is live and no other thread
    // uses it during the call (header: a non-const handle is used by one thread at a
    // time); not busy, so no call on this thread holds a reference to it either.
    unsafe { ptr.as_mut() }.ok_or_else(|| Failure::null(what))
}

/// The body of an export that answers a query on a nullable handle with a value: `f` of
/// the handle, or `fallback` for NULL, for a busy handle (its message recorded) and on a
/// panic.
pub(super) fn query<T, R: Copy>(
    ptr: *const T,
    what: &str,
    fallback: R,
    f: impl FnOnce(&T) -> R,
) -> R {
    ffi_value(fallback, || match nullable(ptr, what) {
        Ok(Some(handle)) => f(handle),
        Ok(None) => fallback,
        Err(failure) => {
            last_error::set(&failure.message);
            fallback
        }
    })
}

thread_local! {
    /// The handles this thread's running weft calls are using while they run a caller's
    /// callback (addresses; a callback may start another call, so there can be several).
    static BUSY: RefCell<Vec<usize>> = const { RefCell::new(Vec::new()) };
}

/// Marks a handle as in use until the guard drops: any export that then receives it on
/// this thread (from the callback the call runs) refuses with `WEFT_ERR_BUSY` instead of
/// aliasing the call's exclusive reference. Callbacks run on the calling thread, so a
/// thread-local list sees every re-entry; the list is never read through the handle.
pub(super) struct BusyGuard(usize);

impl BusyGuard {
    pub(super) fn mark<T>(ptr: *const T) -> BusyGuard {
        let address = ptr as usize;
        BUSY.with(|b| b.borrow_mut().push(address));
        BusyGuard(address)
    }
}

impl Drop for BusyGuard {
    fn drop(&mut self) {
        let _ = BUSY.try_with(|b| {
            let mut busy = b.borrow_mut();
            if let Some(i) = busy.iter().rposition(|&a| a == self.0) {
                busy.remove(i);
            }
        });
    }
}

fn check_not_busy<T>(ptr: *const T, what: &str) -> Result<(), Failure> {
    let address = ptr as usize;
    if address != 0 && BUSY.with(|b| b.borrow().contains(&address)) {
        return Err(Failure::new(
            weft_status::WEFT_ERR_BUSY,
            format!(
                "the {what} is in use by the weft call that runs this callback; it cannot be \
                 used from inside its own progress callback (for a live preview, call \
                 weft_solver_step in a loop and read the {what} between the calls)"
            ),
        ));
    }
    Ok(())
}

/// A NUL-terminated string argument; NULL is `WEFT_ERR_NULL_ARGUMENT`.
pub(super) fn c_str<'a>(ptr: *const c_char, what: &str) -> Result<&'a CStr, Failure> {
    check_not_busy(ptr, what)?;
    if ptr.is_null() {
        return Err(Failure::null(what));
    }
    // SAFETY: non-NULL (checked); a string argument is NUL-terminated and not modified
    // during the call (header: pointers are valid, strings NUL-terminated).
    Ok(unsafe { CStr::from_ptr(ptr) })
}

/// The file path argument `path` (NUL-terminated; bytes on Unix, UTF-8 elsewhere).
pub(super) fn path(ptr: *const c_char) -> Result<PathBuf, Failure> {
    let bytes = c_str(ptr, "path")?.to_bytes();
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        Ok(PathBuf::from(std::ffi::OsStr::from_bytes(bytes)))
    }
    #[cfg(not(unix))]
    {
        std::str::from_utf8(bytes)
            .map(PathBuf::from)
            .map_err(|_| Failure::invalid("path is not valid UTF-8"))
    }
}

/// An output argument, checked for NULL and alignment before any work; [`Out::write`]
/// stores the result on success (outputs are written only on success).
#[derive(Debug)]
pub(super) struct Out<T>(*mut T);

impl<T> Out<T> {
    /// Stores `value` (the previous contents, possibly uninitialised, are not read or
    /// dropped).
    pub(super) fn write(self, value: T) {
        // SAFETY: non-NULL and aligned (checked by `output`); an output argument is valid
        // for a write of one `T` and not accessed by anyone else during the call (header).
        unsafe { self.0.write(value) }
    }
}

/// The output argument `what`: NULL is `WEFT_ERR_NULL_ARGUMENT`, misaligned
/// `WEFT_ERR_INVALID_ARGUMENT`.
pub(super) fn output<T>(ptr: *mut T, what: &str) -> Result<Out<T>, Failure> {
    if ptr.is_null() {
        return Err(Failure::null(what));
    }
    if !ptr.is_aligned() {
        return Err(Failure::invalid(format!("argument `{what}` is misaligned")));
    }
    Ok(Out(ptr))
}

/// A nullable output argument (`None` for NULL, not wanted), otherwise as [`output`].
pub(super) fn optional_output<T>(ptr: *mut T, what: &str) -> Result<Option<Out<T>>, Failure> {
    if ptr.is_null() {
        return Ok(None);
    }
    output(ptr, what).map(Some)
}

fn check_array<T>(ptr: *const T, len: usize, what: &str) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(Failure::null(what));
    }
    if !ptr.is_aligned() {
        return Err(Failure::invalid(format!("argument `{what}` is misaligned")));
    }
    if len
        .checked_mul(std::mem::size_of::<T>())
        .map_or(true, |bytes| bytes > isize::MAX as usize)
    {
        return Err(Failure::invalid(format!(
            "argument `{what}`: length {len} is too large"
        )));
    }
    Ok(())
}

/// The input array `what` of `len` elements at `ptr` as a slice; NULL is
/// `WEFT_ERR_NULL_ARGUMENT` (even for `len == 0`).
pub(super) fn slice<'a, T>(ptr: *const T, len: usize, what: &str) -> Result<&'a [T], Failure> {
    check_array(ptr, len, what)?;
    // SAFETY: non-NULL, aligned, `len` elements within `isize::MAX` bytes (checked); an
    // input array holds `len` initialised elements not modified during the call (header:
    // an array is valid for its documented length, the length the caller passes with it).
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// The rows a getter writes: the buffer argument's name, what one row is (for messages), how
/// many values of the element type make one row, and the exported function that returns the
/// number of rows needed (the `_count` function of the getter protocol).
pub(super) struct Rows {
    buffer: &'static str,
    unit: &'static str,
    width: usize,
    count: &'static str,
}

impl Rows {
    /// Rows of `width` values written to the argument `buffer`, `unit` for messages
    /// ("vertices"), counted by the exported function `count`.
    pub(super) const fn new(
        buffer: &'static str,
        width: usize,
        unit: &'static str,
        count: &'static str,
    ) -> Rows {
        Rows {
            buffer,
            unit,
            width,
            count,
        }
    }
}

/// The getter protocol (docs/c-api.md, "Getters"), checked before anything is written:
/// `capacity` counts rows; `(NULL, 0)` is a size query that succeeds without writing; NULL
/// with a non-zero capacity is `WEFT_ERR_NULL_ARGUMENT` unless nothing is needed; a capacity below `needed` is
/// `WEFT_ERR_BUFFER_TOO_SMALL` (the message names the needed count and the `_count` function
/// that returns it) and leaves the buffer untouched. `Ok(None)` for the size query, otherwise
/// the number of values to write (`needed` rows).
pub(super) fn check_capacity<T>(
    out: *mut T,
    capacity: usize,
    needed: usize,
    rows: &Rows,
) -> Result<Option<usize>, Failure> {
    // NULL with a count of 0 (nothing to write) stays accepted whatever the capacity, as
    // `weft_solver_objective_history` always accepted it for an empty history.
    if out.is_null() && (capacity == 0 || needed == 0) {
        return Ok(None);
    }
    if out.is_null() {
        return Err(Failure::null(rows.buffer));
    }
    if !out.is_aligned() {
        return Err(Failure::invalid(format!(
            "argument `{}` is misaligned",
            rows.buffer
        )));
    }
    if capacity < needed {
        return Err(Failure::new(
            weft_status::WEFT_ERR_BUFFER_TOO_SMALL,
            format!(
                "buffer `{}` holds {capacity} {}, {needed} are needed ({} returns the count)",
                rows.buffer, rows.unit, rows.count
            ),
        ));
    }
    let len = needed
        .checked_mul(rows.width)
        .filter(|&n| n.saturating_mul(std::mem::size_of::<T>()) <= isize::MAX as usize)
        .ok_or_else(|| Failure::invalid(format!("buffer `{}` would be too large", rows.buffer)))?;
    Ok(Some(len))
}

/// The part of [`check_capacity`] that needs no count: NULL with a non-zero capacity is
/// `WEFT_ERR_NULL_ARGUMENT`. For getters whose count is never 0 and that check the handle's
/// state first, so that a NULL buffer is reported as such whatever the state.
pub(super) fn check_buffer<T>(out: *mut T, capacity: usize, buffer: &str) -> Result<(), Failure> {
    if out.is_null() && capacity > 0 {
        return Err(Failure::null(buffer));
    }
    Ok(())
}

/// One getter's whole protocol: checks `out` and `capacity` against `needed` rows with
/// [`check_capacity`], then writes the values `values()` yields (`needed x rows.width`
/// of them; it is not called for a size query or a refused buffer) through raw pointer
/// writes: the buffer may be uninitialised, so no reference to it is ever formed, and the
/// part past `needed` rows is never touched.
pub(super) fn write_array<T: Copy, I: IntoIterator<Item = T>>(
    out: *mut T,
    capacity: usize,
    needed: usize,
    rows: &Rows,
    values: impl FnOnce() -> I,
) -> Result<(), Failure> {
    let Some(len) = check_capacity(out, capacity, needed, rows)? else {
        return Ok(());
    };
    let mut written = 0;
    for (i, value) in values().into_iter().take(len).enumerate() {
        // SAFETY: non-NULL and aligned (checked); i < len = needed x width <= capacity x
        // width, and a getter's buffer is valid for writes of `capacity` rows (header: the
        // getter protocol) that nothing else accesses during the call.
        unsafe { out.add(i).write(value) };
        written = i + 1;
    }
    debug_assert_eq!(written, len, "a getter yielded fewer values than it needs");
    Ok(())
}

/// `vertex_count` rows of u v read from a flat `vertex_count x 2` C array. The count is
/// checked against `expected` (the mesh's vertex count) before the array is read: a wrong
/// count would read past the caller's buffer. NULL and overflow are refused, naming the
/// argument.
pub(super) fn uv_rows(
    uv: *const f64,
    vertex_count: usize,
    expected: usize,
    of: &str,
) -> Result<Vec<[f64; 2]>, Failure> {
    rows_in::<2>(uv, vertex_count, (expected, of, "vertices"), "uv")
}

/// `count` rows of `N` values read from the flat C array `ptr` (argument `what`), after
/// checking `count` against `expected = (rows, owner, unit)` (e.g. `(12, "the mesh",
/// "vertices")`) so that nothing is read past the caller's buffer when the count is wrong.
pub(super) fn rows_in<const N: usize>(
    ptr: *const f64,
    count: usize,
    expected: (usize, &str, &str),
    what: &str,
) -> Result<Vec<[f64; N]>, Failure> {
    let (rows, owner, unit) = expected;
    if count != rows {
        return Err(Failure::invalid(format!(
            "{what} has {count} rows, {owner} has {rows} {unit}"
        )));
    }
    let len = count
        .checked_mul(N)
        .ok_or_else(|| Failure::invalid(format!("the row count of `{what}` is too large")))?;
    let flat = slice(ptr, len, what)?;
    Ok(flat
        .chunks_exact(N)
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect())
}

/// A strided input array of rows of three elements (a host's interleaved vertex buffer):
/// row i is the three consecutive elements at byte offset `i * stride`. Made only by
/// [`Strided::new`], which checks the layout against the count.
#[derive(Debug)]
pub(super) struct Strided {
    base: *const c_void,
    stride: usize,
    count: usize,
    size: usize,
}

/// The element type of a strided array: its size in bytes (the alignment the array must
/// have) and its C name, for messages.
pub(super) struct Element {
    pub(super) size: usize,
    pub(super) name: &'static str,
}

impl Strided {
    /// The array `ptr` of `count` rows at byte stride `stride` (0 = packed), checked: at
    /// least one row of three elements and a multiple of the element's size; the pointer
    /// aligned to it; the whole extent `(count - 1) * stride + row` within `isize::MAX`.
    /// Every failure names the desc field (`field` the stride's prefix, `array` the
    /// pointer).
    pub(super) fn new(
        ptr: *const c_void,
        stride: usize,
        count: usize,
        element: &Element,
        (field, array): (&str, &str),
    ) -> Result<Strided, Failure> {
        let row = 3 * element.size;
        let stride = if stride == 0 { row } else { stride };
        if stride < row {
            return Err(Failure::invalid(format!(
                "desc.{field}_stride {stride} is below one row of 3 {} ({row} bytes)",
                element.name
            )));
        }
        if stride % element.size != 0 {
            return Err(Failure::invalid(format!(
                "desc.{field}_stride {stride} is not a multiple of {} (the alignment of {})",
                element.size, element.name
            )));
        }
        if count > 0 && ptr.is_null() {
            return Err(Failure::null(&format!("desc.{array}")));
        }
        if (ptr as usize) % element.size != 0 {
            return Err(Failure::invalid(format!(
                "desc.{array} is not aligned to {} bytes (the alignment of {})",
                element.size, element.name
            )));
        }
        let extent = count
            .checked_sub(1)
            .map_or(Some(0), |last| last.checked_mul(stride)?.checked_add(row));
        if extent.map_or(true, |bytes| bytes > isize::MAX as usize) {
            return Err(Failure::invalid(format!(
                "desc.{array}: {count} rows at a stride of {stride} bytes exceed the address space"
            )));
        }
        Ok(Strided {
            base: ptr,
            stride,
            count,
            size: element.size,
        })
    }

    /// Row `i` (`i < count`) of three `T` (the element type it was checked for), converted
    /// by `f`.
    pub(super) fn row<T: Copy, U>(&self, i: usize, f: impl Fn(T) -> U) -> [U; 3] {
        assert!(
            i < self.count,
            "row {i} of a strided array of {}",
            self.count
        );
        assert_eq!(
            std::mem::size_of::<T>(),
            self.size,
            "element type of a strided array"
        );
        // SAFETY: the array holds `count` rows at `stride` (header: the desc describes
        // valid buffers), i < count, and row i's three elements lie within the extent `new`
        // checked against `isize::MAX`; base and stride are multiples of size_of::<T>(),
        // itself a multiple of T's alignment, so every element read is aligned.
        unsafe {
            let p = self.base.cast::<u8>().add(i * self.stride).cast::<T>();
            std::array::from_fn(|k| f(p.add(k).read()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_weft_err_panic_with_its_message() {
        let status = ffi_call(|| panic!("boom {}", 42));
        assert_eq!(status, weft_status::WEFT_ERR_PANIC);
        // SAFETY: `last_error::get` returns a NUL-terminated string that lives until the
        // next failing call on this thread.
        let msg = unsafe { std::ffi::CStr::from_ptr(last_error::get()) }
            .to_str()
            .unwrap()
            .to_owned();
        assert!(
            msg.contains("boom 42") && msg.contains("boundary.rs"),
            "{msg}"
        );
        assert_eq!(ffi_value(7usize, || panic!("x")), 7);
        assert_eq!(ffi_call(|| Ok(())), weft_status::WEFT_OK);
    }

    #[test]
    fn a_panic_on_a_rayon_worker_is_caught_with_its_message() {
        use crate::parallel::prelude::*;
        let status = ffi_call(|| {
            (0..64u32).into_par_iter().for_each(|i| {
                if i == 63 {
                    panic!("worker panic {i}");
                }
            });
            Ok(())
        });
        assert_eq!(status, weft_status::WEFT_ERR_PANIC);
        // SAFETY: `last_error::get` returns a NUL-terminated string that lives until the
        // next failing call on this thread.
        let msg = unsafe { std::ffi::CStr::from_ptr(last_error::get()) }
            .to_str()
            .unwrap()
            .to_owned();
        assert!(msg.contains("worker panic 63"), "{msg}");
    }

    #[test]
    fn null_and_short_buffers_are_failures() {
        let r = slice::<f64>(std::ptr::null(), 0, "uv");
        assert_eq!(r.unwrap_err().status, weft_status::WEFT_ERR_NULL_ARGUMENT);
        let rows = Rows::new("uv_out", 2, "vertices", "weft_solver_vertex_count");
        let mut buf = [7.0f64; 6];
        let e = write_array(buf.as_mut_ptr(), 2, 3, &rows, || [1.0; 6]).unwrap_err();
        assert_eq!(e.status, weft_status::WEFT_ERR_BUFFER_TOO_SMALL);
        assert!(e.message.contains('3') && e.message.contains("weft_solver_vertex_count"));
        assert_eq!(buf, [7.0; 6], "a refused buffer is untouched");
        let query = write_array(std::ptr::null_mut(), 0, 3, &rows, || [1.0; 6]);
        assert_eq!(query, Ok(()), "(NULL, 0) is a size query");
        let null = write_array(std::ptr::null_mut(), 1, 3, &rows, || [1.0; 6]);
        assert_eq!(
            null.unwrap_err().status,
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        let mut long = [7.0f64; 8];
        write_array(long.as_mut_ptr(), 4, 3, &rows, || [1.0; 6]).unwrap();
        assert_eq!(long, [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 7.0, 7.0]);
        let wrong = uv_rows(std::ptr::null(), 4, 3, "the mesh").unwrap_err();
        assert_eq!(
            wrong.status,
            weft_status::WEFT_ERR_INVALID_ARGUMENT,
            "count before NULL"
        );
    }

    #[test]
    fn handles_outputs_and_strings_are_checked_before_any_access() {
        let h = new_handle(5u64);
        assert_eq!(*reference(h.cast_const(), "thing").unwrap(), 5);
        *reference_mut(h, "thing").unwrap() = 6;
        assert_eq!(nullable(h.cast_const(), "thing").unwrap(), Some(&6));
        let null = reference::<u64>(std::ptr::null(), "thing").unwrap_err();
        assert_eq!(null.status, weft_status::WEFT_ERR_NULL_ARGUMENT);
        assert!(null.message.contains("`thing`"), "{}", null.message);
        assert_eq!(nullable::<u64>(std::ptr::null(), "thing"), Ok(None));
        let misaligned = h.cast::<u8>().wrapping_add(1).cast::<u64>();
        let e = reference(misaligned.cast_const(), "thing").unwrap_err();
        assert_eq!(e.status, weft_status::WEFT_ERR_INVALID_ARGUMENT);
        {
            let _busy = BusyGuard::mark(h.cast_const());
            let e = reference_mut(h, "thing").unwrap_err();
            assert_eq!(e.status, weft_status::WEFT_ERR_BUSY);
            // A busy handle is not freed (its call still uses it); the message says why.
            free_handle(h, "thing");
            // SAFETY: `last_error::get` returns a NUL-terminated string that lives until
            // the next failing call on this thread.
            let recorded = unsafe { std::ffi::CStr::from_ptr(last_error::get()) };
            assert_eq!(recorded.to_str(), Ok(e.message.as_str()));
        }
        assert_eq!(
            *reference(h.cast_const(), "thing").unwrap(),
            6,
            "kept while busy"
        );
        free_handle(h, "thing");
        free_handle::<u64>(std::ptr::null_mut(), "thing");

        let mut slot = 0usize;
        output(std::ptr::addr_of_mut!(slot), "count")
            .unwrap()
            .write(7);
        assert_eq!(slot, 7);
        let e = output::<usize>(std::ptr::null_mut(), "count").unwrap_err();
        assert_eq!(e.status, weft_status::WEFT_ERR_NULL_ARGUMENT);
        assert!(optional_output::<usize>(std::ptr::null_mut(), "report")
            .unwrap()
            .is_none());

        assert_eq!(
            c_str(c"piece".as_ptr(), "name").unwrap().to_bytes(),
            b"piece"
        );
        let e = c_str(std::ptr::null(), "name").unwrap_err();
        assert_eq!(e.status, weft_status::WEFT_ERR_NULL_ARGUMENT);
        assert_eq!(path(c"a/b.obj".as_ptr()).unwrap(), PathBuf::from("a/b.obj"));
    }

    #[test]
    fn strided_rows_read_interleaved_buffers_and_refuse_bad_layouts() {
        // Two vertices of x y z and one padding float each: a stride of 16 bytes.
        let data: [f32; 8] = [1.0, 2.0, 3.0, 9.0, 4.0, 5.0, 6.0, 9.0];
        let float = Element {
            size: 4,
            name: "float",
        };
        let names = ("position", "positions");
        let s = Strided::new(data.as_ptr().cast(), 16, 2, &float, names).unwrap();
        assert_eq!(s.row::<f32, f64>(0, f64::from), [1.0, 2.0, 3.0]);
        assert_eq!(s.row::<f32, f64>(1, f64::from), [4.0, 5.0, 6.0]);
        // Packed (stride 0): rows follow each other.
        let packed = Strided::new(data.as_ptr().cast(), 0, 2, &float, names).unwrap();
        assert_eq!(packed.row::<f32, f32>(1, |x| x), [9.0, 4.0, 5.0]);
        let short = Strided::new(data.as_ptr().cast(), 8, 2, &float, names).unwrap_err();
        assert!(
            short.message.contains("desc.position_stride 8"),
            "{}",
            short.message
        );
        let odd = Strided::new(data.as_ptr().cast(), 14, 2, &float, names).unwrap_err();
        assert!(
            odd.message.contains("not a multiple of 4"),
            "{}",
            odd.message
        );
        let null = Strided::new(std::ptr::null(), 0, 1, &float, names).unwrap_err();
        assert_eq!(null.status, weft_status::WEFT_ERR_NULL_ARGUMENT);
        assert!(Strided::new(std::ptr::null(), 0, 0, &float, names).is_ok());
        let huge = Strided::new(data.as_ptr().cast(), 16, usize::MAX / 8, &float, names);
        assert!(huge.unwrap_err().message.contains("address space"));
        // A row past the count is a panic (caught at the boundary), never a read.
        let status = ffi_call(|| {
            s.row::<f32, f32>(2, |x| x);
            Ok(())
        });
        assert_eq!(status, weft_status::WEFT_ERR_PANIC);
    }
}
