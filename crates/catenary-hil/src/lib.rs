//! catenary-hil: the real-time hardware-in-the-loop runtime around the moving-frame catenary model.
//!
//! [`server`]: a fixed-rate UDP loop (absolute deadlines, no allocation, no Python) that answers a
//! pantograph test rig's measured contact force with the contact-wire motion, every period.
//! [`protocol`]: the versioned binary frames (docs/hil-protocol.md). [`rig`]: a virtual rig for
//! development and CI. [`realtime`]: optional SCHED_FIFO, mlockall and CPU pinning. [`auth`]:
//! the optional shared-key frame tags. [`log`]: the server's per-period CSV log.

pub mod auth;
pub mod clock;
pub mod histogram;
pub mod log;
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
    /// The run would need more memory than the machine has.
    #[error("{0}")]
    Memory(String),
}

/// Checks a loop rate (Hz): 1 ..= 100 000.
pub fn check_rate(rate_hz: f64) -> Result<(), HilError> {
    if rate_hz.is_finite() && (1.0..=100_000.0).contains(&rate_hz) {
        Ok(())
    } else {
        Err(HilError::Config(format!("rate = {rate_hz} Hz is out of range: allowed 1 ..= 100000 Hz")))
    }
}

/// Most periods one run may last: 2^40 (over three years at 10 kHz); beyond it counters and
/// sizes would lose meaning.
pub const MAX_PERIODS: f64 = (1u64 << 40) as f64;

/// Checks settings that must be finite and >= 0, each `(key, value, unit)`.
pub fn check_non_negative(settings: &[(&str, f64, &str)]) -> Result<(), HilError> {
    for &(key, value, unit) in settings {
        if !(value.is_finite() && value >= 0.0) {
            return Err(HilError::Config(format!("{key} = {value} is out of range: allowed >= 0 {unit}")));
        }
    }
    Ok(())
}

/// Checks that `seconds` at `rate_hz` is a number of periods the runtime can count.
pub fn check_period_count(key: &str, seconds: f64, rate_hz: f64) -> Result<(), HilError> {
    let periods = seconds * rate_hz;
    if seconds.is_finite() && seconds >= 0.0 && periods <= MAX_PERIODS {
        Ok(())
    } else {
        Err(HilError::Config(format!(
            "{key} = {seconds} s is out of range: allowed 0 ..= {:.4e} s at {rate_hz} Hz",
            MAX_PERIODS / rate_hz
        )))
    }
}
