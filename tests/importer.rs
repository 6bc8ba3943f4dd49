//! The packaged FMUs loaded by a Rust importer (fmi-rs, the library behind fmusim): golden
//! trajectories, FMU state, reset, threads, a wrong GUID.

mod common;

use std::sync::Arc;

use common::{check_plant_case, dist_fmu, Golden, PlantCase, PLANT_CASES};
use fmi_rs::fmi2::builder::FMU2Builder;
use fmi_rs::fmi2::types::{fmi2FMUstate, fmi2Status};
use fmi_rs::fmi2::{CS, FMU2};

/// An instance with its unzipped archive (kept alive: it holds resources/).
struct Loaded {
    fmu: Arc<FMU2<CS>>,
    builder: FMU2Builder,
}

impl Loaded {
    fn new(name: &str) -> Loaded {
        Self::of("AeroPendulum", name)
    }

    fn of(fmu: &str, name: &str) -> Loaded {
        let builder = FMU2Builder::new(&dist_fmu(fmu)).expect("unzip and parse");
        let fmu = builder.instantiate_cs(name).expect("instantiate");
        Loaded { fmu, builder }
    }

    fn vr(&self, name: &str) -> u32 {
        self.builder.model_description.variable_by_name(name).expect("variable").valueReference
    }

    fn ok(&self, s: fmi2Status, what: &str) {
        assert_eq!(s, fmi2Status::Ok, "{what}");
    }

    fn start(&self, reals: &[(&str, f64)], ints: &[(&str, i32)]) {
        self.ok(self.fmu.setupExperiment(None, 0.0, None), "setup");
        self.ok(self.fmu.enterInitializationMode(), "enter");
        for (n, v) in reals {
            self.ok(self.fmu.setReal(&[self.vr(n)], &[*v]), n);
        }
        for (n, v) in ints {
            self.ok(self.fmu.setInteger(&[self.vr(n)], &[*v]), n);
        }
        self.ok(self.fmu.exitInitializationMode(), "exit");
    }

    fn outputs(&self, names: &[&str; 3]) -> [f64; 3] {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        let mut v = [0.0; 3];
        self.ok(self.fmu.getReal(&vrs, &mut v), "getReal");
        v
    }
}

fn run_case(l: &Loaded, case: &PlantCase, g: &Golden) -> Vec<[f64; 3]> {
    l.start(case.reals, case.ints);
    let t = g.param("T");
    let u = l.vr("u");
    let mut sim = Vec::new();
    for (k, vk) in g.column("V").iter().enumerate() {
        sim.push(l.outputs(&case.state_columns));
        l.ok(l.fmu.setReal(&[u], &[*vk]), "set u");
        l.ok(l.fmu.doStep(k as f64 * t, t, 1), "doStep");
    }
    sim
}

#[test]
fn packaged_plant_matches_every_golden_file() {
    for case in &PLANT_CASES {
        let g = Golden::load(case.file);
        let l = Loaded::new("golden");
        let sim = run_case(&l, case, &g);
        check_plant_case(case, &g, &sim);
    }
}

/// Steps `n` times from `k0` with a voltage sequence and returns theta, thetadot, I.
fn drive(l: &Loaded, k0: usize, n: usize) -> Vec<[u64; 3]> {
    let (u, t) = (l.vr("u"), 0.002);
    (k0..k0 + n)
        .map(|k| {
            let v = 8.0 * (k as f64 * 0.01).sin() + 2.0;
            l.ok(l.fmu.setReal(&[u], &[v]), "u");
            l.ok(l.fmu.doStep(k as f64 * t, t, 0), "step");
            l.outputs(&["theta", "thetadot", "I"]).map(f64::to_bits)
        })
        .collect()
}

#[test]
fn fmu_state_get_set_and_serialize_are_bit_identical() {
    let reals = [("Kt", 0.20706), ("tau_c", 0.01)];
    let l = Loaded::new("state");
    l.start(&reals, &[("gravity", vtol_fmi::plant::params::GravityModel::Sin.item())]);
    drive(&l, 0, 300);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    l.ok(l.fmu.getFMUstate(&mut state), "getFMUstate");
    let first = drive(&l, 300, 500);
    l.ok(l.fmu.setFMUstate(state), "setFMUstate");
    let again = drive(&l, 300, 500);
    assert_eq!(first, again, "continuing after set gives the same bits");

    let mut size = 0usize;
    l.ok(l.fmu.serializedFMUstateSize(state, &mut size), "size");
    let mut bytes = vec![0u8; size];
    l.ok(l.fmu.serializeFMUstate(state, &mut bytes), "serialize");
    l.ok(l.fmu.freeFMUstate(&mut state), "free");
    assert!(state.is_null());

    // Into a fresh instance of a fresh load of the archive.
    let other = Loaded::new("restored");
    other.start(&[], &[]);
    let mut restored: fmi2FMUstate = std::ptr::null_mut();
    other.ok(other.fmu.deSerializeFMUstate(&bytes, &mut restored), "deserialize");
    other.ok(other.fmu.setFMUstate(restored), "set restored");
    let third = drive(&other, 300, 500);
    assert_eq!(first, third, "a deserialized state continues bit-identically");
    other.ok(other.fmu.freeFMUstate(&mut restored), "free");
}

