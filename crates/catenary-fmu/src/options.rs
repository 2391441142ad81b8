//! What an export fixes: the input mode and the instantiation token, written beside the scenario
//! in the FMU's `resources/`, and the scenario as the FMU runs it.

use catenary_core::scenario::{validate::validate, AerodynamicUplift, HeadDrive};
use catenary_core::Scenario;
use serde::{Deserialize, Serialize};

/// The scenario inside the FMU's `resources/`.
pub const SCENARIO_FILE: &str = "scenario.toml";
/// The export options inside the FMU's `resources/`.
pub const OPTIONS_FILE: &str = "export.toml";
/// The binary's name (and the FMU's model identifier).
pub const MODEL_IDENTIFIER: &str = "catenary_rt";

/// What drives the contact: chosen at export.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputMode {
    /// The pantograph's contact force is the input (the seed paper's force-driven emulator).
    Force,
    /// The pantograph head's displacement and velocity are the inputs; the model computes the
    /// contact force with the scenario's contact stiffness.
    HeadMotion,
}

/// The export's fixed choices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExportOptions {
    pub inputs: InputMode,
    /// The modelDescription's guid (FMI 2.0) or instantiationToken (FMI 3.0): instantiation checks
    /// that the tool read this FMU's description.
    pub instantiation_token: String,
}

impl ExportOptions {
    pub fn from_toml(text: &str) -> Result<Self, String> {
        toml::from_str(text).map_err(|e| format!("{OPTIONS_FILE}: {e}"))
    }
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("options serialise")
    }
}

/// The scenario as an FMU with `inputs` runs it:
/// - force input: without a pantograph (the tool simulates it); a scenario with one keeps its
///   mean uplift at the scenario's speed as the force at t = 0;
/// - head-motion input: the scenario's pantograph with a prescribed head (its stages are the
///   tool's), pressing at t = 0 with its mean uplift (static plus aerodynamic) as the static force.
pub fn prepare(scenario: &Scenario, inputs: InputMode) -> Result<Scenario, String> {
    let mut s = scenario.clone();
    let speed = s.load.speed;
    match inputs {
        InputMode::Force => {
            if let Some(p) = s.pantograph.take() {
                s.load.force = Some(p.total_uplift(speed));
            }
        }
        InputMode::HeadMotion => {
            let Some(p) = s.pantograph.as_mut() else {
                return Err("head-motion inputs need a [pantograph] table: its contact_stiffness (N/m) sets the \
                            contact force from the head's penetration"
                    .to_string());
            };
            p.static_uplift_force = p.total_uplift(speed);
            p.aerodynamic_uplift = AerodynamicUplift::default();
            p.head = HeadDrive::Prescribed;
        }
    }
    validate(&s).map_err(|e| e.to_string())?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use catenary_core::scenario::builtin;

    fn builtin_scenario(name: &str) -> Scenario {
        Scenario::from_toml(builtin::text(name).unwrap()).unwrap()
    }

    #[test]
    fn force_export_replaces_the_pantograph_by_its_uplift() {
        let s = prepare(&builtin_scenario("en50318-2002-moving"), InputMode::Force).unwrap();
        assert!(s.pantograph.is_none());
        assert_eq!(s.load.force, Some(120.0));
    }

    #[test]
    fn head_export_needs_a_pantograph() {
        let err = prepare(&builtin_scenario("paper-linear"), InputMode::HeadMotion).unwrap_err();
        assert!(err.contains("[pantograph]"), "{err}");
        let s = prepare(&builtin_scenario("en50318-2002-moving"), InputMode::HeadMotion).unwrap();
        assert_eq!(s.pantograph.unwrap().head, HeadDrive::Prescribed);
    }

    #[test]
    fn options_round_trip_and_reject_unknown_keys() {
        let o = ExportOptions { inputs: InputMode::HeadMotion, instantiation_token: "{x}".into() };
        assert_eq!(ExportOptions::from_toml(&o.to_toml()).unwrap(), o);
        let err = ExportOptions::from_toml("inputs = \"force\"\ninstantiation_token = \"t\"\nspeed = 1\n").unwrap_err();
        assert!(err.contains("speed"), "{err}");
    }
}
