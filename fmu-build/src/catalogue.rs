//! The FMUs this project ships, listed once: where each binary comes from, its
//! modelDescription, docs and icon, and whether it drives hardware. `fmu-build` iterates it,
//! and `build` writes it to `dist/catalogue.json`, which the hardening tests, the drift
//! tests and the Python tests read. Adding an FMU: the model, its two one-line crates
//! (`fmus/fmi2/<kebab-id>/`, `fmus/fmi3/<kebab-id>/`, whose package and library names follow
//! from the identifier), one entry here.

use vtol_fmi::fmi2::model_description::model_description;
use vtol_fmi::fmu::docs::{html_page, variable_table};
use vtol_fmi::fmu::FmuModel;

use crate::icon::Icon;

/// One FMU to build and package.
pub struct FmuSpec {
    /// modelIdentifier, also the archive and binary name (the model's `info().identifier`).
    pub identifier: &'static str,
    /// Generates its modelDescription.xml from the model's declaration.
    pub xml: fn() -> String,
    /// The same with its enumerations declared as Integers (`build --integer-enumerations`).
    pub xml_integer: fn() -> String,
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
    /// Whether it also runs as Model Exchange (its binaries export both interfaces).
    pub model_exchange: bool,
    /// The same model as an FMI 3.0 FMU.
    pub fmi3: Fmi3Spec,
}

/// The FMI 3.0 binary and descriptions of an FMU (`dist/fmi3/<identifier>.fmu`).
pub struct Fmi3Spec {
    /// Generates its FMI 3.0 modelDescription.xml from the model's declaration.
    pub xml: fn() -> String,
    /// Generates its terminalsAndIcons.xml (None: the model has no terminal).
    pub terminals: fn() -> Option<String>,
}

/// The standard of one of an FMU's two binaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0: `fmus/fmi2/<kebab-id>/`, package `<kebab-id>-fmu`.
    Fmi2,
    /// FMI 3.0: `fmus/fmi3/<kebab-id>/`, package `<kebab-id>-fmi3`.
    Fmi3,
}

impl Standard {
    fn suffix(self) -> &'static str {
        match self {
            Standard::Fmi2 => "fmu",
            Standard::Fmi3 => "fmi3",
        }
    }
}

/// "LqRviController" -> ["lq", "rvi", "controller"]: the identifier's words.
fn words(identifier: &str) -> Vec<String> {
    let mut words: Vec<String> = Vec::new();
    for c in identifier.chars() {
        match words.last_mut() {
            Some(w) if !c.is_ascii_uppercase() => w.push(c),
            _ => words.push(c.to_ascii_lowercase().to_string()),
        }
    }
    words
}

impl FmuSpec {
    /// The crate folder of its binary for `standard`, relative to the workspace root.
    pub fn crate_dir(&self, standard: Standard) -> String {
        let std = if standard == Standard::Fmi2 { "fmi2" } else { "fmi3" };
        format!("fmus/{std}/{}", words(self.identifier).join("-"))
    }

    /// The Cargo package of its binary for `standard` ("lq-rvi-controller-fmu").
    pub fn package(&self, standard: Standard) -> String {
        format!("{}-{}", words(self.identifier).join("-"), standard.suffix())
    }

    /// The cdylib's library name (`lib<name>.so` in the target directory): "lq_rvi_controller_fmu".
    pub fn lib_name(&self, standard: Standard) -> String {
        format!("{}_{}", words(self.identifier).join("_"), standard.suffix())
    }
}

/// The catalogue entry of `M`: everything but its icon and rig flag follows from the model.
fn spec<M: FmuModel>(icon: Icon, rig: bool) -> FmuSpec {
    FmuSpec {
        identifier: M::info().identifier,
        xml: model_description::<M>,
        xml_integer: integer_description::<M>,
        check: vtol_fmi::fmu::declaration::check_declaration::<M>,
        doc: variable_table::<M>,
        html: html_page::<M>,
        icon,
        rig,
        model_exchange: M::capabilities().model_exchange(),
        fmi3: fmi3_of::<M>(),
    }
}

