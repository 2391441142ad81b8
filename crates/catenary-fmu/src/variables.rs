//! The FMU's one variable table: every variable's value reference, name, causality, unit and
//! meaning. The exports read and write through it, and `modelDescription.xml` is generated from it
//! (`description.rs`), so the two cannot disagree. Heights and forces are upwards positive.

use crate::options::InputMode;

/// What a variable is to the importing tool.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The simulated time (FMI 3.0 lists it; FMI 2.0 has no such variable).
    Independent,
    /// Set before initialisation, fixed afterwards; the model is built with it.
    Parameter,
    /// Set by the tool before each communication step.
    Input,
    /// Computed by the model after each communication step.
    Output,
}

/// The value type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Boolean,
}

/// Which export carries a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Carried {
    Always,
    /// Only with this input mode.
    With(InputMode),
}

/// One variable of the FMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub value_reference: u32,
    pub name: &'static str,
    pub causality: Causality,
    pub kind: Kind,
    /// SI unit ("" for none).
    pub unit: &'static str,
    pub description: &'static str,
    pub carried: Carried,
}

/// Value references, named once.
pub mod vr {
    pub const TIME: u32 = 0;
    pub const SPEED: u32 = 1;
    pub const START_POSITION: u32 = 2;
    pub const STATIC_UPLIFT_FORCE: u32 = 3;
    pub const FORCE: u32 = 10;
    pub const HEAD_DISPLACEMENT: u32 = 11;
    pub const HEAD_VELOCITY: u32 = 12;
    pub const HEIGHT: u32 = 20;
    pub const VELOCITY: u32 = 21;
    pub const ACCELERATION: u32 = 22;
    pub const CONTACT_FORCE: u32 = 23;
    pub const POSITION: u32 = 24;
    pub const SUPPORT_UPLIFT: u32 = 25;
    pub const DIVERGED: u32 = 30;
}

use Carried::{Always, With};
use Causality::{Independent, Input, Output, Parameter};
use Kind::{Boolean, Real};

const fn real(value_reference: u32, name: &'static str, causality: Causality, unit: &'static str) -> Variable {
    Variable { value_reference, name, causality, kind: Real, unit, description: "", carried: Always }
}

const fn described(v: Variable, description: &'static str, carried: Carried) -> Variable {
    Variable { description, carried, ..v }
}

/// Every variable of either input mode.
pub const VARIABLES: &[Variable] = &[
    described(real(vr::TIME, "time", Independent, "s"), "Simulated time", Always),
    described(real(vr::SPEED, "load.speed", Parameter, "m/s"), "Train speed (the scenario's load.speed)", Always),
    described(
        real(vr::START_POSITION, "load.start_position", Parameter, "m"),
        "Contact point along the line at t = 0 (the scenario's load.start_position)",
        Always,
    ),
    described(
        real(vr::STATIC_UPLIFT_FORCE, "pantograph.static_uplift_force", Parameter, "N"),
        "Contact force of the head at rest at t = 0, where pantograph.head_displacement = 0",
        With(InputMode::HeadMotion),
    ),
    described(
        real(vr::FORCE, "pantograph.force", Input, "N"),
        "Upward force of the pantograph on the contact wire, held over each communication step",
        With(InputMode::Force),
    ),
    described(
        real(vr::HEAD_DISPLACEMENT, "pantograph.head_displacement", Input, "m"),
        "Head displacement, upwards from its position at t = 0, at the communication point",
        With(InputMode::HeadMotion),
    ),
    described(
        real(vr::HEAD_VELOCITY, "pantograph.head_velocity", Input, "m/s"),
        "Head velocity, upwards: the head moves with it over the communication step",
        With(InputMode::HeadMotion),
    ),
    described(
        real(vr::HEIGHT, "contact_point.height", Output, "m"),
        "Contact-wire height at the contact point: static sag plus dynamic displacement",
        Always,
    ),
    described(
        real(vr::VELOCITY, "contact_point.velocity", Output, "m/s"),
        "Rate of the contact-wire height at the contact point, along the pantograph's path",
        Always,
    ),
    described(
        real(vr::ACCELERATION, "contact_point.acceleration", Output, "m/s2"),
        "Second rate of the contact-wire height at the contact point, along the path",
        Always,
    ),
    described(
        real(vr::CONTACT_FORCE, "contact_point.force", Output, "N"),
        "Contact force on the wire, upwards (the input force, or the penalty contact force)",
        Always,
    ),
    described(real(vr::POSITION, "contact_point.position", Output, "m"), "Contact point along the line", Always),
    described(
        real(vr::SUPPORT_UPLIFT, "support.uplift", Output, "m"),
        "Dynamic contact-wire uplift at the support nearest the contact point",
        Always,
    ),
    Variable {
        value_reference: vr::DIVERGED,
        name: "diverged",
        causality: Output,
        kind: Boolean,
        unit: "",
        description: "The simulation blew up (the log says at which step and time); reset to go on",
        carried: Always,
    },
];

impl Variable {
    /// Whether an FMU with `inputs` carries this variable.
    pub fn carried_by(&self, inputs: InputMode) -> bool {
        match self.carried {
            Always => true,
            With(mode) => mode == inputs,
        }
    }
}

/// The variables of an FMU with `inputs`, in table order.
pub fn carried(inputs: InputMode) -> impl Iterator<Item = &'static Variable> {
    VARIABLES.iter().filter(move |v| v.carried_by(inputs))
}

/// The variable with `value_reference` in an FMU with `inputs`.
pub fn find(inputs: InputMode, value_reference: u32) -> Option<&'static Variable> {
    carried(inputs).find(|v| v.value_reference == value_reference)
}

/// The start value of `value_reference` for the prepared `scenario` (NaN for outputs).
pub fn start_value(scenario: &catenary_core::Scenario, value_reference: u32) -> f64 {
    let s = scenario;
    match value_reference {
        vr::SPEED => s.load.speed,
        vr::START_POSITION => s.load.start_position,
        vr::STATIC_UPLIFT_FORCE => s.pantograph.as_ref().map_or(0.0, |p| p.static_uplift_force),
        vr::FORCE => s.load.force.unwrap_or(0.0),
        vr::HEAD_DISPLACEMENT | vr::HEAD_VELOCITY => 0.0,
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_and_names_are_unique_per_mode() {
        for mode in [InputMode::Force, InputMode::HeadMotion] {
            let vars: Vec<_> = carried(mode).collect();
            for (i, a) in vars.iter().enumerate() {
                for b in &vars[i + 1..] {
                    assert_ne!(a.value_reference, b.value_reference, "{} and {}", a.name, b.name);
                    assert_ne!(a.name, b.name);
                }
            }
            assert!(vars.iter().all(|v| !v.description.is_empty()), "every variable says what it is");
        }
    }
}
