//! Supports against closed forms: a harmonic wave on the tensioned contact wire through a steady
//! arm's mass (lumped or a hinged bar) and through a support damper, against the point mass and
//! the dashpot on a string; the bar's weight in the statics; and both frames with dampers.

mod common;
use catenary_core::mesh::Wire;
use catenary_core::resting::RestingSimulation;
use catenary_core::simulation::Simulation as _;
use catenary_core::Scenario;
use std::f64::consts::PI;

/// Contact-wire tension (N) and mass per length (kg/m) of the test line, and the drive.
const TENSION: f64 = 20000.0;
const MASS_PER_LENGTH: f64 = 1.35;
const FREQUENCY: f64 = 5.0;
const FORCE: f64 = 50.0;

/// Two 700 m spans: the steady arm under test at the middle mast (700 m), the contact wire a free
/// string elsewhere (droppers of 1e-9 N/m, no gravity, bending stiffness 0.01 N m^2), undamped.
fn string_line(steady_arm: &str) -> Scenario {
    string_line_with(steady_arm, "")
}

/// The same line with `irregularity` (TOML of `[catenary.irregularity]`'s keys) too.
fn string_line_with(steady_arm: &str, irregularity: &str) -> Scenario {
    let text = format!(
        r#"
name = "string"
frame = "resting"
[catenary]
span_length = 700.0
spans = 2
encumbrance = 1.0
carrier_wire = {{ mass_per_length = 1.0, bending_stiffness = 0.01, tension = 15000.0, damping = 0.0 }}
contact_wire = {{ mass_per_length = {MASS_PER_LENGTH}, bending_stiffness = 0.01, tension = {TENSION}, damping = 0.0 }}
masts = {{ stiffness = 1.0e6 }}
steady_arm = {{ {steady_arm} }}
droppers = {{ positions = [350.0], stiffness = 1.0e-9, kind = "two_sided", unstretched_lengths = [1.0] }}
irregularity = {{ {irregularity} }}
[mesh]
target_element_length = 0.5
[load]
force = 0.0
speed = 0.0
start_position = 600.0
gravity = false
[integrator]
time_step = 0.001
duration = 6.0
"#
    );
    Scenario::from_toml(&text).unwrap()
}

/// Amplitude (m) of the contact wire's response at 750 m to a harmonic force at 600 m (smoothly
/// ramped in over the first second), fitted over 3-6 s: after the transient has passed the probe
/// and before the first reflection from the anchored ends (11 s) arrives.
fn transmitted_amplitude(steady_arm: &str) -> f64 {
    amplitude_at_probe(&string_line(steady_arm))
}

fn amplitude_at_probe(s: &Scenario) -> f64 {
    let mut sim = RestingSimulation::from_scenario(s).unwrap();
    let omega = 2.0 * PI * FREQUENCY;
    let probe = {
        let mesh = sim.model().mesh();
        mesh.displacement_at(mesh.locate(750.0), Wire::Contact)
    };
    let (mut cc, mut ss, mut cs, mut yc, mut ys) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for step in 1..=s.step_count() {
        let t = step as f64 * s.integrator.time_step;
        let ramp = if t < 1.0 { (0.5 * PI * t).sin().powi(2) } else { 1.0 };
        sim.set_contact_force(FORCE * ramp * (omega * t).sin());
        sim.step().unwrap();
        if t >= 3.0 {
            let y = probe.dot(sim.state().dynamics().displacement());
            let (c, sn) = ((omega * t).cos(), (omega * t).sin());
            cc += c * c;
            ss += sn * sn;
            cs += c * sn;
            yc += y * c;
            ys += y * sn;
        }
    }
    // Least squares y = a cos + b sin.
    let det = cc * ss - cs * cs;
    let (a, b) = ((yc * ss - ys * cs) / det, (ys * cc - yc * cs) / det);
    a.hypot(b)
}

