//! The parameter sets of a run: preset (SPEC.md section 2), controller, scenario.

use vtol_fmi::controller::params::{GainSource, K_PUBLISHED};
use vtol_fmi::scenario::Scenario;

/// The actuator-strength factor of the calibrated preset (SPEC.md section 2).
pub const CALIBRATION: f64 = 7.14;
/// The calibrated plant torque constant 7.14 * 0.029, as the golden files write it.
pub const KT_CALIBRATED: f64 = vtol_fmi::arm::MotorArm::CALIBRATED.kt;

/// Which plant strength and gains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// Kt_eff = 0.20706 in the plant, K_pub / 7.14 in the controller (default).
    Calibrated,
    /// Table 1 as printed with the sign-corrected published gains (60 deg is infeasible).
    Table1,
}

/// Which law: the model's own enumeration (its item names are the command line's words).
pub use vtol_fmi::controller::law::ControllerKind as Controller;
/// Which reading of Eq. 37: the model's own enumeration.
pub use vtol_fmi::controller::law::RviForm;

impl Preset {
    /// The plant torque constant.
    pub fn kt(self) -> f64 {
        match self {
            Preset::Calibrated => KT_CALIBRATED,
            Preset::Table1 => vtol_fmi::arm::MotorArm::TABLE1.kt,
        }
    }

    /// The controller gains: K_pub, divided by 7.14 when calibrated.
    pub fn gains(self) -> [f64; 4] {
        match self {
            Preset::Calibrated => K_PUBLISHED.map(|k| k / CALIBRATION),
            Preset::Table1 => K_PUBLISHED,
        }
    }

    /// Name used in the report.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Calibrated => "calibrated",
            Preset::Table1 => "table1",
        }
    }
}

/// Start values of the plant (model or rig) for a scenario; each plant takes those it has.
/// The rig's rate estimates get a 20 ms low-pass: the gain on thetaddot amplifies the noise
/// of a twice-differenced encoder angle, and 5 ms (RIG.md's default) lets it shake the loop.
pub fn plant_params(preset: Preset, scenario: &Scenario) -> Vec<(&'static str, f64)> {
    vec![("Kt", preset.kt()), ("m_p", scenario.added_mass()), ("l_p", scenario.l_p), ("velocity_filter_tau", 0.02)]
}

/// Start values of the controller.
pub fn controller_params(preset: Preset, controller: Controller, form: RviForm) -> Vec<(&'static str, f64)> {
    let k = preset.gains();
    vec![
        ("controller", f64::from(controller.item())),
        ("rvi_form", f64::from(form.item())),
        ("gain_source", f64::from(GainSource::Explicit.item())),
        ("k_th", k[0]),
        ("k_thd", k[1]),
        ("k_thdd", k[2]),
        ("k_eps", k[3]),
    ]
}

/// Start values of the signal source.
pub fn signal_params(scenario: &Scenario) -> Vec<(&'static str, f64)> {
    vec![("scenario", f64::from(scenario.id.item()))]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calibrated_gains_are_spec_values() {
        let want = [1.3403361344537816, 0.4565826330532213, 0.1512605042016807, -1.5742296918767509];
        assert_eq!(Preset::Calibrated.gains(), want);
    }
}
