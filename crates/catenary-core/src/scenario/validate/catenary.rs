//! The catenary's checks: wires, droppers, the mesh, the irregularity.

use super::{non_negative, positive, positive_at_most, within, Check, MAX_SUPPORT_STIFFNESS};
use crate::scenario::SteadyArm;
use crate::scenario::{Frame, Scenario, WireSpec};
use crate::ScenarioError;

/// Lightest and heaviest wire (kg/m): contact and carrier wires weigh 0.5 to 1.5 kg/m; below a
/// gram per metre the mass matrix is singular to round-off beside the clamps' masses.
const WIRE_MASS_PER_LENGTH: (f64, f64) = (1e-3, 1e3);
/// Stiffest wire in bending (N m^2): a contact wire has 100 to 200, a rigid conductor rail's profile
/// 2e5; at 1e30 the static stiffness lost the tension to round-off (a singular matrix).
const MAX_WIRE_BENDING_STIFFNESS: f64 = 1e6;

pub(super) fn wire(prefix: &str, w: &WireSpec) -> Check {
    let (lightest, heaviest) = WIRE_MASS_PER_LENGTH;
    within(&format!("{prefix}.mass_per_length"), w.mass_per_length, lightest, heaviest, "kg/m")?;
    within(&format!("{prefix}.bending_stiffness"), w.bending_stiffness, 0.0, MAX_WIRE_BENDING_STIFFNESS, "N m^2")?;
    positive(&format!("{prefix}.tension"), w.tension, "N")?;
    non_negative(&format!("{prefix}.damping"), w.damping, "kg/(s m)")?;
    within(&format!("{prefix}.stiffness_damping"), w.stiffness_damping, 0.0, 0.1, "s")
}

pub(super) fn droppers(s: &Scenario) -> Check {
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
    if let Some(k) = d.stiffness {
        positive_at_most("catenary.droppers.stiffness", k, MAX_SUPPORT_STIFFNESS, "N/m")?;
    }
    if let Some(ea) = d.axial_rigidity {
        positive_at_most("catenary.droppers.axial_rigidity", ea, MAX_SUPPORT_STIFFNESS, "N")?;
    }
    match (d.stiffness, d.axial_rigidity) {
        (Some(_), None) | (None, Some(_)) => {}
        (Some(_), Some(_)) => {
            return Err(ScenarioError::inconsistent(
                "catenary.droppers",
                "give either `stiffness` (N/m, every dropper) or `axial_rigidity` (EA in N, stiffness EA / length), not both",
            ))
        }
        (None, None) => {
            return Err(ScenarioError::inconsistent(
                "catenary.droppers",
                "missing `stiffness` (N/m, every dropper) or `axial_rigidity` (EA in N, stiffness EA / length)",
            ))
        }
    }
    within("catenary.droppers.mass_per_length", d.mass_per_length, 0.0, 10.0, "kg/m")?;
    if let Some(kc) = d.compression_stiffness {
        within("catenary.droppers.compression_stiffness", kc, 0.0, MAX_SUPPORT_STIFFNESS, "N/m")?;
    }
    match (d.kind, d.compression_stiffness) {
        (crate::scenario::DropperKind::Bilinear, Some(_)) => {}
        (crate::scenario::DropperKind::Bilinear, None) => {
            return Err(ScenarioError::inconsistent(
                "catenary.droppers.compression_stiffness",
                "missing: a bilinear dropper needs its stiffness in compression (N/m; 0 is a one-sided dropper)",
            ))
        }
        (_, Some(_)) => {
            return Err(ScenarioError::inconsistent(
                "catenary.droppers.compression_stiffness",
                "is for kind = \"bilinear\" only (one_sided: none in compression; two_sided: the same as in tension)",
            ))
        }
        (_, None) => {}
    }
    non_negative("catenary.droppers.clamp_mass_carrier", d.clamp_mass_carrier, "kg")?;
    non_negative("catenary.droppers.clamp_mass_contact", d.clamp_mass_contact, "kg")?;
    dropper_lengths(c, s.load.gravity)
}

/// One per dropper: `values` has as many entries as there are dropper positions.
fn one_per_dropper(key: &str, values: &[f64], droppers: usize) -> Check {
    one_per(key, values.len(), droppers, "dropper positions")
}

