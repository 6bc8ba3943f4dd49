//! Misuse and resources against every FMI 3.0 binary (dist/fmi3/), through dlopen and the C
//! ABI: every instance function in every reachable state of both interfaces against a state
//! table written from FMI 3.0 sections 2.3.1, 3.2 and 4.2 (not from the layer's masks), null
//! and absurd arguments, wrong tokens and interfaces, 10,000 instantiate/initialise/step/free
//! cycles, and Boolean and String arguments at their C sizes.
// Tests call the FMI C functions directly, with arguments built to the FMI 3.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

use common::dl3::{record, Fmu, Inst, Simple, Sink};
use common::fsm3::{expected, is_clock, St};
use common::{fds, rss_kib};
use vtol_fmi::fmi3::ffi::*;
use vtol_fmi::fmi3::functions::*;
use vtol_fmi::fmi3::Call;

/// The cases count this process's descriptors and memory: one at a time.
static SERIAL: Mutex<()> = Mutex::new(());

fn in_state<'a>(fmu: &'a Fmu, st: St, me: bool) -> Inst<'a> {
    let i = Inst::new(fmu, me);
    match st {
        St::I => {}
        St::N => assert_eq!(i.enter_init(), Fmi3Status::Ok),
        St::S | St::Ev => assert_eq!(i.init(), Fmi3Status::Ok, "{}", i.log()),
        St::Ct => {
            assert_eq!(i.init(), Fmi3Status::Ok);
            assert_eq!(i.simple("fmi3EnterContinuousTimeMode"), Fmi3Status::Ok);
        }
        St::T => {
            assert_eq!(i.init(), Fmi3Status::Ok);
            assert_eq!(i.simple("fmi3Terminate"), Fmi3Status::Ok);
        }
        St::E => {
            assert_eq!(i.set_string(fmu.vr("port"), "/dev/no-such-rig"), Fmi3Status::Ok);
            assert_eq!(i.init(), Fmi3Status::Error);
        }
    }
    i.clear();
    i
}

