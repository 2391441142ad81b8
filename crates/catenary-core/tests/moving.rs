//! The moving-frame model against the resting frame and closed forms.

mod common;
use catenary_core::element::beam::{beam_element, UniformDamping};
use catenary_core::moving::{MovingModel, MovingSimulation};
use catenary_core::simulation::Simulation;
use catenary_core::{Scenario, ScenarioError};
use common::scenarios::{on_table_i_ends, paper};

/// The paper case on Table I's domain ends (a uniform mesh: the tests below compare node by node).
fn moving(overrides: &[(&str, &str)]) -> Scenario {
    paper("paper-linear", &on_table_i_ends(overrides))
}

#[test]
fn at_zero_speed_the_moving_matrices_are_the_resting_ones() {
    let s = moving(&[
        ("load.speed", "0.0"),
        ("moving_frame.trailing_sponge_damping", "0.0"),
        ("moving_frame.leading_sponge_damping", "0.0"),
        ("moving_frame.interior_length", "30.0"),
    ]);
    let m = MovingModel::build(&s).unwrap();
    // Independent assembly of the resting-frame beam matrices on the same mesh.
    let n = m.dof_count();
    let mut mass = vec![0.0; n * n];
    let mut damp = vec![0.0; n * n];
    let mut stiff = vec![0.0; n * n];
    for (wire, spec) in [
        (catenary_core::mesh::Wire::Carrier, s.catenary.carrier_wire),
        (catenary_core::mesh::Wire::Contact, s.catenary.contact_wire),
    ] {
        let section = spec.beam_section();
        // The moving frame's mesh is uniform by construction: every element has the nominal
        // length (node differences at x ~ 600 m carry ~1e-13 relative rounding).
        let h = (m.mesh().end() - m.mesh().start()) / m.mesh().element_count() as f64;
        for e in 0..m.mesh().element_count() {
            let el = beam_element(&section, h, 0.0, &UniformDamping(spec.damping));
            let d = m.mesh().element_dofs(e, wire);
            for i in 0..4 {
                for j in 0..4 {
                    mass[d[i] * n + d[j]] += el.mass[i][j];
                    damp[d[i] * n + d[j]] += el.damping[i][j];
                    stiff[d[i] * n + d[j]] += el.stiffness[i][j];
                }
            }
        }
    }
    for (name, ours, reference) in [("M", &m.mass(), &mass), ("C", &m.damping(), &damp), ("K", &m.stiffness(), &stiff)]
    {
        let ours = ours.to_dense();
        for i in (0..n).filter(|i| !m.constrained().contains(i)) {
            for j in (0..n).filter(|j| !m.constrained().contains(j)) {
                // Same terms summed in the same order: exactly equal.
                assert_eq!(ours[i * n + j], reference[i * n + j], "{name}[{i}][{j}]");
            }
        }
    }
}

/// Pinned–pinned beam with tension T under an upward point load P at c (closed form, see analytic.rs).
fn closed_form(p: f64, c: f64, l: f64, x: f64, ei: f64, t: f64) -> f64 {
    let k = (t / ei).sqrt();
    let (a, b) = if x <= c { (x, l - c) } else { (l - x, c) };
    let ratio = (k * (a + b - l)).exp() * (1.0 - (-2.0 * k * b).exp()) * (1.0 - (-2.0 * k * a).exp())
        / (2.0 * (1.0 - (-2.0 * k * l).exp()));
    p / t * (a * b / l - ratio / k)
}

/// Steady contact-point deflection of bare wires (supports negligible) under 100 N at 60 m/s.
fn steady_deflection(variant: &str) -> f64 {
    let s = moving(&[
        ("catenary.droppers.stiffness", "1e-9"),
        ("catenary.masts.stiffness", "1e-9"),
        ("catenary.carrier_wire.damping", "0.0"),
        ("catenary.contact_wire.damping", "0.0"),
        ("load.gravity", "false"),
        ("moving_frame.interior_length", "1.0"),
        ("moving_frame.sponge_length", "20.0"),
        ("moving_frame.trailing_sponge_damping", "40.0"),
        ("moving_frame.trailing_sponge_exponent", "0.5"),
        ("moving_frame.leading_sponge_damping", "40.0"),
        ("moving_frame.leading_sponge_exponent", "0.5"),
        ("moving_frame.sponge_variant", &format!("\"{variant}\"")),
        ("moving_frame.end_condition", "\"pinned\""),
        ("integrator.duration", "12.0"),
    ]);
    let mut sim = MovingSimulation::from_scenario(&s).unwrap();
    while !sim.finished() {
        sim.step().unwrap();
    }
    let (w, v, _) = {
        let mut o = catenary_core::simulation::Observation::with_widths(sim.output_widths());
        sim.observe(&mut o);
        (o.contact_point_displacement, o.contact_point_velocity, 0.0)
    };
    assert!(v.abs() < 1e-6, "not settled: velocity {v} m/s");
    w
}

