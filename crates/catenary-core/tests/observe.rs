//! `observe_contact_point` (what the FMU and the C API read each period) writes the same values as
//! the full `observe` for everything but the droppers, in both frames.

use catenary_core::run::build;
use catenary_core::scenario::builtin;
use catenary_core::simulation::Observation;
use catenary_core::Scenario;

#[test]
fn the_contact_point_observation_is_the_full_one_without_droppers() {
    for name in ["en50318-2002-moving", "en50318-2002", "paper-nonlinear"] {
        let s = Scenario::from_toml_with_overrides(
            builtin::text(name).unwrap(),
            &[("integrator.duration".to_string(), "0.2".to_string())],
        )
        .unwrap();
        let mut sim = build(&s).unwrap();
        let (mut full, mut point) =
            (Observation::with_widths(sim.output_widths()), Observation::with_widths(sim.output_widths()));
        for _ in 0..150 {
            sim.step().unwrap();
        }
        sim.observe(&mut full);
        sim.observe_contact_point(&mut point);
        // The droppers are the full observation's alone.
        point.dropper_force.clone_from(&full.dropper_force);
        point.dropper_slack.clone_from(&full.dropper_slack);
        point.dropper_position.clone_from(&full.dropper_position);
        assert_eq!(format!("{point:?}"), format!("{full:?}"), "{name}");
    }
}
