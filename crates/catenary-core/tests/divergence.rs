//! Physical divergence detection (src/divergence.rs): runs that leave what a catenary can do are
//! reported as blow-up with step and time, by bounds derived from the scenario, and a bound is
//! crossed at exactly the step where the recorded outputs (observe, independent of the check)
//! first exceed it.

mod common;
use catenary_core::run::build;
use catenary_core::simulation::Observation;
use catenary_core::StepError;
use common::scenarios::paper;

#[test]
fn a_wire_lifted_beyond_the_encumbrance_is_a_blow_up() {
    // 20 kN on the paper catenary (support stiffness about 4 kN/m): metres of uplift, below the
    // 10 m numerical limit but far beyond the 1 m encumbrance.
    for name in ["paper-linear", "paper-linear-resting"] {
        let s = paper(name, &[("load.force", "2.0e4"), ("integrator.duration", "2.0")]);
        let mut sim = build(&s).unwrap();
        let mut observation = Observation::with_widths(sim.output_widths());
        let mut highest: f64 = 0.0;
        let err = loop {
            match sim.step() {
                Ok(()) => {
                    sim.observe(&mut observation);
                    highest = highest.max(observation.contact_point_displacement.abs());
                }
                Err(e) => break e,
            }
            assert!(sim.step_index() < s.step_count(), "{name}: never reported");
        };
        let StepError::Diverged { step, time, reason } = &err else { panic!("{err}") };
        println!("{name}: {err}");
        assert!(reason.contains("catenary.encumbrance = 1 m"), "{reason}");
        assert!(*step > 1 && (time - *step as f64 * s.integrator.time_step).abs() < 1e-9);
        // The wire was still within the bound at the last accepted step, and well off its sag.
        assert!(highest <= 1.0 && highest > 0.1, "{name}: highest accepted contact-point uplift {highest} m");
    }
}

#[test]
fn the_force_bound_is_crossed_where_the_recorded_forces_cross_it() {
    // EN 50318 in the resting frame: dropper tensions and contact force peak near 2.3 F_ref. With
    // a factor of 2 the run must stop at the first step whose observed forces exceed 2 F_ref.
    let base = [("integrator.duration", "3.0")];
    let s = paper("en50318-2002", &base);
    let mut sim = build(&s).unwrap();
    let reference = {
        let r = catenary_core::resting::RestingSimulation::from_scenario(&s).unwrap();
        r.model().bounds().reference_force_n
    };
    let bound = 2.0 * reference;
    let mut observation = Observation::with_widths(sim.output_widths());
    let mut first_crossing = None;
    while sim.step_index() < s.step_count() {
        sim.step().expect("the default factor accepts the standard's run");
        sim.observe(&mut observation);
        let dropper = observation.dropper_force.iter().fold(0.0f64, |a, f| a.max(f.abs()));
        let contact = observation.contact_force.iter().fold(0.0f64, |a, f| a.max(f.abs()));
        if dropper.max(contact) > bound {
            first_crossing = Some(sim.step_index());
            break;
        }
    }
    let first_crossing = first_crossing.expect("the forces exceed 2 F_ref within 3 s");
    let s2 = paper("en50318-2002", &[base[0], ("integrator.divergence_force_factor", "2.0")]);
    let mut strict = build(&s2).unwrap();
    let err = loop {
        if let Err(e) = strict.step() {
            break e;
        }
    };
    let StepError::Diverged { step, reason, .. } = &err else { panic!("{err}") };
    println!("F_ref {reference:.2} N; {err}");
    assert_eq!(*step, first_crossing, "{reason}");
    assert!(reason.contains("integrator.divergence_force_factor"), "{reason}");
}
