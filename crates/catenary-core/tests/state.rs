//! A simulation's carried state is one value: a snapshot restored into the same or a fresh
//! simulation continues bit for bit as the uninterrupted run; reset replays the run from t = 0;
//! the state survives its byte encoding exactly; a state of another model is refused by name.
//! Both frames, with one-sided droppers slackening and pantographs in unilateral contact, so
//! that every part of the state (dropper sets, the moving frame's dropper ring, the chains'
//! generalized-alpha histories, the search hints) is exercised.

use catenary_core::run::build;
use catenary_core::simulation::{Observation, Simulation};
use catenary_core::state::{State, StateError};
use catenary_core::Scenario;

mod common;
use common::scenarios::paper;

/// Resting frame: two pantographs pressing 300 N, droppers slacken under both.
fn resting(extra: &[(&str, &str)]) -> Scenario {
    common::scenarios::two_pantographs_pressing(extra)
}

/// Moving frame: the EN 50318 pantograph pressing 300 N, droppers slacken as they pass.
fn moving() -> Scenario {
    paper("en50318-2002-moving", &[("integrator.duration", "1.5"), ("pantograph.static_uplift_force", "300.0")])
}

/// Every output of `steps` further steps, as bits (NaN-safe exact comparison).
fn continue_for(sim: &mut dyn Simulation, steps: u64) -> Vec<u64> {
    let mut out = Observation::with_widths(sim.output_widths());
    let mut bits = Vec::new();
    for _ in 0..steps {
        sim.step().unwrap();
        sim.observe(&mut out);
        let scalars = [
            out.time,
            out.contact_point_displacement,
            out.contact_point_height,
            out.contact_point_velocity,
            out.contact_point_acceleration,
        ];
        let vectors = [
            &out.support_uplift,
            &out.dropper_force,
            &out.dropper_slack,
            &out.contact_force,
            &out.pantograph_head_displacement,
        ];
        bits.extend(scalars.iter().chain(vectors.into_iter().flatten()).map(|v| v.to_bits()));
    }
    bits
}

fn restored_runs_continue_bit_for_bit(s: &Scenario) {
    let half = s.step_count() / 2;
    let mut uninterrupted = build(s).unwrap();
    continue_for(uninterrupted.as_mut(), half);
    let snapshot = uninterrupted.snapshot();
    let switches_before = uninterrupted.active_set().switches;
    let reference = continue_for(uninterrupted.as_mut(), half);
    let reference_end = uninterrupted.snapshot();
    assert!(
        uninterrupted.active_set().switches > switches_before,
        "droppers must switch after the snapshot: {:?}",
        uninterrupted.active_set()
    );
    // Into a fresh simulation of the same scenario (its caches hold the initial set), and back
    // into the one that ran on (its caches hold the end's), through the byte encoding too.
    let decoded = State::from_bytes(&snapshot.to_bytes()).unwrap();
    assert_eq!(decoded, snapshot, "the byte encoding keeps every value");
    let mut fresh = build(s).unwrap();
    fresh.restore(&decoded).unwrap();
    assert_eq!(fresh.snapshot(), snapshot);
    assert_eq!(continue_for(fresh.as_mut(), half), reference, "fresh simulation, restored");
    assert_eq!(fresh.snapshot(), reference_end);
    uninterrupted.restore(&snapshot).unwrap();
    assert_eq!(continue_for(uninterrupted.as_mut(), half), reference, "same simulation, restored");
    assert_eq!(uninterrupted.snapshot(), reference_end);
}

#[test]
fn resting_frame_restored_run_continues_bit_for_bit() {
    restored_runs_continue_bit_for_bit(&resting(&[]));
}

#[test]
fn moving_frame_restored_run_continues_bit_for_bit() {
    restored_runs_continue_bit_for_bit(&moving());
}

#[test]
fn reset_replays_the_run_from_the_start() {
    for s in [resting(&[]), moving()] {
        let mut sim = build(&s).unwrap();
        let start = sim.snapshot();
        let first = continue_for(sim.as_mut(), 200);
        sim.reset();
        assert_eq!(sim.snapshot(), start, "{:?}: reset returns to the start", s.frame);
        assert_eq!(sim.step_index(), 0);
        assert_eq!(continue_for(sim.as_mut(), 200), first, "{:?}: the replay is the run", s.frame);
    }
}

#[test]
fn a_diverged_run_recovers_by_reset() {
    // A prescribed force far beyond the bounds makes the moving model diverge; reset brings it
    // back to the start, where it steps as a fresh one.
    let s = paper("paper-linear", &[("integrator.duration", "2.0")]);
    let mut sim = build(&s).unwrap();
    let clean = continue_for(sim.as_mut(), 50);
    sim.reset();
    sim.set_contact_force(1e9);
    let failed = (0..400).find_map(|_| sim.step().err());
    assert!(failed.is_some(), "a 1e9 N force must be detected as blow-up");
    sim.reset();
    assert_eq!(continue_for(sim.as_mut(), 50), clean);
}

#[test]
fn a_state_of_another_model_is_refused_by_name() {
    let resting_sim = build(&resting(&[])).unwrap();
    let mut moving_sim = build(&moving()).unwrap();
    let err = moving_sim.restore(&resting_sim.snapshot()).unwrap_err();
    assert!(matches!(err, StateError::Frame { .. }), "{err}");
    assert!(err.to_string().contains("Resting-frame state"), "{err}");
    let mut longer = build(&resting(&[("catenary.spans", "5")])).unwrap();
    let err = longer.restore(&resting_sim.snapshot()).unwrap_err();
    assert!(matches!(err, StateError::Shape { what: "degrees of freedom", .. }), "{err}");
    let mut one_pantograph = build(&resting(&[("pantograph.count", "1")])).unwrap();
    let err = one_pantograph.restore(&resting_sim.snapshot()).unwrap_err();
    assert!(matches!(err, StateError::Shape { what: "pantographs", .. }), "{err}");
    // A refused state leaves the simulation as it was.
    assert_eq!(one_pantograph.step_index(), 0);
    one_pantograph.step().unwrap();
    for bytes in [&b"not a state"[..], &resting_sim.snapshot().to_bytes()[..20]] {
        assert!(matches!(State::from_bytes(bytes), Err(StateError::Decode(_))));
    }
}
