//! `--fuzz-uart`: random bytes and random valid frames at the UART, and what the pins did.
//! The frames are there so that the firmware also arms and takes pulse commands (random bytes
//! alone almost never pass the CRC); the pins must stay in [pulse_min, pulse_max] throughout.

use rig_adapter::protocol::{Cmd, Frame, Hello};

use crate::line::Rng;
use crate::sim::Sim;

/// The firmware's pulse limits (HELLO_ACK reports them): any pulse outside is a failure.
const PULSE_MIN: f64 = 1000.0;
const PULSE_MAX: f64 = 2000.0;

fn frame(rng: &mut Rng, seq: &mut u16) -> Vec<u8> {
    *seq = seq.wrapping_add(1);
    let r = rng.unit();
    let f = if r < 0.08 {
        Frame::Hello(Hello {
            seq: *seq,
            proto_major: 1,
            proto_minor: (rng.next_u64() % 2) as u8,
            watchdog_ms: (rng.next_u64() % 700) as u16,
            tlm_period_us: rng.next_u64() as u16,
            angle_limit_counts: (rng.next_u64() % 1000) as u32,
            zero_count: (rng.unit() < 0.5).then(|| (rng.next_u64() % 200) as i32 - 100),
        })
    } else if r < 0.5 {
        Frame::Cmd(Cmd { seq: *seq, flags: 1, pulse_a_us: 1000, pulse_b_us: 1000 })
    } else {
        let pulse =
            |rng: &mut Rng| if rng.unit() < 0.3 { rng.next_u64() as u16 } else { 900 + (rng.next_u64() % 1200) as u16 };
        let flags = if rng.unit() < 0.9 { (rng.next_u64() % 4) as u8 & 1 } else { rng.next_u64() as u8 };
        Frame::Cmd(Cmd { seq: *seq, flags, pulse_a_us: pulse(rng), pulse_b_us: pulse(rng) })
    };
    let mut wire = f.encode();
    if rng.unit() < 0.05 {
        // Truncated: the head of the frame, then its terminator.
        let keep = 1 + (rng.next_u64() as usize) % (wire.len() - 1);
        wire.truncate(keep);
        wire.push(0);
    }
    wire
}

/// Streams `secs` of random input; returns the summary (JSON) of what the pins did. The input
/// alternates, every 0.3 to 1.3 s, between chaos (random bytes and random frames every
/// millisecond, which never let the 200 ms dwell complete) and a drive phase (a HELLO, 250 ms
/// of ARM with off pulses, then ARM with random pulses of any u16 value), both with random
/// bytes mixed in, so that the firmware is armed and driven as well as abused.
pub fn run(sim: &mut Sim, secs: f64, seed: u64) -> Result<String, String> {
    let mut rng = Rng::new(seed ^ 0xF022);
    let mut seq = 0u16;
    let (mut random_bytes, mut frames, mut drives) = (0u64, 0u64, 0u64);
    let mut phase_end = 0.0;
    let mut drive_start: Option<f64> = None;
    while sim.time() < secs {
        let now = sim.time();
        if now >= phase_end {
            phase_end = now + 0.3 + rng.unit();
            drive_start = (rng.unit() < 0.5).then_some(now);
            if drive_start.is_some() {
                drives += 1;
                seq = seq.wrapping_add(1);
                let h = Hello {
                    seq,
                    proto_major: 1,
                    proto_minor: 1,
                    watchdog_ms: 100,
                    tlm_period_us: 2000,
                    angle_limit_counts: 0,
                    zero_count: None,
                };
                sim.host_sends(&Frame::Hello(h).encode());
            }
        }
        let noise = if drive_start.is_some() { 0.02 } else { 0.3 };
        if rng.unit() < noise {
            let n = 1 + rng.next_u64() % 24;
            let bytes: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
            random_bytes += n;
            sim.host_sends(&bytes);
        }
        frames += 1;
        let w = match drive_start {
            Some(t0) if now - t0 < 0.25 => {
                seq = seq.wrapping_add(1);
                Frame::Cmd(Cmd { seq, flags: 1, pulse_a_us: 1000, pulse_b_us: 1000 }).encode()
            }
            Some(_) => {
                seq = seq.wrapping_add(1);
                let p = |rng: &mut Rng| {
                    if rng.unit() < 0.3 {
                        rng.next_u64() as u16
                    } else {
                        900 + (rng.next_u64() % 1200) as u16
                    }
                };
                Frame::Cmd(Cmd { seq, flags: 1, pulse_a_us: p(&mut rng), pulse_b_us: p(&mut rng) }).encode()
            }
            None => frame(&mut rng, &mut seq),
        };
        sim.host_sends(&w);
        sim.slice()?;
    }
    let c = &sim.counters;
    let out_of_range = c.pulse_min < PULSE_MIN || c.pulse_max > PULSE_MAX;
    Ok(serde_json::json!({
        "simulated_s": sim.time(),
        "random_bytes": random_bytes,
        "frames": frames,
        "drive_phases": drives,
        "pwm_periods": c.periods,
        "pulse_min_us": c.pulse_min,
        "pulse_max_us": c.pulse_max,
        "out_of_range": out_of_range,
        "boots": c.boots,
        "rx_bytes": c.rx_bytes,
    })
    .to_string())
}
