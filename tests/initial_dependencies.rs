//! The InitialUnknowns' declared input dependencies against what the models do: perturb
//! each input in initialisation mode and see which outputs move. Every input that moves an
//! output is declared (no hidden algebraic loop), and every declared one moves it in some
//! configuration (no invented loop, which OMSimulator reported at initialisation).

use std::collections::BTreeSet;

use vtol_fmi::controller::law::ControllerKind;
use vtol_fmi::controller::params::{MeasuredDerivative, ReferenceDerivative};
use vtol_fmi::controller::LqRviController;
use vtol_fmi::fmu::dependencies::observed_initial_inputs;
use vtol_fmi::fmu::xml::initial_inputs;
use vtol_fmi::fmu::FmuModel;
use vtol_fmi::models::{visit_all, EachModel};
use vtol_fmi::scenario::ScenarioSignals;

/// Observed input dependencies of each output, united over `configs`, against the declared
/// ones: each observed one is declared and, when the configurations are `complete` (cover
/// every mode), each declared one is observed.
fn check<M: FmuModel>(configs: &[&dyn Fn(&mut M)]) {
    check_configs::<M>(configs, true)
}

fn check_configs<M: FmuModel>(configs: &[&dyn Fn(&mut M)], complete: bool) {
    for v in M::variables().iter().filter(|v| v.causality == vtol_fmi::fmu::Causality::Output) {
        let declared: BTreeSet<&str> = initial_inputs(v).iter().copied().collect();
        let mut seen = BTreeSet::new();
        for configure in configs {
            let observed = observed_initial_inputs::<M>(configure);
            let (_, inputs) = observed.iter().find(|(n, _)| *n == v.name).expect("output observed");
            for i in inputs {
                assert!(
                    declared.contains(i),
                    "{}.{}: moves with {i}, which it does not declare",
                    M::info().identifier,
                    v.name
                );
                seen.insert(*i);
            }
        }
        if complete {
            assert_eq!(seen, declared, "{}.{}: declared but never observed", M::info().identifier, v.name);
        }
    }
}

/// Every model of the crate's list in its default configuration: nothing moves an output
/// undeclared (that every declared input moves it needs each model's modes: below).
struct DefaultConfiguration(Vec<&'static str>);

impl EachModel for DefaultConfiguration {
    fn visit<M: FmuModel>(&mut self) {
        check_configs::<M>(&[&|_| {}], false);
        self.0.push(M::info().identifier);
    }
}

#[test]
fn every_models_initial_dependencies_are_the_true_ones() {
    let mut seen = DefaultConfiguration(Vec::new());
    visit_all(&mut seen);
    assert_eq!(seen.0.len(), 4, "{:?}", seen.0);
}

#[test]
fn plant_initial_dependencies_are_the_true_ones() {
    check::<vtol_fmi::plant::AeroPendulum>(&[&|_| {}]);
}

#[test]
fn signals_have_no_input() {
    assert!(ScenarioSignals::variables().iter().all(|v| v.causality != vtol_fmi::fmu::Causality::Input));
}

#[test]
fn controller_initial_dependencies_are_the_true_ones() {
    // LQI sees e directly; LQ-RVI with a gentle modulator (the published alpha_max makes
    // m ~ 1e-17 at these rates, below u's rounding) sees the reference derivatives, which
    // come from theta_ref (backward differences) or from their own inputs.
    check::<LqRviController>(&[
        &|_| {},
        &|c: &mut LqRviController| c.params.law.kind = ControllerKind::Lqi,
        // The LQI with anti-windup, saturated at t0 by a large integral gain, both guards.
        &|c: &mut LqRviController| {
            c.params.law.kind = ControllerKind::LqiAw;
            c.params.weights.q[3] = 1e6;
        },
        &|c: &mut LqRviController| {
            c.params.law.kind = ControllerKind::LqiAw;
            c.params.law.anti_windup = vtol_fmi::controller::law::AntiWindup::BackCalculation;
            c.params.weights.q[3] = 1e6;
        },
        &|c: &mut LqRviController| {
            c.params.reference_derivative = ReferenceDerivative::Inputs;
            c.params.measured_derivative = MeasuredDerivative::Inputs;
            c.params.law.alpha_max = 0.01;
        },
        // thref_dot from theta_ref, thetadot from theta (backward differences: rates of
        // the order of 1/T, so the scales of alpha and delta widen to match).
        &|c: &mut LqRviController| {
            c.params.measured_derivative = MeasuredDerivative::Backward;
            c.params.law.alpha_max = 0.01;
            c.params.law.thd_max = 200.0;
            c.params.law.thdd_max = 1e5;
        },
    ]);
}

#[test]
fn loop_initial_dependencies_are_the_true_ones() {
    use vtol_fmi::closed_loop::{AeroPendulumLoop, LoopScenario};
    // The external inputs reach the tick at t0 when the scenario says external: LQI sees e
    // directly; LQ-RVI with a gentle modulator (as for the controller above) shows the
    // reference through m as well.
    let external = |l: &mut AeroPendulumLoop| l.settings.scenario = LoopScenario::External;
    check::<AeroPendulumLoop>(&[
        &|_| {},
        &external,
        &|l: &mut AeroPendulumLoop| {
            external(l);
            l.controller.params.law.kind = ControllerKind::Lqi;
        },
        &|l: &mut AeroPendulumLoop| {
            external(l);
            l.controller.params.law.alpha_max = 0.01;
            l.controller.params.law.thd_max = 200.0;
            l.controller.params.law.thdd_max = 1e5;
        },
    ]);
}
