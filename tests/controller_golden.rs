//! The controller as plain Rust against ctrl_lqi.csv and estimators.csv (1e-12), the LQI with
//! anti-windup in closed loop against closed_loop_A_lqi_aw_*.csv (1e-9), and the sampling
//! rules of SPEC.md section 6.

mod common;

use common::Golden;
use vtol_fmi::controller::estimators::{quantize, DoubleDerivative, Prefilter};
use vtol_fmi::controller::law::{AntiWindup, ControllerKind};
use vtol_fmi::controller::params::{ControllerParams, GainSource, MeasuredDerivative};
use vtol_fmi::controller::{ControllerInputs, LqRviController};
use vtol_fmi::plant::params::PlantParams;
use vtol_fmi::plant::AeroPendulum;

const TOL: f64 = 1e-12;

fn assert_close(what: &str, k: usize, got: f64, want: f64) {
    assert!((got - want).abs() <= TOL, "{what} at row {k}: {got} vs {want} (diff {:e})", got - want);
}

/// An LQI controller with explicit gains, not yet initialised (its first inputs are set
/// before `initialize`, which commits the tick at t0 from them: SPEC.md section 6).
fn lqi_with(k: [f64; 4], u_max: f64) -> LqRviController {
    let mut p = ControllerParams { gain_source: GainSource::Explicit, explicit_k: k, ..Default::default() };
    p.law.kind = ControllerKind::Lqi;
    p.law.u_max = u_max;
    LqRviController::new(p)
}

/// Feeds row i's inputs and reads row i's tick as a master obeying FMI 2.0 section 4.2.4
/// does: row 0 in initialisation mode, then row i set before the step (t_{i-1}, t_i].
fn drive(c: &mut LqRviController, t: f64, n: usize, mut inputs: impl FnMut(&mut LqRviController, usize)) -> Vec<f64> {
    let mut u = Vec::with_capacity(n);
    for i in 0..n {
        inputs(c, i);
        if i == 0 {
            c.initialize(0.0).expect("valid");
        } else {
            c.step((i - 1) as f64 * t, t);
        }
        u.push(c.output().u);
    }
    u
}

#[test]
fn lqi_ticks_match_ctrl_lqi_csv() {
    let g = Golden::load("ctrl_lqi.csv");
    let k = g.param_vec("K");
    let mut c = lqi_with([k[0], k[1], k[2], k[3]], g.param("umax"));
    let t = g.param("T");
    let cols = ["theta", "thetadot", "thetaddot", "theta_ref", "e", "eps", "u_raw", "u"].map(|n| g.col(n));
    for (i, row) in g.rows.iter().enumerate() {
        c.set_inputs(ControllerInputs {
            theta: row[cols[0]],
            thetadot: row[cols[1]],
            thetaddot: row[cols[2]],
            theta_ref: row[cols[3]],
            ..Default::default()
        });
        if i == 0 {
            c.initialize(0.0).expect("valid");
        } else {
            c.step((i - 1) as f64 * t, t);
        }
        let out = c.output();
        assert_close("e", i, out.e, row[cols[4]]);
        assert_close("eps", i, out.state.eps, row[cols[5]]);
        assert_close("u_raw", i, out.u_raw, row[cols[6]]);
        assert_close("u", i, out.u, row[cols[7]]);
    }
    assert_eq!(c.ticks(), g.rows.len() as u64);
}

/// The closed loop of a golden anti-windup file: the LQI with anti-windup `aw` (explicit gains,
/// u_max, t_track from the header) on the linear plant with the header's Kt (exact ZOH), the
/// reference held at its first row's value; returns (theta, thetadot, thetaddot, eps, u) per
/// row, the plant state at t_k and the tick of sample k.
fn anti_windup_loop(g: &Golden, kind: ControllerKind, aw: AntiWindup) -> Vec<[f64; 5]> {
    let k = g.param_vec("K");
    let t = g.param("T");
    let mut c = lqi_with([k[0], k[1], k[2], k[3]], g.param("umax"));
    c.params.law.kind = kind;
    c.params.law.anti_windup = aw;
    c.params.law.t_track = g.param("t_track");
    c.params.law.t = t;
    let mut p = PlantParams::default();
    p.arm.kt = g.param("plant_Kt");
    for (name, have) in [("plant_J", p.arm.j), ("plant_B", p.arm.b), ("plant_K", p.arm.k), ("plant_Rm", p.arm.rm)] {
        assert_eq!(g.param(name), have, "{name}: the golden's plant is Table 1's but for Kt");
    }
    let mut plant = AeroPendulum::new(p);
    plant.initialize().expect("valid plant");
    let r = g.column("r");
    let mut out = Vec::with_capacity(r.len());
    for (i, &ri) in r.iter().enumerate() {
        let x = [plant.theta(), plant.thetadot(), plant.thetaddot()];
        c.set_inputs(ControllerInputs {
            theta_ref: ri,
            theta: x[0],
            thetadot: x[1],
            thetaddot: x[2],
            ..Default::default()
        });
        if i == 0 {
            c.initialize(0.0).expect("valid");
        } else {
            c.step((i - 1) as f64 * t, t);
        }
        let o = c.output();
        out.push([x[0], x[1], x[2], o.state.eps, o.u]);
        plant.inputs.u = o.u;
        plant.step(t).expect("finite");
    }
    out
}

