//! The AeroPendulumLoop FMU's variables: the one declaration behind its value references,
//! get/set dispatch and modelDescription.xml.

use super::{AeroPendulumLoop, LoopScenario, Preset, MAX_INSTANTS_PER_STEP};
use crate::controller::law::{AntiWindup, ControllerKind, RviForm};
use crate::controller::params::GainSource;
use crate::fmu::{self, Capabilities, FmuModel, ModelEnv, ModelError, ModelExchange, ModelInfo, ModelLog, Variable};
use crate::plant::params::{GravityModel, Integrator};
use crate::units::UNITS;
use crate::{enum_var, real_var};

static INFO: ModelInfo = ModelInfo {
    identifier: "AeroPendulumLoop",
    description: "The article's closed loop in one FMU: scenario signals, LQI / LQ-RVI controller and \
                  aero-pendulum stepped in-process in fmu-build run's Gauss-Seidel order (no delay from \
                  theta to u), with the metrics of Table 2 as outputs that hold their final values at \
                  the stop time.",
    interface_date: crate::project::INTERFACE_DATE,
    default_experiment: crate::project::DEFAULT_EXPERIMENT,
    units: UNITS,
    enumerations: &[
        LoopScenario::TYPE,
        ControllerKind::TYPE,
        RviForm::TYPE,
        AntiWindup::TYPE,
        Preset::TYPE,
        GainSource::TYPE,
        GravityModel::TYPE,
        Integrator::TYPE,
    ],
    documentation: include_str!("documentation.html"),
};

type L = AeroPendulumLoop;

/// An output of the loop as it stands (before initialisation: as it will start).
macro_rules! out {
    ($name:literal, $get:expr) => {
        Variable::real($name, |m: &L| m.view($get), None).output(&[])
    };
}

/// A controller output of the last tick.
macro_rules! tick {
    ($name:literal, $($field:ident).+ ; $deps:expr) => {
        out!($name, |l: &L| l.controller.with_output(|o| o.$($field).+)).initial_dependencies($deps)
    };
}

/// A metric, NaN while it is not defined (no event of its kind, or not settled yet).
macro_rules! metric {
    ($name:literal, $field:ident) => {
        out!($name, |l: &L| l.summary.$field.unwrap_or(f64::NAN))
    };
}

/// A parameter of the scenario (the signals' settings).
macro_rules! scenario_param {
    ($name:literal, $($field:tt)+) => {
        real_var!(L, $name, signals.scenario.$($field)+).parameter()
    };
}

/// The reference and the noise, through which the external inputs reach the tick at t0.
const EXT_REF: &[&str] = &["theta_ref_ext", "e_noise_ext"];
const EXT_REF_ONLY: &[&str] = &["theta_ref_ext"];

