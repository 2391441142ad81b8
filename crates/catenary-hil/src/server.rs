//! The fixed-rate HiL server: each period, take the newest valid input frame, advance the
//! moving-frame model by one period with its contact force, answer with the contact-wire motion.
//!
//! The loop is driven by absolute deadlines (no drift), allocates nothing and runs no Python.
//! Every fault is counted and none is fatal: bad frames are rejected by reason, sequence gaps count
//! as lost, frames whose one-way delay exceeds the smallest seen by more than `late_periods`
//! periods count as late (and are still used if newest), a missing input stream engages the
//! watchdog, a diverged model is reported in the status and the loop keeps answering.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::sync_channel;

use catenary_core::mesh::Wire;
use catenary_core::moving::MovingSimulation;
use catenary_core::simulation::Simulation;
use catenary_core::Scenario;
use serde::Serialize;

use crate::clock::{now_ns, sleep_until};
use crate::histogram::{Histogram, Percentiles};
use crate::protocol::{sequence_distance, status, InputFrame, OutputFrame, Reject, COMMAND_RESET, OUTPUT_SIZE};
use crate::realtime::{apply, RealtimeOptions};
use crate::HilError;

/// Server settings.
#[derive(Clone, Debug, PartialEq)]
pub struct ServerConfig {
    pub bind: SocketAddr,
    /// Loop rate (Hz); the model's time step is its period.
    pub rate_hz: f64,
    /// Stop after this long (s) of model time; None: until SIGINT/SIGTERM.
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
    pub realtime: RealtimeOptions,
    /// Optional per-period log (CSV), written by a non-real-time thread.
    pub log_path: Option<std::path::PathBuf>,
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
            realtime: RealtimeOptions::default(),
            log_path: None,
        }
    }
}

/// Frame counters.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct FrameCounts {
    /// Datagrams read.
    pub received: u64,
    /// Valid frames whose force drove a period.
    pub used: u64,
    /// Valid frames replaced by a newer one within the same period.
    pub superseded: u64,
    /// Valid frames counted late (used if newest).
    pub late: u64,
    /// Sequence numbers never seen (gaps).
    pub lost: u64,
    /// Rejected datagrams by reason.
    pub rejected: std::collections::BTreeMap<&'static str, u64>,
}

/// What the server reports on exit.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct ServerStatistics {
    pub rate_hz: f64,
    pub dof: usize,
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
    pub resets: u64,
    pub log_records_dropped: u64,
    pub warnings: Vec<String>,
    /// Why the loop ended: "duration" or "signal".
    pub stopped_by: &'static str,
    /// Wall time of the loop (s): with absolute deadlines, (periods + missed) / wall = rate.
    pub wall_time_s: f64,
}

/// One per-period log record.
#[derive(Clone, Copy, Debug)]
struct LogRecord {
    period: u64,
    wake_latency_ns: u64,
    compute_ns: u64,
    status: u16,
    answered_sequence: u32,
    contact_force: f64,
    height: f64,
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

pub struct Server {
    config: ServerConfig,
    socket: UdpSocket,
    sim: MovingSimulation,
    initial: MovingSimulation,
    speed: f64,
}

impl Server {
    pub fn new(config: ServerConfig, scenario: &Scenario) -> Result<Self, HilError> {
        let scenario = prepare_scenario(scenario, config.rate_hz, config.duration_s)?;
        let sim = MovingSimulation::from_scenario(&scenario)?;
        let socket = UdpSocket::bind(config.bind).map_err(|e| HilError::Io(format!("bind {}: {e}", config.bind)))?;
        socket.set_nonblocking(true).map_err(|e| HilError::Io(e.to_string()))?;
        Ok(Server { initial: sim.clone(), sim, socket, speed: scenario.load.speed, config })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.socket.local_addr().expect("a bound socket has an address")
    }

