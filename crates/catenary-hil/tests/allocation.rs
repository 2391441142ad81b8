//! The server's period allocates nothing: a counting allocator (per thread) around a thousand
//! periods of the loop with a client streaming valid and invalid frames (and now and then a RESET
//! command: the model's reset copies its initial state back) from another thread, and a
//! stranger's frames from a second socket.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use catenary_core::scenario::builtin;
use catenary_core::Scenario;
use catenary_hil::auth::Authenticator;
use catenary_hil::protocol::COMMAND_RESET;
use catenary_hil::server::{ForeignDrop, Server, ServerConfig};

#[path = "../../catenary-core/tests/support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;
#[path = "support/rig_socket.rs"]
mod rig_socket;
use rig_socket::RigSocket;

#[test]
fn server_period_does_not_allocate() {
    let o = vec![("moving_frame.interior_length".to_string(), "60.0".to_string())];
    let scenario = Scenario::from_toml_with_overrides(builtin::text("paper-nonlinear").unwrap(), &o).unwrap();
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), 1000.0);
    config.watchdog_periods = 20;
    config.foreign_drop = ForeignDrop::Read; // the stranger's frames reach the loop: read, counted, never allocating
    let dir = std::env::temp_dir().join(format!("catenary-hil-log-{}.csv", std::process::id()));
    config.log_path = Some(dir.clone());
    let mut server = Server::new(config, &scenario).unwrap();
    let address = server.local_addr();
    let done = Arc::new(AtomicBool::new(false));
    let client_done = Arc::clone(&done);
    let client = std::thread::spawn(move || {
        let mut rig = RigSocket::new(address, Authenticator::none(), 0xa110c);
        rig.connect();
        // A stranger on another socket: valid frames of its own session the server must drop
        // (counted as foreign).
        let mut stranger = RigSocket::new(address, Authenticator::none(), 0x0bad);
        stranger.server_nonce = rig.server_nonce;
        let mut sequence = 0u32;
        while !client_done.load(Ordering::Relaxed) {
            sequence += 1;
            // A strong force (droppers slacken: refactorisations) and now and then a bad frame,
            // and a pause long enough for the watchdog.
            let force = 400.0 * (sequence as f64 * 0.01).sin().abs();
            let mut b = rig.raw(sequence, force, if sequence % 97 == 0 { COMMAND_RESET } else { 0 });
            if sequence % 7 == 0 {
                b[36] ^= 1;
            }
            rig.send(&b);
            if sequence > 10 && sequence % 3 == 0 {
                stranger.send(&stranger.raw(sequence + 1_000_000, 1e5, COMMAND_RESET));
                stranger.hello();
            }
            rig.read();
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
