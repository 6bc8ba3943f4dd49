//! The plant model as plain Rust against the golden trajectories (tolerances in
//! ../shared/golden/README.md: 1e-12 relative for the ZOH files, absolute for RK4).
#![allow(clippy::field_reassign_with_default)] // tests read better as "defaults, then this change"

mod common;

use common::{check_plant_case, Golden, PLANT_CASES};
use vtol_fmi::plant::params::{GravityModel, Integrator, PlantParams};
use vtol_fmi::plant::AeroPendulum;

fn params_for(reals: &[(&str, f64)], ints: &[(&str, i32)]) -> PlantParams {
    let mut p = PlantParams::default();
    for (name, v) in reals {
        match *name {
            "Kt" => p.arm.kt = *v,
            "rk4_max_substep" => p.rk4_max_substep = *v,
            other => panic!("unexpected parameter {other}"),
        }
    }
    for (name, v) in ints {
        match *name {
            "integrator" => p.integrator = Integrator::from_item(*v).expect("an Integrator item"),
            "gravity" => p.gravity = GravityModel::from_item(*v).expect("a GravityModel item"),
            other => panic!("unexpected setting {other}"),
        }
    }
    p
}

#[test]
fn plant_matches_every_golden_file() {
    for case in &PLANT_CASES {
        let g = Golden::load(case.file);
        let t = g.param("T");
        let mut plant = AeroPendulum::new(params_for(case.reals, case.ints));
        plant.initialize().expect("valid parameters");
        let v = g.column("V");
        let mut sim = Vec::with_capacity(v.len());
        for &vk in &v {
            let third = if case.state_columns[2] == "I" { plant.current() } else { plant.thetaddot() };
            sim.push([plant.theta(), plant.thetadot(), third]);
            plant.inputs.u = vk;
            plant.step(t).expect("finite");
        }
        check_plant_case(case, &g, &sim);
        if let Some(fin) = g.params.get("x_final_after_last_V") {
            let want: Vec<f64> = fin.split_whitespace().map(|s| s.parse().unwrap()).collect();
            let got = [plant.theta(), plant.thetadot(), plant.thetaddot()];
            for (a, b) in got.iter().zip(&want) {
                assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{}: final state {got:?} vs {want:?}", case.file);
            }
        }
    }
}

#[test]
fn golden_parameters_are_the_defaults() {
    // The files state the model they were made with; the FMU defaults must be Table 1.
    let g = Golden::load("plant_zoh_table1.csv");
    let p = PlantParams::default();
    for (name, v) in
        [("Kt", p.arm.kt), ("J", p.arm.j), ("B", p.arm.b), ("K", p.arm.k), ("Rm", p.arm.rm), ("Lm", p.arm.lm)]
    {
        assert_eq!(g.param(name), v, "{name}");
    }
}

#[test]
fn zoh_is_exact_for_any_step_size() {
    // One step of 10 T equals ten steps of T (to rounding): the ZOH is exact for any h.
    let mut p = PlantParams::default();
    p.arm.kt = 0.20706;
    let mut a = AeroPendulum::new(p.clone());
    let mut b = AeroPendulum::new(p);
    a.initialize().unwrap();
    b.initialize().unwrap();
    a.inputs.u = 7.0;
    b.inputs.u = 7.0;
    a.step(0.02).unwrap();
    for _ in 0..10 {
        b.step(0.002).unwrap();
    }
    for (x, y) in a.state().iter().zip(b.state()) {
        assert!((x - y).abs() <= 1e-13 * y.abs().max(1.0), "{:?} vs {:?}", a.state(), b.state());
    }
}

#[test]
fn added_mass_and_payload_follow_spec_section_2() {
    let mut p = PlantParams::default();
    p.m_p = 0.15;
    let c = p.coefficients();
    assert!((c.arm.j - (0.058 + 0.15 * 0.01)).abs() < 1e-15);
    assert!((c.arm.k - (0.320 + 0.15 * 9.81 * 0.10)).abs() < 1e-15);
}

#[test]
fn stiction_holds_the_arm_and_dead_zone_blocks_small_voltages() {
    let mut p = PlantParams::default();
    p.arm.kt = 0.20706;
    p.tau_s = 0.5;
    p.tau_c = 0.1;
    let mut plant = AeroPendulum::new(p);
    plant.initialize().unwrap();
    plant.inputs.u = 1.0; // 1 V -> steady current 1/3 A -> 0.069 N m < tau_s
    for _ in 0..2000 {
        plant.step(0.002).unwrap();
    }
    assert_eq!(plant.theta(), 0.0, "stuck arm must not move");
    assert_eq!(plant.thetaddot(), 0.0);

    let mut p = PlantParams::default();
    p.v_db = 2.0;
    let mut plant = AeroPendulum::new(p);
    plant.initialize().unwrap();
    plant.inputs.u = 1.5;
    for _ in 0..100 {
        plant.step(0.002).unwrap();
    }
    assert_eq!(plant.current(), 0.0, "voltage inside the dead zone gives no current");
}

#[test]
fn coulomb_friction_stops_a_free_swing() {
    let mut p = PlantParams::default();
    p.theta_0 = 0.5;
    p.tau_c = 0.05;
    p.tau_s = 0.06;
    let mut plant = AeroPendulum::new(p);
    plant.initialize().unwrap();
    for _ in 0..30_000 {
        plant.step(0.002).unwrap();
    }
    // With dry friction the arm comes to rest at a finite angle inside the stiction band.
    assert_eq!(plant.thetadot(), 0.0);
    assert!(plant.theta().abs() * 0.320 <= 0.06 + 1e-12, "rest angle {}", plant.theta());
}

#[test]
fn invalid_parameters_are_named() {
    let mut p = PlantParams::default();
    p.arm.j = 0.0;
    let err = AeroPendulum::new(p).initialize().unwrap_err();
    assert!(err.contains("J"), "{err}");
    let mut p = PlantParams::default();
    p.integrator = Integrator::Zoh;
    p.gravity = GravityModel::Sin;
    let err = AeroPendulum::new(p).initialize().unwrap_err();
    assert!(err.contains("integrator"), "{err}");
}

#[test]
fn a_step_that_needs_too_many_substeps_is_an_error_not_a_stall() {
    let mut p = PlantParams::default();
    p.integrator = Integrator::Rk4;
    p.rk4_max_substep = 1e-300;
    let mut plant = AeroPendulum::new(p);
    plant.initialize().unwrap();
    let err = plant.step(0.002).unwrap_err();
    assert!(err.contains("rk4_max_substep"), "{err}");
}
