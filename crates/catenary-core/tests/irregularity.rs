//! Contact-wire irregularities: the table's interpolation against a smooth profile, the spectrum's
//! mean square against its integral, the deviation in the contact gap, and the named errors.

mod common;
use catenary_core::irregularity::HeightDeviation;
use catenary_core::scenario::{Irregularity, Spectrum};
use common::scenarios::paper;
use std::f64::consts::PI;

#[test]
fn a_sampled_profile_reproduces_a_smooth_one_with_its_slope_and_curvature() {
    // 5 mm at 10 m wavelength sampled every 0.05 m (k h = 0.031). Catmull-Rom takes its node
    // slopes from central differences, which are (k h)^2 / 6 = 1.6e-4 off; its curvature is
    // piecewise linear, first order: ~k h = 3e-2. Seen: height 5e-7, slope 1.6e-4, curvature
    // 3.1e-2 of a, a k, a k^2; bounds twice those orders: 2e-6, 3.3e-4, 6.3e-2.
    let (a, k) = (0.005, 2.0 * PI / 10.0);
    let x: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.05).collect();
    let irregularity = Irregularity {
        deviations: Some(x.iter().map(|&x| a * (k * x).sin()).collect()),
        positions: Some(x),
        ..Irregularity::default()
    };
    let table = HeightDeviation::compile(&irregularity, (0.0, 0.0)).unwrap();
    let mut worst = [0.0_f64; 3];
    for i in 0..997 {
        let x = 1.0 + i as f64 * 0.0983;
        let (d, slope, curvature) = table.at(x);
        worst[0] = worst[0].max((d - a * (k * x).sin()).abs() / a);
        worst[1] = worst[1].max((slope - a * k * (k * x).cos()).abs() / (a * k));
        worst[2] = worst[2].max((curvature + a * k * k * (k * x).sin()).abs() / (a * k * k));
    }
    let kh = k * 0.05;
    assert!(worst[0] < 2e-6 && worst[1] < kh * kh / 3.0 && worst[2] < 2.0 * kh, "relative errors {worst:?}");
    // Zero outside the profile.
    assert_eq!(table.at(-1.0), (0.0, 0.0, 0.0));
    assert_eq!(table.at(100.5), (0.0, 0.0, 0.0));
}

#[test]
fn a_spectrum_has_the_mean_square_of_its_integral_and_its_seed_fixes_it() {
    // Flat density 5.2e-5 m^3 between wavelengths 50 m and 2 m: mean square S (1/2 - 1/50) =
    // 2.5e-5 m^2, an RMS of 5 mm. Over 20 km (the lowest band 1.9e-3 1/m wide holds 37 cycles of
    // difference frequency), the sample mean square of the 512 random-phase cosines departs from
    // the sum of a_k^2 / 2 by the cross terms, ~1 % here; bound 3 %.
    let spectrum = Spectrum { wavelengths: vec![50.0, 2.0], densities: vec![5.2e-5, 5.2e-5], seed: 7, harmonics: 512 };
    let irregularity = Irregularity { spectrum: Some(spectrum.clone()), ..Irregularity::default() };
    let table = HeightDeviation::compile(&irregularity, (0.0, 20000.0)).unwrap();
    let samples: Vec<f64> = (0..200000).map(|i| table.at(i as f64 * 0.1).0).collect();
    let mean_square = samples.iter().map(|d| d * d).sum::<f64>() / samples.len() as f64;
    let integral = 5.2e-5 * (0.5 - 0.02);
    assert!((mean_square - integral).abs() < 0.03 * integral, "{mean_square:e} vs {integral:e} m^2");
    // The same seed gives the same profile; another seed another one.
    let again = HeightDeviation::compile(&irregularity, (0.0, 20000.0)).unwrap();
    assert_eq!(again.at(1234.5), table.at(1234.5));
    let other = Irregularity { spectrum: Some(Spectrum { seed: 8, ..spectrum }), ..Irregularity::default() };
    let other = HeightDeviation::compile(&other, (0.0, 20000.0)).unwrap();
    assert!((other.at(1234.5).0 - table.at(1234.5).0).abs() > 1e-6);
}

#[test]
fn the_pantograph_meets_the_deviation_in_both_frames() {
    // A constant 20 mm deviation raises the wire the pantograph meets by 20 mm at rest (t = 0):
    // the observed height is the sag plus it, and the head starts 20 mm higher.
    let profile = "{ positions = [-1e6, 1e6], deviations = [0.02, 0.02] }";
    for name in ["en50318-2002", "en50318-2002-moving"] {
        let plain = paper(name, &[("integrator.duration", "0.01")]);
        let raised = paper(name, &[("integrator.duration", "0.01"), ("catenary.irregularity", profile)]);
        let observe = |s: &catenary_core::Scenario| {
            let sim = catenary_core::run::build(s).unwrap();
            let mut o = catenary_core::simulation::Observation::with_widths(sim.output_widths());
            sim.observe(&mut o);
            (o.contact_point_height, o.pantograph_head_displacement[0])
        };
        let ((h0, _), (h1, _)) = (observe(&plain), observe(&raised));
        assert!((h1 - h0 - 0.02).abs() < 1e-12, "{name}: {h0} -> {h1}");
    }
}

