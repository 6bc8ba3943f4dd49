//! The exact Jacobian's sparsity (what fmi2GetDirectionalDerivative computes) against the
//! declared ModelStructure, in every mode of the plant: each nonzero partial derivative at a
//! spread of operating points is declared, and each declared dependency is nonzero at some
//! point of some mode (`fmu build` checks the first half on the default mode alone).

use vtol_fmi::fmu::sparsity::{declared, observed, Unknown};
use vtol_fmi::fmu::FmuModel;
use vtol_fmi::plant::params::GravityModel;
use vtol_fmi::plant::AeroPendulum;

/// What sets a mode up on a fresh plant.
type Configure = Box<dyn Fn(&mut AeroPendulum)>;

/// The modes of the plant's derivative function: linear or sin gravity, the dead zone (points
/// inside and outside it), Coulomb friction and stiction (sliding and stuck).
fn modes() -> Vec<(&'static str, Configure)> {
    vec![
        ("linear", Box::new(|_| {})),
        ("sin gravity", Box::new(|m| m.params.gravity = GravityModel::Sin)),
        ("dead zone 0.8 V", Box::new(|m| m.params.v_db = 0.8)),
        ("coulomb friction", Box::new(|m| m.params.tau_c = 0.01)),
        ("stiction", Box::new(|m| m.params.tau_s = 5.0)),
    ]
}

#[test]
fn every_nonzero_partial_is_declared_and_every_declared_one_occurs() {
    let declared = declared::<AeroPendulum>();
    let mut union: Vec<Unknown> = declared.iter().map(|u| Unknown { knowns: Vec::new(), ..u.clone() }).collect();
    for (mode, configure) in modes() {
        let seen = observed::<AeroPendulum>(configure.as_ref(), 24).expect("the Jacobian at every point");
        for ((s, d), all) in seen.iter().zip(&declared).zip(&mut union) {
            for k in &s.knowns {
                assert!(
                    d.knowns.contains(k),
                    "{mode}: d {} / d {k} is nonzero but {} (as {}) does not declare {k}",
                    s.name,
                    s.name,
                    s.role
                );
                if !all.knowns.contains(k) {
                    all.knowns.push(k);
                }
            }
        }
    }
    for (all, d) in union.iter_mut().zip(&declared) {
        all.knowns.sort_by_key(|n| d.knowns.iter().position(|m| m == n));
        assert_eq!(all.knowns, d.knowns, "{} (as {}): declared but zero at every point of every mode", d.name, d.role);
    }
    // The fixture exercises what it claims: the dead zone and stiction zero some partials.
    let stuck = observed::<AeroPendulum>(&|m| m.params.tau_s = 50.0, 4).expect("stuck");
    let thetaddot = stuck.iter().find(|u| u.name == "thetaddot" && u.role == "derivative").expect("thetaddot");
    assert!(thetaddot.knowns.is_empty(), "a stuck arm's acceleration moves with {:?}", thetaddot.knowns);
}

#[test]
fn the_build_check_evaluates_the_plants_jacobian() {
    // What `fmu-build xml/doc/build` run (an undeclared partial is refused: see the unit test
    // in src/fmu/sparsity.rs): here it evaluates the plant's pairs and finds nothing hidden.
    let n = vtol_fmi::fmu::declaration::check_declaration::<AeroPendulum>().expect("the plant's declaration");
    assert!(n > 8 * 6, "the Jacobian pairs were evaluated ({n} checks)");
    assert!(AeroPendulum::capabilities().provides_directional_derivative());
}