/// Exactly one of the given lengths and the two pre-sag designs, each in its range.
fn dropper_lengths(c: &crate::scenario::Catenary, gravity: bool) -> Check {
    let d = &c.droppers;
    let given = [d.unstretched_lengths.is_some(), d.pre_sag.is_some(), d.pre_sag_at_droppers.is_some()];
    match given.iter().filter(|&&g| g).count() {
        0 => {
            return Err(ScenarioError::inconsistent(
                "catenary.droppers",
                "missing `unstretched_lengths` (m, one per dropper), `pre_sag` (m, target contact-wire sag at mid-span) \
                 or `pre_sag_at_droppers` (m, one target per dropper)",
            ))
        }
        1 => {}
        _ => {
            return Err(ScenarioError::inconsistent(
                "catenary.droppers",
                "give one of `unstretched_lengths`, `pre_sag` and `pre_sag_at_droppers` (the lengths are computed from a pre-sag)",
            ))
        }
    }
    let n = d.positions.len();
    let sag_range = (-0.1 * c.encumbrance, 0.9 * c.encumbrance, "m (from -0.1 to 0.9 times the encumbrance)");
    if let Some(lengths) = &d.unstretched_lengths {
        one_per_dropper("catenary.droppers.unstretched_lengths", lengths, n)?;
        for (i, &l) in lengths.iter().enumerate() {
            let key = format!("catenary.droppers.unstretched_lengths[{i}]");
            // Between masts of equal height the carrier wire sags below its support under its own
            // weight, so a dropper spans less than the system height: one longer than the
            // encumbrance hangs the contact wire below its own supports, and with gravity one as
            // long as it too (without gravity the carrier is straight: equal is the limit).
            let too_long = if gravity { l >= c.encumbrance } else { l > c.encumbrance };
            if !(l.is_finite() && l >= 1e-3) || too_long {
                let bound = if gravity { "<" } else { "<=" };
                return Err(ScenarioError::out_of_range(
                    &key,
                    l,
                    format!(
                        "1e-3 .. {bound} catenary.encumbrance = {} m (between masts the carrier wire sags below its \
                         supports, so a dropper is shorter than the system height)",
                        c.encumbrance
                    ),
                ));
            }
        }
    }
    if let Some(pre_sag) = d.pre_sag {
        within("catenary.droppers.pre_sag", pre_sag, sag_range.0, sag_range.1, sag_range.2)?;
    }
    if let Some(table) = &d.pre_sag_at_droppers {
        one_per_dropper("catenary.droppers.pre_sag_at_droppers", table, n)?;
        for (i, &y) in table.iter().enumerate() {
            within(&format!("catenary.droppers.pre_sag_at_droppers[{i}]"), y, sag_range.0, sag_range.1, sag_range.2)?;
        }
    }
    if let Some(arm) = &c.steady_arm {
        if arm.preload == crate::scenario::SteadyArmPreload::DesignHeight && d.pre_sag_design().is_none() {
            return Err(ScenarioError::inconsistent(
                "catenary.steady_arm.preload",
                "\"design_height\" needs the dropper lengths designed from `pre_sag` or `pre_sag_at_droppers`, not given",
            ));
        }
    }
    Ok(())
}

/// A hinged steady arm: its length in range, its mass per length and clamp mass only with it.
pub(super) fn steady_arm_bar(arm: &SteadyArm) -> Check {
    within("catenary.steady_arm.arm_mass_per_length", arm.arm_mass_per_length, 0.0, 100.0, "kg/m")?;
    within("catenary.steady_arm.arm_clamp_mass", arm.arm_clamp_mass, 0.0, 100.0, "kg")?;
    match arm.arm_length {
        Some(l) => within("catenary.steady_arm.arm_length", l, 0.05, 10.0, "m"),
        None if arm.arm_mass_per_length > 0.0 || arm.arm_clamp_mass > 0.0 => Err(ScenarioError::inconsistent(
            "catenary.steady_arm.arm_length",
            "missing: an arm's mass per length and clamp mass need its length (hinge to the contact wire, m)",
        )),
        None => Ok(()),
    }
}

/// The element length against the droppers: checked before the moving frame's domain, whose
/// ranges follow from it (an element of 100 m was reported as a too-short interior).
pub(super) fn mesh_element(s: &Scenario) -> Check {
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
    Ok(())
}

