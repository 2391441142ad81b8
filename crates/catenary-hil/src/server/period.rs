//! One period of the loop: the newest valid input, the contact force (or the watchdog's), one
//! model step, the answer, the next deadline.

use catenary_core::simulation::Simulation;

use std::net::SocketAddr;

use super::{Server, Session, MAX_WELCOMES_PER_PERIOD};
use crate::clock::{now_ns, sleep_until, spin_until};
use crate::log::LogRecord;
use crate::protocol::{
    sequence_distance, status, InputFrame, OutputFrame, Reject, COMMAND_HELLO, COMMAND_RESET, INPUT_SIZE, OUTPUT_SIZE,
};

impl Server {
    /// Contact-wire height at the contact point (m) and its first two rates along the path
    /// (m/s, m/s^2), from the core: static + dynamic, or the static sag alone.
    fn contact_wire_motion(&self, dynamic: bool) -> (f64, f64, f64) {
        let m = if dynamic { self.sim.contact_wire_motion() } else { self.sim.static_contact_wire_motion() };
        (m.height, m.velocity, m.acceleration)
    }

    /// Reads every datagram waiting; returns the newest valid frame of the session and whether any
    /// of this period's valid frames asked for a reset. HELLOs are answered here (before the lock).
    fn drain_inputs(&mut self, s: &mut Session, woke: u64) -> (Option<InputFrame>, bool) {
        let mut fresh: Option<InputFrame> = None;
        let mut reset = false;
        s.welcomes_this_period = 0;
        // WouldBlock (nothing more to read) or a transient error ends the draining.
        while let Ok((len, from)) = self.socket.recv_from(&mut s.buffer) {
            s.stats.frames.received += 1;
            if s.peer.is_some_and(|p| p != from) {
                s.stats.frames.foreign += 1;
                continue;
            }
            let frame = match self.accept(&s.buffer[..len]).and_then(|f| self.in_session(s, f, from)) {
                Ok(Some(f)) => f,
                Ok(None) => continue, // a HELLO, answered or ignored
                Err(reason) => {
                    s.reject(reason);
                    continue;
                }
            };
            if let Some(r) = fresh.or(s.newest) {
                let d = sequence_distance(frame.sequence, r.sequence);
                if d == 0 {
                    s.reject(Reject::Duplicate);
                    continue;
                }
                if d < 0 {
                    s.reject(Reject::OutOfOrder);
                    continue;
                }
                // Sequence numbers skipped since the newest frame seen.
                s.stats.frames.lost += (d - 1) as u64;
            }
            if s.rig_nonce.is_none() {
                // The first valid frame of a completed handshake locks the session to its source
                // and its rig nonce.
                if s.peer.is_none() {
                    self.drop_foreign_in_kernel(from);
                }
                s.peer = Some(from);
                s.rig_nonce = Some(frame.rig_nonce);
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

    /// The session's view of a valid frame (docs/hil-protocol.md, "Handshake"): a HELLO before the
    /// lock is answered with a WELCOME (None); an input frame must carry this session's server
    /// nonce and, once locked, the locked rig's nonce.
    fn in_session(&self, s: &mut Session, frame: InputFrame, from: SocketAddr) -> Result<Option<InputFrame>, Reject> {
        if frame.flags & COMMAND_HELLO != 0 {
            s.stats.frames.hellos += 1;
            match s.rig_nonce {
                None if s.welcomes_this_period < MAX_WELCOMES_PER_PERIOD => self.welcome(s, &frame, from),
                None => s.stats.frames.hellos_unanswered += 1, // answered next period: the rig repeats it
                // The locked rig's HELLOs still in flight when its WELCOME arrived.
                Some(n) if n == frame.rig_nonce => {}
                Some(_) => return Err(Reject::WrongSession),
            }
            return Ok(None);
        }
        if frame.server_nonce != s.server_nonce || s.rig_nonce.is_some_and(|n| n != frame.rig_nonce) {
            return Err(Reject::WrongSession);
        }
        Ok(Some(frame))
    }

    /// Answers a HELLO from `to`: its rig nonce echoed with this session's server nonce.
    fn welcome(&self, s: &mut Session, hello: &InputFrame, to: SocketAddr) {
        s.welcomes_this_period += 1;
        s.stats.frames.welcomes_sent += 1;
        let (height, velocity, acceleration) = self.contact_wire_motion(false);
        let frame = OutputFrame {
            status: status::WELCOME,
            sequence: 0,
            answered_sequence: hello.sequence,
            rig_nonce: hello.rig_nonce,
            server_nonce: s.server_nonce,
            send_time_ns: now_ns(),
            answered_send_time_ns: hello.send_time_ns,
            simulated_time: self.sim.time(),
            height,
            velocity,
            acceleration,
        };
        self.send_output(s, &frame, to); // lost: the rig repeats its HELLO
    }

    /// Encodes `frame`, tags it (with a key) and sends it to `to`; a full socket buffer drops it
    /// (the rig counts what it misses).
    fn send_output(&self, s: &mut Session, frame: &OutputFrame, to: SocketAddr) {
        let mut bytes = [0u8; OUTPUT_SIZE];
        frame.encode(&mut bytes);
        s.out[..OUTPUT_SIZE].copy_from_slice(&bytes);
        let len = self.config.auth.seal(&mut s.out, OUTPUT_SIZE);
        let _ = self.socket.send_to(&s.out[..len], to);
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
    pub(super) fn answer(&self, s: &mut Session, input: &InputFrame, extra: u16) -> u16 {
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
        let frame = OutputFrame {
            status: flags,
            sequence: s.output_sequence,
            answered_sequence: input.sequence,
            rig_nonce: input.rig_nonce,
            server_nonce: s.server_nonce,
            send_time_ns: now_ns(),
            answered_send_time_ns: input.send_time_ns,
            simulated_time: self.sim.time(),
            height: z,
            velocity: zd,
            acceleration: zdd,
        };
        if let Some(p) = s.peer {
            self.send_output(s, &frame, p);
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
}
