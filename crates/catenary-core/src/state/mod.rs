//! The carried state of a simulation as one value: what a step reads and writes that the model
//! does not fix and that is not scratch memory. [`crate::simulation::Simulation::snapshot`] copies
//! it out, `restore` and `reset` copy one back without allocating, and a restored run continues
//! bit for bit as the uninterrupted one (tests/state.rs). A state serialises to bytes
//! ([`State::to_bytes`], postcard with a format header) for pickling and FMI state serialisation.

mod dynamics;
mod moving;
mod resting;

pub use dynamics::Dynamics;
pub use moving::{DropperRing, MovingState};
pub use resting::RestingState;

use crate::scenario::Frame;

/// Leads every serialised state: the format and its version.
const MAGIC: &[u8; 8] = b"catst\x00\x02\x00"; // 2: the pantograph head command

/// The state of either frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum State {
    Resting(RestingState),
    Moving(MovingState),
}

/// A state that does not fit the simulation it is restored into, or bytes that are not a state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StateError {
    /// A state of the other frame.
    #[error("a {found:?}-frame state cannot be restored into a {expected:?}-frame simulation")]
    Frame { expected: Frame, found: Frame },
    /// A state of a differently sized model.
    #[error("the state has {found} {what}, the simulation {expected}: it comes from another model")]
    Shape { what: &'static str, expected: usize, found: usize },
    /// The state's effective matrix could not be factored: its slack set is not one this model
    /// can have.
    #[error("the state's effective matrix: {0}")]
    Factor(crate::linalg::FactorError),
    /// Bytes that do not decode to a state of this version.
    #[error("not a catenary-rt state of this version: {0}")]
    Decode(String),
}

impl StateError {
    pub(crate) fn check(what: &'static str, expected: usize, found: usize) -> Result<(), StateError> {
        if expected == found {
            Ok(())
        } else {
            Err(StateError::Shape { what, expected, found })
        }
    }
}

impl State {
    pub fn frame(&self) -> Frame {
        match self {
            State::Resting(_) => Frame::Resting,
            State::Moving(_) => Frame::Moving,
        }
    }

    /// The shared dynamic part.
    pub fn dynamics(&self) -> &Dynamics {
        match self {
            State::Resting(s) => &s.dynamics,
            State::Moving(s) => &s.dynamics,
        }
    }

    /// Steps taken.
    pub fn step(&self) -> u64 {
        self.dynamics().step
    }

    /// Time t (s).
    pub fn time(&self) -> f64 {
        self.dynamics().time
    }

    /// The state as bytes: a format header, then the postcard encoding (exact: every f64 bit kept).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        let body = postcard::to_allocvec(self).expect("a state always encodes");
        out.extend_from_slice(&body);
        out
    }

    /// The state encoded by [`State::to_bytes`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, StateError> {
        let body = bytes
            .strip_prefix(MAGIC.as_slice())
            .ok_or_else(|| StateError::Decode("the format header is missing or of another version".to_string()))?;
        postcard::from_bytes(body).map_err(|e| StateError::Decode(e.to_string()))
    }

    /// The resting-frame state, or the error for restoring this one into a resting simulation.
    pub(crate) fn as_resting(&self) -> Result<&RestingState, StateError> {
        match self {
            State::Resting(s) => Ok(s),
            other => Err(StateError::Frame { expected: Frame::Resting, found: other.frame() }),
        }
    }

    /// The moving-frame state, or the error for restoring this one into a moving simulation.
    pub(crate) fn as_moving(&self) -> Result<&MovingState, StateError> {
        match self {
            State::Moving(s) => Ok(s),
            other => Err(StateError::Frame { expected: Frame::Moving, found: other.frame() }),
        }
    }
}
