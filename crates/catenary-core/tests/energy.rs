//! Newmark against conservation and convergence laws on the semi-discrete tensioned beam.

mod common;
use catenary_core::integrate::{LinearNewmark, Newmark};
use catenary_core::linalg::BandedMatrix;
use common::*;
use nalgebra::DVector;

/// Pinned–pinned beam restricted to its free DOFs, as banded M and K.
fn free_system(elements: usize) -> (BandedMatrix, BandedMatrix, Vec<usize>, Beam) {
    let beam = Beam::new(&CONTACT_WIRE, 60.0, elements);
    let (mut m, mut k) = (beam.mass.clone(), beam.stiffness.clone());
    for d in beam.pinned_dofs() {
        m.constrain(d, 1.0);
        k.constrain(d, 1.0);
    }
    let free = beam.free_dofs();
    (m, k, free, beam)
}

/// Initial displacement: modes 1..3 with amplitudes 10, 5, 2.5 mm; returns (u0, modal data).
fn modal_initial_state(
    elements: usize,
) -> (BandedMatrix, BandedMatrix, Vec<f64>, Vec<f64>, nalgebra::DMatrix<f64>, Vec<usize>) {
    let (m, k, free, beam) = free_system(elements);
    let (lambda, phi) =
        generalized_eigen(&dense_submatrix(&beam.stiffness, &free), &dense_submatrix(&beam.mass, &free));
    let mut u0 = vec![0.0; m.dim()];
    for (mode, amp) in [(0, 0.01), (1, 0.005), (2, 0.0025)] {
        let scale = amp / phi.column(mode).amax();
        for (r, &d) in free.iter().enumerate() {
            u0[d] += scale * phi[(r, mode)];
        }
    }
    (m, k, u0, lambda, phi, free)
}

#[test]
fn undamped_average_acceleration_conserves_energy() {
    let (m, k, u0, ..) = modal_initial_state(40);
    let n = m.dim();
    let c = BandedMatrix::zeros(n, 3, 3);
    let zero = vec![0.0; n];
    let mut sim =
        LinearNewmark::new(Newmark::average_acceleration(), 2.5e-3, m, c, k, u0, zero.clone(), &zero).unwrap();
    let e0 = sim.energy();
    let mut worst = 0.0_f64;
    for _ in 0..10_000 {
        sim.step(&zero);
        worst = worst.max((sim.energy() - e0).abs() / e0);
    }
    // Exact in exact arithmetic; round-off of 1e4 steps of a ~1e3-conditioned solve stays far below 1e-10.
    assert!(worst < 1e-10, "relative energy drift {worst:e}");
    eprintln!("energy drift over 1e4 steps: {worst:e}");
}

#[test]
fn average_acceleration_converges_second_order_in_dt() {
    let (m, k, u0, lambda, phi, free) = modal_initial_state(40);
    let n = m.dim();
    let t_end = 0.5;
    // Exact semi-discrete solution: u(t) = sum_j phi_j cos(omega_j t) (phi_j^T M u0).
    let mass_free = dense_submatrix(&m, &free);
    let u0_free = DVector::from_iterator(free.len(), free.iter().map(|&d| u0[d]));
    let modal = phi.transpose() * &mass_free * &u0_free;
    let exact: DVector<f64> = (0..free.len())
        .fold(DVector::zeros(free.len()), |acc, j| acc + phi.column(j) * (modal[j] * (lambda[j].sqrt() * t_end).cos()));
    let steps = [200usize, 400, 800, 1600];
    let mut dts = vec![];
    let mut errors = vec![];
    for &s in &steps {
        let dt = t_end / s as f64;
        let zero = vec![0.0; n];
        let mut sim = LinearNewmark::new(
            Newmark::average_acceleration(),
            dt,
            m.clone(),
            BandedMatrix::zeros(n, 3, 3),
            k.clone(),
            u0.clone(),
            zero.clone(),
            &zero,
        )
        .unwrap();
        for _ in 0..s {
            sim.step(&zero);
        }
        let err: f64 = free.iter().enumerate().map(|(r, &d)| (sim.u[d] - exact[r]).powi(2)).sum::<f64>().sqrt();
        dts.push(dt);
        errors.push(err / exact.norm());
    }
    let slope = log_log_slope(&dts, &errors);
    eprintln!("Newmark dt convergence: slope {slope:.3}, errors {errors:?}");
    assert!((slope - 2.0).abs() < 0.1, "fitted order {slope}, errors {errors:?}");
}

#[test]
fn undamped_catenary_under_a_standing_force_conserves_energy() {
    use catenary_core::integrate::newmark::quadratic_form;
    use catenary_core::mesh::Wire;
    use catenary_core::resting::RestingSimulation;
    // The whole assembled catenary (both wires, two-sided droppers, masts, pinned ends), damping
    // off, 100 N standing at 75 m: E = v^T M v / 2 + u^T K u / 2 - F^T u is invariant.
    let s = common::scenarios::short_paper(
        "paper-linear-resting",
        &[
            ("catenary.carrier_wire.damping", "0.0"),
            ("catenary.contact_wire.damping", "0.0"),
            ("load.speed", "0.0"),
            ("load.start_position", "75.0"),
        ],
    );
    let mut sim = RestingSimulation::from_scenario(&s).unwrap();
    let m = sim.model().clone();
    let k = m.stiffness_with_droppers(&m.statics().dropper_slack);
    let mesh = m.mesh();
    let mut f = vec![0.0; m.dof_count()];
    mesh.displacement_at(mesh.locate(75.0), Wire::Contact).scatter_add(100.0, &mut f);
    let mass = m.structure().mass.clone();
    let energy = |u: &[f64], v: &[f64]| {
        0.5 * quadratic_form(&mass, v) + 0.5 * quadratic_form(&k, u) - f.iter().zip(u).map(|(a, b)| a * b).sum::<f64>()
    };
    let mut worst = 0.0_f64;
    let mut scale = 0.0_f64;
    let e0 = energy(sim.state().dynamics().displacement(), sim.state().dynamics().velocity());
    while !sim.finished() {
        sim.step().unwrap();
        let e = energy(sim.state().dynamics().displacement(), sim.state().dynamics().velocity());
        worst = worst.max((e - e0).abs());
        scale = scale.max(0.5 * quadratic_form(&mass, sim.state().dynamics().velocity()));
    }
    // Relative to the largest kinetic energy reached; round-off over 800 steps of ~4000 DOF.
    eprintln!("catenary energy drift {:e} of peak kinetic energy {scale:e} J", worst / scale);
    assert!(worst / scale < 1e-9, "drift {worst:e} J against {scale:e} J");
}
