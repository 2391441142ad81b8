//! Wire protocol version 2 (docs/hil-protocol.md): fixed-size little-endian UDP frames with magic,
//! version, sequence numbers, the session's two nonces, send timestamps, payload, a reserved word
//! and a CRC-32 (IEEE) of everything before it, so that every bit of a frame is covered.
//!
//! A session starts with a handshake: the rig's HELLO carries a fresh rig nonce, the server's
//! WELCOME echoes it with a fresh server nonce, and every later frame in either direction carries
//! both (inside the authentication tag when a key is set). A frame of another session, replayed
//! or stale, carries other nonces and is rejected (`wrong_session`) by either side.
//! Decoding never panics and never allocates: any byte string gives a frame or a [`Reject`] reason.

/// "CTIN": rig -> model frames.
pub const INPUT_MAGIC: u32 = u32::from_le_bytes(*b"CTIN");
/// "CTOU": model -> rig frames.
pub const OUTPUT_MAGIC: u32 = u32::from_le_bytes(*b"CTOU");
/// Protocol version of both frames. Version 1 had no session nonces, so a capture of one session
/// replayed into the next was accepted; it is no longer spoken (rejected as `wrong_version`).
pub const VERSION: u16 = 2;
/// Bytes of an input frame.
pub const INPUT_SIZE: usize = 72;
/// Bytes of an output frame.
pub const OUTPUT_SIZE: usize = 88;

/// Input command flag: re-initialise the model to its static state.
pub const COMMAND_RESET: u16 = 1 << 0;
/// Input command flag: a handshake request. The frame carries the rig's nonce, a server nonce of
/// 0, and no other command; its payload is not used.
pub const COMMAND_HELLO: u16 = 1 << 1;
/// Every command bit this version defines; a frame with any other bit set is rejected.
pub const COMMANDS_DEFINED: u16 = COMMAND_RESET | COMMAND_HELLO;

/// Output status flags.
pub mod status {
    /// No valid input for `watchdog_periods`: the declared safe behaviour is active.
    pub const WATCHDOG: u16 = 1 << 0;
    /// The model diverged; outputs are frozen at the last finite state until a reset.
    pub const DIVERGED: u16 = 1 << 1;
    /// The previous period missed its deadline.
    pub const OVERRUN: u16 = 1 << 2;
    /// Outputs are predicted over the configured loop delay.
    pub const COMPENSATED: u16 = 1 << 3;
    /// The server has stopped (duration reached, signal): the last frame it sends this peer.
    pub const STOPPED: u16 = 1 << 4;
    /// The handshake's answer to a HELLO: the rig's nonce echoed and the server's nonce; no model
    /// output (its payload is the wire at rest).
    pub const WELCOME: u16 = 1 << 5;
    /// Every status bit this version defines; a frame with any other bit set is rejected.
    pub const DEFINED: u16 = WATCHDOG | DIVERGED | OVERRUN | COMPENSATED | STOPPED | WELCOME;
}

/// Why a datagram was not used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reject {
    /// Shorter than a frame.
    Truncated,
    /// Longer than a frame.
    Oversized,
    WrongMagic,
    WrongVersion,
    BadCrc,
    /// A payload value is NaN or infinite.
    NonFinite,
    /// Same sequence number as the newest frame used.
    Duplicate,
    /// Older than the newest frame used.
    OutOfOrder,
    /// A reserved word, or a command / status bit this version does not define, is not zero.
    ReservedBits,
    /// The session authenticates frames and this one carries no tag (a plain-size frame).
    Unauthenticated,
    /// The authentication tag does not match (wrong key, or the frame was altered).
    BadTag,
    /// A contact force beyond the server's plausibility bound (`max_contact_force_n`).
    ImplausibleForce,
    /// The frame's nonces are not this session's: a capture of another session, a frame sent
    /// before the handshake, a HELLO after the session was taken, or a zero rig nonce.
    WrongSession,
}

/// Number of [`Reject`] reasons (the size of the counter arrays).
pub const REJECT_REASONS: usize = 13;

