//! The fixed-rate HiL server: each period, take the newest valid input frame of the session's
//! peer, advance the moving-frame model by one period with its contact force, answer the peer
//! with the contact-wire motion.
//!
//! The loop is driven by absolute deadlines (no drift), allocates nothing and runs no Python.
//! The session (docs/hil-protocol.md, "Session and threat model") locks to one peer: the one
//! named in the configuration, or the source of the first valid frame. Frames from any other
//! source are counted as foreign and never answered, so neither their forces nor their commands
//! reach the model. Every fault is counted and none is fatal: bad frames are rejected by reason,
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
use serde::Serialize;

use crate::auth::{Authenticator, TAG_SIZE};
use crate::clock::{now_ns, sleep_until, spin_until};
use crate::histogram::{Histogram, Percentiles};
use crate::log::{LogRecord, LogWriter};
use crate::protocol::{
    sequence_distance, status, InputFrame, OutputFrame, Reject, COMMAND_RESET, INPUT_SIZE, OUTPUT_SIZE, REJECT_REASONS,
};
use crate::realtime::{apply, rt_throttling, RealtimeOptions, ThreadUsage};
use crate::HilError;

/// The default plausibility bound on the input force is this many times the scenario's static
/// contact force (its pantograph's uplift, or `load.force`) ...
pub const DEFAULT_FORCE_BOUND_FACTOR: f64 = 10.0;
/// ... and never below this (N): EN 50367 caps the mean contact force near 200 N and measured
/// peaks stay below 500 N, so a larger reading is a fault, not a pantograph.
pub const MIN_DEFAULT_FORCE_BOUND_N: f64 = 1000.0;

/// Server settings.
#[derive(Clone, Debug)]
pub struct ServerConfig {
    pub bind: SocketAddr,
    /// Loop rate (Hz); the model's time step is its period.
    pub rate_hz: f64,
    /// Stop this long (s) after the loop starts, whatever happens; None: until SIGINT/SIGTERM.
    pub duration_s: Option<f64>,
    /// Periods without a valid input frame after which the watchdog engages.
    pub watchdog_periods: u64,
    /// Safe behaviour: the contact force ramps linearly from its last valid value to zero over
    /// this time (s), so the wire relaxes to its static sag without a jump.
    pub safe_ramp_s: f64,
    /// Loop delay (s) the outputs are predicted over (0: no compensation):
    /// `z(t + d) = z + d z' + d^2/2 z''`.
    pub compensate_delay_s: f64,
    /// A frame is late when its one-way delay exceeds the smallest seen by this many periods.
    pub late_periods: f64,
    /// The only source whose frames are used; None: the source of the first valid frame.
    pub peer: Option<SocketAddr>,
    /// Input frames whose |contact force| exceeds this (N) are rejected as implausible; None:
    /// [`DEFAULT_FORCE_BOUND_FACTOR`] times the scenario's static contact force, at least
    /// [`MIN_DEFAULT_FORCE_BOUND_N`].
    pub max_contact_force_n: Option<f64>,
    /// Frame authentication (shared key), or none.
    pub auth: Authenticator,
    /// Spin on the clock to each deadline instead of sleeping (for a dedicated core).
    pub busy_poll: bool,
    pub realtime: RealtimeOptions,
    /// Optional per-period log (CSV), written by a non-real-time thread; opened before the loop.
    pub log_path: Option<std::path::PathBuf>,
    /// Refuse a model estimated to need more than this (bytes; None: no check).
    pub memory_limit_bytes: Option<u64>,
}

impl ServerConfig {
    pub fn new(bind: SocketAddr, rate_hz: f64) -> Self {
        ServerConfig {
            bind,
            rate_hz,
            duration_s: None,
            watchdog_periods: 50,
            safe_ramp_s: 0.5,
            compensate_delay_s: 0.0,
            late_periods: 1.0,
            peer: None,
            max_contact_force_n: None,
            auth: Authenticator::none(),
            busy_poll: false,
            realtime: RealtimeOptions::default(),
            log_path: None,
            memory_limit_bytes: None,
        }
    }

