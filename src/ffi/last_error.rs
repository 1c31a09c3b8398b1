//! The thread-local message of the last failed call.

use std::cell::RefCell;
use std::ffi::{c_char, CString};

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// Records `message` as this thread's last error (interior NULs become '?').
pub(crate) fn set(message: &str) {
    let text = CString::new(message.replace('\0', "?")).unwrap_or_default();
    // `try_with` fails only while the thread is being torn down; then there is nobody to read it.
    let _ = LAST_ERROR.try_with(|slot| *slot.borrow_mut() = text);
}

/// This thread's last error message ("" when no call has failed on this thread).
pub(crate) fn get() -> *const c_char {
    LAST_ERROR
        .try_with(|slot| slot.borrow().as_ptr())
        .unwrap_or(c"".as_ptr())
}

/// The message of the most recent failed weft call on the calling thread, naming the
/// offending vertex or face when there is one; `""` if no call has failed on this thread.
/// Never NULL. Successful calls leave it unchanged. The string belongs to weft and stays
/// valid until the next failing weft call on the same thread (copy it to keep it).
#[no_mangle]
pub extern "C" fn weft_last_error_message() -> *const c_char {
    super::boundary::ffi_value(c"".as_ptr(), get)
}
