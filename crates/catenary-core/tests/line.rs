//! A line of differing spans (`[catenary.line]`): static equilibrium against an independent
//! string computation written here, the design's heights, both frames on the same statics, and
//! named errors for bad lines.

mod common;
use catenary_core::mesh::Wire;
use catenary_core::moving::MovingModel;
use catenary_core::resting::RestingModel;
use catenary_core::scenario::load::GRAVITY;
use catenary_core::{Scenario, ScenarioError};
use common::lines::*;
use nalgebra::{DMatrix, DVector};

/// The exact static equilibrium of two strings between key points (masts and droppers): for a
/// string of tension T and weight q per length, node i between neighbours at distances a and b
/// satisfies `T (w_{i+1} - w_i) / b + T (w_{i-1} - w_i) / a - q (a + b) / 2 + F_i = 0`, exact
/// because the segments between point forces are parabolas. Unknowns: both wires' displacements
/// at the key points from their references, anchored (0) at the line's ends. Returns (carrier,
/// contact) at each key point and the dropper tensions.
struct StringLine {
    points: Vec<f64>,
    carrier: Vec<f64>,
    contact: Vec<f64>,
    tension: Vec<f64>,
}

fn string_line(
    masts: &[(f64, f64, f64)],    // (position, contact-wire height, messenger rest height)
    droppers: &[(f64, f64, f64)], // (position, unstretched length, stiffness)
) -> StringLine {
    let mut points: Vec<f64> = masts.iter().map(|m| m.0).chain(droppers.iter().map(|d| d.0)).collect();
    points.sort_by(f64::total_cmp);
    let n = points.len();
    let index = |x: f64| points.iter().position(|&p| (p - x).abs() < 1e-9).unwrap();
    // Unknown 2 i: carrier at point i, 2 i + 1: contact.
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let mut f = DVector::<f64>::zeros(2 * n);
    for (wire, (q, t)) in [(0, CARRIER), (1, CONTACT)] {
        for i in 1..n - 1 {
            let (da, db) = (points[i] - points[i - 1], points[i + 1] - points[i]);
            let r = 2 * i + wire;
            a[(r, r)] += t / da + t / db;
            a[(r, r - 2)] -= t / da;
            a[(r, r + 2)] -= t / db;
            f[r] -= q * GRAVITY * (da + db) / 2.0;
        }
    }
    for &(x, h, rest) in masts {
        let i = index(x);
        a[(2 * i, 2 * i)] += MAST_STIFFNESS;
        f[2 * i] += MAST_STIFFNESS * rest;
        a[(2 * i + 1, 2 * i + 1)] += ARM_STIFFNESS;
        f[2 * i + 1] += ARM_STIFFNESS * h;
    }
    // Dropper tension kd (E + w_m - w_c - l0) pulls the carrier down and the contact wire up.
    for &(x, l0, kd) in droppers {
        let (m, c) = (2 * index(x), 2 * index(x) + 1);
        for (row, sign) in [(m, 1.0), (c, -1.0)] {
            a[(row, m)] += sign * kd;
            a[(row, c)] -= sign * kd;
            f[row] -= sign * kd * (ENCUMBRANCE - l0);
        }
    }
    for wire in 0..2 {
        for end in [0, n - 1] {
            let r = 2 * end + wire;
            a.row_mut(r).fill(0.0);
            a[(r, r)] = 1.0;
            f[r] = 0.0;
        }
    }
    let w = a.lu().solve(&f).unwrap();
    let tension =
        droppers.iter().map(|&(x, l0, kd)| kd * (ENCUMBRANCE + w[2 * index(x)] - w[2 * index(x) + 1] - l0)).collect();
    StringLine {
        carrier: (0..n).map(|i| w[2 * i]).collect(),
        contact: (0..n).map(|i| w[2 * i + 1]).collect(),
        points,
        tension,
    }
}

/// Both wires at the key points and the dropper tensions of the finite-element statics.
fn finite_element(element_length: f64) -> (StringLine, StringLine, Vec<f64>) {
    let model = RestingModel::build(&bridge_line("resting", element_length)).unwrap();
    let s = model.structure();
    let layout = &s.layout;
    let masts: Vec<_> = layout.supports.iter().map(|m| (m.position, m.contact_wire_height, m.carrier_height)).collect();
    let statics = model.statics();
    let droppers: Vec<_> = s
        .droppers
        .iter()
        .enumerate()
        .map(|(i, d)| (d.position, statics.unstretched_length[i], statics.dropper_stiffness[i]))
        .collect();
    let exact = string_line(&masts, &droppers);
    let at = |wire, x: f64| s.mesh.displacement_at(s.mesh.locate(x), wire).dot(&statics.displacement);
    let fe = StringLine {
        carrier: exact.points.iter().map(|&x| at(Wire::Carrier, x)).collect(),
        contact: exact.points.iter().map(|&x| at(Wire::Contact, x)).collect(),
        points: exact.points.clone(),
        tension: statics.dropper_force.clone(),
    };
    let targets = layout
        .droppers
        .iter()
        .map(|d| match d.design {
            catenary_core::layout::DropperDesign::TargetHeight(h) => h,
            catenary_core::layout::DropperDesign::Length(_) => unreachable!(),
        })
        .collect();
    (fe, exact, targets)
}

