//! The run's checks: load, pantograph, integrator, outputs.

use super::{positive, within, Check};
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

/// The pantograph must not pass a dropper between two steps: the contact force could not see the
/// span's dropper pattern at all (droppers 0.5 m apart at 100 m/s in 10 ms steps).
fn step_within_dropper_spacing(s: &Scenario) -> Check {
    let (dt, v) = (s.integrator.time_step, s.load.speed);
    let spacing = s.catenary.smallest_dropper_spacing();
    if v > 0.0 && v * dt > spacing {
        return Err(ScenarioError::out_of_range(
            "integrator.time_step",
            dt,
            format!(
                "<= {:.4e} s: at load.speed = {v} m/s a step moves {:.3} m, more than the smallest dropper spacing {spacing} m",
                spacing / v,
                v * dt
            ),
        ));
    }
    Ok(())
}

pub(super) fn integrator(s: &Scenario) -> Check {
    let i = &s.integrator;
    within(
        "integrator.time_step",
        i.time_step,
        1e-7,
        crate::scenario::integrator::MAX_TIME_STEP_S,
        "s (five steps a period of the 20 Hz band EN 50318 evaluates the contact force in)",
    )?;
    step_within_dropper_spacing(s)?;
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
