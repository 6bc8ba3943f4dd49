//! Parameters of the controller FMU (SPEC.md sections 1 and 3), with the article's values.

use serde::{Deserialize, Serialize};

use super::law::{AntiWindup, ControllerKind, LawParams, RviForm, T_TRACK};
use super::riccati::{DesignModel, Weights};

crate::fmi_enum! {
    /// Where the gains come from.
    pub enum GainSource: "GainSource" {
        /// K from the continuous ARE of (design model, Q, R).
        #[default]
        Riccati = "riccati": "K from the continuous ARE of (Kt..Lm, Q, R)",
        /// K given as k_th, k_thd, k_thdd, k_eps.
        Explicit = "explicit": "K = [k_th, k_thd, k_thdd, k_eps]",
    }
}

crate::fmi_enum! {
    /// Where thetadot and thetaddot come from.
    pub enum MeasuredDerivative: "MeasuredDerivative" {
        /// The thetadot / thetaddot inputs (the plant gives them exactly).
        #[default]
        Inputs = "inputs": "thetadot and thetaddot inputs",
        /// Backward differences of the (quantised) theta.
        Backward = "backward": "backward differences of theta",
        /// Dirty derivative s/(tau s + 1) of theta, applied twice.
        Dirty = "dirty": "dirty derivative s/(tau s + 1) of theta, twice",
    }
}

crate::fmi_enum! {
    /// Where the reference derivatives come from.
    pub enum ReferenceDerivative: "ReferenceDerivative" {
        /// Backward differences of the sampled reference, r[-1] = 0.
        #[default]
        Backward = "backward": "backward differences of theta_ref, r[-1] = 0",
        /// Dirty derivative with time constant tau_r, applied twice.
        Dirty = "dirty": "dirty derivative with tau_r, twice",
        /// The theta_ref_dot / theta_ref_ddot inputs, from a smooth reference source.
        Inputs = "inputs": "theta_ref_dot and theta_ref_ddot inputs",
    }
}

/// The published gains with the sign SPEC.md section 1 corrects: K_pub = [9.57 3.26 1.08 -11.24].
pub const K_PUBLISHED: [f64; 4] = [9.57, 3.26, 1.08, -11.24];

/// Every parameter of the controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// Law constants (kind, form, Ka, alpha_max, delta_max, scales, T, u_max).
    pub law: LawParams,
    /// Gain source.
    pub gain_source: GainSource,
    /// Q and R of the Riccati design.
    pub weights: Weights,
    /// Model the Riccati design uses.
    pub design: DesignModel,
    /// Gains used when `gain_source` is explicit.
    pub explicit_k: [f64; 4],
    /// Measured-derivative source.
    pub measured_derivative: MeasuredDerivative,
    /// Time constant of the dirty measured derivative, s.
    pub tau: f64,
    /// Reference-derivative source.
    pub reference_derivative: ReferenceDerivative,
    /// Time constant of the dirty reference derivative, s.
    pub tau_r: f64,
    /// Encoder counts per revolution (0 = ideal sensor).
    pub encoder_cpr: i32,
    /// Sensor delay, samples: the law sees the measurement of this many ticks before.
    pub sensor_delay: i32,
}

impl Default for ControllerParams {
    fn default() -> Self {
        ControllerParams {
            law: LawParams {
                kind: ControllerKind::LqRvi,
                form: RviForm::Recursive,
                ka: 8.18,
                alpha_max: 36.8,
                delta_max: 25.6,
                thd_max: 1.0,
                thdd_max: 10.0,
                t: 0.002,
                u_max: 12.0,
                anti_windup: AntiWindup::Clamping,
                t_track: T_TRACK,
            },
            gain_source: GainSource::Riccati,
            weights: Weights::PUBLISHED,
            design: DesignModel::TABLE1,
            explicit_k: K_PUBLISHED,
            measured_derivative: MeasuredDerivative::Inputs,
            tau: 0.02,
            reference_derivative: ReferenceDerivative::Backward,
            tau_r: 0.02,
            encoder_cpr: 0,
            sensor_delay: 0,
        }
    }
}

impl ControllerParams {
    /// The sensor delay in ticks (the declared bounds keep it in 0..=MAX_SENSOR_DELAY).
    #[inline]
    pub fn delay(&self) -> usize {
        usize::try_from(self.sensor_delay.clamp(0, super::delay::MAX_SENSOR_DELAY)).unwrap_or(0)
    }

    /// Checks what the declared bounds cannot; the error names the parameter.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("T", self.law.t),
            ("u_max", self.law.u_max),
            ("thd_max", self.law.thd_max),
            ("thdd_max", self.law.thdd_max),
            ("t_track", self.law.t_track),
        ];
        for (name, v) in positive {
            if v.is_nan() || v <= 0.0 {
                return Err(format!("parameter {name} = {v} must be > 0"));
            }
        }
        if self.gain_source == GainSource::Riccati {
            let d = &self.design;
            let design = [("Kt", d.kt), ("J", d.j), ("Rm", d.rm), ("Lm", d.lm), ("R", self.weights.r)];
            for (name, v) in design {
                if v.is_nan() || v <= 0.0 {
                    return Err(format!("parameter {name} = {v} must be > 0 for the Riccati design"));
                }
            }
        }
        if self.gain_source == GainSource::Explicit {
            if let Some(i) = self.explicit_k.iter().position(|k| !k.is_finite()) {
                return Err(format!("parameter {} is not finite", ["k_th", "k_thd", "k_thdd", "k_eps"][i]));
            }
        }
        Ok(())
    }
}
