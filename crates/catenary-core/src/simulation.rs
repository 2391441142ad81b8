//! What every simulation (resting or moving frame) offers the run driver, the recorder and the
//! step-wise co-simulation API. `observe` writes into buffers sized once, so recording allocates
//! nothing in the loop.

use crate::error::StepError;
use crate::scenario::Frame;

pub use crate::integrate::active_set::ActiveSetStatistics;
pub use crate::state::{State, StateError};

/// Widths of the vector-valued outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputWidths {
    /// Values of `support_uplift` per sample.
    pub supports: usize,
    /// Values of the dropper signals per sample.
    pub droppers: usize,
    /// Values of the pantograph signals per sample (1 for a prescribed force).
    pub pantographs: usize,
    /// Tension sections (1 without `catenary.tension_sections`).
    pub sections: usize,
}

/// One sample of every output, written by [`Simulation::observe`].
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    /// Time t (s).
    pub time: f64,
    /// Load position along the line x_p (m).
    pub pantograph_position: f64,
    /// Dynamic contact-wire displacement at the contact point (m).
    pub contact_point_displacement: f64,
    /// Static + dynamic contact-wire height at the contact point (m).
    pub contact_point_height: f64,
    /// d/dt and d^2/dt^2 of the contact-point displacement along the load path (m/s, m/s^2).
    pub contact_point_velocity: f64,
    pub contact_point_acceleration: f64,
    /// d/dt and d^2/dt^2 of the contact-point height, static sag plus dynamic displacement, along
    /// the load path (m/s, m/s^2): the wire's motion a pantograph head following it sees.
    pub contact_point_height_rate: f64,
    pub contact_point_height_acceleration: f64,
    /// Contact-wire dynamic displacement at supports (m), (widths.supports).
    pub support_uplift: Vec<f64>,
    /// The same at the support nearest the (leading) contact point (m).
    pub nearest_support_uplift: f64,
    /// Dropper tension (N), slack flag (1/0) and position along the line (m), (widths.droppers);
    /// NaN where fewer droppers than the width are present (moving frame).
    pub dropper_force: Vec<f64>,
    pub dropper_slack: Vec<f64>,
    pub dropper_position: Vec<f64>,
    /// Contact force on the wire, upwards, per pantograph (the prescribed force without one) (N),
    /// (widths.pantographs).
    pub contact_force: Vec<f64>,
    /// Pantograph head displacement from its static configuration, upwards (m; NaN without a
    /// pantograph), (widths.pantographs).
    pub pantograph_head_displacement: Vec<f64>,
    /// Each pantograph's contact force on each section's contact wire (N), pantograph-major,
    /// (widths.pantographs x widths.sections).
    pub contact_force_by_section: Vec<f64>,
}

impl Observation {
    pub fn with_widths(w: OutputWidths) -> Self {
        Observation {
            time: 0.0,
            pantograph_position: 0.0,
            contact_point_displacement: 0.0,
            contact_point_height: 0.0,
            contact_point_velocity: 0.0,
            contact_point_acceleration: 0.0,
            contact_point_height_rate: 0.0,
            contact_point_height_acceleration: 0.0,
            support_uplift: vec![0.0; w.supports],
            nearest_support_uplift: 0.0,
            dropper_force: vec![0.0; w.droppers],
            dropper_slack: vec![0.0; w.droppers],
            dropper_position: vec![0.0; w.droppers],
            contact_force: vec![0.0; w.pantographs],
            pantograph_head_displacement: vec![0.0; w.pantographs],
            contact_force_by_section: vec![0.0; w.pantographs * w.sections],
        }
    }
}

/// Static description of a model (for files and the Python API; allocates).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ModelDescription {
    pub frame: &'static str,
    pub dof: usize,
    /// Time step (s).
    pub time_step: f64,
    /// Mesh node positions (m; zeta in the moving frame), (n_nodes).
    pub node_positions: Vec<f64>,
    /// Mast positions along the line (m; those of one span in the moving frame).
    pub mast_positions: Vec<f64>,
    /// Dropper positions along the line (m; those of one span in the moving frame).
    pub dropper_positions: Vec<f64>,
    /// Unstretched dropper lengths (m), static dropper tension (N), static slack (1/0).
    pub dropper_unstretched_length: Vec<f64>,
    pub static_dropper_force: Vec<f64>,
    pub static_dropper_slack: Vec<f64>,
    /// Static wire displacements from their reference lines at `static_positions` (m).
    pub static_positions: Vec<f64>,
    pub static_carrier_displacement: Vec<f64>,
    pub static_contact_displacement: Vec<f64>,
}

