//! Misuse and resources against every FMI 3.0 binary (dist/fmi3/), through dlopen and the C
//! ABI: every instance function in every reachable state of both interfaces against a state
//! table written from FMI 3.0 sections 2.3.1, 3.2 and 4.2 (not from the layer's masks), null
//! and absurd arguments, wrong tokens and interfaces, 10,000 instantiate/initialise/step/free
//! cycles, and Boolean and String arguments at their C sizes.
// Tests call the FMI C functions directly, with arguments built to the FMI 3.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

use common::dl3::{record, Fmu, Inst, InstCs, InstMe, Simple, Sink};
use common::fsm3::{expected, is_clock, St};
use common::{fds, rss_kib};
use vtol_fmi::fmi3::ffi::*;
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
    type Arr4<T> = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, T) -> Fmi3Status;
    type Count = unsafe extern "C" fn(Fmi3Instance, *mut usize) -> Fmi3Status;
    type Vec3 = unsafe extern "C" fn(Fmi3Instance, *mut f64, usize) -> Fmi3Status;
    let nx = if i.me && f.name == "AeroPendulum" { 3 } else { 0 };
    let nz = if i.me && f.name == "AeroPendulum" { 2 } else { 0 };
    unsafe {
        let name = call.name();
        match call {
            C::FreeInstance => unreachable!(),
            C::SetDebugLogging => f.f::<unsafe extern "C" fn(Fmi3Instance, u8, usize, *const Fmi3String) -> Fmi3Status>(
                name,
            )(c, 1, 0, std::ptr::null()),
            C::EnterInitializationMode => i.enter_init(),
            C::GetFloat64 => f.f::<Arr<*mut f64>>(name)(c, &ro, n_ro, r.as_mut_ptr(), n_ro),
            C::SetFloat64 => f.f::<Arr<*const f64>>(name)(c, &ri, n_ri, [0.1].as_ptr(), n_ri),
            C::GetBoolean => f.f::<Arr<*mut u8>>(name)(c, std::ptr::null(), 0, b.as_mut_ptr(), 0),
            C::GetClock => f.f::<Arr4<*mut u8>>(name)(c, std::ptr::null(), 0, b.as_mut_ptr()),
            C::SetClock => f.f::<Arr4<*const u8>>(name)(c, std::ptr::null(), 0, b.as_ptr()),
            C::GetBinary => f
                .f::<unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *mut usize, *mut Fmi3Binary, usize) -> Fmi3Status>(
                    name,
                )(c, std::ptr::null(), 0, std::ptr::null_mut(), std::ptr::null_mut(), 0),
            C::SetBinary => f
                .f::<unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const usize, *const Fmi3Binary, usize) -> Fmi3Status>(
                    name,
                )(c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null(), 0),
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
                f.f::<unsafe extern "C" fn(Fmi3Instance, u32, *mut usize) -> Fmi3Status>(name)(c, 0, &mut n)
            }
            C::GetVariableDependencies => f.f::<unsafe extern "C" fn(
                Fmi3Instance,
                u32,
                *mut usize,
                *mut u32,
                *mut usize,
                *mut c_int,
                usize,
            ) -> Fmi3Status>(name)(
                c,
                0,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                0,
            ),
            C::GetFMUState => {
                let s = f.f::<unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status>(name)(c, &mut st);
                if !st.is_null() {
                    f.f::<unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status>("fmi3FreeFMUState")(
                        c, &mut st,
                    );
                }
                s
            }
            C::SetFMUState => {
                f.f::<unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState) -> Fmi3Status>(name)(c, 0x1000 as *mut c_void)
            }
            C::FreeFMUState => f.f::<unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status>(name)(c, &mut st),
            C::SerializedFMUStateSize => f
                .f::<unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> Fmi3Status>(name)(
                    c,
                    0x1000 as *mut c_void,
                    &mut n,
                ),
            C::SerializeFMUState => f
                .f::<unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut u8, usize) -> Fmi3Status>(name)(
                    c,
                    0x1000 as *mut c_void,
                    b.as_mut_ptr(),
                    0,
                ),
            C::DeserializeFMUState => f
                .f::<unsafe extern "C" fn(Fmi3Instance, *const u8, usize, *mut Fmi3FmuState) -> Fmi3Status>(name)(
                    c,
                    b.as_ptr(),
                    4,
                    &mut st,
                ),
            C::GetDirectionalDerivative | C::GetAdjointDerivative => f.f::<unsafe extern "C" fn(
                Fmi3Instance,
                *const u32,
                usize,
                *const u32,
                usize,
                *const f64,
                usize,
                *mut f64,
                usize,
            ) -> Fmi3Status>(name)(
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
            C::UpdateDiscreteStates => f.f::<unsafe extern "C" fn(
                Fmi3Instance,
                *mut u8,
                *mut u8,
                *mut u8,
                *mut u8,
                *mut u8,
                *mut f64,
            ) -> Fmi3Status>(name)(
                c,
                &mut b[0],
                &mut b[1],
                &mut b[2],
                &mut b[3],
                &mut b[4],
                &mut r[0],
            ),
            C::CompletedIntegratorStep => f
                .f::<unsafe extern "C" fn(Fmi3Instance, u8, *mut u8, *mut u8) -> Fmi3Status>(name)(
                    c,
                    1,
                    &mut b[0],
                    &mut b[1],
                ),
            C::SetTime => f.f::<unsafe extern "C" fn(Fmi3Instance, f64) -> Fmi3Status>(name)(c, 0.0),
            C::SetContinuousStates => {
                let mut x = [0.0; 3];
                if nx > 0 {
                    f.f::<Vec3>("fmi3GetContinuousStates")(c, x.as_mut_ptr(), nx);
                }
                f.f::<unsafe extern "C" fn(Fmi3Instance, *const f64, usize) -> Fmi3Status>(name)(c, x.as_ptr(), nx)
            }
            C::GetContinuousStateDerivatives | C::GetContinuousStates | C::GetNominalsOfContinuousStates => {
                f.f::<Vec3>(name)(c, r.as_mut_ptr(), nx)
            }
            C::GetEventIndicators => f.f::<Vec3>(name)(c, r.as_mut_ptr(), nz),
            C::GetNumberOfEventIndicators | C::GetNumberOfContinuousStates => f.f::<Count>(name)(c, &mut n),
            C::GetOutputDerivatives => f
                .f::<unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const i32, *mut f64, usize) -> Fmi3Status>(
                    name,
                )(c, std::ptr::null(), 0, std::ptr::null(), r.as_mut_ptr(), 0),
            C::DoStep => i.do_step(0.0, 0.002),
            C::ActivateModelPartition => {
                f.f::<unsafe extern "C" fn(Fmi3Instance, u32, f64) -> Fmi3Status>(name)(c, 0, 0.0)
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
    // 70 functions; CS: 3 FMUs x 4 states + the rig's 3; ME: 3 FMUs x 5 states.
    assert_eq!(cases, 70 * (3 * 4 + 3 + 3 * 5));
}

