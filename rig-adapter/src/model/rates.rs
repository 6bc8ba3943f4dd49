//! Rate estimates from timestamped encoder angles: a first-order low-pass (time constant
//! `velocity_filter_tau`) on the first and second differences.

/// The filter's state.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rates {
    last: Option<(u16, u32, f64)>,
    /// Filtered rate, rad/s.
    pub thetadot: f64,
    /// Filtered acceleration, rad/s^2.
    pub thetaddot: f64,
}

impl Rates {
    /// Takes the sample `seq` of angle `theta` at rig time `t_us` (a repeated seq changes
    /// nothing; the first sample only starts the filter).
    pub fn update(&mut self, seq: u16, t_us: u32, theta: f64, tau: f64) {
        match self.last {
            Some((last_seq, last_t_us, last_theta)) if last_seq != seq => {
                let dt = f64::from(t_us.wrapping_sub(last_t_us)) * 1e-6;
                if dt > 0.0 {
                    let a = dt / (tau + dt);
                    let raw = (theta - last_theta) / dt;
                    let new_rate = self.thetadot + a * (raw - self.thetadot);
                    let raw_acc = (new_rate - self.thetadot) / dt;
                    self.thetaddot += a * (raw_acc - self.thetaddot);
                    self.thetadot = new_rate;
                }
                self.last = Some((seq, t_us, theta));
            }
            None => self.last = Some((seq, t_us, theta)),
            _ => {}
        }
    }
}