/// The linear system behind a step, for baselines and analysis (allocates).
#[derive(Clone, Debug)]
pub struct LinearSystem {
    pub mass: crate::linalg::BandedMatrix,
    pub damping: crate::linalg::BandedMatrix,
    /// Stiffness without supports and droppers (N/m).
    pub stiffness: crate::linalg::BandedMatrix,
    pub constrained: Vec<usize>,
    pub scheme: crate::integrate::Newmark,
    /// Time step (s).
    pub time_step: f64,
}

/// A catenary simulation advanced step by step.
pub trait Simulation: Send + Sync {
    fn frame(&self) -> Frame;
    fn dof_count(&self) -> usize;
    /// Time step dt (s).
    fn time_step(&self) -> f64;
    /// Steps the scenario's duration asks for.
    fn planned_steps(&self) -> u64;
    /// Steps taken.
    fn step_index(&self) -> u64;
    /// Time t (s).
    fn time(&self) -> f64 {
        self.step_index() as f64 * self.time_step()
    }
    /// Advances one step. Allocates nothing.
    fn step(&mut self) -> Result<(), StepError>;
    /// Prescribed upward force on the contact wire at the contact point for the coming steps (N);
    /// no effect on a scenario with a pantograph, whose contact force follows from the contact.
    fn set_contact_force(&mut self, force: f64);
    /// Commands the leading pantograph's head, if the scenario prescribes it
    /// (`pantograph.head = "prescribed"`): displacement (m, upwards from its static configuration,
    /// where it presses the static uplift force on the static wire) and velocity (m/s) at the end
    /// of the coming step. No effect otherwise.
    fn set_head_motion(&mut self, displacement: f64, velocity: f64);
    /// The force on the wire at the (leading) contact point (N).
    fn contact_force(&self) -> f64;
    /// The carried state now, as a value (allocates).
    fn snapshot(&self) -> State;
    /// Continues from `state`, a snapshot of a simulation of the same model: the steps that follow
    /// are bit for bit those that followed the snapshot. Allocates nothing.
    fn restore(&mut self, state: &State) -> Result<(), StateError>;
    /// Back to the state at t = 0. Allocates nothing.
    fn reset(&mut self);
    fn output_widths(&self) -> OutputWidths;
    /// Writes the current outputs. Allocates nothing.
    fn observe(&self, out: &mut Observation);
    /// Writes the current outputs except the droppers' (which `observe` adds): the contact point,
    /// the supports and the pantographs, what a co-simulation period reads. Allocates nothing.
    fn observe_contact_point(&self, out: &mut Observation);
    fn active_set(&self) -> ActiveSetStatistics;
    fn describe(&self) -> ModelDescription;
    /// Matrices and integrator of the dynamic system (allocates).
    fn linear_system(&self) -> LinearSystem;
    /// Point couplings `stiffness g g^T` (springs and taut droppers) at time t, and the contact
    /// force's load vector per newton (allocates; for baselines).
    fn couplings_at(&self, t: f64) -> (Vec<(crate::mesh::SparseVector, f64)>, crate::mesh::SparseVector);
}

/// The [`Simulation`] methods both frames answer alike from their compiled stepping
/// (`self.model.stepping`), their dynamic state (`self.state.dynamics`) and their own step,
/// restore and reset: written once, expanded inside each frame's `impl Simulation`.
macro_rules! shared_simulation_methods {
    ($frame:ident) => {
        fn frame(&self) -> crate::scenario::Frame {
            crate::scenario::Frame::$frame
        }
        fn dof_count(&self) -> usize {
            self.model.dof_count()
        }
        fn time_step(&self) -> f64 {
            self.model.stepping.time_step
        }
        fn planned_steps(&self) -> u64 {
            self.model.stepping.step_count
        }
        fn step_index(&self) -> u64 {
            self.state.dynamics.step
        }
        fn step(&mut self) -> Result<(), crate::error::StepError> {
            Self::step(self)
        }
        fn set_contact_force(&mut self, force: f64) {
            self.state.dynamics.contact_force = force;
        }
        fn set_head_motion(&mut self, displacement: f64, velocity: f64) {
            if let Some(p) = self.state.dynamics.pantographs.first_mut() {
                p.command_head(displacement, velocity);
            }
        }
        fn contact_force(&self) -> f64 {
            Self::leading_contact_force(self)
        }
        fn snapshot(&self) -> crate::state::State {
            crate::state::State::$frame(self.state.clone())
        }
        fn restore(&mut self, state: &crate::state::State) -> Result<(), crate::state::StateError> {
            Self::restore(self, state)
        }
        fn reset(&mut self) {
            Self::reset(self)
        }
        fn active_set(&self) -> crate::simulation::ActiveSetStatistics {
            self.state.dynamics.statistics
        }
    };
}
pub(crate) use shared_simulation_methods;
