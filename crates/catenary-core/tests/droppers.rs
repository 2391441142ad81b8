//! One-sided droppers: never in compression, and every step ends with a consistent slack set;
//! bilinear droppers: a continuous law, the one-sided and linear droppers as its limits, and the
//! energy of an undamped line through their switching.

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
        let d = Dropper { elongation: SparseVector::EMPTY, stiffness, linear_static_force: static_force, static_force: static_force.max(0.0), compression_ratio: Some(0.0) };
        let slack = d.is_slack_at(e);
        prop_assert!(d.tension(e, slack) >= 0.0);
        prop_assert_eq!(slack, static_force + stiffness * e <= 0.0);
    }

    #[test]
    fn bilinear_law_is_continuous_and_stiffer_in_tension(static_force in 1.0f64..200.0, stiffness in 1e3f64..1e6, ratio in 0.0f64..1.0) {
        let d = Dropper { elongation: SparseVector::EMPTY, stiffness, linear_static_force: static_force, static_force, compression_ratio: Some(ratio) };
        // At the unstretched length (the switch) both branches give zero; around it, each branch
        // is its own spring about that point: kd above, r kd below.
        let switch = -static_force / stiffness;
        prop_assert!(d.tension(switch, false).abs() < 1e-9 * static_force && d.tension(switch, true).abs() < 1e-9 * static_force);
        let step = 1e-3;
        let below = d.tension(switch - step, d.is_slack_at(switch - step));
        let above = d.tension(switch + step, d.is_slack_at(switch + step));
        prop_assert!((above - stiffness * step).abs() < 1e-6 * stiffness * step);
        prop_assert!((below + ratio * stiffness * step).abs() < 1e-6 * stiffness * step + 1e-12);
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

/// A short one-sided line pressed hard (300 N standing at mid-span, droppers compress), with the
/// droppers given as `kind`, damping off, average acceleration at `dt` for 1 s.
fn pressed_line(kind: &[(&str, &str)], dt: f64) -> catenary_core::Scenario {
    let mut o = vec![
        ("catenary.carrier_wire.damping", "0.0".to_string()),
        ("catenary.contact_wire.damping", "0.0".to_string()),
        ("load.force", "300.0".to_string()),
        ("load.speed", "0.0".to_string()),
        ("load.start_position", "150.0".to_string()),
        ("integrator.time_step", dt.to_string()),
        ("integrator.duration", "1.0".to_string()),
    ];
    o.extend(kind.iter().map(|(k, v)| (*k, v.to_string())));
    let o: Vec<(&str, &str)> = o.iter().map(|(k, v)| (*k, v.as_str())).collect();
    short_paper("paper-nonlinear-resting", &o)
}

fn contact_history(s: &catenary_core::Scenario) -> Vec<f64> {
    let mut sim = catenary_core::run::build(s).unwrap();
    let steps = s.step_count();
    let mut observation = catenary_core::simulation::Observation::with_widths(sim.output_widths());
    let mut out = Vec::new();
    for _ in 0..steps {
        sim.step().unwrap();
        sim.observe(&mut observation);
        out.push(observation.contact_point_displacement);
    }
    out
}

#[test]
fn bilinear_droppers_have_the_one_sided_and_the_linear_as_limits() {
    let bilinear = |kc: &str| {
        pressed_line(
            &[("catenary.droppers.kind", "\"bilinear\""), ("catenary.droppers.compression_stiffness", kc)],
            0.0025,
        )
    };
    // k_c = 0 is the one-sided dropper: the same arithmetic, bit for bit.
    assert_eq!(contact_history(&bilinear("0.0")), contact_history(&pressed_line(&[], 0.0025)));
    // k_c = kd is the linear dropper: the same system, to round-off of the switch bookkeeping.
    let linear = contact_history(&pressed_line(&[("catenary.droppers.kind", "\"two_sided\"")], 0.0025));
    let scale = linear.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (a, b) in contact_history(&bilinear("2.0e5")).iter().zip(&linear) {
        assert!((a - b).abs() < 1e-9 * scale, "{a} vs {b}");
    }
    // The moving frame's travelling droppers: the same limit.
    let moving = |kind: &[(&str, &str)]| {
        let mut o = vec![("load.force", "300.0"), ("integrator.duration", "1.0")];
        o.extend_from_slice(kind);
        common::scenarios::paper("paper-nonlinear", &o)
    };
    let one_sided = contact_history(&moving(&[]));
    let as_bilinear =
        moving(&[("catenary.droppers.kind", "\"bilinear\""), ("catenary.droppers.compression_stiffness", "0.0")]);
    assert_eq!(contact_history(&as_bilinear), one_sided);
}

/// Energy of the undamped line about its static state: kinetic, the structure's and the
/// droppers' strain energy (each dropper's piecewise potential of its dynamic elongation), less
/// the work of the standing force. A bilinear law has a potential, so this is conserved but for
/// the integrator's error at the switches.
fn energy_drift(dt: f64, compression_stiffness: &str) -> (f64, usize) {
    use catenary_core::integrate::newmark::quadratic_form;
    use catenary_core::mesh::Wire;
    let s = pressed_line(
        &[
            ("catenary.droppers.kind", "\"bilinear\""),
            ("catenary.droppers.compression_stiffness", compression_stiffness),
        ],
        dt,
    );
    let mut sim = RestingSimulation::from_scenario(&s).unwrap();
    let m = sim.model().clone();
    let k = m.structure().stiffness.clone();
    let mass = m.structure().mass.clone();
    let mut f = vec![0.0; m.dof_count()];
    m.mesh().displacement_at(m.mesh().locate(150.0), Wire::Contact).scatter_add(300.0, &mut f);
    // U(e) = integral from 0 to e of (tension - T_s): taut kd e^2 / 2 about the static state; past
    // the switch e* = -F_lin / kd the compressed branch r (F_lin + kd e) - F_lin.
    let dropper_energy = |d: &Dropper, e: f64| {
        let (k, f_lin, r) = (d.stiffness, d.linear_static_force, d.compression_ratio.unwrap());
        let switch = -f_lin / k;
        if e >= switch {
            0.5 * k * e * e
        } else {
            let compressed = |x: f64| r * (f_lin * x + 0.5 * k * x * x) - f_lin * x;
            0.5 * k * switch * switch + compressed(e) - compressed(switch)
        }
    };
    let energy = |u: &[f64], v: &[f64]| {
        let droppers: f64 = m.droppers().iter().map(|d| dropper_energy(d, d.elongation.dot(u))).sum();
        0.5 * quadratic_form(&mass, v) + 0.5 * quadratic_form(&k, u) + droppers
            - f.iter().zip(u).map(|(a, b)| a * b).sum::<f64>()
    };
    assert!(m.droppers().iter().all(|d| d.linear_static_force > 0.0), "statically taut");
    let e0 = energy(sim.state().dynamics().displacement(), sim.state().dynamics().velocity());
    let (mut worst, mut scale, mut compressed) = (0.0_f64, 0.0_f64, 0);
    while !sim.finished() {
        sim.step().unwrap();
        let st = sim.state().dynamics();
        worst = worst.max((energy(st.displacement(), st.velocity()) - e0).abs());
        scale = scale.max(0.5 * quadratic_form(&mass, st.velocity()));
        compressed += sim.state().dropper_slack().iter().filter(|&&s| s).count();
    }
    (worst / scale, compressed)
}

#[test]
fn undamped_line_with_bilinear_droppers_keeps_its_energy_through_the_switches() {
    // Average acceleration conserves the energy of each linear branch exactly; only a switch
    // inside a step costs energy, a small error that does not fall steadily with dt here (seen:
    // 1.4e-4 at 2.5 ms, 4.5e-4 at 1.25 ms, which switches more often). Bound 2e-3 of the peak
    // kinetic energy at both steps: the one-sided law, whose switch is the largest jump in
    // stiffness, drifts 1.8e-3 to 4.7e-3; a compressed branch that forgot its force (tension
    // r (F_lin + kd e) replaced by 0 in the load) drifts 0.33 (checked by mutating the law).
    let (coarse, compressed) = energy_drift(0.0025, "5.0e4");
    let (fine, _) = energy_drift(0.00125, "5.0e4");
    let (one_sided, _) = energy_drift(0.0025, "0.0");
    eprintln!("energy drift of peak kinetic energy: {coarse:e} (dt 2.5 ms), {fine:e} (1.25 ms); {compressed} compressed dropper-steps; one-sided {one_sided:e}");
    assert!(compressed > 100, "the droppers must switch for the test to mean something");
    assert!(coarse < 2e-3 && fine < 2e-3, "drift {coarse:e}, {fine:e}");
    assert!(coarse < one_sided, "a softer switch costs less than a one-sided one");
}
