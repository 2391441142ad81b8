//! The resting frame's carried state.

use super::{Dynamics, StateError};
use crate::mesh::SparseVector;

/// Everything a resting-frame step carries to the next.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RestingState {
    pub(crate) dynamics: Dynamics,
    /// Slack flag per dropper, (n_droppers).
    pub(crate) dropper_slack: Vec<bool>,
    /// Step of each dropper's last state change (0: none), (n_droppers).
    pub(crate) last_switch: Vec<u64>,
    /// Element holding the load point (the search hint of the next step).
    pub(crate) load_element: usize,
    /// The previous step's load vector times the prescribed force (N).
    pub(crate) last_load: SparseVector,
    /// Element holding each contact point (search hints), (n_contacts: one per pantograph, two
    /// on tension sections).
    pub(crate) contact_elements: Vec<usize>,
    /// Each contact's force after the last step (N), (n_contacts): a pantograph's share on each
    /// wire it touches.
    pub(crate) wire_forces: Vec<f64>,
}

impl RestingState {
    pub fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }
    /// Slack flag per dropper of the line, (n_droppers).
    pub fn dropper_slack(&self) -> &[bool] {
        &self.dropper_slack
    }

    pub(crate) fn check_shape(&self, other: &RestingState) -> Result<(), StateError> {
        self.dynamics.check_shape(&other.dynamics)?;
        StateError::check("droppers", self.dropper_slack.len(), other.dropper_slack.len())?;
        StateError::check("dropper switch steps", self.last_switch.len(), other.last_switch.len())?;
        StateError::check("contact points", self.contact_elements.len(), other.contact_elements.len())?;
        StateError::check("contact points", self.wire_forces.len(), other.wire_forces.len())
    }

    /// Copies `other` (checked by [`RestingState::check_shape`]) into `self`, without allocating.
    pub(crate) fn copy_from(&mut self, other: &RestingState) {
        self.dynamics.copy_from(&other.dynamics);
        self.dropper_slack.copy_from_slice(&other.dropper_slack);
        self.last_switch.copy_from_slice(&other.last_switch);
        self.load_element = other.load_element;
        self.last_load = other.last_load;
        self.contact_elements.copy_from_slice(&other.contact_elements);
        self.wire_forces.copy_from_slice(&other.wire_forces);
    }
}
