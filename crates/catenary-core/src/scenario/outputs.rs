//! `[outputs]`: which signals to record and how often.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A recorded signal. Units in [`Signal::unit`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Signal {
    /// Load position x_p(t) (m).
    PantographPosition,
    /// Dynamic contact-wire displacement at the contact point, upwards (m): uplift over the static sag.
    ContactPointDisplacement,
    /// Contact-wire height at the contact point, static + dynamic, above the reference height (m).
    ContactPointHeight,
    /// Rate of change of the contact-point displacement along the path, d/dt w(x_p(t), t) (m/s).
    ContactPointVelocity,
    /// Second derivative of the contact-point displacement along the path (m/s^2).
    ContactPointAcceleration,
    /// Dynamic contact-wire displacement at each mast (m), (n_masts).
    SupportUplift,
    /// Dropper force, tension positive (N), (n_droppers).
    DropperForce,
    /// Dropper slack (1) or taut (0), (n_droppers).
    DropperSlack,
    /// Dropper position along the line (m), (n_droppers): fixed in the resting frame, the droppers
    /// currently in the domain (ordered by position, NaN-padded) in the moving frame.
    DropperPosition,
    /// Contact force on the wire, upwards, per pantograph (N), (n_pantographs); the prescribed
    /// force without a pantograph.
    ContactForce,
    /// Pantograph head displacement from its static configuration, upwards (m), (n_pantographs).
    PantographHeadDisplacement,
    /// Each pantograph's contact force on each tension section's contact wire (N), (n_pantographs
    /// x n_sections, pantograph-major; one section without `catenary.tension_sections`): the
    /// shares whose sum is `ContactForce`.
    ContactForceBySection,
}

impl Signal {
    pub const ALL: [Signal; 12] = [
        Signal::PantographPosition,
        Signal::ContactPointDisplacement,
        Signal::ContactPointHeight,
        Signal::ContactPointVelocity,
        Signal::ContactPointAcceleration,
        Signal::SupportUplift,
        Signal::DropperForce,
        Signal::DropperSlack,
        Signal::DropperPosition,
        Signal::ContactForce,
        Signal::PantographHeadDisplacement,
        Signal::ContactForceBySection,
    ];

    /// One value per support, dropper or pantograph (recorded as samples x columns, even for a
    /// single column), rather than one per sample.
    pub fn has_columns(self) -> bool {
        matches!(
            self,
            Signal::SupportUplift
                | Signal::DropperForce
                | Signal::DropperSlack
                | Signal::DropperPosition
                | Signal::ContactForce
                | Signal::PantographHeadDisplacement
                | Signal::ContactForceBySection
        )
    }

    /// The snake_case name used in files and APIs.
    pub fn name(self) -> &'static str {
        match self {
            Signal::PantographPosition => "pantograph_position",
            Signal::ContactPointDisplacement => "contact_point_displacement",
            Signal::ContactPointHeight => "contact_point_height",
            Signal::ContactPointVelocity => "contact_point_velocity",
            Signal::ContactPointAcceleration => "contact_point_acceleration",
            Signal::SupportUplift => "support_uplift",
            Signal::DropperForce => "dropper_force",
            Signal::DropperSlack => "dropper_slack",
            Signal::DropperPosition => "dropper_position",
            Signal::ContactForce => "contact_force",
            Signal::PantographHeadDisplacement => "pantograph_head_displacement",
            Signal::ContactForceBySection => "contact_force_by_section",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Signal::PantographPosition
            | Signal::ContactPointDisplacement
            | Signal::ContactPointHeight
            | Signal::SupportUplift
            | Signal::DropperPosition
            | Signal::PantographHeadDisplacement => "m",
            Signal::ContactPointVelocity => "m/s",
            Signal::ContactPointAcceleration => "m/s^2",
            Signal::DropperForce | Signal::ContactForce | Signal::ContactForceBySection => "N",
            Signal::DropperSlack => "1",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Signal::PantographPosition => "load (pantograph) position along the catenary",
            Signal::ContactPointDisplacement => {
                "dynamic contact-wire displacement at the contact point, upwards, over the static sag"
            }
            Signal::ContactPointHeight => {
                "contact-wire height at the contact point (static + dynamic) above the reference height"
            }
            Signal::ContactPointVelocity => "rate of change of the contact-point displacement along the load path",
            Signal::ContactPointAcceleration => "second derivative of the contact-point displacement along the load path",
            Signal::SupportUplift => "dynamic contact-wire displacement at each mast (resting frame) or at the mast nearest the load (moving frame), upwards (samples x masts)",
            Signal::DropperForce => "dropper force, tension positive (samples x droppers)",
            Signal::DropperSlack => "1 where the dropper is slack, 0 where taut (samples x droppers)",
            Signal::DropperPosition => "dropper position along the line; in the moving frame the droppers in the domain, NaN-padded (samples x droppers)",
            Signal::ContactForce => "contact force on the wire, upwards, per pantograph (leading first); the prescribed force without a pantograph (samples x pantographs)",
            Signal::PantographHeadDisplacement => "pantograph head displacement from its static configuration, upwards; NaN without a pantograph (samples x pantographs)",
            Signal::ContactForceBySection => "each pantograph's contact force on each tension section's contact wire, the shares of contact_force (samples x pantographs x sections, one section without catenary.tension_sections)",
        }
    }
}

/// Output settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Interval between recorded samples (s); a whole multiple of the time step. Default: every step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "s", "x-range" = "a whole multiple of integrator.time_step"))]
    pub sample_interval: Option<f64>,
    /// Signals to record. Default: all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-range" = "at least one signal"))]
    pub signals: Option<Vec<Signal>>,
}

impl Outputs {
    pub fn signals(&self) -> Vec<Signal> {
        self.signals.clone().unwrap_or_else(|| Signal::ALL.to_vec())
    }
}
