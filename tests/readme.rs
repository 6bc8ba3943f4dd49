//! The README's variable tables are the ones generated from the declarations.

use vtol_fmi::controller::LqRviController;
use vtol_fmi::fmi2::docs::variable_table;
use vtol_fmi::fmi2::FmuModel;
use vtol_fmi::plant::AeroPendulum;
use vtol_fmi::scenario::ScenarioSignals;

fn check<M: FmuModel>() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let id = M::info().identifier;
    let block = format!("<!-- variables:{id} -->\n{}<!-- /variables -->", variable_table::<M>());
    assert!(readme.contains(&block), "README.md's table of {id} drifted: paste `cargo run -p fmu-build -- doc` output");
}

#[test]
fn readme_tables_match_the_code() {
    check::<AeroPendulum>();
    check::<LqRviController>();
    check::<ScenarioSignals>();
}
