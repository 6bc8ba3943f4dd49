//! One tick of the LQI (Eq. 26, 23) and LQ-RVI (Eq. 27-37) control laws, SPEC.md section 3.

use serde::{Deserialize, Serialize};

/// Hyperbolic secant without overflow: 2 e^{-|x|} / (1 + e^{-2|x|}).
pub fn sech(x: f64) -> f64 {
    let e = (-x.abs()).exp();
    2.0 * e / (1.0 + e * e)
}

/// Which law runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ControllerKind {
    /// Linear quadratic integral tracker.
    Lqi = 1,
    /// LQI with the rate-varying integral.
    #[default]
    LqRvi = 2,
}

/// How the modulation enters the integral (SPEC.md section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum RviForm {
    /// Eq. 37 as printed: eps[k] = (eps[k-1] + (e + Ka brk) T) m.
    #[default]
    Recursive = 1,
    /// An unmodulated integrator z runs; only eps = z m enters u.
    OutputModulation = 2,
}

/// The constants of the laws.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LawParams {
    /// LQI or LQ-RVI.
    pub kind: ControllerKind,
    /// RVI form.
    pub form: RviForm,
    /// Braking-acceleration gain Ka.
    pub ka: f64,
    /// Modulator scale alpha_max.
    pub alpha_max: f64,
    /// Braking variance scale delta_max.
    pub delta_max: f64,
    /// Reference-rate scale of alpha, rad/s.
    pub thd_max: f64,
    /// Reference-acceleration scale of delta, rad/s^2.
    pub thdd_max: f64,
    /// Sample period, s.
    pub t: f64,
    /// Saturation |u| <= u_max, V.
    pub u_max: f64,
}

/// What the law sees at sample k.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawInputs {
    /// Reference angle, rad.
    pub r: f64,
    /// Measured angle, rad.
    pub theta: f64,
    /// Measured rate, rad/s.
    pub thetadot: f64,
    /// Measured acceleration, rad/s^2.
    pub thetaddot: f64,
    /// Noise added to the error (scenario C), rad.
    pub noise: f64,
    /// Reference rate, rad/s.
    pub r_dot: f64,
    /// Reference acceleration, rad/s^2.
    pub r_ddot: f64,
}

/// The law's integrator state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct LawState {
    /// The integral that enters u, rad s.
    pub eps: f64,
    /// The unmodulated integrator of the output-modulation form, rad s.
    pub z: f64,
}

/// Everything one tick computes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TickOutput {
    /// Saturated voltage, V.
    pub u: f64,
    /// Voltage before saturation, V.
    pub u_raw: f64,
    /// e = r - theta + noise, rad.
    pub e: f64,
    /// Error rate edot = r_dot - thetadot, rad/s.
    pub edot: f64,
    /// Modulation m (1 for LQI).
    pub m: f64,
    /// alpha (Eq. 29).
    pub alpha: f64,
    /// delta (Eq. 35).
    pub delta: f64,
    /// Braking acceleration (Eq. 34; 0 for LQI), rad/s^2.
    pub brk: f64,
    /// Reference rate used, rad/s.
    pub r_dot: f64,
    /// Reference acceleration used, rad/s^2.
    pub r_ddot: f64,
    /// The state after this tick.
    pub state: LawState,
}

/// One tick from the previous state; nothing is mutated.
pub fn tick(p: &LawParams, k: &[f64; 4], prev: &LawState, x: &LawInputs) -> TickOutput {
    let e = x.r - x.theta + x.noise;
    let edot = x.r_dot - x.thetadot;
    let alpha = p.alpha_max * (0.01 + sech(x.r_dot.abs() / p.thd_max));
    let delta = p.delta_max * (0.01 + sech(x.r_ddot.abs() / p.thdd_max));
    let (state, m, brk) = match p.kind {
        ControllerKind::Lqi => (LawState { eps: prev.eps + e * p.t, z: prev.z + e * p.t }, 1.0, 0.0),
        ControllerKind::LqRvi => {
            let q = x.r_ddot * x.r_dot;
            let brk = if q < 0.0 { x.r_ddot * (delta * q).tanh().powi(2) } else { 0.0 };
            let m = sech(alpha * edot * edot);
            let inc = (e + p.ka * brk) * p.t;
            let state = match p.form {
                RviForm::Recursive => {
                    let eps = (prev.eps + inc) * m;
                    LawState { eps, z: eps }
                }
                RviForm::OutputModulation => {
                    let z = prev.z + inc;
                    LawState { eps: z * m, z }
                }
            };
            (state, m, brk)
        }
    };
    let u_raw = -(k[0] * x.theta + k[1] * x.thetadot + k[2] * x.thetaddot) - k[3] * state.eps;
    TickOutput {
        u: u_raw.clamp(-p.u_max, p.u_max),
        u_raw,
        e,
        edot,
        m,
        alpha,
        delta,
        brk,
        r_dot: x.r_dot,
        r_ddot: x.r_ddot,
        state,
    }
}
