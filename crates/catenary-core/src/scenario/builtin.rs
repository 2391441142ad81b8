//! Built-in scenarios, shipped as TOML text inside the library.

use super::Scenario;
use crate::ScenarioError;

/// (name, TOML text) of every built-in scenario.
pub const BUILTIN: &[(&str, &str)] = &[
    ("paper-linear", include_str!("../../scenarios/paper-linear.toml")),
    ("paper-nonlinear", include_str!("../../scenarios/paper-nonlinear.toml")),
    ("paper-linear-resting", include_str!("../../scenarios/paper-linear-resting.toml")),
    ("paper-nonlinear-resting", include_str!("../../scenarios/paper-nonlinear-resting.toml")),
    ("en50318-2002", include_str!("../../scenarios/en50318-2002.toml")),
    ("en50318-2002-moving", include_str!("../../scenarios/en50318-2002-moving.toml")),
    ("en50318-2002-two-pantographs", include_str!("../../scenarios/en50318-2002-two-pantographs.toml")),
    ("en50318-2002-two-pantographs-moving", include_str!("../../scenarios/en50318-2002-two-pantographs-moving.toml")),
    ("en50318-2002-tension-sections", include_str!("../../scenarios/en50318-2002-tension-sections.toml")),
    ("simple-55m", include_str!("../../scenarios/simple-55m.toml")),
    ("simple-55m-moving", include_str!("../../scenarios/simple-55m-moving.toml")),
    ("re330-stitched", include_str!("../../scenarios/re330-stitched.toml")),
    ("re330-stitched-moving", include_str!("../../scenarios/re330-stitched-moving.toml")),
];

/// Names of the built-in scenarios.
pub fn names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// TOML text of a built-in scenario.
pub fn text(name: &str) -> Result<&'static str, ScenarioError> {
    BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| ScenarioError::UnknownBuiltin { name: name.to_string(), available: names().join(", ") })
}

/// A built-in scenario, parsed and validated.
pub fn load(name: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml(text(name)?)
}
