//! The plant for a master that integrates (Model Exchange): the state z = [theta, omega, I]
//! set from outside, its derivative, the friction mode as a discrete state with event
//! indicators, and the exact Jacobian. No FMI type here.
//!
//! Friction under a variable-step solver: Coulomb friction tau_c sign(omega) and Karnopp
//! stiction are discontinuous in omega, which a solver cannot integrate across (its error
//! test fails near omega = 0 and the step shrinks to nothing). So the sign is a discrete mode,
//! frozen while the solver integrates and changed only at events (the Modelica
//! PartialFriction pattern): sliding forward or backward (friction -tau_c dir), or stuck
//! (omega' = 0). Event indicators: dir omega while sliding (the arm stops: a crossing), and
//! |drive| - tau_s while stuck (breakaway). The dead zone is continuous (a kink) and needs
//! no event.

use serde::{Deserialize, Serialize};

use super::dynamics::Coefficients;
use super::AeroPendulum;

/// The friction mode (only meaningful with friction on).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrictionMode {
    /// Moving with omega > 0 (or about to).
    Forward,
    /// Moving with omega < 0 (or about to).
    Backward,
    /// At rest, the drive torque within the breakaway torque.
    #[default]
    Stuck,
}

/// Event indicator offset: after an event no indicator sits exactly at zero (FMI 2.0 section
/// 3.2.2 asks for a sign, not a zero), so a root lies this far past the physical switch.
const EPS: f64 = 1e-10;

impl FrictionMode {
    fn dir(self) -> f64 {
        match self {
            FrictionMode::Forward => 1.0,
            FrictionMode::Backward => -1.0,
            FrictionMode::Stuck => 0.0,
        }
    }

    /// The mode the state and the drive torque imply (Karnopp's rule).
    pub fn of(c: &Coefficients, omega: f64, drive: f64) -> FrictionMode {
        if omega > 0.0 {
            FrictionMode::Forward
        } else if omega < 0.0 {
            FrictionMode::Backward
        } else if drive.abs() <= c.tau_s.max(c.tau_c) {
            FrictionMode::Stuck
        } else if drive > 0.0 {
            FrictionMode::Forward
        } else {
            FrictionMode::Backward
        }
    }
}

/// The number of event indicators: the stop and the breakaway.
pub const EVENT_INDICATORS: usize = 2;

impl AeroPendulum {
    /// The friction mode a derivative or Jacobian uses now: the frozen one under Model
    /// Exchange, else the one the state implies.
    fn mode(&self) -> FrictionMode {
        let c = self.coefficients();
        if !c.has_friction() {
            return FrictionMode::Forward; // no friction: the mode is never read
        }
        if self.exchange {
            self.friction_mode
        } else {
            let z = self.state();
            FrictionMode::of(&c, z[1], c.drive_torque(&z, self.inputs.tau_d))
        }
    }

    /// omega' in a given mode.
    fn acceleration_in(&self, c: &Coefficients, z: &[f64; 3], mode: FrictionMode) -> f64 {
        if !c.has_friction() {
            return c.drive_torque(z, self.inputs.tau_d) / c.arm.j;
        }
        match mode {
            FrictionMode::Stuck => 0.0,
            m => (c.drive_torque(z, self.inputs.tau_d) - c.tau_c * m.dir()) / c.arm.j,
        }
    }

