//! The session model (docs/hil-protocol.md, "Session and threat model"), tried as a hostile or
//! careless user would: a stranger's valid frames from a second socket (large sequence numbers,
//! RESET, absurd forces), reserved bits, implausible forces, authentication, the duration, the
//! log and the stop notice. The server is driven period by period from the test thread, one rig
//! frame sent before each period, so that an attacked and an undisturbed run see the same rig
//! frames in the same periods and their answers can be compared number for number.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::AtomicBool;

use catenary_core::scenario::builtin;
use catenary_core::Scenario;
use catenary_hil::auth::{Authenticator, TAG_SIZE};
use catenary_hil::protocol::{status, OutputFrame, Reject, COMMAND_HELLO, COMMAND_RESET, INPUT_SIZE, OUTPUT_SIZE};
use catenary_hil::rig::{Rig, RigConfig};
use catenary_hil::server::{ForeignDrop, Server, ServerConfig, ServerStatistics, Session};

const RATE: f64 = 2000.0;
const PERIODS: usize = 600;

fn scenario() -> Scenario {
    let o = vec![("moving_frame.interior_length".to_string(), "60.0".to_string())];
    Scenario::from_toml_with_overrides(builtin::text("paper-linear").unwrap(), &o).unwrap()
}

#[path = "support/rig_socket.rs"]
mod rig_socket;
use rig_socket::RigSocket;

/// The handshake driven period by period: HELLO, one server period, the WELCOME read.
fn handshake(rig: &mut RigSocket, server: &mut Server, session: &mut Session) {
    rig.hello();
    server.period(session);
    rig.read();
    assert!(rig.server_nonce.is_some(), "no WELCOME");
}

/// The rig's force of period `k` (N): the static uplift with a slow oscillation.
fn rig_force(k: usize) -> f64 {
    100.0 + 30.0 * (k as f64 * 0.02).sin()
}

struct Outcome {
    stats: ServerStatistics,
    heights: Vec<f64>,
    stranger_datagrams: usize,
    stranger_sent: u64,
    rig: SocketAddr,
}

/// `PERIODS` periods with one rig frame each; with `attack`, a stranger that did the handshake
/// itself sends valid frames of its own (newer sequence numbers, RESET, 1e12 N) before most periods.
fn session(attack: bool, drop: ForeignDrop) -> Outcome {
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE);
    config.foreign_drop = drop;
    let mut server = Server::new(config, &scenario()).unwrap();
    let address = server.local_addr();
    let mut rig = RigSocket::new(address, Authenticator::none(), 11);
    let mut stranger = RigSocket::new(address, Authenticator::none(), 12);
    let mut session = server.start();
    handshake(&mut rig, &mut server, &mut session);
    if attack {
        handshake(&mut stranger, &mut server, &mut session);
    }
    let (mut heights, mut stranger_sent) = (Vec::new(), 0);
    for k in 0..PERIODS {
        let b = rig.next(rig_force(k), 0);
        rig.send(&b);
        if attack && k > 5 && k % 4 != 0 {
            let flags = if k % 8 == 1 { COMMAND_RESET } else { 0 };
            let force = if k % 8 == 3 { 1e12 } else { 150.0 };
            stranger.send(&stranger.raw(4_000_000_000 + k as u32, force, flags));
            stranger_sent += 1;
        }
        server.period(&mut session);
        heights.extend(rig.read().iter().map(|f| f.height));
        stranger.read();
    }
    let stats = server.finish(session);
    stranger.read();
    let stranger_datagrams = stranger.datagrams - attack as usize; // less its own WELCOME
    Outcome { stats, heights, stranger_datagrams, stranger_sent, rig: rig.socket.local_addr().unwrap() }
}

#[test]
fn a_stranger_cannot_take_over_or_disturb_the_session() {
    let calm = session(false, ForeignDrop::Read);
    let attacked = session(true, ForeignDrop::Read);
    let (c, a) = (&calm.stats, &attacked.stats);
    println!("calm {c:#?}\nattacked {a:#?}");
    // Every stranger frame counted foreign, none answered, none reached the model.
    assert!(attacked.stranger_sent > 400);
    assert_eq!(a.frames.foreign, attacked.stranger_sent);
    assert_eq!(attacked.stranger_datagrams, 0, "the stranger was answered");
    assert_eq!((a.resets, a.divergences), (0, 0));
    assert_eq!(a.peer, Some(attacked.rig.to_string()), "the session stayed the rig's");
    // The legitimate session: the same frames used, the same answers. The issue asks for its
    // statistics within 1 % of an undisturbed run; dropping foreign frames before they are
    // decoded makes them identical.
    assert_eq!(a.frames.used, c.frames.used);
    assert_eq!(a.model_steps, c.model_steps);
    assert_eq!(Reject::ALL.iter().map(|r| a.frames.rejected[r.name()]).sum::<u64>(), 0);
    assert_eq!(attacked.heights.len(), calm.heights.len());
    assert!(calm.heights.len() >= PERIODS - 5, "{} answers", calm.heights.len());
    let worst = calm.heights.iter().zip(&attacked.heights).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert_eq!(worst, 0.0, "answers differ by up to {worst} m");
}

