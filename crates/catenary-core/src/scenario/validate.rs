//! Physical range and consistency checks of a parsed scenario. Each failure names the dotted key,
//! the value and the allowed range.

use super::pantograph::{MAX_PANTOGRAPHS, MAX_STAGES};
use super::{Frame, Scenario, Scheme, WireSpec};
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

fn wire(prefix: &str, w: &WireSpec) -> Check {
    positive(&format!("{prefix}.mass_per_length"), w.mass_per_length, "kg/m")?;
    non_negative(&format!("{prefix}.bending_stiffness"), w.bending_stiffness, "N m^2")?;
    positive(&format!("{prefix}.tension"), w.tension, "N")?;
    non_negative(&format!("{prefix}.damping"), w.damping, "kg/(s m)")?;
    within(&format!("{prefix}.stiffness_damping"), w.stiffness_damping, 0.0, 0.1, "s")
}

/// Checks every range and cross-setting constraint.
/// Largest support stiffness accepted (N/m).
const MAX_SUPPORT_STIFFNESS: f64 = 1.0e10;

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

pub fn validate(s: &Scenario) -> Check {
    let c = &s.catenary;
    within("catenary.span_length", c.span_length, 1.0, 1000.0, "m")?;
    within("catenary.encumbrance", c.encumbrance, 0.05, 10.0, "m")?;
    wire("catenary.carrier_wire", &c.carrier_wire)?;
    wire("catenary.contact_wire", &c.contact_wire)?;
    name(s)?;
    // Support stiffnesses: positive, and at most 1e10 N/m, four orders above the stiffest support
    // of the built-in lines; near 1e12 N/m the effective matrix loses the wires' ~1e4 N/m to
    // round-off and can no longer be factored.
    positive_at_most("catenary.masts.stiffness", c.masts.stiffness, MAX_SUPPORT_STIFFNESS, "N/m")?;
    droppers(s)?;
    frame(s)?;
    if let Some(arm) = &c.steady_arm {
        non_negative("catenary.steady_arm.mass", arm.mass, "kg")?;
        // Zero is allowed: a hinged steady arm registers the wire laterally and adds its mass only.
        within("catenary.steady_arm.stiffness", arm.stiffness, 0.0, MAX_SUPPORT_STIFFNESS, "N/m")?;
    }
    mesh(s)?;
    load(s)?;
    pantograph(s)?;
    integrator(s)?;
    outputs(s)
}

/// Speeds above this fraction of the lowest wave speed are warned about (EN 50119: 70 %).
pub const WAVE_SPEED_WARNING_FRACTION: f64 = 0.7;

fn frame(s: &Scenario) -> Check {
    let c = &s.catenary;
    match s.frame {
        Frame::Resting => {
            let spans = c.spans.ok_or_else(|| {
                ScenarioError::inconsistent(
                    "catenary.spans",
                    "required with frame = \"resting\" (the number of spans of the section)",
                )
            })?;
            if spans == 0 || spans > 10_000 {
                return Err(ScenarioError::out_of_range("catenary.spans", spans, "1 ..= 10000"));
            }
            if s.moving_frame.is_some() {
                return Err(ScenarioError::inconsistent("moving_frame", "only read with frame = \"moving\""));
            }
            Ok(())
        }
        Frame::Moving => {
            if c.spans.is_some() {
                return Err(ScenarioError::inconsistent(
                    "catenary.spans",
                    "not used with frame = \"moving\": the moving frame simulates an endless periodic catenary",
                ));
            }
            let m = s.moving_frame.as_ref().ok_or_else(|| {
                ScenarioError::inconsistent(
                    "moving_frame",
                    "table required with frame = \"moving\" (at least interior_length)",
                )
            })?;
            within(
                "moving_frame.interior_length",
                m.interior_length,
                2.0 * s.mesh.target_element_length.max(0.0),
                100.0 * c.span_length,
                "m",
            )?;
            within("moving_frame.sponge_length", m.sponge_length, 0.0, 100.0 * c.span_length, "m")?;
            within("moving_frame.trailing_sponge_damping", m.trailing_sponge_damping, 0.0, 1.0e5, "kg/(s m)")?;
            within("moving_frame.trailing_sponge_exponent", m.trailing_sponge_exponent, 0.0, 10.0, "")?;
            within("moving_frame.leading_sponge_damping", m.leading_sponge_damping, 0.0, 1.0e5, "kg/(s m)")?;
            within("moving_frame.leading_sponge_exponent", m.leading_sponge_exponent, 0.0, 10.0, "")?;
            within(
                "moving_frame.fade_length",
                m.fade_length,
                0.0,
                m.sponge_length + 0.5 * m.interior_length,
                "m (up to the sponge length plus half the interior)",
            )?;
            let wave = c.lowest_wave_speed();
            if s.load.speed.is_nan() || s.load.speed >= wave {
                return Err(ScenarioError::out_of_range("load.speed", s.load.speed, format!("< {wave:.2} m/s, the lowest wave speed sqrt(T / rhoA) of the wires: the moving-frame model needs T > rhoA v^2")));
            }
            Ok(())
        }
    }
}

