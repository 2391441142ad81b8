//! Optional frame authentication for rigs on a shared network (docs/hil-protocol.md, "Session and
//! threat model"): with a shared key, every frame in both directions is followed by a 16-byte
//! HMAC-SHA256 tag (RFC 2104, truncated to its left 128 bits as RFC 2104 section 5 allows) over
//! the whole frame, CRC included. Without a key frames are plain and only the session lock and
//! the plausibility bounds protect the model.
//!
//! The keyed hash state is computed once; each frame clones it (a fixed-size copy, no
//! allocation) and the tag is compared in constant time.

use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;

use crate::protocol::Reject;
use crate::HilError;

/// Bytes of the authentication tag that follows a frame when a key is set.
pub const TAG_SIZE: usize = 16;
/// Shortest key accepted (bytes): 128 bits, the tag's strength.
pub const MIN_KEY_BYTES: usize = 16;

type HmacSha256 = Hmac<Sha256>;

/// Seals and opens frames: a no-op without a key.
#[derive(Clone)]
pub struct Authenticator {
    mac: Option<HmacSha256>,
}

impl std::fmt::Debug for Authenticator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // Never print key material.
        write!(f, "Authenticator({})", if self.mac.is_some() { "HMAC-SHA256" } else { "off" })
    }
}

impl Authenticator {
    /// Plain frames.
    pub fn none() -> Self {
        Authenticator { mac: None }
    }

    /// Frames tagged with `key` (at least [`MIN_KEY_BYTES`] bytes).
    pub fn with_key(key: &[u8]) -> Result<Self, HilError> {
        if key.len() < MIN_KEY_BYTES {
            return Err(HilError::Config(format!(
                "key of {} bytes is too short: allowed >= {MIN_KEY_BYTES} bytes (32 recommended)",
                key.len()
            )));
        }
        let mac = HmacSha256::new_from_slice(key).map_err(|e| HilError::Config(format!("key: {e}")))?;
        Ok(Authenticator { mac: Some(mac) })
    }

    /// The key from a file holding it as hexadecimal text (surrounding white space ignored), e.g.
    /// written by `python3 -c "import secrets; print(secrets.token_hex(32))" > rig.key`.
    pub fn from_key_file(path: &std::path::Path) -> Result<Self, HilError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| HilError::Io(format!("key file {}: {e}", path.display())))?;
        let key = hex::decode(text.trim()).map_err(|e| {
            HilError::Config(format!(
                "key file {}: not hexadecimal text ({e}): write the key as hex digits",
                path.display()
            ))
        })?;
        Self::with_key(&key)
    }

    /// Whether frames carry a tag.
    pub fn enabled(&self) -> bool {
        self.mac.is_some()
    }

    /// Bytes on the wire of a frame of `frame_size` bytes.
    pub fn wire_size(&self, frame_size: usize) -> usize {
        frame_size + if self.enabled() { TAG_SIZE } else { 0 }
    }

    /// Writes the tag of `buf[..frame_size]` after it; returns the bytes to send.
    pub fn seal(&self, buf: &mut [u8], frame_size: usize) -> usize {
        let Some(mac) = &self.mac else { return frame_size };
        let tag = mac.clone().chain_update(&buf[..frame_size]).finalize().into_bytes();
        buf[frame_size..frame_size + TAG_SIZE].copy_from_slice(&tag[..TAG_SIZE]);
        frame_size + TAG_SIZE
    }

    /// The frame part of a datagram whose tag checks out (the datagram itself without a key).
    pub fn open<'a>(&self, datagram: &'a [u8], frame_size: usize) -> Result<&'a [u8], Reject> {
        let Some(mac) = &self.mac else { return Ok(datagram) };
        if datagram.len() == frame_size {
            return Err(Reject::Unauthenticated);
        }
        if datagram.len() < frame_size + TAG_SIZE {
            return Err(Reject::Truncated);
        }
        if datagram.len() > frame_size + TAG_SIZE {
            return Err(Reject::Oversized);
        }
        let (frame, tag) = datagram.split_at(frame_size);
        mac.clone().chain_update(frame).verify_truncated_left(tag).map_err(|_| Reject::BadTag)?;
        Ok(frame)
    }
}
