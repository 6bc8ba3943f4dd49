//! A sensor delay of whole samples: the law sees the measurement of d ticks before
//! (issue 25.3's "sensor delay 0-2 samples"), on top of any delay the master adds.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

/// The longest sensor delay, samples (20 ms at the article's 2 ms period).
pub const MAX_SENSOR_DELAY: i32 = 10;

/// The measurement (theta, thetadot, thetaddot) of the last d ticks, oldest first; before
/// the first d ticks the missing past is the first measurement (the arm at rest where it
/// started, as a sensor read once at power-up holds it).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DelayLine {
    past: VecDeque<[f64; 3]>,
}

impl DelayLine {
    /// What the law sees at this tick for the measurement `x` under a delay of `d` ticks.
    #[inline]
    pub fn peek(&self, x: [f64; 3], d: usize) -> [f64; 3] {
        if d == 0 {
            return x;
        }
        self.past.front().copied().unwrap_or(x)
    }

    /// Commits this tick's measurement `x`.
    #[inline]
    pub fn commit(&mut self, x: [f64; 3], d: usize) {
        if d == 0 {
            return;
        }
        self.past.push_back(x);
        while self.past.len() > d {
            self.past.pop_front();
        }
    }

    /// Forgets the past (initialisation).
    pub fn clear(&mut self) {
        self.past.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ramp through a delay of 2: the law sees 0, 0, 0, 1, 2, ... (the first measurement
    /// held for the two ticks before any past exists); a delay of 0 passes it through.
    #[test]
    fn a_ramp_arrives_d_ticks_late() {
        for d in 0..4usize {
            let mut line = DelayLine::default();
            for k in 0..10usize {
                let x = [k as f64, 10.0 * k as f64, -(k as f64)];
                let seen = line.peek(x, d);
                let late = k.saturating_sub(d) as f64;
                assert_eq!(seen, [late, 10.0 * late, -late], "d = {d}, tick {k}");
                line.commit(x, d);
            }
        }
    }
}
