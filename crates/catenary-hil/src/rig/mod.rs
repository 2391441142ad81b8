//! A virtual pantograph test rig for development and CI: a lumped-mass pantograph pressed against
//! an actuator that reproduces the model's contact-wire height (first-order lag and pure delay), a
//! force sensor with noise, closing the loop with the server over UDP at a fixed rate.
//!
//! Impedance control as on a real rig: the rig measures the contact force between actuator and
//! pan head and sends it; the model answers with the wire height at the contact point, which the
//! actuator follows. The pantograph is integrated with the catenary's scheme against the actuator
//! as a rigid wire ([`PantographState::step_on_rigid_wire`]).

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};

use catenary_core::integrate::Newmark;
use catenary_core::pantograph::{PantographModel, PantographState};
use catenary_core::scenario::PantographSpec;

use crate::auth::{Authenticator, TAG_SIZE};
use crate::clock::{now_ns, sleep_until};
use crate::histogram::Histogram;
use crate::protocol::{
    sequence_distance, status, InputFrame, OutputFrame, Reject, COMMAND_HELLO, INPUT_SIZE, OUTPUT_SIZE, REJECT_REASONS,
};
use crate::realtime::{apply, RealtimeOptions};
use crate::HilError;

mod statistics;
pub use statistics::{
    RigRecord, RigStatistics, MAX_SHARE_REJECTED, MAX_SHARE_WATCHDOG, MAX_SHARE_WITHOUT_ANSWER, MIN_PERIODS_JUDGED,
};

/// Most periods of answer age the rig-side predictor extrapolates over (besides the actuator
/// delay); an older answer is predicted this far only.
const MAX_PREDICTED_AGE_PERIODS: f64 = 3.0;

/// Signals recorded per period (the fields of [`RigRecord`]).
const RECORDED_SIGNALS: usize = 6;

/// Rig settings.
#[derive(Clone, Debug)]
pub struct RigConfig {
    pub connect: SocketAddr,
    /// Local address to send from (a fixed port for a server's `--peer`); None: an ephemeral port.
    pub local: Option<SocketAddr>,
    pub rate_hz: f64,
    /// Recorded run length after the first answer (s).
    pub duration_s: f64,
    pub pantograph: PantographSpec,
    /// Train speed (m/s): sets the aerodynamic uplift.
    pub speed: f64,
    /// The pantograph's integration scheme (the scenario's).
    pub scheme: Newmark,
    /// Actuator: pure delay (s) and first-order lag time constant (s; 0: none).
    pub actuator_delay_s: f64,
    pub actuator_lag_s: f64,
    /// Delay compensation: command the actuator with the wire height predicted to the moment it
    /// will be reached, `z + h z' + h^2/2 z''`, h = the answer's age (from the echoed send time)
    /// plus the actuator delay.
    pub compensate: bool,
    /// Force-sensor noise, standard deviation (N), and its random seed.
    pub sensor_noise_n: f64,
    pub seed: u64,
    pub realtime: RealtimeOptions,
    /// Frame authentication (the server's shared key), or none.
    pub auth: Authenticator,
    /// Give up when the server has not answered this long (s) after the start ...
    pub connect_timeout_s: f64,
    /// ... or stops answering for this long (s) after its first answer.
    pub answer_timeout_s: f64,
    /// Refuse a record larger than this (bytes; None: no limit but the address space).
    pub memory_limit_bytes: Option<u64>,
}

impl RigConfig {
    /// The record's size for the configured duration (bytes).
    pub fn record_bytes(&self) -> f64 {
        ((self.duration_s * self.rate_hz).ceil() + 1.0) * (RECORDED_SIGNALS * std::mem::size_of::<f64>()) as f64
    }
}

pub struct Rig {
    config: RigConfig,
    socket: UdpSocket,
    model: PantographModel,
    /// This session's nonce (fresh for each run).
    rig_nonce: u64,
}

