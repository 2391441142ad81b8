//! Static elasticity against the string closed form, and the periodic line's margin.

mod common;
use catenary_core::elasticity::{static_elasticity, ElasticityRequest};
use catenary_core::Scenario;
use common::scenarios::paper;

/// A simple catenary that is a single string of tension T_contact + T_messenger pinned at the
/// masts: droppers every metre, two-sided and nearly rigid (1e9 N/m), masts and steady arms
/// nearly rigid (1e10 N/m), bending stiffness 0.01 N m^2.
fn dense_string_line(element_length: f64) -> Scenario {
    let positions: Vec<String> = (1..50).map(|k| format!("{k}.0")).collect();
    let text = format!(
        r#"
name = "dense-string"
frame = "resting"
[catenary]
span_length = 50.0
spans = 7
encumbrance = 1.2
carrier_wire = {{ mass_per_length = 1.07, bending_stiffness = 0.01, tension = 15000.0, damping = 0.0 }}
contact_wire = {{ mass_per_length = 1.35, bending_stiffness = 0.01, tension = 20000.0, damping = 0.0 }}
masts = {{ stiffness = 1.0e10 }}
steady_arm = {{ mass = 0.0, stiffness = 1.0e10 }}
[catenary.droppers]
positions = [{}]
stiffness = 1.0e9
kind = "two_sided"
pre_sag = 0.0
[mesh]
target_element_length = {element_length}
[load]
force = 100.0
speed = 50.0
start_position = 0.0
[integrator]
time_step = 0.001
duration = 0.1
"#,
        positions.join(", ")
    );
    Scenario::from_toml(&text).unwrap()
}

#[test]
fn dense_stiff_droppers_give_the_string_elasticity() {
    let request = ElasticityRequest { uplift_force: 150.0, spans: 1, spacing: 1.0 };
    let coarse = static_elasticity(&dense_string_line(0.25), &request).unwrap();
    let fine = static_elasticity(&dense_string_line(0.125), &request).unwrap();
    let (l, t) = (50.0, 15000.0 + 20000.0);
    let e_max = l / (4.0 * t);
    // Every evaluated point is a dropper or a mast, where both wires move together; between
    // them the pinned string sees the force directly. Physical departures from
    // e(x) = x (L - x) / (T L): the loaded dropper's stretch F T_m / (T kd) / F = 4e-10 m/N and
    // the masts' 1e-10 m/N (both ~1e-6 of e_max), the bending boundary layer sqrt(EI / T) =
    // 5e-4 m (~1e-5). The discretisation's: Hermite elements are C1, so the string's kinks (at
    // the force, at the masts) are rounded over an element, a stiffening first order in the
    // element length h (about 2e-3 of e_max at 0.25 m). So: the error halves with h (ratio
    // 1.8 to 2.2) and the Richardson extrapolation 2 e(h/2) - e(h) meets the closed form within
    // 1e-4 of e_max. The contact wire's tension alone would be 75 % off.
    assert_eq!(coarse.positions.len(), 51);
    let mid = 25;
    let closed = |x: f64| x * (l - x) / (t * l);
    let ratio = (coarse.elasticity[mid] - closed(25.0)) / (fine.elasticity[mid] - closed(25.0));
    assert!((1.8..2.2).contains(&ratio), "error ratio {ratio}");
    for (k, &x) in coarse.positions.iter().enumerate() {
        let extrapolated = 2.0 * fine.elasticity[k] - coarse.elasticity[k];
        let error = (extrapolated - closed(x)).abs() / e_max;
        assert!(error < 1e-4, "x = {x} m: {extrapolated:.6e} m/N, string {:.6e} m/N", closed(x));
        assert!((coarse.elasticity[k] - closed(x)).abs() < 3e-3 * e_max);
    }
    // Linear, two-sided droppers: a second force gives the same elasticity, to the round-off of
    // 1e10 N/m springs beside 1e5 N/m string elements (seen: 2e-9 of e_max; bound 1e-7).
    let doubled = static_elasticity(&dense_string_line(0.25), &ElasticityRequest { uplift_force: 300.0, ..request });
    for (a, b) in coarse.elasticity.iter().zip(&doubled.unwrap().elasticity) {
        assert!((a - b).abs() < 1e-7 * e_max, "{a} {b}");
    }
}

#[test]
fn a_periodic_line_is_evaluated_clear_of_its_section_ends() {
    // The EN 50318 line as a resting section of 13 spans, centre span, against the same line as a
    // periodic (moving-frame) scenario, which gets 3 margin spans each side. One-sided droppers,
    // 120 N: the droppers near the force slacken, and the profile must not depend on the margin
    // beyond 0.1 % of its maximum.
    let resting = paper("en50318-2002", &[("catenary.spans", "13")]);
    let periodic = paper("en50318-2002-moving", &[]);
    let request = ElasticityRequest { uplift_force: 120.0, spans: 1, spacing: 0.5 };
    let a = static_elasticity(&resting, &request).unwrap();
    let b = static_elasticity(&periodic, &request).unwrap();
    assert_eq!((a.section_spans, a.first_span, b.section_spans, b.first_span), (13, 6, 7, 3));
    let largest = a.maximum();
    for ((x, ea), eb) in a.positions.iter().zip(&a.elasticity).zip(&b.elasticity) {
        assert!((ea - eb).abs() < 1e-3 * largest, "x = {x} m: {ea:.6e} vs {eb:.6e} m/N");
    }
    // The line's figures, for the record: softest at mid-span, stiffest at the supports.
    // Softer mid-span than at the supports, stiffest at the droppers next to them.
    let mid = a.elasticity[a.positions.len() / 2];
    assert!(mid > 0.9 * largest && a.elasticity[0] < 0.6 * mid, "{:?}", a.elasticity);
    assert!(a.uniformity() > 0.0 && a.uniformity() < 1.0);
}

#[test]
fn bad_requests_are_named() {
    let s = dense_string_line(0.25);
    let cases = [
        (ElasticityRequest { uplift_force: 0.0, spans: 1, spacing: 1.0 }, "uplift force"),
        (ElasticityRequest { uplift_force: f64::NAN, spans: 1, spacing: 1.0 }, "uplift force"),
        (ElasticityRequest { uplift_force: 100.0, spans: 0, spacing: 1.0 }, "spans"),
        (ElasticityRequest { uplift_force: 100.0, spans: 8, spacing: 1.0 }, "catenary.spans"),
        (ElasticityRequest { uplift_force: 100.0, spans: 1, spacing: 0.0 }, "spacing"),
        (ElasticityRequest { uplift_force: 100.0, spans: 1, spacing: 60.0 }, "spacing"),
    ];
    for (request, key) in cases {
        let message = static_elasticity(&s, &request).unwrap_err().to_string();
        assert!(message.contains(key), "{request:?}: {message}");
    }
}