fn integer_description<M: FmuModel>() -> String {
    vtol_fmi::fmi2::model_description::model_description_with::<M>(
        vtol_fmi::fmi2::model_description::Enumerations::AsIntegers,
    )
}

fn fmi3_of<M: FmuModel>() -> Fmi3Spec {
    Fmi3Spec {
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

/// `dist/catalogue.json`: identifier, rig and Model Exchange flags of every FMU, for the tests.
pub fn manifest(specs: &[FmuSpec]) -> String {
    let entries: Vec<serde_json::Value> = specs
        .iter()
        .map(|s| serde_json::json!({"identifier": s.identifier, "rig": s.rig, "model_exchange": s.model_exchange}))
        .collect();
    let mut text = serde_json::to_string_pretty(&entries).unwrap_or_else(|_| "[]".into());
    text.push('\n');
    text
}

/// Every FMU, in build order.
pub fn all() -> Vec<FmuSpec> {
    vec![
        spec::<vtol_fmi::plant::AeroPendulum>(Icon::Arm, false),
        spec::<vtol_fmi::controller::LqRviController>(Icon::Controller, false),
        spec::<vtol_fmi::scenario::ScenarioSignals>(Icon::Signals, false),
        spec::<rig_adapter::model::RigAdapter>(Icon::Rig, true),
        spec::<vtol_fmi::closed_loop::AeroPendulumLoop>(Icon::Loop, false),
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

    /// Each FMU's two crates are where the catalogue looks, named as it derives, with the
    /// shared strip script, a description that says which interfaces the binary exports, and
    /// the one export line of the model; and no crate under fmus/ is missing from the catalogue.
    #[test]
    fn every_fmu_crate_is_named_and_placed_as_the_catalogue_derives() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut expected = Vec::new();
        for s in all() {
            for (standard, label, export) in
                [(Standard::Fmi2, "FMI 2.0", "export_fmu!"), (Standard::Fmi3, "FMI 3.0", "export_fmi3!")]
            {
                let dir = s.crate_dir(standard);
                expected.push(dir.clone());
                let toml = root_file(&format!("{dir}/Cargo.toml"));
                let interfaces = if s.model_exchange { "Co-Simulation and Model Exchange" } else { "Co-Simulation" };
                for line in [
                    format!("name = \"{}\"", s.package(standard)),
                    format!("name = \"{}\"", s.lib_name(standard)),
                    format!("description = \"The {} FMU binary ({label} {interfaces})\"", s.identifier),
                    "build = \"../../strip_symbols.rs\"".to_string(),
                    "crate-type = [\"cdylib\"]".to_string(),
                ] {
                    assert!(toml.lines().any(|l| l == line), "{dir}/Cargo.toml lacks the line {line}");
                }
                // The FMI 2.0 Model Exchange functions come with `export_fmu_me!`.
                let export = if s.model_exchange && standard == Standard::Fmi2 { "export_fmu_me!" } else { export };
                let lib = root_file(&format!("{dir}/src/lib.rs"));
                let line = lib.lines().find(|l| l.contains(export)).unwrap_or_else(|| panic!("{dir}: no {export}"));
                assert!(line.ends_with(&format!("::{});", s.identifier)), "{dir} exports {line}");
            }
        }
        let mut found = Vec::new();
        for std in ["fmi2", "fmi3"] {
            for e in std::fs::read_dir(root.join("fmus").join(std)).expect("fmus/") {
                let name = e.expect("entry").file_name().to_string_lossy().into_owned();
                found.push(format!("fmus/{std}/{name}"));
            }
        }
        expected.sort();
        found.sort();
        assert_eq!(found, expected, "the crates under fmus/ and the catalogue's FMUs differ");
        assert_eq!(words("LqRviController"), ["lq", "rvi", "controller"]);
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
