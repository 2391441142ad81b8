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
    /// Point mass (kg) on `wire` (a dropper clamp or a steady arm).
    Mass { mass: f64, wire: Wire },
}

/// A support of the periodic pattern: position within the span (m) and kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternEntry {
    pub offset: f64,
    pub kind: SupportKind,
}

/// The support pattern of one span, ordered by position.
pub fn pattern(cat: &Catenary) -> Vec<PatternEntry> {
    let mut p = vec![PatternEntry { offset: 0.0, kind: SupportKind::Mast { stiffness: cat.masts.stiffness } }];
    if let Some(arm) = cat.steady_arm {
        p.push(PatternEntry { offset: 0.0, kind: SupportKind::SteadyArm { stiffness: arm.stiffness } });
        if arm.mass > 0.0 {
            p.push(PatternEntry { offset: 0.0, kind: SupportKind::Mass { mass: arm.mass, wire: Wire::Contact } });
        }
    }
    let d = &cat.droppers;
    for (index, &offset) in d.positions.iter().enumerate() {
        p.push(PatternEntry { offset, kind: SupportKind::Dropper { index } });
        for (wire, mass) in [(Wire::Carrier, d.clamp_mass_carrier), (Wire::Contact, d.clamp_mass_contact)] {
            if mass > 0.0 {
                p.push(PatternEntry { offset, kind: SupportKind::Mass { mass, wire } });
            }
        }
    }
    p
}
