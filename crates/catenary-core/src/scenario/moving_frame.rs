//! `[moving_frame]`: the pantograph-fixed computational domain (docs/theory.md section 2).
//!
//! The domain is the interior (half `interior_length` ahead of the leading pantograph and behind
//! the trailing one) with a sponge layer on either side:
//! `zeta in [zeta_trailing - interior/2 - sponge, zeta_leading + interior/2 + sponge]`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// What the extra sponge damping acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpongeVariant {
    /// The frame time derivative `w_t` only: leaves the steady deflection under the pantograph alone.
    Frame,
    /// The material velocity `w_t - v w'` (the seed paper's form): adds a `-beta v w'` stiffness
    /// term that drags the steady deflection.
    Material,
}

/// How the wires are held at the outer ends of the sponges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum EndCondition {
    /// w = 0 and w' = 0.
    Clamped,
    /// w = 0.
    Pinned,
    /// The condensed static stiffness of the line beyond each end, over the supports' phase (a
    /// Dirichlet-to-Neumann map at zero frequency, docs/theory.md section 2); supports enter and
    /// leave at full strength (no fade).
    FarField,
}

/// Settings of the moving-frame model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MovingFrameSpec {
    /// Length of the undamped interior around the pantograph (m); with several pantographs, the
    /// interior reaches half of it ahead of the leading one and behind the trailing one.
    #[schemars(extend("x-unit" = "m", "x-range" = "2 × mesh.target_element_length ..= 100 × catenary.span_length"))]
    pub interior_length: f64,
    /// Length of each sponge layer L_sponge (m).
    #[serde(default = "default_sponge_length")]
    #[schemars(extend("x-unit" = "m", "x-range" = "<= 100 × catenary.span_length"), range(min = 0.0))]
    pub sponge_length: f64,
    /// Trailing sponge (behind the pantograph, zeta < zeta_p): largest extra damping beta_max,
    /// reached at the outer end (kg/(s m)).
    #[serde(default = "default_trailing_sponge_damping")]
    #[schemars(extend("x-unit" = "kg/(s m)"), range(min = 0.0, max = 1.0e5))]
    pub trailing_sponge_damping: f64,
    /// Trailing sponge: exponent n of the profile `beta_max (d / L_sponge)^n`.
    #[serde(default = "default_trailing_sponge_exponent")]
    #[schemars(extend("x-unit" = "1"), range(min = 0.0, max = 10.0))]
    pub trailing_sponge_exponent: f64,
    /// Leading sponge (ahead of the pantograph): beta_max (kg/(s m)).
    #[serde(default = "default_leading_sponge_damping")]
    #[schemars(extend("x-unit" = "kg/(s m)"), range(min = 0.0, max = 1.0e5))]
    pub leading_sponge_damping: f64,
    /// Leading sponge: exponent n.
    #[serde(default = "default_leading_sponge_exponent")]
    #[schemars(extend("x-unit" = "1"), range(min = 0.0, max = 10.0))]
    pub leading_sponge_exponent: f64,
    /// What the sponge damping acts on.
    #[serde(default = "default_sponge_variant")]
    pub sponge_variant: SpongeVariant,
    /// Length over which a mast or dropper entering or leaving at a domain end fades in or out (m).
    #[serde(default = "default_fade_length")]
    #[schemars(extend("x-unit" = "m", "x-range" = "<= moving_frame.sponge_length + moving_frame.interior_length / 2"), range(min = 0.0))]
    pub fade_length: f64,
    /// Element length in the sponge layers (m): coarser than `mesh.target_element_length` makes
    /// long layers cheap (the waves they must absorb are long); left out, the interior's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "mesh.target_element_length ..= moving_frame.sponge_length"))]
    pub sponge_element_length: Option<f64>,
    /// Length at each domain end without supports (m): the outer part of each sponge is bare,
    /// damped wire (cheap absorption where the pantograph's field has died out); the supports
    /// fade in over `fade_length` after it.
    #[serde(default)]
    #[schemars(extend("x-unit" = "m", "x-range" = "<= moving_frame.sponge_length"), range(min = 0.0))]
    pub bare_length: f64,
    /// Boundary condition at the outer ends of the sponges.
    #[serde(default = "default_end_condition")]
    pub end_condition: EndCondition,
}

/// The keys of the domain ends: every `[moving_frame]` key but the interior's length. Removed (an
/// empty override), each takes its default, and together the defaults are the seed paper's Table I
/// ends: a 24 m sponge pair on the interior's elements, supports to the ends, clamped. The paper
/// presets set long absorbing layers instead (docs/moving-frame.md, "Domain ends").
pub const END_KEYS: [&str; 10] = [
    "moving_frame.sponge_length",
    "moving_frame.sponge_element_length",
    "moving_frame.bare_length",
    "moving_frame.fade_length",
    "moving_frame.trailing_sponge_damping",
    "moving_frame.trailing_sponge_exponent",
    "moving_frame.leading_sponge_damping",
    "moving_frame.leading_sponge_exponent",
    "moving_frame.sponge_variant",
    "moving_frame.end_condition",
];

/// The overrides that put a moving-frame scenario on Table I's ends: each of `END_KEYS` removed.
pub fn table_i_end_overrides() -> Vec<(String, String)> {
    END_KEYS.iter().map(|k| (k.to_string(), String::new())).collect()
}

fn default_sponge_length() -> f64 {
    24.0
}
// Chosen by the reflection study (docs/moving-frame.md): a gentle and a steep layer together
// reflect <= 0.79 % over 2-20 Hz with L_sponge = 24 m, where no equal pair does better than 1.14 %
// (each layer receives both the fast and the slow wave, so which side is which does not matter).
fn default_trailing_sponge_damping() -> f64 {
    40.0
}
fn default_trailing_sponge_exponent() -> f64 {
    1.5
}
fn default_leading_sponge_damping() -> f64 {
    90.0
}
fn default_leading_sponge_exponent() -> f64 {
    3.5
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
    /// The domain at t = 0 around pantographs from `trailing` to `leading` (line positions, m).
    pub fn domain(&self, trailing: f64, leading: f64) -> MovingDomain {
        let inner_start = trailing - 0.5 * self.interior_length;
        let inner_end = leading + 0.5 * self.interior_length;
        MovingDomain {
            start: inner_start - self.sponge_length,
            inner_start,
            inner_end,
            end: inner_end + self.sponge_length,
        }
    }
}

/// Where the moving frame's domain lies at t = 0 (line positions, m): the sponges are
/// `start..inner_start` and `inner_end..end`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovingDomain {
    pub start: f64,
    pub inner_start: f64,
    pub inner_end: f64,
    pub end: f64,
}

impl MovingDomain {
    /// Whole domain length: interior plus two sponges (m).
    pub fn length(&self) -> f64 {
        self.end - self.start
    }
}