    /// Checks every setting; the message names the setting, the value and what is allowed.
    pub fn check(&self) -> Result<(), HilError> {
        crate::check_rate(self.rate_hz)?;
        crate::check_non_negative(&[
            ("duration", self.duration_s.unwrap_or(0.0), "s"),
            ("safe_ramp", self.safe_ramp_s, "s"),
            ("compensate", self.compensate_delay_s, "s"),
            ("late_periods", self.late_periods, "periods"),
        ])?;
        if let Some(d) = self.duration_s {
            crate::check_period_count("duration", d, self.rate_hz)?;
        }
        if let Some(f) = self.max_contact_force_n {
            if f.is_nan() || f <= 0.0 {
                return Err(HilError::Config(format!("max_contact_force = {f} N is out of range: allowed > 0 N")));
            }
        }
        if self.watchdog_periods == 0 {
            return Err(HilError::Config("watchdog_periods = 0 is out of range: allowed >= 1".to_string()));
        }
        self.realtime.check()
    }
}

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

/// The scenario the server runs: the moving frame at the loop's period, driven by a force. A
/// `[pantograph]` in the scenario is the rig's: it is removed and its uplift becomes the initial
/// force (the rig's pantograph presses with it at rest).
pub fn prepare_scenario(scenario: &Scenario, rate_hz: f64, duration_s: Option<f64>) -> Result<Scenario, HilError> {
    crate::check_rate(rate_hz)?;
    if scenario.frame != catenary_core::scenario::Frame::Moving {
        return Err(HilError::Config(
            "the HiL server runs the moving-frame model: the scenario needs frame = \"moving\"".to_string(),
        ));
    }
    let mut s = scenario.clone();
    if let Some(p) = s.pantograph.take() {
        s.load.force = Some(p.total_uplift(s.load.speed));
    }
    s.integrator.time_step = 1.0 / rate_hz;
    // The model's own step count only sizes recorders; the loop decides when to stop.
    s.integrator.duration = duration_s.unwrap_or(3600.0).max(s.integrator.time_step);
    Ok(Scenario::from_toml(&s.to_toml())?)
}

/// Warnings about where the server listens.
fn bind_warnings(config: &ServerConfig) -> Vec<String> {
    let ip = config.bind.ip();
    let mut warnings = Vec::new();
    if ip.is_unspecified() {
        warnings.push(format!(
            "listening on every interface ({}): any host that reaches this port can send frames; bind to the rig's \
             interface, and use --peer and --key-file on a shared network",
            config.bind
        ));
    } else if !ip.is_loopback() && !config.auth.enabled() {
        warnings.push(format!(
            "listening on {} without --key-file: a host on that network can forge the rig's frames",
            config.bind
        ));
    }
    warnings
}

pub struct Server {
    config: ServerConfig,
    socket: UdpSocket,
    sim: MovingSimulation,
    max_force: f64,
    log: Option<LogWriter>,
    warnings: Vec<String>,
}

impl Server {
    pub fn new(config: ServerConfig, scenario: &Scenario) -> Result<Self, HilError> {
        config.check()?;
        let scenario = prepare_scenario(scenario, config.rate_hz, config.duration_s)?;
        let static_force = scenario.load.force.unwrap_or(0.0).abs();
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
        Ok(Server { sim, socket, max_force, log, warnings, config })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.socket.local_addr().expect("a bound socket has an address")
    }

