//! The RigAdapter FMU's variables: the plant FMU's interface plus diagnostics and the rig
//! parameters of RIG.md. canGetAndSetFMUstate is false: hardware cannot roll back.

use vtol_fmi::fmu::{FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Variable};
use vtol_fmi::real_var;
use vtol_fmi::units::UNITS;

use crate::model::{RigAdapter, RigFault, RigLog};
use crate::params::EscMode;

static INFO: ModelInfo = ModelInfo {
    identifier: "RigAdapter",
    description: "The aero-pendulum rig over a serial link (protocol v1): the AeroPendulum FMU's \
                  interface backed by hardware, with wall-clock pacing, interlocks and the fault \
                  handling of RIG.md.",
    interface_date: vtol_fmi::project::INTERFACE_DATE,
    default_experiment: vtol_fmi::project::DEFAULT_EXPERIMENT,
    units: UNITS,
    enumerations: &[EscMode::TYPE],
    documentation: include_str!("documentation.html"),
};

type R = RigAdapter;

macro_rules! out {
    ($name:literal, $field:ident) => {
        Variable::real($name, |m: &R| m.outputs().$field, None).output(&[])
    };
}

macro_rules! int_param {
    ($name:literal, $field:ident) => {
        Variable::integer($name, |m: &R| m.params.$field, Some(|m: &mut R, v| m.params.$field = v)).parameter()
    };
}

macro_rules! bool_param {
    ($name:literal, $field:ident) => {
        Variable::boolean($name, |m: &R| m.params.$field, Some(|m: &mut R, v| m.params.$field = v)).parameter()
    };
}

/// The variables, in value-reference order: a static, so a binary holds no heap state.
static VARS: &[Variable<RigAdapter>] = &[
    real_var!(R, "u", inputs.u).input().unit("V").describe("Motor voltage command from the controller"),
    real_var!(R, "u_dist", inputs.u_dist)
        .input()
        .unit("V")
        .describe("Actuator disturbance added to u before the clamp"),
    real_var!(R, "tau_d", inputs.tau_d)
        .input()
        .unit("N.m")
        .describe("Disturbance torque: the rig cannot apply one (a non-zero value is warned about)"),
    out!("theta", theta).unit_display("rad", "deg").describe("Arm pitch angle from the encoder"),
    out!("thetadot", thetadot).unit_display("rad/s", "deg/s").describe("Arm pitch rate (filtered count differences)"),
    out!("thetaddot", thetaddot).unit_display("rad/s2", "deg/s2").describe("Arm pitch acceleration (filtered)"),
    out!("sample_age", sample_age).unit("s").describe("Age of the telemetry sample behind the outputs"),
    out!("rtt", rtt).unit("s").describe("Last command round trip"),
    Variable::integer("rig_status", |m: &R| m.outputs().rig_status, None).output(&[]).describe("The rig's status bits"),
    Variable::integer("crc_errors", |m: &R| m.outputs().crc_errors, None).output(&[]).describe("Bad frames received"),
    Variable::integer("late_steps", |m: &R| m.outputs().late_steps, None).output(&[]).describe("Steps that ended late"),
    Variable::integer("lost_telemetry", |m: &R| m.outputs().lost_telemetry, None)
        .output(&[])
        .describe("Telemetry frames missing from the sequence (lost on the line, or dropped by a full rig buffer)"),
    Variable::integer("rig_rx_errors", |m: &R| m.outputs().rig_rx_errors, None)
        .output(&[])
        .describe("The rig's count of bad frames and lost bytes it received (wraps at 256)"),
    out!("u_applied", u_applied).unit("V").describe("Voltage commanded in the last step (after the clamp)"),
    Variable::string("port", |m: &R| m.params.port.clone(), Some(|m: &mut R, v: &str| m.params.port = v.to_string()))
        .parameter()
        .describe("Serial device (a udev symlink keyed on the serial number is safest)"),
    int_param!("baud", baud).min(1.0).describe("Baud rate"),
    real_var!(R, "hello_timeout", params.hello_timeout)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Handshake timeout (covers the DTR reset)"),
    real_var!(R, "comm_timeout", params.comm_timeout)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("No valid telemetry for this long is a fault"),
    int_param!("rig_watchdog_ms", rig_watchdog_ms)
        .min(0.0)
        .describe("Requested rig watchdog, ms (the rig clamps to 20-500)"),
    int_param!("telemetry_period_us", telemetry_period_us)
        .min(0.0)
        .max(64000.0)
        .describe("Requested telemetry period, us (the rig rounds to its 2 ms tick, 1-32 ticks)"),
    int_param!("encoder_cpr", encoder_cpr).min(0.0).describe("Expected counts per revolution (0 = the rig's)"),
    bool_param!("zero_capture", zero_capture).describe("Capture the zero at initialisation (pendulum at rest)"),
    real_var!(R, "theta_offset", params.theta_offset)
        .parameter()
        .unit_display("rad", "deg")
        .describe("Offset subtracted from the angle"),
    real_var!(R, "theta_sign", params.theta_sign)
        .parameter()
        .min(-1.0)
        .max(1.0)
        .describe("+1 or -1: sign convention of the plant model"),
    real_var!(R, "V_max", params.v_max).parameter().unit("V").min(0.0).describe("Input clamp"),
    vtol_fmi::enum_var!(R, "esc_mode", EscMode, params.esc_mode).parameter().describe("Voltage-to-pulse mapping"),
    real_var!(R, "pulse_min_us", params.pulse_min_us).parameter().min(0.0).describe("Lowest pulse, us"),
    real_var!(R, "pulse_max_us", params.pulse_max_us).parameter().min(0.0).describe("Highest pulse, us"),
    real_var!(R, "pulse_neutral_us", params.pulse_neutral_us)
        .parameter()
        .min(0.0)
        .describe("Neutral pulse of 3D ESCs, us"),
    real_var!(R, "pulse_idle_us", params.pulse_idle_us)
        .parameter()
        .min(0.0)
        .describe("Idle (off) pulse of unidirectional ESCs, us"),
    real_var!(R, "deadband_V", params.deadband_v)
        .parameter()
        .unit("V")
        .min(0.0)
        .describe("|u| below this gives the off pulse"),
    real_var!(R, "theta_limit", params.theta_limit)
        .parameter()
        .unit_display("rad", "deg")
        .min(0.0)
        .describe("Host-side angle trip"),
    bool_param!("realtime", realtime).describe("Pace each step to the wall clock (absolute deadlines)"),
    real_var!(R, "realtime_factor", params.realtime_factor)
        .parameter()
        .min(0.0)
        .describe("Simulated seconds per wall second"),
    real_var!(R, "max_lateness", params.max_lateness)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Lateness beyond which the motors stop"),
    real_var!(R, "velocity_filter_tau", params.velocity_filter_tau)
        .parameter()
        .unit("s")
        .min(0.0)
        .describe("Low-pass of the rate estimates"),
    bool_param!("auto_arm", auto_arm).describe("Arm the motors in the first step, once its size is one the rig keeps"),
    real_var!(R, "arm_delay", params.arm_delay).parameter().unit("s").min(0.0).describe("ESC arming time after ARMED"),
    int_param!("max_consecutive_bad", max_consecutive_bad).min(1.0).describe("Consecutive bad frames before a fault"),
    // Appended last so that every other value reference stays what it was.
    Variable::integer("stale_steps", |m: &R| m.outputs().stale_steps, None).output(&[]).describe(
        "Steps whose telemetry sample was older than three periods (within comm_timeout: outputs hold, the step succeeds)",
    ),
    out!("lateness", lateness).unit("s").describe("How late the last step's wall-clock deadline was when its command had gone out"),
    Variable::integer("stop_frames", |m: &R| m.outputs().stop_frames, None)
        .output(&[])
        .describe("STOP frames written to the rig (3 per stop; readable after fmi2Terminate or an error)"),
    Variable::integer("estop_frames", |m: &R| m.outputs().estop_frames, None)
        .output(&[])
        .describe("ESTOP frames written to the rig"),
    Variable::integer("stop_verified", |m: &R| m.outputs().stop_verified, None)
        .output(&[])
        .describe("1: telemetry showed the motors disarmed after the last stop; 0: none did within 100 ms; -1: no stop yet"),
];