#[test]
fn a_wave_through_a_steady_arm_and_a_damper_meets_the_string_closed_forms() {
    let z = (TENSION * MASS_PER_LENGTH).sqrt(); // string impedance (N s/m)
    let omega = 2.0 * PI * FREQUENCY;
    let free = transmitted_amplitude("mass = 0.0, stiffness = 0.0");
    // A free string radiates a point force both ways with displacement amplitude F / (2 Z omega).
    let radiated = FORCE / (2.0 * z * omega);
    assert!((free - radiated).abs() < 0.01 * radiated, "free string: {free:e} m vs {radiated:e} m");
    // Point mass M: amplitude transmission |t| = 2Z / |2Z + i omega M|. M = 2Z / omega: |t|^2 = 1/2.
    let mass = 2.0 * z / omega;
    let expected = 2.0 * z / (4.0 * z * z + (omega * mass).powi(2)).sqrt();
    let lumped = transmitted_amplitude(&format!("mass = {mass}, stiffness = 0.0")) / free;
    // A hinged bar of length 1 m moves its tip with J / l^2 = mu l / 3: the same mass with mu = 3M.
    let bar = format!("arm_length = 1.0, arm_mass_per_length = {}, stiffness = 0.0", 3.0 * mass);
    let hinged = transmitted_amplitude(&bar) / free;
    // Dashpot c = 2Z: |t| = 2Z / (2Z + c) = 1/2.
    let dashpot = transmitted_amplitude(&format!("mass = 0.0, stiffness = 0.0, damping = {}", 2.0 * z)) / free;
    // A hard spot of the same mass at the same place, on a line without steady arms there.
    let spot = format!("hard_spots = [{{ position = 700.0, mass = {mass} }}]");
    let hard_spot = amplitude_at_probe(&string_line_with("mass = 0.0, stiffness = 0.0", &spot)) / free;
    eprintln!(
        "transmission: mass {lumped:.4} (closed form {expected:.4}), hinged bar {hinged:.4}, hard spot {hard_spot:.4}, \
         damper {dashpot:.4} (0.5)"
    );
    // Tolerance 1 %: the mass's transmission is first order in the element length (the C1
    // elements round the string's kink at the mass): +0.75 % at 0.5 m, +0.37 % at 0.25 m
    // (measured; extrapolated 0.7070 against 0.7071). The damper's, with no inertia, is exact to
    // 1e-4; the step (200 per period) and the fit over 15 periods add ~1e-4.
    assert!((lumped - expected).abs() < 0.01 * expected);
    assert!((hinged - lumped).abs() < 1e-9 * lumped, "the bar is its equivalent mass");
    assert!((hard_spot - lumped).abs() < 1e-9 * lumped, "a hard spot is a point mass on the wire");
    assert!((dashpot - 0.5).abs() < 0.01 * 0.5);
}

#[test]
fn a_hinged_arm_hangs_half_its_bar_and_all_its_clamp_on_the_wire() {
    use catenary_core::resting::RestingModel;
    use catenary_core::scenario::load::GRAVITY;
    use catenary_core::statics::static_line;
    // The 55 m line with a 1.2 m arm of 1.0 kg/m and a 0.3 kg clamp at every support: the hinge
    // carries the rest of the bar. A central mast's messenger spring and steady arm then carry one
    // span's weight plus (mu l / 2 + m_c) g.
    let arm = [
        ("catenary.steady_arm.arm_length", "1.2"),
        ("catenary.steady_arm.arm_mass_per_length", "1.0"),
        ("catenary.steady_arm.arm_clamp_mass", "0.3"),
    ];
    // (what the mast carries (N), the central span's dropper mass (kg)).
    let carried = |overrides: &[(&str, &str)]| {
        let s = common::scenarios::paper("simple-55m", overrides);
        let (structure, design, statics) = static_line(&s.catenary, RestingModel::mesh_for(&s), true).unwrap();
        let node = structure.mast_nodes[5];
        let q = &statics.displacement;
        let w = |wire| q[structure.mesh.displacement_dof(node, wire)];
        let dropper_mass: f64 = design.unstretched_length[45..54].iter().map(|l| 0.117 * l).sum();
        (-500000.0 * w(Wire::Carrier) - 2673.58 * w(Wire::Contact) + design.steady_arm_preload[5], dropper_mass)
    };
    let ((with_arm, droppers_with), (without, droppers_without)) = (carried(&arm), carried(&[]));
    // The arm's weight lowers the support a little, so the designed droppers change length and
    // mass (by ~1 g a span, 0.01 N): counted in. Seen: 3.4e-5 N left (the anchored ends five
    // spans away); bound 1e-6 of the span's load, 1.4e-3 N, well under the droppers' 0.01 N.
    let expected = (1.0 * 1.2 / 2.0 + 0.3) * GRAVITY + (droppers_with - droppers_without) * GRAVITY;
    let extra = with_arm - without;
    assert!((extra - expected).abs() < 1e-6 * without, "{extra} N vs {expected} N");
}