impl Rig {
    pub fn new(config: RigConfig) -> Result<Self, HilError> {
        crate::check_rate(config.rate_hz)?;
        crate::check_non_negative(&[("duration", config.duration_s, "s"), ("noise", config.sensor_noise_n, "N")])?;
        crate::check_bounded(&[
            ("delay", config.actuator_delay_s, crate::MAX_ACTUATOR_DELAY_S, "s"),
            ("lag", config.actuator_lag_s, crate::MAX_ACTUATOR_LAG_S, "s"),
            ("connect_timeout", config.connect_timeout_s, crate::MAX_TIMEOUT_S, "s"),
            ("answer_timeout", config.answer_timeout_s, crate::MAX_TIMEOUT_S, "s"),
        ])?;
        crate::check_period_count("duration", config.duration_s, config.rate_hz)?;
        crate::check_period_count("delay", config.actuator_delay_s, config.rate_hz)?;
        if let Some(limit) = config.memory_limit_bytes {
            let needed = config.record_bytes();
            if needed > limit as f64 {
                return Err(HilError::Memory(format!(
                    "duration = {} s at {} Hz needs {:.3} GB for the rig's record, more than the {:.3} GB available",
                    config.duration_s,
                    config.rate_hz,
                    needed * 1e-9,
                    limit as f64 * 1e-9
                )));
            }
        }
        config.realtime.check()?;
        let dt = 1.0 / config.rate_hz;
        let model = PantographModel::build(&config.pantograph, &config.scheme, dt, config.speed)
            .map_err(|e| HilError::Config(format!("pantograph: {e}")))?;
        // The local address of the server's family and scope; a connected socket only receives
        // the server's datagrams.
        let local: SocketAddr = config.local.unwrap_or(match config.connect {
            SocketAddr::V4(a) if a.ip().is_loopback() => "127.0.0.1:0".parse().expect("literal"),
            SocketAddr::V4(_) => "0.0.0.0:0".parse().expect("literal"),
            SocketAddr::V6(a) if a.ip().is_loopback() => "[::1]:0".parse().expect("literal"),
            SocketAddr::V6(_) => "[::]:0".parse().expect("literal"),
        });
        let socket = UdpSocket::bind(local).map_err(|e| HilError::Io(format!("bind {local}: {e}")))?;
        socket.connect(config.connect).map_err(|e| HilError::Io(format!("connect {}: {e}", config.connect)))?;
        socket.set_nonblocking(true).map_err(|e| HilError::Io(e.to_string()))?;
        let rig_nonce = crate::protocol::fresh_nonce()?;
        Ok(Rig { config, socket, model, rig_nonce })
    }

    /// Runs the rig until `duration_s` after the first answer, or `stop`. Allocates nothing per
    /// period (the record is sized up front).
    pub fn run(&mut self, stop: &AtomicBool) -> (RigStatistics, RigRecord) {
        // A second run is a new session: a fresh nonce (the old one, should the source fail,
        // still differs from every other session's server nonce).
        if let Ok(n) = crate::protocol::fresh_nonce() {
            self.rig_nonce = n;
        }
        let mut l = RigLoop::new(&self.config);
        let period_ns = (1e9 * l.dt).round() as u64;
        let mut deadline = now_ns() + period_ns;
        l.stats.stopped_by = "signal";
        while !stop.load(Ordering::Relaxed) {
            if let Some(reason) = l.stop_reason() {
                l.stats.stopped_by = reason;
                break;
            }
            sleep_until(deadline);
            let woke = now_ns();
            l.wake.record(woke.saturating_sub(deadline));
            l.stats.periods += 1;
            let fresh = self.receive(&mut l, woke);
            let (force, head) = self.pantograph_period(&mut l, woke, fresh);
            self.send(&mut l, force, head);
            deadline += period_ns;
            let done = now_ns();
            if done > deadline {
                l.stats.overruns += 1;
                deadline += (done - deadline) / period_ns * period_ns;
            }
        }
        l.stats.wake_latency = l.wake.percentiles();
        l.stats.round_trip = l.round_trip.percentiles();
        l.stats.answers_rejected = Reject::named_counts(&l.rejected);
        l.stats.recorded_periods = l.record.time.len() as u64;
        l.stats.session_established = l.server_nonce.is_some();
        l.stats.failure = l.stats.session_failure();
        (l.stats, l.record)
    }

