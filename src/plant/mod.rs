//! The aero-pendulum plant (SPEC.md section 2), free of any FMI type.

pub mod dynamics;
pub mod exchange;
mod fmu;
pub mod params;
pub mod zoh;

use serde::{Deserialize, Serialize};

use dynamics::{substeps, Coefficients};
use params::PlantParams;
use zoh::Zoh;

/// Most RK4 substeps one step may take: more would stall the master (a tiny
/// rk4_max_substep with a long step), so it is an error instead.
pub const MAX_SUBSTEPS: f64 = 1e6;

/// The plant's inputs, held over each step.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// Motor voltage from the controller, V.
    pub u: f64,
    /// Actuator disturbance added after the controller's saturation (scenario D), V.
    pub u_dist: f64,
    /// Disturbance torque on the arm (scenario E), N m.
    pub tau_d: f64,
}

/// The aero-pendulum: parameters, inputs and the state z = [theta, omega, I].
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct AeroPendulum {
    /// Parameters.
    pub params: PlantParams,
    /// Inputs.
    pub inputs: PlantInputs,
    z: [f64; 3],
    initialized: bool,
    /// Discretisation for the last step size, keyed by its bits; derived, so not saved.
    #[serde(skip)]
    zoh: Option<(u64, Zoh)>,
    /// The coefficients of the equations of motion, fixed once initialised (parameters
    /// cannot change after initialisation); derived, so not saved.
    #[serde(skip)]
    coefficients: Option<Coefficients>,
    /// Run by a master that integrates (Model Exchange): the friction mode is frozen.
    exchange: bool,
    /// The friction mode under Model Exchange (changed only at events).
    friction_mode: exchange::FrictionMode,
}

impl AeroPendulum {
    /// A plant with the given parameters, not yet initialised.
    pub fn new(params: PlantParams) -> Self {
        AeroPendulum { params, ..Default::default() }
    }

    /// Checks the parameters and sets the initial state from theta_0, omega_0, I_0.
    pub fn initialize(&mut self) -> Result<(), String> {
        self.params.validate()?;
        self.z = self.initial_state();
        self.zoh = None;
        self.coefficients = Some(self.params.coefficients());
        self.initialized = true;
        Ok(())
    }

    fn initial_state(&self) -> [f64; 3] {
        [self.params.theta_0, self.params.omega_0, self.params.i_0]
    }

    /// The state [theta, omega, I]; before initialisation, the initial state.
    pub fn state(&self) -> [f64; 3] {
        if self.initialized {
            self.z
        } else {
            self.initial_state()
        }
    }

    /// Overwrites the state (for tests and for starting from a measured state).
    pub fn set_state(&mut self, z: [f64; 3]) {
        self.z = z;
    }

    /// Coefficients of the equations of motion.
    pub fn coefficients(&self) -> Coefficients {
        self.coefficients.unwrap_or_else(|| self.params.coefficients())
    }

    /// Arm angle, rad.
    pub fn theta(&self) -> f64 {
        self.state()[0]
    }

    /// Arm rate, rad/s.
    pub fn thetadot(&self) -> f64 {
        self.state()[1]
    }

    /// Arm acceleration at the current state and inputs, rad/s^2 (depends on tau_d).
    pub fn thetaddot(&self) -> f64 {
        if self.exchange {
            return self.exchange_acceleration();
        }
        self.coefficients().acceleration(&self.state(), self.inputs.tau_d)
    }

    /// Motor current, A.
    pub fn current(&self) -> f64 {
        self.state()[2]
    }

    /// Advances the state over `h` with the inputs held: the exact ZOH when linear, RK4
    /// otherwise. A state that stops being finite is an error.
    pub fn step(&mut self, h: f64) -> Result<(), String> {
        let c = self.coefficients();
        let v = self.inputs.u + self.inputs.u_dist;
        let tau_d = self.inputs.tau_d;
        if self.params.uses_zoh() {
            let key = h.to_bits();
            if self.zoh.as_ref().is_none_or(|(k, _)| *k != key) {
                self.zoh = Some((key, Zoh::new(&c, h)?));
            }
            if let Some((_, zoh)) = &self.zoh {
                zoh.step(&mut self.z, v, tau_d);
            }
        } else {
            let ratio = h / self.params.rk4_max_substep;
            if ratio.is_nan() || ratio > MAX_SUBSTEPS {
                return Err(format!(
                    "a step of {h} s needs {ratio:.3e} RK4 substeps of at most rk4_max_substep = {} s \
                     (limit {MAX_SUBSTEPS:e}): take shorter steps or raise rk4_max_substep",
                    self.params.rk4_max_substep
                ));
            }
            c.rk4(&mut self.z, v, tau_d, h, substeps(h, self.params.rk4_max_substep));
        }
        if self.z.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(format!("the plant state diverged to {:?}; check the parameters", self.z))
        }
    }
}
