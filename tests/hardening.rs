//! Misuse, resources and threads against every packaged FMU, through dlopen and the C ABI:
//! every function in every reachable state, null and absurd arguments, NaN and infinite
//! values, wrong GUID and fmuType, Terminate and FreeInstance repeated or out of order,
//! 10,000 instantiate/initialise/step/free cycles, 8 instances across 4 threads.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use std::ffi::CString;

use common::dl::{dangling, null, Fmu, Inst};
use common::fsm::{expected, St};
use common::inproc::{callbacks, Sink};
use common::{fds, rss_kib};
use vtol_fmi::fmi2::ffi::*;
use vtol_fmi::fmi2::Call;

/// The cycle test counts this process's descriptors and memory: the cases run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// Every packed FMU (dist/catalogue.json).
fn all() -> Vec<String> {
    common::catalogue().into_iter().map(|(n, _)| n).collect()
}

/// The FMUs that run without hardware.
fn simulation() -> Vec<String> {
    common::catalogue().into_iter().filter(|(_, rig)| !rig).map(|(n, _)| n).collect()
}

/// The states each FMU can be brought to without hardware.
fn reachable(name: &str) -> &'static [St] {
    if common::is_rig(name) {
        &[St::I, St::N, St::E] // initialisation without a rig fails into Error
    } else {
        &[St::I, St::N, St::C, St::T]
    }
}

