//! The panic boundary every exported body runs in, the failure type it converts to a status,
//! and the checked pointer → reference/slice conversions.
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
use std::panic::{catch_unwind, AssertUnwindSafe};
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

/// `ptr` as a shared reference; NULL is `WEFT_ERR_NULL_ARGUMENT`, a handle in use by the
/// call running the current callback `WEFT_ERR_BUSY`.
///
/// # Safety
/// `ptr` is NULL or points to a live `T` not mutated during `'a`.
pub unsafe fn reference<'a, T>(ptr: *const T, what: &str) -> Result<&'a T, Failure> {
    check_not_busy(ptr, what)?;
    // SAFETY: non-null checked; validity is the caller's contract.
    unsafe { ptr.as_ref() }.ok_or_else(|| Failure::null(what))
}

/// `ptr` as an exclusive reference; NULL is `WEFT_ERR_NULL_ARGUMENT`, a busy handle
/// `WEFT_ERR_BUSY`.
///
/// # Safety
/// `ptr` is NULL or points to a live `T` not accessed elsewhere during `'a`.
pub unsafe fn reference_mut<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    check_not_busy(ptr, what)?;
    // SAFETY: as for `reference`.
    unsafe { ptr.as_mut() }.ok_or_else(|| Failure::null(what))
}

/// `ptr` as an optional shared reference, for the exports that answer NULL with a value
/// (counts are 0 for NULL); a busy handle is `WEFT_ERR_BUSY`.
///
/// # Safety
/// As for [`reference`].
pub unsafe fn nullable<'a, T>(ptr: *const T, what: &str) -> Result<Option<&'a T>, Failure> {
    check_not_busy(ptr, what)?;
    // SAFETY: as for `reference`.
    Ok(unsafe { ptr.as_ref() })
}

/// Releases a handle made by `Box::into_raw`; NULL is a no-op. A busy handle is not freed
/// (its call is still using it): the call records `WEFT_ERR_BUSY`'s message instead.
///
/// # Safety
/// `ptr` is NULL or came from `Box::into_raw` and was not freed since.
pub unsafe fn free_handle<T>(ptr: *mut T, what: &str) {
    if ptr.is_null() {
        return;
    }
    match check_not_busy(ptr, what) {
        // SAFETY: non-null, from `Box::into_raw` (the caller's contract), not in use.
        Ok(()) => drop(unsafe { Box::from_raw(ptr) }),
        Err(f) => last_error::set(&f.message),
    }
}