    /// Takes every answer waiting; returns whether a new one came. A WELCOME echoing this rig's
    /// nonce completes the handshake; every other frame must carry both of the session's nonces.
    fn receive(&self, l: &mut RigLoop, woke: u64) -> bool {
        let mut fresh = false;
        while let Ok(len) = self.socket.recv(&mut l.buffer) {
            let f = match self.config.auth.open(&l.buffer[..len], OUTPUT_SIZE).and_then(OutputFrame::decode) {
                Ok(f) if f.rig_nonce != self.rig_nonce => Err(Reject::WrongSession),
                Ok(f) if f.status & status::WELCOME != 0 => {
                    match l.server_nonce {
                        None => {
                            l.server_nonce = Some(f.server_nonce);
                            l.stats.handshake_periods = l.stats.periods;
                        }
                        Some(n) if n != f.server_nonce => l.rejected[Reject::WrongSession.index()] += 1,
                        Some(_) => {} // a WELCOME to a repeated HELLO
                    }
                    continue;
                }
                Ok(f) if l.server_nonce != Some(f.server_nonce) => Err(Reject::WrongSession),
                other => other,
            };
            match f {
                Ok(f) => {
                    if l.newest.is_some_and(|n| sequence_distance(f.sequence, n.sequence) <= 0) {
                        l.rejected[Reject::OutOfOrder.index()] += 1;
                        continue;
                    }
                    let st = &mut l.stats;
                    st.answers_received += 1;
                    l.round_trip.record(woke.saturating_sub(f.answered_send_time_ns));
                    st.answers_with_watchdog += (f.status & status::WATCHDOG != 0) as u64;
                    st.answers_diverged += (f.status & status::DIVERGED != 0) as u64;
                    st.compensated |= f.status & status::COMPENSATED != 0;
                    l.newest = Some(f);
                    fresh = true;
                    l.last_answer_period = st.periods;
                }
                Err(reason) => l.rejected[reason.index()] += 1,
            }
        }
        fresh
    }

    /// The pantograph's period: (force sent, head displacement). At rest until the first answer,
    /// then one step against the actuator's wire height, recorded.
    fn pantograph_period(&self, l: &mut RigLoop, woke: u64, fresh: bool) -> (f64, f64) {
        let (c, dt, uplift) = (&self.config, l.dt, self.model.uplift());
        let (p, answer) = match (&mut l.state, l.newest) {
            (None, None) => return (uplift, 0.0), // at rest, waiting for the model
            (None, Some(first)) => {
                // First answer: the pantograph is at rest on the wire at that height.
                l.actuator = first.height;
                l.delay_line.fill(first.height);
                l.state = Some(self.model.at_rest(first.height));
                return (uplift, 0.0);
            }
            (Some(p), Some(answer)) => (p, answer),
            (Some(_), None) => unreachable!("a state exists only after an answer"),
        };
        if !fresh {
            l.stats.periods_without_answer += 1;
        }
        let slots = l.delay_line.len();
        let command = if c.compensate {
            // The answer is the wire at the end of the step driven by the force sent at
            // `answered_send_time`; it will act after the actuator's delay.
            // An answer older than a few periods (a stalled period on either side)
            // is not extrapolated further: the quadratic predictor's error grows as
            // h^3 times the wire's jerk. With the horizon uncapped, one session of
            // tools/hil_closed_loop.py had a 1.6 % sigma error (0.9 % uncompensated).
            let age = woke.saturating_sub(answer.answered_send_time_ns) as f64 * 1e-9 - dt;
            let h = age.clamp(0.0, MAX_PREDICTED_AGE_PERIODS * dt) + c.actuator_delay_s;
            answer.height + h * answer.velocity + 0.5 * h * h * answer.acceleration
        } else {
            answer.height
        };
        // Written now, read `delay_periods` periods later (the pure delay).
        l.delay_line[l.step % slots] = command;
        let target = l.delay_line[(l.step + 1) % slots];
        l.step += 1;
        l.actuator += l.lag * (target - l.actuator);
        p.step_on_rigid_wire(&self.model, &c.scheme, dt, l.actuator);
        let force = p.contact_force();
        let noise = if c.sensor_noise_n > 0.0 {
            // Box-Muller: a standard normal from two uniforms.
            let (u1, u2) = (1.0 - l.rng.f64(), l.rng.f64());
            c.sensor_noise_n * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        } else {
            0.0
        };
        let r = &mut l.record;
        r.time.push(r.time.len() as f64 * dt);
        r.contact_force.push(force);
        r.measured_force.push(force + noise);
        r.actuator_position.push(l.actuator);
        r.commanded_height.push(answer.height);
        r.head_displacement.push(p.head_displacement());
        (force + noise, p.head_displacement())
    }

