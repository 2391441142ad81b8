//! The time-step loop allocates nothing: a counting global allocator around a run with slack
//! droppers switching (refactorisations included) and recording.

use catenary_core::run::Run;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod common;
use common::scenarios::short_paper;

struct Counting;

thread_local! {
    // Per thread: the test harness runs tests in parallel, and another test's setup must not count.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn assert_no_allocation(s: &catenary_core::Scenario) {
    let mut run = Run::new(s).unwrap();
    let before = allocations();
    run.advance(u64::MAX).unwrap();
    let during = allocations() - before;
    let stats = run.statistics();
    assert!(
        stats.active_set.switches > 0 && stats.active_set.factorizations > 1,
        "the run must switch droppers: {stats:?}"
    );
    assert_eq!(during, 0, "{during} allocations in {} steps", stats.steps);
}

#[test]
fn moving_frame_step_loop_does_not_allocate() {
    // Supports enter and leave, droppers slacken: every path of the moving step runs.
    assert_no_allocation(&common::scenarios::paper(
        "paper-nonlinear",
        &[("integrator.duration", "3.0"), ("load.force", "300.0")],
    ));
}

#[test]
fn resting_frame_step_loop_does_not_allocate() {
    // Slack droppers switching (refactorisations included) and recording.
    assert_no_allocation(&short_paper("paper-nonlinear-resting", &[("load.force", "300.0")]));
}
