//! Per-tick evaluation allocates nothing: a counting global allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use frenet_path::PathSpec;

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f`. Tests in this file run on one thread each, but the harness may
/// allocate concurrently; the single test below keeps the count clean.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCS.load(Ordering::SeqCst);
    f();
    ALLOCS.load(Ordering::SeqCst) - before
}

fn spec(text: &str) -> PathSpec {
    frenet_path::parse_path_toml(text, std::path::Path::new("alloc.toml")).unwrap()
}

#[test]
fn frame_profile_and_point_evaluation_allocate_nothing() {
    let helix = PathSpec::paper_helix().build().unwrap();
    let placed = spec("[path]\ntype = \"helix\"\na = 0.5\nb = 0.05\norigin = [0.1, 0, 0.2]\nrpy_deg = [10, 20, 30]\n[path.profile]\ntype = \"ramp\"\ns_dot = 0.25\nt_ramp = 2\n").build().unwrap();
    let formula = spec("[path]\ntype = \"formula\"\nx = \"r*cos(t)\"\ny = \"r*sin(t)\"\nz = \"0.05*t + 0.01*t^2\"\nt0 = 0\nt1 = 12\nparams = { r = 0.5 }\n").build().unwrap();
    let spline = spec("[path]\ntype = \"spline\"\nwaypoints = [[0.5, 0, 0], [0.35, 0.35, 0.05], [0, 0.5, 0.1], [-0.35, 0.35, 0.15], [-0.5, 0, 0.2], [-0.35, -0.35, 0.25]]\n[path.profile]\ntype = \"stop-at-end\"\ns_dot = 0.1\nt_ramp = 1\n").build().unwrap();
    let mut acc = 0.0;
    let n = allocations(|| {
        for i in 0..10_000 {
            let s = 1e-3 * i as f64;
            for p in [&helix, &placed, &formula, &spline] {
                let f = p.frame(s.min(p.domain().s_end));
                acc += f.kappa + f.tau + f.s_mat()[(0, 0)] + f.w()[(1, 0)];
                acc += p.point(s.min(p.domain().s_end)).r3.x;
                let prof = p.profile();
                acc += prof.s_dot(s) + prof.s_ddot(s) + prof.s_at(s);
            }
        }
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "evaluation allocated {n} times");
    // The counter works: building a path does allocate.
    assert!(allocations(|| drop(PathSpec::paper_helix().build().unwrap())) > 0);
}
