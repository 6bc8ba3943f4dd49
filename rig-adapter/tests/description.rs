//! RigAdapter's declaration: its enumeration and its initial dependencies (fmu-build's
//! catalogue test holds the committed XML and the README table to the code).

use rig_adapter::model::RigAdapter;
use vtol_fmi::fmi2::model_description::model_description;

#[test]
fn esc_mode_round_trips_every_item() {
    assert_eq!(vtol_fmi::fmu::enumeration::check_round_trip::<RigAdapter>(), Ok(3));
    for (i, m) in rig_adapter::params::EscMode::ALL.iter().enumerate() {
        assert_eq!(rig_adapter::params::EscMode::from_item(i as i32 + 1), Some(*m));
    }
}

#[test]
fn initial_outputs_depend_on_no_input_as_declared() {
    // Before the port opens the outputs are the rig's last reading; no input moves them.
    for (name, moved) in vtol_fmi::fmu::dependencies::observed_initial_inputs::<RigAdapter>(|_| {}) {
        assert!(moved.is_empty(), "{name} moves with {moved:?}");
    }
    let xml = model_description::<RigAdapter>();
    for v in <RigAdapter as vtol_fmi::fmu::FmuModel>::variables() {
        assert!(vtol_fmi::fmu::xml::initial_inputs(v).is_empty(), "{}", v.name);
    }
    assert!(xml.contains("<InitialUnknowns>"));
}

#[test]
fn hardware_cannot_roll_back() {
    let xml = model_description::<RigAdapter>();
    assert!(xml.contains("canGetAndSetFMUstate=\"false\"") && xml.contains("canSerializeFMUstate=\"false\""));
}