#[test]
fn a_line_of_differing_spans_meets_the_string_equilibrium() {
    // Each mesh designs its own dropper lengths; the strings are solved with those.
    let (coarse, coarse_exact, targets) = finite_element(0.25);
    let (fine, fine_exact, _) = finite_element(0.125);
    let worst = |fe: &StringLine, exact: &StringLine| {
        let heights = fe.carrier.iter().zip(&exact.carrier).chain(fe.contact.iter().zip(&exact.contact));
        let h = heights.map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let t = fe.tension.iter().zip(&exact.tension).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        (h, t)
    };
    let ((h_coarse, t_coarse), (h_fine, t_fine)) = (worst(&coarse, &coarse_exact), worst(&fine, &fine_exact));
    eprintln!(
        "h 0.25 m: heights {h_coarse:.3e} m, tensions {t_coarse:.3e} N; h 0.125 m: {h_fine:.3e} m, {t_fine:.3e} N"
    );
    // The sag is ~0.3 m and the tensions ~100 N. The finite elements are C1 and round the
    // strings' kinks (at every dropper and mast) over an element: an error first order in the
    // element length (seen: 1.07 mm and 1.2 N at 0.25 m, 0.54 mm and 0.62 N at 0.125 m).
    // Bounds: 1.5 mm and 2 N at 0.25 m (0.5 % of the sag, 2 % of a tension); the error halves
    // with the element length (ratio 1.8 .. 2.2); its Richardson extrapolation 2 e(h/2) - e(h)
    // vanishes to 0.5 % of e(h) at every point of both wires (seen: 9e-7 m, 0.08 %).
    assert!(h_coarse < 1.5e-3 && t_coarse < 2.0, "{h_coarse} m, {t_coarse} N");
    let ratio = h_coarse / h_fine;
    assert!((1.8..2.2).contains(&ratio), "height error ratio {ratio}");
    let error = |fe: &StringLine, exact: &StringLine| -> Vec<f64> {
        let c = fe.carrier.iter().zip(&exact.carrier).map(|(a, b)| a - b);
        c.chain(fe.contact.iter().zip(&exact.contact).map(|(a, b)| a - b)).collect()
    };
    let (e_coarse, e_fine) = (error(&coarse, &coarse_exact), error(&fine, &fine_exact));
    let residual = e_coarse.iter().zip(&e_fine).map(|(c, f)| (2.0 * f - c).abs()).fold(0.0, f64::max);
    eprintln!("Richardson residual {residual:.3e} m");
    assert!(residual < 5e-3 * h_coarse, "Richardson residual {residual} m");
    // The design: with its unstretched lengths, the exact strings put the contact wire at the
    // targets (chord between the support heights less each span's pre-sag) at every dropper,
    // within the same discretisation error.
    let masts = [0.0, 48.0, 108.0, 162.0, 207.0, 267.0, 327.0];
    let at_droppers: Vec<(f64, f64)> = coarse_exact
        .points
        .iter()
        .zip(&fine_exact.contact)
        .filter(|(x, _)| !masts.iter().any(|m| (m - *x).abs() < 1e-9))
        .map(|(&x, &w)| (x, w))
        .collect();
    assert_eq!(at_droppers.len(), targets.len());
    for ((x, w), target) in at_droppers.iter().zip(&targets) {
        assert!((w - target).abs() < 0.5 * h_coarse, "x = {x} m: {w} m against the target {target} m");
    }
}

use common::scenarios::contact_displacement;