#[test]
fn instantiation_refuses_wrong_tokens_names_interfaces_and_event_mode() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    for (name, _) in common::catalogue() {
        let fmu = Fmu::open(&name);
        let sink: Box<Sink> = Box::default();
        let env = &*sink as *const Sink as *mut c_void;
        let cs = fmu.f::<InstCs>("fmi3InstantiateCoSimulation");
        let me = fmu.f::<InstMe>("fmi3InstantiateModelExchange");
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
            fmu.f::<unsafe extern "C" fn(Fmi3Instance)>("fmi3FreeInstance")(quiet);
            fmu.f::<unsafe extern "C" fn(Fmi3Instance)>("fmi3FreeInstance")(std::ptr::null_mut());
            let m = me(c"x".as_ptr(), t, r, 0, 1, env, Some(record));
            assert_eq!(m.is_null(), !fmu.me, "{name}: Model Exchange");
            if !m.is_null() {
                fmu.f::<unsafe extern "C" fn(Fmi3Instance)>("fmi3FreeInstance")(m);
            }
            type Se = unsafe extern "C" fn(
                Fmi3String,
                Fmi3String,
                Fmi3String,
                u8,
                u8,
                *mut c_void,
                Fmi3LogMessageCallback,
                Option<unsafe extern "C" fn()>,
                Option<unsafe extern "C" fn()>,
                Option<unsafe extern "C" fn()>,
            ) -> Fmi3Instance;
            let se = fmu.f::<Se>("fmi3InstantiateScheduledExecution");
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
    type Set = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const f64, usize) -> Fmi3Status;
    type Get = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *mut f64, usize) -> Fmi3Status;
    let (set, get) = (fmu.f::<Set>("fmi3SetFloat64"), fmu.f::<Get>("fmi3GetFloat64"));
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
        type Step = unsafe extern "C" fn(Fmi3Instance, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Fmi3Status;
        let p = std::ptr::null_mut();
        assert_eq!(fmu.f::<Step>("fmi3DoStep")(i.c, 0.0, 0.002, 1, p, p, p, std::ptr::null_mut()), Fmi3Status::Error);
        assert_eq!(i.do_step(0.0, 0.002), Fmi3Status::Ok, "the instance is fine after the refusals");
        type Bool = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const u8, usize) -> Fmi3Status;
        assert_eq!(fmu.f::<Bool>("fmi3SetBoolean")(i.c, [u].as_ptr(), 1, [1u8].as_ptr(), 1), Fmi3Status::Error);
    }
    let log = i.log();
    for want in ["not finite", "nValues = 2", "unknown value reference 9999", "the independent variable", "not the end"]
    {
        assert!(log.contains(want), "{want}: {log}");
    }
    // A handle that is not live is refused without being read.
    assert_eq!(unsafe { fmu.f::<Simple>("fmi3Terminate")(0x1000 as *mut c_void) }, Fmi3Status::Error);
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
                    type S = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
                    let mut st: Fmi3FmuState = std::ptr::null_mut();
                    unsafe {
                        assert_eq!(fmu.f::<S>("fmi3GetFMUState")(i.c, &mut st), Fmi3Status::Ok);
                        assert_eq!(fmu.f::<S>("fmi3FreeFMUState")(i.c, &mut st), Fmi3Status::Ok);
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
    type G = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *mut *const c_char, usize) -> Fmi3Status;
    let mut out = [std::ptr::null::<c_char>()];
    unsafe {
        assert_eq!(fmu.f::<G>("fmi3GetString")(i.c, &port, 1, out.as_mut_ptr(), 1), Fmi3Status::Ok);
        assert_eq!(CStr::from_ptr(out[0]).to_str().unwrap(), "/dev/ttyFAKE0");
    }
}
