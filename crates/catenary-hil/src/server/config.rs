//! What the server is told: where it listens, its rate, its bounds, the real-time options.

use std::net::SocketAddr;

use crate::auth::Authenticator;
use crate::realtime::RealtimeOptions;
use crate::HilError;

/// The default plausibility bound on the input force is this many times the scenario's static
/// contact force (its pantograph's uplift, or `load.force`) ...
pub const DEFAULT_FORCE_BOUND_FACTOR: f64 = 10.0;
/// ... and never below this (N): EN 50367 caps the mean contact force near 200 N and measured
/// peaks stay below 500 N, so a larger reading is a fault, not a pantograph.
pub const MIN_DEFAULT_FORCE_BOUND_N: f64 = 1000.0;

/// How datagrams from sources other than the session's peer are dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForeignDrop {
    /// Every datagram is read and its source compared: each foreign one costs the loop a read
    /// and is counted (`frames.foreign`).
    Read,
    /// Once the session has its peer (named, or locked), the socket is connected to it and the
    /// kernel refuses every other source before the loop sees it: no cost to the loop, not counted
    /// (docs/hil-protocol.md, "Flooding").
    Kernel,
}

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
    /// How foreign datagrams are dropped.
    pub foreign_drop: ForeignDrop,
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
            foreign_drop: ForeignDrop::Kernel,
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
            ("late_periods", self.late_periods, "periods"),
        ])?;
        crate::check_bounded(&[
            ("safe_ramp", self.safe_ramp_s, crate::MAX_SAFE_RAMP_S, "s"),
            ("compensate", self.compensate_delay_s, crate::MAX_COMPENSATED_DELAY_S, "s"),
        ])?;
        if let Some(d) = self.duration_s {
            crate::check_period_count("duration", d, self.rate_hz)?;
        }
        if let Some(f) = self.max_contact_force_n {
            // Infinity would switch the bound off and then print a non-number in the statistics.
            if !(f.is_finite() && f > 0.0) {
                return Err(HilError::Config(format!(
                    "max_contact_force = {f} N is out of range: allowed > 0 N and finite"
                )));
            }
        }
        if self.watchdog_periods == 0 || self.watchdog_periods as f64 > crate::MAX_PERIODS {
            return Err(HilError::Config(format!(
                "watchdog_periods = {} is out of range: allowed 1 ..= {}",
                self.watchdog_periods,
                crate::MAX_PERIODS
            )));
        }
        if let Some(peer) = self.peer {
            check_peer(peer, self.bind)?;
        }
        self.realtime.check()
    }
}

/// Warnings about where the server listens.
pub(super) fn bind_warnings(config: &ServerConfig) -> Vec<String> {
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

/// A peer is one rig's address: a port, a host, and the family the server listens on.
fn check_peer(peer: SocketAddr, bind: SocketAddr) -> Result<(), HilError> {
    let why = if peer.port() == 0 {
        Some("port 0 is no sender's port")
    } else if peer.ip().is_unspecified() {
        Some("a wildcard address is no single rig")
    } else if peer.is_ipv4() != bind.is_ipv4() {
        Some("the server listens on the other address family and would never hear it")
    } else {
        None
    };
    match why {
        Some(why) => Err(HilError::Config(format!(
            "peer = {peer} is out of range: {why}; allowed: the rig's HOST:PORT, of the --bind address's family ({bind})"
        ))),
        None => Ok(()),
    }
}
