//! The fixed-rate HiL server: each period, take the newest valid input frame of the session's
//! peer, advance the moving-frame model by one period with its contact force, answer the peer
//! with the contact-wire motion.
//!
//! The loop is driven by absolute deadlines (no drift), allocates nothing and runs no Python.
//! The session (docs/hil-protocol.md, "Session and threat model") starts with a handshake (the
//! rig's HELLO, the server's WELCOME with a fresh nonce) and locks to one peer: the one named in
//! the configuration, or the source of the first valid frame that carries this session's nonce.
//! Frames from any other source are counted as foreign and never answered, so neither their
//! forces nor their commands reach the model; frames of another session are rejected. Every fault is counted and none is fatal: bad frames are rejected by reason,
//! sequence gaps count as lost, frames whose one-way delay exceeds the smallest seen by more than
//! `late_periods` periods count as late (and are still used if newest), a missing input stream
//! engages the watchdog, a diverged model answers its static state, flagged, until a RESET or
//! the end. The run ends after `duration_s` of wall time from its start whatever happens.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::sync_channel;

use catenary_core::memory::MemoryEstimate;
use catenary_core::moving::MovingSimulation;
use catenary_core::simulation::Simulation;
use catenary_core::Scenario;

use crate::auth::TAG_SIZE;
use crate::clock::now_ns;
use crate::histogram::Histogram;
use crate::log::{LogRecord, LogWriter};
use crate::protocol::{status, InputFrame, Reject, OUTPUT_SIZE, REJECT_REASONS};
use crate::realtime::{apply, rt_throttling, ThreadUsage};
use crate::HilError;

mod config;
mod period;
mod statistics;

use config::bind_warnings;
pub use config::{ForeignDrop, ServerConfig, DEFAULT_FORCE_BOUND_FACTOR, MIN_DEFAULT_FORCE_BOUND_N};
pub use statistics::{FrameCounts, ServerStatistics, MAX_PEER_REJECTED_SHARE, MIN_PEER_DATAGRAMS_JUDGED};

/// Most HELLOs answered in one period before the lock: a flood of them costs a bounded number of
/// sends per period; an unanswered rig repeats its HELLO next period.
pub const MAX_WELCOMES_PER_PERIOD: u32 = 8;

/// The scenario the server runs: the moving frame at the loop's period, driven by the rig's force.
/// A single `[pantograph]` in the scenario is the rig's: it is removed and its uplift becomes the
/// initial force (the rig's pantograph presses with it at rest). With several, the rig's is
/// `pantograph.external` (the leading one, 0, unless the scenario names another: `serve
/// --rig-pantograph`); the server simulates the others (docs/hil-protocol.md, "Virtual pantographs").
pub fn prepare_scenario(scenario: &Scenario, rate_hz: f64, duration_s: Option<f64>) -> Result<Scenario, HilError> {
    crate::check_rate(rate_hz)?;
    let longest = catenary_core::scenario::integrator::MAX_TIME_STEP_S;
    if 1.0 / rate_hz > longest {
        return Err(HilError::Config(format!(
            "rate = {rate_hz} Hz is out of range: allowed >= {} Hz (the model steps one period, and \
             integrator.time_step is at most {longest} s)",
            1.0 / longest
        )));
    }
    if scenario.frame != catenary_core::scenario::Frame::Moving {
        return Err(HilError::Config(
            "the HiL server runs the moving-frame model: the scenario needs frame = \"moving\"".to_string(),
        ));
    }
    let mut s = scenario.clone();
    match &mut s.pantograph {
        Some(p) if p.pantograph_count() > 1 => {
            p.external.get_or_insert(0);
        }
        _ => {
            if let Some(p) = s.pantograph.take() {
                s.load.force = Some(p.total_uplift(s.load.speed));
            }
        }
    }
    s.integrator.time_step = 1.0 / rate_hz;
    // The model's own step count only sizes recorders; the loop decides when to stop.
    s.integrator.duration = duration_s.unwrap_or(3600.0).max(s.integrator.time_step);
    Ok(Scenario::from_toml(&s.to_toml())?)
}

pub struct Server {
    config: ServerConfig,
    socket: UdpSocket,
    sim: MovingSimulation,
    max_force: f64,
    log: Option<LogWriter>,
    warnings: Vec<String>,
    /// The session's nonce (fresh for each server: a capture of another session never matches).
    server_nonce: u64,
}

