//! The LqRviController FMU's variables: the one declaration behind its value references,
//! get/set dispatch and modelDescription.xml.

use super::law::{AntiWindup, ControllerKind, RviForm};
use super::params::{GainSource, MeasuredDerivative, ReferenceDerivative};
use super::LqRviController;
use crate::fmu::{FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Variable};
use crate::units::UNITS;
use crate::{enum_var, real_var};

static INFO: ModelInfo = ModelInfo {
    identifier: "LqRviController",
    description: "LQI and LQ-RVI pitch trackers of the VTOL aero-pendulum article (Eq. 18-37), and an \
                  LQI with anti-windup as their rival (not the article's), sampled at T with a \
                  zero-order-held, saturated output. Gains from the continuous Riccati equation \
                  of the augmented model or given explicitly.",
    interface_date: crate::project::INTERFACE_DATE,
    default_experiment: crate::project::DEFAULT_EXPERIMENT,
    units: UNITS,
    enumerations: &[
        ControllerKind::TYPE,
        RviForm::TYPE,
        GainSource::TYPE,
        AntiWindup::TYPE,
        MeasuredDerivative::TYPE,
        ReferenceDerivative::TYPE,
    ],
    documentation: include_str!("documentation.html"),
};

/// An input, used by the next tick.
macro_rules! input {
    ($name:literal, $field:ident) => {
        $crate::real_var!(C, $name, inputs.$field).input()
    };
}

/// An output of the last committed tick: it changes only in fmi2DoStep (and, before
/// initialisation ends, with the inputs), so after initialisation it depends on no input
/// at the same communication point (SPEC.md section 6).
macro_rules! tick_output {
    ($name:literal, $($field:ident).+ ; $deps:expr) => {
        Variable::real($name, |m: &C| m.with_output(|o| o.$($field).+), None).output(&[]).initial_dependencies($deps)
    };
}

type C = LqRviController;

/// Most sample ticks one communication step may run.
const MAX_TICKS_PER_STEP: f64 = 1e6;

const ALL_INPUTS: &[&str] =
    &["theta_ref", "theta", "thetadot", "thetaddot", "e_noise", "theta_ref_dot", "theta_ref_ddot"];
const REF_RATE: &[&str] = &["theta_ref", "theta_ref_dot"];
/// The reference acceleration alone: from theta_ref (differences) or its own input.
const REF_ACC_ONLY: &[&str] = &["theta_ref", "theta_ref_ddot"];

