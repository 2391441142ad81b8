//! `[load]`: the moving point force of the seed paper's emulator, and gravity.

use serde::{Deserialize, Serialize};

/// A constant force pushing the contact wire upwards at a point travelling at constant speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Upward force on the contact wire (N).
    pub force: f64,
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
