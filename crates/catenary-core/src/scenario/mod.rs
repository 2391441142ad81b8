//! The scenario schema (TOML), defined once here and used by Rust, Python and the CLI.
//!
//! Sections: [`catenary`] (wires, masts, droppers), [`mesh`](MeshSpec), [`load`] (moving force),
//! [`pantograph`] (lumped-mass chain in contact), [`integrator`] (Newmark), [`outputs`] (signals). Parsing rejects unknown keys, missing keys and
//! wrong types with the dotted key path; [`validate`] then checks every physical range.
pub mod builtin;
pub mod catenary;
pub mod integrator;
pub mod irregularity;
pub mod line;
pub mod load;
pub mod moving_frame;
pub mod outputs;
pub mod pantograph;
mod parse;
pub mod schema;
pub mod stitch;
pub mod tension_sections;
pub mod validate;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use catenary::{Catenary, DropperKind, Droppers, Masts, PreSagDesign, SteadyArm, SteadyArmPreload, WireSpec};
pub use integrator::{Integrator, Scheme};
pub use irregularity::{HardSpot, Irregularity, Spectrum};
pub use line::{Line, LineSpan};
pub use load::Load;
pub use moving_frame::{EndCondition, MovingDomain, MovingFrameSpec, SpongeVariant};
pub use outputs::{Outputs, Signal};
pub use pantograph::{AerodynamicUplift, HeadDrive, PantographSpec, Stage, TrailingPantograph};
pub use parse::toml_value_from_json;
pub use stitch::StitchWire;
pub use tension_sections::TensionSection;

/// Coordinates the catenary is simulated in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Frame {
    /// Catenary-fixed coordinates: a finite catenary section, the load travels along it.
    Resting,
    /// Pantograph-fixed coordinates: an endless periodic catenary travels through a short domain
    /// around the load (the real-time model).
    Moving,
}

/// Mesh settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Longest element allowed (m); nodes are placed at masts and droppers and each gap between
    /// them gets the fewest equal elements no longer than this.
    #[schemars(extend("x-unit" = "m", "exclusiveMinimum" = 0.0, "x-range" = "<= the smallest dropper spacing; at most 2e6 elements on the domain"))]
    pub target_element_length: f64,
}

/// A complete simulation case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short identifier.
    #[schemars(extend("x-range" = "at most 200 characters, no control characters"))]
    #[serde(default)]
    pub name: String,
    /// One-line description.
    #[schemars(extend("x-range" = "at most 2000 characters, no control characters"))]
    #[serde(default)]
    pub description: String,
    /// Coordinate frame.
    pub frame: Frame,
    pub catenary: Catenary,
    pub mesh: MeshSpec,
    pub load: Load,
    /// Pantograph model in contact with the wire; without it, `load.force` is a prescribed force.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pantograph: Option<PantographSpec>,
    pub integrator: Integrator,
    /// Moving-frame domain (frame = "moving" only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moving_frame: Option<MovingFrameSpec>,
    #[serde(default)]
    pub outputs: Outputs,
}

impl Scenario {
    /// Parses and validates a scenario from TOML text.
    pub fn from_toml(text: &str) -> Result<Scenario, crate::ScenarioError> {
        Self::from_toml_with_overrides(text, &[])
    }

    /// Parses TOML text, then sets each `(dotted.key, toml_value)` override, then validates.
    /// Overrides name existing or new keys (`integrator.duration`, `"2.0"`).
    pub fn from_toml_with_overrides(
        text: &str,
        overrides: &[(String, String)],
    ) -> Result<Scenario, crate::ScenarioError> {
        let scenario = parse::parse(text, overrides)?;
        validate::validate(&scenario)?;
        Ok(scenario)
    }

    /// Parses and validates a scenario from JSON (the same schema; for programmatic construction).
    pub fn from_json(text: &str) -> Result<Scenario, crate::ScenarioError> {
        let scenario = parse::parse_json(text)?;
        validate::validate(&scenario)?;
        Ok(scenario)
    }

    /// The scenario as TOML with every default filled in.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises to TOML")
    }

    /// Non-fatal remarks on a valid scenario (for example a speed close to the wave speed).
    pub fn warnings(&self) -> Vec<String> {
        validate::warnings(self)
    }

    /// Time steps in the run: duration / time_step, rounded.
    /// Line positions of the pantographs at t = 0, leading first (m): `load.start_position`, then
    /// each at its distance behind it; the load point alone without a pantograph.
    pub fn pantograph_positions(&self) -> Vec<f64> {
        let mut distances = self.pantograph.as_ref().map_or_else(|| vec![0.0], |p| p.distances());
        // One to the valid count: validation may ask before it has checked the count.
        distances.truncate(pantograph::MAX_PANTOGRAPHS);
        if distances.is_empty() {
            distances.push(0.0);
        }
        distances.iter().map(|d| self.load.start_position - d).collect()
    }

    /// The moving frame's domain at t = 0, covering every pantograph (`None` in the resting frame).
    pub fn moving_domain(&self) -> Option<moving_frame::MovingDomain> {
        let spec = self.moving_frame.as_ref().filter(|_| self.frame == Frame::Moving)?;
        let positions = self.pantograph_positions();
        Some(spec.domain(*positions.last().expect("at least the load point"), positions[0]))
    }

    pub fn step_count(&self) -> u64 {
        (self.integrator.duration / self.integrator.time_step).round() as u64
    }
}
