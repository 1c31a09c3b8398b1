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
            let worker = rayon::current_thread_index().is_some();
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

/// Writes `len` values from `values` to the output buffer at `ptr` through raw pointer
/// writes (the buffer may be uninitialised, so no reference to it is ever formed).
///
/// # Safety
/// `ptr` is NULL or points to `len` writable `T`s not accessed elsewhere meanwhile.
pub unsafe fn write_array<T: Copy>(
    ptr: *mut T,
    len: usize,
    what: &str,
    values: impl IntoIterator<Item = T>,
) -> Result<(), Failure> {
    check_array(ptr, len, what)?;
    for (i, value) in values.into_iter().take(len).enumerate() {
        // SAFETY: i < len; non-null, aligned, in bounds by the caller's contract.
        unsafe { ptr.add(i).write(value) };
    }
    Ok(())
}

/// `WEFT_ERR_BUFFER_TOO_SMALL` unless `capacity >= needed`; the message says what is needed.
pub fn check_capacity(
    capacity: usize,
    needed: usize,
    what: &str,
    unit: &str,
) -> Result<(), Failure> {
    if capacity < needed {
        return Err(Failure::new(
            weft_status::WEFT_ERR_BUFFER_TOO_SMALL,
            format!("buffer `{what}` holds {capacity} {unit}, {needed} are needed"),
        ));
    }
    Ok(())
}

/// `vertex_count` rows of u v read from a flat `vertex_count x 2` C array (NULL and overflow
/// refused, naming the argument).
///
/// # Safety
/// `uv` is NULL or points to `2 * vertex_count` readable doubles.
pub unsafe fn uv_rows(uv: *const f64, vertex_count: usize) -> Result<Vec<[f64; 2]>, Failure> {
    let len = vertex_count
        .checked_mul(2)
        .ok_or_else(|| Failure::invalid("vertex_count is too large"))?;
    // SAFETY: `slice` checks for NULL; the caller promises `len` readable doubles.
    let uv = unsafe { slice(uv, len, "uv") }?;
    Ok(uv.chunks_exact(2).map(|r| [r[0], r[1]]).collect())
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
        use rayon::prelude::*;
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
        let e = check_capacity(3, 5, "uv_out", "vertices").unwrap_err();
        assert_eq!(e.status, weft_status::WEFT_ERR_BUFFER_TOO_SMALL);
        assert!(e.message.contains('5'));
    }
}