    /// The friction mode's name, for the log.
    pub fn friction_mode_name(&self) -> &'static str {
        match self.friction_mode {
            FrictionMode::Forward => "sliding forward",
            FrictionMode::Backward => "sliding backward",
            FrictionMode::Stuck => "stuck",
        }
    }

    /// The arm's acceleration under Model Exchange (the frozen mode), rad/s^2.
    pub fn exchange_acceleration(&self) -> f64 {
        let c = self.coefficients();
        self.acceleration_in(&c, &self.state(), self.mode())
    }

    /// Starts Model Exchange: the mode from the initial state (call after `initialize`).
    pub fn start_exchange(&mut self) {
        self.exchange = true;
        let c = self.coefficients();
        let z = self.state();
        self.friction_mode = FrictionMode::of(&c, z[1], c.drive_torque(&z, self.inputs.tau_d));
    }

    /// dz/dt at the current state and inputs, in the frozen mode.
    pub fn derivatives(&self) -> [f64; 3] {
        let c = self.coefficients();
        let z = self.state();
        let v = self.inputs.u + self.inputs.u_dist;
        [z[1], self.acceleration_in(&c, &z, self.mode()), (c.effective_voltage(v) - c.arm.rm * z[2]) / c.arm.lm]
    }

    /// The event indicators: [dir omega + EPS while sliding (else 1), |drive| - tau_s - EPS
    /// while stuck (else -1)]; both constant when there is no friction.
    pub fn event_indicators(&self) -> [f64; EVENT_INDICATORS] {
        let c = self.coefficients();
        if !c.has_friction() {
            return [1.0, -1.0];
        }
        let z = self.state();
        match self.mode() {
            FrictionMode::Stuck => [1.0, c.drive_torque(&z, self.inputs.tau_d).abs() - c.tau_s.max(c.tau_c) - EPS],
            m => [m.dir() * z[1] + EPS, -1.0],
        }
    }

    /// An event iteration: a sliding arm whose omega crossed zero stops (omega = 0) and
    /// sticks or turns; a stuck arm whose drive exceeds the breakaway slides. Returns whether
    /// the state was re-initialised and whether another iteration is needed.
    pub fn friction_event(&mut self) -> (bool, bool) {
        let c = self.coefficients();
        if !c.has_friction() {
            return (false, false);
        }
        let mut z = self.state();
        let drive = c.drive_torque(&z, self.inputs.tau_d);
        match self.friction_mode {
            m @ (FrictionMode::Forward | FrictionMode::Backward) if m.dir() * z[1] <= 0.0 => {
                z[1] = 0.0;
                self.set_state(z);
                self.friction_mode = FrictionMode::of(&c, 0.0, drive);
                (true, false)
            }
            FrictionMode::Stuck if drive.abs() > c.tau_s.max(c.tau_c) => {
                self.friction_mode = FrictionMode::of(&c, 0.0, drive);
                (false, false)
            }
            _ => (false, false),
        }
    }

    /// The exact Jacobian at the current state and inputs in the current friction mode:
    /// d [theta', omega', I'] / d [theta, omega, I, u, u_dist, tau_d]. In the stuck mode the
    /// arm does not move (omega' = 0 whatever the inputs); the dead zone's slope is 0 inside
    /// it, 1 outside.
    pub fn jacobian(&self) -> [[f64; 6]; 3] {
        let c = self.coefficients();
        let z = self.state();
        let a = &c.arm;
        let v = self.inputs.u + self.inputs.u_dist;
        let slope = if c.v_db == 0.0 || v.abs() > c.v_db { 1.0 } else { 0.0 };
        let dg = if c.sin_gravity { z[0].cos() } else { 1.0 };
        let stuck = c.has_friction() && self.mode() == FrictionMode::Stuck;
        let omega_row = if stuck { [0.0; 6] } else { [-a.k * dg / a.j, -a.b / a.j, a.kt / a.j, 0.0, 0.0, 1.0 / a.j] };
        [[0.0, 1.0, 0.0, 0.0, 0.0, 0.0], omega_row, [0.0, 0.0, -a.rm / a.lm, slope / a.lm, slope / a.lm, 0.0]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::MotorArm;
    use crate::plant::params::{GravityModel, PlantParams};

    fn plant(f: impl FnOnce(&mut PlantParams)) -> AeroPendulum {
        let mut p = PlantParams { arm: MotorArm::CALIBRATED, ..PlantParams::default() };
        f(&mut p);
        let mut m = AeroPendulum::new(p);
        m.initialize().expect("initialise");
        m.start_exchange();
        m
    }

    /// Central differences of `derivatives` in each of the six knowns.
    fn finite_differences(m: &AeroPendulum) -> [[f64; 6]; 3] {
        let mut j = [[0.0; 6]; 3];
        for k in 0..6 {
            let h = 1e-6;
            let eval = |d: f64| {
                let mut p = m.clone();
                let mut z = p.state();
                match k {
                    0..=2 => z[k] += d,
                    3 => p.inputs.u += d,
                    4 => p.inputs.u_dist += d,
                    _ => p.inputs.tau_d += d,
                }
                p.set_state(z);
                p.derivatives()
            };
            let (a, b) = (eval(h), eval(-h));
            for i in 0..3 {
                j[i][k] = (a[i] - b[i]) / (2.0 * h);
            }
        }
        j
    }

    fn assert_close(a: [[f64; 6]; 3], b: [[f64; 6]; 3]) {
        for i in 0..3 {
            for k in 0..6 {
                let tol = 1e-6 * (1.0 + b[i][k].abs());
                assert!((a[i][k] - b[i][k]).abs() <= tol, "[{i}][{k}]: {} vs {}", a[i][k], b[i][k]);
            }
        }
    }

    #[test]
    fn the_jacobian_matches_finite_differences_in_every_mode() {
        // Linear; sin gravity at 60 deg; the dead zone outside and inside; sliding; stuck.
        let cases: Vec<AeroPendulum> = vec![
            plant(|_| {}),
            plant(|p| {
                p.gravity = GravityModel::Sin;
                p.theta_0 = 60f64.to_radians();
            }),
            {
                let mut m = plant(|p| p.v_db = 0.5);
                m.inputs.u = 3.0;
                m
            },
            {
                let mut m = plant(|p| p.v_db = 0.5);
                m.inputs.u = 0.2;
                m
            },
            plant(|p| {
                p.tau_c = 0.03;
                p.tau_s = 0.05;
                p.omega_0 = 0.4;
            }),
            plant(|p| {
                p.tau_c = 0.03;
                p.tau_s = 0.05;
            }),
        ];
        for m in &cases {
            assert_close(m.jacobian(), finite_differences(m));
        }
        assert_eq!(cases[5].mode(), FrictionMode::Stuck);
        assert_eq!(cases[4].mode(), FrictionMode::Forward);
    }

    #[test]
    fn a_sliding_arm_stops_at_the_crossing_and_sticks_or_turns() {
        let mut m = plant(|p| {
            p.tau_c = 0.03;
            p.tau_s = 0.05;
            p.omega_0 = 0.1;
        });
        assert!(m.event_indicators()[0] > 0.0);
        m.set_state([0.0, -1e-6, 0.0]);
        assert!(m.event_indicators()[0] < 0.0, "the stop is a sign change");
        assert_eq!(m.friction_event(), (true, false));
        assert_eq!((m.state()[1], m.mode()), (0.0, FrictionMode::Stuck));
        assert_eq!(m.derivatives()[1], 0.0);
        assert!(m.event_indicators()[1] < 0.0);
        // A current whose torque exceeds the breakaway: the indicator turns positive, it slides.
        m.set_state([0.0, 0.0, 1.0]);
        assert!(m.event_indicators()[1] > 0.0);
        assert_eq!(m.friction_event(), (false, false));
        assert_eq!(m.mode(), FrictionMode::Forward);
        assert!(m.derivatives()[1] > 0.0);
    }
}
