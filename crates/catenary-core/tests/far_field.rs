//! Far-field domain ends: the condensed line beyond each end against the line itself.
//!
//! The reference is a long domain (the short one plus the six spans each far-field end condenses,
//! clamped where the condensation is), solved statically with its own supports: no table, no
//! Schur complement. Its static deflection under a point load, restricted to the short domain,
//! must be the short domain's with far-field ends.

mod common;
use catenary_core::linalg::{BandedLu, BandedMatrix};
use catenary_core::moving::far_field::CONDENSED_SPANS;
use catenary_core::moving::{MovingModel, MovingSimulation};
use catenary_core::Scenario;
use common::scenarios::paper;

/// The moving-frame static operator (stiffness and the supports' stiffness terms at time t, taut
/// droppers) and the deflection under a unit load at the load point, with the first DOF of the
/// mesh's node `first`.
fn static_deflection(scenario: &Scenario, t: f64) -> (Vec<f64>, f64) {
    let model = MovingModel::build(scenario).unwrap();
    let sim = MovingSimulation::new(model.clone()).unwrap();
    let mut supports = sim.supports().clone();
    let mut ring = supports.empty_ring();
    supports.update(model.mesh(), t, &mut ring);
    let mut k: BandedMatrix = model.stiffness().clone();
    supports.for_each_term((0.0, 0.0, 1.0), |term| {
        k.add_outer(term.u.dofs(), term.u.coefs(), term.v.dofs(), term.v.coefs(), term.coefficient);
    });
    let mut x = vec![0.0; model.dof_count()];
    model.contact_point().scatter_add(1.0, &mut x);
    BandedLu::factor(&k).unwrap().solve_in_place(&mut x);
    (x, model.mesh().start())
}

fn scenario(interior: f64, sponge: f64, end: &str) -> Scenario {
    let (interior, sponge, end) = (interior.to_string(), sponge.to_string(), format!("\"{end}\""));
    paper(
        "paper-linear",
        &common::scenarios::on_table_i_ends(&[
            ("moving_frame.interior_length", &interior),
            ("moving_frame.sponge_length", &sponge),
            ("moving_frame.end_condition", &end),
            ("moving_frame.fade_length", "0.0"),
        ]),
    )
}

/// At shifts on the table's grid the condensation is exact: the short domain's static deflection
/// is the long one's to round-off. Between grid points the table interpolates linearly, and the
/// deflection differs by the interpolation error, O(spacing^2) of the couplings' cubic variation.
#[test]
fn the_condensed_line_gives_the_long_lines_static_deflection() {
    let short = scenario(60.0, 24.0, "far_field");
    let exterior = CONDENSED_SPANS * short.catenary.span_length;
    let long = scenario(60.0 + 48.0 + 2.0 * exterior, 0.0, "clamped");
    let h = short.mesh.target_element_length;
    let speed = short.load.speed;
    // Shift 0 is a table entry; the others fall between entries (the rounded element length
    // puts the entries off multiples of h). Measured: 2.4e-14 at 0, then 9e-7, 2e-5 and 7e-5;
    // the bars are round-off at the entry, and a tenth of the per-cent figures this end is
    // judged by between entries.
    for (shift, tolerance) in [(0.0, 1e-9), (7.5 * h, 1e-3), (0.3 * h, 1e-3), (13.71 * h, 1e-3)] {
        let t = shift / speed;
        let (a, a0) = static_deflection(&short, t);
        let (b, b0) = static_deflection(&long, t);
        let offset = 4 * ((a0 - b0) / h).round() as usize;
        let b = &b[offset..offset + a.len()];
        let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let worst = a.iter().zip(b).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
        println!(
            "shift {shift:.3} m: largest difference {:.2e} of the largest deflection {scale:.3e} m/N",
            worst / scale
        );
        assert!(worst <= tolerance * scale, "shift {shift}: {worst:e} against {scale:e}");
    }
}

