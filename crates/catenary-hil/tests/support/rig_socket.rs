//! A test rig's socket speaking protocol version 2 by hand: HELLO, the server's WELCOME, then
//! input frames carrying both nonces (docs/hil-protocol.md, "Handshake").
#![allow(dead_code)] // each test file uses a part

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use catenary_hil::auth::{Authenticator, TAG_SIZE};
use catenary_hil::protocol::{status, InputFrame, OutputFrame, COMMAND_HELLO, INPUT_SIZE, OUTPUT_SIZE};

pub struct RigSocket {
    pub socket: UdpSocket,
    pub auth: Authenticator,
    pub rig_nonce: u64,
    /// The server's nonce, once its WELCOME arrived.
    pub server_nonce: Option<u64>,
    pub sequence: u32,
    /// Datagrams received, and the answers among them (WELCOMEs excluded) that decoded.
    pub datagrams: usize,
    pub seen: Vec<OutputFrame>,
}

impl RigSocket {
    pub fn new(server: SocketAddr, auth: Authenticator, rig_nonce: u64) -> Self {
        Self::from_socket(UdpSocket::bind("127.0.0.1:0").unwrap(), server, auth, rig_nonce)
    }

    pub fn from_socket(socket: UdpSocket, server: SocketAddr, auth: Authenticator, rig_nonce: u64) -> Self {
        socket.connect(server).unwrap();
        socket.set_nonblocking(true).unwrap();
        RigSocket { socket, auth, rig_nonce, server_nonce: None, sequence: 0, datagrams: 0, seen: Vec::new() }
    }

    /// The plain frame (no tag) of sequence `sequence` in this rig's session.
    pub fn raw(&self, sequence: u32, force: f64, flags: u16) -> [u8; INPUT_SIZE] {
        let mut b = [0u8; INPUT_SIZE];
        InputFrame {
            flags,
            sequence,
            rig_nonce: self.rig_nonce,
            server_nonce: if flags & COMMAND_HELLO != 0 { 0 } else { self.server_nonce.unwrap_or(0) },
            send_time_ns: 0,
            contact_force: force,
            head_position: 0.0,
            head_velocity: 0.0,
        }
        .encode(&mut b);
        b
    }

    /// `raw` with the tag of this rig's key (if any).
    pub fn sealed(&self, raw: &[u8; INPUT_SIZE]) -> Vec<u8> {
        let mut b = [0u8; INPUT_SIZE + TAG_SIZE];
        b[..INPUT_SIZE].copy_from_slice(raw);
        let n = self.auth.seal(&mut b, INPUT_SIZE);
        b[..n].to_vec()
    }

    /// The next frame of the session (sequence + 1), sealed.
    pub fn next(&mut self, force: f64, flags: u16) -> Vec<u8> {
        self.sequence = self.sequence.wrapping_add(1);
        self.sealed(&self.raw(self.sequence, force, flags))
    }

    pub fn send(&self, bytes: &[u8]) {
        let _ = self.socket.send(bytes);
    }

    pub fn hello(&mut self) {
        let b = self.next(0.0, COMMAND_HELLO);
        self.send(&b);
    }

    /// Reads every waiting datagram: a WELCOME echoing this rig's nonce gives the server's nonce;
    /// the answers of this session are kept in `seen`; returns the answers of this call.
    pub fn read(&mut self) -> Vec<OutputFrame> {
        let mut buf = [0u8; 256];
        let mut got = Vec::new();
        while let Ok(n) = self.socket.recv(&mut buf) {
            self.datagrams += 1;
            let Ok(f) = self.auth.open(&buf[..n], OUTPUT_SIZE).and_then(OutputFrame::decode) else { continue };
            if f.rig_nonce != self.rig_nonce {
                continue;
            }
            if f.status & status::WELCOME != 0 {
                self.server_nonce.get_or_insert(f.server_nonce);
            } else if Some(f.server_nonce) == self.server_nonce {
                got.push(f);
            }
        }
        self.seen.extend_from_slice(&got);
        got
    }

    /// HELLO every millisecond until a running server's WELCOME (at most 5 s).
    pub fn connect(&mut self) {
        let deadline = Instant::now() + Duration::from_secs(5);
        while self.server_nonce.is_none() {
            assert!(Instant::now() < deadline, "no WELCOME within 5 s");
            self.hello();
            std::thread::sleep(Duration::from_millis(1));
            self.read();
        }
    }
}
