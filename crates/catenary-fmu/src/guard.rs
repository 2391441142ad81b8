//! The boundary every exported function passes: a Rust panic never crosses it, and an error
//! becomes the version's status with the message logged through the importer's logger.

use std::collections::BTreeSet;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, MutexGuard};

use crate::instance::Instance;
use crate::phase::{Failure, Severity};

/// The addresses of the instances alive now. Every call looks its instance up here before it
/// touches it, so a freed, double-freed or foreign pointer is an Error status, never a crash.
/// (A guard word inside the instance would have to be read from freed memory to be checked,
/// itself undefined behaviour; the set never dereferences a pointer it does not hold.) A lookup
/// takes an uncontended lock and allocates nothing; an insert (at instantiation) may.
static LIVE: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn live() -> MutexGuard<'static, BTreeSet<usize>> {
    // A panic while the lock was held cannot leave the set half-changed: keep using it.
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Whether `pointer` is an instance this library made and has not freed.
fn is_live(pointer: *mut std::ffi::c_void) -> bool {
    live().contains(&(pointer as usize))
}

/// How a call ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Ok,
    Error,
    /// A caught panic: the instance may be inconsistent, only freeing it is safe.
    Fatal,
}

/// The status code of `outcome`, the same in FMI 2.0 and 3.0 (OK 0, Warning 1, Discard 2,
/// Error 3, Fatal 4).
pub fn status(outcome: Outcome) -> i32 {
    match outcome {
        Outcome::Ok => 0,
        Outcome::Error => 3,
        Outcome::Fatal => 4,
    }
}

/// A C string argument as text ("" for NULL or text that is not UTF-8).
///
/// # Safety
/// `s` is NULL or a NUL-terminated string.
pub unsafe fn text<'a>(s: *const std::ffi::c_char) -> &'a str {
    if s.is_null() {
        ""
    } else {
        std::ffi::CStr::from_ptr(s).to_str().unwrap_or("")
    }
}

/// An instance made by `make` (boxed, as both versions hand it out), or NULL with the reason
/// logged through `log` (a panic too: it never crosses the boundary).
pub fn instantiate(
    what: &str,
    log: &crate::phase::Logger,
    make: impl FnOnce() -> Result<Instance, Failure>,
) -> *mut std::ffi::c_void {
    match catch_unwind(AssertUnwindSafe(make)) {
        Ok(Ok(instance)) => {
            let pointer = Box::into_raw(Box::new(instance)) as *mut std::ffi::c_void;
            live().insert(pointer as usize);
            pointer
        }
        Ok(Err(message)) => {
            log(Severity::Error, &format!("{what}: {message}"));
            std::ptr::null_mut()
        }
        Err(payload) => {
            log(Severity::Error, &format!("{what}: internal error: {}", panic_text(payload.as_ref())));
            std::ptr::null_mut()
        }
    }
}

/// Frees an instance made by [`instantiate`]; NULL, a pointer freed before and one this library
/// never made are ignored (FMI's free function has no status to report them with).
///
/// # Safety
/// `pointer` is anything; only a live instance is freed.
pub unsafe fn free(pointer: *mut std::ffi::c_void) {
    if live().remove(&(pointer as usize)) {
        let _ = catch_unwind(|| drop(Box::from_raw(pointer as *mut Instance)));
    }
}

/// The panic's text.
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".to_string())
}

/// Runs `body` on the instance behind `pointer` (NULL, freed or foreign: an Error nobody can be
/// told about, since the logger is the instance's).
///
/// # Safety
/// A live `pointer` is used by one thread at a time (FMI's rule); any other value is refused.
pub unsafe fn with_instance(
    pointer: *mut std::ffi::c_void,
    what: &str,
    body: impl FnOnce(&mut Instance) -> Result<(), Failure>,
) -> Outcome {
    if !is_live(pointer) {
        return Outcome::Error;
    }
    let Some(instance) = (pointer as *mut Instance).as_mut() else { return Outcome::Error };
    match catch_unwind(AssertUnwindSafe(|| body(instance))) {
        Ok(Ok(())) => Outcome::Ok,
        Ok(Err(message)) => {
            instance.log(Severity::Error, &format!("{what}: {message}"));
            Outcome::Error
        }
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                instance.log(Severity::Error, &format!("{what}: internal error (please report): {text}"))
            }));
            Outcome::Fatal
        }
    }
}

