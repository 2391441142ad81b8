//! Parser fuzzing (proptest on random bytes, bounded for CI) and the frames' invariants.

use catenary_hil::protocol::{
    fresh_nonce, status, InputFrame, OutputFrame, Reject, COMMAND_HELLO, COMMAND_RESET, INPUT_SIZE, OUTPUT_SIZE,
};
use proptest::prelude::*;

fn input(seq: u32, t: u64, f: f64, y: f64, v: f64) -> InputFrame {
    InputFrame {
        flags: 0,
        sequence: seq,
        rig_nonce: 0x1234_5678_9abc_def0,
        server_nonce: 0x0fed_cba9_8765_4321,
        send_time_ns: t,
        contact_force: f,
        head_position: y,
        head_velocity: v,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, rng_seed: proptest::test_runner::RngSeed::Fixed(3), ..ProptestConfig::default() })]

    /// Any byte string decodes to a frame or a reason; never a panic.
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..160)) {
        let _ = InputFrame::decode(&bytes);
        let _ = OutputFrame::decode(&bytes);
    }

    /// Random bytes of the right length with a valid header still fail the CRC (or, for the
    /// 1 in 2^32 that match it, decode without panicking).
    #[test]
    fn right_length_garbage_is_rejected(mut bytes in proptest::collection::vec(any::<u8>(), INPUT_SIZE..=INPUT_SIZE)) {
        bytes[0..4].copy_from_slice(b"CTIN");
        bytes[4..6].copy_from_slice(&2u16.to_le_bytes());
        let r = InputFrame::decode(&bytes);
        prop_assert!(matches!(r, Err(Reject::BadCrc) | Err(Reject::NonFinite) | Ok(_)));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2_000, rng_seed: proptest::test_runner::RngSeed::Fixed(4), ..ProptestConfig::default() })]

    #[test]
    fn frames_round_trip(seq in any::<u32>(), t in any::<u64>(), f in -1e6f64..1e6, y in -1.0f64..1.0, v in -10.0f64..10.0,
                         rig_nonce in 1..=u64::MAX, server_nonce in 1..=u64::MAX) {
        let frame = InputFrame { rig_nonce, server_nonce, ..input(seq, t, f, y, v) };
        let mut bytes = [0u8; INPUT_SIZE];
        frame.encode(&mut bytes);
        prop_assert_eq!(InputFrame::decode(&bytes), Ok(frame));
        let out = OutputFrame { status: 5, sequence: seq, answered_sequence: seq ^ 7, rig_nonce, server_nonce, send_time_ns: t, answered_send_time_ns: !t,
            simulated_time: 1.5, height: y, velocity: v, acceleration: f };
        let mut bytes = [0u8; OUTPUT_SIZE];
        out.encode(&mut bytes);
        prop_assert_eq!(OutputFrame::decode(&bytes), Ok(out));
    }

    /// CRC-32 detects every single-bit error: a flipped bit is never accepted.
    #[test]
    fn a_flipped_bit_is_always_rejected(bit in 0usize..INPUT_SIZE * 8, f in -1e3f64..1e3) {
        let mut bytes = [0u8; INPUT_SIZE];
        input(9, 1, f, 0.0, 0.0).encode(&mut bytes);
        bytes[bit / 8] ^= 1 << (bit % 8);
        prop_assert!(InputFrame::decode(&bytes).is_err(), "bit {} accepted", bit);
    }
}

#[test]
fn frames_are_well_under_one_mtu() {
    assert_eq!(INPUT_SIZE, 72);
    assert_eq!(OUTPUT_SIZE, 88);
    assert!(INPUT_SIZE.max(OUTPUT_SIZE) + 28 < 576, "IPv4 + UDP headers: the minimum reassembly size");
}

#[test]
fn each_defect_has_its_reason() {
    let mut good = [0u8; INPUT_SIZE];
    input(1, 2, 100.0, 0.0, 0.0).encode(&mut good);
    assert_eq!(InputFrame::decode(&good[..56]), Err(Reject::Truncated), "a version 1 frame's length");
    let mut long = good.to_vec();
    long.push(0);
    assert_eq!(InputFrame::decode(&long), Err(Reject::Oversized));
    let mut magic = good;
    magic[0] = b'X';
    assert_eq!(InputFrame::decode(&magic), Err(Reject::WrongMagic));
    let mut version = good;
    version[4] = 1;
    assert_eq!(InputFrame::decode(&version), Err(Reject::WrongVersion), "version 1 is no longer spoken");
    let mut crc = good;
    crc[44] ^= 0x40;
    assert_eq!(InputFrame::decode(&crc), Err(Reject::BadCrc));
    let mut nan = [0u8; INPUT_SIZE];
    input(1, 2, f64::NAN, 0.0, 0.0).encode(&mut nan);
    assert_eq!(InputFrame::decode(&nan), Err(Reject::NonFinite));
}

#[test]
fn frames_without_a_session_are_rejected() {
    // A rig nonce of 0 is "no session": never valid in an input frame.
    let mut b = [0u8; INPUT_SIZE];
    InputFrame { rig_nonce: 0, ..input(1, 2, 100.0, 0.0, 0.0) }.encode(&mut b);
    assert_eq!(InputFrame::decode(&b), Err(Reject::WrongSession));
    // A HELLO carries no server nonce and no other command.
    let hello = InputFrame { flags: COMMAND_HELLO, server_nonce: 0, ..input(1, 2, 0.0, 0.0, 0.0) };
    hello.encode(&mut b);
    assert_eq!(InputFrame::decode(&b), Ok(hello));
    InputFrame { server_nonce: 5, ..hello }.encode(&mut b);
    assert_eq!(InputFrame::decode(&b), Err(Reject::ReservedBits));
    InputFrame { flags: COMMAND_HELLO | COMMAND_RESET, ..hello }.encode(&mut b);
    assert_eq!(InputFrame::decode(&b), Err(Reject::ReservedBits));
    // An answer names both nonces.
    let out = OutputFrame {
        status: status::WELCOME,
        sequence: 0,
        answered_sequence: 1,
        rig_nonce: 3,
        server_nonce: 0,
        send_time_ns: 0,
        answered_send_time_ns: 0,
        simulated_time: 0.0,
        height: 0.0,
        velocity: 0.0,
        acceleration: 0.0,
    };
    let mut o = [0u8; OUTPUT_SIZE];
    out.encode(&mut o);
    assert_eq!(OutputFrame::decode(&o), Err(Reject::WrongSession));
}

#[test]
fn session_nonces_come_from_the_system_source() {
    let nonces: std::collections::BTreeSet<u64> = (0..64).map(|_| fresh_nonce().unwrap()).collect();
    assert_eq!(nonces.len(), 64, "64 draws of 64 bits collide with probability 1e-16");
    assert!(!nonces.contains(&0));
}