/// One valid-looking call of `call` (no value references where the FMU has no variable of
/// that type; a real input where it has one).
fn invoke(i: &Inst, call: Call) -> Fmi3Status {
    use Call as C;
    let f = i.fmu;
    let c = i.c;
    let null = std::ptr::null_mut::<c_void>();
    let input = f.first("input", "Real");
    let output = f.first("output", "Real");
    let (ri, n_ri) = input.map_or((0, 0), |v| (v, 1));
    let (ro, n_ro) = output.map_or((0, 0), |v| (v, 1));
    let mut r = [0.0f64; 8];
    let mut b = [0u8; 8];
    let mut n = 0usize;
    let mut st: Fmi3FmuState = std::ptr::null_mut();
    type Arr<T> = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, T, usize) -> Fmi3Status;
    let nx = if i.me && f.name == "AeroPendulum" { 3 } else { 0 };
    let nz = if i.me && f.name == "AeroPendulum" { 2 } else { 0 };
    unsafe {
        let name = call.name();
        match call {
            C::FreeInstance => unreachable!(),
            C::SetDebugLogging => f.get(fmi3SetDebugLogging::SYMBOL)(c, 1, 0, std::ptr::null()),
            C::EnterInitializationMode => i.enter_init(),
            C::GetFloat64 => f.get(fmi3GetFloat64::SYMBOL)(c, &ro, n_ro, r.as_mut_ptr(), n_ro),
            C::SetFloat64 => f.get(fmi3SetFloat64::SYMBOL)(c, &ri, n_ri, [0.1].as_ptr(), n_ri),
            C::GetBoolean => f.get(fmi3GetBoolean::SYMBOL)(c, std::ptr::null(), 0, b.as_mut_ptr(), 0),
            C::GetClock => f.get(fmi3GetClock::SYMBOL)(c, std::ptr::null(), 0, b.as_mut_ptr()),
            C::SetClock => f.get(fmi3SetClock::SYMBOL)(c, std::ptr::null(), 0, b.as_ptr()),
            C::GetBinary => f
                .get(fmi3GetBinary::SYMBOL)(c, std::ptr::null(), 0, std::ptr::null_mut(), std::ptr::null_mut(), 0),
            C::SetBinary => f
                .get(fmi3SetBinary::SYMBOL)(c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null(), 0),
            _ if name.starts_with("fmi3Get")
                && !name.contains("FMUState")
                && !is_clock(call)
                && !name.contains("Derivative")
                && !name.contains("Continuous")
                && !name.contains("EventIndicators")
                && !name.contains("Nominals")
                && !name.contains("Dependencies") =>
            {
                // A typed getter with no value references (the buffer is big enough for any type).
                f.f::<Arr<*mut c_void>>(name)(c, std::ptr::null(), 0, r.as_mut_ptr() as *mut c_void, 0)
            }
            _ if name.starts_with("fmi3Set")
                && !name.contains("FMUState")
                && !is_clock(call)
                && !name.contains("Continuous")
                && call != C::SetTime =>
            {
                f.f::<Arr<*const c_void>>(name)(c, std::ptr::null(), 0, r.as_ptr() as *const c_void, 0)
            }
            C::GetNumberOfVariableDependencies => {
                f.get(fmi3GetNumberOfVariableDependencies::SYMBOL)(c, 0, &mut n)
            }
            C::GetVariableDependencies => f.get(fmi3GetVariableDependencies::SYMBOL)(
                c,
                0,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                0,
            ),
            C::GetFMUState => {
                let s = f.get(fmi3GetFMUState::SYMBOL)(c, &mut st);
                if !st.is_null() {
                    f.get(fmi3FreeFMUState::SYMBOL)(
                        c, &mut st,
                    );
                }
                s
            }
            C::SetFMUState => {
                f.get(fmi3SetFMUState::SYMBOL)(c, 0x1000 as *mut c_void)
            }
            C::FreeFMUState => f.get(fmi3FreeFMUState::SYMBOL)(c, &mut st),
            C::SerializedFMUStateSize => f
                .get(fmi3SerializedFMUStateSize::SYMBOL)(
                    c,
                    0x1000 as *mut c_void,
                    &mut n,
                ),
            C::SerializeFMUState => f
                .get(fmi3SerializeFMUState::SYMBOL)(
                    c,
                    0x1000 as *mut c_void,
                    b.as_mut_ptr(),
                    0,
                ),
            C::DeserializeFMUState => f
                .get(fmi3DeserializeFMUState::SYMBOL)(
                    c,
                    b.as_ptr(),
                    4,
                    &mut st,
                ),
            C::GetDirectionalDerivative | C::GetAdjointDerivative => f.get(pick!(name; fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative))(
                c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                r.as_mut_ptr(),
                0,
            ),
            C::GetIntervalDecimal | C::GetIntervalFraction | C::GetShiftDecimal | C::GetShiftFraction => f
                .f::<unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *mut c_void, *mut c_void, *mut c_void) -> Fmi3Status>(
                    name,
                )(c, std::ptr::null(), 0, null, null, null),
            C::SetIntervalDecimal | C::SetIntervalFraction | C::SetShiftDecimal | C::SetShiftFraction => f
                .f::<unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const c_void, *const c_void) -> Fmi3Status>(
                    name,
                )(c, std::ptr::null(), 0, null, null),
            C::UpdateDiscreteStates => f.get(fmi3UpdateDiscreteStates::SYMBOL)(
                c,
                &mut b[0],
                &mut b[1],
                &mut b[2],
                &mut b[3],
                &mut b[4],
                &mut r[0],
            ),
            C::CompletedIntegratorStep => f
                .get(fmi3CompletedIntegratorStep::SYMBOL)(
                    c,
                    1,
                    &mut b[0],
                    &mut b[1],
                ),
            C::SetTime => f.get(fmi3SetTime::SYMBOL)(c, 0.0),
            C::SetContinuousStates => {
                let mut x = [0.0; 3];
                if nx > 0 {
                    f.get(fmi3GetContinuousStates::SYMBOL)(c, x.as_mut_ptr(), nx);
                }
                f.get(fmi3SetContinuousStates::SYMBOL)(c, x.as_ptr(), nx)
            }
            C::GetContinuousStateDerivatives | C::GetContinuousStates | C::GetNominalsOfContinuousStates => {
                f.get(pick!(name; fmi3GetContinuousStateDerivatives, fmi3GetContinuousStates, fmi3GetNominalsOfContinuousStates))(c, r.as_mut_ptr(), nx)
            }
            C::GetEventIndicators => f.get(fmi3GetEventIndicators::SYMBOL)(c, r.as_mut_ptr(), nz),
            C::GetNumberOfEventIndicators | C::GetNumberOfContinuousStates => f.get(pick!(name; fmi3GetNumberOfEventIndicators, fmi3GetNumberOfContinuousStates))(c, &mut n),
            C::GetOutputDerivatives => f
                .get(fmi3GetOutputDerivatives::SYMBOL)(c, std::ptr::null(), 0, std::ptr::null(), r.as_mut_ptr(), 0),
            C::DoStep => i.do_step(0.0, 0.002),
            C::ActivateModelPartition => {
                f.get(fmi3ActivateModelPartition::SYMBOL)(c, 0, 0.0)
            }
            // The instance-only functions.
            _ => f.f::<Simple>(name)(c),
        }
    }
}