/// Writes the value of each of the `n_references` value references into `values` (`n_values`
/// of them, FMI 3.0's check; FMI 2.0 passes the same count), read with `get`.
///
/// # Safety
/// As [`with_instance`]; the arrays hold their counts of values.
pub unsafe fn get_values<T>(
    instance: *mut std::ffi::c_void,
    what: &str,
    (references, n_references): (*const u32, usize),
    (values, n_values): (*mut T, usize),
    get: impl Fn(&mut Instance, u32) -> Result<T, Failure>,
) -> Outcome {
    with_instance(instance, what, |i| {
        if n_values != n_references {
            return Err(format!("{n_values} values for {n_references} scalar variables"));
        }
        for (r, v) in slice(references, n_references)?.iter().zip(slice_mut(values, n_values)?) {
            *v = get(i, *r)?;
        }
        Ok(())
    })
}

/// Sets each of the `n_references` value references to its value in `values`, with `set`.
///
/// # Safety
/// As [`get_values`].
pub unsafe fn set_values<T: Copy>(
    instance: *mut std::ffi::c_void,
    what: &str,
    (references, n_references): (*const u32, usize),
    (values, n_values): (*const T, usize),
    set: impl Fn(&mut Instance, u32, T) -> Result<(), Failure>,
) -> Outcome {
    with_instance(instance, what, |i| {
        if n_values != n_references {
            return Err(format!("{n_values} values for {n_references} scalar variables"));
        }
        for (r, v) in slice(references, n_references)?.iter().zip(slice(values, n_values)?) {
            set(i, *r, *v)?;
        }
        Ok(())
    })
}

/// `n` values at `pointer` as a slice (empty for n = 0, whatever the pointer).
///
/// # Safety
/// `pointer` holds `n` readable values when n > 0.
pub unsafe fn slice<'a, T>(pointer: *const T, n: usize) -> Result<&'a [T], Failure> {
    if n == 0 {
        Ok(&[])
    } else if pointer.is_null() {
        Err("an array argument is NULL".to_string())
    } else {
        Ok(std::slice::from_raw_parts(pointer, n))
    }
}

/// `n` writable values at `pointer` as a slice.
///
/// # Safety
/// `pointer` holds `n` writable values when n > 0.
pub unsafe fn slice_mut<'a, T>(pointer: *mut T, n: usize) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        Ok(&mut [])
    } else if pointer.is_null() {
        Err("an array argument is NULL".to_string())
    } else {
        Ok(std::slice::from_raw_parts_mut(pointer, n))
    }
}

/// The FMU's resources directory from FMI 2.0's `fmuResourceLocation` URI (`file:///abs/path`,
/// `file:/abs/path` or `file://localhost/abs/path`, percent-encoded).
pub fn resource_path_from_uri(uri: &str) -> Result<std::path::PathBuf, Failure> {
    let rest = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))
        .ok_or_else(|| format!("fmuResourceLocation {uri:?} is not a file: URI"))?;
    let decoded = percent_encoding::percent_decode_str(rest)
        .decode_utf8()
        .map_err(|e| format!("fmuResourceLocation {uri:?} is not UTF-8 once decoded: {e}"))?;
    Ok(std::path::PathBuf::from(decoded.as_ref()))
}

#[cfg(test)]
mod tests {
    use super::resource_path_from_uri;

    #[test]
    fn resource_uris() {
        for uri in ["file:///tmp/a%20b/resources", "file:/tmp/a%20b/resources", "file://localhost/tmp/a%20b/resources"]
        {
            assert_eq!(resource_path_from_uri(uri).unwrap().to_str(), Some("/tmp/a b/resources"), "{uri}");
        }
        assert!(resource_path_from_uri("http://x/resources").is_err());
    }
}
