//! The parameter sets of a run: preset (SPEC.md section 2), controller, scenario.

use vtol_fmi::controller::params::{GainSource, K_PUBLISHED};
use vtol_fmi::scenario::Scenario;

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

/// Which plant the loop closes around (SPEC.md section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum PlantModel {
    /// The linear model of Eq. 10, exact sensor, no delay (the reproduction's plant).
    #[default]
    Linear,
    /// SPEC.md's rig-like plant: sin gravity, Coulomb friction tau_c = 0.03 N m and Karnopp
    /// stiction tau_s = 0.05 N m, a 0.5 V motor dead zone, the controller reading a 2400
    /// counts/rev encoder through a dirty derivative (tau = 20 ms, twice), and one sample of
    /// computation and transport delay, which is what the Jacobi master gives (u computed at
    /// t_k from the outputs at t_k reaches the plant's input for the step after t_k + T).
    RigLike,
}

/// The rig-like plant's friction (N m), dead zone (V), counts per revolution, filter (s).
pub const RIG_LIKE_TAU_C: f64 = 0.03;
/// See RIG_LIKE_TAU_C.
pub const RIG_LIKE_TAU_S: f64 = 0.05;
/// See RIG_LIKE_TAU_C.
pub const RIG_LIKE_V_DB: f64 = 0.5;
/// See RIG_LIKE_TAU_C.
pub const RIG_LIKE_CPR: f64 = 2400.0;
/// See RIG_LIKE_TAU_C.
pub const RIG_LIKE_TAU: f64 = 0.02;

impl PlantModel {
    /// Every model.
    pub const ALL: [PlantModel; 2] = [PlantModel::Linear, PlantModel::RigLike];

    /// The model named `name` (the command line's word).
    pub fn from_name(name: &str) -> Option<PlantModel> {
        PlantModel::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The word the command line and the reports use.
    pub fn name(self) -> &'static str {
        match self {
            PlantModel::Linear => "linear",
            PlantModel::RigLike => "rig-like",
        }
    }

    /// The plant's start values for this model (after the preset's).
    pub fn plant_params(self) -> Vec<(&'static str, f64)> {
        match self {
            PlantModel::Linear => vec![],
            PlantModel::RigLike => vec![
                ("gravity", f64::from(vtol_fmi::plant::params::GravityModel::Sin.item())),
                ("tau_c", RIG_LIKE_TAU_C),
                ("tau_s", RIG_LIKE_TAU_S),
                ("v_db", RIG_LIKE_V_DB),
            ],
        }
    }

    /// The controller's start values for this model (its sensor path), for both laws.
    pub fn controller_params(self) -> Vec<(&'static str, f64)> {
        match self {
            PlantModel::Linear => vec![],
            PlantModel::RigLike => vec![
                ("encoder_cpr", RIG_LIKE_CPR),
                ("derivative_source", f64::from(vtol_fmi::controller::params::MeasuredDerivative::Dirty.item())),
                ("tau", RIG_LIKE_TAU),
            ],
        }
    }

    /// The master that gives this model's delay: the rig-like plant's one sample is Jacobi's
    /// (either start-up of it; Jacobi's own unless the zero start is chosen).
    pub fn master(self, chosen: super::cosim::Master) -> super::cosim::Master {
        use super::cosim::Master;
        match (self, chosen) {
            (PlantModel::Linear, _) | (PlantModel::RigLike, Master::JacobiZeroStart) => chosen,
            (PlantModel::RigLike, _) => Master::Jacobi,
        }
    }
}

/// Which law: the model's own enumeration (its item names are the command line's words).
pub use vtol_fmi::controller::law::ControllerKind as Controller;
/// Which reading of Eq. 37: the model's own enumeration.
pub use vtol_fmi::controller::law::RviForm;

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 2] = [Preset::Calibrated, Preset::Table1];

    /// The preset named `name` (the command line's word).
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The same preset as the loop FMU declares it (its numbers are stated there once).
    pub fn model(self) -> vtol_fmi::closed_loop::Preset {
        match self {
            Preset::Calibrated => vtol_fmi::closed_loop::Preset::Calibrated,
            Preset::Table1 => vtol_fmi::closed_loop::Preset::Table1,
        }
    }

    /// The plant torque constant.
    pub fn kt(self) -> f64 {
        self.model().kt().unwrap_or(KT_CALIBRATED)
    }

    /// The controller gains: K_pub, divided by 7.14 when calibrated.
    pub fn gains(self) -> [f64; 4] {
        self.model().gains().unwrap_or(K_PUBLISHED)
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
