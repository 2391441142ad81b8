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
/// Largest key file read (bytes): a 1024-byte key in hex with room for white space; HMAC-SHA256
/// hashes any key longer than its 64-byte block down anyway.
pub const MAX_KEY_FILE_BYTES: u64 = 4096;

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
    /// written by `python3 -c "import secrets; print(secrets.token_hex(32))" > rig.key`. Only a
    /// regular file is opened (a FIFO would block the start forever, a device never end), and at
    /// most [`MAX_KEY_FILE_BYTES`] of it read. Returns the authenticator and a warning when the
    /// file is readable by others than its owner.
    pub fn from_key_file(path: &std::path::Path) -> Result<(Self, Option<String>), HilError> {
        use std::io::Read;
        use std::os::unix::fs::PermissionsExt;
        let what = |e: String| HilError::Io(format!("key file {}: {e}", path.display()));
        let meta = std::fs::metadata(path).map_err(|e| what(e.to_string()))?;
        if !meta.is_file() {
            return Err(what("not a regular file: write the key into a file of its own".to_string()));
        }
        if meta.len() > MAX_KEY_FILE_BYTES {
            return Err(what(format!(
                "{} bytes is too large for a key file: allowed <= {MAX_KEY_FILE_BYTES} bytes",
                meta.len()
            )));
        }
        let mut text = String::new();
        std::fs::File::open(path)
            .map_err(|e| what(e.to_string()))?
            .take(MAX_KEY_FILE_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(|e| what(format!("{e}: write the key as hex digits")))?;
        if text.len() as u64 > MAX_KEY_FILE_BYTES {
            return Err(what(format!("too large for a key file: allowed <= {MAX_KEY_FILE_BYTES} bytes")));
        }
        let key = hex::decode(text.trim()).map_err(|e| {
            HilError::Config(format!(
                "key file {}: not hexadecimal text ({e}): write the key as hex digits",
                path.display()
            ))
        })?;
        let mode = meta.permissions().mode();
        let warning = (mode & 0o077 != 0).then(|| {
            format!(
                "key file {} is readable or writable by others than its owner (mode {:03o}): chmod 600 it",
                path.display(),
                mode & 0o777
            )
        });
        Ok((Self::with_key(&key)?, warning))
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
