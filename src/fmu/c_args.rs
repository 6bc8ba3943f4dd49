//! Reading what a master passes through the C boundary, for both standards' front ends.

use std::ffi::{c_char, CStr};

/// Reads a C string argument; None for null or invalid UTF-8.
///
/// # Safety
/// `p` is null or a NUL-terminated string (FMI 2.0 section 2.1.2, FMI 3.0 section 2.2.2).
pub unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller's contract: a NUL-terminated string.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// The text of a contained panic.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}
