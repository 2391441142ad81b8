//! The time-step loop allocates nothing: a counting global allocator around a run with slack
//! droppers switching (refactorisations included) and recording.

use catenary_core::run::Run;

mod common;
use common::scenarios::short_paper;

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;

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

#[test]
fn pantograph_contact_step_loop_does_not_allocate() {
    // Two pantographs in unilateral contact (300 N: droppers slacken) in the resting
    // frame, and the moving-frame pantograph: the contact solve and the chains allocate nothing.
    let resting = common::scenarios::paper(
        "en50318-2002",
        &[
            ("catenary.spans", "4"),
            ("load.start_position", "120.0"),
            ("integrator.duration", "1.2"),
            ("pantograph.count", "2"),
            ("pantograph.spacing", "40.0"),
            ("pantograph.static_uplift_force", "300.0"),
            ("load.speed", "83.3"),
        ],
    );
    assert_no_allocation(&resting);
    assert_no_allocation(&common::scenarios::paper("en50318-2002-moving", &[("integrator.duration", "1.5")]));
}
