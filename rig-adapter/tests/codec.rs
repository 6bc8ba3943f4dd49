//! The protocol codec against hand-made golden frames, round trips, and hostile input.

use rig_adapter::protocol::*;

fn golden(name: &str) -> Vec<u8> {
    let text = include_str!("golden_frames.txt");
    let line = text.lines().find(|l| l.starts_with(&format!("{name} |"))).expect("golden line");
    let hex = line.rsplit('|').next().unwrap().trim();
    (0..hex.len()).step_by(2).map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap()).collect()
}

fn hello() -> Frame {
    Frame::Hello(Hello {
        seq: 1,
        proto_major: 1,
        proto_minor: 0,
        watchdog_ms: 100,
        tlm_period_us: 2000,
        angle_limit_counts: 0,
        zero_count: None,
    })
}

fn hello_zero() -> Frame {
    Frame::Hello(Hello {
        seq: 2,
        proto_major: 1,
        proto_minor: 1,
        watchdog_ms: 100,
        tlm_period_us: 2000,
        angle_limit_counts: 467,
        zero_count: Some(-37),
    })
}

fn cmd() -> Frame {
    Frame::Cmd(Cmd { seq: 0x0203, flags: flags::ARM, pulse_a_us: 1500, pulse_b_us: 1000 })
}

fn tlm() -> Frame {
    Frame::Tlm(Tlm { seq: 7, t_us: 123456, enc_count: -42, ack_seq: 5, status: status::ARMED, rx_err: 0 })
}

#[test]
fn crc_check_value() {
    assert_eq!(crc16(b"123456789"), 0x6F91);
}

#[test]
fn encodes_and_decodes_the_golden_frames() {
    for (name, frame) in [("hello", hello()), ("hello_zero", hello_zero()), ("cmd", cmd()), ("tlm", tlm())] {
        let wire = golden(name);
        assert_eq!(frame.encode(), wire, "{name}");
        assert_eq!(Frame::decode(&wire[..wire.len() - 1]), Ok(frame), "{name}");
    }
    assert_eq!(golden("hello").len(), 17);
    assert_eq!(golden("cmd").len(), 12);
    assert_eq!(golden("tlm").len(), 19);
}

#[test]
fn hello_ack_round_trips_at_its_documented_size() {
    let ack = Frame::HelloAck(HelloAck {
        seq: 9,
        proto_major: 1,
        proto_minor: 0,
        fw_version: 3,
        watchdog_ms: 100,
        tlm_period_us: 2000,
        pulse_min_us: 1000,
        pulse_max_us: 2000,
        pulse_off_us: 1000,
        pwm_hz: 400,
        enc_cpr: 2400,
        esc_mode: 0,
        board_uid: 0xDEADBEEF,
        angle_limit_counts: 600,
    });
    let wire = ack.encode();
    assert_eq!(wire.len(), 36);
    assert_eq!(Frame::decode(&wire[..35]), Ok(ack));
}

#[test]
fn a_flipped_bit_is_a_crc_or_cobs_error() {
    let wire = golden("tlm");
    for i in 0..wire.len() - 1 {
        for bit in 0..8 {
            let mut w = wire.clone();
            w[i] ^= 1 << bit;
            if w[i] == 0 {
                continue; // that would split the frame: the deframer's business
            }
            assert!(Frame::decode(&w[..w.len() - 1]).is_err(), "byte {i} bit {bit}");
        }
    }
}

#[test]
fn reserved_flag_bits_are_rejected() {
    let f = Frame::Cmd(Cmd { seq: 1, flags: 0x04, pulse_a_us: 1000, pulse_b_us: 1000 });
    let w = f.encode();
    assert_eq!(Frame::decode(&w[..w.len() - 1]), Err(DecodeError::ReservedBits(0x04)));
}

#[test]
fn deframer_resynchronises_after_garbage() {
    let mut d = Deframer::default();
    let mut got = Vec::new();
    let mut stream = vec![0x55, 0x13, 0x00];
    stream.extend(golden("cmd"));
    stream.extend([0xFF; 100]);
    stream.push(0);
    stream.extend(golden("tlm"));
    for chunk in stream.chunks(5) {
        d.push(chunk, |r| got.push(r));
    }
    assert_eq!(got.len(), 4);
    assert!(got[0].is_err());
    assert_eq!(got[1], Ok(cmd()));
    assert!(matches!(got[2], Err(DecodeError::Length(_))));
    assert_eq!(got[3], Ok(tlm()));
}

#[test]
fn random_bytes_never_panic() {
    // A small xorshift generator: deterministic, no dependency.
    let mut x: u64 = 0x9E3779B97F4A7C15;
    let mut d = Deframer::default();
    let (mut ok, mut bad) = (0, 0);
    for _ in 0..200_000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let byte = if x.is_multiple_of(7) { 0 } else { (x >> 24) as u8 };
        d.push(&[byte], |r| if r.is_ok() { ok += 1 } else { bad += 1 });
    }
    assert!(bad > 1000, "random data must be mostly rejected ({ok} ok, {bad} bad)");
}