#[test]
fn bad_profiles_are_named() {
    let expect = |name: &str, value: &str, key: &str| {
        let o = vec![("catenary.irregularity".to_string(), value.to_string())];
        let text = catenary_core::scenario::builtin::text(name).unwrap();
        let err = catenary_core::Scenario::from_toml_with_overrides(text, &o).unwrap_err().to_string();
        assert!(err.contains(key), "{value}: {err}");
    };
    expect("en50318-2002", "{ positions = [0.0, 2.0, 1.0], deviations = [0.0, 0.0, 0.0] }", "positions[2]");
    expect("en50318-2002", "{ positions = [0.0, 1.0], deviations = [0.0, nan] }", "deviations[1]");
    expect("en50318-2002", "{ positions = [0.0, 1.0], deviations = [0.0] }", "has 1 entries");
    expect("en50318-2002", "{ positions = [0.0, 1.0] }", "not both or half");
    expect(
        "en50318-2002",
        "{ spectrum = { wavelengths = [50.0, 2.0], densities = [0.0, 0.0], seed = 1 } }",
        "no power",
    );
    expect(
        "en50318-2002",
        "{ spectrum = { wavelengths = [2.0, 50.0], densities = [1e-5, 1e-5], seed = 1 } }",
        "strictly decreasing",
    );
    expect("en50318-2002", "{ file = \"profile.csv\" }", "Python front end");
    expect("en50318-2002", "{ hard_spots = [{ position = 10.0, mass = -1.0 }] }", "hard_spots[0].mass");
}

#[test]
fn a_long_run_repeats_the_generated_profile_instead_of_losing_it() {
    // A range longer than the period: one period is sampled and repeats, seamlessly (the
    // frequencies are whole multiples of 1 / period), with the same values as a table sampled
    // directly over the first period's range.
    use catenary_core::irregularity::SPECTRUM_PERIOD;
    let spectrum = Spectrum { wavelengths: vec![50.0, 2.0], densities: vec![5.2e-5, 5.2e-5], seed: 11, harmonics: 256 };
    let irregularity = Irregularity { spectrum: Some(spectrum), ..Irregularity::default() };
    let long = HeightDeviation::compile(&irregularity, (100.0, 100.0 + 3.0 * SPECTRUM_PERIOD)).unwrap();
    let short = HeightDeviation::compile(&irregularity, (100.0, 1100.0)).unwrap();
    for x in [150.0, 555.5, 1000.0] {
        let (a, b) = (long.at(x).0, short.at(x).0);
        assert!((a - b).abs() < 1e-9 * 0.01, "{x}: {a} vs {b}");
        let (again, _, _) = long.at(x + 2.0 * SPECTRUM_PERIOD);
        assert!((again - a).abs() < 1e-9 * 0.01, "{x}: {a} vs {again} two periods on");
    }
    // Across the seam, the deviation is as smooth as anywhere: no jump at the period's end.
    let seam = 100.0 + SPECTRUM_PERIOD;
    let (before, after) = (long.at(seam - 1e-6).0, long.at(seam + 1e-6).0);
    assert!((before - after).abs() < 1e-7, "{before} vs {after}");
}

#[test]
fn the_moving_frame_sees_a_hard_spots_sag_as_the_resting_section_has_it() {
    // Two hard spots (2 kg mid-span, 5 kg beside a dropper) on the EN 50318 line. The resting
    // frame solves the 13-span section's statics with them in it; the moving frame adds each
    // one's sag, solved on a 7-span section around it, to the periodic line's static height.
    // Hard spots are not in the design (the droppers were cut for the line without them), so
    // they sag the wire: 11-12 mm here. The frames meet over spans 5 to 8 of 13, far from the
    // section's anchored ends, within 2e-5 m (the periodic and the finite section's statics, and
    // the sag cut off 2.5 spans from its spot).
    let spots = "{ hard_spots = [{ position = 390.0, mass = 2.0 }, { position = 426.0, mass = 5.0 }] }";
    let resting = paper("en50318-2002", &[("catenary.spans", "13"), ("catenary.irregularity", spots)]);
    let moving = paper("en50318-2002-moving", &[("load.start_position", "400.0"), ("catenary.irregularity", spots)]);
    let plain = paper("en50318-2002", &[("catenary.spans", "13")]);
    let r = catenary_core::resting::RestingModel::build(&resting).unwrap();
    let p = catenary_core::resting::RestingModel::build(&plain).unwrap();
    let m = catenary_core::moving::model::MovingModel::build(&moving).unwrap();
    let height = |model: &catenary_core::resting::RestingModel, x: f64| {
        let mesh = model.mesh();
        mesh.displacement_at(mesh.locate(x), catenary_core::mesh::Wire::Contact).dot(&model.statics().displacement)
    };
    let (mut worst, mut deepest) = (0.0_f64, 0.0_f64);
    for k in 0..=480 {
        let x = 300.0 + k as f64 * 0.5;
        worst = worst.max((height(&r, x) - m.static_contact_height(x)).abs());
        deepest = deepest.min(height(&r, x) - height(&p, x));
    }
    assert!(deepest < -5e-3, "the spots sag the wire by millimetres: {deepest}");
    assert!(worst < 2e-5, "static heights differ by {worst:e} m");
}
