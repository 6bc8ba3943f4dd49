//! The FMUs this project ships, listed once: where each binary comes from, its
//! modelDescription, docs and icon, and whether it drives hardware. `fmu-build` iterates it,
//! and `build` writes it to `dist/catalogue.json`, which the hardening tests, the drift
//! tests and the Python tests read. Adding an FMU: the model, one `export_fmu!` line in its
//! crate, one entry here.

use vtol_fmi::fmi2::model_description::model_description;
use vtol_fmi::fmu::docs::{html_page, variable_table};
use vtol_fmi::fmu::FmuModel;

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
    /// Checks the declaration's cross-references (names, states, derivatives) first.
    pub check: fn() -> Result<usize, String>,
    /// Generates the reference table of its variables from the same declaration.
    pub doc: fn() -> String,
    /// Generates its `documentation/index.html` from the same declaration.
    pub html: fn() -> String,
    /// What its `model.png` shows.
    pub icon: Icon,
    /// Whether it drives hardware (the tests cannot initialise it without a rig).
    pub rig: bool,
    /// The same model as an FMI 3.0 FMU.
    pub fmi3: Fmi3Spec,
}

/// The FMI 3.0 binary and descriptions of an FMU (`dist/fmi3/<identifier>.fmu`).
pub struct Fmi3Spec {
    /// The Cargo package of its cdylib.
    pub package: &'static str,
    /// The cdylib's library name.
    pub lib_name: &'static str,
    /// Generates its FMI 3.0 modelDescription.xml from the model's declaration.
    pub xml: fn() -> String,
    /// Generates its terminalsAndIcons.xml (None: the model has no terminal).
    pub terminals: fn() -> Option<String>,
}

fn fmi3_of<M: FmuModel>(package: &'static str, lib_name: &'static str) -> Fmi3Spec {
    Fmi3Spec {
        package,
        lib_name,
        xml: vtol_fmi::fmi3::model_description::model_description::<M>,
        terminals: vtol_fmi::fmi3::model_description::terminals_and_icons::<M>,
    }
}

/// Every FMU's declaration checked (`xml`, `doc` and `build` refuse to write from one that
/// names a variable it does not have).
pub fn check_all(specs: &[FmuSpec]) -> Result<(), String> {
    for s in specs {
        (s.check)().map_err(|e| format!("the declaration of {}: {e}", s.identifier))?;
    }
    Ok(())
}

/// `dist/catalogue.json`: identifier and rig flag of every FMU, for the tests.
pub fn manifest(specs: &[FmuSpec]) -> String {
    let entries: Vec<serde_json::Value> =
        specs.iter().map(|s| serde_json::json!({"identifier": s.identifier, "rig": s.rig})).collect();
    let mut text = serde_json::to_string_pretty(&entries).unwrap_or_else(|_| "[]".into());
    text.push('\n');
    text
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
            check: vtol_fmi::fmu::declaration::check_declaration::<vtol_fmi::plant::AeroPendulum>,
            doc: variable_table::<vtol_fmi::plant::AeroPendulum>,
            html: html_page::<vtol_fmi::plant::AeroPendulum>,
            icon: Icon::Arm,
            rig: false,
            fmi3: fmi3_of::<vtol_fmi::plant::AeroPendulum>("aero-pendulum-fmi3", "aero_pendulum_fmi3"),
        },
        FmuSpec {
            identifier: "LqRviController",
            package: "lq-rvi-controller-fmu",
            lib_name: "lq_rvi_controller",
            xml: xml_of::<vtol_fmi::controller::LqRviController>,
            check: vtol_fmi::fmu::declaration::check_declaration::<vtol_fmi::controller::LqRviController>,
            doc: variable_table::<vtol_fmi::controller::LqRviController>,
            html: html_page::<vtol_fmi::controller::LqRviController>,
            icon: Icon::Controller,
            rig: false,
            fmi3: fmi3_of::<vtol_fmi::controller::LqRviController>("lq-rvi-controller-fmi3", "lq_rvi_controller_fmi3"),
        },
        FmuSpec {
            identifier: "ScenarioSignals",
            package: "scenario-signals-fmu",
            lib_name: "scenario_signals",
            xml: xml_of::<vtol_fmi::scenario::ScenarioSignals>,
            check: vtol_fmi::fmu::declaration::check_declaration::<vtol_fmi::scenario::ScenarioSignals>,
            doc: variable_table::<vtol_fmi::scenario::ScenarioSignals>,
            html: html_page::<vtol_fmi::scenario::ScenarioSignals>,
            icon: Icon::Signals,
            rig: false,
            fmi3: fmi3_of::<vtol_fmi::scenario::ScenarioSignals>("scenario-signals-fmi3", "scenario_signals_fmi3"),
        },
        FmuSpec {
            identifier: "RigAdapter",
            package: "rig-adapter-fmu",
            lib_name: "rig_adapter_fmu",
            xml: xml_of::<rig_adapter::model::RigAdapter>,
            check: vtol_fmi::fmu::declaration::check_declaration::<rig_adapter::model::RigAdapter>,
            doc: variable_table::<rig_adapter::model::RigAdapter>,
            html: html_page::<rig_adapter::model::RigAdapter>,
            icon: Icon::Rig,
            rig: true,
            fmi3: fmi3_of::<rig_adapter::model::RigAdapter>("rig-adapter-fmi3", "rig_adapter_fmi3"),
        },
    ]
}