fn reachable(fmu: &Fmu, me: bool) -> &'static [St] {
    match (me, common::is_rig(&fmu.name)) {
        (true, _) => &[St::I, St::N, St::Ev, St::Ct, St::T],
        (false, true) => &[St::I, St::N, St::E],
        (false, false) => &[St::I, St::N, St::S, St::T],
    }
}

#[test]
fn every_function_in_every_reachable_state_of_both_interfaces() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let mut cases = 0;
    for (name, _) in common::catalogue() {
        let fmu = Fmu::open(&name);
        for me in [false, true] {
            if me && !fmu.me {
                continue;
            }
            for &call in Call::ALL.iter().filter(|c| **c != Call::FreeInstance) {
                for &st in reachable(&fmu, me) {
                    let i = in_state(&fmu, st, me);
                    let status = invoke(&i, call);
                    let log = i.log();
                    if expected(call, me).contains(&st) {
                        assert!(
                            !log.contains("Illegal call sequence"),
                            "{name} me={me}: {} in {st:?}: {log}",
                            call.name()
                        );
                    } else {
                        assert_eq!(status, Fmi3Status::Error, "{name} me={me}: {} in {st:?}", call.name());
                        assert!(
                            log.contains(&format!("{}: Illegal call sequence.", call.name())),
                            "{name} me={me}: {} in {st:?}: {log}",
                            call.name()
                        );
                    }
                    cases += 1;
                }
            }
        }
    }
    // 70 functions; CS: 4 FMUs x 4 states + the rig's 3; ME: 4 FMUs x 5 states.
    assert_eq!(cases, 70 * (4 * 4 + 3 + 4 * 5));
}