/// The variables, in value-reference order: a static, so a binary holds no heap state.
static VARS: &[Variable<AeroPendulumLoop>] = &[
    out!("theta_ref", |l: &L| l.sampled.theta_ref)
        .initial_dependencies(EXT_REF_ONLY)
        .unit_display("rad", "deg")
        .describe("Reference pitch angle, sampled at the controller's instants"),
    out!("theta", |l: &L| l.plant_shown().theta())
        .state_dependencies(&["theta"])
        .unit_display("rad", "deg")
        .describe("Arm pitch angle from the hanging vertical"),
    out!("thetadot", |l: &L| l.plant_shown().thetadot())
        .state_dependencies(&["thetadot"])
        .derivative("theta", &["thetadot"])
        .unit_display("rad/s", "deg/s")
        .describe("Arm pitch rate"),
    out!("thetaddot", |l: &L| l.plant_shown().thetaddot())
        .state_dependencies(&["theta", "thetadot", "I"])
        .derivative("thetadot", &["theta", "thetadot", "I"])
        .unit_display("rad/s2", "deg/s2")
        .describe("Arm pitch acceleration"),
    out!("I", |l: &L| l.plant_shown().current()).state_dependencies(&["I"]).unit("A").describe("Motor current"),
    tick!("u", u; EXT_REF).unit("V").describe("Motor voltage, saturated to +-12 V and held between the instants"),
    out!("u_dist", |l: &L| l.sampled.u_dist)
        .initial_dependencies(&["u_dist_ext"])
        .unit("V")
        .describe("Actuator disturbance on the plant (scenario D)"),
    out!("tau_d", |l: &L| l.sampled.tau_d)
        .initial_dependencies(&["tau_d_ext"])
        .unit("N.m")
        .describe("Disturbance torque on the arm (scenario E)"),
    out!("e_noise", |l: &L| l.sampled.e_noise)
        .initial_dependencies(&["e_noise_ext"])
        .unit_display("rad", "deg")
        .describe("Noise on the tracking error (scenario C)"),
    tick!("e", e; EXT_REF).unit_display("rad", "deg").describe("Tracking error e = theta_ref - theta + e_noise"),
    tick!("eps", state.eps; EXT_REF).unit_display("rad.s", "deg.s").describe("Error integral that enters u"),
    tick!("m", m; EXT_REF_ONLY).describe("Integral modulator m = sech(alpha edot^2) (1 for LQI)"),
    tick!("alpha", alpha; EXT_REF_ONLY).describe("Modulator gain alpha (Eq. 29)"),
    tick!("delta", delta; EXT_REF_ONLY).describe("Braking variance delta (Eq. 35)"),
    tick!("brk", brk; &[]).unit_display("rad/s2", "deg/s2").describe("Braking acceleration (Eq. 34; 0 for LQI)"),
    tick!("thref_dot", r_dot; EXT_REF_ONLY).unit_display("rad/s", "deg/s").describe("Reference rate in use"),
    tick!("thref_ddot", r_ddot; EXT_REF_ONLY)
        .unit_display("rad/s2", "deg/s2")
        .describe("Reference acceleration in use"),
    Variable::real("E_ss", |m: &L| m.view(|l| l.summary.e_ss), None)
        .output(&[])
        .unit("deg")
        .describe("RMS tracking error over the instants so far (Table 2; at the stop time the run's)"),
    metric!("OS", os).unit("deg").describe("Overshoot, the largest over the reference steps (NaN: no step)"),
    metric!("t_s", t_s).unit("s").describe("2 % settling time after the steps (NaN: not settled)"),
    Variable::real("U_ms", |m: &L| m.view(|l| l.summary.u_ms), None)
        .output(&[])
        .unit("V2")
        .describe("Mean squared control voltage over the instants so far"),
    metric!("M_p", m_p).unit("deg").describe("Peak deviation after the disturbances (NaN: no disturbance)"),
    metric!("t_rec", t_rec).unit("s").describe("2 % recovery time after the disturbances (NaN: none, or not back)"),
    real_var!(L, "theta_ref_ext", external.theta_ref)
        .input()
        .unit_display("rad", "deg")
        .describe("Reference used when scenario = external, sampled at the instants"),
    real_var!(L, "u_dist_ext", external.u_dist)
        .input()
        .unit("V")
        .describe("Actuator disturbance used when scenario = external"),
    real_var!(L, "tau_d_ext", external.tau_d)
        .input()
        .unit("N.m")
        .describe("Disturbance torque used when scenario = external"),
    real_var!(L, "e_noise_ext", external.e_noise)
        .input()
        .unit_display("rad", "deg")
        .describe("Noise on the tracking error used when scenario = external"),
    enum_var!(L, "scenario", LoopScenario, settings.scenario)
        .parameter()
        .describe("Which experiment (SPEC.md section 4), or external: the *_ext inputs"),
    enum_var!(L, "controller", ControllerKind, controller.params.law.kind)
        .parameter()
        .describe("Control law: lqi, lqrvi or lqi_aw (the LQI with anti-windup, not the article's)"),
    enum_var!(L, "rvi_form", RviForm, controller.params.law.form)
        .parameter()
        .describe("Reading of Eq. 37: recursive (as printed), output modulation or increment"),
    enum_var!(L, "preset", Preset, settings.preset)
        .parameter()
        .describe("Plant strength with its gains: calibrated, table1, or custom (Kt and k_* as given)"),
    enum_var!(L, "gain_source", GainSource, controller.params.gain_source)
        .parameter()
        .describe("Where K comes from: explicit gains (the preset's) or the Riccati design from Q and R"),
    real_var!(L, "Kt", settings.kt)
        .parameter()
        .unit("N.m/A")
        .greater_than(0.0)
        .describe("Plant torque constant under preset = custom"),
    real_var!(L, "k_th", settings.gains[0]).parameter().unit("V/rad").describe("Gain on theta under preset = custom"),
    real_var!(L, "k_thd", settings.gains[1])
        .parameter()
        .unit("V.s/rad")
        .describe("Gain on thetadot under preset = custom"),
    real_var!(L, "k_thdd", settings.gains[2])
        .parameter()
        .unit("V.s2/rad")
        .describe("Gain on thetaddot under preset = custom"),
    real_var!(L, "k_eps", settings.gains[3])
        .parameter()
        .unit("V/(rad.s)")
        .describe("Gain on the error integral under preset = custom"),
    real_var!(L, "q_th", controller.params.weights.q[0]).parameter().min(0.0).describe("Q weight of theta (riccati)"),
    real_var!(L, "q_thd", controller.params.weights.q[1]).parameter().min(0.0).describe("Q weight of thetadot"),
    real_var!(L, "q_thdd", controller.params.weights.q[2]).parameter().min(0.0).describe("Q weight of thetaddot"),
    real_var!(L, "q_eps", controller.params.weights.q[3])
        .parameter()
        .min(0.0)
        .describe("Q weight of the error integral"),
    real_var!(L, "R", controller.params.weights.r).parameter().min(0.0).describe("Input weight R (> 0, riccati)"),
    real_var!(L, "T", controller.params.law.t)
        .parameter()
        .unit("s")
        .greater_than(0.0)
        .describe("Sample period: the controller's instants, at which the loop samples"),
    real_var!(L, "J", plant.params.arm.j).parameter().unit("kg.m2").greater_than(0.0).describe("Arm inertia"),
    real_var!(L, "B", plant.params.arm.b).parameter().unit("N.m.s/rad").min(0.0).describe("Viscous friction"),
    real_var!(L, "K", plant.params.arm.k).parameter().unit("N.m/rad").min(0.0).describe("Restoring stiffness"),
    real_var!(L, "Rm", plant.params.arm.rm).parameter().unit("Ohm").greater_than(0.0).describe("Armature resistance"),
    real_var!(L, "Lm", plant.params.arm.lm).parameter().unit("H").greater_than(0.0).describe("Armature inductance"),
    real_var!(L, "theta_0", plant.params.theta_0).parameter().unit_display("rad", "deg").describe("Initial arm angle"),
    real_var!(L, "omega_0", plant.params.omega_0)
        .parameter()
        .unit_display("rad/s", "deg/s")
        .describe("Initial arm rate"),
    real_var!(L, "I_0", plant.params.i_0).parameter().unit("A").describe("Initial motor current"),
    enum_var!(L, "gravity", GravityModel, plant.params.gravity)
        .parameter()
        .describe("Gravity model: linear K theta or K sin(theta)"),
    real_var!(L, "tau_c", plant.params.tau_c).parameter().unit("N.m").min(0.0).describe("Coulomb friction (0 = off)"),
    real_var!(L, "tau_s", plant.params.tau_s).parameter().unit("N.m").min(0.0).describe("Stiction breakaway (0 = off)"),
    real_var!(L, "v_db", plant.params.v_db)
        .parameter()
        .unit("V")
        .min(0.0)
        .describe("Motor dead zone half-width (0 = off)"),
    enum_var!(L, "integrator", Integrator, plant.params.integrator).parameter().describe("How the plant is stepped"),
    real_var!(L, "rk4_max_substep", plant.params.rk4_max_substep)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Longest RK4 substep"),
    scenario_param!("step", step).unit_display("rad", "deg").describe("First reference step"),
    scenario_param!("step2", step2).unit_display("rad", "deg").describe("Second step of F"),
    scenario_param!("t_step2", t_step2).unit("s").describe("Time of F's second step"),
    scenario_param!("pulse", pulse).unit("V").describe("Amplitude of D's pulses"),
    scenario_param!("pulse_width", pulse_width).unit("s").min(0.0).describe("Width of D's pulses"),
    scenario_param!("t_pulse1", t_pulses[0]).unit("s").describe("Start of D's +pulse"),
    scenario_param!("t_pulse2", t_pulses[1]).unit("s").describe("Start of D's -pulse"),
    scenario_param!("m_p", m_p).unit("kg").min(0.0).describe("Mass added at the arm in B, payload of E"),
    scenario_param!("l_p", l_p).unit("m").min(0.0).describe("Lever arm of B's mass and E's payload"),
    scenario_param!("t_payload", t_payload).unit("s").describe("Start of E's payload torque"),
    real_var!(L, "prefilter_tau", signals.prefilter_tau)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Reference prefilter time constant (0 = raw steps)"),
    Variable::real("gain_th", |m: &L| m.view(|l| l.controller.gains()[0]), None)
        .calculated_parameter()
        .unit("V/rad")
        .describe("Gain on theta in use"),
    Variable::real("gain_thd", |m: &L| m.view(|l| l.controller.gains()[1]), None)
        .calculated_parameter()
        .unit("V.s/rad")
        .describe("Gain on thetadot in use"),
    Variable::real("gain_thdd", |m: &L| m.view(|l| l.controller.gains()[2]), None)
        .calculated_parameter()
        .unit("V.s2/rad")
        .describe("Gain on thetaddot in use"),
    Variable::real("gain_eps", |m: &L| m.view(|l| l.controller.gains()[3]), None)
        .calculated_parameter()
        .unit("V/(rad.s)")
        .describe("Gain on the error integral in use"),
    Variable::real("der(I)", |m: &L| m.plant_shown().derivatives()[2], None)
        .derivative("I", &["I"])
        .unit("A/s")
        .describe("Rate of change of the motor current (Model Exchange's third state derivative)"),
    // Appended last, so that every other value reference and index stays what it was.
    enum_var!(L, "anti_windup", AntiWindup, controller.params.law.anti_windup)
        .parameter()
        .describe("Anti-windup of controller = lqi_aw: clamping (conditional integration) or back_calculation"),
    real_var!(L, "t_track", controller.params.law.t_track)
        .parameter()
        .unit("s")
        .greater_than(0.0)
        .describe("Tracking time of the back-calculation anti-windup"),
];