#[test]
fn steady_deflection_uses_the_reduced_tension_and_the_frame_sponge_leaves_it_alone() {
    // Moving frame at v: the steady state solves EI w'''' - (T - rhoA v^2) w'' = F delta: the
    // static closed form with the reduced tension T - rhoA v^2 (= 11155 N for the contact wire).
    let (ei, rho_a, t, v) = (150.0, 1.068, 15e3, 60.0);
    let length = 41.0;
    let exact = closed_form(100.0, length / 2.0, length, length / 2.0, ei, t - rho_a * v * v);
    let frame = steady_deflection("frame");
    // 0.3 m elements resolve the 0.12 m bending boundary layer only in part: 0.5 %.
    assert!((frame - exact).abs() / exact < 5e-3, "frame sponge: {frame} m vs closed form {exact} m");
    // The full tension would give 25 % less: the test tells the two apart.
    let full_tension = closed_form(100.0, length / 2.0, length, length / 2.0, ei, t);
    assert!((frame - full_tension).abs() / exact > 0.2);
    // A sponge on the material velocity adds -beta v w' and drags the steady deflection.
    let material = steady_deflection("material");
    eprintln!(
        "steady deflection: closed form {exact:.6} m, frame sponge {frame:.6} m, material sponge {material:.6} m"
    );
    assert!((material - exact).abs() / exact > 0.02, "material sponge {material} unexpectedly close to {exact}");
}

#[test]
fn speeds_at_or_above_the_wave_speed_are_rejected_and_70_percent_warned() {
    // Lowest wave speed: contact wire sqrt(15e3 / 1.068) = 118.51 m/s.
    let err = Scenario::from_toml_with_overrides(
        catenary_core::scenario::builtin::text("paper-linear").unwrap(),
        &[("load.speed".into(), "118.6".into())],
    )
    .unwrap_err();
    assert!(matches!(err, ScenarioError::OutOfRange { ref key, .. } if key == "load.speed"), "{err}");
    assert!(err.to_string().contains("118.51"), "{err}");
    let fast = moving(&[("load.speed", "90.0")]);
    assert!(fast.warnings().iter().any(|w| w.contains("70 %")), "{:?}", fast.warnings());
    assert!(moving(&[]).warnings().is_empty());
}

#[test]
fn compact_beam_products_equal_the_band_products() {
    use catenary_core::linalg::WireBand;
    let m = MovingModel::build(&moving(&[])).unwrap();
    // The resting frame's structure too: masts, steady arms and clamp masses on the wires.
    let r = catenary_core::resting::RestingModel::build(&common::scenarios::paper(
        "en50318-2002",
        &[("catenary.spans", "3"), ("load.start_position", "10.0"), ("integrator.duration", "0.1")],
    ))
    .unwrap();
    let s = r.structure();
    for (name, a) in [
        ("M", m.mass()),
        ("C", m.damping()),
        ("K", m.stiffness()),
        ("resting M", &s.mass),
        ("resting C", &s.damping),
        ("resting K", &s.stiffness),
    ] {
        let n = a.dim();
        // A deterministic, non-trivial vector.
        let x: Vec<f64> = (0..n).map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0).collect();
        let compact = WireBand::from_banded(a).unwrap_or_else(|| panic!("{name} has cross-wire entries"));
        let (mut y_band, mut y_compact) = (vec![0.0; n], vec![0.0; n]);
        a.mul_vec(&x, &mut y_band);
        compact.mul_vec(&x, &mut y_compact);
        let scale = y_band.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        for i in 0..n {
            // Same products summed in another order: equal to a few ulps of the largest entry.
            assert!(
                (y_band[i] - y_compact[i]).abs() <= 1e-13 * scale,
                "{name} row {i}: {} vs {}",
                y_band[i],
                y_compact[i]
            );
        }
    }
    // A dropper couples the two wires: the compact form must refuse such a matrix.
    let mut coupled = m.stiffness().clone();
    coupled.add(40, 42, 1.0);
    assert!(WireBand::from_banded(&coupled).is_none());
}