#[test]
fn dropped_in_the_kernel_a_strangers_frames_never_reach_the_loop() {
    // The default: once locked, the socket is connected to the rig, and the stranger's frames
    // (sent after the lock) are refused before the loop reads them: not counted, not answered,
    // the session's answers those of an undisturbed run.
    let calm = session(false, ForeignDrop::Kernel);
    let attacked = session(true, ForeignDrop::Kernel);
    let a = &attacked.stats;
    assert!(attacked.stranger_sent > 400);
    assert_eq!(a.frames.foreign, 0, "{a:?}");
    assert_eq!(attacked.stranger_datagrams, 0, "the stranger was answered");
    assert_eq!((a.resets, a.divergences, a.frames.used), (0, 0, calm.stats.frames.used));
    assert_eq!(attacked.heights, calm.heights);
    assert_eq!(ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE).foreign_drop, ForeignDrop::Kernel);
}

#[test]
fn a_named_peer_is_the_only_one_served_even_when_a_stranger_is_first() {
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE);
    config.foreign_drop = ForeignDrop::Read; // to count the stranger's frames
    config.peer = Some(socket.local_addr().unwrap());
    let mut server = Server::new(config, &scenario()).unwrap();
    let address = server.local_addr();
    let mut rig = RigSocket::from_socket(socket, address, Authenticator::none(), 21);
    let mut stranger = RigSocket::new(address, Authenticator::none(), 22);
    let mut session = server.start();
    for k in 0..50u32 {
        stranger.hello(); // never answered: not the named peer
        if k == 9 {
            handshake(&mut rig, &mut server, &mut session);
            continue;
        }
        if k >= 10 {
            let b = rig.next(100.0, 0);
            rig.send(&b);
        }
        server.period(&mut session);
    }
    let stats = server.finish(session);
    assert_eq!(stats.frames.foreign, 50);
    assert_eq!(stats.frames.used, 40);
    assert_eq!(stats.peer, Some(rig.socket.local_addr().unwrap().to_string()));
    stranger.read();
    assert_eq!(stranger.datagrams, 0);
}

#[test]
fn reserved_bits_and_implausible_forces_are_rejected_by_reason() {
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE);
    config.max_contact_force_n = Some(500.0);
    let mut server = Server::new(config, &scenario()).unwrap();
    let mut rig = RigSocket::new(server.local_addr(), Authenticator::none(), 31);
    let mut session = server.start();
    handshake(&mut rig, &mut server, &mut session);
    for _ in 0..20 {
        let b = rig.next(100.0, 0);
        rig.send(&b);
        server.period(&mut session);
    }
    // A command bit this version does not define; reserved words set (CRC recomputed); a HELLO
    // with another command, and one with a server nonce.
    let undefined = rig.next(100.0, 1 << 3);
    rig.send(&undefined);
    for at in [12usize, 64] {
        rig.sequence += 1;
        let mut b = rig.raw(rig.sequence, 100.0, 0);
        b[at] = 1;
        reseal(&mut b);
        rig.send(&b);
    }
    let hello_reset = rig.next(0.0, COMMAND_HELLO | COMMAND_RESET);
    rig.send(&hello_reset);
    rig.sequence += 1;
    let mut hello_nonce = rig.raw(rig.sequence, 0.0, COMMAND_HELLO);
    hello_nonce[24] = 1;
    reseal(&mut hello_nonce);
    rig.send(&hello_nonce);
    let too_strong = rig.next(501.0, 0);
    rig.send(&too_strong);
    let reset = rig.next(-1e12, COMMAND_RESET);
    rig.send(&reset);
    server.period(&mut session);
    let stats = server.finish(session);
    assert_eq!(stats.frames.rejected["reserved_bits"], 5, "{stats:?}");
    assert_eq!(stats.frames.rejected["implausible_force"], 2, "{stats:?}");
    assert_eq!((stats.resets, stats.divergences), (0, 0), "a rejected frame's command is not honoured");
    assert_eq!(stats.max_contact_force_n, 500.0);
}

