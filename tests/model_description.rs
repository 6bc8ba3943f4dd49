//! modelDescription.xml: the committed file is what the code generates (drift test), the
//! packaged archive carries exactly it, and the fmi-rs validator finds no problem.

mod common;

use std::path::PathBuf;

use common::dist_fmu;
use fmi_rs::fmi2::builder::FMU2Builder;
use vtol_fmi::controller::LqRviController;
use vtol_fmi::fmi2::model_description::model_description;
use vtol_fmi::plant::AeroPendulum;

fn committed(id: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("modelDescription").join(format!("{id}.xml"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every packed FMU carries the committed modelDescription.xml (which fmu-build's catalogue
/// test holds to the code) and its binary, and the fmi-rs validator finds no problem.
#[test]
fn every_packed_description_is_the_committed_one_and_valid() {
    let catalogue = common::catalogue();
    assert!(catalogue.len() >= 4);
    for (id, _) in catalogue {
        let builder = FMU2Builder::new(&dist_fmu(&id)).expect("unzip and parse");
        let packed = std::fs::read_to_string(builder.unzipdir.path().join("modelDescription.xml")).unwrap();
        assert!(packed == committed(&id), "dist/{id}.fmu packs another modelDescription.xml than the committed one");
        assert!(builder.unzipdir.path().join(format!("binaries/linux64/{id}.so")).exists());
        let problems = builder.model_description.validate();
        let text: Vec<&str> = problems.iter().map(|p| p.message.as_str()).collect();
        assert!(problems.is_empty(), "{id}: fmi-rs validator: {text:#?}");
    }
}

#[test]
fn controller_declares_its_sampled_outputs_and_calculated_gains() {
    let xml = model_description::<LqRviController>();
    // After initialisation u (index 8) changes only in fmi2DoStep (SPEC.md section 6): no
    // input at the same communication point moves it.
    assert!(xml.contains("<Unknown index=\"8\" dependencies=\"\"/>"), "{xml}");
    // In initialisation mode it is the tick at t0 of all seven inputs and the parameters
    // (indices 18..47, and sensor_delay, anti_windup and t_track, appended last at 53..55);
    // e of theta_ref, theta and e_noise only.
    let params: Vec<String> = (18..=47).chain(53..=55).map(|i| i.to_string()).collect();
    let params = params.join(" ");
    assert!(xml.contains(&format!("<Unknown index=\"8\" dependencies=\"1 2 3 4 5 6 7 {params}\"/>")), "{xml}");
    assert!(xml.contains(&format!("<Unknown index=\"10\" dependencies=\"1 2 5 {params}\"/>")), "{xml}");
    assert_eq!(xml.matches("causality=\"calculatedParameter\"").count(), 5);
    assert!(xml.contains("stepSize=\"0.002\""));
}

#[test]
fn every_output_declares_its_dependencies_and_every_input_a_start() {
    let xml = model_description::<AeroPendulum>();
    // With continuous states (Model Exchange) the states are knowns: theta, thetadot and I
    // (indices 4, 5, 7) are states and depend on themselves only, on no input; thetaddot on
    // the three states and tau_d (index 3).
    assert!(xml.contains("<Outputs>\n      <Unknown index=\"4\" dependencies=\"4\"/>"), "{xml}");
    assert!(xml.contains("<Unknown index=\"5\" dependencies=\"5\"/>"), "{xml}");
    assert!(xml.contains("<Unknown index=\"6\" dependencies=\"3 4 5 7\"/>"), "{xml}");
    assert!(xml.contains("<Unknown index=\"7\" dependencies=\"7\"/>"), "{xml}");
    // Derivatives: der(theta) = thetadot, der(thetadot) = thetaddot, der(I) of I, u, u_dist.
    assert!(
        xml.contains(
            "<Derivatives>\n      <Unknown index=\"5\" dependencies=\"5\"/>\n      <Unknown index=\"6\" \
             dependencies=\"3 4 5 7\"/>\n      <Unknown index=\"25\" dependencies=\"1 2 7\"/>\n    </Derivatives>"
        ),
        "{xml}"
    );
    assert!(xml.contains("derivative=\"4\"") && xml.contains("derivative=\"5\"") && xml.contains("derivative=\"7\""));
    let inputs = xml.matches("causality=\"input\"").count();
    assert_eq!(inputs, 3);
}