/// The element count on the domain (after [`mesh_element`] and the domain's own checks).
pub(super) fn mesh(s: &Scenario) -> Check {
    let h = s.mesh.target_element_length;
    let length = match (s.frame, &s.moving_frame) {
        (Frame::Moving, Some(_)) => s.moving_domain().expect("the moving frame").length(),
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

/// The contact wire's irregularity: one kind of profile (points or a spectrum), each well formed;
/// hard spots on the line.
pub(super) fn irregularity(s: &Scenario) -> Check {
    let Some(irr) = &s.catenary.irregularity else { return Ok(()) };
    if let Some(file) = &irr.file {
        return Err(ScenarioError::inconsistent(
            "catenary.irregularity.file",
            format!(
                "{file:?} is read by the Python front end (catenary_rt.Scenario.load, the command line), which \
                 replaces it by `positions` and `deviations`; give those here"
            ),
        ));
    }
    match (&irr.positions, &irr.deviations, &irr.spectrum) {
        (Some(x), Some(d), None) => profile_points(x, d)?,
        (None, None, Some(spectrum)) => spectral_density(spectrum)?,
        (None, None, None) => {}
        _ => {
            return Err(ScenarioError::inconsistent(
                "catenary.irregularity",
                "give either `positions` with `deviations` (a profile) or `spectrum` (generated), not both or half",
            ))
        }
    }
    for (i, spot) in irr.hard_spots.iter().enumerate() {
        let key = format!("catenary.irregularity.hard_spots[{i}]");
        within(&format!("{key}.position"), spot.position, -1e9, 1e9, "m")?;
        within(&format!("{key}.mass"), spot.mass, 0.0, 1000.0, "kg")?;
    }
    Ok(())
}

fn profile_points(x: &[f64], d: &[f64]) -> Check {
    if x.len() < 2 || x.len() > 10_000_000 {
        return Err(ScenarioError::inconsistent(
            "catenary.irregularity.positions",
            format!("has {} points: a profile needs 2 to 1e7", x.len()),
        ));
    }
    one_per("catenary.irregularity.deviations", d.len(), x.len(), "positions")?;
    for (i, (&xi, &di)) in x.iter().zip(d).enumerate() {
        within(&format!("catenary.irregularity.positions[{i}]"), xi, -1e9, 1e9, "m")?;
        within(&format!("catenary.irregularity.deviations[{i}]"), di, -1.0, 1.0, "m")?;
        if i > 0 && xi <= x[i - 1] {
            return Err(ScenarioError::out_of_range(
                &format!("catenary.irregularity.positions[{i}]"),
                xi,
                format!("> the previous position {} m (strictly increasing; sort the profile)", x[i - 1]),
            ));
        }
    }
    Ok(())
}

fn spectral_density(spectrum: &crate::scenario::Spectrum) -> Check {
    let (lambda, density) = (&spectrum.wavelengths, &spectrum.densities);
    if lambda.len() < 2 {
        return Err(ScenarioError::inconsistent(
            "catenary.irregularity.spectrum.wavelengths",
            "needs at least 2 wavelengths (the band's ends)",
        ));
    }
    one_per("catenary.irregularity.spectrum.densities", density.len(), lambda.len(), "wavelengths")?;
    for (i, (&l, &s)) in lambda.iter().zip(density).enumerate() {
        within(&format!("catenary.irregularity.spectrum.wavelengths[{i}]"), l, 0.01, 1e4, "m")?;
        within(&format!("catenary.irregularity.spectrum.densities[{i}]"), s, 0.0, 1.0, "m^3")?;
        if i > 0 && l >= lambda[i - 1] {
            return Err(ScenarioError::out_of_range(
                &format!("catenary.irregularity.spectrum.wavelengths[{i}]"),
                l,
                format!(
                    "< the previous wavelength {} m (strictly decreasing: spatial frequency increasing)",
                    lambda[i - 1]
                ),
            ));
        }
    }
    if density.iter().all(|&s| s == 0.0) {
        return Err(ScenarioError::inconsistent(
            "catenary.irregularity.spectrum.densities",
            "are all zero: a spectrum with no power gives no irregularity (remove the table instead)",
        ));
    }
    within("catenary.irregularity.spectrum.harmonics", spectrum.harmonics as f64, 1.0, 1e5, "")
}

/// `values` entries, one per entry of `of` (`count`).
fn one_per(key: &str, values: usize, count: usize, of: &str) -> Check {
    if values != count {
        return Err(ScenarioError::inconsistent(key, format!("has {values} entries, but there are {count} {of}")));
    }
    Ok(())
}
