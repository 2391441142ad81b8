//! `[catenary.irregularity]`: the contact wire's height deviation from its static design shape
//! along the line, measured (a profile) or generated (a spectral density), and hard spots. SI.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Deviations of the contact wire from its static shape, as the pantograph meets them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Irregularity {
    /// A CSV or HDF5 file with the profile (columns or datasets `position`, `deviation`), relative
    /// to the scenario file: read by the Python front end (`catenary_rt.Scenario.load`), which puts
    /// `positions` and `deviations` in its place. The C API and a TOML given as text need those.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Line positions of the profile's points (m, from the first mast), strictly increasing,
    /// (n_points); the deviation is zero outside them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "strictly increasing, finite, at least 2, at most 1e7 points"))]
    pub positions: Option<Vec<f64>>,
    /// Height deviation at each position (m, upwards), (n_points).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "one per position, each within ±1 m"))]
    pub deviations: Option<Vec<f64>>,
    /// A profile generated from a one-sided power spectral density instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<Spectrum>,
    /// Concentrated masses on the contact wire (hard spots: clamps, section insulators, splices).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hard_spots: Vec<HardSpot>,
}

/// A one-sided power spectral density of the height deviation over spatial frequency 1/wavelength,
/// tabulated, linear between its points; the profile is a sum of `harmonics` cosines with random
/// phases (seeded) whose mean square is the density's integral.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Spectrum {
    /// Wavelengths of the table (m), strictly decreasing (spatial frequency increasing), (n).
    #[schemars(extend("x-unit" = "m", "x-range" = "strictly decreasing, each 0.01 ..= 10000 m, at least 2"))]
    pub wavelengths: Vec<f64>,
    /// Density at each wavelength (m^2 per 1/m = m^3), (n); not all zero.
    #[schemars(extend("x-unit" = "m^3", "x-range" = "one per wavelength, each >= 0, not all 0"))]
    pub densities: Vec<f64>,
    /// Seed of the random phases: the same seed gives the same profile on every machine.
    #[schemars(extend("x-unit" = "1"))]
    pub seed: u64,
    /// Cosines summed (default 512).
    #[serde(default = "default_harmonics")]
    #[schemars(extend("x-unit" = "1"), range(min = 1, max = 100000))]
    pub harmonics: usize,
}

fn default_harmonics() -> usize {
    512
}

/// A concentrated mass on the contact wire.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HardSpot {
    /// Line position (m, from the first mast).
    #[schemars(extend("x-unit" = "m"))]
    pub position: f64,
    /// Mass (kg).
    #[schemars(extend("x-unit" = "kg"), range(min = 0.0, max = 1000.0))]
    pub mass: f64,
}