/// What the step's memory traffic rests on (docs/benchmarks/step-time.md): on the uniform mesh
/// the beam matrices' node rows and the constant factorisation's nodes repeat bitwise away from
/// the sponges and ends, so the products and sweeps read a few hundred distinct nodes.
#[test]
fn uniform_mesh_rows_and_factors_repeat() {
    let s = moving(&[("moving_frame.interior_length", "600.0")]);
    let m = MovingModel::build(&s).unwrap();
    let nodes = m.mesh().node_count();
    let [mass, damping, stiffness] = m.distinct_product_nodes().expect("compact products");
    assert!(mass <= 8 && stiffness <= 8, "M {mass}, K {stiffness} distinct of {nodes}");
    // C varies node by node across the two sponge layers (24 m each at 0.3 m: 160 nodes).
    assert!(damping <= 200, "C {damping} of {nodes}");
    let f = m.wire_factors().expect("uncoupled wires");
    assert!(f.distinct_nodes() < 300 && nodes > 2000, "{} of {nodes}", f.distinct_nodes());
}

/// The clamped domain ends stay clamped while supports enter and leave through them: their DOFs
/// are exactly zero at every step. (Supports faded in within one element of an end once coupled
/// into the end's identity rows, and the end crept: 10 m after 1236 s of the paper case.)
#[test]
fn clamped_ends_stay_exactly_at_rest_as_supports_pass() {
    let s = moving(&[("moving_frame.interior_length", "60.0"), ("integrator.duration", "30.0")]);
    let mut sim = catenary_core::moving::MovingSimulation::from_scenario(&s).unwrap();
    let constrained = sim.model().constrained().to_vec();
    // 30 s at 60 m/s: 30 spans' masts and 180 droppers cross both ends.
    while !sim.finished() {
        sim.step().unwrap();
        for &d in &constrained {
            assert_eq!(
                sim.state().dynamics().displacement()[d],
                0.0,
                "DOF {d} at t = {}",
                sim.state().dynamics().time()
            );
            assert_eq!(sim.state().dynamics().velocity()[d], 0.0, "DOF {d} at t = {}", sim.state().dynamics().time());
        }
    }
}

#[test]
fn the_static_sag_profile_gives_its_exact_slope_and_curvature() {
    // The HiL answer's rates carry v w_s' and v^2 w_s''. Inside an element the sag is a cubic, so
    // the central differences of its values over +-1 mm equal its second derivative up to
    // round-off (1e-12 m / 1e-6 m^2 = 1e-6 of ~1e-4 1/m) and its slope to O(h^2 w''') (1e-9).
    let sim = MovingSimulation::from_scenario(&moving(&[])).unwrap();
    let statics = &sim.model().statics();
    let h = 1e-3;
    for x in [7.123, 13.777, 21.4321, 33.3333, 47.01, 58.888] {
        let (w, slope, curvature) = statics.profile(catenary_core::mesh::Wire::Contact, x);
        let at = |x: f64| statics.displacement(catenary_core::mesh::Wire::Contact, x);
        assert_eq!(w, at(x));
        let fd_slope = (at(x + h) - at(x - h)) / (2.0 * h);
        let fd_curvature = (at(x + h) - 2.0 * w + at(x - h)) / (h * h);
        assert!((slope - fd_slope).abs() < 1e-9, "x = {x}: slope {slope} vs {fd_slope}");
        assert!(
            (curvature - fd_curvature).abs() < 1e-6 * curvature.abs().max(1e-4),
            "x = {x}: {curvature} vs {fd_curvature}"
        );
        // Periodic with the span.
        assert!((statics.profile(catenary_core::mesh::Wire::Contact, x + 60.0).1 - slope).abs() < 1e-12);
    }
}