/// The variables, in value-reference order: a static, so a binary holds no heap state.
static VARS: &[Variable<LqRviController>] = &[
    input!("theta_ref", theta_ref).unit_display("rad", "deg").describe("Reference pitch angle"),
    input!("theta", theta).unit_display("rad", "deg").describe("Measured pitch angle"),
    input!("thetadot", thetadot)
        .unit_display("rad/s", "deg/s")
        .describe("Measured pitch rate (used when derivative_source = inputs)"),
    input!("thetaddot", thetaddot)
        .unit_display("rad/s2", "deg/s2")
        .describe("Measured pitch acceleration (used when derivative_source = inputs)"),
    input!("e_noise", e_noise).unit_display("rad", "deg").describe("Noise added to the tracking error (scenario C)"),
    input!("theta_ref_dot", theta_ref_dot)
        .unit_display("rad/s", "deg/s")
        .describe("Reference rate (used when reference_derivative = inputs)"),
    input!("theta_ref_ddot", theta_ref_ddot)
        .unit_display("rad/s2", "deg/s2")
        .describe("Reference acceleration (used when reference_derivative = inputs)"),
    tick_output!("u", u; ALL_INPUTS).unit("V").describe("Motor voltage, saturated to +-u_max and held between samples"),
    tick_output!("u_raw", u_raw; ALL_INPUTS).unit("V").describe("Motor voltage before saturation"),
    tick_output!("e", e; &["theta_ref", "theta", "e_noise"])
        .unit_display("rad", "deg")
        .describe("Tracking error e = theta_ref - theta + e_noise"),
    // The anti-windup's guard reads v, so with controller = lqi_aw eps moves with every input.
    tick_output!("eps", state.eps; ALL_INPUTS)
        .unit_display("rad.s", "deg.s")
        .describe("Error integral that enters u"),
    tick_output!("m", m; &["theta_ref", "theta", "thetadot", "theta_ref_dot"])
        .describe("Integral modulator m = sech(alpha edot^2) (1 for LQI)"),
    tick_output!("alpha", alpha; REF_RATE).describe("Modulator gain alpha (Eq. 29)"),
    tick_output!("delta", delta; REF_ACC_ONLY).describe("Braking variance delta (Eq. 35)"),
    // At t0 the derivatives of theta_ref start from rest, so its rate and acceleration have
    // the same sign and the brake is off: only the derivative inputs can move it there.
    tick_output!("brk", brk; &["theta_ref_dot", "theta_ref_ddot"])
        .unit_display("rad/s2", "deg/s2")
        .describe("Braking acceleration (Eq. 34; 0 for LQI)"),
    tick_output!("thref_dot", r_dot; REF_RATE).unit_display("rad/s", "deg/s").describe("Reference rate in use"),
    tick_output!("thref_ddot", r_ddot; REF_ACC_ONLY)
        .unit_display("rad/s2", "deg/s2")
        .describe("Reference acceleration in use"),
    enum_var!(C, "controller", ControllerKind, params.law.kind).parameter().describe("Control law: lqi, lqrvi or lqi_aw (the LQI with anti-windup, not the article's)"),
    enum_var!(C, "rvi_form", RviForm, params.law.form)
        .parameter()
        .describe("Reading of Eq. 37: recursive (as printed), output modulation or increment"),
    enum_var!(C, "gain_source", GainSource, params.gain_source)
        .parameter()
        .describe("Where K comes from: riccati design or explicit gains"),
    real_var!(C, "q_th", params.weights.q[0]).parameter().min(0.0).describe("Q weight of theta (Riccati design)"),
    real_var!(C, "q_thd", params.weights.q[1]).parameter().min(0.0).describe("Q weight of thetadot"),
    real_var!(C, "q_thdd", params.weights.q[2]).parameter().min(0.0).describe("Q weight of thetaddot"),
    real_var!(C, "q_eps", params.weights.q[3]).parameter().min(0.0).describe("Q weight of the error integral"),
    real_var!(C, "R", params.weights.r).parameter().min(0.0).describe("Input weight R (> 0)"),
    real_var!(C, "Kt", params.design.kt).parameter().min(0.0).unit("N.m/A").describe("Design model torque constant"),
    real_var!(C, "J", params.design.j).parameter().min(0.0).unit("kg.m2").describe("Design model inertia"),
    real_var!(C, "B", params.design.b).parameter().min(0.0).unit("N.m.s/rad").describe("Design model viscous friction"),
    real_var!(C, "K", params.design.k).parameter().min(0.0).unit("N.m/rad").describe("Design model stiffness"),
    real_var!(C, "Rm", params.design.rm).parameter().min(0.0).unit("Ohm").describe("Design model resistance"),
    real_var!(C, "Lm", params.design.lm).parameter().min(0.0).unit("H").describe("Design model inductance"),
    real_var!(C, "k_th", params.explicit_k[0])
        .parameter()
        .unit("V/rad")
        .describe("Explicit gain on theta (gain_source = explicit)"),
    real_var!(C, "k_thd", params.explicit_k[1]).parameter().unit("V.s/rad").describe("Explicit gain on thetadot"),
    real_var!(C, "k_thdd", params.explicit_k[2]).parameter().unit("V.s2/rad").describe("Explicit gain on thetaddot"),
    real_var!(C, "k_eps", params.explicit_k[3])
        .parameter()
        .unit("V/(rad.s)")
        .describe("Explicit gain on the error integral"),
    real_var!(C, "Ka", params.law.ka).parameter().unit("s2").describe("Braking-acceleration gain (Eq. 37)"),
    real_var!(C, "alpha_max", params.law.alpha_max).parameter().min(0.0).describe("Modulator scale (Eq. 29)"),
    real_var!(C, "delta_max", params.law.delta_max).parameter().min(0.0).describe("Braking variance scale (Eq. 35)"),
    real_var!(C, "thd_max", params.law.thd_max)
        .parameter()
        .unit("rad/s")
        .greater_than(0.0)
        .describe("Reference-rate scale of alpha (not in the article)"),
    real_var!(C, "thdd_max", params.law.thdd_max)
        .parameter()
        .unit("rad/s2")
        .greater_than(0.0)
        .describe("Reference-acceleration scale of delta (not in the article)"),
    real_var!(C, "T", params.law.t).parameter().unit("s").greater_than(0.0).describe("Sample period"),
    real_var!(C, "u_max", params.law.u_max).parameter().unit("V").greater_than(0.0).describe("Output saturation |u| <= u_max"),
    enum_var!(C, "derivative_source", MeasuredDerivative, params.measured_derivative)
        .parameter()
        .describe("Where thetadot and thetaddot come from"),
    real_var!(C, "tau", params.tau)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Time constant of the dirty measured derivative"),
    enum_var!(C, "reference_derivative", ReferenceDerivative, params.reference_derivative)
        .parameter()
        .describe("Where the reference derivatives come from"),
    real_var!(C, "tau_r", params.tau_r)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Time constant of the dirty reference derivative"),
    Variable::integer("encoder_cpr", |m: &C| m.params.encoder_cpr, Some(|m: &mut C, v| m.params.encoder_cpr = v))
        .parameter()
        .min(0.0)
        .describe("Encoder quantisation of theta in counts per revolution (0 = off)"),
    Variable::real("gain_th", |m: &C| m.gains()[0], None)
        .calculated_parameter()
        .unit("V/rad")
        .describe("Gain on theta in use"),
    Variable::real("gain_thd", |m: &C| m.gains()[1], None)
        .calculated_parameter()
        .unit("V.s/rad")
        .describe("Gain on thetadot in use"),
    Variable::real("gain_thdd", |m: &C| m.gains()[2], None)
        .calculated_parameter()
        .unit("V.s2/rad")
        .describe("Gain on thetaddot in use"),
    Variable::real("gain_eps", |m: &C| m.gains()[3], None)
        .calculated_parameter()
        .unit("V/(rad.s)")
        .describe("Gain on the error integral in use"),
    Variable::real("riccati_residual", |m: &C| m.riccati_residual(), None)
        .calculated_parameter()
        .describe("Relative residual of the Riccati solution (0 for explicit gains)"),
    // Appended last so that every other value reference stays what it was.
    Variable::integer("sensor_delay", |m: &C| m.params.sensor_delay, Some(|m: &mut C, v| m.params.sensor_delay = v))
        .parameter()
        .min(0.0)
        .max(super::delay::MAX_SENSOR_DELAY as f64)
        .describe("Sensor delay in samples: the law sees theta (and the measured derivative inputs) of this many ticks before"),
    // Appended after sensor_delay for the same reason.
    enum_var!(C, "anti_windup", AntiWindup, params.law.anti_windup)
        .parameter()
        .describe("Anti-windup of controller = lqi_aw: clamping (conditional integration) or back_calculation"),
    real_var!(C, "t_track", params.law.t_track)
        .parameter()
        .unit("s")
        .greater_than(0.0)
        .describe("Tracking time of the back-calculation anti-windup"),
];

