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
use catenary_hil::protocol::{status, InputFrame, OutputFrame, Reject, COMMAND_RESET, INPUT_SIZE, OUTPUT_SIZE};
use catenary_hil::rig::{Rig, RigConfig};
use catenary_hil::server::{Server, ServerConfig, ServerStatistics};

const RATE: f64 = 2000.0;
const PERIODS: usize = 600;

fn scenario() -> Scenario {
    let o = vec![("moving_frame.interior_length".to_string(), "60.0".to_string())];
    Scenario::from_toml_with_overrides(builtin::text("paper-linear").unwrap(), &o).unwrap()
}

fn socket_to(address: SocketAddr) -> UdpSocket {
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    s.connect(address).unwrap();
    s.set_nonblocking(true).unwrap();
    s
}

fn frame(sequence: u32, force: f64, flags: u16) -> [u8; INPUT_SIZE] {
    let mut b = [0u8; INPUT_SIZE];
    InputFrame { flags, sequence, send_time_ns: 0, contact_force: force, head_position: 0.0, head_velocity: 0.0 }
        .encode(&mut b);
    b
}

/// The rig's force of period `k` (N): the static uplift with a slow oscillation.
fn rig_force(k: usize) -> f64 {
    100.0 + 30.0 * (k as f64 * 0.02).sin()
}

/// Answers received by `socket` (heights, m) and how many datagrams arrived at all.
fn answers(socket: &UdpSocket, auth: &Authenticator) -> (Vec<OutputFrame>, usize) {
    let mut buf = [0u8; 256];
    let (mut frames, mut datagrams) = (Vec::new(), 0);
    while let Ok(n) = socket.recv(&mut buf) {
        datagrams += 1;
        if let Ok(f) = auth.open(&buf[..n], OUTPUT_SIZE).and_then(OutputFrame::decode) {
            frames.push(f);
        }
    }
    (frames, datagrams)
}

struct Outcome {
    stats: ServerStatistics,
    heights: Vec<f64>,
    stranger_datagrams: usize,
    stranger_sent: u64,
    rig: SocketAddr,
}

/// `PERIODS` periods with one rig frame each; with `attack`, a stranger sends valid frames of
/// its own (newer sequence numbers, RESET, 1e12 N) before most periods.
fn session(attack: bool) -> Outcome {
    let mut server = Server::new(ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE), &scenario()).unwrap();
    let address = server.local_addr();
    let rig = socket_to(address);
    let stranger = socket_to(address);
    let none = Authenticator::none();
    let mut session = server.start();
    let (mut heights, mut stranger_datagrams, mut stranger_sent) = (Vec::new(), 0, 0);
    for k in 0..PERIODS {
        rig.send(&frame(k as u32 + 1, rig_force(k), 0)).unwrap();
        if attack && k > 5 && k % 4 != 0 {
            let flags = if k % 8 == 1 { COMMAND_RESET } else { 0 };
            let force = if k % 8 == 3 { 1e12 } else { 150.0 };
            stranger.send(&frame(4_000_000_000 + k as u32, force, flags)).unwrap();
            stranger_sent += 1;
        }
        server.period(&mut session);
        let (got, _) = answers(&rig, &none);
        heights.extend(got.iter().map(|f| f.height));
        stranger_datagrams += answers(&stranger, &none).1;
    }
    let stats = server.finish(session);
    stranger_datagrams += answers(&stranger, &none).1;
    Outcome { stats, heights, stranger_datagrams, stranger_sent, rig: rig.local_addr().unwrap() }
}

#[test]
fn a_stranger_cannot_take_over_or_disturb_the_session() {
    let calm = session(false);
    let attacked = session(true);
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
fn a_named_peer_is_the_only_one_served_even_when_a_stranger_is_first() {
    let rig = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE);
    config.peer = Some(rig.local_addr().unwrap());
    let mut server = Server::new(config, &scenario()).unwrap();
    let address = server.local_addr();
    rig.connect(address).unwrap();
    rig.set_nonblocking(true).unwrap();
    let stranger = socket_to(address);
    let mut session = server.start();
    for k in 0..50u32 {
        stranger.send(&frame(k + 1, 100.0, 0)).unwrap();
        if k >= 10 {
            rig.send(&frame(k, 100.0, 0)).unwrap();
        }
        server.period(&mut session);
    }
    let stats = server.finish(session);
    assert_eq!(stats.frames.foreign, 50);
    assert_eq!(stats.frames.used, 40);
    assert_eq!(stats.peer, Some(rig.local_addr().unwrap().to_string()));
    assert_eq!(answers(&stranger, &Authenticator::none()).1, 0);
}