impl Server {
    pub fn new(config: ServerConfig, scenario: &Scenario) -> Result<Self, HilError> {
        config.check()?;
        let scenario = prepare_scenario(scenario, config.rate_hz, config.duration_s)?;
        // The rig's pantograph's static force: the load's, or (virtual pantographs) its uplift.
        let uplift =
            scenario.pantograph.as_ref().map(|p| p.design(p.external.unwrap_or(0)).total_uplift(scenario.load.speed));
        let static_force = scenario.load.force.or(uplift).unwrap_or(0.0).abs();
        let max_force = config
            .max_contact_force_n
            .unwrap_or((DEFAULT_FORCE_BOUND_FACTOR * static_force).max(MIN_DEFAULT_FORCE_BOUND_N));
        if let Some(limit) = config.memory_limit_bytes {
            MemoryEstimate::for_scenario(&scenario).check(limit, false)?;
        }
        let log = config.log_path.as_deref().map(LogWriter::create).transpose()?;
        let sim = MovingSimulation::from_scenario(&scenario)?;
        let socket = UdpSocket::bind(config.bind).map_err(|e| HilError::Io(format!("bind {}: {e}", config.bind)))?;
        socket.set_nonblocking(true).map_err(|e| HilError::Io(e.to_string()))?;
        let warnings = bind_warnings(&config);
        let server_nonce = crate::protocol::fresh_nonce()?;
        Ok(Server { sim, socket, max_force, log, warnings, config, server_nonce })
    }

    /// With [`ForeignDrop::Kernel`], connects the socket to the session's peer: the kernel then
    /// delivers only its datagrams. A refusal leaves the loop reading and comparing (as `Read`).
    pub(super) fn drop_foreign_in_kernel(&self, peer: SocketAddr) {
        if self.config.foreign_drop == ForeignDrop::Kernel {
            let _ = self.socket.connect(peer);
        }
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.socket.local_addr().expect("a bound socket has an address")
    }

    /// Runs until the duration has passed since the start, or `stop` is set (SIGINT/SIGTERM).
    pub fn run(&mut self, stop: &AtomicBool) -> ServerStatistics {
        let mut session = self.start();
        session.stats.stopped_by = "signal";
        while !stop.load(Ordering::Relaxed) {
            if session.max_periods.is_some_and(|m| session.period + session.stats.missed_periods >= m) {
                session.stats.stopped_by = "duration";
                break;
            }
            self.period(&mut session);
        }
        self.finish(session)
    }

    /// Everything the loop keeps between periods, allocated here, before the first period.
    pub fn start(&mut self) -> Session {
        let server_nonce = self.server_nonce;
        let period_ns = (1e9 / self.config.rate_hz).round() as u64;
        let mut warnings = std::mem::take(&mut self.warnings);
        warnings.extend(apply(&self.config.realtime));
        if self.config.busy_poll && self.config.realtime.fifo_priority.is_some() {
            if let Some(runtime) = rt_throttling() {
                warnings.push(format!(
                    "busy-poll under SCHED_FIFO with real-time throttling on (kernel.sched_rt_runtime_us = {runtime}): \
                     the loop will be stopped for the rest of every throttling period (50 ms a second by default); \
                     set kernel.sched_rt_runtime_us = -1 on a dedicated core, or busy-poll without --realtime"
                ));
            }
        }
        let (log_tx, log_thread) = match self.log.take() {
            Some(writer) => {
                let (tx, rx) = sync_channel::<LogRecord>(65_536);
                (Some(tx), Some(std::thread::spawn(move || writer.write_all(rx))))
            }
            None => (None, None),
        };
        if let Some(peer) = self.config.peer {
            self.drop_foreign_in_kernel(peer);
        }
        let now = now_ns();
        Session {
            stats: ServerStatistics {
                rate_hz: self.config.rate_hz,
                dof: self.sim.dof_count(),
                pantographs: self.sim.model().pantographs().positions().len(),
                rig_pantograph: self.sim.model().pantographs().driven(),
                authenticated: self.config.auth.enabled(),
                max_contact_force_n: self.max_force,
                busy_poll: self.config.busy_poll,
                warnings,
                ..Default::default()
            },
            period_ns,
            max_periods: self.config.duration_s.map(|d| (d * self.config.rate_hz).round() as u64),
            rejected: [0; REJECT_REASONS],
            log_tx,
            log_thread,
            wake: Histogram::new(),
            compute: Histogram::new(),
            buffer: [0; 2048],
            out: [0; OUTPUT_SIZE + TAG_SIZE],
            peer: self.config.peer,
            server_nonce,
            rig_nonce: None,
            welcomes_this_period: 0,
            newest: None,
            last_valid_period: 0,
            watchdog: false,
            watchdog_start_force: 0.0,
            watchdog_since: 0,
            diverged: false,
            overran: false,
            min_delay_ns: i128::MAX,
            output_sequence: 0,
            frozen: (0.0, 0.0, 0.0),
            usage_at_start: ThreadUsage::now(),
            started_ns: now,
            deadline: now + period_ns,
            period: 0,
        }
    }