#[test]
fn reset_then_rerun_is_identical() {
    let l = Loaded::new("reset");
    l.start(&[("Kt", 0.20706), ("theta_0", 0.3)], &[]);
    let first = drive(&l, 0, 1000);
    l.ok(l.fmu.reset(), "reset");
    l.start(&[("Kt", 0.20706), ("theta_0", 0.3)], &[]);
    let second = drive(&l, 0, 1000);
    assert_eq!(first, second);
    // And reset restores the start values, not the ones set before it.
    l.ok(l.fmu.reset(), "reset");
    l.start(&[], &[]);
    assert_eq!(l.outputs(&["theta", "thetadot", "I"]), [0.0, 0.0, 0.0]);
}

/// Drives the controller with a varying measurement; returns u, eps, m bits per step.
fn drive_controller(l: &Loaded, k0: usize, n: usize) -> Vec<[u64; 3]> {
    let vrs: Vec<u32> = ["theta_ref", "theta", "thetadot", "thetaddot"].iter().map(|v| l.vr(v)).collect();
    let outs: Vec<u32> = ["u", "eps", "m"].iter().map(|v| l.vr(v)).collect();
    (k0..k0 + n)
        .map(|k| {
            let t = k as f64 * 0.002;
            let th = 1.0 - (-t).exp() * (3.0 * t).cos();
            l.ok(
                l.fmu.setReal(&vrs, &[std::f64::consts::FRAC_PI_3, th, 0.4 * (3.0 * t).sin(), 0.1 * t.cos()]),
                "inputs",
            );
            let mut y = [0.0; 3];
            l.ok(l.fmu.getReal(&outs, &mut y), "outputs");
            l.ok(l.fmu.doStep(t, 0.002, 0), "step");
            y.map(f64::to_bits)
        })
        .collect()
}

#[test]
fn controller_state_round_trips_and_reset_reruns_identically() {
    let l = Loaded::of("LqRviController", "ctrl");
    l.start(&[], &[("derivative_source", 3)]);
    drive_controller(&l, 0, 400);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    l.ok(l.fmu.getFMUstate(&mut state), "get");
    let first = drive_controller(&l, 400, 600);
    l.ok(l.fmu.setFMUstate(state), "set");
    assert_eq!(first, drive_controller(&l, 400, 600));
    let mut size = 0usize;
    l.ok(l.fmu.serializedFMUstateSize(state, &mut size), "size");
    let mut bytes = vec![0u8; size];
    l.ok(l.fmu.serializeFMUstate(state, &mut bytes), "serialize");
    l.ok(l.fmu.freeFMUstate(&mut state), "free");
    let other = Loaded::of("LqRviController", "ctrl2");
    other.start(&[], &[]);
    let mut restored: fmi2FMUstate = std::ptr::null_mut();
    other.ok(other.fmu.deSerializeFMUstate(&bytes, &mut restored), "deserialize");
    other.ok(other.fmu.setFMUstate(restored), "set restored");
    assert_eq!(first, drive_controller(&other, 400, 600), "continues bit-identically in a new instance");
    other.ok(other.fmu.freeFMUstate(&mut restored), "free");

    l.ok(l.fmu.reset(), "reset");
    l.start(&[], &[("derivative_source", 3)]);
    let a = drive_controller(&l, 0, 1000);
    l.ok(l.fmu.reset(), "reset");
    l.start(&[], &[("derivative_source", 3)]);
    assert_eq!(a, drive_controller(&l, 0, 1000));
}

#[test]
fn controller_gains_are_designed_at_initialisation() {
    let l = Loaded::of("LqRviController", "gains");
    l.start(&[], &[]);
    let names = ["gain_th", "gain_thd", "gain_thdd", "gain_eps", "riccati_residual"];
    let vrs: Vec<u32> = names.iter().map(|n| l.vr(n)).collect();
    let mut v = [0.0; 5];
    l.ok(l.fmu.getReal(&vrs, &mut v), "get gains");
    let want = [2.54521808, 3.88411585, 0.22732573, -6.67148948];
    for (g, w) in v.iter().zip(want) {
        assert!((g - w).abs() <= 1e-7, "{v:?}");
    }
    assert!(v[4] <= 1e-10, "residual {}", v[4]);
}
