//! The serial line between the host and the simulated board: seeded byte faults in either
//! direction, and the trace of the frames each side actually received.

use std::fmt::Write as _;

use rig_adapter::protocol::describe;
use std::io::Write;

use rig_adapter::protocol::Deframer;

/// Per-byte fault probabilities of one direction.
#[derive(Debug, Clone, Copy, Default)]
pub struct ByteFaults {
    /// Probability that a byte is lost.
    pub drop: f64,
    /// Probability that a byte is flipped (XOR 0x5A).
    pub corrupt: f64,
}

/// A small seeded generator (xorshift64*): the fault positions repeat for a seed.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// From a seed (any value).
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

impl ByteFaults {
    /// Applies the faults to `bytes`, appending what survives to `out`.
    pub fn apply(&self, rng: &mut Rng, bytes: &[u8], out: &mut Vec<u8>) {
        for &b in bytes {
            if self.drop > 0.0 && rng.unit() < self.drop {
                continue;
            }
            out.push(if self.corrupt > 0.0 && rng.unit() < self.corrupt { b ^ 0x5A } else { b });
        }
    }
}

/// The trace: one line per event, `cycle kind details` (16 cycles per microsecond).
pub struct Trace {
    out: Option<Box<dyn Write>>,
    host: Deframer,
    rig: Deframer,
    line: String,
}

impl Trace {
    /// A trace into `out`, or none.
    pub fn new(out: Option<Box<dyn Write>>) -> Trace {
        Trace { out, host: Deframer::default(), rig: Deframer::default(), line: String::new() }
    }

    /// An event line.
    pub fn event(&mut self, cycle: u64, what: std::fmt::Arguments) {
        if let Some(o) = self.out.as_mut() {
            let _ = writeln!(o, "{cycle} {what}");
        }
    }

    fn frames(out: &mut Option<Box<dyn Write>>, d: &mut Deframer, line: &mut String, who: &str, cycle: u64, b: &[u8]) {
        let Some(o) = out.as_mut() else { return };
        d.push(b, |r| {
            line.clear();
            match &r {
                Ok(f) => describe(f, line),
                Err(e) => {
                    let _ = write!(line, "bad {e:?}");
                }
            }
            let _ = writeln!(o, "{cycle} {who} {line}");
        });
    }

    /// Bytes the firmware received (after the line's faults), at `cycle`.
    pub fn host_bytes(&mut self, cycle: u64, b: &[u8]) {
        Self::frames(&mut self.out, &mut self.host, &mut self.line, "host", cycle, b);
    }

    /// Bytes the firmware sent (before the line's faults), at `cycle`.
    pub fn rig_bytes(&mut self, cycle: u64, b: &[u8]) {
        Self::frames(&mut self.out, &mut self.rig, &mut self.line, "rig", cycle, b);
    }

    /// Flushes the trace.
    pub fn flush(&mut self) {
        if let Some(o) = self.out.as_mut() {
            let _ = o.flush();
        }
    }
}
