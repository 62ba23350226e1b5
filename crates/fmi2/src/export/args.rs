//! Checks of the pointer arguments of the C functions: C arrays become slices
//! only after their NULL check, C strings only after NULL and UTF-8 checks. A
//! count of 0 never touches its pointer (the standard allows NULL then).
//!
//! What no check can see: an array shorter than its announced count (`nvr`
//! larger than the caller's array). That is the caller's promise in C; no FMU
//! can detect a broken one.

use std::ffi::CStr;

use crate::types::fmi2String;

/// Turns a possibly-NULL C array into a slice; `n == 0` is always an empty slice.
///
/// # Safety
/// When non-NULL, `p` must point to `n` valid elements for the duration of the call.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL but {n} values were announced"));
    }
    // SAFETY: non-NULL and, by the caller's contract, valid for n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable counterpart of [`slice`].
///
/// # Safety
/// When non-NULL, `p` must point to `n` writable elements for the duration of the call.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL but {n} values were announced"));
    }
    // SAFETY: non-NULL and, by the caller's contract, valid and writable for n elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// Reads a C string argument that must not be NULL.
///
/// # Safety
/// When non-NULL, `s` must point to a NUL-terminated string.
pub(crate) unsafe fn c_str<'a>(s: fmi2String, what: &str) -> Result<&'a str, String> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(s) }.to_str().map_err(|_| format!("{what} is not valid UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_arrays_are_refused_unless_empty() {
        // SAFETY (this test): NULL pointers with any count are what is checked;
        // non-NULL ones point to arrays of the stated length.
        unsafe {
            assert!(slice::<u32>(std::ptr::null(), 0, "x").unwrap().is_empty());
            let e = slice::<u32>(std::ptr::null(), 3, "the value array").unwrap_err();
            assert_eq!(e, "the value array is NULL but 3 values were announced");
            assert!(slice_mut::<f64>(std::ptr::null_mut(), 0, "x").unwrap().is_empty());
            assert!(slice_mut::<f64>(std::ptr::null_mut(), 1, "x").is_err());
            let a = [1u32, 2];
            assert_eq!(slice(a.as_ptr(), 2, "x").unwrap(), &[1, 2]);
        }
    }

    #[test]
    fn c_strings() {
        // SAFETY (this test): NULL or NUL-terminated literals.
        unsafe {
            assert_eq!(c_str(c"abc".as_ptr(), "name").unwrap(), "abc");
            assert_eq!(c_str(std::ptr::null(), "instanceName").unwrap_err(), "instanceName is NULL");
            assert_eq!(c_str(c"\xff".as_ptr(), "fmuGUID").unwrap_err(), "fmuGUID is not valid UTF-8");
        }
    }
}
