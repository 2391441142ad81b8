//! Static sag of the seed paper's catenary against the cable formula, symmetry, and the pre-sag design.

mod common;
use catenary_core::mesh::Wire;
use catenary_core::resting::RestingModel;
use catenary_core::scenario::load::GRAVITY;
use common::scenarios::paper;

fn heights(model: &RestingModel, wire: Wire, x: f64) -> f64 {
    let mesh = model.mesh();
    mesh.displacement_at(mesh.locate(x), wire).dot(&model.statics().displacement)
}

#[test]
fn paper_catenary_sag_is_symmetric_and_matches_cable_formula() {
    let s = paper(
        "paper-nonlinear-resting",
        &[("catenary.spans", "7"), ("load.start_position", "0.0"), ("integrator.duration", "1.0")],
    );
    let model = RestingModel::build(&s).unwrap();
    let c = &s.catenary;
    let (l, x0) = (c.span_length, 3.0 * c.span_length); // the central span
    for k in 0..=60 {
        let d = k as f64 * l / 120.0;
        for wire in Wire::BOTH {
            let (a, b) = (heights(&model, wire, x0 + d), heights(&model, wire, x0 + l - d));
            // Symmetric catenary, symmetric mesh: mirror images agree to solver round-off.
            assert!((a - b).abs() < 1e-9, "{wire:?} at {d} m: {a} vs {b}");
        }
    }
    // Cable formula for the total hung weight: w L^2 / (8 T), w = (rhoA_carrier + rhoA_contact) g.
    let w = (c.carrier_wire.mass_per_length + c.contact_wire.mass_per_length) * GRAVITY;
    let cable = w * l * l / (8.0 * c.carrier_wire.tension);
    let sag = heights(&model, Wire::Carrier, x0) - heights(&model, Wire::Carrier, x0 + l / 2.0);
    // The weight hangs from six droppers, not uniformly, and EI adds a little stiffness: a few %.
    assert!((sag - cable).abs() / cable < 0.03, "carrier sag {sag} m vs cable formula {cable} m");
    // All droppers taut, each carrying the contact-wire weight of one 10 m spacing (docs/theory.md section 1).
    let per_dropper = c.contact_wire.mass_per_length * GRAVITY * 10.0;
    for (i, &f) in model.statics().dropper_force[18..24].iter().enumerate() {
        assert!((f - per_dropper).abs() / per_dropper < 0.02, "dropper {i}: {f} N vs {per_dropper} N");
    }
    assert!(model.statics().dropper_slack.iter().all(|&s| !s));
    // Table I dropper lengths give an almost level contact wire (docs/theory.md section 1).
    for k in 0..6 {
        let y = heights(&model, Wire::Contact, x0 + 5.0 + 10.0 * k as f64);
        assert!(y.abs() < 5e-3, "contact wire at dropper {k}: {y} m");
    }
}

#[test]
fn pre_sag_design_puts_the_contact_wire_on_target() {
    for kind in ["\"one_sided\"", "\"two_sided\""] {
        // The Table I scenario with its dropper lengths replaced by a 30 mm pre-sag target.
        let text = catenary_core::scenario::builtin::text("paper-linear-resting").unwrap();
        let line = text.lines().find(|l| l.starts_with("unstretched_lengths")).unwrap();
        let text = text.replace(line, "pre_sag = 0.03");
        let overrides: Vec<(String, String)> = [
            ("catenary.spans", "5"),
            ("load.start_position", "0.0"),
            ("integrator.duration", "1.0"),
            ("catenary.droppers.kind", kind),
            ("catenary.droppers.clamp_mass_contact", "0.2"),
            ("catenary.droppers.clamp_mass_carrier", "0.2"),
        ]
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
        let s = catenary_core::Scenario::from_toml_with_overrides(&text, &overrides).unwrap();
        let model = RestingModel::build(&s).unwrap();
        let mut worst = 0.0_f64;
        for d in &model.structure().droppers {
            let target = catenary_core::layout::pre_sag_height(s.catenary.span_length, 0.03, d.position);
            worst = worst.max((heights(&model, Wire::Contact, d.position) - target).abs());
        }
        // The design is exact for taut droppers (a linear problem solved twice): agreement to the
        // solvers' round-off, 1e-9 m against a 30 mm pre-sag.
        eprintln!("{kind}: largest deviation from the pre-sag target {worst:e} m");
        assert!(worst < 1e-9, "{kind}: off target by {worst} m");
        assert!(model.statics().dropper_slack.iter().all(|&s| !s));
    }
}
