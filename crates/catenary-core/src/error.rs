//! Typed, located errors. Every message names what is wrong, the value, and what is allowed.

/// A scenario that cannot be used: bad syntax, unknown or missing keys, wrong types, values out of
/// their physical range, or settings that contradict each other.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The text is not TOML, or a key is unknown, missing or of the wrong type.
    #[error("{key}: {message}")]
    Invalid { key: String, message: String },
    /// A value outside its allowed range.
    #[error("{key} = {value} is out of range: allowed {allowed}")]
    OutOfRange { key: String, value: String, allowed: String },
    /// A value that contradicts another setting.
    #[error("{key}: {message}")]
    Inconsistent { key: String, message: String },
    /// No built-in scenario of that name.
    #[error("unknown scenario `{name}`: not a file, and not one of the built-in scenarios ({available})")]
    UnknownBuiltin { name: String, available: String },
}

impl ScenarioError {
    /// The dotted key the error is about (`catenary.contact_wire.tension`), or the scenario name.
    pub fn key(&self) -> &str {
        match self {
            ScenarioError::Invalid { key, .. }
            | ScenarioError::OutOfRange { key, .. }
            | ScenarioError::Inconsistent { key, .. } => key,
            ScenarioError::UnknownBuiltin { name, .. } => name,
        }
    }

    pub(crate) fn out_of_range(key: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        ScenarioError::OutOfRange { key: key.to_string(), value: value.to_string(), allowed: allowed.into() }
    }

    pub(crate) fn inconsistent(key: &str, message: impl Into<String>) -> Self {
        ScenarioError::Inconsistent { key: key.to_string(), message: message.into() }
    }
}

/// A model that cannot be built from a valid scenario (a physically impossible design).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The static equilibrium could not be found.
    #[error("static equilibrium: {0}")]
    Statics(String),
    /// An analysis asked for with an argument out of its range (names it, its value, the range).
    #[error("{what} = {value} is out of range: {range}")]
    Request { what: String, value: String, range: String },
    /// A system matrix could not be factored (the message names the settings that make it).
    #[error("{matrix}: {source}; {}", factor_hint(matrix))]
    Factor { matrix: &'static str, source: crate::linalg::FactorError },
    /// A model the scenario describes but this frame does not simulate yet (names the key).
    #[error("{key}: {reason}")]
    NotYet { key: &'static str, reason: &'static str },
    /// The run needs more memory than is available.
    #[error("the run needs about {:.3} GB of memory, more than the {:.3} GB available: {advice}", needed_bytes * 1e-9, *available_bytes as f64 * 1e-9)]
    Memory { needed_bytes: f64, available_bytes: u64, advice: String },
}

/// The settings a system matrix is made of, for the message when it cannot be factored.
fn factor_hint(matrix: &str) -> &'static str {
    match matrix {
        "static stiffness" => {
            "it is made of catenary.carrier_wire / contact_wire .tension and .bending_stiffness, catenary.masts.stiffness \
             and catenary.droppers (stiffness or axial_rigidity): a bending stiffness many orders above the tension's \
             stiffness over an element (EI >> T h^2), or supports too weak to hold the wires, make it singular to round-off"
        }
        "mass matrix" => {
            "it is made of catenary.carrier_wire / contact_wire .mass_per_length, the droppers' and clamps' masses and the \
             steady arms: a wire with almost no mass makes it singular to round-off"
        }
        _ => "check the scenario's stiffnesses and masses",
    }
}

/// A time step that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The state became non-finite or exceeded the divergence limit.
    #[error("numerical blow-up at step {step} (t = {time:.6} s): {reason}")]
    Diverged { step: u64, time: f64, reason: String },
    /// The effective matrix could not be factored during the run.
    #[error("effective matrix not factorable at step {step} (t = {time:.6} s): {source}")]
    Factor { step: u64, time: f64, source: crate::linalg::FactorError },
    /// The scenario's duration has been simulated.
    #[error("the run is complete at step {step} (t = {time:.6} s)")]
    Finished { step: u64, time: f64 },
}
