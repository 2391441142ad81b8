//! Pantograph–catenary contact: the coupled step satisfies both equations of motion, the contact
//! force is never a pull and is exactly `k_c max(0, penetration)` at the end of every step, the
//! small complementarity solver agrees with enumeration, loss of contact is detected, and a
//! pantograph bouncing on a rigid wire keeps its energy balance.

mod common;
use catenary_core::integrate::Newmark;
use catenary_core::pantograph::contact::solve_complementarity;
use catenary_core::pantograph::PantographModel;
use catenary_core::resting::RestingSimulation;
use catenary_core::scenario::PantographSpec;
use common::scenarios::paper;
use proptest::prelude::*;

/// The contact solver's fixed size.
const M: usize = catenary_core::pantograph::contact::MAX_CONTACTS;

/// The EN 50318 preset shortened to 4 spans (0.5 m elements), pantograph(s) from 120 m.
fn short_reference(extra: &[(&str, &str)]) -> catenary_core::Scenario {
    let mut o = vec![
        ("catenary.spans", "4"),
        ("mesh.target_element_length", "0.5"),
        ("load.start_position", "120.0"),
        ("load.speed", "60.0"),
        ("integrator.duration", "0.4"),
    ];
    o.extend_from_slice(extra);
    paper("en50318-2002", &o)
}

/// Contact force minus `k_c max(0, penetration)` of every pantograph at the current state (N).
fn complementarity_errors(sim: &RestingSimulation) -> Vec<(f64, f64)> {
    let pantographs = sim.state().dynamics().pantographs();
    let model = sim.model().pantograph().unwrap();
    (0..pantographs.len())
        .map(|j| {
            let p = &pantographs[j];
            let (g, static_height) = sim.contact_point(j);
            let wire = static_height + g.dot(sim.state().dynamics().displacement());
            let expected = model.contact_stiffness() * p.penetration(wire).max(0.0);
            (p.contact_force(), p.contact_force() - expected)
        })
        .collect()
}

