//! `[pantograph]`: a lumped-mass pantograph in penalty contact with the contact wire.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One stage of the lumped-mass chain: a mass and the spring and damper that connect it to the
/// stage below it (the last stage: to the roof).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// Mass (kg).
    #[schemars(extend("x-unit" = "kg", "exclusiveMinimum" = 0.0))]
    pub mass: f64,
    /// Stiffness of the spring to the stage below or the roof (N/m).
    #[schemars(extend("x-unit" = "N/m"), range(min = 0.0, max = 1.0e9))]
    pub stiffness: f64,
    /// Viscous damping of the damper to the stage below or the roof (N s/m).
    #[schemars(extend("x-unit" = "N s/m"), range(min = 0.0))]
    pub damping: f64,
}

/// Aerodynamic uplift `quadratic v^2 + linear v + constant` (N, with v in m/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct AerodynamicUplift {
    /// Coefficient of v^2 (N s^2/m^2).
    #[serde(default)]
    #[schemars(extend("x-unit" = "N s^2/m^2"), range(min = -1.0e4, max = 1.0e4))]
    pub quadratic: f64,
    /// Coefficient of v (N s/m).
    #[serde(default)]
    #[schemars(extend("x-unit" = "N s/m"), range(min = -1.0e4, max = 1.0e4))]
    pub linear: f64,
    /// Constant term (N).
    #[serde(default)]
    #[schemars(extend("x-unit" = "N"), range(min = -1.0e4, max = 1.0e4))]
    pub constant: f64,
}

impl AerodynamicUplift {
    /// The uplift at speed v (m/s) (N).
    pub fn at(&self, speed: f64) -> f64 {
        self.quadratic * speed * speed + self.linear * speed + self.constant
    }
}

/// What moves the pantograph head.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum HeadDrive {
    /// The lumped-mass chain of `stages`, integrated with the catenary (the monolithic model).
    #[default]
    Chain,
    /// The head follows the displacement and velocity set through the step API before each step
    /// (co-simulation: the pantograph is simulated by another tool, the FMU's head inputs); the
    /// contact force is still the penalty force of `contact_stiffness`, solved with the catenary.
    /// `stages` are not used.
    Prescribed,
}

fn default_contact_stiffness() -> f64 {
    50_000.0
}
fn default_count() -> usize {
    1
}

/// The pantograph(s) of the train.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PantographSpec {
    /// Stages from the head (in contact with the wire) down to the frame on the roof, (n_stages).
    #[schemars(extend("x-range" = "1 ..= 16 stages, head first"))]
    pub stages: Vec<Stage>,
    /// Static uplift force of the raising mechanism (N).
    #[schemars(extend("x-unit" = "N"), range(min = 0.0, max = 1.0e4))]
    pub static_uplift_force: f64,
    /// Aerodynamic uplift, added to the static uplift at the scenario's speed. Default: none.
    #[serde(default)]
    pub aerodynamic_uplift: AerodynamicUplift,
    /// Penalty stiffness of the head–wire contact (N/m).
    #[serde(default = "default_contact_stiffness")]
    #[schemars(extend("x-unit" = "N/m"), range(min = 1.0, max = 1.0e9))]
    pub contact_stiffness: f64,
    /// What moves the head: the chain of `stages` ("chain") or the step API ("prescribed").
    #[serde(default)]
    #[schemars(extend("x-range" = "\"prescribed\" with count = 1"))]
    pub head: HeadDrive,
    /// Pantographs on the train, all of this design, `spacing` apart (or leave it out and list
    /// the ones behind the leading one in `trailing`). In the moving frame the domain covers them
    /// all: its interior reaches half `moving_frame.interior_length` ahead of the leading one and
    /// behind the trailing one.
    #[serde(default = "default_count")]
    #[schemars(extend("x-unit" = "1"), range(min = 1, max = 8))]
    pub count: usize,
    /// Distance between neighbouring pantographs (m); the trailing ones follow the leading one,
    /// which starts at `load.start_position`.
    #[serde(default)]
    #[schemars(extend("x-unit" = "m", "x-range" = ">= 2 m and >= mesh.target_element_length with count > 1; resting frame: the trailing pantograph starts on the section"), range(min = 0.0))]
    pub spacing: f64,
    /// The pantograph (0: the leading one) simulated outside the model, by a HiL rig
    /// (`catenary-rt serve --rig-pantograph`) or a co-simulation: its contact force is set through
    /// the step API before each step, starting at its uplift, and the model simulates the others.
    /// Moving frame only. Default: none (the model simulates every pantograph).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "1", "x-range" = "0 ..= count - 1; frame = \"moving\""))]
    pub external: Option<usize>,
    /// The pantographs behind this (leading) one, in order, each at its own distance and with its
    /// own design where it gives one (in place of `count` and `spacing`). Default: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    #[schemars(extend("x-range" = "at most 7 entries, distances increasing by >= 2 m and >= mesh.target_element_length"))]
    pub trailing: Vec<TrailingPantograph>,
}

