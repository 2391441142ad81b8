//! One FMU instance, whatever the FMI version: the scenario and export options read from the
//! FMU's resources, the parameters and inputs the tool sets, the simulation built when
//! initialisation ends, and the outputs of the last communication point. `fmi2.rs` and `fmi3.rs`
//! translate the C calls into these methods and the errors into FMI status and log messages.
//!
//! [`Instance::do_step`] allocates nothing and takes no lock: it sets the inputs, steps the core's
//! simulation `h / dt` times and observes once into buffers sized at initialisation.

use std::path::Path;

use catenary_core::run::build;
use catenary_core::simulation::{Observation, Simulation};
use catenary_core::Scenario;

pub use crate::fmu_state::FmuState;
use crate::options::{prepare, ExportOptions, InputMode, OPTIONS_FILE, SCENARIO_FILE};
pub use crate::phase::{Failure, Logger, Phase, Severity};
use crate::variables::{self, vr, Causality};

/// Most internal steps one `doStep` may take: a million (at the presets' 30 us a step, half a
/// minute of compute without a return to the tool). A longer communication step is a mistake
/// (1e9 s would run for months), refused with the bound in the message.
pub const MAX_STEPS_PER_COMMUNICATION_STEP: u64 = 1_000_000;

/// The outputs at the last communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Outputs {
    height: f64,
    velocity: f64,
    acceleration: f64,
    contact_force: f64,
    position: f64,
    support_uplift: f64,
}

/// The built model and its buffers.
struct Built {
    sim: Box<dyn Simulation>,
    observation: Observation,
    /// What it was built with: the parameters and the force at t = 0 (force input).
    key: [f64; 4],
}

/// An FMU instance.
pub struct Instance {
    options: ExportOptions,
    scenario: Scenario,
    phase: Phase,
    /// load.speed (m/s), load.start_position (m), pantograph.static_uplift_force (N).
    parameters: [f64; 3],
    /// pantograph.force (N), or pantograph.head_displacement (m) and .head_velocity (m/s).
    inputs: [f64; 2],
    /// The tool's time at the simulation's t = 0 (s).
    start_time: f64,
    built: Option<Built>,
    outputs: Outputs,
    diverged: bool,
    logger: Logger,
}

impl Instance {
    /// The instance of the FMU whose resources are in `resources`, instantiated by a tool that
    /// read the description with `token`.
    pub fn from_resources(resources: &Path, token: &str, logger: Logger) -> Result<Self, Failure> {
        let read = |name: &str| {
            std::fs::read_to_string(resources.join(name))
                .map_err(|e| format!("cannot read {} from the FMU's resources: {e}", resources.join(name).display()))
        };
        Self::new(&read(SCENARIO_FILE)?, &read(OPTIONS_FILE)?, token, logger)
    }

    /// The instance of an FMU with this prepared scenario and these options.
    pub fn new(scenario: &str, options: &str, token: &str, logger: Logger) -> Result<Self, Failure> {
        let options = ExportOptions::from_toml(options)?;
        if token != options.instantiation_token {
            return Err(format!(
                "instantiation token {token:?} is not this FMU's ({:?}): the tool read another modelDescription.xml",
                options.instantiation_token
            ));
        }
        let scenario = Scenario::from_toml(scenario).map_err(|e| format!("{SCENARIO_FILE}: {e}"))?;
        let scenario = prepare(&scenario, options.inputs)?;
        let mut instance = Instance {
            options,
            scenario,
            phase: Phase::Instantiated,
            parameters: [0.0; 3],
            inputs: [0.0; 2],
            start_time: 0.0,
            built: None,
            outputs: Outputs::default(),
            diverged: false,
            logger,
        };
        instance.set_start_values();
        Ok(instance)
    }

    /// The start value of `value_reference` (what the description lists; NaN for outputs).
    pub fn start_value(&self, value_reference: u32) -> f64 {
        variables::start_value(&self.scenario, value_reference)
    }