/// SPEC.md section 3's LQI with anti-windup, both variants, in closed loop on experiment A
/// against the independent golden trajectories (1e-9, golden/README.md); the plain LQI with
/// the same gains winds up and leaves them, so the test can fail.
#[test]
fn the_lqi_with_anti_windup_matches_closed_loop_a_goldens() {
    const TOL_AW: f64 = 1e-9;
    for (file, aw) in [
        ("closed_loop_A_lqi_aw_clamping.csv", AntiWindup::Clamping),
        ("closed_loop_A_lqi_aw_back_calculation.csv", AntiWindup::BackCalculation),
    ] {
        let g = Golden::load(file);
        assert_eq!(g.params["anti_windup"], aw.name(), "{file}");
        let cols = ["theta", "thetadot", "thetaddot", "eps", "u"].map(|n| g.col(n));
        let got = anti_windup_loop(&g, ControllerKind::LqiAw, aw);
        // The guard acts: clamping holds eps at some rows, back-calculation saturates u.
        let (eps, u) = (g.column("eps"), g.column("u"));
        let acts =
            eps.windows(2).filter(|w| w[0] == w[1]).count() + u.iter().filter(|u| u.abs() >= g.param("umax")).count();
        assert!(acts > 10, "{file}: the anti-windup never acts");
        for (i, (row, want)) in got.iter().zip(&g.rows).enumerate() {
            for (j, &c) in cols.iter().enumerate() {
                let (a, b) = (row[j], want[c]);
                assert!((a - b).abs() <= TOL_AW * b.abs().max(1.0), "{file} {} at row {i}: {a} vs {b}", g.columns[c]);
            }
        }
        let lqi = anti_windup_loop(&g, ControllerKind::Lqi, aw);
        let apart = lqi.iter().zip(&g.rows).map(|(r, w)| (r[3] - w[cols[3]]).abs()).fold(0.0, f64::max);
        assert!(apart > 1e-3, "{file}: the plain LQI's eps stays within {apart:e} of the anti-windup's");
    }
}

#[test]
fn estimators_match_estimators_csv() {
    let g = Golden::load("estimators.csv");
    let t = g.param("T");
    let cpr = g.param("cpr") as u32;
    let (x, xq) = (g.column("x"), g.column("x_quant2400"));
    let mut backward = DoubleDerivative::default();
    let mut dirty = DoubleDerivative::default();
    let mut pre = Prefilter::new(0.3, t);
    let cols = ["xd_tau0.0", "xdd_tau0.0", "xd_tau0.02", "xdd_tau0.02", "r", "rf_tau0.3", "rfd_tau0.3", "rfdd_tau0.3"]
        .map(|n| g.col(n));
    for (k, row) in g.rows.iter().enumerate() {
        let q = quantize(x[k], cpr);
        assert_eq!(q, xq[k], "quantised x at row {k}");
        let b = backward.peek(q, 0.0, t);
        let d = dirty.peek(q, 0.02, t);
        assert_close("xd tau 0", k, b.0, row[cols[0]]);
        assert_close("xdd tau 0", k, b.1, row[cols[1]]);
        assert_close("xd tau 0.02", k, d.0, row[cols[2]]);
        assert_close("xdd tau 0.02", k, d.1, row[cols[3]]);
        backward.commit(q, b);
        dirty.commit(q, d);
        let r = row[cols[4]];
        let (rf, rfd, rfdd) = pre.output(r);
        assert_close("rf", k, rf, row[cols[5]]);
        assert_close("rfd", k, rfd, row[cols[6]]);
        assert_close("rfdd", k, rfdd, row[cols[7]]);
        pre.advance(r);
    }
}

