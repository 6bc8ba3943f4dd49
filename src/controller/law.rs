//! One tick of the LQI (Eq. 26, 23) and LQ-RVI (Eq. 27-37) control laws, SPEC.md section 3.

use serde::{Deserialize, Serialize};

/// Hyperbolic secant without overflow: 2 e^{-|x|} / (1 + e^{-2|x|}).
pub fn sech(x: f64) -> f64 {
    if x == 0.0 {
        // The common case (a constant reference has zero rate): exactly what the formula
        // gives, without the exp call.
        return 1.0;
    }
    let e = (-x.abs()).exp();
    2.0 * e / (1.0 + e * e)
}

crate::fmi_enum! {
    /// Which law runs.
    pub enum ControllerKind: "ControllerKind" {
        /// Linear quadratic integral tracker.
        Lqi = "lqi": "linear quadratic integral tracker (Eq. 26)",
        /// LQI with the rate-varying integral.
        #[default]
        LqRvi = "lqrvi": "LQI with the rate-varying integral (Eq. 27-37)",
        /// LQI with anti-windup (SPEC.md section 3; not the article's: the rival a control
        /// engineer would tune against the RVI).
        LqiAw = "lqi_aw": "LQI with anti-windup, clamping or back-calculation (SPEC.md section 3, not the article's)",
    }
}

crate::fmi_enum! {
    /// How the LQI with anti-windup guards its integral while u saturates (SPEC.md section 3).
    pub enum AntiWindup: "AntiWindup" {
        /// Conditional integration: the integral holds while |v| > u_max and e drives v further out.
        #[default]
        Clamping = "clamping": "conditional integration: eps holds while u saturates and e pushes it further",
        /// Back-calculation with tracking time t_track: eps is pulled back by the saturation's excess.
        BackCalculation = "back_calculation": "eps += (T / t_track) (u - v) / (-k_eps) after the LQI's increment",
    }
}

/// The default tracking time of the back-calculation anti-windup, s (the golden's 0.1 s).
pub const T_TRACK: f64 = 0.1;

fn default_t_track() -> f64 {
    T_TRACK
}

crate::fmi_enum! {
    /// How the modulation enters the integral (SPEC.md section 3).
    pub enum RviForm: "RviForm" {
        /// Eq. 37 as printed: eps[k] = (eps[k-1] + (e + Ka brk) T) m.
        #[default]
        Recursive = "recursive": "Eq. 37 as printed: eps = (eps + (e + Ka brk) T) m",
        /// An unmodulated integrator z runs; only eps = z m enters u.
        OutputModulation = "output_modulation": "unmodulated integrator z, eps = z m enters u",
        /// The modulator scales the integration rate: eps[k] = eps[k-1] + m (e + Ka brk) T
        /// (what "rate-varying integral" says literally; SPEC.md section 3).
        Increment = "increment": "the rate is modulated: eps = eps + m (e + Ka brk) T",
    }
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
    /// The anti-windup of the LQI with anti-windup (states from before it read as clamping).
    #[serde(default)]
    pub anti_windup: AntiWindup,
    /// Tracking time of the back-calculation, s (> 0).
    #[serde(default = "default_t_track")]
    pub t_track: f64,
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
    let fb = -(k[0] * x.theta + k[1] * x.thetadot + k[2] * x.thetaddot);
    // The state, m, brk and the voltage before saturation (the integral's gain applied to
    // the new state, except where the anti-windup decides v itself).
    let (state, m, brk, u_raw) = match p.kind {
        ControllerKind::Lqi => {
            let state = LawState { eps: prev.eps + e * p.t, z: prev.z + e * p.t };
            (state, 1.0, 0.0, fb - k[3] * state.eps)
        }
        ControllerKind::LqiAw => {
            let (eps, v) = anti_windup(p, k[3], fb, prev.eps, e);
            (LawState { eps, z: eps }, 1.0, 0.0, v)
        }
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
                RviForm::Increment => {
                    let eps = prev.eps + m * inc;
                    LawState { eps, z: eps }
                }
            };
            (state, m, brk, fb - k[3] * state.eps)
        }
    };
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

