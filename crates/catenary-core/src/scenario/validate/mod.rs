//! Physical range and consistency checks of a parsed scenario. Each failure names the dotted key,
//! the value and the allowed range. The catenary's checks are in `catenary.rs`, the frame's and its
//! domain's in `domain.rs`, the run's (load,
//! pantograph, integrator, outputs) in `run.rs`; this module holds the order and the shared helpers.

mod catenary;
mod domain;
mod line;
mod pantograph;
mod run;
mod stitch;
mod tension_sections;

use super::{Frame, Scenario, Scheme};
use crate::ScenarioError;

type Check = Result<(), ScenarioError>;

/// A number as a reader writes it: plain in the usual range, with an exponent outside it
/// (1e30, not thirty-one digits).
fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn positive(key: &str, value: f64, unit: &str) -> Check {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::out_of_range(key, number(value), format!("> 0 {unit}")))
    }
}

fn non_negative(key: &str, value: f64, unit: &str) -> Check {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::out_of_range(key, number(value), format!(">= 0 {unit}")))
    }
}

fn within(key: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Check {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ScenarioError::out_of_range(key, number(value), format!("{} ..= {} {unit}", number(lo), number(hi))))
    }
}

/// Positive and at most `hi`.
fn positive_at_most(key: &str, value: f64, hi: f64, unit: &str) -> Check {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(())
    } else {
        Err(ScenarioError::out_of_range(key, number(value), format!("> 0 and <= {} {unit}", number(hi))))
    }
}

/// Largest support stiffness accepted (N/m).
const MAX_SUPPORT_STIFFNESS: f64 = 1.0e10;
/// Largest support damping (N s/m): critical damping of a 1e10 N/m spring on a 100 kg clamp is
/// 2e6 N s/m; 1e6 is far beyond any support and keeps the effective matrix well conditioned.
pub(super) const MAX_SUPPORT_DAMPING: f64 = 1.0e6;

/// The name goes into file attributes and messages: printable text of a sensible length.
fn name(s: &Scenario) -> Check {
    for (key, text, limit) in [("name", &s.name, 200), ("description", &s.description, 2000)] {
        if let Some(c) = text.chars().find(|c| c.is_control()) {
            return Err(ScenarioError::out_of_range(
                key,
                format!("{text:?}"),
                format!("text without control characters (found {:?})", c),
            ));
        }
        if text.chars().count() > limit {
            return Err(ScenarioError::out_of_range(
                key,
                format!("{} characters", text.chars().count()),
                format!("at most {limit} characters"),
            ));
        }
    }
    Ok(())
}

/// Checks every range and cross-setting constraint.
pub fn validate(s: &Scenario) -> Check {
    let c = &s.catenary;
    within("catenary.span_length", c.span_length, 1.0, 1000.0, "m")?;
    within("catenary.encumbrance", c.encumbrance, 0.05, 10.0, "m")?;
    catenary::wire("catenary.carrier_wire", &c.carrier_wire)?;
    catenary::wire("catenary.contact_wire", &c.contact_wire)?;
    name(s)?;
    // Support stiffnesses: positive, and at most 1e10 N/m, four orders above the stiffest support
    // of the built-in lines; near 1e12 N/m the effective matrix loses the wires' ~1e4 N/m to
    // round-off and can no longer be factored.
    positive_at_most("catenary.masts.stiffness", c.masts.stiffness, MAX_SUPPORT_STIFFNESS, "N/m")?;
    within("catenary.masts.damping", c.masts.damping, 0.0, MAX_SUPPORT_DAMPING, "N s/m")?;
    catenary::droppers(s)?;
    line::line(s)?;
    stitch::stitch_wire(s)?;
    catenary::irregularity(s)?;
    // After the tables it refuses beside it, so that their own ranges are named first.
    tension_sections::tension_sections(s)?;
    catenary::mesh_element(s)?;
    domain::frame(s)?;
    if let Some(arm) = &c.steady_arm {
        non_negative("catenary.steady_arm.mass", arm.mass, "kg")?;
        // Zero is allowed: a hinged steady arm registers the wire laterally and adds its mass only.
        within("catenary.steady_arm.stiffness", arm.stiffness, 0.0, MAX_SUPPORT_STIFFNESS, "N/m")?;
        within("catenary.steady_arm.damping", arm.damping, 0.0, MAX_SUPPORT_DAMPING, "N s/m")?;
        catenary::steady_arm_bar(arm)?;
    }
    catenary::mesh(s)?;
    run::load(s)?;
    pantograph::pantograph(s)?;
    run::integrator(s)?;
    run::outputs(s)
}