#[test]
fn reserved_bits_and_implausible_forces_are_rejected_by_reason() {
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), RATE);
    config.max_contact_force_n = Some(500.0);
    let mut server = Server::new(config, &scenario()).unwrap();
    let rig = socket_to(server.local_addr());
    let mut session = server.start();
    let mut sequence = 0u32;
    let mut next = || {
        sequence += 1;
        sequence
    };
    for _ in 0..20 {
        rig.send(&frame(next(), 100.0, 0)).unwrap();
        server.period(&mut session);
    }
    // A command bit this version does not define; reserved words set (CRC recomputed).
    rig.send(&frame(next(), 100.0, 1 << 3)).unwrap();
    for at in [12usize, 48] {
        let mut b = frame(next(), 100.0, 0);
        b[at] = 1;
        let crc = crc32(&b[..INPUT_SIZE - 4]);
        b[INPUT_SIZE - 4..].copy_from_slice(&crc.to_le_bytes());
        rig.send(&b).unwrap();
    }
    rig.send(&frame(next(), 501.0, 0)).unwrap();
    rig.send(&frame(next(), -1e12, COMMAND_RESET)).unwrap();
    server.period(&mut session);
    let stats = server.finish(session);
    assert_eq!(stats.frames.rejected["reserved_bits"], 3, "{stats:?}");
    assert_eq!(stats.frames.rejected["implausible_force"], 2, "{stats:?}");
    assert_eq!((stats.resets, stats.divergences), (0, 0), "a rejected frame's command is not honoured");
    assert_eq!(stats.max_contact_force_n, 500.0);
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
    let rig = socket_to(server.local_addr());
    let mut session = server.start();
    let tagged = |sequence: u32, with: &Authenticator| {
        let mut b = [0u8; INPUT_SIZE + TAG_SIZE];
        b[..INPUT_SIZE].copy_from_slice(&frame(sequence, 100.0, 0));
        let n = with.seal(&mut b, INPUT_SIZE);
        b[..n].to_vec()
    };
    for k in 1..=30u32 {
        rig.send(&frame(1000 + k, 100.0, 0)).unwrap(); // plain: unauthenticated
        rig.send(&tagged(2000 + k, &wrong)).unwrap(); // another key: bad tag
        let mut altered = tagged(k, &auth);
        altered[30] ^= 4; // a valid tag over other bytes
        rig.send(&altered).unwrap();
        rig.send(&tagged(k, &auth)).unwrap();
        server.period(&mut session);
    }
    let (good, datagrams) = answers(&rig, &auth);
    let stats = server.finish(session);
    assert!(stats.authenticated);
    assert_eq!(stats.frames.used, 30, "{stats:?}");
    assert_eq!(stats.frames.rejected["unauthenticated"], 30);
    assert_eq!(stats.frames.rejected["bad_tag"], 60);
    assert_eq!(good.len(), datagrams, "every answer carries a valid tag");
    assert!(good.len() >= 25);
    // Without the key the answers do not decode.
    let mut plain_view = [0u8; OUTPUT_SIZE + TAG_SIZE];
    let mut probe = OutputFrame {
        status: 0,
        sequence: 1,
        answered_sequence: 1,
        send_time_ns: 0,
        answered_send_time_ns: 0,
        simulated_time: 0.0,
        height: 0.0,
        velocity: 0.0,
        acceleration: 0.0,
    };
    probe.sequence = 2;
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
    let rig = socket_to(server.local_addr());
    let mut session = server.start();
    for k in 1..=5u32 {
        rig.send(&frame(k, 100.0, 0)).unwrap();
        server.period(&mut session);
    }
    let _ = server.finish(session);
    let (got, _) = answers(&rig, &Authenticator::none());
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
