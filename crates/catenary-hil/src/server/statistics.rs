//! What a server run reports.

use serde::Serialize;

use crate::histogram::Percentiles;

/// A session whose peer's datagrams were rejected more often than this share (of those rejected,
/// used and superseded) is a failed one: the rig was not heard, or something else spoke as it ...
pub const MAX_PEER_REJECTED_SHARE: f64 = 0.5;
/// ... judged once the peer sent at least this many datagrams (fewer say nothing either way).
pub const MIN_PEER_DATAGRAMS_JUDGED: u64 = 20;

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
    /// Rejected datagrams by reason: any source's before the session is locked, the peer's after.
    pub rejected: std::collections::BTreeMap<&'static str, u64>,
    /// Of those, the ones from the session's peer (named with --peer, or locked).
    pub rejected_from_peer: u64,
    /// Valid HELLOs received, WELCOMEs sent, and HELLOs left for the next period (more than
    /// `MAX_WELCOMES_PER_PERIOD` in one period).
    pub hellos: u64,
    pub welcomes_sent: u64,
    pub hellos_unanswered: u64,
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
    /// Why the session failed although the loop ran to its end ([`ServerStatistics::session_failure`]),
    /// if it did: `serve` then exits 1.
    pub failure: Option<String>,
    /// Wall time of the loop (s): with absolute deadlines, (periods + missed) / wall = rate.
    pub wall_time_s: f64,
}

impl ServerStatistics {
    /// Why this session failed although the loop ran to its end, if it did: the model diverged,
    /// or most of the peer's frames were rejected (thresholds: [`MAX_PEER_REJECTED_SHARE`],
    /// [`MIN_PEER_DATAGRAMS_JUDGED`]). The log's failure is reported beside it (`log_error`).
    pub fn session_failure(&self) -> Option<String> {
        if self.divergences > 0 {
            return Some(format!(
                "the model diverged {} time(s); first: {}",
                self.divergences,
                self.divergence.as_deref().unwrap_or("?")
            ));
        }
        let f = &self.frames;
        let judged = f.rejected_from_peer + f.used + f.superseded;
        if judged >= MIN_PEER_DATAGRAMS_JUDGED && f.rejected_from_peer as f64 > MAX_PEER_REJECTED_SHARE * judged as f64
        {
            let reasons: Vec<String> =
                f.rejected.iter().filter(|(_, &n)| n > 0).map(|(k, n)| format!("{k} {n}")).collect();
            return Some(format!(
                "{} of the peer's {judged} datagrams were rejected (more than {:.0} %: {}): the session was not the rig's",
                f.rejected_from_peer,
                100.0 * MAX_PEER_REJECTED_SHARE,
                reasons.join(", ")
            ));
        }
        None
    }
}
