//! The supports of a span, described once for both frames: the mast (a carrier-wire spring), the
//! steady arm (a contact-wire spring and its mass), the droppers and their clamp masses, each at
//! its position within the span. The resting frame places the pattern at every span of its
//! section ([`crate::assemble`]); the moving frame lets it travel through its domain
//! ([`crate::moving::travelling`]).

use crate::mesh::Wire;
use crate::scenario::Catenary;

/// One kind of support of the periodic pattern.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SupportKind {
    /// Carrier-wire support spring (N/m).
    Mast { stiffness: f64 },
    /// Contact-wire support spring (N/m).
    SteadyArm { stiffness: f64 },
    /// Dropper `index` of the span.
    Dropper { index: usize },
    /// Point mass (kg) on `wire` (a dropper clamp or a steady arm), with its weight.
    Mass { mass: f64, wire: Wire },
    /// A static weight on `wire` of `mass` (kg) times gravity, without inertia: what a hinged
    /// steady arm hangs on the wire beyond the mass it moves with (statics only).
    Weight { mass: f64, wire: Wire },
    /// Point damper (N s/m) from `wire` to the ground (a mast's or a steady arm's).
    Damper { damping: f64, wire: Wire },
    /// A stitch wire's tie to the messenger at a clamp, `tie` of the moving frame's stitch wire
    /// ([`crate::moving::stitch`]; the resting frame assembles stitch wires whole).
    StitchTie { tie: usize },
}

/// A support of the periodic pattern: position within the span (m) and kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternEntry {
    pub offset: f64,
    pub kind: SupportKind,
}

/// The mass (kg) a dropper of unstretched length `l0` (m) puts on each of its two clamps: half its
/// own mass.
pub fn dropper_clamp_share(cat: &Catenary, l0: f64) -> f64 {
    0.5 * cat.droppers.mass_per_length * l0
}

/// The support pattern of one span with each dropper's own mass at its clamps, for droppers of
/// unstretched lengths `lengths` (m, one per dropper of the span): the pattern that travels.
pub fn pattern_with_dropper_masses(cat: &Catenary, lengths: &[f64]) -> Vec<PatternEntry> {
    with_dropper_masses(cat, pattern(cat), lengths)
}

/// `entries` (whose droppers are `Dropper { index }` into `lengths`, m) with each dropper's own
/// mass at its clamps, ordered by position.
pub fn with_dropper_masses(cat: &Catenary, mut p: Vec<PatternEntry>, lengths: &[f64]) -> Vec<PatternEntry> {
    if cat.droppers.mass_per_length > 0.0 {
        let droppers: Vec<(f64, usize)> = p
            .iter()
            .filter_map(|e| match e.kind {
                SupportKind::Dropper { index } => Some((e.offset, index)),
                _ => None,
            })
            .collect();
        for (offset, index) in droppers {
            let share = dropper_clamp_share(cat, lengths[index]);
            for wire in Wire::BOTH {
                // Onto the clamp's own mass where there is one: one travelling term, not two.
                let clamp = p
                    .iter_mut()
                    .find(|e| e.offset == offset && matches!(e.kind, SupportKind::Mass { wire: w, .. } if w == wire));
                match clamp {
                    Some(PatternEntry { kind: SupportKind::Mass { mass, .. }, .. }) => *mass += share,
                    _ => p.push(PatternEntry { offset, kind: SupportKind::Mass { mass: share, wire } }),
                }
            }
        }
        p.sort_by(|a, b| a.offset.total_cmp(&b.offset));
    }
    p
}

/// The support pattern of one span, ordered by position (without the droppers' own masses,
/// which depend on their designed lengths: [`pattern_with_dropper_masses`]).
pub fn pattern(cat: &Catenary) -> Vec<PatternEntry> {
    span_pattern(cat, &cat.droppers.positions)
}

/// The supports of a span whose droppers are at `positions` (m from its first mast), ordered by
/// position: the mast's entries, then each dropper (`index` into `positions`) with its clamps.
pub fn span_pattern(cat: &Catenary, positions: &[f64]) -> Vec<PatternEntry> {
    let mut p = vec![PatternEntry { offset: 0.0, kind: SupportKind::Mast { stiffness: cat.masts.stiffness } }];
    let at_mast = |kind| PatternEntry { offset: 0.0, kind };
    if cat.masts.damping > 0.0 {
        p.push(at_mast(SupportKind::Damper { damping: cat.masts.damping, wire: Wire::Carrier }));
    }
    if let Some(arm) = cat.steady_arm {
        p.push(at_mast(SupportKind::SteadyArm { stiffness: arm.stiffness }));
        let (inertial, supported) = (arm.inertial_mass(), arm.supported_mass());
        if inertial > 0.0 {
            p.push(at_mast(SupportKind::Mass { mass: inertial, wire: Wire::Contact }));
        }
        if supported > inertial {
            p.push(at_mast(SupportKind::Weight { mass: supported - inertial, wire: Wire::Contact }));
        }
        if arm.damping > 0.0 {
            p.push(at_mast(SupportKind::Damper { damping: arm.damping, wire: Wire::Contact }));
        }
    }
    let d = &cat.droppers;
    for (index, &offset) in positions.iter().enumerate() {
        p.push(PatternEntry { offset, kind: SupportKind::Dropper { index } });
        for (wire, mass) in [(Wire::Carrier, d.clamp_mass_carrier), (Wire::Contact, d.clamp_mass_contact)] {
            if mass > 0.0 {
                p.push(PatternEntry { offset, kind: SupportKind::Mass { mass, wire } });
            }
        }
    }
    p
}
