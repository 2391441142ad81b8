//! The line's design against published data and equilibrium: the 55 m simple catenary's designed
//! dropper lengths against the source's nominal ones, the contact wire on its targets, the steady
//! arms holding the design height, EA / length stiffness, and every kilogram carried by a support.

mod common;
use catenary_core::mesh::Wire;
use catenary_core::resting::RestingModel;
use catenary_core::scenario::load::GRAVITY;
use catenary_core::statics::static_line;
use common::scenarios::paper;

const NOMINAL_LENGTHS: [f64; 9] = [1.017, 0.896, 0.810, 0.758, 0.741, 0.758, 0.810, 0.896, 1.017];
const PRE_SAG: [f64; 9] = [0.0, 0.024, 0.041, 0.052, 0.055, 0.052, 0.041, 0.024, 0.0];

fn height(s: &catenary_core::assemble::Structure, q: &[f64], wire: Wire, x: f64) -> f64 {
    s.mesh.displacement_at(s.mesh.locate(x), wire).dot(q)
}

/// Weight (N) of one central span of the 55 m line: wires, clamps and the droppers' own mass.
fn span_weight(design: &catenary_core::design::LineDesign) -> f64 {
    let dropper_mass: f64 = (5 * 9..6 * 9).map(|i| 0.117 * design.unstretched_length[i]).sum();
    GRAVITY * ((1.08 + 1.35) * 55.0 + 9.0 * (0.195 + 0.165) + dropper_mass)
}

/// What the supports at central mast 5 carry (N): the messenger spring and the steady arm.
fn carried_at_mast(
    structure: &catenary_core::assemble::Structure,
    design: &catenary_core::design::LineDesign,
    q: &[f64],
) -> f64 {
    let node = structure.mast_nodes[5];
    let w_messenger = q[structure.mesh.displacement_dof(node, Wire::Carrier)];
    let w_contact = q[structure.mesh.displacement_dof(node, Wire::Contact)];
    -500000.0 * w_messenger + design.steady_arm_preload[5] - 2673.58 * w_contact
}

#[test]
fn the_55m_catenary_design_meets_its_published_lengths_and_targets() {
    let scenario = paper("simple-55m", &[]);
    let (structure, design, statics) =
        static_line(&scenario.catenary, RestingModel::mesh_for(&scenario), true).unwrap();
    for (k, i) in (5 * 9..6 * 9).enumerate() {
        let l0 = design.unstretched_length[i];
        // The source's lengths are rounded to the mm and come from its own string statics: "a few
        // millimetres" is what it claims for itself; 5 mm is the bound (seen: 2.1 to 4.0 mm).
        assert!((l0 - NOMINAL_LENGTHS[k]).abs() < 5e-3, "dropper {k}: {l0:.4} m vs {} m", NOMINAL_LENGTHS[k]);
        // Stiffness EA / l0.
        assert!((design.dropper_stiffness[i] - 200000.0 / l0).abs() < 1e-9 * design.dropper_stiffness[i]);
        // The contact wire on its target at every dropper: the design is exact for the discrete
        // model; 1e-6 m leaves room for the banded solves' round-off.
        let x = structure.droppers[i].position;
        let y = height(&structure, &statics.displacement, Wire::Contact, x);
        assert!((y + PRE_SAG[k]).abs() < 1e-6, "dropper {k} at {x} m: {y:.6} m vs {} m", -PRE_SAG[k]);
        assert!(!statics.dropper_slack[i] && statics.dropper_force[i] > 0.0);
    }
    // Every kilogram of a span hangs from its supports: at a central mast, the messenger spring
    // and the steady arm carry one span's weight. The anchored ends five spans away leave ~1e-6
    // of it; 1e-4 is the bound.
    let (carried, weight) = (carried_at_mast(&structure, &design, &statics.displacement), span_weight(&design));
    assert!((carried - weight).abs() < 1e-4 * weight, "carried {carried:.3} N, weight {weight:.3} N");
}

#[test]
fn a_preloaded_steady_arm_holds_the_design_height_at_the_support() {
    let preloaded = paper("simple-55m", &[("catenary.steady_arm.preload", "\"design_height\"")]);
    let (structure, design, statics) =
        static_line(&preloaded.catenary, RestingModel::mesh_for(&preloaded), true).unwrap();
    for m in 1..10 {
        let y = height(&structure, &statics.displacement, Wire::Contact, 55.0 * m as f64);
        assert!(y.abs() < 1e-6, "support {m}: {y:.6} m");
        assert!(design.steady_arm_preload[m] > 0.0);
    }
    for (k, i) in (5 * 9..6 * 9).enumerate() {
        let y = height(&structure, &statics.displacement, Wire::Contact, structure.droppers[i].position);
        assert!((y + PRE_SAG[k]).abs() < 1e-6);
    }
    let (carried, weight) = (carried_at_mast(&structure, &design, &statics.displacement), span_weight(&design));
    assert!((carried - weight).abs() < 1e-4 * weight, "carried {carried:.3} N, weight {weight:.3} N");
    // Unloaded at height 0 (the preset, as its source), the spring carries only what the wire's
    // deflection gives it: the wire sits millimetres below its design height at the supports.
    let plain = paper("simple-55m", &[]);
    let (structure, _, statics) = static_line(&plain.catenary, RestingModel::mesh_for(&plain), true).unwrap();
    let y = height(&structure, &statics.displacement, Wire::Contact, 275.0);
    assert!(y < -2e-3, "support at {y} m");
}

#[test]
fn design_keys_are_checked() {
    let text = catenary_core::scenario::builtin::text("simple-55m").unwrap();
    let expect = |overrides: &[(&str, &str)], key: &str| {
        let o: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        let err = catenary_core::Scenario::from_toml_with_overrides(text, &o).unwrap_err();
        assert!(err.to_string().contains(key), "{overrides:?}: {err}");
    };
    expect(&[("catenary.droppers.stiffness", "1e5")], "not both");
    expect(&[("catenary.droppers.axial_rigidity", "")], "missing `stiffness`");
    expect(&[("catenary.droppers.axial_rigidity", "-1.0")], "catenary.droppers.axial_rigidity");
    expect(&[("catenary.droppers.pre_sag_at_droppers", "[0.0, 0.01]")], "has 2 entries");
    expect(&[("catenary.droppers.pre_sag", "0.05")], "give one of");
    expect(
        &[("catenary.droppers.pre_sag_at_droppers", "[0.0, 0.024, 0.041, 0.052, 5.0, 0.052, 0.041, 0.024, 0.0]")],
        "pre_sag_at_droppers[4]",
    );
    expect(&[("catenary.droppers.mass_per_length", "-0.1")], "catenary.droppers.mass_per_length");
    expect(
        &[
            ("catenary.droppers.pre_sag_at_droppers", ""),
            ("catenary.droppers.unstretched_lengths", "[1.0, 0.9, 0.8, 0.75, 0.74, 0.75, 0.8, 0.9, 1.0]"),
            ("catenary.steady_arm.preload", "\"design_height\""),
        ],
        "catenary.steady_arm.preload",
    );
}
