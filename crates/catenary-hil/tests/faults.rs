//! Fault injection over loopback: a client sends every kind of bad frame; the server keeps its
//! rate, counts each rejection under its reason, never crashes; the watchdog engages and recovers;
//! a diverging model is reported, answers its static state and recovers on a reset command. Behaviour and counters only: no
//! latency bound is asserted (shared CI machine).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use catenary_core::scenario::builtin;
use catenary_core::Scenario;
use catenary_hil::auth::Authenticator;
use catenary_hil::protocol::{status, COMMAND_RESET, INPUT_SIZE};
use catenary_hil::server::{Server, ServerConfig};

fn scenario() -> Scenario {
    let o = vec![("moving_frame.interior_length".to_string(), "60.0".to_string())];
    Scenario::from_toml_with_overrides(builtin::text("paper-linear").unwrap(), &o).unwrap()
}

#[path = "support/rig_socket.rs"]
mod rig_socket;
use rig_socket::RigSocket;

struct Client {
    rig: RigSocket,
}

impl Client {
    fn frame(&mut self, force: f64, flags: u16) -> [u8; INPUT_SIZE] {
        self.rig.sequence += 1;
        self.rig.raw(self.rig.sequence, force, flags)
    }
    fn send(&self, bytes: &[u8]) {
        self.rig.send(bytes);
    }
    /// Valid frames every millisecond for `ms`, reading answers.
    fn stream(&mut self, ms: u64, force: f64) {
        for _ in 0..ms {
            let b = self.frame(force, 0);
            self.send(&b);
            self.drain();
            std::thread::sleep(Duration::from_millis(1));
        }
    }
    fn drain(&mut self) {
        self.rig.read();
    }
}

#[test]
fn every_fault_is_counted_and_none_is_fatal() {
    let rate = 1000.0;
    let duration = 2.5;
    let mut config = ServerConfig::new("127.0.0.1:0".parse().unwrap(), rate);
    config.duration_s = Some(duration);
    config.watchdog_periods = 50;
    // No plausibility bound: this test drives the model into divergence with an absurd force.
    config.max_contact_force_n = Some(f64::MAX);
    let mut server = Server::new(config, &scenario()).unwrap();
    let address = server.local_addr();
    let started = Instant::now();
    let stop = Arc::new(AtomicBool::new(false));
    let server_stop = Arc::clone(&stop);
    let handle = std::thread::spawn(move || server.run(&server_stop));

    let mut c = Client { rig: RigSocket::new(address, Authenticator::none(), 0x5eed) };
    c.rig.connect();
    c.stream(300, 100.0);
    // Each defect three times.
    let good = c.frame(100.0, 0);
    for _ in 0..3 {
        c.send(&good[..60]); // truncated
        let mut long = good.to_vec();
        long.extend_from_slice(&[0; 8]);
        c.send(&long); // oversized
        let mut b = good;
        b[0] = b'X';
        c.send(&b); // wrong magic
        let mut b = good;
        b[4] = 1;
        c.send(&b); // wrong version (1: no longer spoken)
        let mut b = good;
        b[41] ^= 0x10;
        c.send(&b); // bad CRC
        let nan = c.frame(f64::NAN, 0);
        c.send(&nan); // NaN force
        std::thread::sleep(Duration::from_millis(2));
    }
    c.send(&good); // the newest valid frame so far
    std::thread::sleep(Duration::from_millis(3));
    for _ in 0..3 {
        c.send(&good); // duplicate
    }
    let old = c.rig.raw(5, 100.0, 0);
    for _ in 0..3 {
        c.send(&old); // out of order
    }
    c.rig.sequence += 4; // four lost frames
    c.stream(200, 100.0);
    // Silence: the watchdog engages after 50 periods and the force ramps to zero.
    std::thread::sleep(Duration::from_millis(300));
    c.drain();
    let watchdog_seen = c.rig.seen.iter().any(|f| f.status & status::WATCHDOG != 0);
    c.stream(200, 100.0);
    let recovered = c.rig.seen.last().is_some_and(|f| f.status & status::WATCHDOG == 0);
    // A force that blows the model up: reported, and the loop keeps answering.
    c.stream(50, 1e30);
    let diverged_seen = c.rig.seen.iter().any(|f| f.status & status::DIVERGED != 0);
    let answers_while_diverged = c.rig.seen.iter().filter(|f| f.status & status::DIVERGED != 0).count();
    let reset = c.frame(100.0, COMMAND_RESET);
    c.send(&reset);
    c.stream(200, 100.0);
    let healthy_again = c.rig.seen.last().is_some_and(|f| f.status & status::DIVERGED == 0);
    c.stream(1500, 100.0); // until the server's duration is reached
                           // Never hang the suite: stop a server that has not reached its duration 3 s later.
    let deadline = Instant::now() + Duration::from_secs(3);
    while !handle.is_finished() && Instant::now() < deadline {
        c.stream(10, 100.0);
    }
    stop.store(true, Ordering::Relaxed);
    let stats = handle.join().expect("the server never panics");
    let wall = started.elapsed().as_secs_f64();
    println!("{stats:#?}");

    let r = &stats.frames.rejected;
    for reason in
        ["truncated", "oversized", "wrong_magic", "wrong_version", "bad_crc", "non_finite", "duplicate", "out_of_order"]
    {
        assert_eq!(r[reason], 3, "{reason}: {r:?}");
    }
    // Three NaN frames took sequence numbers, and four were skipped on purpose.
    assert_eq!(stats.frames.lost, 3 + 4, "lost");
    assert!(watchdog_seen && recovered, "watchdog engaged {watchdog_seen}, recovered {recovered}");
    assert_eq!(stats.watchdog_engagements, 1);
    assert!(diverged_seen && answers_while_diverged >= 10 && healthy_again);
    assert!(stats.divergences >= 1 && stats.resets == 1);
    assert_eq!(stats.stopped_by, "duration");
    // The duration counts from the start (periods executed or missed), the model's steps only
    // while it ran: not while waiting for the first frame, nor while diverged.
    assert_eq!(stats.periods + stats.missed_periods, (duration * rate) as u64);
    assert!(stats.model_steps < stats.periods, "{} steps of {} periods", stats.model_steps, stats.periods);
    assert!(stats.divergence.as_deref().is_some_and(|d| d.contains("blow-up at step")), "{:?}", stats.divergence);
    // The rate was kept: with absolute deadlines every deadline of the loop's life is either
    // executed or counted missed, so (periods + missed) / wall time is the rate (a count, not a
    // latency bound); and the server lived about as long as the test (no stall).
    let deadlines_per_second = (stats.periods + stats.missed_periods) as f64 / stats.wall_time_s;
    assert!((deadlines_per_second / rate - 1.0).abs() < 0.01, "{deadlines_per_second} deadlines/s");
    assert!(stats.wall_time_s < wall);
}
