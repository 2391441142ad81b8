//! `[catenary.line]`'s checks: each span's length, heights and droppers, one design for the whole
//! line, and a moving-frame run that stays on the line.

use super::{within, Check};
use crate::scenario::{Catenary, Frame, LineSpan, Scenario};
use crate::ScenarioError;

pub(super) fn line(s: &Scenario) -> Check {
    let c = &s.catenary;
    let Some(line) = &c.line else { return Ok(()) };
    if c.spans.is_some() {
        return Err(ScenarioError::inconsistent(
            "catenary.spans",
            "not used with a [catenary.line]: the line's spans are the section (remove one)",
        ));
    }
    if line.spans.is_empty() || line.spans.len() > 10_000 {
        return Err(ScenarioError::out_of_range(
            "catenary.line.spans",
            format!("{} spans", line.spans.len()),
            "1 ..= 10000 spans",
        ));
    }
    for (k, span) in line.spans.iter().enumerate() {
        self::span(c, k, span)?;
    }
    moving_run(s)
}

fn span(c: &Catenary, k: usize, span: &LineSpan) -> Check {
    let key = |name: &str| format!("catenary.line.spans[{k}].{name}");
    let length = span.length.unwrap_or(c.span_length);
    within(&key("length"), length, 1.0, 1000.0, "m")?;
    within(&key("contact_wire_height"), span.contact_wire_height, -2.0, 2.0, "m")?;
    let encumbrance = span.encumbrance.unwrap_or(c.encumbrance);
    within(&key("encumbrance"), encumbrance, 0.05, 10.0, "m")?;
    if k == 0 && (span.contact_wire_height != 0.0 || encumbrance != c.encumbrance) {
        return Err(ScenarioError::inconsistent(
            &key("contact_wire_height"),
            format!(
                "the line's first support is its anchor, at the reference heights (contact wire 0 m, system height \
                 catenary.encumbrance = {} m); measure heights from the line's ends",
                c.encumbrance
            ),
        ));
    }
    let (positions, positions_key) = match &span.dropper_positions {
        Some(p) => (p.as_slice(), key("dropper_positions")),
        None => (c.droppers.positions.as_slice(), "catenary.droppers.positions".to_string()),
    };
    for (i, &x) in positions.iter().enumerate() {
        if !(x.is_finite() && x > 0.0 && x < length) {
            return Err(ScenarioError::out_of_range(
                &format!("{positions_key}[{i}]"),
                x,
                format!("strictly between 0 and the length {length} m of span {k}"),
            ));
        }
        if i > 0 && x <= positions[i - 1] {
            return Err(ScenarioError::out_of_range(
                &format!("{positions_key}[{i}]"),
                x,
                format!("> the previous position {} m (strictly increasing)", positions[i - 1]),
            ));
        }
    }
    design(c, k, span, positions.len(), encumbrance)
}