/// Non-fatal remarks.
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
    if let Scheme::Custom = s.integrator.scheme {
        let n = s.integrator.newmark();
        let (g, b) = (n.gamma, n.beta);
        if b < (2.0 * g + 1.0).powi(2) / 16.0 {
            out.push(format!("Newmark gamma = {g}, beta = {b} is only conditionally stable"));
        }
    }
    out
}

fn droppers(s: &Scenario) -> Check {
    let c = &s.catenary;
    let d = &c.droppers;
    for (i, &x) in d.positions.iter().enumerate() {
        let key = format!("catenary.droppers.positions[{i}]");
        if !(x.is_finite() && x > 0.0 && x < c.span_length) {
            return Err(ScenarioError::out_of_range(
                &key,
                x,
                format!("strictly between 0 and the span length {} m", c.span_length),
            ));
        }
        if i > 0 && x <= d.positions[i - 1] {
            return Err(ScenarioError::out_of_range(
                &key,
                x,
                format!("> the previous position {} m (strictly increasing)", d.positions[i - 1]),
            ));
        }
    }
    positive_at_most("catenary.droppers.stiffness", d.stiffness, MAX_SUPPORT_STIFFNESS, "N/m")?;
    non_negative("catenary.droppers.clamp_mass_carrier", d.clamp_mass_carrier, "kg")?;
    non_negative("catenary.droppers.clamp_mass_contact", d.clamp_mass_contact, "kg")?;
    match (&d.unstretched_lengths, d.pre_sag) {
        (Some(_), Some(_)) => Err(ScenarioError::inconsistent(
            "catenary.droppers",
            "give either `unstretched_lengths` or `pre_sag` (the lengths are then computed), not both",
        )),
        (None, None) => Err(ScenarioError::inconsistent(
            "catenary.droppers",
            "missing `unstretched_lengths` (m, one per dropper) or `pre_sag` (m, target contact-wire sag at mid-span)",
        )),
        (Some(lengths), None) => {
            if lengths.len() != d.positions.len() {
                return Err(ScenarioError::inconsistent(
                    "catenary.droppers.unstretched_lengths",
                    format!("has {} entries, but there are {} dropper positions", lengths.len(), d.positions.len()),
                ));
            }
            for (i, &l) in lengths.iter().enumerate() {
                within(
                    &format!("catenary.droppers.unstretched_lengths[{i}]"),
                    l,
                    1e-3,
                    2.0 * c.encumbrance,
                    "m (up to twice the encumbrance)",
                )?;
            }
            Ok(())
        }
        (None, Some(pre_sag)) => within(
            "catenary.droppers.pre_sag",
            pre_sag,
            -0.1 * c.encumbrance,
            0.9 * c.encumbrance,
            "m (from -0.1 to 0.9 times the encumbrance)",
        ),
    }
}

