//! Coarse sponge layers (`moving_frame.sponge_element_length`): the mesh they make.

mod common;
use catenary_core::moving::MovingModel;
use common::scenarios::paper;

/// Layers of 144 m in 1.8 m elements around a 60 m interior at 0.3 m: 80 elements each, as 24 m
/// layers at 0.3 m, so the domain keeps the one-span model's 1444 DOF; the interior's edges are
/// nodes, and the interior keeps its element.
#[test]
fn coarse_layers_keep_the_interior_and_its_edges() {
    let s = paper(
        "paper-linear",
        &[
            ("moving_frame.interior_length", "60.0"),
            ("moving_frame.sponge_length", "144.0"),
            ("moving_frame.sponge_element_length", "1.8"),
        ],
    );
    let d = s.moving_domain().unwrap();
    let mesh = MovingModel::mesh_for(&s);
    assert_eq!(mesh.dof_count(), 1444);
    for edge in [d.start, d.inner_start, d.inner_end, d.end] {
        assert!(mesh.node_at(edge).is_some(), "a node at {edge} m");
    }
    for e in 0..mesh.element_count() {
        let mid = 0.5 * (mesh.nodes[e] + mesh.nodes[e + 1]);
        let expected = if mid > d.inner_start && mid < d.inner_end { 0.3 } else { 1.8 };
        assert!((mesh.element_length(e) - expected).abs() < 1e-9, "element {e}: {}", mesh.element_length(e));
    }
}

/// `bare_length`: no support within it of either end, at full strength beyond it plus the fade,
/// whatever the time.
#[test]
fn bare_ends_carry_no_supports() {
    use catenary_core::moving::MovingSimulation;
    let s = paper(
        "paper-nonlinear",
        &[
            ("moving_frame.interior_length", "60.0"),
            ("moving_frame.sponge_length", "120.0"),
            ("moving_frame.sponge_element_length", "1.5"),
            ("moving_frame.bare_length", "40.0"),
            ("moving_frame.fade_length", "12.0"),
        ],
    );
    let sim = MovingSimulation::from_scenario(&s).unwrap();
    let mesh = sim.model().mesh().clone();
    let (start, end) = (mesh.start(), mesh.end());
    let mut supports = sim.supports().clone();
    let mut ring = supports.empty_ring();
    let full = s.catenary.droppers.stiffness.expect("Table I gives the dropper stiffness");
    for k in 0..400 {
        let t = k as f64 * 0.0137;
        supports.update(&mesh, t, &mut ring);
        let shift = s.load.speed * t;
        assert!(!supports.droppers.is_empty());
        for d in &supports.droppers {
            let depth = (d.position - shift - start).min(end - (d.position - shift));
            assert!(depth > 40.0, "a dropper {depth} m from an end at t = {t}");
            if depth >= 52.0 {
                assert!((d.law.stiffness - full).abs() < 1e-9 * full, "faded at {depth} m");
            }
        }
    }
}

/// On the bridge line of differing spans (tests/line.rs), coarse layers with a bare outer part
/// around a one-span interior against the resting frame over the same 1.2 s from 120 m (before
/// the resting line's end reflections return), and against today's 24 m layers on the same
/// interior: the line's supports enter from its list at full strength after the bare part.
#[test]
fn coarse_bare_layers_on_a_line_of_differing_spans() {
    use catenary_core::Scenario;
    use common::scenarios::{contact_displacement, relative_rms_difference};
    let with = |frame: &str, extra: &[(&str, &str)]| {
        let mut o: Vec<(String, String)> = [("integrator.duration", "1.2"), ("load.start_position", "120.0")]
            .map(|(k, v)| (k.into(), v.into()))
            .to_vec();
        o.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
        Scenario::from_toml_with_overrides(&common::lines::bridge_line(frame, 0.25).to_toml(), &o).unwrap()
    };
    let one_span = [("moving_frame.interior_length", "60.0")];
    let layers = [
        ("moving_frame.interior_length", "60.0"),
        ("moving_frame.sponge_length", "60.0"),
        ("moving_frame.sponge_element_length", "0.75"),
        ("moving_frame.bare_length", "20.0"),
        ("moving_frame.fade_length", "12.0"),
        ("moving_frame.trailing_sponge_damping", "10.0"),
        ("moving_frame.trailing_sponge_exponent", "3.0"),
        ("moving_frame.leading_sponge_damping", "20.0"),
        ("moving_frame.leading_sponge_exponent", "3.0"),
    ];
    let reference = contact_displacement(&with("resting", &[]));
    let short = relative_rms_difference(&reference, &contact_displacement(&with("moving", &one_span)));
    let coarse = relative_rms_difference(&reference, &contact_displacement(&with("moving", &layers)));
    eprintln!(
        "one span on the bridge line: 24 m layers {:.2} %, coarse bare layers {:.2} %",
        100.0 * short,
        100.0 * coarse
    );
    // The line test's bar (2 %, tests/line.rs), and better than the short layers it replaces.
    assert!(coarse < 0.02 && coarse < short, "{:.2} % RMS against {:.2} %", 100.0 * coarse, 100.0 * short);
}
