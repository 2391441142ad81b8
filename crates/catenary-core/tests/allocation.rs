//! The time-step loop allocates nothing: a counting global allocator around a run with slack
//! droppers switching (refactorisations included) and recording.

use catenary_core::run::Run;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

mod common;
use common::scenarios::short_paper;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_loop_does_not_allocate() {
    let s = short_paper("paper-nonlinear-resting", &[("load.force", "300.0")]);
    let mut run = Run::new(&s).unwrap();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    run.advance(u64::MAX).unwrap();
    let during = ALLOCATIONS.load(Ordering::SeqCst) - before;
    let stats = run.statistics();
    assert!(
        stats.active_set.switches > 0 && stats.active_set.factorizations > 1,
        "the run must switch droppers: {stats:?}"
    );
    assert_eq!(during, 0, "{during} allocations in {} steps", stats.steps);
}