/// The controller's own estimators (quantisation, backward and dirty derivatives) seen
/// through u: with explicit gains e_j and eps weight 0, u = -(estimate j).
#[test]
fn controller_estimators_match_estimators_csv_through_u() {
    let g = Golden::load("estimators.csv");
    let t = g.param("T");
    for (source, tau, cols) in [
        (MeasuredDerivative::Backward, 0.0, ["x_quant2400", "xd_tau0.0", "xdd_tau0.0"]),
        (MeasuredDerivative::Dirty, 0.02, ["x_quant2400", "xd_tau0.02", "xdd_tau0.02"]),
    ] {
        for (j, col) in cols.iter().enumerate() {
            let mut k = [0.0; 4];
            k[j] = 1.0;
            let mut c = lqi_with(k, 1e9);
            c.params.measured_derivative = source;
            c.params.tau = tau;
            c.params.encoder_cpr = g.param("cpr") as i32;
            let x = g.column("x");
            let u = drive(&mut c, t, x.len(), |c, i| c.inputs_mut().theta = x[i]);
            for (i, (u, want)) in u.iter().zip(g.column(col)).enumerate() {
                assert_close(col, i, -u, want);
            }
        }
    }
}

/// A controller initialised at t0 = 0 (one tick committed), then given new inputs.
fn running(kind: ControllerKind) -> LqRviController {
    let mut p = ControllerParams::default();
    p.law.kind = kind;
    let mut c = LqRviController::new(p);
    c.initialize(0.0).unwrap();
    c.set_inputs(ControllerInputs { theta_ref: 1.0, theta: 0.2, thetadot: 0.1, ..Default::default() });
    c
}

#[test]
fn a_step_spanning_several_instants_runs_one_tick_per_instant() {
    for kind in [ControllerKind::Lqi, ControllerKind::LqRvi] {
        let mut a = running(kind);
        let mut b = running(kind);
        // fmpy's jittered 8-sample step against eight exact ones, inputs held.
        a.step(0.0, 0.016000000000000014);
        for i in 0..8 {
            b.step(i as f64 * 0.002, 0.002);
        }
        // The tick at t0 (initialisation) and the eight in (0, 0.016].
        assert_eq!(a.ticks(), 9);
        assert_eq!(b.ticks(), 9);
        assert_eq!(a.output(), b.output());
    }
}

#[test]
fn steps_shorter_than_t_hold_u_between_instants() {
    let mut c = running(ControllerKind::Lqi);
    let u0 = c.output().u;
    assert_eq!(c.ticks(), 1, "the instant t = 0 ran at initialisation");
    c.step(0.0, 0.001);
    assert_eq!(c.ticks(), 1, "no instant in (0, 0.001]");
    assert_eq!(c.output().u, u0, "u is held between instants");
    // Inputs set mid-sample change nothing until the step that contains the next instant.
    c.inputs_mut().theta = 0.9;
    assert_eq!(c.output().u, u0);
    c.step(0.001, 0.001);
    assert_eq!(c.ticks(), 2, "the instant 0.002 is in (0.001, 0.002]");
    let u1 = c.output().u;
    assert_ne!(u1, u0, "the tick at 0.002 uses the inputs held over its step");
    c.step(0.002, 0.0005);
    assert_eq!(c.ticks(), 2);
    assert_eq!(c.output().u, u1);
    // A step of 1.5 T from a sample instant covers one more instant.
    let mut d = running(ControllerKind::Lqi);
    d.step(0.0, 0.003);
    assert_eq!(d.ticks(), 2);
}

#[test]
fn outputs_follow_the_inputs_only_in_initialisation_mode() {
    let mut c = LqRviController::new(ControllerParams::default());
    let before = c.output();
    c.inputs_mut().theta = 0.3;
    let changed = c.output();
    assert_ne!(before.u, changed.u, "in initialisation mode u is the tick at t0 of the inputs set");
    c.initialize(0.0).unwrap();
    assert_eq!(c.ticks(), 1);
    assert_eq!(c.output(), changed, "initialisation commits that tick");
    // After initialisation a set input never revises an output already readable.
    c.inputs_mut().theta = -0.5;
    assert_eq!(c.output(), changed);
    c.step(0.0, 0.002);
    assert_ne!(c.output(), changed);
}

#[test]
fn a_step_spanning_millions_of_samples_is_refused_through_the_fmi_layer() {
    use vtol_fmi::fmi2::ffi::Fmi2Status;
    let c = common::inproc::Inst::<LqRviController>::new("huge");
    let t_vr = common::inproc::vr::<LqRviController>("T");
    assert_eq!(c.setup(None), Fmi2Status::Ok);
    assert_eq!(c.enter_init(), Fmi2Status::Ok);
    assert_eq!(c.set_real(&[t_vr], &[1e-12]), Fmi2Status::Ok);
    assert_eq!(c.exit_init(), Fmi2Status::Ok);
    assert_eq!(c.step(0.0, 1.0), Fmi2Status::Error);
    assert!(c.log_text().contains("spans"), "{}", c.log_text());
}