impl Reject {
    pub const ALL: [Reject; REJECT_REASONS] = [
        Reject::Truncated,
        Reject::Oversized,
        Reject::WrongMagic,
        Reject::WrongVersion,
        Reject::BadCrc,
        Reject::NonFinite,
        Reject::Duplicate,
        Reject::OutOfOrder,
        Reject::ReservedBits,
        Reject::Unauthenticated,
        Reject::BadTag,
        Reject::ImplausibleForce,
        Reject::WrongSession,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Reject::Truncated => "truncated",
            Reject::Oversized => "oversized",
            Reject::WrongMagic => "wrong_magic",
            Reject::WrongVersion => "wrong_version",
            Reject::BadCrc => "bad_crc",
            Reject::NonFinite => "non_finite",
            Reject::Duplicate => "duplicate",
            Reject::OutOfOrder => "out_of_order",
            Reject::ReservedBits => "reserved_bits",
            Reject::Unauthenticated => "unauthenticated",
            Reject::BadTag => "bad_tag",
            Reject::ImplausibleForce => "implausible_force",
            Reject::WrongSession => "wrong_session",
        }
    }
    pub fn index(self) -> usize {
        self as usize
    }

    /// Counters indexed by [`Reject::index`] as a name -> count map (for the statistics; allocates).
    pub fn named_counts(counts: &[u64; REJECT_REASONS]) -> std::collections::BTreeMap<&'static str, u64> {
        Reject::ALL.iter().map(|r| (r.name(), counts[r.index()])).collect()
    }
}

/// Rig -> model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputFrame {
    pub flags: u16,
    pub sequence: u32,
    /// The rig's nonce for this session (never 0), and the server's from its WELCOME (0 in a HELLO).
    pub rig_nonce: u64,
    pub server_nonce: u64,
    /// Rig clock at sending (ns).
    pub send_time_ns: u64,
    /// Measured contact force, upwards on the wire (N).
    pub contact_force: f64,
    /// Pan-head position (m) and velocity (m/s), upwards.
    pub head_position: f64,
    pub head_velocity: f64,
}

/// Model -> rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputFrame {
    pub status: u16,
    pub sequence: u32,
    /// Sequence number of the input frame whose force drove this period.
    pub answered_sequence: u32,
    /// The session's nonces: the rig's, echoed, and the server's.
    pub rig_nonce: u64,
    pub server_nonce: u64,
    /// Server clock at sending (ns), and the answered input's own send time (rig clock, ns).
    pub send_time_ns: u64,
    pub answered_send_time_ns: u64,
    /// Simulated time (s).
    pub simulated_time: f64,
    /// Contact-wire height at the contact point, static + dynamic, above the reference (m), its
    /// rate (m/s) and second rate (m/s^2) along the pantograph's path.
    pub height: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}
fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}
fn u64_at(b: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    u64::from_le_bytes(a)
}
fn f64_at(b: &[u8], at: usize) -> f64 {
    f64::from_bits(u64_at(b, at))
}

/// Checks length, magic, version and CRC (the last four bytes, over all before them) of a frame.
fn check(bytes: &[u8], size: usize, magic: u32) -> Result<(), Reject> {
    if bytes.len() < size {
        return Err(Reject::Truncated);
    }
    if bytes.len() > size {
        return Err(Reject::Oversized);
    }
    if u32_at(bytes, 0) != magic {
        return Err(Reject::WrongMagic);
    }
    if u16_at(bytes, 4) != VERSION {
        return Err(Reject::WrongVersion);
    }
    if crc32fast::hash(&bytes[..size - 4]) != u32_at(bytes, size - 4) {
        return Err(Reject::BadCrc);
    }
    Ok(())
}

/// Zeroes the reserved word before the CRC and writes the CRC of everything before it.
fn seal(out: &mut [u8], size: usize) {
    out[size - 8..size - 4].fill(0);
    let crc = crc32fast::hash(&out[..size - 4]);
    out[size - 4..size].copy_from_slice(&crc.to_le_bytes());
}

impl InputFrame {
    pub fn decode(bytes: &[u8]) -> Result<InputFrame, Reject> {
        check(bytes, INPUT_SIZE, INPUT_MAGIC)?;
        let flags = u16_at(bytes, 6);
        let hello_with_more = flags & COMMAND_HELLO != 0 && (flags != COMMAND_HELLO || u64_at(bytes, 24) != 0);
        if flags & !COMMANDS_DEFINED != 0 || hello_with_more || u32_at(bytes, 12) != 0 || u32_at(bytes, 64) != 0 {
            return Err(Reject::ReservedBits);
        }
        let frame = InputFrame {
            flags,
            sequence: u32_at(bytes, 8),
            rig_nonce: u64_at(bytes, 16),
            server_nonce: u64_at(bytes, 24),
            send_time_ns: u64_at(bytes, 32),
            contact_force: f64_at(bytes, 40),
            head_position: f64_at(bytes, 48),
            head_velocity: f64_at(bytes, 56),
        };
        if frame.rig_nonce == 0 {
            return Err(Reject::WrongSession);
        }
        if !(frame.contact_force.is_finite() && frame.head_position.is_finite() && frame.head_velocity.is_finite()) {
            return Err(Reject::NonFinite);
        }
        Ok(frame)
    }

