//! The loop's two choices that belong to no single model: the preset (the plant's strength
//! with the controller's gains for it, SPEC.md section 2) and the scenario, which may also be
//! the loop's inputs.

use crate::arm::MotorArm;
use crate::controller::params::K_PUBLISHED;
use crate::scenario::ScenarioId;

/// The actuator-strength factor of the calibrated preset (SPEC.md section 2).
pub const CALIBRATION: f64 = 7.14;

crate::fmi_enum! {
    /// Which plant strength and gains.
    pub enum Preset: "Preset" {
        /// Kt_eff = 0.20706 in the plant, K_pub / 7.14 in the controller.
        #[default]
        Calibrated = "calibrated": "Kt = 0.20706 in the plant, the gains K_pub / 7.14 (SPEC.md section 2)",
        /// Table 1 as printed with the sign-corrected published gains.
        Table1 = "table1": "Table 1 as printed, the sign-corrected published gains K_pub (60 deg is infeasible)",
        /// The parameters Kt and k_th..k_eps as given.
        Custom = "custom": "the parameters Kt and k_th, k_thd, k_thdd, k_eps as given",
    }
}

impl Preset {
    /// The plant's torque constant (None: the user's, `custom`).
    pub fn kt(self) -> Option<f64> {
        match self {
            Preset::Calibrated => Some(MotorArm::CALIBRATED.kt),
            Preset::Table1 => Some(MotorArm::TABLE1.kt),
            Preset::Custom => None,
        }
    }

    /// The controller's explicit gains: K_pub, divided by 7.14 when calibrated (None: custom).
    pub fn gains(self) -> Option<[f64; 4]> {
        match self {
            Preset::Calibrated => Some(K_PUBLISHED.map(|k| k / CALIBRATION)),
            Preset::Table1 => Some(K_PUBLISHED),
            Preset::Custom => None,
        }
    }
}

crate::fmi_enum! {
    /// Which experiment, or the loop's inputs in place of the signals.
    pub enum LoopScenario: "LoopScenario" {
        /// +60 deg step.
        #[default]
        A = "A": "+60 deg step",
        /// A with 0.15 kg added at the arm.
        B = "B": "A with m_p = 0.15 kg added at the arm",
        /// A with held Gaussian noise on e.
        C = "C": "A with held Gaussian noise on e (golden noise_C)",
        /// A with +1 V / -1 V actuator pulses.
        D = "D": "A with +1 V at 20 s and -1 V at 40 s for 0.1 s on u_dist",
        /// A with the payload torque from 30 s.
        E = "E": "A with the payload torque -m_p g l_p sin(theta_ref) from 30 s",
        /// +60 deg, then +30 deg more at 30 s.
        F = "F": "+60 deg, then +30 deg more at 30 s",
        /// The inputs theta_ref_ext, u_dist_ext, tau_d_ext and e_noise_ext.
        External = "external": "theta_ref, u_dist, tau_d and e_noise from the inputs *_ext, sampled at the instants",
    }
}

impl LoopScenario {
    /// The experiment (None: the inputs).
    pub fn experiment(self) -> Option<ScenarioId> {
        match self {
            LoopScenario::A => Some(ScenarioId::A),
            LoopScenario::B => Some(ScenarioId::B),
            LoopScenario::C => Some(ScenarioId::C),
            LoopScenario::D => Some(ScenarioId::D),
            LoopScenario::E => Some(ScenarioId::E),
            LoopScenario::F => Some(ScenarioId::F),
            LoopScenario::External => None,
        }
    }

    /// The loop's scenario for an experiment.
    pub fn of(id: ScenarioId) -> LoopScenario {
        LoopScenario::ALL.iter().copied().find(|s| s.experiment() == Some(id)).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_experiment_has_its_item_with_the_same_letter() {
        for id in ScenarioId::ALL {
            let s = LoopScenario::of(*id);
            assert_eq!((s.experiment(), s.name()), (Some(*id), id.letter()));
        }
        assert_eq!(LoopScenario::External.experiment(), None);
        assert_eq!(Preset::Calibrated.gains().map(|k| k[0]), Some(9.57 / 7.14));
    }
}
