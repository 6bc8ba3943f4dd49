//! The rig link survives a random byte stream: no panic, no hang, bad frames counted, the
//! valid telemetry mixed into the noise still arrives, and dropping the link returns at once.

use std::io::Write;
use std::time::{Duration, Instant};

use rig_adapter::link::Link;
use rig_adapter::protocol::{Frame, Tlm};
use serialport::{SerialPort, TTYPort};

#[test]
fn random_bytes_then_valid_telemetry() {
    let (mut master, slave) = TTYPort::pair().expect("pty pair");
    let path = slave.name().expect("pty name");
    let mut link = Link::open(&path, 250_000).expect("open the slave side");
    let mut x: u64 = 0x2545_F491_4F6C_DD1D;
    let mut noise = vec![0u8; 200_000];
    for b in noise.iter_mut() {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        *b = if x.is_multiple_of(11) { 0 } else { (x >> 32) as u8 };
    }
    let good = Frame::Tlm(Tlm { seq: 77, t_us: 5, enc_count: 123, ack_seq: 0, status: 0, rx_err: 0 }).encode();
    let start = Instant::now();
    for chunk in noise.chunks(997) {
        master.write_all(chunk).expect("write noise");
        master.write_all(&[0]).expect("frame break");
        master.write_all(&good).expect("write a valid frame");
    }
    // The valid frames come through; the noise is counted, not fatal.
    let deadline = Instant::now() + Duration::from_secs(5);
    let state = loop {
        let s = link.state();
        if s.latest.is_some_and(|(t, _)| t.enc_count == 123) && s.bad_frames > 100 {
            break s;
        }
        assert!(Instant::now() < deadline, "no valid telemetry through the noise: {s:?}");
        std::thread::sleep(Duration::from_millis(5));
    };
    assert!(state.broken.is_none());
    link.clear_input();
    let dropped = Instant::now();
    drop(link);
    assert!(dropped.elapsed() < Duration::from_millis(500), "dropping the link must not hang");
    assert!(start.elapsed() < Duration::from_secs(10));
    drop(slave);
}

/// Regression: `clear_input` used to flush from the caller's thread, which could empty the
/// queue between the reader's poll and its read; the reader then blocked in read() and
/// dropping the link (which joins it) hung for good once the rig went quiet. Each round
/// streams bytes, clears while the reader is still draining them, goes quiet and drops; a round that does not end within 2 s fails
/// (the stuck round's thread is abandoned rather than joined, so the test fails, not hangs).
#[test]
fn clear_input_then_drop_never_blocks_the_reader() {
    let (done_tx, done_rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for round in 0..200 {
            let (mut master, slave) = TTYPort::pair().expect("pty pair");
            let mut link = Link::open(&slave.name().expect("pty name"), 250_000).expect("open");
            // 64 kB is more than the pty holds: write_all returns while the reader is still
            // draining, and the clear lands in the middle of its poll-read cycle.
            master.write_all(&[0x11; 65536]).expect("write");
            link.clear_input();
            drop(link);
            drop(slave);
            if done_tx.send(round).is_err() {
                return;
            }
        }
    });
    for round in 0..200 {
        match done_rx.recv_timeout(Duration::from_secs(2)) {
            Ok(r) => assert_eq!(r, round),
            Err(e) => panic!("round {round}: clear_input + drop did not return within 2 s ({e})"),
        }
    }
}