/// With plain Newmark and linear droppers the end-of-step state satisfies, to round-off,
/// `M a + C v + K u = sum_j g_j F_j` for the catenary and `M_p a_p + C_p v_p + K_p y = e_head (F_u - F)`
/// for each chain: the Schur-complement solve is the monolithic coupled solve.
#[test]
fn coupled_step_satisfies_both_equations_of_motion() {
    let s = short_reference(&[
        ("catenary.droppers.kind", "\"two_sided\""),
        ("integrator.scheme", "\"average_acceleration\""),
        ("integrator.spectral_radius", ""),
        ("pantograph.count", "2"),
        ("pantograph.spacing", "45.0"),
    ]);
    let mut sim = RestingSimulation::from_scenario(&s).unwrap();
    let n = sim.model().dof_count();
    let mut worst_catenary = 0.0_f64;
    let mut worst_chain = 0.0_f64;
    for _ in 0..600 {
        sim.step().unwrap();
        let st = sim.state().dynamics();
        let m = sim.model();
        let k = m.stiffness_with_droppers(sim.state().dropper_slack());
        let mut r = vec![0.0; n];
        m.structure().mass.mul_vec_scaled_add(1.0, st.acceleration(), 0.0, &mut r);
        m.structure().damping.mul_vec_scaled_add(1.0, st.velocity(), 1.0, &mut r);
        k.mul_vec_scaled_add(1.0, st.displacement(), 1.0, &mut r);
        let mut scale = 0.0_f64;
        for (j, p) in st.pantographs().iter().enumerate() {
            sim.contact_point(j).0.scatter_add(-p.contact_force(), &mut r);
            scale = scale.max(p.contact_force().abs());
        }
        m.structure().zero_constrained(&mut r);
        worst_catenary = worst_catenary.max(r.iter().fold(0.0_f64, |a, x| a.max(x.abs())) / scale);
        for p in st.pantographs() {
            let pm = m.pantograph().unwrap();
            let mut q = vec![0.0; pm.stage_count()];
            pm.mass().mul_vec_scaled_add(1.0, p.acceleration(), 0.0, &mut q);
            pm.damping().mul_vec_scaled_add(1.0, p.velocity(), 1.0, &mut q);
            pm.stiffness().mul_vec_scaled_add(1.0, p.displacement(), 1.0, &mut q);
            q[0] -= pm.uplift() - p.contact_force();
            worst_chain = worst_chain.max(q.iter().fold(0.0_f64, |a, x| a.max(x.abs())) / pm.uplift());
        }
    }
    println!("largest relative residual: catenary {worst_catenary:.2e}, pantograph chains {worst_chain:.2e}");
    // Measured 4e-14 and 7e-16: round-off of the banded sweeps (entries up to ~1e9 N/m against
    // forces of ~1e2 N). The bounds leave three decades for other machines' rounding, and a wrong
    // coupling term (a missing weight, a sign) shows at 1e-3 or more.
    assert!(worst_catenary < 1e-10, "catenary residual {worst_catenary:e}");
    assert!(worst_chain < 1e-12, "chain residual {worst_chain:e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: proptest::test_runner::RngSeed::Fixed(23), ..ProptestConfig::default() })]
    /// Random speeds, uplifts, contact stiffnesses and pantograph counts (one-sided droppers,
    /// generalized-alpha): the contact force is never negative, and equals `k_c max(0, d)` at the end
    /// of every step to 1e-6 of the uplift (round-off of the influence solves).
    #[test]
    fn contact_spring_never_pulls_and_is_complementary(
        speed in 20.0f64..85.0, uplift in 5.0f64..250.0, stiffness in 1.0e4f64..2.0e5, count in 1usize..=3,
    ) {
        let s = short_reference(&[
            ("load.speed", &speed.to_string()),
            ("pantograph.static_uplift_force", &uplift.to_string()),
            ("pantograph.contact_stiffness", &stiffness.to_string()),
            ("pantograph.count", &count.to_string()),
            ("pantograph.spacing", "40.0"),
            ("integrator.duration", "0.6"),
        ]);
        let mut sim = RestingSimulation::from_scenario(&s).unwrap();
        let mut lost = 0usize;
        while !sim.finished() {
            sim.step().unwrap();
            for (force, error) in complementarity_errors(&sim) {
                prop_assert!(force >= 0.0, "pull {} N at step {}", force, sim.state().dynamics().step());
                prop_assert!(error.abs() <= 1e-6 * uplift, "F - kc max(0, d) = {} N at step {}", error, sim.state().dynamics().step());
                lost += (force == 0.0) as usize;
            }
        }
        // Informative: low uplifts at high speed lose contact; the property holds either way.
        let _ = lost;
    }
}

/// A pantograph with a very low uplift (5 N) at 300 km/h loses contact on part of the run, and the
/// run stays finite: contact is regained after each loss.
#[test]
fn low_uplift_at_high_speed_loses_and_regains_contact() {
    let s = short_reference(&[
        ("load.speed", "83.3333"),
        ("pantograph.static_uplift_force", "5.0"),
        ("integrator.duration", "1.3"),
    ]);
    let mut sim = RestingSimulation::from_scenario(&s).unwrap();
    let (mut steps, mut lost, mut regained) = (0usize, 0usize, 0usize);
    let mut was_lost = false;
    while !sim.finished() {
        sim.step().unwrap();
        let f = sim.state().dynamics().pantographs()[0].contact_force();
        steps += 1;
        if f == 0.0 {
            lost += 1;
        } else if was_lost {
            regained += 1;
        }
        was_lost = f == 0.0;
    }
    let share = 100.0 * lost as f64 / steps as f64;
    println!("loss of contact: {share:.1} % of {steps} steps, {regained} re-contacts");
    assert!(share > 1.0 && share < 99.0, "loss share {share} %");
    assert!(regained >= 1);
}

/// The small complementarity problem against brute-force enumeration of all 2^n active sets.
fn enumerate(n: usize, h: &[[f64; M]; M], b: &[f64; M]) -> [f64; M] {
    for mask in 0..(1u32 << n) {
        let mut f = [0.0; M];
        // Solve H_SS F_S = b_S with nalgebra.
        let idx: Vec<usize> = (0..n).filter(|j| mask & (1 << j) != 0).collect();
        if !idx.is_empty() {
            let a = nalgebra::DMatrix::from_fn(idx.len(), idx.len(), |r, c| h[idx[r]][idx[c]]);
            let rhs = nalgebra::DVector::from_fn(idx.len(), |r, _| b[idx[r]]);
            let x = a.lu().solve(&rhs).unwrap();
            for (r, &j) in idx.iter().enumerate() {
                f[j] = x[r];
            }
        }
        let feasible = (0..n).all(|j| {
            let gap: f64 = (0..n).map(|k| h[j][k] * f[k]).sum::<f64>() - b[j];
            if mask & (1 << j) != 0 {
                f[j] >= -1e-12
            } else {
                gap >= -1e-12
            }
        });
        if feasible {
            return f;
        }
    }
    panic!("no solution: H is not a P-matrix");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, rng_seed: proptest::test_runner::RngSeed::Fixed(5), ..ProptestConfig::default() })]
    #[test]
    fn complementarity_solver_matches_enumeration(
        n in 1usize..=8, entries in proptest::collection::vec(-1.0f64..1.0, 64), rhs in proptest::collection::vec(-1.0f64..1.0, 8),
    ) {
        // H = L L^T + 0.1 I: symmetric positive definite, like the contact compliance matrix.
        let mut h = [[0.0; M]; M];
        for i in 0..n { for j in 0..n {
            h[i][j] = (0..n).map(|k| entries[i * 8 + k] * entries[j * 8 + k]).sum::<f64>() + if i == j { 0.1 } else { 0.0 };
        }}
        let mut b = [0.0; M];
        b[..n].copy_from_slice(&rhs[..n]);
        let mut f = [0.0; M];
        solve_complementarity(n, &h, &b, &mut f);
        let expected = enumerate(n, &h, &b);
        for j in 0..n {
            prop_assert!((f[j] - expected[j]).abs() < 1e-9, "F[{}] = {} vs {}", j, f[j], expected[j]);
        }
    }
}

