//! The FMU-state functions of both versions (fmi2GetFMUstate / fmi3GetFMUState and the rest):
//! the same operations on the same [`FmuState`], under two names and two status types.

use std::ffi::c_void;

use crate::guard::{slice, slice_mut, with_instance, Outcome};
use crate::instance::FmuState;

/// Stores `made` at `*out`, overwriting the state already there (FMI lets a tool reuse one).
unsafe fn store(out: *mut *mut c_void, made: FmuState) -> Result<(), String> {
    let out = out.as_mut().ok_or("the FMU state pointer is NULL")?;
    match (*out as *mut FmuState).as_mut() {
        Some(existing) => *existing = made,
        None => *out = Box::into_raw(Box::new(made)) as *mut c_void,
    }
    Ok(())
}

unsafe fn state<'a>(pointer: *mut c_void) -> Result<&'a FmuState, String> {
    (pointer as *const FmuState).as_ref().ok_or_else(|| "the FMU state is NULL".to_string())
}

/// # Safety
/// `instance` is NULL or this library's; `out` points to a state pointer (NULL or this library's).
pub unsafe fn get(instance: *mut c_void, out: *mut *mut c_void, what: &str) -> Outcome {
    with_instance(instance, what, |i| store(out, i.snapshot()?))
}

/// # Safety
/// As [`get`]; `s` is a state of this library.
pub unsafe fn set(instance: *mut c_void, s: *mut c_void, what: &str) -> Outcome {
    with_instance(instance, what, |i| i.restore(state(s)?))
}

/// # Safety
/// As [`get`].
pub unsafe fn free(instance: *mut c_void, s: *mut *mut c_void, what: &str) -> Outcome {
    with_instance(instance, what, |_| {
        if let Some(s) = s.as_mut() {
            if !s.is_null() {
                drop(Box::from_raw(*s as *mut FmuState));
            }
            *s = std::ptr::null_mut();
        }
        Ok(())
    })
}

/// # Safety
/// As [`set`]; `size` points to writable storage.
pub unsafe fn size(instance: *mut c_void, s: *mut c_void, size: *mut usize, what: &str) -> Outcome {
    with_instance(instance, what, |_| {
        *size.as_mut().ok_or("size is NULL")? = state(s)?.to_bytes().len();
        Ok(())
    })
}

/// # Safety
/// As [`set`]; `buffer` holds `length` writable bytes.
pub unsafe fn serialize(instance: *mut c_void, s: *mut c_void, buffer: *mut u8, length: usize, what: &str) -> Outcome {
    with_instance(instance, what, |_| {
        let bytes = state(s)?.to_bytes();
        if bytes.len() != length {
            return Err(format!("the state takes {} bytes, the buffer has {length}", bytes.len()));
        }
        slice_mut(buffer, length)?.copy_from_slice(&bytes);
        Ok(())
    })
}

/// # Safety
/// As [`get`]; `bytes` holds `length` readable bytes.
pub unsafe fn deserialize(
    instance: *mut c_void,
    bytes: *const u8,
    length: usize,
    out: *mut *mut c_void,
    what: &str,
) -> Outcome {
    with_instance(instance, what, |_| store(out, FmuState::from_bytes(slice(bytes, length)?)?))
}
