//! Recording of output signals into buffers allocated before the run.

use crate::mesh::Wire;
use crate::resting::RestingSimulation;
use crate::scenario::Signal;

/// One recorded signal: `samples x width` values, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub signal: Signal,
    /// Values per sample (1, n_masts or n_droppers).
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
}

impl Recorder {
    /// Sizes buffers for the whole run of `sim`.
    pub fn for_simulation(sim: &RestingSimulation) -> Recorder {
        let m = &sim.model;
        let out = &m.scenario.outputs;
        let every = out.sample_interval.map(|s| (s / m.time_step).round() as u64).unwrap_or(1).max(1);
        let capacity = (m.step_count / every) as usize + 1;
        let channels = out
            .signals()
            .into_iter()
            .map(|signal| {
                let width = match signal {
                    Signal::SupportUplift => m.structure.mast_nodes.len(),
                    Signal::DropperForce | Signal::DropperSlack => m.droppers.len(),
                    _ => 1,
                };
                Channel { signal, width, values: Vec::with_capacity(capacity * width) }
            })
            .collect();
        Recorder { every, capacity, time: Vec::with_capacity(capacity), channels }
    }

    /// Records the current state if its step is a sampling step. Allocates nothing while within
    /// capacity (always, for a run of the scenario's length).
    pub fn observe(&mut self, sim: &RestingSimulation) {
        if sim.state.step % self.every != 0 || self.time.len() >= self.capacity {
            return;
        }
        let m = &sim.model;
        let st = &sim.state;
        let mesh = m.mesh();
        let x = m.load_position(st.time);
        let loc = mesh.locate_from(st.load_element, x);
        let g = mesh.displacement_at(loc, Wire::Contact);
        self.time.push(st.time);
        for ch in &mut self.channels {
            match ch.signal {
                Signal::PantographPosition => ch.values.push(x),
                Signal::ContactPointDisplacement => ch.values.push(g.dot(&st.displacement)),
                Signal::ContactPointHeight => ch.values.push(g.dot(&st.displacement) + g.dot(&m.statics.displacement)),
                Signal::ContactPointVelocity => {
                    let slope = mesh.slope_at(loc, Wire::Contact);
                    ch.values.push(g.dot(&st.velocity) + m.scenario.load.speed * slope.dot(&st.displacement));
                }
                Signal::SupportUplift => {
                    for &node in &m.structure.mast_nodes {
                        ch.values.push(st.displacement[mesh.displacement_dof(node, Wire::Contact)]);
                    }
                }
                Signal::DropperForce => {
                    for (d, &slack) in m.droppers.iter().zip(&st.dropper_slack) {
                        ch.values.push(d.tension(d.elongation.dot(&st.displacement), slack));
                    }
                }
                Signal::DropperSlack => {
                    for &slack in &st.dropper_slack {
                        ch.values.push(if slack { 1.0 } else { 0.0 });
                    }
                }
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
