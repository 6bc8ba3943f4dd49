//! The physical rig around the MCU: the ESCs (pulse width to motor voltage, by inverting the
//! adapter's voltage-to-pulse map), the pendulum (the project's AeroPendulum, calibrated Kt),
//! and the quadrature encoder (2400 counts/rev, each transition at its own simulated time).

use rig_adapter::params::RigParams;
use vtol_fmi::arm::MotorArm;
use vtol_fmi::plant::params::PlantParams;
use vtol_fmi::plant::AeroPendulum;

/// The rig's mechanics and sensors.
pub struct Rig {
    plant: AeroPendulum,
    map: RigParams,
    cpr: u32,
    /// The count the encoder lines show now.
    count: i64,
}

/// The A/B levels of a 4x quadrature encoder at `count`: 00, 01, 11, 10 as it increases, with
/// A on bit 0 (PD2) as the firmware's transition table reads them.
pub fn quadrature(count: i64) -> (bool, bool) {
    match count.rem_euclid(4) {
        0 => (false, false),
        1 => (true, false),
        2 => (true, true),
        _ => (false, true),
    }
}

impl Rig {
    /// The calibrated plant at rest at theta = 0, the adapter's default pulse map.
    pub fn new(kt: f64, cpr: u32) -> Result<Rig, String> {
        let mut params = PlantParams { arm: MotorArm::CALIBRATED, ..PlantParams::default() };
        params.arm.kt = kt;
        let mut plant = AeroPendulum::new(params);
        plant.initialize()?;
        Ok(Rig { plant, map: RigParams::default(), cpr, count: 0 })
    }

    /// The motor voltage two ESCs make of these pulses (us; 0 = no pulse, the ESC is off).
    pub fn voltage(&self, a_us: f64, b_us: f64) -> f64 {
        if a_us <= 0.0 || b_us <= 0.0 {
            return 0.0;
        }
        self.map.voltage(a_us.round() as u16, b_us.round() as u16)
    }

    /// The pendulum angle, rad.
    pub fn theta(&self) -> f64 {
        self.plant.theta()
    }

    /// Advances the pendulum by `h` s with voltage `u` and returns the encoder transitions of
    /// the interval as (fraction of h, new count), crossing times interpolated linearly.
    pub fn step(&mut self, u: f64, h: f64) -> Result<Vec<(f64, i64)>, String> {
        let theta0 = self.plant.theta();
        self.plant.inputs.u = u;
        self.plant.step(h)?;
        let theta1 = self.plant.theta();
        let per_count = std::f64::consts::TAU / f64::from(self.cpr);
        let target = (theta1 / per_count).round() as i64;
        let mut out = Vec::new();
        while self.count != target {
            let dir = (target - self.count).signum();
            // The count changes where theta crosses the boundary half a count away.
            let boundary = (self.count as f64 + 0.5 * dir as f64) * per_count;
            let span = theta1 - theta0;
            let f = if span.abs() > 0.0 { ((boundary - theta0) / span).clamp(0.0, 1.0) } else { 1.0 };
            self.count += dir;
            out.push((f, self.count));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrature_steps_by_one_line_at_a_time() {
        for c in -8..8 {
            let (a0, b0) = quadrature(c);
            let (a1, b1) = quadrature(c + 1);
            assert_eq!(u8::from(a0 != a1) + u8::from(b0 != b1), 1, "count {c}");
        }
    }

    #[test]
    fn the_off_pulses_are_zero_volts_and_the_map_inverts() {
        let rig = Rig::new(0.20706, 2400).expect("rig");
        assert_eq!(rig.voltage(1000.0, 1000.0), 0.0);
        assert_eq!(rig.voltage(0.0, 1500.0), 0.0);
        let (a, b) = RigParams::default().pulses(6.0);
        assert!((rig.voltage(f64::from(a), f64::from(b)) - 6.0).abs() < 0.02);
    }
}