/// The LQI with anti-windup's integral and the voltage before saturation (SPEC.md section 3):
/// from eps_c = eps[k-1] + e T and v = fb - k_eps eps_c, clamping holds eps[k-1] (and
/// recomputes v) when |v| > u_max and the error's increment pushes v further out
/// ((-k_eps e) v > 0); back-calculation keeps v and corrects the integral by
/// (T / t_track) (sat(v) - v) / (-k_eps) (no correction when k_eps = 0: then eps does not
/// enter u). With u never saturated both are the LQI.
fn anti_windup(p: &LawParams, k_eps: f64, fb: f64, prev: f64, e: f64) -> (f64, f64) {
    let eps_c = prev + e * p.t;
    let v = fb - k_eps * eps_c;
    match p.anti_windup {
        AntiWindup::Clamping => {
            if v.abs() > p.u_max && (-k_eps * e) * v > 0.0 {
                (prev, fb - k_eps * prev)
            } else {
                (eps_c, v)
            }
        }
        AntiWindup::BackCalculation => {
            let excess = v.clamp(-p.u_max, p.u_max) - v;
            let eps = if k_eps == 0.0 || excess == 0.0 { eps_c } else { eps_c + (p.t / p.t_track) * excess / (-k_eps) };
            (eps, v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(kind: ControllerKind, form: RviForm) -> LawParams {
        LawParams {
            kind,
            form,
            ka: 8.18,
            alpha_max: 36.8,
            delta_max: 25.6,
            thd_max: 1.0,
            thdd_max: 10.0,
            t: 0.002,
            u_max: 12.0,
            anti_windup: AntiWindup::Clamping,
            t_track: T_TRACK,
        }
    }

    const K: [f64; 4] = [1.0, 0.5, 0.1, -2.0];

    #[test]
    fn sech_is_exact_at_zero_and_never_overflows() {
        assert_eq!(sech(0.0), 1.0);
        assert!((sech(1.0) - 1.0 / 1f64.cosh()).abs() < 1e-15);
        assert_eq!(sech(-3.0), sech(3.0));
        for x in [710.0, 1e6, 1e300, f64::MAX] {
            let s = sech(x);
            assert!(s.is_finite() && (0.0..1e-300).contains(&s), "sech({x}) = {s}");
        }
    }

    #[test]
    fn lqi_is_eq_26_and_23() {
        let p = params(ControllerKind::Lqi, RviForm::Recursive);
        let x =
            LawInputs { r: 1.0, theta: 0.25, thetadot: 0.5, thetaddot: -1.0, noise: 0.05, r_dot: 3.0, r_ddot: -7.0 };
        let out = tick(&p, &K, &LawState { eps: 0.1, z: 0.1 }, &x);
        let e = 1.0 - 0.25 + 0.05;
        assert_eq!(out.e, e);
        assert_eq!(out.state.eps, 0.1 + e * 0.002);
        assert_eq!(out.m, 1.0);
        assert_eq!(out.brk, 0.0);
        let (k_thdd, thetaddot) = (0.1, -1.0);
        let u = -(1.0 * 0.25 + 0.5 * 0.5 + k_thdd * thetaddot) - -2.0 * out.state.eps;
        assert_eq!(out.u_raw, u);
        assert_eq!(out.u, u);
    }

    #[test]
    fn saturation_clips_at_u_max() {
        let p = params(ControllerKind::Lqi, RviForm::Recursive);
        let x = LawInputs { r: 0.0, theta: -100.0, ..Default::default() };
        let out = tick(&p, &K, &LawState::default(), &x);
        assert_eq!((out.u_raw, out.u), (100.0 + 2.0 * (100.0 * 0.002), 12.0));
    }

    #[test]
    fn no_braking_when_q_is_not_negative() {
        let p = params(ControllerKind::LqRvi, RviForm::Recursive);
        for (rd, rdd) in [(0.0, -5.0), (2.0, 0.0), (2.0, 3.0), (-2.0, -3.0)] {
            let x = LawInputs { r: 1.0, r_dot: rd, r_ddot: rdd, ..Default::default() };
            let out = tick(&p, &K, &LawState::default(), &x);
            assert_eq!(out.brk, 0.0, "q = {}", rd * rdd);
        }
    }

    #[test]
    fn braking_branch_follows_eq_34_and_37() {
        let p = params(ControllerKind::LqRvi, RviForm::Recursive);
        // Decelerating reference: q = r_ddot r_dot < 0.
        let x = LawInputs { r: 1.0, theta: 0.9, thetadot: 0.3, r_dot: 0.5, r_ddot: -2.0, ..Default::default() };
        let out = tick(&p, &K, &LawState { eps: 0.01, z: 0.01 }, &x);
        let delta = 25.6 * (0.01 + 1.0 / (2.0f64 / 10.0).cosh());
        let alpha = 36.8 * (0.01 + 1.0 / (0.5f64 / 1.0).cosh());
        let q: f64 = -2.0 * 0.5;
        let brk = -2.0 * (delta * q).tanh().powi(2);
        let edot: f64 = 0.5 - 0.3;
        let m = 1.0 / (alpha * edot * edot).cosh();
        assert!((out.delta - delta).abs() < 1e-12 && (out.alpha - alpha).abs() < 1e-12);
        assert!((out.brk - brk).abs() < 1e-12 && out.brk < 0.0);
        assert!((out.m - m).abs() < 1e-12);
        let eps = (0.01 + ((1.0 - 0.9) + 8.18 * brk) * 0.002) * m;
        assert!((out.state.eps - eps).abs() < 1e-15, "{} vs {eps}", out.state.eps);
    }

    #[test]
    fn large_error_rate_drives_m_to_zero_and_resets_the_integral() {
        let p = params(ControllerKind::LqRvi, RviForm::Recursive);
        let x = LawInputs { r: 1.0, theta: 0.0, thetadot: -50.0, ..Default::default() };
        let out = tick(&p, &K, &LawState { eps: 5.0, z: 5.0 }, &x);
        assert!(out.m < 1e-300, "m = {}", out.m);
        assert_eq!(out.state.eps, 0.0);
        assert!(out.u.is_finite());
    }

    #[test]
    fn output_modulation_keeps_an_unmodulated_integrator() {
        let p = params(ControllerKind::LqRvi, RviForm::OutputModulation);
        let x = LawInputs { r: 1.0, theta: 0.5, thetadot: -0.2, ..Default::default() };
        let out = tick(&p, &K, &LawState { eps: 0.0, z: 2.0 }, &x);
        let z = 2.0 + 0.5 * 0.002;
        assert_eq!(out.state.z, z);
        assert!(out.m < 1.0 && out.m > 0.0);
        assert_eq!(out.state.eps, z * out.m);
        // The recursive form would have multiplied the running integral instead.
        let rec = tick(&params(ControllerKind::LqRvi, RviForm::Recursive), &K, &LawState { eps: 2.0, z: 2.0 }, &x);
        assert_eq!(rec.state.eps, (2.0 + 0.5 * 0.002) * rec.m);
    }

    /// The increment reading, by hand: e = 0.5, edot = 0 - (-0.2) = 0.2, no reference rate
    /// (alpha = 36.8 (0.01 + 1) = 37.168), no brake; m = sech(37.168 * 0.04) = sech(1.48672).
    #[test]
    fn increment_modulates_the_rate_of_the_integral() {
        let p = params(ControllerKind::LqRvi, RviForm::Increment);
        let x = LawInputs { r: 1.0, theta: 0.5, thetadot: -0.2, ..Default::default() };
        let m = 2.0 * (-1.48672f64).exp() / (1.0 + (-2.0 * 1.48672f64).exp());
        let mut state = LawState { eps: 2.0, z: 2.0 };
        for k in 1..=3 {
            let out = tick(&p, &K, &state, &x);
            assert!((out.m - m).abs() < 1e-15, "{} vs {m}", out.m);
            // The held integral is kept and grows by m e T per tick.
            let want = 2.0 + k as f64 * m * 0.5 * 0.002;
            assert!((out.state.eps - want).abs() < 1e-15, "tick {k}: {} vs {want}", out.state.eps);
            state = out.state;
        }
        // The three readings differ on the same tick (z, the unmodulated integral of the
        // output-modulation form, has run ahead of eps).
        let prev = LawState { eps: 2.0, z: 3.0 };
        let forms = [RviForm::Recursive, RviForm::OutputModulation, RviForm::Increment];
        let eps: Vec<f64> = forms.map(|f| tick(&params(ControllerKind::LqRvi, f), &K, &prev, &x).state.eps).to_vec();
        assert!(eps[0] != eps[1] && eps[1] != eps[2] && eps[0] != eps[2], "{eps:?}");
    }

    /// Clamping by hand: a tick that saturates with the error pushing further out holds the
    /// integral and recomputes v from it; one whose error pulls back integrates.
    #[test]
    fn clamping_holds_the_integral_only_while_the_error_winds_it_up() {
        let mut p = params(ControllerKind::LqiAw, RviForm::Recursive);
        p.anti_windup = AntiWindup::Clamping;
        let k = [1.0, 0.0, 0.0, -1000.0];
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        // e = 1: eps_c = 0.017, v = 17 V > u_max and -k_eps e v > 0: held, v = 1000 * 0.015.
        let x = LawInputs { r: 1.0, theta: 0.0, ..Default::default() };
        let out = tick(&p, &k, &LawState { eps: 0.015, z: 0.015 }, &x);
        assert_eq!(out.state.eps, 0.015);
        close(out.u_raw, 15.0);
        assert_eq!(out.u, 12.0);
        // The same error with a smaller integral: v = 1000 (0.005 + 0.002) = 7 V: integrates.
        let out = tick(&p, &k, &LawState { eps: 0.005, z: 0.005 }, &x);
        assert_eq!(out.state.eps, 0.005 + 0.002);
        close(out.u, 7.0);
        // Saturated high (theta = -20 rad) while e < 0 pulls v back: integrates.
        let x = LawInputs { r: -21.0, theta: -20.0, ..Default::default() };
        let out = tick(&p, &k, &LawState { eps: 0.015, z: 0.015 }, &x);
        assert!(out.u_raw > 12.0 && out.u == 12.0);
        assert_eq!(out.state.eps, 0.015 - 0.002);
    }

    /// Back-calculation by hand, and both anti-windups equal to the LQI when u does not saturate.
    #[test]
    fn back_calculation_pulls_the_integral_back_by_the_excess() {
        let mut p = params(ControllerKind::LqiAw, RviForm::Recursive);
        p.anti_windup = AntiWindup::BackCalculation;
        p.t_track = 0.1;
        let k = [1.0, 0.5, 0.1, -1000.0];
        let prev = LawState { eps: 0.02, z: 0.02 };
        let x = LawInputs { r: 1.0, theta: 0.2, thetadot: 0.1, ..Default::default() };
        let out = tick(&p, &k, &prev, &x);
        let eps_c = 0.02 + 0.8 * 0.002;
        let v = -(0.2 + 0.05) + 1000.0 * eps_c;
        assert_eq!(out.u_raw, v);
        assert_eq!(out.u, 12.0);
        let want = eps_c + (0.002 / 0.1) * (12.0 - v) / 1000.0;
        assert!((out.state.eps - want).abs() < 1e-15, "{} vs {want}", out.state.eps);
        let small = LawInputs { r: 0.01, theta: 0.0, ..Default::default() };
        let low = LawState { eps: 0.001, z: 0.001 };
        let lqi = tick(&params(ControllerKind::Lqi, RviForm::Recursive), &k, &low, &small);
        for aw in [AntiWindup::Clamping, AntiWindup::BackCalculation] {
            p.anti_windup = aw;
            let out = tick(&p, &k, &low, &small);
            assert_eq!((out.u, out.u_raw, out.state.eps, out.m, out.brk), (lqi.u, lqi.u_raw, lqi.state.eps, 1.0, 0.0));
        }
    }
}