fn in_state<'a>(fmu: &'a Fmu, st: St) -> Inst<'a> {
    let i = Inst::new(fmu, "m");
    let a = &fmu.api;
    unsafe {
        match st {
            St::I => {}
            St::N => {
                assert_eq!((a.setup)(i.c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
                assert_eq!((a.enter)(i.c), Fmi2Status::Ok);
            }
            St::C => assert_eq!(i.init(), Fmi2Status::Ok, "{}", i.log()),
            St::T => {
                assert_eq!(i.init(), Fmi2Status::Ok);
                assert_eq!((a.terminate)(i.c), Fmi2Status::Ok);
            }
            St::E => {
                if common::is_rig(&fmu.name) {
                    let port = CString::new("/dev/no-such-rig").unwrap();
                    let vr = fmu.vr("port");
                    assert_eq!((a.set_string)(i.c, &vr, 1, [port.as_ptr()].as_ptr()), Fmi2Status::Ok);
                }
                assert_eq!(i.init(), Fmi2Status::Error);
            }
            other => panic!("state {other:?} is not reachable here"),
        }
    }
    i.clear();
    i
}

/// One valid-looking call of `call` (nvr = 0 where the FMU has no variable of that type).
fn invoke(i: &Inst, call: Call) -> Fmi2Status {
    let f = i.fmu;
    let a = &f.api;
    let c = i.c;
    let out_real = f.vars("output", "Real");
    let in_real = f.vars("input", "Real");
    let (ro, n_ro) = out_real.first().map_or((0, 0), |v| (v.1, 1));
    let (ri, n_ri) = in_real.first().map_or((0, 0), |v| (v.1, 1));
    let mut r = [0.0f64; 1];
    let mut n = [0i32; 1];
    let mut s: [Fmi2String; 1] = [std::ptr::null()];
    let mut st: Fmi2FmuState = null();
    let mut size = 0usize;
    unsafe {
        match call {
            Call::SetDebugLogging => (a.set_debug_logging)(c, 1, 0, null()),
            Call::FreeInstance => unreachable!(),
            Call::SetupExperiment => (a.setup)(c, 0, 0.0, 0.0, 1, 10.0),
            Call::EnterInitializationMode => (a.enter)(c),
            Call::ExitInitializationMode => (a.exit)(c),
            Call::Terminate => (a.terminate)(c),
            Call::Reset => (a.reset)(c),
            Call::GetReal => (a.get_real)(c, &ro, n_ro, r.as_mut_ptr()),
            Call::GetInteger => (a.get_integer)(c, null(), 0, n.as_mut_ptr()),
            Call::GetBoolean => (a.get_boolean)(c, null(), 0, n.as_mut_ptr()),
            Call::GetString => (a.get_string)(c, null(), 0, s.as_mut_ptr()),
            Call::SetReal => (a.set_real)(c, &ri, n_ri, [0.5].as_ptr()),
            Call::SetInteger => (a.set_integer)(c, null(), 0, null()),
            Call::SetBoolean => (a.set_boolean)(c, null(), 0, null()),
            Call::SetString => (a.set_string)(c, null(), 0, null()),
            Call::GetFmuState => {
                let status = (a.get_state)(c, &mut st);
                if !st.is_null() {
                    (a.free_state)(c, &mut st);
                }
                status
            }
            Call::SetFmuState => (a.set_state)(c, dangling()),
            Call::FreeFmuState => (a.free_state)(c, &mut st),
            Call::SerializedFmuStateSize => (a.state_size)(c, dangling(), &mut size),
            Call::SerializeFmuState => (a.serialize)(c, dangling(), null(), 0),
            Call::DeSerializeFmuState => (a.deserialize)(c, [0i8; 4].as_ptr(), 4, &mut st),
            Call::GetDirectionalDerivative => (a.directional)(c, null(), 0, null(), 0, null(), null()),
            Call::SetRealInputDerivatives => (a.set_input_derivatives)(c, null(), 0, null(), null()),
            Call::GetRealOutputDerivatives => (a.get_output_derivatives)(c, null(), 0, null(), null()),
            Call::DoStep => (a.do_step)(c, 0.0, 0.002, 0),
            Call::CancelStep => (a.cancel_step)(c),
            Call::GetStatus => (a.get_status)(c, status_kind::DO_STEP_STATUS, &mut Fmi2Status::Ok),
            Call::GetRealStatus => (a.get_real_status)(c, status_kind::LAST_SUCCESSFUL_TIME, r.as_mut_ptr()),
            Call::GetIntegerStatus => (a.get_integer_status)(c, status_kind::DO_STEP_STATUS, n.as_mut_ptr()),
            Call::GetBooleanStatus => (a.get_boolean_status)(c, status_kind::TERMINATED, n.as_mut_ptr()),
            Call::GetStringStatus => (a.get_string_status)(c, status_kind::PENDING_STATUS, s.as_mut_ptr()),
            // The Model Exchange functions have their own table test (tests/model_exchange.rs);
            // this loop runs Call::ALL, the Co-Simulation ones, and never reaches them.
            other => unreachable!("{} is tested in tests/model_exchange.rs", other.name()),
        }
    }
}

#[test]
fn every_function_in_every_reachable_state_of_every_fmu() {
    let _serial = serial();
    let mut cases = 0;
    for name in &all() {
        let fmu = Fmu::open(name);
        for call in Call::ALL.into_iter().filter(|c| *c != Call::FreeInstance) {
            for &st in reachable(name) {
                let i = in_state(&fmu, st);
                let status = invoke(&i, call);
                let log = i.log();
                if expected(call).contains(&st) {
                    assert!(!log.contains("Illegal call sequence"), "{name}: {} in {st:?}: {log}", call.name());
                } else {
                    assert_eq!(status, Fmi2Status::Error, "{name}: {} in {st:?}", call.name());
                    assert!(log.contains(&format!("{}: Illegal call sequence.", call.name())), "{name}: {log}");
                }
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 30 * (4 * 4 + 3));
}

#[test]
fn instantiate_refuses_wrong_guid_type_name_and_callbacks() {
    let _serial = serial();
    for name in &all() {
        let fmu = Fmu::open(name);
        let sink = Sink::default();
        let cb = callbacks(&sink);
        let a = &fmu.api;
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        unsafe {
            assert!((a.instantiate)(c"x".as_ptr(), FMI2_CO_SIMULATION, wrong.as_ptr(), null(), &cb, 0, 1).is_null());
            // Model Exchange: the FMUs that declare it (continuous states) instantiate, the others refuse.
            let me = (a.instantiate)(c"x".as_ptr(), FMI2_MODEL_EXCHANGE, fmu.guid.as_ptr(), null(), &cb, 0, 1);
            assert_eq!(me.is_null(), !fmu.model_exchange, "{name}: fmi2ModelExchange");
            if !me.is_null() {
                (a.free)(me);
            }
            assert!((a.instantiate)(c"".as_ptr(), FMI2_CO_SIMULATION, fmu.guid.as_ptr(), null(), &cb, 0, 1).is_null());
            assert!((a.instantiate)(null(), FMI2_CO_SIMULATION, fmu.guid.as_ptr(), null(), &cb, 0, 1).is_null());
            assert!(
                (a.instantiate)(c"x".as_ptr(), FMI2_CO_SIMULATION, fmu.guid.as_ptr(), null(), null(), 0, 1).is_null()
            );
            assert!((a.instantiate)(c"x".as_ptr(), 7, fmu.guid.as_ptr(), null(), &cb, 0, 1).is_null());
        }
        let log: Vec<String> = sink.lock().unwrap().iter().map(|m| m.2.clone()).collect();
        assert!(log.iter().any(|m| m.contains("GUID mismatch")), "{name}: {log:?}");
        let refused_me = log.iter().filter(|m| m.contains("no <ModelExchange>")).count();
        assert_eq!(refused_me, usize::from(!fmu.model_exchange), "{name}: {log:?}");
        assert!(log.iter().any(|m| m.contains("fmuType 7 is neither")), "{name}: {log:?}");
        assert!(log.iter().filter(|m| m.contains("instanceName")).count() == 2, "{name}: {log:?}");
    }
}

#[test]
fn null_absurd_and_non_finite_arguments_are_refused_and_lose_nothing() {
    let _serial = serial();
    for name in &simulation() {
        let fmu = Fmu::open(name);
        let a = &fmu.api;
        let i = in_state(&fmu, St::C);
        unsafe {
            // Null handle, null arrays, absurd value references, absurd counts.
            assert_eq!((a.get_real)(null(), null(), 1, null()), Fmi2Status::Error);
            assert_eq!((a.do_step)(null(), 0.0, 0.002, 0), Fmi2Status::Error);
            assert_eq!((a.get_real)(i.c, null(), 3, null()), Fmi2Status::Error);
            let mut v = [0.0; 1];
            assert_eq!((a.get_real)(i.c, &u32::MAX, 1, v.as_mut_ptr()), Fmi2Status::Error);
            assert!(i.log().contains(&format!("unknown value reference {}", u32::MAX)), "{}", i.log());
            assert_eq!((a.get_real)(i.c, null(), 0, null()), Fmi2Status::Ok, "nvr = 0 is a no-op");
            assert_eq!((a.set_debug_logging)(i.c, 1, 2, null()), Fmi2Status::Error);
            let bogus = CString::new("%s%s%n").unwrap();
            assert_eq!((a.set_debug_logging)(i.c, 1, 1, [bogus.as_ptr()].as_ptr()), Fmi2Status::Error);
            // NaN and infinities on every Real input: refused, the old value stays.
            for (vname, vr) in fmu.vars("input", "Real") {
                assert_eq!((a.set_real)(i.c, &vr, 1, [0.25].as_ptr()), Fmi2Status::Ok, "{name}.{vname}");
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    assert_eq!((a.set_real)(i.c, &vr, 1, [bad].as_ptr()), Fmi2Status::Error, "{name}.{vname}");
                }
                let mut back = [0.0];
                assert_eq!((a.get_real)(i.c, &vr, 1, back.as_mut_ptr()), Fmi2Status::Ok);
                assert_eq!(back[0], 0.25, "{name}.{vname} kept its value");
            }
            // Parameters below their minimum, in initialisation mode.
            let j = in_state(&fmu, St::N);
            for (pname, vr) in fmu.vars("parameter", "Real") {
                let bad = [-1e300];
                let s = (a.set_real)(j.c, &vr, 1, bad.as_ptr());
                if s == Fmi2Status::Error {
                    assert!(j.log().contains(&format!("'{pname}'")), "{}", j.log());
                }
            }
            // Steps: h <= 0, NaN, a wrong communication point; the instance goes on.
            for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                assert_eq!((a.do_step)(i.c, 0.0, h, 0), Fmi2Status::Error, "{name} h = {h}");
            }
            assert_eq!((a.do_step)(i.c, 5.0, 0.002, 0), Fmi2Status::Error);
            assert_eq!((a.do_step)(i.c, 0.0, 0.002, 0), Fmi2Status::Ok, "{name}: {}", i.log());
        }
    }
}

#[test]
fn terminate_and_free_repeated_or_out_of_order() {
    let _serial = serial();
    for name in &all() {
        let fmu = Fmu::open(name);
        let a = &fmu.api;
        let mut i = in_state(&fmu, if common::is_rig(name) { St::N } else { St::C });
        unsafe {
            if !common::is_rig(name) {
                assert_eq!((a.terminate)(i.c), Fmi2Status::Ok);
                assert_eq!((a.terminate)(i.c), Fmi2Status::Error, "{name}: a second terminate is illegal");
                assert_eq!((a.reset)(i.c), Fmi2Status::Ok);
            } else {
                assert_eq!((a.terminate)(i.c), Fmi2Status::Error, "terminate in initialisation mode");
            }
            let c = i.c;
            i.free();
            // After free: every call is refused, a second free is ignored; nothing crashes.
            (a.free)(c);
            assert_eq!((a.terminate)(c), Fmi2Status::Error);
            assert_eq!((a.do_step)(c, 0.0, 0.002, 0), Fmi2Status::Error);
            let mut v = [0.0];
            assert_eq!((a.get_real)(c, [0].as_ptr(), 1, v.as_mut_ptr()), Fmi2Status::Error);
            assert_eq!((a.reset)(c), Fmi2Status::Error);
            (a.free)(dangling());
            // A state object freed twice, or one from nowhere, is refused.
            if !common::is_rig(name) {
                let j = in_state(&fmu, St::C);
                let mut s: Fmi2FmuState = null();
                assert_eq!((a.get_state)(j.c, &mut s), Fmi2Status::Ok);
                let copy = s;
                assert_eq!((a.free_state)(j.c, &mut s), Fmi2Status::Ok);
                let mut again = copy;
                assert_eq!((a.free_state)(j.c, &mut again), Fmi2Status::Error);
                assert_eq!((a.set_state)(j.c, copy), Fmi2Status::Error);
                assert_eq!((a.set_state)(j.c, dangling()), Fmi2Status::Error);
            }
        }
    }
}

#[test]
fn ten_thousand_cycles_leak_neither_memory_nor_descriptors() {
    let _serial = serial();
    for name in &all() {
        let fmu = Fmu::open(name);
        let cycle = |k: usize| {
            let i = Inst::new(&fmu, "cycle");
            if common::is_rig(name) {
                // Without a rig: the port fails to open at initialisation, every time.
                let port = CString::new("/dev/no-such-rig").unwrap();
                let vr = fmu.vr("port");
                unsafe { (fmu.api.set_string)(i.c, &vr, 1, [port.as_ptr()].as_ptr()) };
                assert_eq!(i.init(), Fmi2Status::Error);
            } else {
                assert_eq!(i.init(), Fmi2Status::Ok);
                unsafe {
                    assert_eq!((fmu.api.do_step)(i.c, 0.0, 0.002, 0), Fmi2Status::Ok);
                    let mut s: Fmi2FmuState = null();
                    if k % 10 == 0 {
                        assert_eq!((fmu.api.get_state)(i.c, &mut s), Fmi2Status::Ok);
                        assert_eq!((fmu.api.free_state)(i.c, &mut s), Fmi2Status::Ok);
                    }
                    assert_eq!((fmu.api.terminate)(i.c), Fmi2Status::Ok);
                }
            }
        };
        for k in 0..1000 {
            cycle(k);
        }
        let (rss0, fd0) = (rss_kib(), fds());
        for k in 0..10_000 {
            cycle(k);
        }
        let (rss1, fd1) = (rss_kib(), fds());
        eprintln!("{name}: 10000 cycles, RSS {rss0} -> {rss1} KiB, fds {fd0} -> {fd1}");
        assert_eq!(fd1, fd0, "{name}: descriptors leaked");
        assert!(rss1 <= rss0 + 1024, "{name}: RSS grew from {rss0} to {rss1} KiB");
    }
}

fn plant_run(fmu: &Fmu, kt: f64) -> Vec<u64> {
    let i = Inst::new(fmu, "thread");
    let a = &fmu.api;
    let (ktv, uv, thv) = (fmu.vr("Kt"), fmu.vr("u"), fmu.vr("theta"));
    unsafe {
        assert_eq!((a.setup)(i.c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!((a.enter)(i.c), Fmi2Status::Ok);
        assert_eq!((a.set_real)(i.c, &ktv, 1, [kt].as_ptr()), Fmi2Status::Ok);
        assert_eq!((a.exit)(i.c), Fmi2Status::Ok);
        (0..3000)
            .map(|k| {
                let u = 6.0 * (k as f64 * 0.004).sin();
                (a.set_real)(i.c, &uv, 1, [u].as_ptr());
                (a.do_step)(i.c, k as f64 * 0.002, 0.002, 0);
                let mut th = [0.0];
                (a.get_real)(i.c, &thv, 1, th.as_mut_ptr());
                th[0].to_bits()
            })
            .collect()
    }
}

#[test]
fn eight_instances_on_four_threads_equal_sequential_runs() {
    let _serial = serial();
    let fmu = Fmu::open("AeroPendulum");
    let kts: Vec<f64> = (0..8).map(|i| 0.02 + 0.03 * i as f64).collect();
    let sequential: Vec<Vec<u64>> = kts.iter().map(|&kt| plant_run(&fmu, kt)).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let fmu = &fmu;
        let handles: Vec<_> = kts
            .chunks(2)
            .map(|pair| s.spawn(move || pair.iter().map(|&kt| plant_run(fmu, kt)).collect::<Vec<_>>()))
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, parallel);
    assert_ne!(sequential[0], sequential[7]);
}
