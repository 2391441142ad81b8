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