fn mesh(s: &Scenario) -> Check {
    let spacing = s.catenary.smallest_dropper_spacing();
    let h = s.mesh.target_element_length;
    positive("mesh.target_element_length", h, "m")?;
    if h > spacing {
        return Err(ScenarioError::out_of_range(
            "mesh.target_element_length",
            h,
            format!("<= the smallest dropper spacing {spacing} m"),
        ));
    }
    let length = match (s.frame, &s.moving_frame) {
        (Frame::Moving, Some(m)) => m.domain_length(),
        _ => s.catenary.length(),
    };
    if length / h > 2.0e6 {
        return Err(ScenarioError::out_of_range(
            "mesh.target_element_length",
            h,
            format!(">= {} m (at most 2e6 elements on the {length} m domain)", length / 2.0e6),
        ));
    }
    Ok(())
}

fn load(s: &Scenario) -> Check {
    let l = &s.load;
    match (l.force, &s.pantograph) {
        (Some(force), None) => within("load.force", force, -1.0e5, 1.0e5, "N")?,
        (None, None) => {
            return Err(ScenarioError::inconsistent(
                "load.force",
                "required without a [pantograph] table (the prescribed upward force on the contact wire, N)",
            ))
        }
        (Some(_), Some(_)) => {
            return Err(ScenarioError::inconsistent(
                "load.force",
                "not used with a [pantograph] table: the contact force then follows from the contact; remove one",
            ))
        }
        (None, Some(_)) => {}
    }
    within("load.speed", l.speed, 0.0, 200.0, "m/s")?;
    if s.frame == Frame::Moving {
        return within("load.start_position", l.start_position, -1.0e9, 1.0e9, "m");
    }
    let length = s.catenary.length();
    within("load.start_position", l.start_position, 0.0, length, "m (on the catenary section)")?;
    let end = l.start_position + l.speed * s.integrator.duration;
    if end > length {
        let longest = if l.speed > 0.0 { (length - l.start_position) / l.speed } else { f64::INFINITY };
        return Err(ScenarioError::out_of_range(
            "integrator.duration",
            s.integrator.duration,
            format!("<= {longest:.6} s: the load must stay on the {length} m section (it would reach {end} m)"),
        ));
    }
    Ok(())
}

fn pantograph(s: &Scenario) -> Check {
    let Some(p) = &s.pantograph else { return Ok(()) };
    if p.stages.is_empty() || p.stages.len() > MAX_STAGES {
        return Err(ScenarioError::out_of_range(
            "pantograph.stages",
            format!("{} stages", p.stages.len()),
            format!("1 ..= {MAX_STAGES} stages (head first)"),
        ));
    }
    for (i, stage) in p.stages.iter().enumerate() {
        positive(&format!("pantograph.stages[{i}].mass"), stage.mass, "kg")?;
        within(&format!("pantograph.stages[{i}].stiffness"), stage.stiffness, 0.0, 1.0e9, "N/m")?;
        non_negative(&format!("pantograph.stages[{i}].damping"), stage.damping, "N s/m")?;
    }
    within("pantograph.static_uplift_force", p.static_uplift_force, 0.0, 1.0e4, "N")?;
    let a = &p.aerodynamic_uplift;
    for (key, value) in [("quadratic", a.quadratic), ("linear", a.linear), ("constant", a.constant)] {
        within(&format!("pantograph.aerodynamic_uplift.{key}"), value, -1.0e4, 1.0e4, "")?;
    }
    let total = p.total_uplift(s.load.speed);
    if !(total.is_finite() && total >= 0.0) {
        return Err(ScenarioError::inconsistent(
            "pantograph.aerodynamic_uplift",
            format!("static plus aerodynamic uplift at {} m/s is {total} N; it must be >= 0 N", s.load.speed),
        ));
    }
    within("pantograph.contact_stiffness", p.contact_stiffness, 1.0, 1.0e9, "N/m")?;
    let max_count = if s.frame == Frame::Moving { 1 } else { MAX_PANTOGRAPHS };
    if p.count == 0 || p.count > max_count {
        let why =
            if s.frame == Frame::Moving { " (the moving frame holds one pantograph at its fixed point)" } else { "" };
        return Err(ScenarioError::out_of_range("pantograph.count", p.count, format!("1 ..= {max_count}{why}")));
    }
    if p.count > 1 {
        positive("pantograph.spacing", p.spacing, "m")?;
        let last = s.load.start_position - (p.count - 1) as f64 * p.spacing;
        if last < 0.0 {
            return Err(ScenarioError::out_of_range(
                "pantograph.spacing",
                p.spacing,
                format!(
                    "<= {} m: the trailing pantograph would start at {last} m, off the section",
                    s.load.start_position / (p.count - 1) as f64
                ),
            ));
        }
    } else {
        non_negative("pantograph.spacing", p.spacing, "m")?;
    }
    Ok(())
}

