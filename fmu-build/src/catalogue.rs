//! The FMUs this project ships: where each binary comes from and its modelDescription.

use vtol_fmi::fmi2::docs::{html_page, variable_table};
use vtol_fmi::fmi2::model_description::model_description;
use vtol_fmi::fmi2::FmuModel;

use crate::icon::Icon;

/// One FMU to build and package.
pub struct FmuSpec {
    /// modelIdentifier, also the archive and binary name.
    pub identifier: &'static str,
    /// The Cargo package of its cdylib.
    pub package: &'static str,
    /// The cdylib's library name (`lib<name>.so` in the target directory).
    pub lib_name: &'static str,
    /// Generates its modelDescription.xml from the model's declaration.
    pub xml: fn() -> String,
    /// Generates the README table of its variables from the same declaration.
    pub doc: fn() -> String,
    /// Generates its `documentation/index.html` from the same declaration.
    pub html: fn() -> String,
    /// What its `model.png` shows.
    pub icon: Icon,
}

fn xml_of<M: FmuModel>() -> String {
    model_description::<M>()
}

/// Every FMU, in build order.
pub fn all() -> Vec<FmuSpec> {
    vec![
        FmuSpec {
            identifier: "AeroPendulum",
            package: "aero-pendulum-fmu",
            lib_name: "aero_pendulum",
            xml: xml_of::<vtol_fmi::plant::AeroPendulum>,
            doc: variable_table::<vtol_fmi::plant::AeroPendulum>,
            html: html_page::<vtol_fmi::plant::AeroPendulum>,
            icon: Icon::Arm,
        },
        FmuSpec {
            identifier: "LqRviController",
            package: "lq-rvi-controller-fmu",
            lib_name: "lq_rvi_controller",
            xml: xml_of::<vtol_fmi::controller::LqRviController>,
            doc: variable_table::<vtol_fmi::controller::LqRviController>,
            html: html_page::<vtol_fmi::controller::LqRviController>,
            icon: Icon::Controller,
        },
        FmuSpec {
            identifier: "ScenarioSignals",
            package: "scenario-signals-fmu",
            lib_name: "scenario_signals",
            xml: xml_of::<vtol_fmi::scenario::ScenarioSignals>,
            doc: variable_table::<vtol_fmi::scenario::ScenarioSignals>,
            html: html_page::<vtol_fmi::scenario::ScenarioSignals>,
            icon: Icon::Signals,
        },
        FmuSpec {
            identifier: "RigAdapter",
            package: "rig-adapter-fmu",
            lib_name: "rig_adapter_fmu",
            xml: xml_of::<rig_adapter::model::RigAdapter>,
            doc: variable_table::<rig_adapter::model::RigAdapter>,
            html: html_page::<rig_adapter::model::RigAdapter>,
            icon: Icon::Rig,
        },
    ]
}