/// On a line of differing spans (`[catenary.line]`, the bridge of tests/line.rs), the exterior
/// reaches past the line's anchored ends. The contact wire's static compliance at the pantograph,
/// from the short domain with far-field ends, against the resting frame's static elasticity of
/// the whole line (its own solver and mesh); the train barely moves (0.01 m/s: rho A v^2 is 1e-4 N
/// against 22 kN of tension, 6e-9 of it), so both solve the same statics: the bar is 1e-7, that
/// term and round-off. (Points on the domain's mesh of 0.25 m: the resting mesh has a node at each, and
/// elsewhere the meshes differ, by 1e-4 of the compliance 2.04 m into the 45 m span.)
#[test]
fn on_a_line_the_condensed_ends_give_the_resting_lines_elasticity() {
    use catenary_core::elasticity::{static_elasticity, ElasticityRequest};
    let line = common::lines::bridge_line("moving", 0.25);
    let request = ElasticityRequest { uplift_force: 100.0, spans: 2, spacing: 2.0 };
    let resting = static_elasticity(&common::lines::bridge_line("resting", 0.25), &request).unwrap();
    for k in [0, 7, 15, 20, 27] {
        // The reported spans start at the third mast: 48 m + 60 m along the line.
        let at = 108.0 + resting.positions[k];
        assert!((at / 0.25 - (at / 0.25).round()).abs() < 1e-9, "a node of the 0.25 m mesh");
        let s = Scenario::from_toml_with_overrides(
            &line.to_toml(),
            &[
                ("load.speed".into(), "0.01".into()),
                ("load.start_position".into(), at.to_string()),
                ("integrator.duration".into(), "0.1".into()),
                ("moving_frame.interior_length".into(), "60.0".into()),
                ("moving_frame.end_condition".into(), "\"far_field\"".into()),
                ("moving_frame.fade_length".into(), "0.0".into()),
            ],
        )
        .unwrap();
        let model = MovingModel::build(&s).unwrap();
        let (x, _) = static_deflection(&s, 0.0);
        let ours = model.contact_point().dot(&x);
        let theirs = resting.elasticity[k];
        println!("x = {at:.1} m: compliance {ours:.6e} m/N, resting {theirs:.6e} m/N");
        assert!((ours - theirs).abs() <= 1e-7 * theirs, "x = {at} m: {ours:e} against {theirs:e}");
    }
}

/// A stitch wire's slots are not condensed: named, not a panic.
#[test]
fn far_field_ends_with_a_stitch_wire_are_refused_by_name() {
    let s = paper("re330-stitched-moving", &[("moving_frame.end_condition", "\"far_field\"")]);
    let e = MovingModel::build(&s).unwrap_err().to_string();
    assert!(e.contains("moving_frame.end_condition") && e.contains("stitch"), "{e}");
}

/// Six condensed spans stand for the semi-infinite line: against a line of twelve spans beyond
/// each end (clamped there), the short domain's static deflection differs by the field that
/// reaches past six spans (measured 1.5e-14: round-off; the bar, 1e-9, only says it is
/// negligible against anything dynamic).
#[test]
fn six_condensed_spans_stand_for_the_semi_infinite_line() {
    let short = scenario(60.0, 24.0, "far_field");
    let long = scenario(60.0 + 48.0 + 2.0 * 12.0 * short.catenary.span_length, 0.0, "clamped");
    let h = short.mesh.target_element_length;
    let (a, a0) = static_deflection(&short, 0.0);
    let (b, b0) = static_deflection(&long, 0.0);
    let offset = 4 * ((a0 - b0) / h).round() as usize;
    let b = &b[offset..offset + a.len()];
    let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = a.iter().zip(b).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
    println!("six spans against twelve: largest difference {:.2e} of the largest deflection", worst / scale);
    assert!(worst <= 1e-9 * scale, "{:e}", worst / scale);
}
