//! The run's checks: load, pantograph, integrator, outputs.

use super::{non_negative, positive, within, Check};
use crate::scenario::pantograph::{HeadDrive, MAX_PANTOGRAPHS, MAX_STAGES};
use crate::scenario::{Frame, Scenario, Scheme};
use crate::ScenarioError;

pub(super) fn load(s: &Scenario) -> Check {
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

pub(super) fn pantograph(s: &Scenario) -> Check {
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
    train(s, p)
}

/// The pantographs of the train: how many, how far apart, and the one driven from outside.
fn train(s: &Scenario, p: &crate::scenario::PantographSpec) -> Check {
    if p.count == 0 || p.count > MAX_PANTOGRAPHS {
        return Err(ScenarioError::out_of_range("pantograph.count", p.count, format!("1 ..= {MAX_PANTOGRAPHS}")));
    }
    if let Some(r) = p.external {
        if s.frame != Frame::Moving {
            return Err(ScenarioError::inconsistent(
                "pantograph.external",
                "only with frame = \"moving\" (the real-time model a rig or a co-simulation drives)",
            ));
        }
        if r >= p.count {
            return Err(ScenarioError::out_of_range(
                "pantograph.external",
                r,
                format!("0 ..= {} (an index of the {} pantographs, 0 the leading one)", p.count - 1, p.count),
            ));
        }
    }
    if p.head == HeadDrive::Prescribed && p.count != 1 {
        return Err(ScenarioError::out_of_range(
            "pantograph.count",
            p.count,
            "1 with head = \"prescribed\" (the step API drives one head)",
        ));
    }
    if p.count > 1 {
        // Contact points closer than a pantograph's frame (about 2 m along the track) would be
        // pantographs built into each other; closer than an element, they would share one.
        let closest = MIN_PANTOGRAPH_SPACING.max(s.mesh.target_element_length);
        if p.spacing.is_nan() || p.spacing < closest {
            return Err(ScenarioError::out_of_range(
                "pantograph.spacing",
                p.spacing,
                format!(
                    ">= {closest} m with count > 1: the contact points would overlap (at least {MIN_PANTOGRAPH_SPACING} m, \
                     a pantograph frame's length, and one element, mesh.target_element_length)"
                ),
            ));
        }
        let last = s.load.start_position - (p.count - 1) as f64 * p.spacing;
        // The moving frame's domain covers the group; on a line its extent is checked with the line.
        if s.frame == Frame::Resting && last < 0.0 {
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

/// Closest spacing of two pantographs on a train (m): about the length of a pantograph's frame
/// along the track, so two contact points never coincide.
pub const MIN_PANTOGRAPH_SPACING: f64 = 2.0;

pub(super) fn integrator(s: &Scenario) -> Check {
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

pub(super) fn outputs(s: &Scenario) -> Check {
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
