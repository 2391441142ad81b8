//! The server's period allocates nothing: a counting allocator (per thread) around a thousand
//! periods of the loop with a client streaming valid and invalid frames (and now and then a RESET
//! command: the model's reset copies its initial state back) from another thread, and a
//! stranger's frames from a second socket.

use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use catenary_core::scenario::builtin;
use catenary_core::Scenario;
use catenary_hil::protocol::{InputFrame, COMMAND_RESET, INPUT_SIZE};
use catenary_hil::server::{Server, ServerConfig};

#[path = "../../catenary-core/tests/support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;

#[test]
fn server_period_does_not_allocate() {
    let o = vec![("moving_frame.interior_length".to_string(), "60.0".to_string())];
    let scenario = Scenario::from_toml_with_overrides(builtin::text("paper-nonlinear").unwrap(), &o).unwrap();
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), 1000.0);
    config.watchdog_periods = 20;
    let dir = std::env::temp_dir().join(format!("catenary-hil-log-{}.csv", std::process::id()));
    config.log_path = Some(dir.clone());
    let mut server = Server::new(config, &scenario).unwrap();
    let address = server.local_addr();
    let done = Arc::new(AtomicBool::new(false));
    let client_done = Arc::clone(&done);
    let client = std::thread::spawn(move || {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket.connect(address).unwrap();
        socket.set_nonblocking(true).unwrap();
        // A stranger on another socket: valid frames the session must drop (counted as foreign).
        let stranger = UdpSocket::bind("127.0.0.1:0").unwrap();
        stranger.connect(address).unwrap();
        let mut sequence = 0u32;
        let mut buf = [0u8; 256];
        while !client_done.load(Ordering::Relaxed) {
            sequence += 1;
            // A strong force (droppers slacken: refactorisations) and now and then a bad frame,
            // and a pause long enough for the watchdog.
            let mut b = [0u8; INPUT_SIZE];
            let force = 400.0 * (sequence as f64 * 0.01).sin().abs();
            InputFrame {
                flags: if sequence % 97 == 0 { COMMAND_RESET } else { 0 },
                sequence,
                send_time_ns: 0,
                contact_force: force,
                head_position: 0.0,
                head_velocity: 0.0,
            }
            .encode(&mut b);
            if sequence % 7 == 0 {
                b[20] ^= 1;
            }
            let _ = socket.send(&b);
            if sequence > 10 && sequence % 3 == 0 {
                let mut foreign = [0u8; INPUT_SIZE];
                InputFrame {
                    flags: 1,
                    sequence: sequence + 1_000_000,
                    send_time_ns: 0,
                    contact_force: 1e5,
                    head_position: 0.0,
                    head_velocity: 0.0,
                }
                .encode(&mut foreign);
                let _ = stranger.send(&foreign);
            }
            while socket.recv(&mut buf).is_ok() {}
            let pause = if sequence % 500 == 0 { 40 } else { 1 };
            std::thread::sleep(Duration::from_millis(pause));
        }
    });
    let mut session = server.start();
    for _ in 0..300 {
        server.period(&mut session); // warm-up: first frames, peer address, log thread
    }
    let before = allocations();
    for _ in 0..1500 {
        server.period(&mut session);
    }
    let during = allocations() - before;
    done.store(true, Ordering::Relaxed);
    client.join().unwrap();
    let stats = server.finish(session);
    let _ = std::fs::remove_file(dir);
    assert!(stats.model_steps > 1000 && stats.frames.used > 500, "{stats:?}");
    assert!(stats.frames.rejected["bad_crc"] > 10 && stats.watchdog_engagements >= 1, "{stats:?}");
    assert!(stats.frames.foreign > 100 && stats.resets > 0, "{stats:?}");
    assert_eq!(during, 0, "{during} allocations in 1500 periods");
}
