//! Equations of motion of the aero-pendulum in physical coordinates z = [theta, omega, I]
//! (SPEC.md section 2), and classical RK4 over them.

use crate::arm::MotorArm;

/// Coefficients of J omega' = Kt I - B omega - K g(theta) - tau_f + tau_d, Lm I' = V - Rm I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// The motor and arm, with J and K including any added mass.
    pub arm: MotorArm,
    /// K sin(theta) instead of K theta.
    pub sin_gravity: bool,
    /// Coulomb friction, N m.
    pub tau_c: f64,
    /// Stiction, N m.
    pub tau_s: f64,
    /// Dead zone, V.
    pub v_db: f64,
}

/// sin, out of line: LLVM treats the sin intrinsic as free of side effects and computed it
/// on every linear step too (hoisted out of the branch; 4 % of a step in callgrind).
#[inline(never)]
fn sin(x: f64) -> f64 {
    x.sin()
}

impl Coefficients {
    /// The voltage that reaches the winding after the dead zone.
    pub fn effective_voltage(&self, v: f64) -> f64 {
        if self.v_db == 0.0 {
            v
        } else if v.abs() > self.v_db {
            v - v.signum() * self.v_db
        } else {
            0.0
        }
    }

    /// Every torque on the arm except friction, N m.
    pub fn drive_torque(&self, z: &[f64; 3], tau_d: f64) -> f64 {
        let g = if self.sin_gravity { sin(z[0]) } else { z[0] };
        let a = &self.arm;
        a.kt * z[2] - a.b * z[1] - a.k * g + tau_d
    }

    /// Coulomb friction with Karnopp stiction: at rest the arm stays stuck while the drive
    /// torque is within the breakaway torque.
    pub fn friction(&self, omega: f64, drive: f64) -> f64 {
        if omega != 0.0 {
            self.tau_c * omega.signum()
        } else if drive.abs() <= self.tau_s {
            drive
        } else {
            self.tau_c * drive.signum()
        }
    }

    /// Angular acceleration, rad/s^2.
    pub fn acceleration(&self, z: &[f64; 3], tau_d: f64) -> f64 {
        let drive = self.drive_torque(z, tau_d);
        (drive - self.friction(z[1], drive)) / self.arm.j
    }

    /// dz/dt for voltage `v` and disturbance torque `tau_d`.
    pub fn derivative(&self, z: &[f64; 3], v: f64, tau_d: f64) -> [f64; 3] {
        [z[1], self.acceleration(z, tau_d), (self.effective_voltage(v) - self.arm.rm * z[2]) / self.arm.lm]
    }

    /// Whether a friction torque acts, so that a sign change of omega means a stop.
    pub fn has_friction(&self) -> bool {
        self.tau_c > 0.0 || self.tau_s > 0.0
    }

    /// Advances `z` over `h` with `v` and `tau_d` held: classical RK4 with `n` equal
    /// substeps. With friction, a sign change of omega within a substep clamps omega to 0
    /// so that the stiction test of the next substep decides whether the arm stays stuck.
    pub fn rk4(&self, z: &mut [f64; 3], v: f64, tau_d: f64, h: f64, n: u32) {
        let dt = h / f64::from(n);
        for _ in 0..n {
            let omega_before = z[1];
            let k1 = self.derivative(z, v, tau_d);
            let k2 = self.derivative(&add(z, dt / 2.0, &k1), v, tau_d);
            let k3 = self.derivative(&add(z, dt / 2.0, &k2), v, tau_d);
            let k4 = self.derivative(&add(z, dt, &k3), v, tau_d);
            for i in 0..3 {
                z[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if self.has_friction() && omega_before != 0.0 && z[1].signum() != omega_before.signum() {
                z[1] = 0.0;
            }
        }
    }
}

fn add(z: &[f64; 3], s: f64, d: &[f64; 3]) -> [f64; 3] {
    [z[0] + s * d[0], z[1] + s * d[1], z[2] + s * d[2]]
}

/// The number of RK4 substeps for a step `h` with substeps at most `max_substep`; a ratio
/// within float noise of an integer is not rounded up (0.002 / 0.0002 gives 10, not 11).
pub fn substeps(h: f64, max_substep: f64) -> u32 {
    let ratio = h / max_substep;
    let n = (ratio - 1e-9 * ratio.max(1.0)).ceil();
    n.clamp(1.0, u32::MAX as f64) as u32
}
