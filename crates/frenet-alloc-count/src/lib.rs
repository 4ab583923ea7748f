//! A counting global allocator: [`CountingAlloc`] wraps [`std::alloc::System`] and counts every
//! allocation (alloc, alloc_zeroed, realloc) per thread and globally. Install it in a binary or
//! a test crate with
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOC: frenet_alloc_count::CountingAlloc = frenet_alloc_count::CountingAlloc;
//! ```
//!
//! and read [`thread_allocations`] before and after the code under test. [`is_installed`] tells
//! whether the counter is live (it is not when another allocator is the global one), so a caller
//! never reports "0 allocations" from a counter that cannot count.

// Implementing `GlobalAlloc` is `unsafe` by definition (its methods are `unsafe fn` and the trait
// is an `unsafe trait`). Everything here forwards to `System` unchanged; the only addition is
// counting with a const-initialised thread-local `Cell` and relaxed atomics, neither of which
// allocates. The workspace denies `unsafe_code`; this crate is the one exception.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

/// The counting allocator (a zero-sized wrapper around [`System`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingAlloc;

static GLOBAL_ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    // `const` initialisation: no lazy init, so reading it inside the allocator cannot allocate.
    static THREAD_ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

#[inline]
fn count() {
    GLOBAL_ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    // During thread teardown the thread-local may be gone: then only the global count moves.
    let _ = THREAD_ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards its arguments unchanged to `System`, which upholds the
// `GlobalAlloc` contract; counting has no effect on the memory returned.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// Allocations (including reallocations) made by the calling thread so far.
pub fn thread_allocations() -> u64 {
    THREAD_ALLOCATIONS.try_with(Cell::get).unwrap_or(0)
}

/// Allocations (including reallocations) made by all threads so far.
pub fn global_allocations() -> u64 {
    GLOBAL_ALLOCATIONS.load(Ordering::Relaxed)
}

/// Whether [`CountingAlloc`] is the global allocator of this process (checked by making one
/// allocation and watching the counter).
pub fn is_installed() -> bool {
    let before = thread_allocations();
    let b = std::hint::black_box(Box::new(0_u64));
    drop(b);
    thread_allocations() > before
}