/// Rewrites the CRC of an altered frame.
fn reseal(b: &mut [u8; INPUT_SIZE]) {
    let crc = crc32(&b[..INPUT_SIZE - 4]);
    b[INPUT_SIZE - 4..].copy_from_slice(&crc.to_le_bytes());
}

/// CRC-32 (IEEE, reflected), bit by bit: an implementation independent of the crate's.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

#[test]
fn the_default_force_bound_follows_the_scenario() {
    // paper-linear prescribes 100 N: 10 x 100 N is below the 1000 N floor.
    let server = Server::new(ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE), &scenario()).unwrap();
    let mut server = server;
    let session = server.start();
    assert_eq!(server.finish(session).max_contact_force_n, 1000.0);
    let s = Scenario::from_toml_with_overrides(
        builtin::text("paper-linear").unwrap(),
        &[("load.force".to_string(), "250.0".to_string())],
    )
    .unwrap();
    let mut server = Server::new(ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE), &s).unwrap();
    let session = server.start();
    assert_eq!(server.finish(session).max_contact_force_n, 2500.0);
}

#[test]
fn with_a_key_only_tagged_frames_count_and_answers_carry_tags() {
    let key = [7u8; 32];
    let auth = Authenticator::with_key(&key).unwrap();
    let wrong = Authenticator::with_key(&[8u8; 32]).unwrap();
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE);
    config.auth = auth.clone();
    let mut server = Server::new(config, &scenario()).unwrap();
    let mut rig = RigSocket::new(server.local_addr(), auth.clone(), 41);
    let mut session = server.start();
    // A HELLO without a tag, or with another key's, is not answered.
    let plain_hello = rig.raw(1, 0.0, COMMAND_HELLO);
    rig.send(&plain_hello);
    let mut other = RigSocket::new(server.local_addr(), wrong.clone(), 41);
    other.hello();
    server.period(&mut session);
    assert!(rig.read().is_empty() && rig.server_nonce.is_none() && other.read().is_empty());
    handshake(&mut rig, &mut server, &mut session);
    let tagged = |rig: &RigSocket, sequence: u32, with: &Authenticator| {
        let mut b = [0u8; INPUT_SIZE + TAG_SIZE];
        b[..INPUT_SIZE].copy_from_slice(&rig.raw(sequence, 100.0, 0));
        let n = with.seal(&mut b, INPUT_SIZE);
        b[..n].to_vec()
    };
    for k in 1..=30u32 {
        rig.send(&rig.raw(1000 + k, 100.0, 0)); // plain: unauthenticated
        rig.send(&tagged(&rig, 2000 + k, &wrong)); // another key: bad tag
        let mut altered = tagged(&rig, 10 + k, &auth);
        altered[44] ^= 4; // a valid tag over other bytes
        rig.send(&altered);
        rig.send(&tagged(&rig, 10 + k, &auth));
        server.period(&mut session);
    }
    rig.read();
    let stats = server.finish(session);
    rig.read();
    assert!(stats.authenticated);
    assert_eq!(stats.frames.used, 30, "{stats:?}");
    assert_eq!(stats.frames.rejected["unauthenticated"], 31);
    assert_eq!(stats.frames.rejected["bad_tag"], 61);
    assert_eq!(rig.seen.len() + 1, rig.datagrams, "every answer (and the WELCOME) carries a valid tag");
    assert!(rig.seen.len() >= 25);
    // Without the key the answers do not decode.
    let mut plain_view = [0u8; OUTPUT_SIZE + TAG_SIZE];
    let probe = OutputFrame { sequence: 2, ..rig.seen[0] };
    let mut bytes = [0u8; OUTPUT_SIZE];
    probe.encode(&mut bytes);
    plain_view[..OUTPUT_SIZE].copy_from_slice(&bytes);
    let n = auth.seal(&mut plain_view, OUTPUT_SIZE);
    assert_eq!(OutputFrame::decode(&plain_view[..n]), Err(Reject::Oversized));
    assert!(Authenticator::with_key(&[1u8; 8]).is_err(), "short keys are refused");
}

