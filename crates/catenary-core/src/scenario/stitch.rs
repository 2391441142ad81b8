//! `[catenary.stitch_wire]`: the Y-stitch at every interior support. All quantities SI.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A tensioned wire clamped to the messenger on both sides of each interior support (its two
/// clamps `length / 2` before and after the support), passing under the messenger's support;
/// the droppers within its reach hang from it instead of the messenger. One-sided or not as the
/// line's droppers are.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StitchWire {
    /// Length between its two clamps, centred on the support (m).
    #[schemars(extend("x-unit" = "m", "x-range" = "1 ..= the shortest span's length (m); no dropper within 1 cm of a clamp"))]
    pub length: f64,
    /// Axial tension (N).
    #[schemars(extend("x-unit" = "N", "exclusiveMinimum" = 0.0), range(max = 1.0e6))]
    pub tension: f64,
    /// Mass per length (kg/m).
    #[schemars(extend("x-unit" = "kg/m", "exclusiveMinimum" = 0.0), range(max = 100.0))]
    pub mass_per_length: f64,
    /// Mass of each of its two clamps on the messenger (kg). Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg"), range(min = 0.0, max = 100.0))]
    pub clamp_mass: f64,
}
