//! `[catenary.stitch_wire]`'s checks: its wire, and a length that fits every span with no dropper
//! at a clamp.

use super::{positive_at_most, within, Check};
use crate::scenario::Scenario;
use crate::ScenarioError;

/// How close a dropper may come to a stitch wire's clamp (m): nearer, it is ambiguous which wire
/// it hangs from.
const CLAMP_CLEARANCE: f64 = 0.01;

pub(super) fn stitch_wire(s: &Scenario) -> Check {
    let c = &s.catenary;
    let Some(w) = &c.stitch_wire else { return Ok(()) };
    positive_at_most("catenary.stitch_wire.tension", w.tension, 1.0e6, "N")?;
    positive_at_most("catenary.stitch_wire.mass_per_length", w.mass_per_length, 100.0, "kg/m")?;
    within("catenary.stitch_wire.clamp_mass", w.clamp_mass, 0.0, 100.0, "kg")?;
    let spans = c.span_geometry();
    let shortest = spans.iter().map(|(l, _)| *l).fold(f64::INFINITY, f64::min);
    // Two stitch wires meet in a span no shorter than the wire: it must fit between two supports.
    within("catenary.stitch_wire.length", w.length, 1.0, shortest, "m (up to the shortest span's length)")?;
    let half = 0.5 * w.length;
    for (k, (length, positions)) in spans.iter().enumerate() {
        for (i, &x) in positions.iter().enumerate() {
            if (x - half).abs() < CLAMP_CLEARANCE || (length - half - x).abs() < CLAMP_CLEARANCE {
                let key = match &c.line {
                    Some(line) if line.spans[k].dropper_positions.is_some() => {
                        format!("catenary.line.spans[{k}].dropper_positions[{i}]")
                    }
                    _ => format!("catenary.droppers.positions[{i}]"),
                };
                return Err(ScenarioError::out_of_range(
                    &key,
                    x,
                    format!(
                        "at least {CLAMP_CLEARANCE} m from the stitch wire's clamps at {half} m from the supports \
                         (catenary.stitch_wire.length = {} m)",
                        w.length
                    ),
                ));
            }
        }
    }
    Ok(())
}
