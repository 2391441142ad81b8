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