#[test]
fn instantiation_refuses_wrong_tokens_names_interfaces_and_event_mode() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    for (name, _) in common::catalogue() {
        let fmu = Fmu::open(&name);
        let sink: Box<Sink> = Box::default();
        let env = &*sink as *const Sink as *mut c_void;
        let cs = fmu.get(fmi3InstantiateCoSimulation::SYMBOL);
        let me = fmu.get(fmi3InstantiateModelExchange::SYMBOL);
        let wrong = c"{00000000-0000-0000-0000-000000000000}";
        let none: *const u32 = std::ptr::null();
        unsafe {
            let r = fmu.resources.as_ptr();
            let t = fmu.token.as_ptr();
            assert!(cs(c"x".as_ptr(), wrong.as_ptr(), r, 0, 1, 0, 0, none, 0, env, Some(record), None).is_null());
            assert!(cs(c"".as_ptr(), t, r, 0, 1, 0, 0, none, 0, env, Some(record), None).is_null());
            assert!(cs(std::ptr::null(), t, r, 0, 1, 0, 0, none, 0, env, Some(record), None).is_null());
            assert!(cs(c"x".as_ptr(), std::ptr::null(), r, 0, 1, 0, 0, none, 0, env, Some(record), None).is_null());
            assert!(cs(c"x".as_ptr(), t, r, 0, 1, 1, 0, none, 0, env, Some(record), None).is_null(), "eventModeUsed");
            // A null logger and a null resource path are allowed.
            let quiet = cs(c"x".as_ptr(), t, std::ptr::null(), 0, 0, 0, 0, none, 0, std::ptr::null_mut(), None, None);
            assert!(!quiet.is_null());
            fmu.get(fmi3FreeInstance::SYMBOL)(quiet);
            fmu.get(fmi3FreeInstance::SYMBOL)(std::ptr::null_mut());
            let m = me(c"x".as_ptr(), t, r, 0, 1, env, Some(record));
            assert_eq!(m.is_null(), !fmu.me, "{name}: Model Exchange");
            if !m.is_null() {
                fmu.get(fmi3FreeInstance::SYMBOL)(m);
            }
            let se = fmu.get(fmi3InstantiateScheduledExecution::SYMBOL);
            assert!(se(c"x".as_ptr(), t, r, 0, 1, env, Some(record), None, None, None).is_null());
        }
        let log: Vec<String> = sink.lock().unwrap().iter().map(|m| m.1.clone()).collect();
        for want in
            ["instantiationToken mismatch", "instanceName is null or empty", "hasEventMode", "ScheduledExecution"]
        {
            assert!(log.iter().any(|m| m.contains(want)), "{name}: {want}: {log:?}");
        }
        assert_eq!(log.iter().any(|m| m.contains("no <ModelExchange>")), !fmu.me, "{name}");
    }
}

#[test]
fn bad_arguments_are_refused_and_change_nothing() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let fmu = Fmu::open("AeroPendulum");
    let i = in_state(&fmu, St::S, false);
    let (set, get) = (fmu.get(fmi3SetFloat64::SYMBOL), fmu.get(fmi3GetFloat64::SYMBOL));
    let (u, kt, theta) = (fmu.vr("u"), fmu.vr("Kt"), fmu.vr("theta"));
    let time = fmu.vars.len() as u32;
    let mut out = [0.0; 2];
    unsafe {
        assert_eq!(set(i.c, [u].as_ptr(), 1, [1.0].as_ptr(), 1), Fmi3Status::Ok);
        assert_eq!(set(i.c, [u].as_ptr(), 1, [f64::NAN].as_ptr(), 1), Fmi3Status::Error);
        assert_eq!(set(i.c, [u].as_ptr(), 1, [1.0, 2.0].as_ptr(), 2), Fmi3Status::Error, "nValues");
        assert_eq!(set(i.c, std::ptr::null(), 1, [1.0].as_ptr(), 1), Fmi3Status::Error, "null references");
        assert_eq!(set(i.c, [9999].as_ptr(), 1, [1.0].as_ptr(), 1), Fmi3Status::Error);
        assert_eq!(set(i.c, [kt].as_ptr(), 1, [0.3].as_ptr(), 1), Fmi3Status::Error, "a fixed parameter in Step Mode");
        assert_eq!(set(i.c, [time].as_ptr(), 1, [1.0].as_ptr(), 1), Fmi3Status::Error, "the independent variable");
        assert_eq!(set(i.c, [u, theta].as_ptr(), 2, [5.0, 1.0].as_ptr(), 2), Fmi3Status::Error, "an output");
        assert_eq!(get(i.c, [u, time].as_ptr(), 2, out.as_mut_ptr(), 2), Fmi3Status::Ok);
        assert_eq!(out, [1.0, 0.0], "u kept its last accepted value; time is the instance's");
        assert_eq!(i.do_step(0.0, 0.0), Fmi3Status::Error, "h = 0");
        assert_eq!(i.do_step(0.5, 0.002), Fmi3Status::Error, "not the current time");
        let p = std::ptr::null_mut();
        assert_eq!(fmu.get(fmi3DoStep::SYMBOL)(i.c, 0.0, 0.002, 1, p, p, p, std::ptr::null_mut()), Fmi3Status::Error);
        assert_eq!(i.do_step(0.0, 0.002), Fmi3Status::Ok, "the instance is fine after the refusals");
        assert_eq!(fmu.get(fmi3SetBoolean::SYMBOL)(i.c, [u].as_ptr(), 1, [1u8].as_ptr(), 1), Fmi3Status::Error);
    }
    let log = i.log();
    for want in ["not finite", "nValues = 2", "unknown value reference 9999", "the independent variable", "not the end"]
    {
        assert!(log.contains(want), "{want}: {log}");
    }
    // A handle that is not live is refused without being read.
    assert_eq!(unsafe { fmu.get(fmi3Terminate::SYMBOL)(0x1000 as *mut c_void) }, Fmi3Status::Error);
}

