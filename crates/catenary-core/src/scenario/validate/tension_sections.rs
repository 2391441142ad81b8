//! `[[catenary.tension_sections]]`: each section is a valid line of its own, the sections follow
//! each other and overlap with room for the wires, and the run starts where one wire is present.

use super::{line, within, Check};
use crate::scenario::{Frame, Scenario};
use crate::ScenarioError;

/// The error of a section's spans checked as a `[catenary.line]`, named under the section's key.
fn in_section(err: ScenarioError, k: usize) -> ScenarioError {
    let rename = |key: String| key.replacen("catenary.line", &format!("catenary.tension_sections[{k}]"), 1);
    match err {
        ScenarioError::OutOfRange { key, value, allowed } => {
            ScenarioError::OutOfRange { key: rename(key), value, allowed }
        }
        ScenarioError::Inconsistent { key, message } => ScenarioError::Inconsistent { key: rename(key), message },
        ScenarioError::Invalid { key, message } => ScenarioError::Invalid { key: rename(key), message },
        other => other,
    }
}

pub(super) fn tension_sections(s: &Scenario) -> Check {
    let c = &s.catenary;
    let Some(sections) = &c.tension_sections else { return Ok(()) };
    if s.frame != Frame::Resting {
        return Err(ScenarioError::inconsistent(
            "catenary.tension_sections",
            "not yet in the moving frame: its wires are one pair per domain; run overlaps in the resting frame",
        ));
    }
    for (key, given) in [
        ("catenary.spans", c.spans.is_some()),
        ("catenary.line", c.line.is_some()),
        ("catenary.stitch_wire", c.stitch_wire.is_some()),
        ("catenary.irregularity", c.irregularity.is_some()),
    ] {
        if given {
            return Err(ScenarioError::inconsistent(
                key,
                "not with catenary.tension_sections (each section gives its own spans; stitch wires and \
                 irregularities are not yet modelled on tension sections)",
            ));
        }
    }
    if s.pantograph.is_none() {
        return Err(ScenarioError::inconsistent(
            "catenary.tension_sections",
            "needs a [pantograph]: in an overlap its head meets both contact wires (a prescribed force would have to \
             choose one)",
        ));
    }
    if sections.len() < 2 || sections.len() > 100 {
        return Err(ScenarioError::out_of_range(
            "catenary.tension_sections",
            format!("{} sections", sections.len()),
            "2 ..= 100 sections (one section is a [catenary.line])",
        ));
    }
    for (k, section) in sections.iter().enumerate() {
        let key = |name: &str| format!("catenary.tension_sections[{k}].{name}");
        within(&key("anchor_height"), section.anchor_height, 0.05, 2.0, "m")?;
        if section.spans.len() < 2 || section.spans.len() > 1000 {
            return Err(ScenarioError::out_of_range(
                &key("spans"),
                format!("{} spans", section.spans.len()),
                "2 ..= 1000 spans",
            ));
        }
        if section.spans[0].contact_wire_height != 0.0 {
            return Err(ScenarioError::inconsistent(
                &key("spans[0].contact_wire_height"),
                "not at the section's first support, its anchor (at anchor_height)",
            ));
        }
        let alone = Scenario { catenary: section.as_catenary(c), ..s.clone() };
        line::line(&alone).map_err(|e| in_section(e, k))?;
    }
    overlaps(s)
}

/// Sections in line order, each starting inside the previous one (an overlap) with room for the
/// wires to cross (at least one span of each), and ending before the one after next starts.
fn overlaps(s: &Scenario) -> Check {
    let c = &s.catenary;
    let sections = c.tension_sections.as_ref().expect("checked");
    let span = c.span_length;
    within("catenary.tension_sections[0].start", sections[0].start, 0.0, 0.0, "m (the first section starts the line)")?;
    for (k, pair) in sections.windows(2).enumerate() {
        let (before, after) = (&pair[0], &pair[1]);
        let key = format!("catenary.tension_sections[{}].start", k + 1);
        // Room: the overlap holds a whole span of each section, so that the wire leaving running
        // can rise to its anchor and the one entering can come down into running.
        let shortest = |t: &crate::scenario::TensionSection| {
            t.spans.iter().map(|x| x.length.unwrap_or(span)).fold(f64::INFINITY, f64::min)
        };
        let room = shortest(before).max(shortest(after));
        let (lo, hi) = (before.start, before.end(span) - room);
        if !(after.start > lo && after.start <= hi) {
            return Err(ScenarioError::out_of_range(
                &key,
                after.start,
                format!(
                    "{lo} < start <= {hi} m: inside the previous section, which ends at {} m, with an overlap of at least \
                     {room} m (a span of each section: room for the wires to cross)",
                    before.end(span)
                ),
            ));
        }
        if let Some(next) = sections.get(k + 2) {
            if next.start < before.end(span) {
                return Err(ScenarioError::out_of_range(
                    &format!("catenary.tension_sections[{}].start", k + 2),
                    next.start,
                    format!(
                        ">= {} m: after section {k} ends (at most two contact wires at any point)",
                        before.end(span)
                    ),
                ));
            }
        }
    }
    starts_on_one_wire(s)
}

/// The pantographs start at rest on one wire: outside the overlaps, on the line.
fn starts_on_one_wire(s: &Scenario) -> Check {
    let c = &s.catenary;
    let sections = c.tension_sections.as_ref().expect("checked");
    for x in s.pantograph_positions() {
        let wires = sections.iter().filter(|t| x >= t.start && x <= t.end(c.span_length)).count();
        if wires != 1 {
            return Err(ScenarioError::out_of_range(
                "load.start_position",
                s.load.start_position,
                format!(
                    "a start where every pantograph is under one contact wire: one would start at {x} m, {}",
                    if wires == 0 { "off the line" } else { "in an overlap" }
                ),
            ));
        }
    }
    Ok(())
}
