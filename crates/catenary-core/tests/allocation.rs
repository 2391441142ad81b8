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
    // Supports enter and leave, droppers slacken: every path of the moving step runs, on the
    // preset's coarse layers with their bare outer part and on Table I's uniform mesh.
    let o = [("integrator.duration", "3.0"), ("load.force", "300.0")];
    assert_no_allocation(&common::scenarios::paper("paper-nonlinear", &o));
    assert_no_allocation(&common::scenarios::paper("paper-nonlinear", &common::scenarios::on_table_i_ends(&o)));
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
    let resting = common::scenarios::two_pantographs_pressing(&[]);
    assert_no_allocation(&resting);
    assert_no_allocation(&common::scenarios::paper("en50318-2002-moving", &[("integrator.duration", "1.5")]));
    // Two moving-frame pantographs 200 m apart, and the same with the trailing one driven by a force.
    let two = [("integrator.duration", "1.0"), ("pantograph.count", "2"), ("pantograph.spacing", "200.0")];
    assert_no_allocation(&common::scenarios::paper("en50318-2002-moving", &two));
    let external = [two[0], two[1], two[2], ("pantograph.external", "1")];
    assert_no_allocation(&common::scenarios::paper("en50318-2002-moving", &external));
}

#[test]
fn the_55m_line_step_loop_does_not_allocate() {
    // Per-dropper stiffness (EA / length) and the droppers' own masses travelling with them.
    assert_no_allocation(&common::scenarios::paper("simple-55m-moving", &[("integrator.duration", "1.0")]));
}

#[test]
fn hard_spots_and_irregularities_travel_without_allocating() {
    // Hard spots entering, crossing and leaving the domain (inserted among the travelling masses),
    // a generated irregularity in the contact gap.
    let irregularity = "{ hard_spots = [{ position = -100.0, mass = 2.0 }, { position = 50.0, mass = 2.0 }, \
        { position = 120.0, mass = 3.0 }, { position = 250.0, mass = 1.0 }], spectrum = { wavelengths = [50.0, 2.0], \
        densities = [1e-5, 1e-5], seed = 4 } }";
    assert_no_allocation(&common::scenarios::paper(
        "en50318-2002-moving",
        &[("integrator.duration", "1.5"), ("catenary.irregularity", irregularity)],
    ));
}

#[test]
fn restore_and_reset_do_not_allocate() {
    // Both frames with pantographs and slack droppers: the snapshot allocates (it is a new
    // value), restoring it and resetting copy into the simulation's own buffers.
    for s in [
        short_paper("paper-nonlinear-resting", &[("load.force", "300.0")]),
        common::scenarios::paper("en50318-2002-moving", &[("integrator.duration", "0.5")]),
        common::scenarios::paper("en50318-2002", &[("catenary.spans", "4"), ("integrator.duration", "0.5")]),
    ] {
        let mut sim = catenary_core::run::build(&s).unwrap();
        for _ in 0..100 {
            sim.step().unwrap();
        }
        let snapshot = sim.snapshot();
        sim.step().unwrap();
        let before = allocations();
        sim.restore(&snapshot).unwrap();
        sim.reset();
        sim.restore(&snapshot).unwrap();
        let during = allocations() - before;
        assert_eq!(during, 0, "{during} allocations restoring and resetting a {:?}-frame run", s.frame);
        assert_eq!(sim.step_index(), 100);
    }
}

#[test]
fn a_line_of_differing_spans_travels_without_allocating() {
    // Supports entering from a line's list (differing spans, dropper layouts, a lowered support),
    // hard spots among them, on the whole line's statics.
    let line = "{ spans = [{}, {}, { length = 54.0, dropper_positions = [5.0, 10.5, 16.0, 21.5, 27.0, 32.5, 38.0, \
        43.5, 49.0] }, { contact_wire_height = -0.2, encumbrance = 0.9 }, { length = 66.0, dropper_positions = [5.0, \
        12.0, 19.0, 26.0, 33.0, 40.0, 47.0, 54.0, 61.0] }, {}, {}, {}] }";
    let spots = "{ hard_spots = [{ position = 130.0, mass = 2.0 }, { position = 250.0, mass = 2.0 }] }";
    assert_no_allocation(&common::scenarios::paper(
        "en50318-2002-moving",
        &[
            ("catenary.line", line),
            ("catenary.irregularity", spots),
            ("load.start_position", "115.0"),
            ("integrator.duration", "2.0"),
        ],
    ));
}

#[test]
fn a_stitched_line_refactors_without_allocating() {
    // Droppers on stitch wires switching under a pressing force: the bordered effective matrix is
    // copied and refactored in place (resting frame).
    assert_no_allocation(&common::scenarios::paper(
        "re330-stitched",
        &[
            ("catenary.spans", "4"),
            ("pantograph", ""),
            ("load.force", "400.0"),
            ("load.start_position", "40.0"),
            ("integrator.duration", "1.5"),
        ],
    ));
}

#[test]
fn stitch_wires_travel_without_allocating() {
    // Stitch wires entering (a slot cleared for each), their ties and droppers in the low-rank
    // step, droppers switching under a pressing force (moving frame).
    assert_no_allocation(&common::scenarios::paper(
        "re330-stitched-moving",
        &[("pantograph", ""), ("load.force", "400.0"), ("integrator.duration", "2.0")],
    ));
}

#[test]
fn far_field_ends_step_without_allocating() {
    // Their condensed stiffness looked up and interpolated at every step, supports entering at
    // full strength, on the periodic line (slack droppers) and on a line of differing spans.
    let far = ("moving_frame.end_condition", "\"far_field\"");
    assert_no_allocation(&common::scenarios::paper(
        "paper-nonlinear",
        &common::scenarios::on_table_i_ends(&[
            ("integrator.duration", "2.0"),
            ("load.force", "300.0"),
            ("moving_frame.interior_length", "60.0"),
            far,
        ]),
    ));
    assert_no_allocation(&common::scenarios::paper("simple-55m-moving", &[("integrator.duration", "1.0"), far]));
}

#[test]
fn graded_sponges_step_without_allocating() {
    // Long layers on coarse elements, their outer part bare: supports crossing the change of
    // element length and fading in after the bare part.
    assert_no_allocation(&common::scenarios::paper(
        "paper-nonlinear",
        &[
            ("integrator.duration", "2.0"),
            ("load.force", "300.0"),
            ("moving_frame.interior_length", "60.0"),
            ("moving_frame.sponge_length", "144.0"),
            ("moving_frame.sponge_element_length", "1.8"),
            ("moving_frame.bare_length", "60.0"),
            ("moving_frame.fade_length", "12.0"),
        ],
    ));
}