impl FmuModel for LqRviController {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        VARS
    }

    fn new(_env: &ModelEnv) -> Self {
        LqRviController::default()
    }

    fn initialize(&mut self, start_time: f64, log: &mut ModelLog) -> Result<(), ModelError> {
        LqRviController::initialize(self, start_time).map_err(ModelError::error)?;
        log.event(format!(
            "LqRviController initialised: {:?}, K = {:?}, Riccati relative residual {:e}",
            self.params.law.kind,
            self.gains(),
            self.riccati_residual()
        ));
        Ok(())
    }

    // Inlined into the FMU's fmi2DoStep: its result then stays in registers (returned through
    // memory, it cost the plant about 4 ns a step, docs/book/src/benchmarks.md).
    #[inline]
    fn do_step(&mut self, t: f64, h: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        // One tick per sample instant: a step of millions of samples (a tiny T, a huge h)
        // would stall the master, so it is refused.
        let ticks = h / self.params.law.t;
        if ticks.is_nan() || ticks > MAX_TICKS_PER_STEP {
            return Err(ModelError::error(format!(
                "a step of {h} s spans {ticks:.3e} samples of T = {} s (limit {MAX_TICKS_PER_STEP:e}): \
                 take shorter steps or a longer T",
                self.params.law.t
            )));
        }
        self.step(t, h);
        if self.with_output(|o| o.u).is_finite() {
            Ok(())
        } else {
            Err(ModelError::error("the control output is not finite; check gains and inputs"))
        }
    }

    fn capabilities() -> crate::fmu::Capabilities<Self> {
        crate::fmu::Capabilities::co_simulation().with_model_exchange().with_state()
    }
}

/// Sampled: its ticks are time events, and it has no continuous state.
impl crate::fmu::ModelExchange for LqRviController {
    crate::no_continuous_states!();

    fn start_model_exchange(&mut self) {}

    fn set_time(&mut self, t: f64) {
        self.exchange_time = t;
    }

    fn event_update(&mut self, _log: &mut ModelLog) -> Result<crate::fmu::EventUpdate, ModelError> {
        let next = self.event_at(self.exchange_time);
        if !self.with_output(|o| o.u).is_finite() {
            return Err(ModelError::error("the control output is not finite; check gains and inputs"));
        }
        Ok(crate::fmu::EventUpdate { next_event_time: Some(next), ..Default::default() })
    }
}

crate::serde_fmu_state!(LqRviController);