/// Speeds above this fraction of the lowest wave speed are warned about (EN 50119: 70 %).
pub const WAVE_SPEED_WARNING_FRACTION: f64 = 0.7;

/// Non-fatal remarks.
/// Heaviest hard spot (kg) the moving frame was run stably with on the EN 50318 line at 300 km/h,
/// at masts, beside them, at droppers and mid-span (5 kg at or near a mast diverged).
const MOVING_HARD_SPOT_MASS_TESTED: f64 = 3.0;

pub fn warnings(s: &Scenario) -> Vec<String> {
    let mut out = Vec::new();
    let wave = s.catenary.lowest_wave_speed();
    if s.load.speed > WAVE_SPEED_WARNING_FRACTION * wave {
        out.push(format!(
            "load.speed = {} m/s is {:.0} % of the lowest wave speed {wave:.1} m/s; EN 50119 limits operating speed to 70 %",
            s.load.speed,
            100.0 * s.load.speed / wave
        ));
    }
    if s.frame == Frame::Moving && !s.integrator.newmark().uses_history() && s.integrator.newmark().gamma <= 0.5 {
        out.push(
            "integrator.scheme has no numerical dissipation: in the moving frame, supports travelling through the mesh \
             excite the highest modes parametrically and the run may blow up; scheme = \"generalized_alpha\" with \
             spectral_radius <= 0.8 damps them (docs/moving-frame.md)"
                .to_string(),
        );
    }
    if let (Frame::Moving, Some(irr)) = (s.frame, &s.catenary.irregularity) {
        if let Some(spot) = irr.hard_spots.iter().find(|h| h.mass > MOVING_HARD_SPOT_MASS_TESTED) {
            out.push(format!(
                "catenary.irregularity.hard_spots: a {} kg hard spot in the moving frame; above {MOVING_HARD_SPOT_MASS_TESTED} kg \
                 a travelling point mass's convective term (v^2 m w'') can excite the mesh's highest modes (5 kg near \
                 a mast of the EN 50318 line at 300 km/h blows up); the resting frame has no such limit (docs/lines.md)",
                spot.mass
            ));
        }
    }
    let c = &s.catenary;
    for (key, wire) in
        [("catenary.carrier_wire.damping", &c.carrier_wire), ("catenary.contact_wire.damping", &c.contact_wire)]
    {
        // The damping ratio of the span's fundamental string mode, c / (2 rhoA omega_1) with
        // omega_1 = (pi / L) sqrt(T / rhoA): above 1 the wire cannot oscillate at all.
        let omega = std::f64::consts::PI / c.span_length * wire.wave_speed();
        let ratio = wire.damping / (2.0 * wire.mass_per_length * omega);
        if ratio > 1.0 {
            out.push(format!(
                "{key} = {} kg/(s m) damps the span's fundamental mode ({:.2} Hz) {ratio:.3e} times critically: the wire \
                 cannot oscillate (measured wire damping is a few per cent of critical)",
                wire.damping,
                omega / std::f64::consts::TAU
            ));
        }
    }
    let travel = s.load.speed * s.integrator.time_step;
    if travel > s.mesh.target_element_length {
        out.push(format!(
            "integrator.time_step = {} s: the pantograph moves {travel:.3} m a step at load.speed = {} m/s, more than one \
             element (mesh.target_element_length = {} m); the contact force is sampled coarser than the mesh resolves",
            s.integrator.time_step, s.load.speed, s.mesh.target_element_length
        ));
    }
    if let Scheme::Custom = s.integrator.scheme {
        let n = s.integrator.newmark();
        let (g, b) = (n.gamma, n.beta);
        if b < (2.0 * g + 1.0).powi(2) / 16.0 {
            out.push(format!("Newmark gamma = {g}, beta = {b} is only conditionally stable"));
        }
    }
    out
}
