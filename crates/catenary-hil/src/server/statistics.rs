//! What a server run reports.

use serde::Serialize;

use crate::histogram::Percentiles;

/// Frame counters.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct FrameCounts {
    /// Datagrams read.
    pub received: u64,
    /// Datagrams from a source other than the session's peer: dropped unread, never answered.
    pub foreign: u64,
    /// Valid frames whose force drove a period.
    pub used: u64,
    /// The peer's datagrams still waiting when the loop stopped (read, not decoded).
    pub unread_at_stop: u64,
    /// Valid frames replaced by a newer one within the same period.
    pub superseded: u64,
    /// Valid frames counted late (used if newest).
    pub late: u64,
    /// Sequence numbers never seen (gaps).
    pub lost: u64,
    /// Rejected datagrams of the peer by reason.
    pub rejected: std::collections::BTreeMap<&'static str, u64>,
}

/// What the server reports on exit.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct ServerStatistics {
    pub rate_hz: f64,
    pub dof: usize,
    /// Pantographs on the train (the rig's and those the server simulates), and which is the
    /// rig's (0: the leading one).
    pub pantographs: usize,
    pub rig_pantograph: usize,
    /// The session's peer (HOST:PORT), once locked.
    pub peer: Option<String>,
    /// Whether frames were authenticated (HMAC-SHA256 tags).
    pub authenticated: bool,
    /// The plausibility bound on the input force (N).
    pub max_contact_force_n: f64,
    /// Whether the loop spun to its deadlines instead of sleeping.
    pub busy_poll: bool,
    /// Periods executed, and those after the first valid input (the model's steps).
    pub periods: u64,
    pub model_steps: u64,
    /// Periods whose work ended after the next deadline, and deadlines skipped entirely.
    pub overruns: u64,
    pub missed_periods: u64,
    /// Wake-up latency (actual wake - deadline) and compute time (wake -> output sent).
    pub wake_latency: Percentiles,
    pub compute: Percentiles,
    pub frames: FrameCounts,
    pub watchdog_engagements: u64,
    pub watchdog_periods: u64,
    pub divergences: u64,
    /// The first divergence's report (step, time, reason).
    pub divergence: Option<String>,
    pub resets: u64,
    /// Page faults of the loop thread during the run (minor: no disk; major: from disk).
    pub minor_page_faults: u64,
    pub major_page_faults: u64,
    /// Context switches of the loop thread during the run: waits (sleeps) and preemptions.
    pub voluntary_context_switches: u64,
    pub involuntary_context_switches: u64,
    pub log_records_dropped: u64,
    /// Why the log could not be written completely, if it could not.
    pub log_error: Option<String>,
    pub warnings: Vec<String>,
    /// Why the loop ended: "duration" or "signal".
    pub stopped_by: &'static str,
    /// Wall time of the loop (s): with absolute deadlines, (periods + missed) / wall = rate.
    pub wall_time_s: f64,
}
