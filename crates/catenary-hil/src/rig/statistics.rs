//! What a rig run records and reports, and when its session counts as failed.

use serde::Serialize;

use crate::histogram::Percentiles;

/// A rig session is a failed one (the rig exits non-zero, naming which) when, over the periods it
/// recorded, more than this share had no new answer (lost, rejected or late answers: the actuator
/// held a stale command) ...
pub const MAX_SHARE_WITHOUT_ANSWER: f64 = 0.2;
/// ... or more than this share of the answers carried WATCHDOG (the server did not hear the rig:
/// the wire followed the safe ramp, not the rig's force) ...
pub const MAX_SHARE_WATCHDOG: f64 = 0.05;
/// ... or more than this share of the datagrams from the server's address were rejected (a replay,
/// another session's frames, a wrong key) ...
pub const MAX_SHARE_REJECTED: f64 = 0.1;
/// ... judged once this many periods were recorded (fewer say nothing either way).
pub const MIN_PERIODS_JUDGED: u64 = 50;

/// What the rig recorded, one entry per period after the first answer.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct RigRecord {
    /// Time since the first answer (s).
    pub time: Vec<f64>,
    /// True contact force (N) and the sensor's reading sent to the model (N).
    pub contact_force: Vec<f64>,
    pub measured_force: Vec<f64>,
    /// Actuator position (m) and the height the model commanded (m).
    pub actuator_position: Vec<f64>,
    pub commanded_height: Vec<f64>,
    /// Pan-head displacement from its static configuration (m).
    pub head_displacement: Vec<f64>,
}

/// What the rig reports.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct RigStatistics {
    pub rate_hz: f64,
    pub periods: u64,
    pub overruns: u64,
    pub wake_latency: Percentiles,
    /// Input send -> answer received, from the echoed timestamps (us).
    pub round_trip: Percentiles,
    pub answers_received: u64,
    pub answers_rejected: std::collections::BTreeMap<&'static str, u64>,
    /// Periods without a new answer (the actuator held its last command).
    pub periods_without_answer: u64,
    /// Periods recorded (after the first answer).
    pub recorded_periods: u64,
    /// Periods spent on the handshake (HELLO until the server's WELCOME), and whether it completed.
    pub handshake_periods: u64,
    pub session_established: bool,
    pub answers_with_watchdog: u64,
    pub answers_diverged: u64,
    pub compensated: bool,
    pub warnings: Vec<String>,
    /// Why the rig stopped: "duration", "signal", "server_stopped" (its last frame said so),
    /// "server_silent" (no answer for `answer_timeout_s`) or "no_server" (no answer within
    /// `connect_timeout_s` of the start).
    pub stopped_by: &'static str,
    /// Why the session failed ([`RigStatistics::session_failure`]), if it did.
    pub failure: Option<String>,
}

impl RigStatistics {
    /// Why this session failed, if it did: no server, a silent server, or a session in which too
    /// many answers were missing, WATCHDOG or rejected ([`MAX_SHARE_WITHOUT_ANSWER`],
    /// [`MAX_SHARE_WATCHDOG`], [`MAX_SHARE_REJECTED`], from [`MIN_PERIODS_JUDGED`] periods).
    pub fn session_failure(&self) -> Option<String> {
        let rejected: u64 = self.answers_rejected.values().sum();
        let share = |part: u64, whole: u64| if whole == 0 { 0.0 } else { part as f64 / whole as f64 };
        let percent = |x: f64| format!("{:.1} %", 100.0 * x);
        match self.stopped_by {
            "no_server" => return Some("no_server".to_string()),
            "server_silent" => return Some("server_silent".to_string()),
            _ => {}
        }
        if self.recorded_periods < MIN_PERIODS_JUDGED {
            return None;
        }
        let missing = share(self.periods_without_answer, self.recorded_periods);
        let watchdog = share(self.answers_with_watchdog, self.answers_received);
        let refused = share(rejected, rejected + self.answers_received);
        if missing > MAX_SHARE_WITHOUT_ANSWER {
            Some(format!(
                "answers_missing: {} of {} periods had no new answer ({}, allowed {})",
                self.periods_without_answer,
                self.recorded_periods,
                percent(missing),
                percent(MAX_SHARE_WITHOUT_ANSWER)
            ))
        } else if watchdog > MAX_SHARE_WATCHDOG {
            Some(format!(
                "answers_watchdog: {} of {} answers carried WATCHDOG ({}, allowed {}): the server did not hear this rig",
                self.answers_with_watchdog,
                self.answers_received,
                percent(watchdog),
                percent(MAX_SHARE_WATCHDOG)
            ))
        } else if refused > MAX_SHARE_REJECTED {
            Some(format!(
                "answers_rejected: {rejected} of {} datagrams from the server's address were rejected ({}, allowed {})",
                rejected + self.answers_received,
                percent(refused),
                percent(MAX_SHARE_REJECTED)
            ))
        } else {
            None
        }
    }
}