    /// Ends a session: tells the peer (a last frame flagged STOPPED), joins the log writer and
    /// returns the statistics.
    pub fn finish(&mut self, mut s: Session) -> ServerStatistics {
        // What arrived after the last period: counted, so that every datagram sent before the stop
        // is in the statistics.
        while let Ok((_, from)) = self.socket.recv_from(&mut s.buffer) {
            s.stats.frames.received += 1;
            if s.peer.is_some_and(|p| p != from) {
                s.stats.frames.foreign += 1;
            } else {
                s.stats.frames.unread_at_stop += 1;
            }
        }
        // Only to a locked peer: the notice carries the session's nonces, and no other rig's.
        if let Some(input) = s.newest {
            self.answer(&mut s, &input, status::STOPPED);
        }
        drop(s.log_tx.take());
        if let Some(t) = s.log_thread.take() {
            s.stats.log_error = match t.join() {
                Ok(Ok(())) => None,
                Ok(Err(e)) => Some(e),
                Err(_) => Some("the log writer stopped unexpectedly".to_string()),
            };
        }
        let usage = ThreadUsage::now().since(&s.usage_at_start);
        let mut stats = s.stats;
        stats.minor_page_faults = usage.minor_faults;
        stats.major_page_faults = usage.major_faults;
        stats.voluntary_context_switches = usage.voluntary_switches;
        stats.involuntary_context_switches = usage.involuntary_switches;
        stats.peer = s.peer.map(|p| p.to_string());
        stats.wall_time_s = now_ns().saturating_sub(s.started_ns) as f64 * 1e-9;
        stats.periods = s.period;
        stats.wake_latency = s.wake.percentiles();
        stats.compute = s.compute.percentiles();
        stats.frames.rejected = Reject::named_counts(&s.rejected);
        stats.failure = stats.session_failure();
        stats
    }
}

impl Session {
    /// Counts a rejected datagram by reason, and as the peer's once the session has one.
    fn reject(&mut self, reason: Reject) {
        self.rejected[reason.index()] += 1;
        if self.peer.is_some() {
            self.stats.frames.rejected_from_peer += 1;
        }
    }
}

/// The loop's state between periods.
pub struct Session {
    pub stats: ServerStatistics,
    period_ns: u64,
    max_periods: Option<u64>,
    rejected: [u64; REJECT_REASONS],
    log_tx: Option<std::sync::mpsc::SyncSender<LogRecord>>,
    log_thread: Option<std::thread::JoinHandle<Result<(), String>>>,
    wake: Histogram,
    compute: Histogram,
    buffer: [u8; 2048],
    out: [u8; OUTPUT_SIZE + TAG_SIZE],
    peer: Option<SocketAddr>,
    /// This session's nonce, sent in every WELCOME and answer; and the locked rig's.
    server_nonce: u64,
    rig_nonce: Option<u64>,
    welcomes_this_period: u32,
    newest: Option<InputFrame>,
    last_valid_period: u64,
    watchdog: bool,
    watchdog_start_force: f64,
    watchdog_since: u64,
    diverged: bool,
    overran: bool,
    min_delay_ns: i128,
    output_sequence: u32,
    frozen: (f64, f64, f64),
    usage_at_start: ThreadUsage,
    started_ns: u64,
    deadline: u64,
    period: u64,
}
