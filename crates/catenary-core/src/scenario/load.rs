//! `[load]`: how the contact point moves, the point force of the seed paper's emulator (when no
//! pantograph is given), and gravity.

use serde::{Deserialize, Serialize};

/// The contact point travelling at constant speed, with a constant force pushing the contact wire
/// upwards there unless a `[pantograph]` is in contact instead.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Upward force on the contact wire (N); required without `[pantograph]`, not allowed with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<f64>,
    /// Travel speed in +x (m/s).
    pub speed: f64,
    /// Position at t = 0 (m from the first mast).
    pub start_position: f64,
    /// Whether gravity acts (it sets the static sag and the dropper pre-tension).
    #[serde(default = "default_gravity")]
    pub gravity: bool,
}

fn default_gravity() -> bool {
    true
}

/// Standard gravity (m/s^2).
pub const GRAVITY: f64 = 9.81;