#[test]
fn the_duration_holds_without_any_rig_and_the_rig_is_told_of_the_stop() {
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), 1000.0);
    config.duration_s = Some(0.3);
    let mut server = Server::new(config, &scenario()).unwrap();
    let stats = server.run(&AtomicBool::new(false));
    assert_eq!(stats.stopped_by, "duration");
    assert_eq!(stats.periods + stats.missed_periods, 300);
    assert_eq!((stats.model_steps, stats.frames.received), (0, 0));

    let mut server = Server::new(ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE), &scenario()).unwrap();
    let mut rig = RigSocket::new(server.local_addr(), Authenticator::none(), 51);
    let mut session = server.start();
    handshake(&mut rig, &mut server, &mut session);
    for _ in 1..=5u32 {
        let b = rig.next(100.0, 0);
        rig.send(&b);
        server.period(&mut session);
    }
    let _ = server.finish(session);
    let got = {
        rig.read();
        rig.seen.clone()
    };
    let last = got.last().expect("answers");
    assert_ne!(last.status & status::STOPPED, 0, "the last frame says the server stopped");
    assert!(got[..got.len() - 1].iter().all(|f| f.status & status::STOPPED == 0));
}

#[test]
fn bad_settings_are_named_errors_before_anything_runs() {
    let bind: SocketAddr = "127.0.0.1:0".parse().unwrap();
    let mut config = ServerConfig::new(bind, RATE);
    config.realtime.cpu = Some(100_000);
    let err = Server::new(config, &scenario()).err().expect("refused").to_string();
    assert!(err.contains("cpu = 100000 is out of range"), "{err}");
    let mut config = ServerConfig::new(bind, RATE);
    config.log_path = Some("/nonexistent-folder/log.csv".into());
    let err = Server::new(config, &scenario()).err().expect("refused").to_string();
    assert!(err.contains("log /nonexistent-folder/log.csv"), "{err}");
    let mut config = ServerConfig::new(bind, RATE);
    config.duration_s = Some(1e15);
    let err = Server::new(config, &scenario()).err().expect("refused").to_string();
    assert!(err.contains("duration = 1000000000000000 s is out of range"), "{err}");
    let mut config = ServerConfig::new(bind, RATE);
    config.memory_limit_bytes = Some(1 << 20);
    let err = Server::new(config, &scenario()).err().expect("refused").to_string();
    assert!(err.contains("GB of memory"), "{err}");
}

fn rig_config(connect: SocketAddr) -> RigConfig {
    let s = Scenario::from_toml(builtin::text("en50318-2002-moving").unwrap()).unwrap();
    RigConfig {
        connect,
        local: None,
        rate_hz: 1000.0,
        duration_s: 5.0,
        pantograph: s.pantograph.clone().unwrap(),
        speed: s.load.speed,
        scheme: s.integrator.newmark(),
        actuator_delay_s: 0.0,
        actuator_lag_s: 0.0,
        compensate: false,
        sensor_noise_n: 0.0,
        seed: 1,
        realtime: Default::default(),
        auth: Authenticator::none(),
        connect_timeout_s: 0.2,
        answer_timeout_s: 0.1,
        memory_limit_bytes: Some(1 << 30),
    }
}

#[test]
fn the_rig_gives_up_on_a_silent_server_and_refuses_absurd_records() {
    // Nobody listens at this port: no answer within the connect timeout.
    let unused = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut rig = Rig::new(rig_config(unused.local_addr().unwrap())).unwrap();
    let (stats, record) = rig.run(&AtomicBool::new(false));
    assert_eq!(stats.stopped_by, "no_server");
    assert!(record.time.is_empty());
    // A server that stops after 0.3 s: the rig stops on its notice, keeping what it recorded.
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), 1000.0);
    config.duration_s = Some(0.3);
    let s = Scenario::from_toml(builtin::text("en50318-2002-moving").unwrap()).unwrap();
    let mut server = Server::new(config, &s).unwrap();
    let mut rig = Rig::new(rig_config(server.local_addr())).unwrap();
    let handle = std::thread::spawn(move || server.run(&AtomicBool::new(false)));
    let (stats, record) = rig.run(&AtomicBool::new(false));
    let server_stats = handle.join().unwrap();
    assert!(matches!(stats.stopped_by, "server_stopped" | "server_silent"), "{}", stats.stopped_by);
    assert!(!record.time.is_empty() && server_stats.frames.used > 0);
    // 1e15 s of record: refused, not an abort.
    let mut config = rig_config(unused.local_addr().unwrap());
    config.duration_s = 1e15;
    let err = Rig::new(config).err().expect("refused").to_string();
    assert!(err.contains("duration = 1000000000000000 s is out of range"), "{err}");
    let mut config = rig_config(unused.local_addr().unwrap());
    config.duration_s = 1e5;
    let err = Rig::new(config).err().expect("refused").to_string();
    assert!(err.contains("GB for the rig's record"), "{err}");
}
