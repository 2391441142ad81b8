//! catenary-hil: the real-time hardware-in-the-loop runtime around the moving-frame catenary model.
//!
//! [`server`]: a fixed-rate UDP loop (absolute deadlines, no allocation, no Python) that answers a
//! pantograph test rig's measured contact force with the contact-wire motion, every period.
//! [`protocol`]: the versioned binary frames (docs/hil-protocol.md). [`rig`]: a virtual rig for
//! development and CI. [`realtime`]: optional SCHED_FIFO, mlockall and CPU pinning.

pub mod clock;
pub mod histogram;
pub mod protocol;
pub mod realtime;
pub mod rig;
pub mod server;

/// Why the runtime could not start (it never fails once running).
#[derive(Debug, thiserror::Error)]
pub enum HilError {
    #[error(transparent)]
    Scenario(#[from] catenary_core::ScenarioError),
    #[error(transparent)]
    Model(#[from] catenary_core::ModelError),
    #[error("{0}")]
    Config(String),
    #[error("{0}")]
    Io(String),
}

/// Checks a loop rate (Hz): 1 ..= 100 000.
pub fn check_rate(rate_hz: f64) -> Result<(), HilError> {
    if rate_hz.is_finite() && (1.0..=100_000.0).contains(&rate_hz) {
        Ok(())
    } else {
        Err(HilError::Config(format!("rate = {rate_hz} Hz is out of range: allowed 1 ..= 100000 Hz")))
    }
}
