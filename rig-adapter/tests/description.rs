//! RigAdapter's committed modelDescription.xml and README table are what the code generates.

use rig_adapter::model::RigAdapter;
use vtol_fmi::fmi2::docs::variable_table;
use vtol_fmi::fmi2::model_description::model_description;

fn root_file(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn committed_description_is_the_generated_one() {
    assert!(
        root_file("modelDescription/RigAdapter.xml") == model_description::<RigAdapter>(),
        "modelDescription/RigAdapter.xml drifted: run `cargo run --release -p fmu-build -- xml --write`"
    );
    let xml = model_description::<RigAdapter>();
    assert!(xml.contains("canGetAndSetFMUstate=\"false\"") && xml.contains("canSerializeFMUstate=\"false\""));
}

#[test]
fn readme_table_is_the_generated_one() {
    let block = format!("<!-- variables:RigAdapter -->\n{}<!-- /variables -->", variable_table::<RigAdapter>());
    assert!(root_file("README.md").contains(&block), "README.md's RigAdapter table drifted");
}

#[test]
fn esc_mode_round_trips_every_item() {
    assert_eq!(vtol_fmi::fmi2::enumeration::check_round_trip::<RigAdapter>(), Ok(3));
    for (i, m) in rig_adapter::params::EscMode::ALL.iter().enumerate() {
        assert_eq!(rig_adapter::params::EscMode::from_item(i as i32 + 1), Some(*m));
    }
}

#[test]
fn initial_outputs_depend_on_no_input_as_declared() {
    // Before the port opens the outputs are the rig's last reading; no input moves them.
    for (name, moved) in vtol_fmi::fmi2::dependencies::observed_initial_inputs::<RigAdapter>(|_| {}) {
        assert!(moved.is_empty(), "{name} moves with {moved:?}");
    }
    let xml = model_description::<RigAdapter>();
    for v in <RigAdapter as vtol_fmi::fmi2::FmuModel>::variables() {
        assert!(vtol_fmi::fmi2::model_description::initial_inputs(v).is_empty(), "{}", v.name);
    }
    assert!(xml.contains("<InitialUnknowns>"));
}
