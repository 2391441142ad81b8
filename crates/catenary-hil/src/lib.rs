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
            return Err(HilError::Config(format!("{key} = {} is out of range: allowed >= 0 {unit}", shown(value))));
        }
    }
    Ok(())
}

/// A setting's value as a user typed it: plain decimals, or an exponent for very large or small
/// magnitudes (Rust's `{}` writes 1e300 as 301 digits).
pub fn shown(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Checks settings that must be finite and within `0 ..= max`, each `(key, value, max, unit)`: the
/// durations whose huge values would never end a wait, or make every answer non-finite.
pub fn check_bounded(settings: &[(&str, f64, f64, &str)]) -> Result<(), HilError> {
    for &(key, value, max, unit) in settings {
        if !(value.is_finite() && (0.0..=max).contains(&value)) {
            return Err(HilError::Config(format!(
                "{key} = {} is out of range: allowed 0 ..= {max} {unit}",
                shown(value)
            )));
        }
    }
    Ok(())
}

/// Longest a rig waits for a first answer or a next one (s): an hour; a longer wait is a mistake.
pub const MAX_TIMEOUT_S: f64 = 3600.0;
/// Longest loop delay the outputs are predicted over (s): the quadratic predictor's error grows as
/// the cube of the horizon, and rig delays are milliseconds (docs/hil-protocol.md).
pub const MAX_COMPENSATED_DELAY_S: f64 = 0.1;
/// Longest watchdog ramp (s), actuator pure delay (s; its delay line is held in memory) and lag
/// time constant (s).
pub const MAX_SAFE_RAMP_S: f64 = 60.0;
pub const MAX_ACTUATOR_DELAY_S: f64 = 1.0;
pub const MAX_ACTUATOR_LAG_S: f64 = 10.0;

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
