//! What the scenario's `load` and `integrator` tables compile to: the load's path along the line
//! and how the model steps. Both frames hold these instead of the scenario.

use crate::integrate::Newmark;
use crate::Scenario;

/// The load (or the leading pantograph) moving along the line at constant speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadPath {
    /// Line position at t = 0 (m).
    pub start_position: f64,
    /// Speed v (m/s).
    pub speed: f64,
    /// Prescribed upward force on the contact wire at the start (N); 0 with a pantograph.
    pub initial_force: f64,
}

impl LoadPath {
    pub fn of(scenario: &Scenario) -> Self {
        LoadPath {
            start_position: scenario.load.start_position,
            speed: scenario.load.speed,
            initial_force: scenario.load.force.unwrap_or(0.0),
        }
    }

    /// Line position at time t (m).
    #[inline]
    pub fn position(&self, t: f64) -> f64 {
        self.start_position + self.speed * t
    }
}

/// The time integration of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stepping {
    pub scheme: Newmark,
    /// Time step dt (s).
    pub time_step: f64,
    /// Steps the scenario's duration asks for.
    pub step_count: u64,
    /// Solves per step allowed to settle the dropper set.
    pub max_active_set_iterations: u32,
}

impl Stepping {
    pub fn of(scenario: &Scenario) -> Self {
        Stepping {
            scheme: scenario.integrator.newmark(),
            time_step: scenario.integrator.time_step,
            step_count: scenario.step_count(),
            max_active_set_iterations: scenario.integrator.max_active_set_iterations,
        }
    }
}