    fn set_start_values(&mut self) {
        self.parameters = [vr::SPEED, vr::START_POSITION, vr::STATIC_UPLIFT_FORCE].map(|r| self.start_value(r));
        self.inputs = match self.options.inputs {
            InputMode::Force => [self.start_value(vr::FORCE), 0.0],
            InputMode::HeadMotion => [0.0, 0.0],
        };
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    pub fn log(&self, severity: Severity, message: &str) {
        (self.logger)(severity, message);
    }

    /// The tool's time at the simulation's t = 0 (s); before initialisation.
    pub fn set_start_time(&mut self, start_time: f64) -> Result<(), Failure> {
        self.expect_phase(&[Phase::Instantiated], || "set the start time".to_string())?;
        if !start_time.is_finite() {
            return Err(format!("start time = {start_time}: must be finite (s)"));
        }
        self.start_time = start_time;
        Ok(())
    }

    pub fn enter_initialization(&mut self) -> Result<(), Failure> {
        self.expect_phase(&[Phase::Instantiated], || "enter initialization mode".to_string())?;
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// Leaves initialisation mode: builds the model with the parameters set (or reuses the one
    /// built with the same parameters, back at t = 0).
    pub fn exit_initialization(&mut self) -> Result<(), Failure> {
        self.expect_phase(&[Phase::Initialization], || "exit initialization mode".to_string())?;
        self.ensure_built()?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), Failure> {
        self.expect_phase(&[Phase::Stepping, Phase::Initialization], || "terminate".to_string())?;
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Back to the instantiated state: parameters and inputs at their start values; the built
    /// model is kept and reused if the parameters stay. Allocates nothing.
    pub fn reset(&mut self) {
        self.set_start_values();
        self.diverged = false;
        if let Some(b) = self.built.as_mut() {
            b.sim.reset();
        }
        self.phase = Phase::Instantiated;
    }

    /// Whether the phase allows `what` (a closure: the message is only made for an error, so
    /// the checks of a step allocate nothing).
    fn expect_phase(&self, allowed: &[Phase], what: impl FnOnce() -> String) -> Result<(), Failure> {
        if allowed.contains(&self.phase) {
            Ok(())
        } else {
            Err(format!("cannot {} in phase {:?} (allowed in {allowed:?})", what(), self.phase))
        }
    }

    /// The scenario with the parameters (and, with force input, the force at t = 0) applied.
    fn scenario_with_parameters(&self) -> Result<Scenario, Failure> {
        let mut s = self.scenario.clone();
        s.load.speed = self.parameters[0];
        s.load.start_position = self.parameters[1];
        match self.options.inputs {
            InputMode::Force => s.load.force = Some(self.inputs[0]),
            InputMode::HeadMotion => {
                s.pantograph.as_mut().expect("prepared with a pantograph").static_uplift_force = self.parameters[2];
            }
        }
        catenary_core::scenario::validate::validate(&s).map_err(|e| e.to_string())?;
        Ok(s)
    }

    /// What the built model depends on besides the scenario.
    fn build_key(&self) -> [f64; 4] {
        let initial_force = if self.options.inputs == InputMode::Force { self.inputs[0] } else { 0.0 };
        [self.parameters[0], self.parameters[1], self.parameters[2], initial_force]
    }

    fn ensure_built(&mut self) -> Result<(), Failure> {
        let key = self.build_key();
        if self.built.as_ref().is_some_and(|b| b.key == key) {
            let b = self.built.as_mut().expect("checked");
            b.sim.reset();
        } else {
            let scenario = self.scenario_with_parameters()?;
            let sim = build(&scenario).map_err(|e| e.to_string())?;
            let observation = Observation::with_widths(sim.output_widths());
            self.built = Some(Built { sim, observation, key });
        }
        self.diverged = false;
        self.observe();
        Ok(())
    }

    /// Sets a parameter (before initialisation ends) or an input.
    pub fn set_real(&mut self, value_reference: u32, value: f64) -> Result<(), Failure> {
        let v = self.variable(value_reference)?;
        if !value.is_finite() {
            return Err(format!("{} = {value}: must be a finite value in {}", v.name, v.unit));
        }
        match v.causality {
            Causality::Parameter => {
                self.expect_phase(&[Phase::Instantiated, Phase::Initialization], || {
                    format!("set the parameter {}", v.name)
                })?;
                let index = match value_reference {
                    vr::SPEED => 0,
                    vr::START_POSITION => 1,
                    _ => 2,
                };
                let old = self.parameters[index];
                self.parameters[index] = value;
                // The scenario's own check names the key, the value and the range now, not later.
                if let Err(e) = self.scenario_with_parameters() {
                    self.parameters[index] = old;
                    return Err(e);
                }
            }
            Causality::Input => {
                self.expect_phase(&[Phase::Instantiated, Phase::Initialization, Phase::Stepping], || {
                    format!("set the input {}", v.name)
                })?;
                let index = usize::from(value_reference == vr::HEAD_VELOCITY);
                self.inputs[index] = value;
                if value_reference == vr::FORCE {
                    if let Some(b) = self.built.as_mut() {
                        b.sim.set_contact_force(value);
                    }
                }
            }
            Causality::Output | Causality::Independent => {
                return Err(format!("{} is an {:?} variable: it cannot be set", v.name, v.causality).to_lowercase())
            }
        }
        Ok(())
    }

    fn variable(&self, value_reference: u32) -> Result<&'static variables::Variable, Failure> {
        variables::find(self.options.inputs, value_reference)
            .ok_or_else(|| format!("no variable with value reference {value_reference} in this FMU"))
    }

    /// The value of a real variable now.
    pub fn get_real(&mut self, value_reference: u32) -> Result<f64, Failure> {
        let v = self.variable(value_reference)?;
        if v.kind != variables::Kind::Real {
            return Err(format!("{} is not a real variable", v.name));
        }
        Ok(match value_reference {
            vr::TIME => self.start_time + self.built.as_ref().map_or(0.0, |b| b.sim.time()),
            vr::SPEED => self.parameters[0],
            vr::START_POSITION => self.parameters[1],
            vr::STATIC_UPLIFT_FORCE => self.parameters[2],
            vr::FORCE | vr::HEAD_DISPLACEMENT => self.inputs[0],
            vr::HEAD_VELOCITY => self.inputs[1],
            _ => {
                self.outputs_available()?;
                let o = &self.outputs;
                match value_reference {
                    vr::HEIGHT => o.height,
                    vr::VELOCITY => o.velocity,
                    vr::ACCELERATION => o.acceleration,
                    vr::CONTACT_FORCE => o.contact_force,
                    vr::POSITION => o.position,
                    _ => o.support_uplift,
                }
            }
        })
    }

    /// The value of a Boolean variable now.
    pub fn get_boolean(&mut self, value_reference: u32) -> Result<bool, Failure> {
        let v = self.variable(value_reference)?;
        if v.kind != variables::Kind::Boolean {
            return Err(format!("{} is not a Boolean variable", v.name));
        }
        self.outputs_available()?;
        Ok(self.diverged)
    }

    /// Outputs exist from initialisation on (built on demand in initialisation mode).
    fn outputs_available(&mut self) -> Result<(), Failure> {
        match self.phase {
            Phase::Instantiated => Err("outputs are computed from initialization mode on".to_string()),
            Phase::Initialization if self.built.as_ref().is_none_or(|b| b.key != self.build_key()) => {
                self.ensure_built()
            }
            _ => Ok(()),
        }
    }

    /// Advances from the tool's time `t` by `h` (s), a whole number of internal steps, the inputs
    /// held (the force) or the head moving with its velocity. Allocates nothing.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        self.expect_phase(&[Phase::Stepping], || "do a step".to_string())?;
        let inputs = self.options.inputs;
        let (y, v) = (self.inputs[0], self.inputs[1]);
        let start_time = self.start_time;
        let b = self.built.as_mut().expect("built when initialisation ended");
        if self.diverged {
            return Err("the simulation has diverged: reset the FMU or set an earlier FMU state".to_string());
        }
        let dt = b.sim.time_step();
        let now = start_time + b.sim.time();
        // The tool's clock and ours agree to far better than a step: 1e-6 dt allows the round-off
        // of a sum of 1e9 steps, and catches any skipped or repeated step (and NaN).
        if !t.is_finite() || (t - now).abs() > 1e-6 * dt {
            return Err(format!(
                "communication point t = {t} s, but the model is at {now} s: steps must follow each other \
                 (set an FMU state to go back)"
            ));
        }
        let steps = (h / dt).round();
        if !h.is_finite() || steps < 1.0 || (steps * dt - h).abs() > 1e-9 * h {
            return Err(format!(
                "communication step h = {h} s is not a whole multiple of the internal step dt = {dt} s \
                 (the scenario's integrator.time_step)"
            ));
        }
        if steps > MAX_STEPS_PER_COMMUNICATION_STEP as f64 {
            return Err(format!(
                "communication step h = {h} s is {steps:e} internal steps of dt = {dt} s: allowed at most \
                 {MAX_STEPS_PER_COMMUNICATION_STEP} (h <= {:e} s); co-simulate with shorter steps",
                MAX_STEPS_PER_COMMUNICATION_STEP as f64 * dt
            ));
        }
        for i in 1..=steps as u64 {
            if inputs == InputMode::HeadMotion {
                b.sim.set_head_motion(y + v * (i as f64 * dt), v);
            }
            if let Err(e) = b.sim.step() {
                self.diverged = true;
                self.observe();
                return Err(e.to_string());
            }
        }
        self.observe();
        Ok(())
    }

    /// The outputs from the simulation now. Allocates nothing.
    fn observe(&mut self) {
        let Some(b) = self.built.as_mut() else { return };
        b.sim.observe_contact_point(&mut b.observation);
        let o = &b.observation;
        self.outputs = Outputs {
            height: o.contact_point_height,
            velocity: o.contact_point_height_rate,
            acceleration: o.contact_point_height_acceleration,
            contact_force: b.sim.contact_force(),
            position: o.pantograph_position,
            support_uplift: o.nearest_support_uplift,
        };
    }

    /// A snapshot of the instance (allocates).
    pub fn snapshot(&self) -> Result<FmuState, Failure> {
        let b = self.built.as_ref().ok_or("there is no state before initialization")?;
        Ok(FmuState { state: b.sim.snapshot(), inputs: self.inputs, diverged: self.diverged })
    }

    /// Continues from a snapshot of this FMU. Allocates nothing.
    pub fn restore(&mut self, state: &FmuState) -> Result<(), Failure> {
        self.expect_phase(&[Phase::Initialization, Phase::Stepping], || "set an FMU state".to_string())?;
        self.outputs_available()?;
        let b = self.built.as_mut().expect("built in initialization and step mode");
        b.sim.restore(&state.state).map_err(|e| e.to_string())?;
        if self.options.inputs == InputMode::Force {
            b.sim.set_contact_force(state.inputs[0]);
        }
        self.inputs = state.inputs;
        self.diverged = state.diverged;
        self.observe();
        Ok(())
    }
}
