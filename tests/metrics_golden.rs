//! The metrics against golden/metrics_signals.csv and metrics_expected.json: t_s exact,
//! everything else 1e-12 relative.

mod common;

use common::{golden_dir, Golden};
use vtol_fmi::metrics::{compute, Samples};
use vtol_fmi::scenario::{Scenario, ScenarioId};

fn expected(case: &str, key: &str) -> f64 {
    let text = std::fs::read_to_string(golden_dir().join("metrics_expected.json")).unwrap();
    // A flat look-up is enough for this small, fixed file: "case": { ... "key": value ...
    let block = &text[text.find(&format!("\"{case}\"")).unwrap()..];
    let at = block.find(&format!("\"{key}\"")).unwrap() + key.len() + 3;
    let rest = block[at..].trim_start();
    let end = rest.find([',', '\n', '}']).unwrap();
    rest[..end].trim().parse().unwrap()
}

#[test]
fn metrics_match_the_analytic_responses() {
    let g = Golden::load("metrics_signals.csv");
    let (t, r, u) = (g.column("t"), g.column("r"), g.column("u"));
    let events = Scenario::new(ScenarioId::A).events();
    for (case, col) in [("first_order", "theta_first_order"), ("second_order", "theta_second_order")] {
        let theta = g.column(col);
        let m = compute(&Samples { t: &t, r: &r, theta: &theta, u: &u }, &events);
        let rel = |got: f64, want: f64| (got - want).abs() <= 1e-12 * want.abs().max(1e-300);
        assert!(rel(m.e_ss, expected(case, "E_ss")), "{case} E_ss {} vs {}", m.e_ss, expected(case, "E_ss"));
        assert!(rel(m.u_ms, expected(case, "U_ms")), "{case} U_ms {}", m.u_ms);
        let os = m.os.unwrap();
        let want_os = expected(case, "OS");
        assert!(if want_os == 0.0 { os == 0.0 } else { rel(os, want_os) }, "{case} OS {os} vs {want_os}");
        assert_eq!(m.t_s, Some(expected(case, "t_s")), "{case} t_s");
    }
}

#[test]
fn settling_recovery_and_peak_follow_the_segments() {
    // A disturbance at 1 s kicks theta out of the band until 1.5 s; the run ends settled.
    let dt = 0.01;
    let t: Vec<f64> = (0..300).map(|k| k as f64 * dt).collect();
    let r = vec![1.0; t.len()];
    let theta: Vec<f64> = t
        .iter()
        .map(|&t| {
            if t < 0.5 {
                0.5
            } else if (1.0..1.5).contains(&t) {
                0.9
            } else {
                1.0
            }
        })
        .collect();
    let u = vec![0.0; t.len()];
    let mut sc = Scenario::new(ScenarioId::E);
    sc.t_payload = 1.0;
    let m = compute(&Samples { t: &t, r: &r, theta: &theta, u: &u }, &sc.events());
    assert_eq!(m.t_s_each.len(), 1);
    assert!((m.t_s.unwrap() - 0.5).abs() < 1e-12, "{:?}", m.t_s);
    assert!((m.t_rec.unwrap() - 0.5).abs() < 1e-12, "{:?}", m.t_rec);
    assert!((m.m_p.unwrap() - 0.1f64.to_degrees()).abs() < 1e-9);
    // Never back in the band: not settled.
    let stuck: Vec<f64> = t.iter().map(|&t| if t < 1.0 { 1.0 } else { 0.5 }).collect();
    let m = compute(&Samples { t: &t, r: &r, theta: &stuck, u: &u }, &sc.events());
    assert_eq!(m.t_rec, None);
}

#[test]
fn noise_copy_is_the_golden_sequence() {
    let g = Golden::load("noise_C.csv");
    assert_eq!(vtol_fmi::scenario::noise_c(), g.column("noise_rad").as_slice());
}
