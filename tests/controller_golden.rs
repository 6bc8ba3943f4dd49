//! The controller as plain Rust against ctrl_lqi.csv and estimators.csv (1e-12), and the
//! sampling rules of SPEC.md section 6.

mod common;

use common::Golden;
use vtol_fmi::controller::estimators::{quantize, DoubleDerivative, Prefilter};
use vtol_fmi::controller::law::ControllerKind;
use vtol_fmi::controller::params::{ControllerParams, GainSource, MeasuredDerivative};
use vtol_fmi::controller::{ControllerInputs, LqRviController};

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