#[test]
fn both_frames_travel_the_same_line() {
    let resting = RestingModel::build(&bridge_line("resting", 0.25)).unwrap();
    let moving = MovingModel::build(&bridge_line("moving", 0.25)).unwrap();
    // The moving frame looks the whole line's statics up by line position: the resting ones.
    let s = resting.structure();
    for k in 0..=654 {
        let x = 0.5 * k as f64;
        let here = s.mesh.displacement_at(s.mesh.locate(x), Wire::Contact).dot(&resting.statics().displacement);
        assert!((moving.static_contact_height(x) - here).abs() < 1e-12, "x = {x} m");
    }
    // A line is its own elasticity section in both frames: the same profile over its central spans.
    use catenary_core::elasticity::{static_elasticity, ElasticityRequest};
    let request = ElasticityRequest { uplift_force: 100.0, spans: 2, spacing: 2.0 };
    let e_resting = static_elasticity(&bridge_line("resting", 0.25), &request).unwrap();
    let e_moving = static_elasticity(&bridge_line("moving", 0.25), &request).unwrap();
    assert_eq!(e_resting.elasticity, e_moving.elasticity);
    assert_eq!(e_resting.masts, vec![0.0, 54.0, 99.0], "spans 2 and 3 (54 m, 45 m) of six");
    // 100 N at 50 m/s from 100 m for 1.2 s (to 160 m), before the resting line's end reflections
    // return: the moving frame's contact-point displacement within 2 % RMS of the resting one
    // (the bar; equal mesh and step).
    let with = |s: Scenario| {
        Scenario::from_toml_with_overrides(
            &s.to_toml(),
            &[("integrator.duration".into(), "1.2".into()), ("load.start_position".into(), "100.0".into())],
        )
        .unwrap()
    };
    let a = contact_displacement(&with(bridge_line("resting", 0.25)));
    let b = contact_displacement(&with(bridge_line("moving", 0.25)));
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let difference: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    let relative = rms(&difference) / rms(&a);
    eprintln!("moving against resting: {:.2} % RMS of {:.3e} m", 100.0 * relative, rms(&a));
    assert!(relative < 0.02, "{:.2} % RMS", 100.0 * relative);
}

#[test]
fn bad_lines_are_named() {
    let base = bridge_line("resting", 0.25).to_toml();
    let err = |key: &str, value: &str| -> ScenarioError {
        Scenario::from_toml_with_overrides(&base, &[(key.into(), value.into())]).unwrap_err()
    };
    let names = |e: &ScenarioError, key: &str| format!("{e}").contains(key);
    let e = err("catenary.line.spans", "[{ length = 40.0, dropper_positions = [10.0, 45.0] }]");
    assert!(names(&e, "catenary.line.spans[0].dropper_positions[1]"), "{e}");
    let e = err("catenary.line.spans", "[{ contact_wire_height = -0.2 }, {}]");
    assert!(names(&e, "catenary.line.spans[0].contact_wire_height"), "{e}");
    let e = err("catenary.line.spans", "[{}, { dropper_positions = [10.0, 20.0], pre_sag_at_droppers = [0.0] }]");
    assert!(names(&e, "catenary.line.spans[1].pre_sag_at_droppers"), "{e}");
    let e = err("catenary.line.spans", "[{}, { unstretched_lengths = [1.0] }]");
    assert!(names(&e, "catenary.line.spans[1].unstretched_lengths"), "{e}");
    let e = err("catenary.spans", "3");
    assert!(names(&e, "catenary.spans"), "{e}");
    // A moving domain that would leave the line.
    let moving = bridge_line("moving", 0.25).to_toml();
    let e = Scenario::from_toml_with_overrides(&moving, &[("integrator.duration".into(), "5.0".into())]).unwrap_err();
    assert!(names(&e, "integrator.duration"), "{e}");
    // Heights that make a dropper push: a support raised far above its neighbours' design.
    // Heights that make a one-sided dropper push: a target 8 cm above its neighbours bends the
    // contact wire up by more than its weight there (T dslope = 22 kN x 0.022 = 490 N).
    let bump = "[{}, { dropper_positions = [6.0, 18.0, 27.0, 36.0, 48.0], pre_sag_at_droppers = [0.0, 0.02, -0.08, 0.02, 0.0] }]";
    let overrides =
        [("catenary.line.spans".into(), bump.into()), ("catenary.droppers.kind".into(), "\"one_sided\"".into())];
    let s = Scenario::from_toml_with_overrides(&base, &overrides).map_err(|e| e.to_string()).expect("valid input");
    match RestingModel::build(&s) {
        Ok(_) => panic!("a dropper that has to push was accepted"),
        Err(e) => assert!(format!("{e}").contains("would have to push"), "{e}"),
    }
}

/// `catenary.spans = 10` and a `[catenary.line]` of ten default spans are the same line: the same
/// statics and elasticity (to round-off: the layouts place droppers by different sums).
#[test]
fn a_line_of_identical_spans_is_the_repeated_span() {
    use catenary_core::elasticity::{static_elasticity, ElasticityRequest};
    let repeated = catenary_core::scenario::builtin::load("en50318-2002").unwrap();
    let mut listed = repeated.clone();
    listed.catenary.spans = None;
    listed.catenary.line = Some(catenary_core::scenario::Line { spans: vec![Default::default(); 10], repeat: false });
    let listed = Scenario::from_toml(&listed.to_toml()).unwrap();
    let (a, b) = (RestingModel::build(&repeated).unwrap(), RestingModel::build(&listed).unwrap());
    let worst = a.statics().displacement.iter().zip(&b.statics().displacement).map(|(x, y)| (x - y).abs());
    let worst = worst.fold(0.0, f64::max);
    assert!(worst < 1e-12, "static displacements differ by {worst} m");
    let request = ElasticityRequest { uplift_force: 120.0, spans: 2, spacing: 1.0 };
    let (ea, eb) = (static_elasticity(&repeated, &request).unwrap(), static_elasticity(&listed, &request).unwrap());
    assert_eq!(ea.positions, eb.positions);
    assert_eq!(ea.masts, eb.masts);
    for (x, y) in ea.elasticity.iter().zip(&eb.elasticity) {
        assert!((x - y).abs() < 1e-12 * ea.maximum(), "{x} {y}");
    }
}

