//! The ScenarioSignals FMU's variables: the one declaration behind its value references,
//! get/set dispatch and modelDescription.xml.

use super::{ScenarioId, ScenarioSignals};
use crate::fmu::{FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Variable};
use crate::units::UNITS;
use crate::{enum_var, real_var};

static INFO: ModelInfo = ModelInfo {
    identifier: "ScenarioSignals",
    description: "Reference and disturbance signals of the article's experiments A-F (SPEC.md \
                  section 4), chosen by the parameter `scenario`, with an optional second-order \
                  reference prefilter that also supplies the reference derivatives.",
    interface_date: crate::project::INTERFACE_DATE,
    default_experiment: crate::project::DEFAULT_EXPERIMENT,
    units: UNITS,
    enumerations: &[ScenarioId::TYPE],
    documentation: include_str!("documentation.html"),
};

type S = ScenarioSignals;

macro_rules! signal {
    ($name:literal, $field:ident) => {
        Variable::real($name, |m: &S| m.values().$field, None).output(&[])
    };
}

/// The variables, in value-reference order: a static, so a binary holds no heap state.
static VARS: &[Variable<ScenarioSignals>] = &[
    signal!("theta_ref", theta_ref).unit_display("rad", "deg").describe("Reference pitch angle"),
    signal!("theta_ref_dot", theta_ref_dot)
        .unit_display("rad/s", "deg/s")
        .describe("Reference rate (0 without the prefilter)"),
    signal!("theta_ref_ddot", theta_ref_ddot)
        .unit_display("rad/s2", "deg/s2")
        .describe("Reference acceleration (0 without the prefilter)"),
    signal!("u_dist", u_dist).unit("V").describe("Actuator disturbance for the plant's u_dist (scenario D)"),
    signal!("tau_d", tau_d).unit("N.m").describe("Disturbance torque for the plant's tau_d (scenario E)"),
    signal!("e_noise", e_noise).unit_display("rad", "deg").describe("Noise for the controller's e_noise (scenario C)"),
    enum_var!(S, "scenario", ScenarioId, scenario.id).parameter().describe("Which experiment (SPEC.md section 4)"),
    real_var!(S, "step", scenario.step).parameter().unit_display("rad", "deg").describe("First reference step"),
    real_var!(S, "step2", scenario.step2).parameter().unit_display("rad", "deg").describe("Second step of F"),
    real_var!(S, "t_step2", scenario.t_step2).parameter().unit("s").describe("Time of F's second step"),
    real_var!(S, "pulse", scenario.pulse).parameter().unit("V").describe("Amplitude of D's pulses"),
    real_var!(S, "pulse_width", scenario.pulse_width).parameter().unit("s").min(0.0).describe("Width of D's pulses"),
    real_var!(S, "t_pulse1", scenario.t_pulses[0]).parameter().unit("s").describe("Start of D's +pulse"),
    real_var!(S, "t_pulse2", scenario.t_pulses[1]).parameter().unit("s").describe("Start of D's -pulse"),
    real_var!(S, "m_p", scenario.m_p).parameter().unit("kg").min(0.0).describe("Payload mass of E"),
    real_var!(S, "l_p", scenario.l_p).parameter().unit("m").min(0.0).describe("Payload lever arm of E"),
    real_var!(S, "t_payload", scenario.t_payload).parameter().unit("s").describe("Start of E's payload torque"),
    real_var!(S, "prefilter_tau", prefilter_tau)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Reference prefilter time constant (0 = raw steps)"),
];

impl FmuModel for ScenarioSignals {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        VARS
    }

    fn new(_env: &ModelEnv) -> Self {
        ScenarioSignals::default()
    }

    fn set_start_time(&mut self, start_time: f64) {
        self.time = start_time;
    }

    fn initialize(&mut self, start_time: f64, log: &mut ModelLog) -> Result<(), ModelError> {
        ScenarioSignals::initialize(self, start_time).map_err(ModelError::error)?;
        log.event(format!("ScenarioSignals: scenario {} ({})", self.scenario.id.letter(), self.scenario.id.what()));
        Ok(())
    }

    // Inlined into the FMU's fmi2DoStep: its result then stays in registers (returned through
    // memory, it cost the plant about 4 ns a step, docs/book/src/benchmarks.md).
    #[inline]
    fn do_step(&mut self, t: f64, h: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        self.step(t, h);
        Ok(())
    }

    fn capabilities() -> crate::fmu::Capabilities<Self> {
        crate::fmu::Capabilities::co_simulation().with_model_exchange().with_state()
    }
}

/// Sampled: its ticks are time events, and it has no continuous state.
impl crate::fmu::ModelExchange for ScenarioSignals {
    crate::no_continuous_states!();

    fn start_model_exchange(&mut self) {}

    fn set_time(&mut self, t: f64) {
        self.set_exchange_time(t);
    }

    fn event_update(&mut self, _log: &mut ModelLog) -> Result<crate::fmu::EventUpdate, ModelError> {
        let next = self.exchange_event().map_err(ModelError::error)?;
        Ok(crate::fmu::EventUpdate { next_event_time: next, ..Default::default() })
    }
}

crate::serde_fmu_state!(ScenarioSignals);