/// The book's reference page of an FMU, relative to the workspace root.
pub fn reference_page(identifier: &str) -> String {
    format!("docs/book/src/reference/{identifier}.md")
}

/// The variable table of an FMU between its markers, as the reference page carries it.
pub fn table_block(s: &FmuSpec) -> String {
    format!("<!-- variables:{} -->\n{}<!-- /variables -->", s.identifier, (s.doc)())
}

/// `page` with the table between the FMU's markers replaced by the generated one.
pub fn with_table(page: &str, s: &FmuSpec) -> Option<String> {
    let open = format!("<!-- variables:{} -->", s.identifier);
    let start = page.find(&open)?;
    let end = start + page[start..].find("<!-- /variables -->")? + "<!-- /variables -->".len();
    Some(format!("{}{}{}", &page[..start], table_block(s), &page[end..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root_file(name: &str) -> String {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(name);
        std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    }

    /// The committed modelDescription/ and the book's variable tables are what the code generates.
    #[test]
    fn committed_descriptions_and_reference_tables_do_not_drift() {
        for s in all() {
            let generated = (s.xml)();
            assert!(
                root_file(&format!("modelDescription/{}.xml", s.identifier)) == generated,
                "modelDescription/{}.xml drifted: run `cargo run --release -p fmu-build -- xml --write`",
                s.identifier
            );
            assert!(generated.contains(&format!("modelIdentifier=\"{}\"", s.identifier)), "{}", s.identifier);
            assert!(
                root_file(&format!("modelDescription/fmi3/{}.xml", s.identifier)) == (s.fmi3.xml)(),
                "modelDescription/fmi3/{}.xml drifted: run `cargo run --release -p fmu-build -- xml --write`",
                s.identifier
            );
            if let Some(t) = (s.fmi3.terminals)() {
                let committed = root_file(&format!("modelDescription/fmi3/{}.terminalsAndIcons.xml", s.identifier));
                assert!(committed == t, "the terminalsAndIcons.xml of {} drifted", s.identifier);
            }
            let page = root_file(&reference_page(s.identifier));
            assert!(
                page.contains(&table_block(&s)),
                "{}'s table drifted: run `cargo run --release -p fmu-build -- doc --write`",
                reference_page(s.identifier)
            );
        }
    }

    #[test]
    fn every_declaration_names_only_its_own_variables() {
        // The counts are the cross-references each declaration makes (units, derivatives,
        // dependencies, continuous states): a change in one is a change to its ModelStructure.
        let counts: Vec<(&str, usize)> = all()
            .iter()
            .map(|s| (s.identifier, (s.check)().unwrap_or_else(|e| panic!("{}: {e}", s.identifier))))
            .collect();
        assert!(counts.iter().all(|(_, n)| *n > 0), "{counts:?}");
        check_all(&all()).expect("every declaration checks");
    }

    #[test]
    fn identifiers_are_unique_and_one_fmu_is_the_rig() {
        let specs = all();
        let mut ids: Vec<&str> = specs.iter().map(|s| s.identifier).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), specs.len());
        assert_eq!(specs.iter().filter(|s| s.rig).map(|s| s.identifier).collect::<Vec<_>>(), ["RigAdapter"]);
        assert!(manifest(&specs).contains("\"rig\": true"));
    }
}
