//! The AeroPendulum FMU's variables: the one declaration behind its value references,
//! get/set dispatch and modelDescription.xml.

use super::params::{GravityModel, Integrator};
use super::AeroPendulum;
use crate::fmu::{
    self, Capabilities, ExactJacobian, FmuModel, ModelEnv, ModelError, ModelExchange, ModelInfo, ModelLog, Variable,
};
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
        .state_dependencies(&["theta"])
        .unit_display("rad", "deg")
        .describe("Arm pitch angle from the hanging vertical"),
    Variable::real("thetadot", |m: &P| m.thetadot(), None)
        .output(&[])
        .state_dependencies(&["thetadot"])
        .derivative("theta", &["thetadot"])
        .unit_display("rad/s", "deg/s")
        .describe("Arm pitch rate"),
    Variable::real("thetaddot", |m: &P| m.thetaddot(), None)
        .output(&["tau_d"])
        .state_dependencies(&["theta", "thetadot", "I"])
        .derivative("thetadot", &["theta", "thetadot", "I", "tau_d"])
        .unit_display("rad/s2", "deg/s2")
        .describe("Arm pitch acceleration (depends directly on tau_d)"),
    Variable::real("I", |m: &P| m.current(), None)
        .output(&[])
        .state_dependencies(&["I"])
        .unit("A")
        .describe("Motor current"),
    real_var!(P, "Kt", params.arm.kt)
        .parameter()
        .unit("N.m/A")
        .greater_than(0.0)
        .describe("Motor torque constant (Table 1: 0.029; calibrated preset: 0.20706)"),
    real_var!(P, "J", params.arm.j).parameter().unit("kg.m2").greater_than(0.0).describe("Arm inertia"),
    real_var!(P, "B", params.arm.b).parameter().unit("N.m.s/rad").min(0.0).describe("Viscous friction coefficient"),
    real_var!(P, "K", params.arm.k).parameter().unit("N.m/rad").min(0.0).describe("Restoring (gravity) stiffness"),
    real_var!(P, "Rm", params.arm.rm).parameter().unit("Ohm").greater_than(0.0).describe("Armature resistance"),
    real_var!(P, "Lm", params.arm.lm).parameter().unit("H").greater_than(0.0).describe("Armature inductance"),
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
        .greater_than(0.0)
        .describe("Longest RK4 substep (T/10 by default)"),
    // Appended last so that every other value reference stays what it was.
    Variable::real("der(I)", |m: &P| m.derivatives()[2], None)
        .derivative("I", &["I", "u", "u_dist"])
        .unit("A/s")
        .describe("Rate of change of the motor current (Model Exchange's third state derivative)"),
];

/// The continuous states under Model Exchange, in the order of x.
const STATES: [&str; 3] = ["theta", "thetadot", "I"];
/// Value references by name, resolved when the crate compiles (a misspelt name fails the build).
mod vr {
    use super::VARS;
    use crate::fmu::variables::vr_of;
    pub const THETA: usize = vr_of(VARS, "theta");
    pub const THETADOT: usize = vr_of(VARS, "thetadot");
    pub const THETADDOT: usize = vr_of(VARS, "thetaddot");
    pub const I: usize = vr_of(VARS, "I");
    pub const DER_I: usize = vr_of(VARS, "der(I)");
    pub const U: usize = vr_of(VARS, "u");
    pub const U_DIST: usize = vr_of(VARS, "u_dist");
    pub const TAU_D: usize = vr_of(VARS, "tau_d");
}
/// The knowns of the Jacobian (exchange::jacobian's columns), by value reference.
const KNOWNS: [usize; 6] = [vr::THETA, vr::THETADOT, vr::I, vr::U, vr::U_DIST, vr::TAU_D];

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

    // Inlined into the FMU's fmi2DoStep: its result then stays in registers (returned through
    // memory, it cost about 4 ns a step, docs/book/src/benchmarks.md).
    #[inline]
    fn do_step(&mut self, _t: f64, h: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        self.step(h).map_err(ModelError::error)
    }

    fn capabilities() -> Capabilities<Self> {
        Capabilities::co_simulation().with_jacobian().with_state()
    }
}

impl ModelExchange for AeroPendulum {
    fn continuous_states() -> &'static [&'static str] {
        &STATES
    }

    fn number_of_event_indicators() -> usize {
        super::exchange::EVENT_INDICATORS
    }

    fn start_model_exchange(&mut self) {
        self.start_exchange();
    }

    /// The plant's derivatives do not depend on time (the inputs are held by the master).
    fn set_time(&mut self, _t: f64) {}

    fn get_nominals(&self, nominals: &mut [f64]) {
        nominals.fill(1.0);
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.state());
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.set_state([x[0], x[1], x[2]]);
    }

    fn get_derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(&self.derivatives());
    }

    fn get_event_indicators(&self, z: &mut [f64]) {
        z.copy_from_slice(&self.event_indicators());
    }

    fn event_update(&mut self, log: &mut ModelLog) -> Result<fmu::EventUpdate, ModelError> {
        let before = self.friction_mode_name();
        let (changed, again) = self.friction_event();
        let after = self.friction_mode_name();
        if before != after {
            log.event(format!("friction mode {before} -> {after}"));
        }
        Ok(fmu::EventUpdate {
            new_discrete_states_needed: again,
            values_of_continuous_states_changed: changed,
            ..Default::default()
        })
    }
}

impl ExactJacobian for AeroPendulum {
    /// Outputs and state derivatives against states and inputs: the rows of the Jacobian
    /// (theta and I are states: their rows are unit vectors).
    fn partial_derivative(&self, unknown: usize, known: usize) -> Option<f64> {
        let k = KNOWNS.iter().position(|&n| n == known)?;
        let row = |i: usize| Some(self.jacobian()[i][k]);
        let unit = |state: usize| Some(if k == state { 1.0 } else { 0.0 });
        match unknown {
            vr::THETA => unit(0),
            vr::THETADOT => row(0),
            vr::THETADDOT => row(1),
            vr::I => unit(2),
            vr::DER_I => row(2),
            _ => None,
        }
    }
}

crate::serde_fmu_state!(AeroPendulum);
