//! The AeroPendulum FMU's variables: the one declaration behind its value references,
//! get/set dispatch and modelDescription.xml.

use super::params::{GravityModel, Integrator};
use super::AeroPendulum;
use crate::fmi2::{FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Variable};
use crate::units::UNITS;
use crate::{enum_var, real_var};

static INFO: ModelInfo = ModelInfo {
    identifier: "AeroPendulum",
    description: "VTOL aero-pendulum pitch plant (DC motor and arm, Eq. 10 of the article) with \
                  optional sin gravity, Coulomb friction, stiction, motor dead zone, added mass \
                  and disturbance inputs. Exact zero-order hold when linear, RK4 otherwise.",
    interface_date: crate::project::INTERFACE_DATE,
    default_experiment: crate::project::DEFAULT_EXPERIMENT,
    units: UNITS,
    enumerations: &[GravityModel::TYPE, Integrator::TYPE],
    can_get_and_set_state: true,
    documentation: include_str!("documentation.html"),
};

type P = AeroPendulum;

/// The variables, in value-reference order: a static, so a binary holds no heap state.
static VARS: &[Variable<AeroPendulum>] = &[
    real_var!(P, "u", inputs.u).input().unit("V").describe("Motor voltage command from the controller"),
    real_var!(P, "u_dist", inputs.u_dist)
        .input()
        .unit("V")
        .describe("Actuator disturbance added to u after the controller's saturation (scenario D)"),
    real_var!(P, "tau_d", inputs.tau_d).input().unit("N.m").describe("Disturbance torque on the arm (scenario E)"),
    Variable::real("theta", |m: &P| m.theta(), None)
        .output(&[])
        .unit_display("rad", "deg")
        .describe("Arm pitch angle from the hanging vertical"),
    Variable::real("thetadot", |m: &P| m.thetadot(), None)
        .output(&[])
        .unit_display("rad/s", "deg/s")
        .describe("Arm pitch rate"),
    Variable::real("thetaddot", |m: &P| m.thetaddot(), None)
        .output(&["tau_d"])
        .unit_display("rad/s2", "deg/s2")
        .describe("Arm pitch acceleration (depends directly on tau_d)"),
    Variable::real("I", |m: &P| m.current(), None).output(&[]).unit("A").describe("Motor current"),
    real_var!(P, "Kt", params.arm.kt)
        .parameter()
        .unit("N.m/A")
        .describe("Motor torque constant (Table 1: 0.029; calibrated preset: 0.20706)"),
    real_var!(P, "J", params.arm.j).parameter().unit("kg.m2").min(0.0).describe("Arm inertia"),
    real_var!(P, "B", params.arm.b).parameter().unit("N.m.s/rad").min(0.0).describe("Viscous friction coefficient"),
    real_var!(P, "K", params.arm.k).parameter().unit("N.m/rad").min(0.0).describe("Restoring (gravity) stiffness"),
    real_var!(P, "Rm", params.arm.rm).parameter().unit("Ohm").min(0.0).describe("Armature resistance"),
    real_var!(P, "Lm", params.arm.lm).parameter().unit("H").min(0.0).describe("Armature inductance"),
    real_var!(P, "theta_0", params.theta_0).parameter().unit_display("rad", "deg").describe("Initial arm angle"),
    real_var!(P, "omega_0", params.omega_0).parameter().unit_display("rad/s", "deg/s").describe("Initial arm rate"),
    real_var!(P, "I_0", params.i_0).parameter().unit("A").describe("Initial motor current"),
    real_var!(P, "m_p", params.m_p).parameter().unit("kg").min(0.0).describe("Added point mass (scenario B)"),
    real_var!(P, "l_p", params.l_p).parameter().unit("m").min(0.0).describe("Lever arm of the added mass"),
    enum_var!(P, "gravity", GravityModel, params.gravity)
        .parameter()
        .describe("Gravity model: linear K theta or K sin(theta)"),
    real_var!(P, "tau_c", params.tau_c).parameter().unit("N.m").min(0.0).describe("Coulomb friction torque (0 = off)"),
    real_var!(P, "tau_s", params.tau_s)
        .parameter()
        .unit("N.m")
        .min(0.0)
        .describe("Stiction breakaway torque, Karnopp model (0 = off)"),
    real_var!(P, "v_db", params.v_db).parameter().unit("V").min(0.0).describe("Motor dead zone half-width (0 = off)"),
    enum_var!(P, "integrator", Integrator, params.integrator).parameter().describe("How a step is integrated"),
    real_var!(P, "rk4_max_substep", params.rk4_max_substep)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Longest RK4 substep (T/10 by default)"),
];

impl FmuModel for AeroPendulum {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        VARS
    }

    fn new(_env: &ModelEnv) -> Self {
        AeroPendulum::default()
    }

    fn initialize(&mut self, _start_time: f64, log: &mut ModelLog) -> Result<(), ModelError> {
        AeroPendulum::initialize(self).map_err(ModelError::error)?;
        let how = if self.params.uses_zoh() { "exact zero-order hold" } else { "RK4" };
        log.event(format!("AeroPendulum initialised, integrating with {how}"));
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        self.step(h).map_err(ModelError::error)
    }

    crate::serde_fmu_state!();
}
