//! The moving frame's carried state.

use super::{Dynamics, StateError};

/// The dropper states of the endless line: a ring of slots, each holding the global id of the
/// dropper in it (-1: none), its slack flag and the step of its last change (0: none). A dropper
/// entering the domain takes its slot with its static state.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DropperRing {
    pub(crate) id: Vec<i64>,
    pub(crate) slack: Vec<bool>,
    pub(crate) last_switch: Vec<u64>,
    /// The stitch wire (its support's number) in each stitch-wire slot (-1: none).
    pub(crate) stitch: Vec<i64>,
}

impl DropperRing {
    /// `slots` empty dropper slots and `stitch_slots` empty stitch-wire slots.
    pub(crate) fn new(slots: usize, stitch_slots: usize) -> Self {
        DropperRing {
            id: vec![-1; slots],
            slack: vec![false; slots],
            last_switch: vec![0; slots],
            stitch: vec![-1; stitch_slots],
        }
    }

    pub(crate) fn slots(&self) -> usize {
        self.id.len()
    }
}

/// Everything a moving-frame step carries to the next.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MovingState {
    pub(crate) dynamics: Dynamics,
    /// The states of the droppers that are or were lately in the domain.
    pub(crate) ring: DropperRing,
    /// The previous step's prescribed force (N).
    pub(crate) last_force: f64,
    /// Steps the low-rank solver handed to the refactorisation (supports beyond its band).
    pub(crate) low_rank_fallbacks: u64,
}

impl MovingState {
    pub fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }
    /// Steps the low-rank solver handed to the refactorisation.
    pub fn low_rank_fallbacks(&self) -> u64 {
        self.low_rank_fallbacks
    }

    pub(crate) fn check_shape(&self, other: &MovingState) -> Result<(), StateError> {
        self.dynamics.check_shape(&other.dynamics)?;
        for (what, a, b) in [
            ("dropper ring slots", self.ring.slots(), other.ring.slots()),
            ("dropper ring slack flags", self.ring.slack.len(), other.ring.slack.len()),
            ("dropper ring switch steps", self.ring.last_switch.len(), other.ring.last_switch.len()),
            ("stitch-wire slots", self.ring.stitch.len(), other.ring.stitch.len()),
        ] {
            StateError::check(what, a, b)?;
        }
        Ok(())
    }

    /// Copies `other` (checked by [`MovingState::check_shape`]) into `self`, without allocating.
    pub(crate) fn copy_from(&mut self, other: &MovingState) {
        self.dynamics.copy_from(&other.dynamics);
        self.ring.id.copy_from_slice(&other.ring.id);
        self.ring.slack.copy_from_slice(&other.ring.slack);
        self.ring.last_switch.copy_from_slice(&other.ring.last_switch);
        self.ring.stitch.copy_from_slice(&other.ring.stitch);
        self.last_force = other.last_force;
        self.low_rank_fallbacks = other.low_rank_fallbacks;
    }
}
