//! The scenario signals of SPEC.md section 4 at their edges.

use vtol_fmi::scenario::{noise_c, Event, Scenario, ScenarioId, ScenarioSignals};

// As the golden files write 60 deg (1 ulp below FRAC_PI_3).
const DEG60: f64 = 1.0471975511965976;

#[test]
fn references_step_at_zero_and_f_steps_again() {
    let a = Scenario::new(ScenarioId::A);
    assert_eq!(a.reference(-0.002), 0.0);
    assert_eq!(a.reference(0.0), DEG60);
    assert_eq!(a.reference(59.998), DEG60);
    let f = Scenario::new(ScenarioId::F);
    assert_eq!(f.reference(29.998), DEG60);
    // 15000 * 0.002 accumulates to 30.000000000000004 or 29.999999999999996: both are 30 s.
    assert_eq!(f.reference(29.999999999999996), 90f64.to_radians());
    assert_eq!(f.events()[1], Event::Step { t: 30.0, from: DEG60, to: DEG60 + 30f64.to_radians() });
}

#[test]
fn d_pulses_cover_fifty_samples_each() {
    let d = Scenario::new(ScenarioId::D);
    let on: Vec<(usize, f64)> =
        (0..30000).map(|k| (k, d.u_dist(k as f64 * 0.002))).filter(|(_, v)| *v != 0.0).collect();
    assert_eq!(on.len(), 100);
    assert_eq!(on[0], (10000, 1.0));
    assert_eq!(on[49], (10049, 1.0));
    assert_eq!(on[50], (20000, -1.0));
    assert_eq!(on[99], (20049, -1.0));
    assert_eq!(Scenario::new(ScenarioId::A).u_dist(20.05), 0.0);
}

#[test]
fn e_payload_is_the_static_moment_from_30_s() {
    let e = Scenario::new(ScenarioId::E);
    assert_eq!(e.tau_d(29.998), 0.0);
    assert_eq!(e.tau_d(30.0), -0.15 * 9.81 * 0.10 * DEG60.sin());
    assert_eq!(e.events()[1], Event::Disturbance { t: 30.0 });
}

#[test]
fn c_noise_holds_each_value_for_one_second_and_b_adds_mass() {
    let c = Scenario::new(ScenarioId::C);
    let n = noise_c();
    assert_eq!(c.noise(0.0), n[0]);
    assert_eq!(c.noise(0.998), n[0]);
    assert_eq!(c.noise(1.0), n[1]);
    assert_eq!(c.noise(59.998), n[59]);
    assert_eq!(Scenario::new(ScenarioId::A).noise(5.0), 0.0);
    assert_eq!(Scenario::new(ScenarioId::B).added_mass(), 0.15);
    assert_eq!(c.added_mass(), 0.0);
}

#[test]
fn prefilter_smooths_the_step_and_supplies_derivatives() {
    let mut s = ScenarioSignals::default();
    s.prefilter_tau = 0.3;
    s.initialize(0.0).unwrap();
    let v0 = s.values();
    assert_eq!((v0.theta_ref, v0.theta_ref_dot), (0.0, 0.0));
    assert!(v0.theta_ref_ddot > 0.0);
    for k in 0..5000 {
        s.step(k as f64 * 0.002, 0.002);
    }
    let v = s.values();
    assert!((v.theta_ref - DEG60).abs() < 1e-9 && v.theta_ref_dot.abs() < 1e-9, "{v:?}");
    // Steps of another size give the same smooth reference at common instants (exact ZOH).
    let mut coarse = ScenarioSignals::default();
    coarse.prefilter_tau = 0.3;
    coarse.initialize(0.0).unwrap();
    let mut fine = coarse.clone();
    coarse.step(0.0, 0.01);
    for k in 0..5 {
        fine.step(k as f64 * 0.002, 0.002);
    }
    assert!((coarse.values().theta_ref - fine.values().theta_ref).abs() < 1e-15);
}