/// A pantograph behind the leading one: its distance, and its own design where it differs from
/// the leading one's (each value left out is the leading pantograph's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrailingPantograph {
    /// Distance behind the leading pantograph (m).
    #[schemars(extend("x-unit" = "m", "x-range" = "> the previous entry's (the leading one's: 0) by >= 2 m and >= mesh.target_element_length"), range(min = 2.0))]
    pub distance: f64,
    /// Its stages, head first (default: the leading pantograph's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-range" = "1 ..= 16 stages, head first"))]
    pub stages: Option<Vec<Stage>>,
    /// Its static uplift force (N; default: the leading pantograph's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "N"), range(min = 0.0, max = 1.0e4))]
    pub static_uplift_force: Option<f64>,
    /// Its aerodynamic uplift (default: the leading pantograph's; a trailing pantograph in the
    /// leading one's wake often has another).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aerodynamic_uplift: Option<AerodynamicUplift>,
    /// Its contact stiffness (N/m; default: the leading pantograph's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "N/m"), range(min = 1.0, max = 1.0e9))]
    pub contact_stiffness: Option<f64>,
}

/// Most pantographs on a train (the contact solve is dense in their number).
pub const MAX_PANTOGRAPHS: usize = 8;
/// Most stages of one pantograph.
pub const MAX_STAGES: usize = 16;

impl PantographSpec {
    /// Pantographs on the train: `count`, or the leading one and its `trailing` ones.
    pub fn pantograph_count(&self) -> usize {
        if self.trailing.is_empty() {
            self.count
        } else {
            1 + self.trailing.len()
        }
    }

    /// Each pantograph's distance behind the leading one (m), leading first (0).
    pub fn distances(&self) -> Vec<f64> {
        if self.trailing.is_empty() {
            (0..self.count.min(MAX_PANTOGRAPHS + 1)).map(|j| j as f64 * self.spacing).collect()
        } else {
            std::iter::once(0.0).chain(self.trailing.iter().map(|t| t.distance)).collect()
        }
    }

    /// Pantograph `j`'s design (0: this, the leading one's; a trailing one's: the leading one's
    /// with the trailing entry's values), as a single pantograph.
    pub fn design(&self, j: usize) -> PantographSpec {
        let mut d = PantographSpec { count: 1, spacing: 0.0, external: None, trailing: vec![], ..self.clone() };
        if let Some(t) = j.checked_sub(1).and_then(|k| self.trailing.get(k)) {
            d.stages = t.stages.clone().unwrap_or(d.stages);
            d.static_uplift_force = t.static_uplift_force.unwrap_or(d.static_uplift_force);
            d.aerodynamic_uplift = t.aerodynamic_uplift.unwrap_or(d.aerodynamic_uplift);
            d.contact_stiffness = t.contact_stiffness.unwrap_or(d.contact_stiffness);
        }
        d
    }

    /// Mean upward force the chain pushes the head with at speed v: static plus aerodynamic (N).
    pub fn total_uplift(&self, speed: f64) -> f64 {
        self.static_uplift_force + self.aerodynamic_uplift.at(speed)
    }
}