fn integrator(s: &Scenario) -> Check {
    let i = &s.integrator;
    within("integrator.time_step", i.time_step, 1e-7, 1.0, "s")?;
    positive("integrator.duration", i.duration, "s")?;
    if i.duration < i.time_step {
        return Err(ScenarioError::out_of_range(
            "integrator.duration",
            i.duration,
            format!(">= the time step {} s", i.time_step),
        ));
    }
    let steps = i.duration / i.time_step;
    if steps > 1.0e9 {
        return Err(ScenarioError::out_of_range(
            "integrator.duration",
            i.duration,
            format!("<= {} s (at most 1e9 steps)", 1.0e9 * i.time_step),
        ));
    }
    positive("integrator.divergence_limit", i.divergence_limit, "m")?;
    within("integrator.divergence_force_factor", i.divergence_force_factor, 2.0, 1e6, "")?;
    if i.max_active_set_iterations == 0 || i.max_active_set_iterations > 1000 {
        return Err(ScenarioError::out_of_range(
            "integrator.max_active_set_iterations",
            i.max_active_set_iterations,
            "1 ..= 1000",
        ));
    }
    if i.spectral_radius.is_some() && i.scheme != Scheme::GeneralizedAlpha {
        return Err(ScenarioError::inconsistent(
            "integrator.spectral_radius",
            "only read with scheme = \"generalized_alpha\": when changing the scheme, remove it too \
             (on the command line: --set integrator.spectral_radius=)",
        ));
    }
    if let Some(rho) = i.spectral_radius {
        within("integrator.spectral_radius", rho, 0.0, 1.0, "")?;
    }
    match i.scheme {
        Scheme::Custom => {
            let gamma = i.gamma.ok_or_else(|| {
                ScenarioError::inconsistent(
                    "integrator.gamma",
                    "required with scheme = \"custom\" (with integrator.beta; e.g. --set integrator.gamma=0.5 --set integrator.beta=0.25)",
                )
            })?;
            let beta = i.beta.ok_or_else(|| {
                ScenarioError::inconsistent(
                    "integrator.beta",
                    "required with scheme = \"custom\" (with integrator.gamma)",
                )
            })?;
            within("integrator.gamma", gamma, 0.5, 1.0, "")?;
            if !(beta.is_finite() && beta > 0.0 && beta <= 0.5) {
                return Err(ScenarioError::out_of_range("integrator.beta", beta, "0 < beta <= 0.5"));
            }
            Ok(())
        }
        _ => {
            if i.gamma.is_some() || i.beta.is_some() {
                Err(ScenarioError::inconsistent(
                    "integrator",
                    "`gamma` and `beta` are only read with scheme = \"custom\": when changing the scheme, remove them too \
                     (on the command line: --set integrator.gamma= --set integrator.beta=)",
                ))
            } else {
                Ok(())
            }
        }
    }
}

fn outputs(s: &Scenario) -> Check {
    if let Some(interval) = s.outputs.sample_interval {
        let dt = s.integrator.time_step;
        let ratio = interval / dt;
        if !(interval.is_finite() && ratio >= 1.0 - 1e-9 && (ratio - ratio.round()).abs() < 1e-6 * ratio.max(1.0)) {
            return Err(ScenarioError::out_of_range(
                "outputs.sample_interval",
                interval,
                format!("a whole multiple of the time step {dt} s"),
            ));
        }
    }
    if let Some(signals) = &s.outputs.signals {
        if signals.is_empty() {
            return Err(ScenarioError::out_of_range("outputs.signals", "[]", "at least one signal"));
        }
    }
    Ok(())
}
