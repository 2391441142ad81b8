//! `[pantograph]`: each pantograph's design, and the train's: how many, how far apart, and the
//! one driven from outside.

use super::{non_negative, positive, within, Check};
use crate::scenario::pantograph::{HeadDrive, PantographSpec, MAX_PANTOGRAPHS, MAX_STAGES};
use crate::scenario::{Frame, Scenario};
use crate::ScenarioError;

/// Closest spacing of two pantographs on a train (m): about the length of a pantograph's frame
/// along the track, so two contact points never coincide.
pub const MIN_PANTOGRAPH_SPACING: f64 = 2.0;

pub(super) fn pantograph(s: &Scenario) -> Check {
    let Some(p) = &s.pantograph else { return Ok(()) };
    if p.trailing.len() >= MAX_PANTOGRAPHS {
        return Err(ScenarioError::out_of_range(
            "pantograph.trailing",
            format!("{} entries", p.trailing.len()),
            format!("at most {} (at most {MAX_PANTOGRAPHS} pantographs)", MAX_PANTOGRAPHS - 1),
        ));
    }
    for j in 0..p.pantograph_count().min(MAX_PANTOGRAPHS) {
        // The leading pantograph's keys, or a trailing entry's (its own values; the rest are the
        // leading one's, checked with it).
        let prefix = if j == 0 { "pantograph".to_string() } else { format!("pantograph.trailing[{}]", j - 1) };
        let own = |key: &str| -> String {
            let given = j == 0 || p.trailing.get(j - 1).is_some_and(|t| trailing_gives(t, key));
            if given {
                format!("{prefix}.{key}")
            } else {
                format!("pantograph.{key}")
            }
        };
        if j == 0 || !p.trailing.is_empty() {
            design(s, &p.design(j), &own)?;
        }
    }
    train(s, p)
}

fn trailing_gives(t: &crate::scenario::TrailingPantograph, key: &str) -> bool {
    match key.split(['.', '[']).next().unwrap_or(key) {
        "stages" => t.stages.is_some(),
        "static_uplift_force" => t.static_uplift_force.is_some(),
        "aerodynamic_uplift" => t.aerodynamic_uplift.is_some(),
        "contact_stiffness" => t.contact_stiffness.is_some(),
        _ => false,
    }
}

/// One pantograph's design; `key` names a value where the scenario gives it.
fn design(s: &Scenario, p: &PantographSpec, key: &dyn Fn(&str) -> String) -> Check {
    if p.stages.is_empty() || p.stages.len() > MAX_STAGES {
        return Err(ScenarioError::out_of_range(
            &key("stages"),
            format!("{} stages", p.stages.len()),
            format!("1 ..= {MAX_STAGES} stages (head first)"),
        ));
    }
    for (i, stage) in p.stages.iter().enumerate() {
        positive(&key(&format!("stages[{i}].mass")), stage.mass, "kg")?;
        within(&key(&format!("stages[{i}].stiffness")), stage.stiffness, 0.0, 1.0e9, "N/m")?;
        non_negative(&key(&format!("stages[{i}].damping")), stage.damping, "N s/m")?;
    }
    within(&key("static_uplift_force"), p.static_uplift_force, 0.0, 1.0e4, "N")?;
    let a = &p.aerodynamic_uplift;
    for (name, value) in [("quadratic", a.quadratic), ("linear", a.linear), ("constant", a.constant)] {
        within(&key(&format!("aerodynamic_uplift.{name}")), value, -1.0e4, 1.0e4, "")?;
    }
    let total = p.total_uplift(s.load.speed);
    if !(total.is_finite() && total >= 0.0) {
        return Err(ScenarioError::inconsistent(
            &key("aerodynamic_uplift"),
            format!("static plus aerodynamic uplift at {} m/s is {total} N; it must be >= 0 N", s.load.speed),
        ));
    }
    within(&key("contact_stiffness"), p.contact_stiffness, 1.0, 1.0e9, "N/m")
}

/// The pantographs of the train: how many, how far apart, and the one driven from outside.
fn train(s: &Scenario, p: &PantographSpec) -> Check {
    if p.count == 0 || p.count > MAX_PANTOGRAPHS {
        return Err(ScenarioError::out_of_range("pantograph.count", p.count, format!("1 ..= {MAX_PANTOGRAPHS}")));
    }
    non_negative("pantograph.spacing", p.spacing, "m")?;
    if !p.trailing.is_empty() && (p.count != 1 || p.spacing != 0.0) {
        return Err(ScenarioError::inconsistent(
            if p.count != 1 { "pantograph.count" } else { "pantograph.spacing" },
            "not with pantograph.trailing, which lists the pantographs behind the leading one with their distances: \
             leave count and spacing out",
        ));
    }
    let count = p.pantograph_count();
    if let Some(r) = p.external {
        if s.frame != Frame::Moving {
            return Err(ScenarioError::inconsistent(
                "pantograph.external",
                "only with frame = \"moving\" (the real-time model a rig or a co-simulation drives)",
            ));
        }
        if r >= count {
            return Err(ScenarioError::out_of_range(
                "pantograph.external",
                r,
                format!("0 ..= {} (an index of the {count} pantographs, 0 the leading one)", count - 1),
            ));
        }
    }
    if p.head == HeadDrive::Prescribed && count != 1 {
        return Err(ScenarioError::out_of_range(
            "pantograph.count",
            count,
            "1 with head = \"prescribed\" (the step API drives one head)",
        ));
    }
    if count == 1 {
        return Ok(());
    }
    distances(s, p)
}

/// Each pantograph at least a frame's length and an element behind the one before it, and, in
/// the resting frame, starting on the section.
fn distances(s: &Scenario, p: &PantographSpec) -> Check {
    // Contact points closer than a pantograph's frame (about 2 m along the track) would be
    // pantographs built into each other; closer than an element, they would share one.
    let closest = MIN_PANTOGRAPH_SPACING.max(s.mesh.target_element_length);
    let distances = p.distances();
    for (j, pair) in distances.windows(2).enumerate() {
        let (key, value) = match p.trailing.is_empty() {
            true => ("pantograph.spacing".to_string(), p.spacing),
            false => (format!("pantograph.trailing[{j}].distance"), pair[1]),
        };
        let gap = pair[1] - pair[0];
        if gap.is_nan() || gap < closest {
            return Err(ScenarioError::out_of_range(
                &key,
                value,
                format!(
                    "{} >= {closest} m: the contact points would overlap (at least {MIN_PANTOGRAPH_SPACING} m, a \
                     pantograph frame's length, and one element, mesh.target_element_length)",
                    if p.trailing.is_empty() { "with count > 1,".to_string() } else { format!("{} m +", pair[0]) }
                ),
            ));
        }
    }
    let behind = *distances.last().expect("two or more");
    let last = s.load.start_position - behind;
    // The moving frame's domain covers the train; on a line its extent is checked with the line.
    if s.frame == Frame::Resting && last < 0.0 {
        let key = if p.trailing.is_empty() { "pantograph.spacing" } else { "load.start_position" };
        let value = if p.trailing.is_empty() { p.spacing } else { s.load.start_position };
        return Err(ScenarioError::out_of_range(
            key,
            value,
            format!(
                "{}: the trailing pantograph would start at {last} m, off the section",
                if p.trailing.is_empty() {
                    format!("<= {} m", s.load.start_position / (distances.len() - 1) as f64)
                } else {
                    format!(">= {behind} m")
                }
            ),
        ));
    }
    Ok(())
}