    /// Sends this period's frame: a HELLO until the server's WELCOME, then the force and the head's
    /// position and velocity.
    fn send(&self, l: &mut RigLoop, force: f64, head: f64) {
        l.sequence = l.sequence.wrapping_add(1);
        let head_velocity = l.state.as_ref().map_or(0.0, |p| p.head_velocity());
        let mut frame = [0u8; INPUT_SIZE];
        let (flags, server_nonce, force, head, head_velocity) = match l.server_nonce {
            Some(n) => (0, n, force, head, head_velocity),
            None => (COMMAND_HELLO, 0, 0.0, 0.0, 0.0),
        };
        InputFrame {
            flags,
            sequence: l.sequence,
            rig_nonce: self.rig_nonce,
            server_nonce,
            send_time_ns: now_ns(),
            contact_force: force,
            head_position: head,
            head_velocity,
        }
        .encode(&mut frame);
        l.out[..INPUT_SIZE].copy_from_slice(&frame);
        let len = self.config.auth.seal(&mut l.out, INPUT_SIZE);
        let _ = self.socket.send(&l.out[..len]); // a refused send (server not up yet) is retried next period
    }
}

/// What the rig's loop keeps between periods, allocated before the first.
struct RigLoop {
    dt: f64,
    capacity: usize,
    record: RigRecord,
    stats: RigStatistics,
    rejected: [u64; REJECT_REASONS],
    /// The actuator's pure delay (one slot per period) and its first-order lag factor per period.
    delay_line: Vec<f64>,
    lag: f64,
    rng: fastrand::Rng,
    wake: Histogram,
    round_trip: Histogram,
    state: Option<PantographState>,
    /// The server's nonce, from its WELCOME.
    server_nonce: Option<u64>,
    newest: Option<OutputFrame>,
    actuator: f64,
    sequence: u32,
    step: usize,
    buffer: [u8; 2048],
    out: [u8; INPUT_SIZE + TAG_SIZE],
    last_answer_period: u64,
    connect_periods: u64,
    answer_periods: u64,
}

impl RigLoop {
    fn new(c: &RigConfig) -> Self {
        let dt = 1.0 / c.rate_hz;
        let capacity = (c.duration_s * c.rate_hz).ceil() as usize + 1;
        let delay_periods = (c.actuator_delay_s * c.rate_hz).round() as usize;
        RigLoop {
            dt,
            capacity,
            record: RigRecord {
                time: Vec::with_capacity(capacity),
                contact_force: Vec::with_capacity(capacity),
                measured_force: Vec::with_capacity(capacity),
                actuator_position: Vec::with_capacity(capacity),
                commanded_height: Vec::with_capacity(capacity),
                head_displacement: Vec::with_capacity(capacity),
            },
            stats: RigStatistics { rate_hz: c.rate_hz, warnings: apply(&c.realtime), ..Default::default() },
            rejected: [0u64; REJECT_REASONS],
            delay_line: vec![0.0; delay_periods + 1],
            lag: if c.actuator_lag_s > 0.0 { 1.0 - (-dt / c.actuator_lag_s).exp() } else { 1.0 },
            rng: fastrand::Rng::with_seed(c.seed),
            wake: Histogram::new(),
            round_trip: Histogram::new(),
            state: None,
            server_nonce: None,
            newest: None,
            actuator: 0.0,
            sequence: 0,
            step: 0,
            buffer: [0u8; 2048],
            out: [0u8; INPUT_SIZE + TAG_SIZE],
            last_answer_period: 0,
            connect_periods: (c.connect_timeout_s * c.rate_hz).ceil() as u64,
            answer_periods: (c.answer_timeout_s * c.rate_hz).ceil() as u64,
        }
    }

    /// Why the loop must end before this period, if it must.
    fn stop_reason(&self) -> Option<&'static str> {
        let (newest, st) = (&self.newest, &self.stats);
        if self.record.time.len() >= self.capacity {
            Some("duration")
        } else if newest.is_some_and(|n| n.status & status::STOPPED != 0) {
            Some("server_stopped")
        } else if newest.is_none() && st.periods >= self.connect_periods {
            Some("no_server")
        } else if newest.is_some() && st.periods - self.last_answer_period > self.answer_periods {
            Some("server_silent")
        } else {
            None
        }
    }
}