fn reference_pantograph(damped: bool) -> PantographSpec {
    let text = catenary_core::scenario::builtin::text("en50318-2002").unwrap();
    let mut p = catenary_core::Scenario::from_toml(text).unwrap().pantograph.unwrap();
    if !damped {
        for stage in &mut p.stages {
            stage.damping = 0.0;
        }
    }
    p
}

/// Energy of a pantograph bouncing on a rigid wire (average acceleration, which conserves the
/// discrete energy of linear systems): `E = T + 1/2 y^T K y + 1/2 k_c max(0, d)^2 - F_u y_head` obeys
/// `E(t) - E(0) = -int v^T C v dt`. The head starts at 1 m/s downwards, leaves the wire and lands
/// again several times. The only error is at the contact switches, inside a step; it shrinks with dt.
#[test]
fn bouncing_pantograph_energy_balance() {
    let mut errors = Vec::new();
    for &dt in &[1e-4, 2.5e-5] {
        for damped in [false, true] {
            let spec = reference_pantograph(damped);
            let scheme = Newmark::average_acceleration();
            let model = PantographModel::build(&spec, &scheme, dt, 0.0).unwrap();
            let mut p = model.at_rest(0.0).with_head_velocity(-1.0);
            let energy = |p: &catenary_core::pantograph::PantographState| {
                let d = p.penetration(0.0).max(0.0);
                p.kinetic_energy(&model) + p.strain_energy(&model) + 0.5 * model.contact_stiffness() * d * d
                    - model.uplift() * p.head_displacement()
            };
            let e0 = energy(&p);
            let (mut dissipated, mut power_old) = (0.0, p.damping_power(&model));
            let (mut landings, mut in_contact) = (0, true);
            for _ in 0..(2.0 / dt) as usize {
                p.step_on_rigid_wire(&model, &scheme, dt, 0.0);
                let power = p.damping_power(&model);
                dissipated += 0.5 * dt * (power + power_old); // trapezoid, as the scheme integrates
                power_old = power;
                let touching = p.contact_force() > 0.0;
                landings += (touching && !in_contact) as usize;
                in_contact = touching;
            }
            let balance = (energy(&p) - e0 + dissipated).abs() / e0.abs().max(dissipated);
            println!("dt {dt:e} damped {damped}: {landings} landings, dissipated {dissipated:.4} J, balance error {balance:.2e}");
            assert!(landings >= 2, "the head must land again");
            errors.push(balance);
        }
    }
    // Switches inside a step cost O(dt) of the contact energy each. Measured 2.6e-5 / 1.4e-4 at
    // dt = 1e-4 s (undamped / damped) and 1.9e-6 / 3.4e-5 at 2.5e-5 s; bound 1e-3 (a damper or contact
    // term integrated inconsistently with the scheme shows at 1e-2 or more), and the error must fall
    // with dt.
    for e in &errors {
        assert!(*e < 1e-3, "energy balance error {e:e}");
    }
    assert!(errors[2] < errors[0] && errors[3] < errors[1], "the error must fall with dt: {errors:?}");
}
