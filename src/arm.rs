//! The motor-arm parameters of Eq. 10 (SPEC.md section 2), declared once: what the plant
//! simulates and what the controller's Riccati design assumes.

use serde::{Deserialize, Serialize};

/// Standard gravity, m/s^2: the added mass's stiffness m g l (plant) and torque (scenario B).
pub const GRAVITY: f64 = 9.81;

/// Torque constant, inertia, friction, stiffness and the motor's armature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorArm {
    /// Motor torque constant Kt, N m/A.
    pub kt: f64,
    /// Arm inertia J, kg m^2.
    pub j: f64,
    /// Viscous friction B, N m s/rad.
    pub b: f64,
    /// Restoring (gravity) stiffness K, N m/rad.
    pub k: f64,
    /// Armature resistance Rm, ohm.
    pub rm: f64,
    /// Armature inductance Lm, H.
    pub lm: f64,
}

impl MotorArm {
    /// Table 1 of the article.
    pub const TABLE1: MotorArm = MotorArm { kt: 0.029, j: 0.058, b: 0.041, k: 0.320, rm: 3.0, lm: 0.06 };

    /// The calibrated preset (SPEC.md section 2): Kt = 7.14 x 0.029, as the golden files
    /// write it, the rest Table 1.
    pub const CALIBRATED: MotorArm = MotorArm { kt: 0.20706, ..MotorArm::TABLE1 };
}

impl Default for MotorArm {
    fn default() -> Self {
        MotorArm::TABLE1
    }
}
