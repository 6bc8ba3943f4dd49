//! The controller's sample instants t0 + k T inside co-simulation (SPEC.md section 6).

use serde::{Deserialize, Serialize};

use crate::time::time_tolerance;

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

    /// Instants closer than this to a communication point at `t` are that point: the step
    /// layer's rule for accumulated time (crate::time), never less than 1e-6 T (so float
    /// jitter such as fmpy's 0.016000000000000014 for 0.016 is absorbed near t = 0) and
    /// never more than T / 4 (so two instants can never be taken for one).
    fn tolerance(&self, t: f64) -> f64 {
        time_tolerance(t).max(1e-6 * self.period).min(0.25 * self.period)
    }

    /// The next instant not yet committed (computed from k, never accumulated).
    fn next_instant(&self) -> f64 {
        self.t0 + self.next as f64 * self.period
    }

    /// Whether the next instant lies in a step that ends at `end`, i.e. at or before `end`
    /// within the tolerance (the step (t, end] must then run it).
    pub fn due_by(&self, end: f64) -> bool {
        self.next_instant() <= end + self.tolerance(end)
    }

    /// The next instant not yet committed: under Model Exchange, the next time event.
    pub fn upcoming(&self) -> f64 {
        self.next_instant()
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

#[cfg(test)]
mod tests {
    use super::*;

    /// 1e6 steps of 2 ms with time accumulated as masters do (t += h), from 0 and from one
    /// day: every step runs exactly one instant, the one at its end.
    #[test]
    fn accumulated_time_stays_on_the_instants() {
        for t0 in [0.0, 86400.0, -3600.0] {
            let (h, mut t) = (0.002, t0);
            let mut clock = SampleClock::new(t0, h);
            clock.advance(); // the instant t0 runs at initialisation
            for k in 1..=1_000_000u64 {
                let end = t + h;
                let mut ran = 0;
                while clock.due_by(end) {
                    clock.advance();
                    ran += 1;
                }
                assert_eq!(ran, 1, "t0 = {t0}: step {k} ending at {end} ran {ran} instants");
                t = end;
            }
        }
    }

    #[test]
    fn steps_off_the_grid_run_the_instants_they_contain() {
        let mut clock = SampleClock::new(0.0, 0.002);
        clock.advance();
        // (0, 0.0019] holds no instant, (0.0019, 0.0038] holds 0.002.
        assert!(!clock.due_by(0.0019));
        assert!(clock.due_by(0.0038));
    }
}