/// One design for the whole line (lengths given, or designed from a pre-sag), each table with one
/// entry per dropper of the span, each value in range.
fn design(c: &Catenary, k: usize, span: &LineSpan, droppers: usize, encumbrance: f64) -> Check {
    let key = |name: &str| format!("catenary.line.spans[{k}].{name}");
    let own = [span.unstretched_lengths.is_some(), span.pre_sag.is_some(), span.pre_sag_at_droppers.is_some()];
    if own.iter().filter(|&&g| g).count() > 1 {
        return Err(ScenarioError::inconsistent(
            &format!("catenary.line.spans[{k}]"),
            "give at most one of `unstretched_lengths`, `pre_sag` and `pre_sag_at_droppers`",
        ));
    }
    let line_designed = c.droppers.pre_sag_design().is_some();
    if line_designed && span.unstretched_lengths.is_some() {
        return Err(ScenarioError::inconsistent(
            &key("unstretched_lengths"),
            "the line's droppers are designed from a pre-sag (catenary.droppers): give the span's `pre_sag` or \
             `pre_sag_at_droppers`",
        ));
    }
    if !line_designed && (span.pre_sag.is_some() || span.pre_sag_at_droppers.is_some()) {
        return Err(ScenarioError::inconsistent(
            &key("pre_sag"),
            "the line's dropper lengths are given (catenary.droppers.unstretched_lengths): give the span's \
             `unstretched_lengths`",
        ));
    }
    let sag = (-0.1 * encumbrance, 0.9 * encumbrance, "m (from -0.1 to 0.9 times the span's system height)");
    if let Some(sag_mid) = span.pre_sag {
        return within(&key("pre_sag"), sag_mid, sag.0, sag.1, sag.2);
    }
    // The span's own table, or the line's when the span keeps its droppers' count.
    let table = |own: &Option<Vec<f64>>, line: &Option<Vec<f64>>, name: &str| -> Option<(Vec<f64>, String)> {
        own.clone()
            .map(|t| (t, key(name)))
            .or_else(|| line.clone().map(|t| (t, format!("catenary.droppers.{name} (for span {k})"))))
    };
    if span.pre_sag.is_none() && span.pre_sag_at_droppers.is_none() && c.droppers.pre_sag.is_some() {
        return Ok(());
    }
    if let Some((t, name)) = table(&span.pre_sag_at_droppers, &c.droppers.pre_sag_at_droppers, "pre_sag_at_droppers") {
        count(&name, t.len(), droppers)?;
        for (i, &y) in t.iter().enumerate() {
            within(&format!("{name}[{i}]"), y, sag.0, sag.1, sag.2)?;
        }
    }
    if let Some((t, name)) = table(&span.unstretched_lengths, &c.droppers.unstretched_lengths, "unstretched_lengths") {
        count(&name, t.len(), droppers)?;
        for (i, &l) in t.iter().enumerate() {
            within(&format!("{name}[{i}]"), l, 1e-3, 2.0 * encumbrance, "m (up to twice the span's system height)")?;
        }
    }
    Ok(())
}

fn count(key: &str, values: usize, droppers: usize) -> Check {
    if values != droppers {
        return Err(ScenarioError::inconsistent(
            key,
            format!("has {values} entries, but the span has {droppers} droppers"),
        ));
    }
    Ok(())
}

/// A moving-frame domain travels along the line: it must be on the line from start to end, unless
/// the line repeats (then hard spots, which are not periodic, are not yet supported on it).
fn moving_run(s: &Scenario) -> Check {
    let (Frame::Moving, Some(_)) = (s.frame, &s.moving_frame) else { return Ok(()) };
    if s.catenary.line.as_ref().is_some_and(|l| l.repeat) {
        if s.catenary.irregularity.as_ref().is_some_and(|i| !i.hard_spots.is_empty()) {
            return Err(ScenarioError::inconsistent(
                "catenary.irregularity.hard_spots",
                "not yet on a repeated line in the moving frame (catenary.line.repeat = true): its statics are \
                 periodic, a hard spot is not; run the line once (repeat = false) or in the resting frame",
            ));
        }
        return Ok(());
    }
    let length = s.catenary.length();
    let domain = s.moving_domain().expect("the moving frame");
    let p = s.load.start_position;
    let (behind, ahead) = (p - domain.start, domain.end - p);
    within(
        "load.start_position",
        p,
        behind,
        (length - ahead).max(behind),
        &format!("m (the {:.1} m domain on the {length} m line)", domain.length()),
    )?;
    let end = domain.end + s.load.speed * s.integrator.duration;
    if end > length {
        let longest = if s.load.speed > 0.0 { (length - domain.end) / s.load.speed } else { f64::INFINITY };
        return Err(ScenarioError::out_of_range(
            "integrator.duration",
            s.integrator.duration,
            format!("<= {longest:.6} s: the moving domain must stay on the {length} m line (it would reach {end} m)"),
        ));
    }
    Ok(())
}
