//! Sponge-layer damping profile (model.md section 3):
//! `beta(zeta) = beta0 + beta_max (d / L_sponge)^n` at depth d into a sponge, `beta0` in the interior.

use crate::element::beam::DampingProfile;
use crate::scenario::SpongeVariant;

/// Damping of one wire along the moving-frame domain, seen from one element.
#[derive(Clone, Copy, Debug)]
pub struct SpongeDamping {
    /// Physical wire damping beta0, on the material velocity (kg/(s m)).
    pub wire: f64,
    /// beta_max (kg/(s m)).
    pub max: f64,
    /// Exponent n.
    pub exponent: f64,
    /// L_sponge (m).
    pub length: f64,
    /// Inner edges of the left and right sponge (zeta, m).
    pub inner_left: f64,
    pub inner_right: f64,
    pub variant: SpongeVariant,
    /// zeta of the element's left node (m): profiles are evaluated at element-local x.
    pub element_start: f64,
}

impl SpongeDamping {
    /// Extra sponge damping at zeta (kg/(s m)).
    pub fn extra(&self, zeta: f64) -> f64 {
        if self.length <= 0.0 {
            return 0.0;
        }
        let depth = (self.inner_left - zeta).max(zeta - self.inner_right).max(0.0);
        self.max * (depth / self.length).min(1.0).powf(self.exponent)
    }
}

impl DampingProfile for SpongeDamping {
    fn frame(&self, x: f64) -> f64 {
        self.wire + self.extra(self.element_start + x)
    }
    fn material(&self, x: f64) -> f64 {
        match self.variant {
            SpongeVariant::Material => self.wire + self.extra(self.element_start + x),
            SpongeVariant::Frame => self.wire,
        }
    }
}
