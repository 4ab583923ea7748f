//! Every raw pointer from C becomes a reference or a slice here, and only here: checked for
//! NULL and alignment, slices against their explicit length. The callers' `# Safety` sections
//! state what C must guarantee beyond that (the memory is valid for the length given, not
//! freed or written by another thread during the call).

use std::ffi::{CStr, c_char};

use crate::status::{Error, FrenetStatus};

fn null(name: &str) -> Error {
    Error::new(FrenetStatus::ErrNull, format!("{name}: NULL"))
}

fn misaligned(name: &str) -> Error {
    Error::new(
        FrenetStatus::ErrNull,
        format!("{name}: not aligned for its type"),
    )
}

fn check<T>(p: *const T, name: &str) -> Result<(), Error> {
    if p.is_null() {
        return Err(null(name));
    }
    if !p.is_aligned() {
        return Err(misaligned(name));
    }
    Ok(())
}

fn check_len(name: &str, len: usize, expected: usize) -> Result<(), Error> {
    if len != expected {
        return Err(Error::new(
            FrenetStatus::ErrLength,
            format!(
                "{name}: length {len}, expected {expected} (the joint count or the width asked for)"
            ),
        ));
    }
    Ok(())
}

/// The handle behind `p`.
///
/// # Safety
/// `p` is NULL or points to a live `T` that nothing mutates during `'a`.
pub(crate) unsafe fn handle<'a, T>(p: *const T, name: &str) -> Result<&'a T, Error> {
    check(p, name)?;
    // SAFETY: non-NULL and aligned (checked); live and not mutated during 'a (the caller's
    // contract: a handle from the matching create, not yet destroyed, not used by another
    // thread during the call).
    Ok(unsafe { &*p })
}

/// The handle behind `p`, mutably.
///
/// # Safety
/// `p` is NULL or points to a live `T` that nothing else reads or writes during `'a`.
pub(crate) unsafe fn handle_mut<'a, T>(p: *mut T, name: &str) -> Result<&'a mut T, Error> {
    check(p, name)?;
    // SAFETY: non-NULL and aligned (checked); live and exclusive during 'a (the caller's
    // contract, as for `handle`).
    Ok(unsafe { &mut *p })
}

/// `len` values at `p`, which must be `expected` long.
///
/// # Safety
/// `p` is NULL or valid for reads of `len` values, not written during `'a`.
pub(crate) unsafe fn slice<'a>(
    p: *const f64,
    len: usize,
    expected: usize,
    name: &str,
) -> Result<&'a [f64], Error> {
    check(p, name)?;
    check_len(name, len, expected)?;
    // SAFETY: non-NULL and aligned (checked); `len` readable values not written during 'a
    // (the caller's contract); `len` f64 fit in isize since the caller's memory holds them.
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

/// `len` values at `p` to write, which must be `expected` long and overlap none of `inputs`.
///
/// # Safety
/// `p` is NULL or valid for reads and writes of `len` values, used by nothing else during `'a`
/// (the overlap with `inputs` is checked here).
pub(crate) unsafe fn slice_mut<'a>(
    p: *mut f64,
    len: usize,
    expected: usize,
    name: &str,
    inputs: &[(&[f64], &str)],
) -> Result<&'a mut [f64], Error> {
    check(p, name)?;
    check_len(name, len, expected)?;
    let (a, b) = (p as usize, p as usize + len * size_of::<f64>());
    for (s, other) in inputs {
        let (c, d) = (s.as_ptr() as usize, s.as_ptr() as usize + size_of_val(*s));
        if len > 0 && !s.is_empty() && a < d && c < b {
            return Err(Error::argument(format!(
                "{name} overlaps {other}: give the output its own array"
            )));
        }
    }
    // SAFETY: non-NULL and aligned (checked), disjoint from every input slice (checked);
    // `len` writable values used by nothing else during 'a (the caller's contract).
    Ok(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// Writes `v` to the output `p`.
///
/// # Safety
/// `p` is NULL or valid for a write of a `T`.
pub(crate) unsafe fn write<T>(p: *mut T, v: T, name: &str) -> Result<(), Error> {
    check(p, name)?;
    // SAFETY: non-NULL and aligned (checked), writable (the caller's contract); `write` does
    // not drop the old value, which may be uninitialised memory.
    unsafe { p.write(v) };
    Ok(())
}

/// The NUL-terminated UTF-8 text at `p`.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string, valid and unchanged during `'a`.
pub(crate) unsafe fn text<'a>(p: *const c_char, name: &str) -> Result<&'a str, Error> {
    if p.is_null() {
        return Err(null(name));
    }
    // SAFETY: non-NULL; NUL-terminated, valid and unchanged during 'a (the caller's contract).
    let c = unsafe { CStr::from_ptr(p) };
    c.to_str()
        .map_err(|_| Error::argument(format!("{name}: not UTF-8")))
}

/// Moves `v` to the heap and hands C the pointer (freed by [`free`]).
pub(crate) fn boxed<T>(v: T) -> *mut T {
    Box::into_raw(Box::new(v))
}

/// Frees a pointer made by [`boxed`]; NULL is a no-op.
///
/// # Safety
/// `p` is NULL or came from [`boxed`] for the same `T` and is not used afterwards.
pub(crate) unsafe fn free<T>(p: *mut T) {
    if !p.is_null() {
        // SAFETY: made by Box::into_raw for this T (the caller's contract), freed once.
        drop(unsafe { Box::from_raw(p) });
    }
}