fn flush(rig: RigLog, log: &mut ModelLog) {
    for e in rig.events {
        log.event(e);
    }
    for w in rig.warnings {
        log.warning(w);
    }
}

fn fault(f: RigFault) -> ModelError {
    match f {
        RigFault::Terminate(m) => ModelError::discard(m),
        RigFault::Error(m) => ModelError::error(m),
    }
}

impl FmuModel for RigAdapter {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        VARS
    }

    fn new(_env: &ModelEnv) -> Self {
        RigAdapter::default()
    }

    fn initialize(&mut self, start_time: f64, log: &mut ModelLog) -> Result<(), ModelError> {
        let mut rig = RigLog::default();
        let r = RigAdapter::initialize(self, start_time, &mut rig);
        flush(rig, log);
        if r.is_err() {
            let mut rig = RigLog::default();
            self.shutdown(&mut rig);
            flush(rig, log);
        }
        r.map_err(fault)
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut ModelLog) -> Result<(), ModelError> {
        let mut rig = RigLog::default();
        let r = self.step(t, h, &mut rig);
        flush(rig, log);
        r.map_err(fault)
    }

    fn terminate(&mut self, log: &mut ModelLog) {
        let mut rig = RigLog::default();
        self.shutdown(&mut rig);
        flush(rig, log);
    }

    fn emergency_stop(&mut self) {
        RigAdapter::emergency_stop(self);
    }

    /// Co-Simulation only: the rig runs in real time, so it has no states a master could set
    /// or integrate, and no state to save (the arm's position is physical).
    fn capabilities() -> vtol_fmi::fmu::Capabilities<Self> {
        vtol_fmi::fmu::Capabilities::co_simulation()
    }
}
