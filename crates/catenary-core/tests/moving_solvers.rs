//! The moving step's two linear-algebra paths, the low-rank correction of the constant two-wire
//! factorisation (the default) and the block LU refactored every step, solve the same equations:
//! their trajectories agree to round-off growth.

use catenary_core::moving::{MovingSimulation, MovingSolver};
use catenary_core::simulation::Simulation as _;
use catenary_core::Scenario;

mod common;

/// Runs `scenario` with `solver` and returns the final displacement and the contact-point
/// displacement history.
fn run(scenario: &Scenario, solver: MovingSolver) -> (Vec<f64>, Vec<f64>, u64) {
    let mut sim = MovingSimulation::from_scenario(scenario).unwrap();
    sim.set_solver(solver);
    let mut history = Vec::new();
    while !sim.finished() {
        sim.step().unwrap();
        history.push(sim.model().contact_point().dot(sim.state().dynamics().displacement()));
    }
    assert_eq!(sim.state().low_rank_fallbacks(), 0, "every step fits the low-rank band");
    (sim.state().dynamics().displacement().to_vec(), history, sim.active_set().switches)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs())) / max_abs(b)
}

/// Two-sided droppers (a linear system with travelling supports): the paths differ by the
/// round-off of different elimination orders, about 1e-15 per step, which the damped dynamics
/// do not amplify; 1e-10 over 1200 steps leaves room for that growth and fails on any term
/// missing from either path (a support's stiffness is a 1e-2 relative effect on the response).
#[test]
fn low_rank_and_refactor_agree_with_two_sided_droppers() {
    let s = common::scenarios::paper(
        "paper-linear",
        &[("integrator.duration", "3.0"), ("moving_frame.interior_length", "60.0")],
    );
    let (u_low, h_low, _) = run(&s, MovingSolver::LowRank);
    let (u_ref, h_ref, _) = run(&s, MovingSolver::Refactor);
    assert!(relative_difference(&u_low, &u_ref) < 1e-10, "{}", relative_difference(&u_low, &u_ref));
    assert!(relative_difference(&h_low, &h_ref) < 1e-10, "{}", relative_difference(&h_low, &h_ref));
}

/// One-sided droppers going slack (the active-set iteration refactors only the capacitance
/// matrix in the low-rank path), with clamp masses: same trajectories, same switches.
#[test]
fn low_rank_and_refactor_agree_with_slack_droppers_and_clamp_masses() {
    let s = common::scenarios::paper(
        "paper-nonlinear",
        &[
            ("integrator.duration", "2.0"),
            ("load.force", "300.0"),
            ("catenary.droppers.clamp_mass_contact", "0.2"),
            ("catenary.droppers.clamp_mass_carrier", "0.1"),
        ],
    );
    let (u_low, h_low, switches_low) = run(&s, MovingSolver::LowRank);
    let (u_ref, h_ref, switches_ref) = run(&s, MovingSolver::Refactor);
    assert!(switches_ref > 0, "the run must switch droppers");
    assert_eq!(switches_low, switches_ref);
    assert!(relative_difference(&h_low, &h_ref) < 1e-9, "{}", relative_difference(&h_low, &h_ref));
    assert!(relative_difference(&u_low, &u_ref) < 1e-9, "{}", relative_difference(&u_low, &u_ref));
}

/// The pantograph in unilateral contact (its influence through the low-rank solver's local
/// solve) with steady arms: the same contact force history.
#[test]
fn low_rank_and_refactor_agree_with_a_pantograph() {
    let s = common::scenarios::paper("en50318-2002-moving", &[("integrator.duration", "1.0")]);
    let force = |solver| {
        let mut sim = MovingSimulation::from_scenario(&s).unwrap();
        sim.set_solver(solver);
        let mut f = Vec::new();
        while !sim.finished() {
            sim.step().unwrap();
            f.push(catenary_core::simulation::Simulation::contact_force(&sim));
        }
        f
    };
    let (low, refactor) = (force(MovingSolver::LowRank), force(MovingSolver::Refactor));
    assert!(relative_difference(&low, &refactor) < 1e-9, "{}", relative_difference(&low, &refactor));
}
