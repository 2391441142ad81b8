//! `[integrator]`: Newmark parameters, time step, duration, safeguards.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Named Newmark parameter sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// gamma = 1/2, beta = 1/4: unconditionally stable, no numerical damping, energy conserving.
    AverageAcceleration,
    /// gamma = 1/2, beta = 1/6: third-order accurate phase, conditionally stable.
    LinearAcceleration,
    /// gamma = 0.6, beta = 0.3025 = (gamma + 1/2)^2 / 4: stable, damps high frequencies.
    Damped,
    /// `gamma` and `beta` given explicitly.
    Custom,
    /// Generalized-alpha (Chung & Hulbert) with `spectral_radius` rho_inf: second order, damps the
    /// highest frequencies by rho_inf per step.
    GeneralizedAlpha,
}

/// Longest time step (s): five steps a period of the 20 Hz band EN 50318 evaluates the contact
/// force in (the schema's bound on `integrator.time_step` says the same number).
pub const MAX_TIME_STEP_S: f64 = 0.01;

/// Time integration settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Integrator {
    /// Newmark parameter set.
    #[serde(default = "default_scheme")]
    pub scheme: Scheme,
    /// Newmark gamma (only with scheme = "custom").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "1"), range(min = 0.5, max = 1.0))]
    pub gamma: Option<f64>,
    /// Newmark beta (only with scheme = "custom").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "1", "exclusiveMinimum" = 0.0), range(max = 0.5))]
    pub beta: Option<f64>,
    /// High-frequency spectral radius rho_inf in [0, 1] (only with scheme = "generalized_alpha").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "1"), range(min = 0.0, max = 1.0))]
    pub spectral_radius: Option<f64>,
    /// Time step dt (s): at most 10 ms (`MAX_TIME_STEP_S`), five steps a period of the 20 Hz band
    /// EN 50318 evaluates; and the pantograph may not pass a dropper between two steps.
    #[schemars(extend("x-unit" = "s", "x-range" = "1e-7 ..= 0.01, and load.speed x time_step <= the smallest dropper spacing"), range(min = 1e-7, max = 0.01))]
    pub time_step: f64,
    /// Simulated time (s).
    #[schemars(extend("x-unit" = "s", "exclusiveMinimum" = 0.0, "x-range" = ">= integrator.time_step, at most 1e9 steps; resting frame: the load stays on the section"))]
    pub duration: f64,
    /// A displacement beyond this magnitude (m) is reported as numerical blow-up.
    #[serde(default = "default_divergence_limit")]
    #[schemars(extend("x-unit" = "m", "exclusiveMinimum" = 0.0))]
    pub divergence_limit: f64,
    /// A dropper tension or contact force beyond this multiple of the reference force (the larger
    /// of the largest static dropper tension and the static contact force, N) is reported as
    /// blow-up (dimensionless; the built-in scenarios peak below 2.6).
    #[serde(default = "default_divergence_force_factor")]
    #[schemars(extend("x-unit" = "1"), range(min = 2.0, max = 1e6))]
    pub divergence_force_factor: f64,
    /// Most active-set iterations per step for one-sided droppers before the step is accepted with
    /// the last set (counted in the run statistics).
    #[serde(default = "default_active_set_iterations")]
    #[schemars(extend("x-unit" = "1"), range(min = 1, max = 1000))]
    pub max_active_set_iterations: u32,
}

fn default_scheme() -> Scheme {
    Scheme::AverageAcceleration
}
fn default_divergence_limit() -> f64 {
    10.0
}
fn default_divergence_force_factor() -> f64 {
    10.0
}
fn default_active_set_iterations() -> u32 {
    30
}

/// rho_inf when scheme = "generalized_alpha" gives none.
pub const DEFAULT_SPECTRAL_RADIUS: f64 = 0.9;

impl Integrator {
    /// The integrator parameters of the chosen scheme.
    pub fn newmark(&self) -> crate::integrate::Newmark {
        use crate::integrate::Newmark;
        match self.scheme {
            Scheme::AverageAcceleration => Newmark::average_acceleration(),
            Scheme::LinearAcceleration => Newmark::with_gamma_beta(0.5, 1.0 / 6.0),
            Scheme::Damped => Newmark::with_gamma_beta(0.6, 0.3025),
            Scheme::Custom => Newmark::with_gamma_beta(self.gamma.unwrap_or(0.5), self.beta.unwrap_or(0.25)),
            Scheme::GeneralizedAlpha => {
                Newmark::generalized_alpha(self.spectral_radius.unwrap_or(DEFAULT_SPECTRAL_RADIUS))
            }
        }
    }
}
