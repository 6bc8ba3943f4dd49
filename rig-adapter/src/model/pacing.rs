//! Pacing each step to an absolute wall-clock deadline (RIG.md: pace inside the FMU, count
//! lateness, stop the motors past `max_lateness`).

use std::time::{Duration, Instant};

/// The wall clock and simulated time at which the run started.
#[derive(Debug, Clone, Copy, Default)]
pub struct Pacer {
    start: Option<(Instant, f64)>,
}

impl Pacer {
    /// Starts the clock: simulated time `t0` is now.
    pub fn start(&mut self, t0: f64) {
        self.start = Some((Instant::now(), t0));
    }

    /// How late simulated time `t` already is, s (0 when on time or not started), without
    /// sleeping.
    pub fn lateness(&self, t: f64, factor: f64) -> f64 {
        let Some((wall, t0)) = self.start else { return 0.0 };
        let deadline = wall + Duration::from_secs_f64(((t - t0) / factor).max(0.0));
        Instant::now().saturating_duration_since(deadline).as_secs_f64()
    }

    /// Sleeps until simulated time `t` (at `factor` simulated seconds per wall second) and
    /// returns how late that deadline already was, s (0 when on time or not started).
    pub fn wait_until(&self, t: f64, factor: f64) -> f64 {
        let Some((wall, t0)) = self.start else { return 0.0 };
        let deadline = wall + Duration::from_secs_f64(((t - t0) / factor).max(0.0));
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
            0.0
        } else {
            (now - deadline).as_secs_f64()
        }
    }
}
