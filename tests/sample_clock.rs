//! The packaged controller's sample clock under a master that accumulates time (t += h, as
//! FMI 2.0's example master in section 4.2.5 and fmpy's simulate_ssp do), through the C ABI:
//! 1e6 steps of T from t0 = 0 and from t0 = 86400 s give, sample for sample, the same u_raw
//! as a master that computes each communication point as t0 + k h. (Before issue 12 the
//! controller's fixed 1e-6 T tolerance put u one sample late from t = 669 s on from 0, and
//! from 0.58 s on from one day.)
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use common::dl::{Fmu, Inst};
use vtol_fmi::controller::law::ControllerKind;
use vtol_fmi::fmi2::ffi::Fmi2Status;

const T: f64 = 0.002;
const STEPS: usize = 1_000_000;

/// u_raw after every step; the inputs depend on the step index only.
fn run(fmu: &Fmu, t0: f64, accumulate: bool) -> Vec<f64> {
    let inst = Inst::new(fmu, "clock");
    let api = &fmu.api;
    let ins = ["theta_ref", "theta", "thetadot", "thetaddot"].map(|n| fmu.vr(n));
    let (u_raw, controller) = (fmu.vr("u_raw"), fmu.vr("controller"));
    let mut out = Vec::with_capacity(STEPS);
    unsafe {
        assert_eq!((api.setup)(inst.c, 0, 0.0, t0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!((api.enter)(inst.c), Fmi2Status::Ok);
        let lqi = ControllerKind::Lqi.item();
        assert_eq!((api.set_integer)(inst.c, &controller, 1, &lqi), Fmi2Status::Ok, "LQI");
        assert_eq!((api.exit)(inst.c), Fmi2Status::Ok);
        let mut t = t0;
        for k in 0..STEPS {
            let x = (k as f64 * 1e-3).sin();
            let v = [1.0, x, 0.1 * x, 0.01 * x];
            assert_eq!((api.set_real)(inst.c, ins.as_ptr(), 4, v.as_ptr()), Fmi2Status::Ok);
            let here = if accumulate { t } else { t0 + k as f64 * T };
            assert_eq!((api.do_step)(inst.c, here, T, 1), Fmi2Status::Ok, "step {k}: {}", inst.log());
            let mut u = 0.0;
            assert_eq!((api.get_real)(inst.c, &u_raw, 1, &mut u), Fmi2Status::Ok);
            out.push(u);
            t = here + T;
        }
    }
    out
}

#[test]
fn a_million_accumulated_steps_stay_on_the_samples() {
    let fmu = Fmu::open("LqRviController");
    for t0 in [0.0, 86400.0] {
        let exact = run(&fmu, t0, false);
        let accumulated = run(&fmu, t0, true);
        let first = exact.iter().zip(&accumulated).position(|(a, b)| a.to_bits() != b.to_bits());
        assert_eq!(first, None, "t0 = {t0}: accumulated time first differs at step {first:?}");
        // The inputs moved u every step: a late sample could not go unnoticed.
        assert!(exact.windows(2).filter(|w| w[0] != w[1]).count() > STEPS - 10);
    }
}
