//! An FMU state: what FMI's get/set FMU state carry, and its serialised bytes (a format header,
//! the inputs, the divergence flag, then the core's state encoding).

use catenary_core::simulation::State;

use crate::phase::Failure;

/// A snapshot of an instance: the simulation's state, the inputs and the divergence flag.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuState {
    pub(crate) state: State,
    pub(crate) inputs: [f64; 2],
    pub(crate) diverged: bool,
}

const STATE_MAGIC: &[u8; 8] = b"catfmu\x00\x01";

impl FmuState {
    /// The bytes of FMI's serialised state (allocates).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = STATE_MAGIC.to_vec();
        for x in self.inputs {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.push(self.diverged as u8);
        out.extend_from_slice(&self.state.to_bytes());
        out
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Self, Failure> {
        let body = bytes
            .strip_prefix(STATE_MAGIC.as_slice())
            .filter(|b| b.len() > 17)
            .ok_or_else(|| format!("not a serialised state of this FMU ({} bytes, without its header)", bytes.len()))?;
        let input = |i: usize| f64::from_le_bytes(body[8 * i..8 * i + 8].try_into().expect("8 bytes"));
        let state = State::from_bytes(&body[17..]).map_err(|e| e.to_string())?;
        Ok(FmuState { state, inputs: [input(0), input(1)], diverged: body[16] != 0 })
    }
}
