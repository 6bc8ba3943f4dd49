//! The controller's sample instants t0 + k T inside co-simulation (SPEC.md section 6).

use serde::{Deserialize, Serialize};

/// Sample instants t0 + k T, with k the next instant not yet committed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SampleClock {
    t0: f64,
    period: f64,
    next: u64,
}

impl SampleClock {
    /// A clock whose first instant is `t0`.
    pub fn new(t0: f64, period: f64) -> Self {
        SampleClock { t0, period, next: 0 }
    }

    /// Masters accumulate time by repeated addition (fmpy sent 0.016000000000000014 for
    /// 0.016); instants closer than this are the same instant.
    fn tolerance(&self) -> f64 {
        1e-6 * self.period
    }

    fn next_instant(&self) -> f64 {
        self.t0 + self.next as f64 * self.period
    }

    /// Whether the next instant is at time `t`.
    pub fn is_due(&self, t: f64) -> bool {
        (self.next_instant() - t).abs() <= self.tolerance()
    }

    /// Whether the next instant lies before `end` (so a step ending at `end` must run it).
    pub fn due_before(&self, end: f64) -> bool {
        self.next_instant() < end - self.tolerance()
    }

    /// Marks the next instant as committed.
    pub fn advance(&mut self) {
        self.next += 1;
    }

    /// Instants committed so far.
    pub fn ticks(&self) -> u64 {
        self.next
    }
}
