//! Recording of output signals into buffers allocated before the run.

use crate::scenario::{Outputs, Signal};
use crate::simulation::{Observation, OutputWidths, Simulation};

/// One recorded signal: `samples x width` values, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub signal: Signal,
    /// Values per sample (1, or the number of supports or droppers).
    pub width: usize,
    /// Recorded values (unit of the signal), (samples_recorded x width).
    pub values: Vec<f64>,
}

/// Samples every `every` steps into preallocated channels.
#[derive(Clone, Debug)]
pub struct Recorder {
    /// Steps between samples.
    pub every: u64,
    /// Sample capacity.
    pub capacity: usize,
    /// Sample times (s), (samples_recorded).
    pub time: Vec<f64>,
    pub channels: Vec<Channel>,
    scratch: Observation,
}

impl Recorder {
    /// Steps between samples and samples kept for a run of `planned_steps` of `time_step` (s).
    pub fn layout(outputs: &Outputs, time_step: f64, planned_steps: u64) -> (u64, usize) {
        let every = outputs.sample_interval.map(|s| (s / time_step).round() as u64).unwrap_or(1).max(1);
        (every, (planned_steps / every) as usize + 1)
    }

    /// Values per sample of `signal`.
    pub fn width(signal: Signal, widths: OutputWidths) -> usize {
        match signal {
            Signal::SupportUplift => widths.supports,
            Signal::DropperForce | Signal::DropperSlack | Signal::DropperPosition => widths.droppers,
            Signal::ContactForce | Signal::PantographHeadDisplacement => widths.pantographs,
            Signal::ContactForceBySection => widths.pantographs * widths.sections,
            _ => 1,
        }
    }

    /// Bytes the recorder of such a run reserves: the sample times and every channel.
    pub fn bytes(outputs: &Outputs, time_step: f64, planned_steps: u64, widths: OutputWidths) -> f64 {
        let (_, capacity) = Self::layout(outputs, time_step, planned_steps);
        let per_sample: usize = 1 + outputs.signals().into_iter().map(|s| Self::width(s, widths)).sum::<usize>();
        capacity as f64 * per_sample as f64 * std::mem::size_of::<f64>() as f64
    }

    /// Sizes buffers for the planned run of `sim`.
    pub fn new(sim: &dyn Simulation, outputs: &Outputs) -> Recorder {
        let (every, capacity) = Self::layout(outputs, sim.time_step(), sim.planned_steps());
        let widths = sim.output_widths();
        let channels = outputs
            .signals()
            .into_iter()
            .map(|signal| {
                let width = Self::width(signal, widths);
                Channel { signal, width, values: Vec::with_capacity(capacity * width) }
            })
            .collect();
        Recorder {
            every,
            capacity,
            time: Vec::with_capacity(capacity),
            channels,
            scratch: Observation::with_widths(widths),
        }
    }

    /// Records the current state if its step is a sampling step. Allocates nothing while within
    /// capacity (always, for a run of the scenario's length).
    pub fn observe(&mut self, sim: &dyn Simulation) {
        if sim.step_index() % self.every != 0 || self.time.len() >= self.capacity {
            return;
        }
        let o = &mut self.scratch;
        sim.observe(o);
        self.time.push(o.time);
        for ch in &mut self.channels {
            match ch.signal {
                Signal::PantographPosition => ch.values.push(o.pantograph_position),
                Signal::ContactPointDisplacement => ch.values.push(o.contact_point_displacement),
                Signal::ContactPointHeight => ch.values.push(o.contact_point_height),
                Signal::ContactPointVelocity => ch.values.push(o.contact_point_velocity),
                Signal::ContactPointAcceleration => ch.values.push(o.contact_point_acceleration),
                Signal::SupportUplift => ch.values.extend_from_slice(&o.support_uplift),
                Signal::DropperForce => ch.values.extend_from_slice(&o.dropper_force),
                Signal::DropperSlack => ch.values.extend_from_slice(&o.dropper_slack),
                Signal::DropperPosition => ch.values.extend_from_slice(&o.dropper_position),
                Signal::ContactForce => ch.values.extend_from_slice(&o.contact_force),
                Signal::PantographHeadDisplacement => ch.values.extend_from_slice(&o.pantograph_head_displacement),
                Signal::ContactForceBySection => ch.values.extend_from_slice(&o.contact_force_by_section),
            }
        }
    }

    /// Samples recorded so far.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    pub fn channel(&self, signal: Signal) -> Option<&Channel> {
        self.channels.iter().find(|c| c.signal == signal)
    }
}