/// The continuous states under Model Exchange, in the order of x: the plant's.
const STATES: [&str; 3] = ["theta", "thetadot", "I"];

impl FmuModel for AeroPendulumLoop {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        VARS
    }

    fn new(_env: &ModelEnv) -> Self {
        AeroPendulumLoop::default()
    }

    fn set_start_time(&mut self, start_time: f64) {
        self.start_time = start_time;
    }

    fn initialize(&mut self, start_time: f64, log: &mut ModelLog) -> Result<(), ModelError> {
        AeroPendulumLoop::initialize(self, start_time).map_err(ModelError::error)?;
        log.event(format!(
            "AeroPendulumLoop: scenario {}, {} ({}), preset {}, K = {:?}, sampling every {} s",
            self.settings.scenario.name(),
            self.controller.params.law.kind.name(),
            self.controller.params.law.form.name(),
            self.settings.preset.name(),
            self.controller.gains(),
            self.controller.params.law.t
        ));
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        // A step of millions of instants (a tiny T, a huge h) would stall the master.
        let instants = h / self.controller.params.law.t;
        if instants.is_nan() || instants > MAX_INSTANTS_PER_STEP {
            return Err(ModelError::error(format!(
                "a step of {h} s spans {instants:.3e} sample instants of T = {} s (limit {MAX_INSTANTS_PER_STEP:e}): \
                 take shorter steps or a longer T",
                self.controller.params.law.t
            )));
        }
        self.advance_to(t + h).map_err(ModelError::error)
    }

    fn capabilities() -> Capabilities<Self> {
        Capabilities::co_simulation().with_model_exchange().with_state()
    }
}

/// The plant's states are the continuous states; the sample instants are time events.
impl ModelExchange for AeroPendulumLoop {
    fn continuous_states() -> &'static [&'static str] {
        &STATES
    }

    fn number_of_event_indicators() -> usize {
        crate::plant::exchange::EVENT_INDICATORS
    }

    fn start_model_exchange(&mut self) {
        self.start_exchange();
    }

    fn set_time(&mut self, t: f64) {
        self.set_exchange_time(t);
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.plant_shown().state());
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        if let Some(p) = self.exchange_plant() {
            p.set_state([x[0], x[1], x[2]]);
        }
    }

    fn get_derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(&self.plant_shown().derivatives());
    }

    fn get_event_indicators(&self, z: &mut [f64]) {
        z.copy_from_slice(&self.plant_shown().event_indicators());
    }

    fn get_nominals(&self, nominals: &mut [f64]) {
        nominals.fill(1.0);
    }

    fn event_update(&mut self, _log: &mut ModelLog) -> Result<fmu::EventUpdate, ModelError> {
        self.exchange_event().map_err(ModelError::error)
    }
}

crate::serde_fmu_state!(AeroPendulumLoop);