    /// Contact-wire height at the contact point (m) and its first two rates along the path
    /// (m/s, m/s^2), from the core: static + dynamic, or the static sag alone.
    fn contact_wire_motion(&self, dynamic: bool) -> (f64, f64, f64) {
        let m = if dynamic { self.sim.contact_wire_motion() } else { self.sim.static_contact_wire_motion() };
        (m.height, m.velocity, m.acceleration)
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
        let now = now_ns();
        Session {
            stats: ServerStatistics {
                rate_hz: self.config.rate_hz,
                dof: self.sim.dof_count(),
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

    /// Reads every datagram waiting; returns the newest valid frame of the peer and whether any
    /// of this period's valid frames asked for a reset.
    fn drain_inputs(&mut self, s: &mut Session, woke: u64) -> (Option<InputFrame>, bool) {
        let mut fresh: Option<InputFrame> = None;
        let mut reset = false;
        // WouldBlock (nothing more to read) or a transient error ends the draining.
        while let Ok((len, from)) = self.socket.recv_from(&mut s.buffer) {
            s.stats.frames.received += 1;
            if s.peer.is_some_and(|p| p != from) {
                s.stats.frames.foreign += 1;
                continue;
            }
            let frame = match self.accept(&s.buffer[..len]) {
                Ok(f) => f,
                Err(reason) => {
                    s.rejected[reason.index()] += 1;
                    continue;
                }
            };
            if let Some(r) = fresh.or(s.newest) {
                let d = sequence_distance(frame.sequence, r.sequence);
                if d == 0 {
                    s.rejected[Reject::Duplicate.index()] += 1;
                    continue;
                }
                if d < 0 {
                    s.rejected[Reject::OutOfOrder.index()] += 1;
                    continue;
                }
                // Sequence numbers skipped since the newest frame seen.
                s.stats.frames.lost += (d - 1) as u64;
            }
            if s.peer.is_none() {
                // The first valid frame locks the session to its source.
                s.peer = Some(from);
            }
            let delay = woke as i128 - frame.send_time_ns as i128;
            s.min_delay_ns = s.min_delay_ns.min(delay);
            if (delay - s.min_delay_ns) as f64 > self.config.late_periods * s.period_ns as f64 {
                s.stats.frames.late += 1;
            }
            if fresh.is_some() {
                s.stats.frames.superseded += 1;
            }
            // A command is honoured even when a newer frame supersedes its force this period.
            reset |= frame.flags & COMMAND_RESET != 0;
            fresh = Some(frame);
        }
        (fresh, reset)
    }

    /// A datagram of the peer as a frame: tag, layout, reserved bits and the force bound.
    fn accept(&self, datagram: &[u8]) -> Result<InputFrame, Reject> {
        let frame = InputFrame::decode(self.config.auth.open(datagram, INPUT_SIZE)?)?;
        if frame.contact_force.abs() > self.max_force {
            return Err(Reject::ImplausibleForce);
        }
        Ok(frame)
    }

    /// The contact force of this period: the input's, or the watchdog's ramp to zero.
    fn contact_force(&self, s: &mut Session, input: &InputFrame) -> f64 {
        if s.period - s.last_valid_period <= self.config.watchdog_periods {
            return input.contact_force;
        }
        if !s.watchdog {
            s.watchdog = true;
            s.stats.watchdog_engagements += 1;
            s.watchdog_start_force = input.contact_force;
            s.watchdog_since = s.period;
        }
        s.stats.watchdog_periods += 1;
        let elapsed = (s.period - s.watchdog_since) as f64 / self.config.rate_hz;
        s.watchdog_start_force * (1.0 - elapsed / self.config.safe_ramp_s.max(1e-9)).max(0.0)
    }

    /// One period: wait for its deadline, take the newest valid input, step, answer. Allocates
    /// nothing (a reset command copies the model's initial state back: `Simulation::reset`).
    pub fn period(&mut self, s: &mut Session) {
        if self.config.busy_poll {
            spin_until(s.deadline);
        } else {
            sleep_until(s.deadline);
        }
        let woke = now_ns();
        s.wake.record(woke.saturating_sub(s.deadline));
        s.period += 1;
        // 1. Newest valid input frame of the peer.
        let (fresh, reset) = self.drain_inputs(s, woke);
        if let Some(f) = fresh {
            s.stats.frames.used += 1;
            if reset {
                self.sim.reset();
                s.diverged = false;
                s.stats.resets += 1;
            }
            s.newest = Some(f);
            s.last_valid_period = s.period;
            s.watchdog = false;
        }
        let Some(input) = s.newest else {
            // No rig yet: the model waits at rest.
            self.next_deadline(s, None);
            return;
        };
        // 2. Contact force, or the safe behaviour.
        let force = self.contact_force(s, &input);
        // 3. One model step; a diverged model answers its static state until a reset.
        if !s.diverged {
            self.sim.set_contact_force(force);
            match self.sim.step() {
                Ok(()) => {
                    s.stats.model_steps += 1;
                    s.frozen = self.contact_wire_motion(true);
                }
                Err(e) => {
                    s.diverged = true;
                    s.stats.divergences += 1;
                    if s.stats.divergence.is_none() {
                        s.stats.divergence = Some(e.to_string()); // once per run: allocates on failure only
                    }
                    s.frozen = self.contact_wire_motion(false);
                }
            }
        }
        // 4. Answer.
        let flags = self.answer(s, &input, 0);
        // 5. Timing.
        let started = s.deadline;
        let done = self.next_deadline(s, Some(woke));
        if let Some(tx) = &s.log_tx {
            let record = LogRecord {
                period: s.period,
                wake_latency_ns: woke.saturating_sub(started),
                compute_ns: done - woke,
                status: flags,
                answered_sequence: input.sequence,
                contact_force: force,
                height: s.frozen.0,
            };
            if tx.try_send(record).is_err() {
                s.stats.log_records_dropped += 1;
            }
        }
    }

    /// Sends the peer the contact-wire motion with the status flags (and `extra` flags); returns
    /// the flags sent.
    fn answer(&self, s: &mut Session, input: &InputFrame, extra: u16) -> u16 {
        let (mut z, mut zd, zdd) = s.frozen;
        let d = self.config.compensate_delay_s;
        let mut flags = extra;
        if d > 0.0 {
            z += d * zd + 0.5 * d * d * zdd;
            zd += d * zdd;
            flags |= status::COMPENSATED;
        }
        if s.watchdog {
            flags |= status::WATCHDOG;
        }
        if s.diverged {
            flags |= status::DIVERGED;
        }
        if s.overran {
            flags |= status::OVERRUN;
        }
        s.output_sequence = s.output_sequence.wrapping_add(1);
        let mut frame = [0u8; OUTPUT_SIZE];
        OutputFrame {
            status: flags,
            sequence: s.output_sequence,
            answered_sequence: input.sequence,
            send_time_ns: now_ns(),
            answered_send_time_ns: input.send_time_ns,
            simulated_time: self.sim.time(),
            height: z,
            velocity: zd,
            acceleration: zdd,
        }
        .encode(&mut frame);
        s.out[..OUTPUT_SIZE].copy_from_slice(&frame);
        let len = self.config.auth.seal(&mut s.out, OUTPUT_SIZE);
        if let Some(p) = s.peer {
            let _ = self.socket.send_to(&s.out[..len], p); // a full socket buffer drops the frame: the rig counts it
        }
        flags
    }

    /// Moves the deadline on by one period, skipping (and counting) those already past; records
    /// the compute time of a period that stepped the model (woke: its wake-up). Returns the time.
    fn next_deadline(&self, s: &mut Session, woke: Option<u64>) -> u64 {
        let done = now_ns();
        if let Some(woke) = woke {
            s.compute.record(done - woke);
        }
        s.deadline += s.period_ns;
        s.overran = done > s.deadline;
        if s.overran {
            s.stats.overruns += 1;
            // Skip deadlines already past: keep the absolute grid, count what was missed.
            let missed = (done - s.deadline) / s.period_ns;
            s.stats.missed_periods += missed;
            s.deadline += missed * s.period_ns;
        }
        done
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
        stats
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
