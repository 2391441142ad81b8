//! The text files of an FMU (its description and its resources) for a scenario, an input mode
//! and an FMI version. The exporter (`catenary-rt export-fmu`) zips them with the binary.

use std::hash::{Hash, Hasher};

use catenary_core::Scenario;

use crate::description::{fmi2, fmi3, FmiVersion};
use crate::options::{prepare, ExportOptions, InputMode};

/// `modelDescription.xml`, `resources/scenario.toml` and `resources/export.toml`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportFiles {
    pub model_description: String,
    pub scenario: String,
    pub options: String,
}

/// The FMU's files for `scenario` with `inputs` in FMI `version`.
pub fn export(scenario: &Scenario, inputs: InputMode, version: FmiVersion) -> Result<ExportFiles, String> {
    let prepared = prepare(scenario, inputs)?;
    let scenario_text = prepared.to_toml();
    let options = ExportOptions { inputs, instantiation_token: token(&scenario_text, inputs, version) };
    let model_description = match version {
        FmiVersion::Fmi2 => fmi2(&prepared, &options),
        FmiVersion::Fmi3 => fmi3(&prepared, &options),
    };
    Ok(ExportFiles { model_description, scenario: scenario_text, options: options.to_toml() })
}

/// A GUID-shaped token that changes with the scenario, the inputs, the version and this build:
/// only equality matters (instantiation compares it with the one in the resources).
fn token(scenario: &str, inputs: InputMode, version: FmiVersion) -> String {
    let mut parts = [0u64; 2];
    for (salt, part) in parts.iter_mut().enumerate() {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (salt, scenario, format!("{inputs:?}{version:?}"), env!("CARGO_PKG_VERSION")).hash(&mut h);
        *part = h.finish();
    }
    let hex = format!("{:016x}{:016x}", parts[0], parts[1]);
    format!("{{{}-{}-{}-{}-{}}}", &hex[..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..])
}
