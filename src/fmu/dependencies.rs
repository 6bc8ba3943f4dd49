//! What a model's outputs actually depend on in initialisation mode, observed by
//! perturbing each input: the tests hold the declared InitialUnknowns dependencies
//! (`model_description::initial_inputs`) against it.

use super::model::{FmuModel, ModelEnv};
use super::variables::{Access, Causality};

/// For each output of `M` (after `configure` on a fresh model, before initialisation), the
/// inputs whose perturbation moves it, in declaration order.
pub fn observed_initial_inputs<M: FmuModel>(configure: impl Fn(&mut M)) -> Vec<(&'static str, Vec<&'static str>)> {
    let vars = M::variables();
    let read = |m: &M| -> Vec<u64> {
        vars.iter()
            .map(|v| match &v.access {
                Access::Real { get, .. } if v.causality == Causality::Output => get(m).to_bits(),
                Access::Integer { get, .. } if v.causality == Causality::Output => get(m) as u64,
                _ => 0,
            })
            .collect()
    };
    let mut moved: Vec<Vec<&'static str>> = vec![Vec::new(); vars.len()];
    for input in vars.iter().filter(|v| v.causality == Causality::Input) {
        let Access::Real { get, set: Some(set) } = &input.access else { continue };
        let mut m = M::new(&ModelEnv::default());
        configure(&mut m);
        // Every input away from 0 (where modulators and switches are flat), with mixed
        // signs so that sign-dependent terms (the braking term) are on.
        for (k, other) in vars.iter().filter(|v| v.causality == Causality::Input).enumerate() {
            if let Access::Real { set: Some(s), .. } = &other.access {
                s(&mut m, if k % 2 == 0 { 0.3 + 0.1 * k as f64 } else { -0.2 - 0.1 * k as f64 });
            }
        }
        let before = read(&m);
        let x = get(&m);
        set(&mut m, x + 0.137);
        let after = read(&m);
        for (j, (a, b)) in before.iter().zip(&after).enumerate() {
            if a != b {
                moved[j].push(input.name);
            }
        }
    }
    vars.iter().zip(moved).filter(|(v, _)| v.causality == Causality::Output).map(|(v, m)| (v.name, m)).collect()
}