#[test]
fn ten_thousand_cycles_leak_neither_memory_nor_descriptors() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    for (name, rig) in common::catalogue() {
        let fmu = Fmu::open(&name);
        let cycle = |k: usize| {
            let i = Inst::new(&fmu, false);
            if rig {
                assert_eq!(i.set_string(fmu.vr("port"), "/dev/no-such-rig"), Fmi3Status::Ok);
                assert_eq!(i.init(), Fmi3Status::Error);
            } else {
                assert_eq!(i.init(), Fmi3Status::Ok);
                assert_eq!(i.do_step(0.0, 0.002), Fmi3Status::Ok);
                if k % 10 == 0 {
                    let mut st: Fmi3FmuState = std::ptr::null_mut();
                    unsafe {
                        assert_eq!(fmu.get(fmi3GetFMUState::SYMBOL)(i.c, &mut st), Fmi3Status::Ok);
                        assert_eq!(fmu.get(fmi3FreeFMUState::SYMBOL)(i.c, &mut st), Fmi3Status::Ok);
                    }
                }
                assert_eq!(i.simple("fmi3Terminate"), Fmi3Status::Ok);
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
        eprintln!("{name}: 10000 FMI 3.0 cycles, RSS {rss0} -> {rss1} KiB, fds {fd0} -> {fd1}");
        assert_eq!(fd1, fd0, "{name}: descriptors leaked");
        assert!(rss1 <= rss0 + 1024, "{name}: RSS grew from {rss0} to {rss1} KiB");
    }
}

#[test]
fn strings_are_copied_and_stay_valid_until_the_next_call() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let fmu = Fmu::open("RigAdapter");
    let i = Inst::new(&fmu, false);
    let port = fmu.vr("port");
    {
        let s = String::from("/dev/ttyFAKE0");
        assert_eq!(i.set_string(port, &s), Fmi3Status::Ok);
    } // the caller's buffer is gone
    assert_eq!(i.enter_init(), Fmi3Status::Ok);
    let mut out = [std::ptr::null::<c_char>()];
    unsafe {
        assert_eq!(fmu.get(fmi3GetString::SYMBOL)(i.c, &port, 1, out.as_mut_ptr(), 1), Fmi3Status::Ok);
        assert_eq!(CStr::from_ptr(out[0]).to_str().unwrap(), "/dev/ttyFAKE0");
    }
}
