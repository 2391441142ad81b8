//! Scenario helpers: the built-in paper scenarios with overrides.
#![allow(dead_code)]

use catenary_core::scenario::builtin;
use catenary_core::Scenario;

/// A built-in scenario with `key = value` overrides (values in TOML syntax).
pub fn paper(name: &str, overrides: &[(&str, &str)]) -> Scenario {
    let o: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    Scenario::from_toml_with_overrides(builtin::text(name).unwrap(), &o).unwrap()
}

/// A short section of the paper catenary for fast tests: 5 spans, load from the 2nd mast, 2 s.
pub fn short_paper(name: &str, extra: &[(&str, &str)]) -> Scenario {
    let mut o = vec![("catenary.spans", "5"), ("load.start_position", "60.0"), ("integrator.duration", "2.0")];
    o.extend_from_slice(extra);
    paper(name, &o)
}

/// EN 50318 in the resting frame on 4 spans with two pantographs 40 m apart pressing 300 N at
/// 83.3 m/s: droppers slacken under both (contact, chains and active set all at work).
pub fn two_pantographs_pressing(extra: &[(&str, &str)]) -> Scenario {
    let mut o = vec![
        ("catenary.spans", "4"),
        ("load.start_position", "120.0"),
        ("integrator.duration", "1.2"),
        ("pantograph.count", "2"),
        ("pantograph.spacing", "40.0"),
        ("pantograph.static_uplift_force", "300.0"),
        ("load.speed", "83.3"),
    ];
    o.extend_from_slice(extra);
    paper("en50318-2002", &o)
}

/// The `[mesh]`, `[load]` and `[integrator]` tables of a statics or short-run test: 100 N
/// prescribed at 50 m/s from `start` (m), 2 ms steps for `duration` (s).
pub fn prescribed_force_tables(element_length: f64, start: f64, duration: f64) -> String {
    format!(
        "[mesh]\ntarget_element_length = {element_length}\n[load]\nforce = 100.0\nspeed = 50.0\nstart_position = \
         {start:?}\n[integrator]\ntime_step = 0.002\nduration = {duration:?}\n"
    )
}

/// Contact-point displacement (m) of a run, one per step.
pub fn contact_displacement(s: &Scenario) -> Vec<f64> {
    let mut sim = catenary_core::run::build(s).unwrap();
    let mut o = catenary_core::simulation::Observation::with_widths(sim.output_widths());
    let mut out = Vec::new();
    while sim.step_index() < sim.planned_steps() {
        sim.step().unwrap();
        sim.observe(&mut o);
        out.push(o.contact_point_displacement);
    }
    out
}

/// RMS of `reference - other` over the RMS of `reference` (1).
pub fn relative_rms_difference(reference: &[f64], other: &[f64]) -> f64 {
    let rms = |v: &mut dyn Iterator<Item = f64>| {
        let (sum, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
        (sum / n as f64).sqrt()
    };
    rms(&mut reference.iter().zip(other).map(|(a, b)| a - b)) / rms(&mut reference.iter().copied())
}

/// Both frames on a stitched line against the resting frame without its stitch wires: the
/// frames within 2 % RMS (the bar), and the stitch wires matter by far more.
pub fn assert_frames_carry_stitch_wires(what: &str, resting: &[f64], moving: &[f64], plain: &[f64]) {
    let (frames, stitch) = (relative_rms_difference(resting, moving), relative_rms_difference(resting, plain));
    eprintln!(
        "{what}, moving against resting: {:.2} % RMS; without stitch wires {:.1} %",
        100.0 * frames,
        100.0 * stitch
    );
    assert!(frames < 0.02, "{:.2} % RMS", 100.0 * frames);
    assert!(stitch > 5.0 * frames, "the stitch wires must matter: {stitch} against {frames}");
}

/// `overrides` after the keys that put a moving-frame preset on the seed paper's Table I domain
/// ends (`moving_frame::END_KEYS`, each removed: its default).
pub fn on_table_i_ends<'a>(overrides: &[(&'a str, &'a str)]) -> Vec<(&'a str, &'a str)> {
    let mut o: Vec<(&str, &str)> = catenary_core::scenario::moving_frame::END_KEYS.iter().map(|k| (*k, "")).collect();
    o.extend_from_slice(overrides);
    o
}
