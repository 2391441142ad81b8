//! `[moving_frame]`: the pantograph-fixed computational domain (model.md sections 2 and 3).
//!
//! The domain is the interior (centred on the pantograph) with a sponge layer on either side:
//! `zeta in [zeta_p - interior/2 - sponge, zeta_p + interior/2 + sponge]`.

use serde::{Deserialize, Serialize};

/// What the extra sponge damping acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpongeVariant {
    /// The frame time derivative `w_t` only: leaves the steady deflection under the pantograph alone.
    Frame,
    /// The material velocity `w_t - v w'` (the seed paper's form): adds a `-beta v w'` stiffness
    /// term that drags the steady deflection.
    Material,
}

/// How the wires are held at the outer ends of the sponges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndCondition {
    /// w = 0 and w' = 0.
    Clamped,
    /// w = 0.
    Pinned,
}

/// Settings of the moving-frame model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingFrameSpec {
    /// Length of the undamped interior around the pantograph (m).
    pub interior_length: f64,
    /// Length of each sponge layer L_sponge (m).
    #[serde(default = "default_sponge_length")]
    pub sponge_length: f64,
    /// Largest extra damping beta_max, reached at the outer ends (kg/(s m)).
    #[serde(default = "default_sponge_damping")]
    pub sponge_damping: f64,
    /// Exponent n of the profile `beta_max (d / L_sponge)^n`.
    #[serde(default = "default_sponge_exponent")]
    pub sponge_exponent: f64,
    /// What the sponge damping acts on.
    #[serde(default = "default_sponge_variant")]
    pub sponge_variant: SpongeVariant,
    /// Length over which a mast or dropper entering or leaving at a domain end fades in or out (m).
    #[serde(default = "default_fade_length")]
    pub fade_length: f64,
    /// Boundary condition at the outer ends of the sponges.
    #[serde(default = "default_end_condition")]
    pub end_condition: EndCondition,
}

fn default_sponge_length() -> f64 {
    24.0
}
// Chosen by the reflection study (docs/moving-frame.md): the best of the power-law profiles
// scanned for L_sponge = 24 m over 2-20 Hz.
fn default_sponge_damping() -> f64 {
    60.0
}
fn default_sponge_exponent() -> f64 {
    2.5
}
fn default_sponge_variant() -> SpongeVariant {
    SpongeVariant::Frame
}
fn default_fade_length() -> f64 {
    6.0
}
fn default_end_condition() -> EndCondition {
    EndCondition::Clamped
}

impl MovingFrameSpec {
    /// Whole domain length: interior plus two sponges (m).
    pub fn domain_length(&self) -> f64 {
        self.interior_length + 2.0 * self.sponge_length
    }
}