/// The body of an export that answers a query on a nullable handle with a value: `f` of
/// the handle, or `fallback` for NULL, for a busy handle (its message recorded) and on a
/// panic.
///
/// # Safety
/// As for [`reference`].
pub unsafe fn query<T, R: Copy>(
    ptr: *const T,
    what: &str,
    fallback: R,
    f: impl FnOnce(&T) -> R,
) -> R {
    ffi_value(fallback, || match unsafe { nullable(ptr, what) } {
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
pub struct BusyGuard(usize);

impl BusyGuard {
    pub fn mark<T>(ptr: *const T) -> BusyGuard {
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

/// An output pointer: checked for NULL (and alignment) before any work, written on success.
pub fn output<T>(ptr: *mut T, what: &str) -> Result<*mut T, Failure> {
    if ptr.is_null() {
        return Err(Failure::null(what));
    }
    if !ptr.is_aligned() {
        return Err(Failure::invalid(format!("argument `{what}` is misaligned")));
    }
    Ok(ptr)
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

/// `len` elements at `ptr` as a slice; NULL is `WEFT_ERR_NULL_ARGUMENT` (even for `len == 0`).
///
/// # Safety
/// `ptr` is NULL or points to `len` initialised `T`s not mutated during `'a`.
pub unsafe fn slice<'a, T>(ptr: *const T, len: usize, what: &str) -> Result<&'a [T], Failure> {
    check_array(ptr, len, what)?;
    // SAFETY: non-null, aligned, size fits isize; validity is the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// The rows a getter writes: the buffer argument's name, what one row is (for messages), how
/// many values of the element type make one row, and the exported function that returns the
/// number of rows needed (the `_count` function of the getter protocol).
pub struct Rows {
    pub buffer: &'static str,
    pub unit: &'static str,
    pub width: usize,
    pub count: &'static str,
}

impl Rows {
    /// Rows of `width` values written to the argument `buffer`, `unit` for messages
    /// ("vertices"), counted by the exported function `count`.
    pub const fn new(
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
pub fn check_capacity<T>(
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
pub fn check_buffer<T>(out: *mut T, capacity: usize, buffer: &str) -> Result<(), Failure> {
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
///
/// # Safety
/// `out` is NULL or points to `capacity x rows.width` writable `T`s not accessed elsewhere
/// meanwhile.
pub unsafe fn write_array<T: Copy, I: IntoIterator<Item = T>>(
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
        // SAFETY: i < len <= capacity x width; non-null and aligned checked above.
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
///
/// # Safety
/// `uv` is NULL or points to `2 * vertex_count` readable doubles.
pub unsafe fn uv_rows(
    uv: *const f64,
    vertex_count: usize,
    expected: usize,
    of: &str,
) -> Result<Vec<[f64; 2]>, Failure> {
    unsafe { rows_in::<2>(uv, vertex_count, (expected, of, "vertices"), "uv") }
}

/// `count` rows of `N` values read from the flat C array `ptr` (argument `what`), after
/// checking `count` against `expected = (rows, owner, unit)` (e.g. `(12, "the mesh",
/// "vertices")`) so that nothing is read past the caller's buffer when the count is wrong.
///
/// # Safety
/// `ptr` is NULL or points to `N * count` readable doubles.
pub unsafe fn rows_in<const N: usize>(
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
    // SAFETY: `slice` checks for NULL; the caller promises `len` readable doubles.
    let flat = unsafe { slice(ptr, len, what) }?;
    Ok(flat
        .chunks_exact(N)
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_weft_err_panic_with_its_message() {
        let status = ffi_call(|| panic!("boom {}", 42));
        assert_eq!(status, weft_status::WEFT_ERR_PANIC);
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
        let msg = unsafe { std::ffi::CStr::from_ptr(last_error::get()) }
            .to_str()
            .unwrap()
            .to_owned();
        assert!(msg.contains("worker panic 63"), "{msg}");
    }

    #[test]
    fn null_and_short_buffers_are_failures() {
        let r = unsafe { slice::<f64>(std::ptr::null(), 0, "uv") };
        assert_eq!(r.unwrap_err().status, weft_status::WEFT_ERR_NULL_ARGUMENT);
        let rows = Rows::new("uv_out", 2, "vertices", "weft_solver_vertex_count");
        let mut buf = [7.0f64; 6];
        let e = unsafe { write_array(buf.as_mut_ptr(), 2, 3, &rows, || [1.0; 6]) }.unwrap_err();
        assert_eq!(e.status, weft_status::WEFT_ERR_BUFFER_TOO_SMALL);
        assert!(e.message.contains('3') && e.message.contains("weft_solver_vertex_count"));
        assert_eq!(buf, [7.0; 6], "a refused buffer is untouched");
        let query = unsafe { write_array(std::ptr::null_mut(), 0, 3, &rows, || [1.0; 6]) };
        assert_eq!(query, Ok(()), "(NULL, 0) is a size query");
        let null = unsafe { write_array(std::ptr::null_mut(), 1, 3, &rows, || [1.0; 6]) };
        assert_eq!(
            null.unwrap_err().status,
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        let mut long = [7.0f64; 8];
        unsafe { write_array(long.as_mut_ptr(), 4, 3, &rows, || [1.0; 6]) }.unwrap();
        assert_eq!(long, [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 7.0, 7.0]);
        let wrong = unsafe { uv_rows(std::ptr::null(), 4, 3, "the mesh") }.unwrap_err();
        assert_eq!(
            wrong.status,
            weft_status::WEFT_ERR_INVALID_ARGUMENT,
            "count before NULL"
        );
    }
}
