//! No heap allocation per co-simulation step: each model, through the FMI layer in-process,
//! under a global allocator that counts, over 1,000 set-inputs / fmi2DoStep / get-outputs
//! cycles after a warm-up (issue 7's target; the C ABI path is this same code).
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use std::sync::Mutex;

use common::counting::{allocations_in, Counting};
use common::inproc::{vr, Inst};
use vtol_fmi::fmi2::api;
use vtol_fmi::fmi2::ffi::Fmi2Status;
use vtol_fmi::fmu::variables::Access;
use vtol_fmi::fmu::{Causality, FmuModel};
use vtol_fmi::models::{visit_all, EachModel};
use vtol_fmi::plant::AeroPendulum;

#[global_allocator]
static GLOBAL: Counting = Counting;

/// One measurement at a time: the count is per thread, but the instances share the registry.
static SERIAL: Mutex<()> = Mutex::new(());

/// Allocations during 1,000 steps of `M` (after 100 warm-up steps), inputs varying per step.
fn allocations_per_1000_steps<M: FmuModel>(params: &[(&str, f64)], inputs: &[&str], outputs: &[&str]) -> u64 {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let inst = Inst::<M>::new("alloc");
    assert_eq!(inst.setup(None), Fmi2Status::Ok);
    assert_eq!(inst.enter_init(), Fmi2Status::Ok);
    for (n, v) in params {
        assert_eq!(inst.set_real(&[vr::<M>(n)], &[*v]), Fmi2Status::Ok, "{n}");
    }
    assert_eq!(inst.exit_init(), Fmi2Status::Ok, "{}", inst.log_text());
    let ins: Vec<u32> = inputs.iter().map(|n| vr::<M>(n)).collect();
    let outs: Vec<u32> = outputs.iter().map(|n| vr::<M>(n)).collect();
    let mut x = vec![0.0; ins.len()];
    let mut y = vec![0.0; outs.len()];
    let mut cycle = |k: usize| {
        let t = k as f64 * 0.002;
        for (j, v) in x.iter_mut().enumerate() {
            *v = 0.1 * ((k + j) as f64 * 0.01).sin();
        }
        unsafe {
            assert_eq!(api::set_real::<M>(inst.c, ins.as_ptr(), ins.len(), x.as_ptr()), Fmi2Status::Ok);
            assert_eq!(api::do_step::<M>(inst.c, t, 0.002, 1), Fmi2Status::Ok);
            assert_eq!(api::get_real::<M>(inst.c, outs.as_ptr(), outs.len(), y.as_mut_ptr()), Fmi2Status::Ok);
        }
    };
    for k in 0..100 {
        cycle(k);
    }
    allocations_in(|| {
        for k in 100..1100 {
            cycle(k);
        }
    })
    .1
}

/// The Real inputs and outputs of `M`'s declaration: every input varies, every output is read.
fn real_ports<M: FmuModel>() -> (Vec<&'static str>, Vec<&'static str>) {
    let real = |c: Causality| -> Vec<&'static str> {
        M::variables()
            .iter()
            .filter(|v| v.causality == c && matches!(v.access, Access::Real { .. }))
            .map(|v| v.name)
            .collect()
    };
    (real(Causality::Input), real(Causality::Output))
}

