//! One simulated rig: the MCU running the firmware, the rig's physics, the line, advanced in
//! 1 ms slices of simulated time, with what the figures need counted on the way.

use std::collections::VecDeque;

use crate::avr::{Avr, Profile, F_CPU};
use crate::line::{ByteFaults, Rng, Trace};
use crate::rig::{quadrature, Rig};

/// Cycles per slice (1 ms): the physics step.
pub const SLICE: u64 = F_CPU / 1000;
/// Cycles per sub-slice (100 us): the granularity of the UART input.
const SUB: u64 = SLICE / 10;
/// One byte at 250000 baud 8N1 (10 bits): 40 us.
const BYTE_CYCLES: u64 = F_CPU * 10 / 250_000;

/// The counters behind the figures.
#[derive(Debug, Default, Clone)]
pub struct Counters {
    /// Cycle of every telemetry frame's last byte.
    pub tlm_end: Vec<u64>,
    /// Bytes the firmware sent and received.
    pub tx_bytes: u64,
    /// Bytes delivered to the firmware.
    pub rx_bytes: u64,
    /// The narrowest and widest pulse seen on either channel, us (0 = none yet).
    pub pulse_min: f64,
    /// See pulse_min.
    pub pulse_max: f64,
    /// PWM periods seen.
    pub periods: u64,
    /// Boots of the firmware (1 at start; more are resets).
    pub boots: u64,
}

/// The simulated rig.
pub struct Sim {
    avr: Avr,
    rig: Rig,
    trace: Trace,
    rng: Rng,
    /// Faults of the host-to-rig and rig-to-host directions.
    pub to_rig: ByteFaults,
    /// See to_rig.
    pub to_host: ByteFaults,
    pending: VecDeque<u8>,
    line_free_at: u64,
    pulses: (f64, f64),
    /// What the figures count.
    pub counters: Counters,
    tlm_bytes: u8,
}

impl Sim {
    /// The firmware ELF in a new MCU, the rig at rest.
    pub fn new(elf: &std::path::Path, kt: f64, seed: u64, trace: Trace, profile: bool) -> Result<Sim, String> {
        let mut avr = Avr::new(elf, profile)?;
        let (a, b) = quadrature(0);
        avr.set_encoder(a, b);
        Ok(Sim {
            avr,
            rig: Rig::new(kt, 2400)?,
            trace,
            rng: Rng::new(seed),
            to_rig: ByteFaults::default(),
            to_host: ByteFaults::default(),
            pending: VecDeque::new(),
            line_free_at: 0,
            pulses: (0.0, 0.0),
            counters: Counters::default(),
            tlm_bytes: 0,
        })
    }

    /// Resets the board's MCU (the Uno's DTR reset): the firmware boots again.
    pub fn reset_board(&mut self) {
        self.avr.reset();
        self.pending.clear();
        self.tlm_bytes = 0;
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.avr.cycle() as f64 / F_CPU as f64
    }

    /// The pendulum angle, rad.
    pub fn theta(&self) -> f64 {
        self.rig.theta()
    }

    /// The loop profile.
    pub fn profile(&self) -> Profile {
        self.avr.profile()
    }

    /// Notes a trace event now.
    pub fn event(&mut self, what: std::fmt::Arguments) {
        let c = self.avr.cycle();
        self.trace.event(c, what);
    }

    /// Queues bytes from the host (the line's faults apply here).
    pub fn host_sends(&mut self, bytes: &[u8]) {
        let mut kept = Vec::with_capacity(bytes.len());
        self.to_rig.apply(&mut self.rng, bytes, &mut kept);
        self.pending.extend(kept);
    }

    /// Advances one slice (1 ms) and returns the bytes the host receives.
    pub fn slice(&mut self) -> Result<Vec<u8>, String> {
        let start = self.avr.cycle();
        let u = self.rig.voltage(self.pulses.0, self.pulses.1);
        let mut transitions: VecDeque<(u64, i64)> = self
            .rig
            .step(u, 1e-3)?
            .into_iter()
            .map(|(f, c)| (start + ((f * SLICE as f64) as u64).min(SLICE - 1), c))
            .collect();
        let mut delivered = 0u64;
        for k in 1..=10 {
            let end = start + k * SUB;
            // The UART takes a byte every 40 us at most, and only while its FIFO has room.
            while self.line_free_at < end {
                let Some(&b) = self.pending.front() else { break };
                if !self.avr.uart_push(b) {
                    break;
                }
                self.pending.pop_front();
                delivered += 1;
                self.trace.host_bytes(self.avr.cycle(), &[b]);
                self.line_free_at = self.line_free_at.max(self.avr.cycle()) + BYTE_CYCLES;
            }
            while let Some(&(at, count)) = transitions.front() {
                if at >= end {
                    break;
                }
                self.avr.run(at)?;
                let (a, b) = quadrature(count);
                self.avr.set_encoder(a, b);
                transitions.pop_front();
            }
            self.avr.run(end)?;
        }
        // The trace reaches the disk every 50 ms: a test that kills rig-sim loses little.
        if (start / SLICE).is_multiple_of(50) {
            self.trace.flush();
        }
        self.counters.rx_bytes += delivered;
        self.drain_events()
    }

    fn drain_events(&mut self) -> Result<Vec<u8>, String> {
        let ev = std::mem::take(self.avr.events());
        for &c in &ev.boots {
            self.counters.boots += 1;
            self.trace.event(c, format_args!("boot"));
        }
        for &(c, a, b) in &ev.pulses {
            let p = (f64::from(a) / 2.0, f64::from(b) / 2.0);
            self.counters.periods += 1;
            for w in [p.0, p.1] {
                if w > 0.0 {
                    let c = &mut self.counters;
                    c.pulse_min = if c.pulse_min == 0.0 { w } else { c.pulse_min.min(w) };
                    c.pulse_max = c.pulse_max.max(w);
                }
            }
            if p != self.pulses {
                self.trace.event(c, format_args!("pulse a={} b={}", p.0, p.1));
                self.pulses = p;
            }
        }
        let mut raw = Vec::with_capacity(ev.tx.len());
        for &(c, byte) in &ev.tx {
            raw.push(byte);
            self.trace.rig_bytes(c, &[byte]);
            // Telemetry frames are 19 bytes on the wire: the 0x00 ends one.
            if byte == 0 {
                if self.tlm_bytes == 18 {
                    self.counters.tlm_end.push(c);
                }
                self.tlm_bytes = 0;
            } else {
                self.tlm_bytes = self.tlm_bytes.saturating_add(1);
            }
        }
        self.counters.tx_bytes += raw.len() as u64;
        let mut out = Vec::with_capacity(raw.len());
        self.to_host.apply(&mut self.rng, &raw, &mut out);
        Ok(out)
    }

    /// Flushes the trace.
    pub fn flush(&mut self) {
        self.trace.flush();
    }
}
