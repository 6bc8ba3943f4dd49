//! Parameters of the aero-pendulum (SPEC.md section 2), Table 1 by default.

use serde::{Deserialize, Serialize};

use crate::arm::MotorArm;

/// Standard gravity, m/s^2 (declared with the arm parameters, which scenario B also uses).
pub use crate::arm::GRAVITY;

crate::fmi_enum! {
    /// How gravity acts on the arm.
    pub enum GravityModel: "GravityModel" {
        /// K theta: the linear model of Eq. 10.
        #[default]
        Linear = "linear": "K theta (Eq. 10)",
        /// K sin(theta): the physical restoring torque, theta from the hanging vertical.
        Sin = "sin": "K sin(theta), theta from the hanging vertical",
    }
}

crate::fmi_enum! {
    /// How the state is advanced over a step.
    pub enum Integrator: "Integrator" {
        /// Exact zero-order hold when every nonlinear option is off, RK4 otherwise.
        #[default]
        Auto = "auto": "exact ZOH when linear, RK4 otherwise",
        /// Exact zero-order hold (only for the linear model).
        Zoh = "zoh": "exact zero-order hold (linear model only)",
        /// Classical RK4 with substeps no longer than `rk4_max_substep`.
        Rk4 = "rk4": "classical RK4 with bounded substeps",
    }
}

/// Every parameter of the plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// The motor-arm parameters of Eq. 10 (Table 1 by default).
    pub arm: MotorArm,
    /// Initial angle, rad.
    pub theta_0: f64,
    /// Initial rate, rad/s.
    pub omega_0: f64,
    /// Initial current, A.
    pub i_0: f64,
    /// Added point mass (scenario B), kg.
    pub m_p: f64,
    /// Lever arm of the added mass, m.
    pub l_p: f64,
    /// Gravity model.
    pub gravity: GravityModel,
    /// Coulomb friction torque, N m.
    pub tau_c: f64,
    /// Stiction (breakaway) torque, N m.
    pub tau_s: f64,
    /// Motor dead zone, V.
    pub v_db: f64,
    /// Integration method.
    pub integrator: Integrator,
    /// Longest RK4 substep, s.
    pub rk4_max_substep: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            arm: MotorArm::TABLE1,
            theta_0: 0.0,
            omega_0: 0.0,
            i_0: 0.0,
            m_p: 0.0,
            l_p: 0.10,
            gravity: GravityModel::Linear,
            tau_c: 0.0,
            tau_s: 0.0,
            v_db: 0.0,
            integrator: Integrator::Auto,
            rk4_max_substep: 0.0002,
        }
    }
}

impl PlantParams {
    /// Whether every nonlinear option is off (then the exact ZOH applies).
    pub fn is_linear(&self) -> bool {
        self.gravity == GravityModel::Linear && self.tau_c == 0.0 && self.tau_s == 0.0 && self.v_db == 0.0
    }

    /// Whether the state is advanced by the exact zero-order hold.
    pub fn uses_zoh(&self) -> bool {
        match self.integrator {
            Integrator::Auto => self.is_linear(),
            Integrator::Zoh => true,
            Integrator::Rk4 => false,
        }
    }

    /// Checks what the declared bounds cannot: strict positivity and consistent options.
    /// The error names the parameter.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("Kt", self.arm.kt),
            ("J", self.arm.j),
            ("Lm", self.arm.lm),
            ("Rm", self.arm.rm),
            ("rk4_max_substep", self.rk4_max_substep),
        ];
        for (name, v) in positive {
            if v.is_nan() || v <= 0.0 {
                return Err(format!("parameter {name} = {v} must be > 0"));
            }
        }
        if self.integrator == Integrator::Zoh && !self.is_linear() {
            return Err("parameter integrator = zoh needs the linear model: gravity = linear and \
                 tau_c = tau_s = v_db = 0"
                .into());
        }
        Ok(())
    }

    /// The coefficients of the equations of motion, with the added mass folded in.
    pub fn coefficients(&self) -> super::dynamics::Coefficients {
        super::dynamics::Coefficients {
            arm: MotorArm {
                j: self.arm.j + self.m_p * self.l_p * self.l_p,
                k: self.arm.k + self.m_p * GRAVITY * self.l_p,
                ..self.arm
            },
            sin_gravity: self.gravity == GravityModel::Sin,
            tau_c: self.tau_c,
            tau_s: self.tau_s,
            v_db: self.v_db,
        }
    }
}
