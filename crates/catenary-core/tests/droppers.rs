//! One-sided droppers: never in compression, and every step ends with a consistent slack set.

mod common;
use catenary_core::dropper::Dropper;
use catenary_core::mesh::SparseVector;
use catenary_core::resting::RestingSimulation;
use catenary_core::simulation::Simulation as _;
use common::scenarios::short_paper;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
    #[test]
    fn one_sided_dropper_never_pushes(static_force in -200.0f64..200.0, stiffness in 1e3f64..1e6, e in -1e-2f64..1e-2) {
        let d = Dropper { elongation: SparseVector::EMPTY, stiffness, linear_static_force: static_force, static_force: static_force.max(0.0), one_sided: true };
        let slack = d.is_slack_at(e);
        prop_assert!(d.tension(e, slack) >= 0.0);
        prop_assert_eq!(slack, static_force + stiffness * e <= 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]
    /// Random strong loads on a short slack-dropper catenary: at the end of every step each dropper's
    /// state agrees with its elongation (slack exactly when the spring would push) and no recorded
    /// tension is negative.
    #[test]
    fn every_step_ends_with_a_consistent_slack_set(force in 150.0f64..400.0, speed in 20.0f64..80.0, start in 60.0f64..90.0) {
        let s = short_paper("paper-nonlinear-resting", &[
            ("load.force", &force.to_string()), ("load.speed", &speed.to_string()),
            ("load.start_position", &start.to_string()), ("integrator.duration", "1.0"),
        ]);
        let mut sim = RestingSimulation::from_scenario(&s).unwrap();
        let mut slack_seen = 0;
        while !sim.finished() {
            sim.step().unwrap();
            for (d, &slack) in sim.model().droppers().iter().zip(sim.state().dropper_slack()) {
                let e = d.elongation.dot(sim.state().dynamics().displacement());
                prop_assert_eq!(slack, d.is_slack_at(e), "step {}", sim.state().dynamics().step());
                prop_assert!(d.tension(e, slack) >= 0.0);
                slack_seen += slack as usize;
            }
        }
        prop_assert_eq!(sim.active_set().unsettled_steps, 0);
        // The loads are strong enough to slacken droppers: the property is exercised.
        prop_assert!(slack_seen > 0, "no dropper went slack");
    }
}
