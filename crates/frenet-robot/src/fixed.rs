//! Known loop lengths for the common arm sizes.
//!
//! The kernels are written once over slices of length n = [`crate::Model::nq`]. Called through
//! [`with_known_len`], n is a compile-time constant in the branches for 6 and 7 joints, so the
//! inlined kernel's loops have known trip counts: bounds checks fold away and short loops are
//! unrolled. Other sizes run the same code with a run-time n.

/// `f(n)`, with `n` a constant inside `f` when it is 6 or 7 (`f` must be `#[inline(always)]`).
#[inline(always)]
pub(crate) fn with_known_len<R>(n: usize, f: impl FnOnce(usize) -> R) -> R {
    match n {
        7 => f(7),
        6 => f(6),
        _ => f(n),
    }
}