    pub fn encode(&self, out: &mut [u8; INPUT_SIZE]) {
        out[0..4].copy_from_slice(&INPUT_MAGIC.to_le_bytes());
        out[4..6].copy_from_slice(&VERSION.to_le_bytes());
        out[6..8].copy_from_slice(&self.flags.to_le_bytes());
        out[8..12].copy_from_slice(&self.sequence.to_le_bytes());
        out[12..16].fill(0);
        out[16..24].copy_from_slice(&self.rig_nonce.to_le_bytes());
        out[24..32].copy_from_slice(&self.server_nonce.to_le_bytes());
        out[32..40].copy_from_slice(&self.send_time_ns.to_le_bytes());
        out[40..48].copy_from_slice(&self.contact_force.to_le_bytes());
        out[48..56].copy_from_slice(&self.head_position.to_le_bytes());
        out[56..64].copy_from_slice(&self.head_velocity.to_le_bytes());
        seal(out, INPUT_SIZE);
    }
}

impl OutputFrame {
    pub fn decode(bytes: &[u8]) -> Result<OutputFrame, Reject> {
        check(bytes, OUTPUT_SIZE, OUTPUT_MAGIC)?;
        if u16_at(bytes, 6) & !status::DEFINED != 0 || u32_at(bytes, 80) != 0 {
            return Err(Reject::ReservedBits);
        }
        let frame = OutputFrame {
            status: u16_at(bytes, 6),
            sequence: u32_at(bytes, 8),
            answered_sequence: u32_at(bytes, 12),
            rig_nonce: u64_at(bytes, 16),
            server_nonce: u64_at(bytes, 24),
            send_time_ns: u64_at(bytes, 32),
            answered_send_time_ns: u64_at(bytes, 40),
            simulated_time: f64_at(bytes, 48),
            height: f64_at(bytes, 56),
            velocity: f64_at(bytes, 64),
            acceleration: f64_at(bytes, 72),
        };
        if frame.rig_nonce == 0 || frame.server_nonce == 0 {
            return Err(Reject::WrongSession);
        }
        if !(frame.simulated_time.is_finite()
            && frame.height.is_finite()
            && frame.velocity.is_finite()
            && frame.acceleration.is_finite())
        {
            return Err(Reject::NonFinite);
        }
        Ok(frame)
    }

    pub fn encode(&self, out: &mut [u8; OUTPUT_SIZE]) {
        out[0..4].copy_from_slice(&OUTPUT_MAGIC.to_le_bytes());
        out[4..6].copy_from_slice(&VERSION.to_le_bytes());
        out[6..8].copy_from_slice(&self.status.to_le_bytes());
        out[8..12].copy_from_slice(&self.sequence.to_le_bytes());
        out[12..16].copy_from_slice(&self.answered_sequence.to_le_bytes());
        out[16..24].copy_from_slice(&self.rig_nonce.to_le_bytes());
        out[24..32].copy_from_slice(&self.server_nonce.to_le_bytes());
        out[32..40].copy_from_slice(&self.send_time_ns.to_le_bytes());
        out[40..48].copy_from_slice(&self.answered_send_time_ns.to_le_bytes());
        out[48..56].copy_from_slice(&self.simulated_time.to_le_bytes());
        out[56..64].copy_from_slice(&self.height.to_le_bytes());
        out[64..72].copy_from_slice(&self.velocity.to_le_bytes());
        out[72..80].copy_from_slice(&self.acceleration.to_le_bytes());
        seal(out, OUTPUT_SIZE);
    }
}

/// Order of sequence number `a` relative to `b` with wrap-around (serial-number arithmetic):
/// positive when `a` is newer.
#[inline]
pub fn sequence_distance(a: u32, b: u32) -> i64 {
    a.wrapping_sub(b) as i32 as i64
}

/// A fresh session nonce from the operating system's random source (never 0: 0 means "none yet"
/// in a HELLO).
pub fn fresh_nonce() -> Result<u64, crate::HilError> {
    loop {
        let n = getrandom::u64().map_err(|e| crate::HilError::Io(format!("the system's random source: {e}")))?;
        if n != 0 {
            return Ok(n);
        }
    }
}