    /// Contact-wire height at the contact point (static + dynamic, m) and its first two rates
    /// along the path (m/s, m/s^2): the static sag's by central differences over 5 cm.
    fn contact_wire_motion(&self) -> (f64, f64, f64) {
        let m = &self.sim.model;
        let st = &self.sim.state;
        let x = m.load_position(st.time);
        let h = 0.05;
        let s = |x: f64| m.statics.displacement(Wire::Contact, x);
        let (s0, sp, sm) = (s(x), s(x + h), s(x - h));
        let v = self.speed;
        let (observe_d, observe_v, observe_a) = self.dynamic_contact_point();
        (s0 + observe_d, observe_v + v * (sp - sm) / (2.0 * h), observe_a + v * v * (sp - 2.0 * s0 + sm) / (h * h))
    }

    fn dynamic_contact_point(&self) -> (f64, f64, f64) {
        let g = self.sim.model.contact_point();
        let st = &self.sim.state;
        (g.dot(&st.displacement), g.dot(&st.velocity), g.dot(&st.acceleration))
    }

    /// Runs until the duration is reached or `stop` is set (SIGINT/SIGTERM).
    pub fn run(&mut self, stop: &AtomicBool) -> ServerStatistics {
        let mut session = self.start();
        session.stats.stopped_by = "signal";
        while !stop.load(Ordering::Relaxed) {
            if session.max_periods.is_some_and(|m| session.stats.model_steps >= m) {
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
        let (log_tx, log_thread) = match &self.config.log_path {
            Some(path) => {
                let (tx, rx) = sync_channel::<LogRecord>(65_536);
                let path = path.clone();
                (Some(tx), Some(std::thread::spawn(move || write_log(&path, rx))))
            }
            None => (None, None),
        };
        Session {
            stats: ServerStatistics {
                rate_hz: self.config.rate_hz,
                dof: self.sim.dof_count(),
                warnings: apply(&self.config.realtime),
                ..Default::default()
            },
            period_ns,
            max_periods: self.config.duration_s.map(|d| (d * self.config.rate_hz).round() as u64),
            rejected: [0; 8],
            log_tx,
            log_thread,
            wake: Histogram::new(),
            compute: Histogram::new(),
            buffer: [0; 2048],
            out: [0; OUTPUT_SIZE],
            peer: None,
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
            started_ns: now_ns(),
            deadline: now_ns() + period_ns,
            period: 0,
        }
    }

    /// One period: wait for its deadline, take the newest valid input, step, answer. Allocates
    /// nothing (a reset command re-initialises the model, which allocates once).
    pub fn period(&mut self, s: &mut Session) {
        let period_ns = s.period_ns;
        sleep_until(s.deadline);
        let woke = now_ns();
        s.wake.record(woke.saturating_sub(s.deadline));
        s.period += 1;
        // 1. Newest valid input frame.
        let mut fresh: Option<InputFrame> = None;
        let mut reset = false;
        // WouldBlock (nothing more to read) or a transient error ends the draining.
        while let Ok((len, from)) = self.socket.recv_from(&mut s.buffer) {
            s.stats.frames.received += 1;
            let frame = match InputFrame::decode(&s.buffer[..len]) {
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
            let delay = woke as i128 - frame.send_time_ns as i128;
            s.min_delay_ns = s.min_delay_ns.min(delay);
            if (delay - s.min_delay_ns) as f64 > self.config.late_periods * period_ns as f64 {
                s.stats.frames.late += 1;
            }
            if fresh.is_some() {
                s.stats.frames.superseded += 1;
            }
            // A command is honoured even when a newer frame supersedes its force this period.
            reset |= frame.flags & COMMAND_RESET != 0;
            fresh = Some(frame);
            s.peer = Some(from);
        }
        if let Some(f) = fresh {
            s.stats.frames.used += 1;
            if reset {
                self.sim.clone_from(&self.initial);
                s.diverged = false;
                s.stats.resets += 1;
            }
            s.newest = Some(f);
            s.last_valid_period = s.period;
            s.watchdog = false;
        }
        let Some(input) = s.newest else {
            // No rig yet: the model waits at rest.
            s.deadline += period_ns;
            return;
        };
        // 2. Contact force, or the safe behaviour.
        let force = if s.period - s.last_valid_period > self.config.watchdog_periods {
            if !s.watchdog {
                s.watchdog = true;
                s.stats.watchdog_engagements += 1;
                s.watchdog_start_force = input.contact_force;
                s.watchdog_since = s.period;
            }
            s.stats.watchdog_periods += 1;
            let elapsed = (s.period - s.watchdog_since) as f64 / self.config.rate_hz;
            s.watchdog_start_force * (1.0 - elapsed / self.config.safe_ramp_s.max(1e-9)).max(0.0)
        } else {
            input.contact_force
        };
        // 3. One model step.
        if !s.diverged {
            self.sim.set_contact_force(force);
            match self.sim.step() {
                Ok(()) => {
                    s.stats.model_steps += 1;
                    s.frozen = self.contact_wire_motion();
                }
                Err(_) => {
                    s.diverged = true;
                    s.stats.divergences += 1;
                }
            }
        }
        // 4. Answer.
        let (mut z, mut zd, zdd) = s.frozen;
        let d = self.config.compensate_delay_s;
        let mut flags = 0u16;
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
        .encode(&mut s.out);
        if let Some(p) = s.peer {
            let _ = self.socket.send_to(&s.out, p); // a full socket buffer drops the frame: the rig counts it
        }
        // 5. Timing.
        let done = now_ns();
        s.compute.record(done - woke);
        let started = s.deadline;
        s.deadline += period_ns;
        s.overran = done > s.deadline;
        if s.overran {
            s.stats.overruns += 1;
            // Skip deadlines already past: keep the absolute grid, count what was missed.
            let missed = (done - s.deadline) / period_ns;
            s.stats.missed_periods += missed;
            s.deadline += missed * period_ns;
        }
        if let Some(tx) = &s.log_tx {
            let record = LogRecord {
                period: s.period,
                wake_latency_ns: woke.saturating_sub(started),
                compute_ns: done - woke,
                status: flags,
                answered_sequence: input.sequence,
                contact_force: force,
                height: z,
            };
            if tx.try_send(record).is_err() {
                s.stats.log_records_dropped += 1;
            }
        }
    }

    /// Ends a session: joins the log writer and returns the statistics.
    pub fn finish(&mut self, mut s: Session) -> ServerStatistics {
        drop(s.log_tx.take());
        if let Some(t) = s.log_thread.take() {
            let _ = t.join();
        }
        let mut stats = s.stats;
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
    rejected: [u64; 8],
    log_tx: Option<std::sync::mpsc::SyncSender<LogRecord>>,
    log_thread: Option<std::thread::JoinHandle<()>>,
    wake: Histogram,
    compute: Histogram,
    buffer: [u8; 2048],
    out: [u8; OUTPUT_SIZE],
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
    started_ns: u64,
    deadline: u64,
    period: u64,
}

fn write_log(path: &std::path::Path, rx: std::sync::mpsc::Receiver<LogRecord>) {
    use std::io::Write;
    let Ok(file) = std::fs::File::create(path) else { return };
    let mut w = std::io::BufWriter::new(file);
    let _ = writeln!(w, "period,wake_latency_us,compute_us,status,answered_sequence,contact_force_N,height_m");
    for r in rx {
        let _ = writeln!(
            w,
            "{},{:.3},{:.3},{},{},{:.6},{:.9}",
            r.period,
            r.wake_latency_ns as f64 / 1e3,
            r.compute_ns as f64 / 1e3,
            r.status,
            r.answered_sequence,
            r.contact_force,
            r.height
        );
    }
}