/// `repeat = true`: the moving frame loops the six spans endlessly. Against a resting section of
/// three copies: the static heights of its middle copy, and a prescribed force's contact point.
#[test]
fn a_repeated_line_loops_in_the_moving_frame() {
    let mut looped = bridge_line("moving", 0.25);
    looped.catenary.line.as_mut().unwrap().repeat = true;
    let set = |s: &Scenario, o: &[(&str, &str)]| {
        let o: Vec<(String, String)> = o.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        Scenario::from_toml_with_overrides(&s.to_toml(), &o).unwrap()
    };
    // Any length of run: 20 s at 50 m/s is three times round the 327 m pattern.
    assert!(
        Scenario::from_toml_with_overrides(&looped.to_toml(), &[("integrator.duration".into(), "20.0".into())]).is_ok()
    );
    let mut tripled = bridge_line("resting", 0.25);
    let line = tripled.catenary.line.as_mut().unwrap();
    line.spans = (0..3).flat_map(|_| line.spans.clone()).collect();
    let resting = RestingModel::build(&tripled).unwrap();
    let moving = MovingModel::build(&looped).unwrap();
    let s = resting.structure();
    // The middle copy's statics (two copies' masts away from the anchors) and the periodic ones
    // differ by the anchors' reach through six masts: seen 1e-15 m; bound 1e-6 m.
    let mut worst = 0.0_f64;
    for k in 0..=654 {
        let x = 327.0 + 0.5 * k as f64;
        let here = s.mesh.displacement_at(s.mesh.locate(x), Wire::Contact).dot(&resting.statics().displacement);
        for copy in [-1.0, 0.0, 5.0] {
            worst = worst.max((moving.static_contact_height(x + copy * 327.0) - here).abs());
        }
    }
    assert!(worst < 1e-6, "static heights differ by {worst:e} m");
    let start = [("load.start_position", "427.0"), ("integrator.duration", "1.2")];
    let a = contact_displacement(&set(&tripled, &start));
    let b = contact_displacement(&set(&looped, &start));
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let difference: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    let relative = rms(&difference) / rms(&a);
    eprintln!("repeated line, moving against resting: {:.2} % RMS; statics {worst:.1e} m", 100.0 * relative);
    assert!(relative < 0.02, "{:.2} % RMS", 100.0 * relative);
}

/// The six-span bridge line with 18 m stitch wires, hinged steady arms and a 5 mm irregularity:
/// both frames carry them (statics solved whole, each stitch wire with its own nodes).
#[test]
fn a_stitched_line_of_differing_spans_in_both_frames() {
    let extra = [
        ("catenary.stitch_wire", "{ length = 18.0, tension = 3500.0, mass_per_length = 0.31, clamp_mass = 0.2 }"),
        (
            "catenary.steady_arm",
            "{ stiffness = 2000.0, arm_length = 1.0, arm_mass_per_length = 1.0, arm_clamp_mass = 0.5 }",
        ),
        (
            "catenary.irregularity",
            "{ spectrum = { wavelengths = [50.0, 10.0, 2.0], densities = [2e-5, 8e-5, 8e-5], seed = 3 } }",
        ),
        ("load.start_position", "100.0"),
        ("integrator.duration", "1.2"),
        // The presets' integrator: travelling point masses (the arms') on strings need its
        // dissipation and step. At 2 ms they cross an element in 2.5 steps, and the frames
        // differ by 4 % with the arms' mass, with or without stitch wires (0.1 % without it).
        ("integrator.scheme", "\"generalized_alpha\""),
        ("integrator.spectral_radius", "0.8"),
        ("integrator.time_step", "0.0005"),
    ];
    let with = |frame: &str| {
        let o: Vec<(String, String)> = extra.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        Scenario::from_toml_with_overrides(&bridge_line(frame, 0.25).to_toml(), &o).unwrap()
    };
    let (resting, moving) = (with("resting"), with("moving"));
    let a = contact_displacement(&resting);
    let b = contact_displacement(&moving);
    let mut plain = resting.clone();
    plain.catenary.stitch_wire = None;
    let c = contact_displacement(&plain);
    common::scenarios::assert_frames_carry_stitch_wires("stitched bridge line", &a, &b, &c);
}