/// Every model of the crate's list, in its default configuration, all its ports in use.
struct NoAllocation(Vec<&'static str>);

impl EachModel for NoAllocation {
    fn visit<M: FmuModel>(&mut self) {
        let (ins, outs) = real_ports::<M>();
        assert!(!outs.is_empty(), "{}", M::info().identifier);
        assert_eq!(allocations_per_1000_steps::<M>(&[], &ins, &outs), 0, "{}", M::info().identifier);
        self.0.push(M::info().identifier);
    }
}

#[test]
fn no_model_allocates_per_step() {
    let mut seen = NoAllocation(Vec::new());
    visit_all(&mut seen);
    assert_eq!(seen.0.len(), 4, "{:?}", seen.0);
}

#[test]
fn the_nonlinear_plant_does_not_allocate_per_step() {
    // RK4 with friction, beside the linear plant's exact ZOH above.
    let (ins, outs) = real_ports::<AeroPendulum>();
    assert_eq!(allocations_per_1000_steps::<AeroPendulum>(&[("tau_c", 0.01)], &ins, &outs), 0);
}

#[test]
fn no_fmi3_get_allocates() {
    // The plant as FMI 3.0 Model Exchange, in Continuous-Time Mode: fmi3GetFloat64 with its
    // outputs, time and the event indicators, the state derivatives, and both products of
    // the Jacobian, 1,000 times each (the getters' scratch space is on the stack).
    use std::ffi::CString;
    use vtol_fmi::fmi3::api as api3;
    use vtol_fmi::fmi3::ffi::Fmi3Status as S3;
    use vtol_fmi::fmi3::lifecycle::Call as C3;
    use vtol_fmi::fmi3::model_description::{event_indicator_vr, instantiation_token, time_vr};
    type M = AeroPendulum;
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let name = CString::new("alloc3").expect("name");
    let token = CString::new(instantiation_token::<M>()).expect("token");
    let c = unsafe {
        api3::instantiate_model_exchange::<M>(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            std::ptr::null_mut(),
            None,
        )
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(api3::enter_initialization_mode::<M>(c, 0, 0.0, 0.0, 0, 0.0), S3::Ok);
        assert_eq!(api3::exit_initialization_mode::<M>(c), S3::Ok);
        assert_eq!(api3::enter_continuous_time_mode::<M>(c), S3::Ok);
    }
    let (_, outs) = real_ports::<M>();
    let mut vrs: Vec<u32> = outs.iter().map(|n| vr::<M>(n)).collect();
    vrs.push(time_vr::<M>());
    vrs.extend((0..M::capabilities().number_of_event_indicators()).map(event_indicator_vr::<M>));
    let (unknowns, knowns) = ([vr::<M>("thetaddot"), vr::<M>("der(I)")], [vr::<M>("theta"), vr::<M>("u")]);
    let mut y = vec![0.0; vrs.len()];
    let mut dx = [0.0; 3];
    let (mut fwd, mut adj) = ([0.0; 2], [0.0; 2]);
    let cycle = |y: &mut [f64], dx: &mut [f64], fwd: &mut [f64], adj: &mut [f64]| unsafe {
        assert_eq!(api3::get_float64::<M>(c, vrs.as_ptr(), vrs.len(), y.as_mut_ptr(), y.len()), S3::Ok);
        assert_eq!(api3::get_derivatives::<M>(c, dx.as_mut_ptr(), dx.len()), S3::Ok);
        for (call, out) in [(C3::GetDirectionalDerivative, fwd), (C3::GetAdjointDerivative, adj)] {
            let seed = [1.0, 0.5];
            let st = api3::get_derivative::<M>(
                c,
                call,
                unknowns.as_ptr(),
                2,
                knowns.as_ptr(),
                2,
                seed.as_ptr(),
                2,
                out.as_mut_ptr(),
                2,
            );
            assert_eq!(st, S3::Ok);
        }
    };
    cycle(&mut y, &mut dx, &mut fwd, &mut adj);
    let (_, n) = allocations_in(|| {
        for _ in 0..1000 {
            cycle(&mut y, &mut dx, &mut fwd, &mut adj);
        }
    });
    assert!(M::capabilities().number_of_event_indicators() > 0 && fwd.iter().any(|v| *v != 0.0), "{fwd:?}");
    unsafe { api3::free_instance::<M>(c) };
    assert_eq!(n, 0, "allocations in 1,000 rounds of FMI 3.0 gets");
}

#[test]
fn the_counter_sees_an_allocation() {
    // The instrument itself: a boxed value inside the counting window is counted.
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (b, n) = allocations_in(|| std::hint::black_box(Box::new(42u64)));
    drop(b);
    assert!(n >= 1);
}
