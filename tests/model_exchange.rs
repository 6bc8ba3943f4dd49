//! AeroPendulum through the Model Exchange interface, in-process: every function in every
//! reachable state against the standard's table (tests/common/fsm.rs, written out
//! independently), bad arguments, the friction event iteration, FMU states across the
//! interfaces, and fmi2GetDirectionalDerivative against central differences of
//! fmi2GetDerivatives.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use common::fsm::{expected_me, Me, ME_STATES};
use common::inproc::{vr, Inst};
use common::rss_kib;
use vtol_fmi::fmi2::api;
use vtol_fmi::fmi2::ffi::*;
use vtol_fmi::fmi2::model_description::guid;
use vtol_fmi::fmi2::Call;
use vtol_fmi::plant::AeroPendulum;

type P = AeroPendulum;

fn me() -> Inst<P> {
    Inst::<P>::try_new("me", &guid::<P>(), FMI2_MODEL_EXCHANGE).expect("a Model Exchange instance")
}

fn set(p: &Inst<P>, pairs: &[(&str, f64)]) {
    for (n, v) in pairs {
        assert_eq!(p.set_real(&[vr::<P>(n)], &[*v]), Fmi2Status::Ok, "{n}");
    }
}

/// An instance in `st` (X, Fatal, is not reachable for the plant).
fn me_in(st: Me) -> Inst<P> {
    let p = me();
    if st != Me::I {
        assert_eq!(p.setup(None), Fmi2Status::Ok);
        assert_eq!(p.enter_init(), Fmi2Status::Ok);
    }
    match st {
        Me::I | Me::N => {}
        Me::V => assert_eq!(p.exit_init(), Fmi2Status::Ok),
        Me::W => {
            assert_eq!(p.exit_init(), Fmi2Status::Ok);
            assert_eq!(unsafe { api::enter_continuous_time_mode::<P>(p.c) }, Fmi2Status::Ok);
        }
        Me::T => {
            assert_eq!(p.exit_init(), Fmi2Status::Ok);
            assert_eq!(p.terminate(), Fmi2Status::Ok);
        }
        Me::E => {
            // The exact zero-order hold with Coulomb friction: refused when initialisation ends.
            set(&p, &[("tau_c", 0.01)]);
            let zoh = vtol_fmi::plant::params::Integrator::Zoh.item();
            assert_eq!(p.set_integer(&[vr::<P>("integrator")], &[zoh]), Fmi2Status::Ok);
            assert_eq!(p.exit_init(), Fmi2Status::Error);
        }
        Me::X => unreachable!(),
    }
    p.clear_log();
    p
}

/// Calls `call` with valid arguments for the plant.
fn invoke(p: &Inst<P>, call: Call, state: Fmi2FmuState) -> Fmi2Status {
    let c = p.c;
    let mut r = [0.0f64; 3];
    let mut i = [0i32; 1];
    let mut s: [Fmi2String; 1] = [std::ptr::null()];
    let theta = vr::<P>("theta");
    let u = vr::<P>("u");
    unsafe {
        match call {
            Call::SetDebugLogging => api::set_debug_logging::<P>(c, 1, 0, std::ptr::null()),
            Call::FreeInstance => unreachable!(),
            Call::SetupExperiment => api::setup_experiment::<P>(c, 0, 0.0, 0.0, 1, 1.0),
            Call::EnterInitializationMode => api::enter_initialization_mode::<P>(c),
            Call::ExitInitializationMode => api::exit_initialization_mode::<P>(c),
            Call::Terminate => api::terminate::<P>(c),
            Call::Reset => api::reset::<P>(c),
            Call::GetReal => api::get_real::<P>(c, &theta, 1, r.as_mut_ptr()),
            Call::GetInteger => api::get_integer::<P>(c, std::ptr::null(), 0, i.as_mut_ptr()),
            Call::GetBoolean => api::get_boolean::<P>(c, std::ptr::null(), 0, i.as_mut_ptr()),
            Call::GetString => api::get_string::<P>(c, std::ptr::null(), 0, s.as_mut_ptr()),
            Call::SetReal => api::set_real::<P>(c, &u, 1, [1.0].as_ptr()),
            Call::SetInteger => api::set_integer::<P>(c, std::ptr::null(), 0, i.as_ptr()),
            Call::SetBoolean => api::set_boolean::<P>(c, std::ptr::null(), 0, i.as_ptr()),
            Call::SetString => api::set_string::<P>(c, std::ptr::null(), 0, s.as_ptr()),
            Call::GetFmuState => {
                let mut mine: Fmi2FmuState = std::ptr::null_mut();
                let st = api::get_fmu_state::<P>(c, &mut mine);
                if !mine.is_null() {
                    api::free_fmu_state::<P>(c, &mut mine);
                }
                st
            }
            Call::SetFmuState => api::set_fmu_state::<P>(c, state),
            Call::FreeFmuState => {
                let mut none: Fmi2FmuState = std::ptr::null_mut();
                api::free_fmu_state::<P>(c, &mut none)
            }
            Call::SerializedFmuStateSize => {
                let mut n = 0usize;
                api::serialized_fmu_state_size::<P>(c, state, &mut n)
            }
            Call::SerializeFmuState => {
                let mut n = 0usize;
                api::serialized_fmu_state_size::<P>(c, state, &mut n);
                let mut buf = vec![0u8; n.max(1)];
                api::serialize_fmu_state::<P>(c, state, buf.as_mut_ptr() as *mut Fmi2Byte, buf.len())
            }
            Call::DeSerializeFmuState => {
                let mut mine: Fmi2FmuState = std::ptr::null_mut();
                let st = api::de_serialize_fmu_state::<P>(c, [0u8; 4].as_ptr() as *const Fmi2Byte, 4, &mut mine);
                if !mine.is_null() {
                    api::free_fmu_state::<P>(c, &mut mine);
                }
                st
            }
            Call::GetDirectionalDerivative => {
                let (unknown, known) = (vr::<P>("thetaddot"), vr::<P>("theta"));
                api::get_directional_derivative::<P>(c, &unknown, 1, &known, 1, [1.0].as_ptr(), r.as_mut_ptr())
            }
            Call::DoStep => api::do_step::<P>(c, 0.0, 0.002, 1),
            Call::CancelStep => api::unsupported::<P>(c, call, "test"),
            Call::GetRealStatus => api::get_real_status::<P>(c, status_kind::LAST_SUCCESSFUL_TIME, r.as_mut_ptr()),
            Call::GetBooleanStatus => api::get_boolean_status::<P>(c, status_kind::TERMINATED, i.as_mut_ptr()),
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::GetStatus
            | Call::GetIntegerStatus
            | Call::GetStringStatus => api::status_unsupported::<P>(c, call, status_kind::DO_STEP_STATUS),
            Call::EnterEventMode => api::enter_event_mode::<P>(c),
            Call::NewDiscreteStates => {
                let mut info = api::Fmi2EventInfo::default();
                api::new_discrete_states::<P>(c, &mut info)
            }
            Call::EnterContinuousTimeMode => api::enter_continuous_time_mode::<P>(c),
            Call::CompletedIntegratorStep => {
                let (mut a, mut b) = (7, 7);
                api::completed_integrator_step::<P>(c, 1, &mut a, &mut b)
            }
            Call::SetTime => api::set_time::<P>(c, 0.25),
            Call::SetContinuousStates => api::set_continuous_states::<P>(c, [0.1, 0.0, 0.0].as_ptr(), 3),
            Call::GetDerivatives => api::get_derivatives::<P>(c, r.as_mut_ptr(), 3),
            Call::GetEventIndicators => api::get_event_indicators::<P>(c, r.as_mut_ptr(), 2),
            Call::GetContinuousStates => api::get_continuous_states::<P>(c, r.as_mut_ptr(), 3),
            Call::GetNominalsOfContinuousStates => api::get_nominals::<P>(c, r.as_mut_ptr(), 3),
        }
    }
}

#[test]
fn every_function_in_every_reachable_model_exchange_state() {
    let owner = me_in(Me::V);
    let mut state: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { api::get_fmu_state::<P>(owner.c, &mut state) }, Fmi2Status::Ok);
    let mut checked = 0;
    for call in Call::ALL.into_iter().chain(Call::MODEL_EXCHANGE) {
        if call == Call::FreeInstance {
            continue;
        }
        for st in ME_STATES.into_iter().filter(|s| *s != Me::X) {
            let p = me_in(st);
            let status = invoke(&p, call, state);
            let log = p.log_text();
            if expected_me(call).contains(&st) {
                assert!(!log.contains("Illegal call sequence"), "{} in {st:?} refused: {log}", call.name());
            } else {
                assert_eq!(status, Fmi2Status::Error, "{} in {st:?} must be refused", call.name());
                assert!(
                    log.contains(&format!("{}: Illegal call sequence.", call.name())),
                    "{} in {st:?}: {log}",
                    call.name()
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, (30 + 10) * 6);
    unsafe { api::free_fmu_state::<P>(owner.c, &mut state) };
}

#[test]
fn bad_counts_and_non_finite_states_are_refused_and_lose_nothing() {
    let p = me_in(Me::W);
    let mut x = [0.0; 3];
    unsafe {
        assert_eq!(api::set_continuous_states::<P>(p.c, [0.3, 0.1, 0.2].as_ptr(), 3), Fmi2Status::Ok);
        assert_eq!(api::set_continuous_states::<P>(p.c, [0.0, f64::NAN, 0.0].as_ptr(), 3), Fmi2Status::Error);
        assert!(p.log_text().contains("thetadot = NaN is not finite"), "{}", p.log_text());
        assert_eq!(api::set_continuous_states::<P>(p.c, [0.0; 2].as_ptr(), 2), Fmi2Status::Error);
        assert_eq!(api::set_continuous_states::<P>(p.c, std::ptr::null(), 3), Fmi2Status::Error);
        assert_eq!(api::get_continuous_states::<P>(p.c, x.as_mut_ptr(), 3), Fmi2Status::Ok);
        assert_eq!(x, [0.3, 0.1, 0.2], "nothing was set by the refused calls");
        assert_eq!(api::get_derivatives::<P>(p.c, x.as_mut_ptr(), 4), Fmi2Status::Error);
        assert_eq!(api::get_event_indicators::<P>(p.c, x.as_mut_ptr(), 3), Fmi2Status::Error);
        assert_eq!(api::set_time::<P>(p.c, f64::INFINITY), Fmi2Status::Error);
        assert_eq!(api::new_discrete_states::<P>(p.c, std::ptr::null_mut()), Fmi2Status::Error, "not in CT mode");
    }
    // The derivatives are the model's: theta' = omega, omega' = (Kt I - B omega - K theta) / J, I' = (V - Rm I) / Lm.
    let mut dx = [0.0; 3];
    assert_eq!(unsafe { api::get_derivatives::<P>(p.c, dx.as_mut_ptr(), 3) }, Fmi2Status::Ok);
    let a = vtol_fmi::arm::MotorArm::TABLE1;
    assert_eq!(dx[0], 0.1);
    assert!((dx[1] - (a.kt * 0.2 - a.b * 0.1 - a.k * 0.3) / a.j).abs() < 1e-12);
    assert!((dx[2] - (0.0 - a.rm * 0.2) / a.lm).abs() < 1e-12);
}

#[test]
fn a_co_simulation_instance_refuses_model_exchange_and_the_reverse() {
    let cs = Inst::<P>::new("cs");
    cs.init();
    let mut x = [0.0; 3];
    assert_eq!(unsafe { api::get_continuous_states::<P>(cs.c, x.as_mut_ptr(), 3) }, Fmi2Status::Error);
    assert!(cs.log_text().contains("(a CoSimulation instance)"), "{}", cs.log_text());
    let m = me_in(Me::V);
    assert_eq!(m.step(0.0, 0.002), Fmi2Status::Error);
    assert!(m.log_text().contains("(a ModelExchange instance)"), "{}", m.log_text());
    // A saved Event Mode state cannot be entered by the Co-Simulation instance.
    let mut st: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { api::get_fmu_state::<P>(m.c, &mut st) }, Fmi2Status::Ok);
    let mut size = 0usize;
    assert_eq!(unsafe { api::serialized_fmu_state_size::<P>(m.c, st, &mut size) }, Fmi2Status::Ok);
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { api::serialize_fmu_state::<P>(m.c, st, bytes.as_mut_ptr() as *mut Fmi2Byte, size) },
        Fmi2Status::Ok
    );
    let mut into_cs: Fmi2FmuState = std::ptr::null_mut();
    unsafe {
        api::de_serialize_fmu_state::<P>(cs.c, bytes.as_ptr() as *const Fmi2Byte, size, &mut into_cs);
        assert_eq!(api::set_fmu_state::<P>(cs.c, into_cs), Fmi2Status::Error);
        api::free_fmu_state::<P>(cs.c, &mut into_cs);
        api::free_fmu_state::<P>(m.c, &mut st);
    }
    assert!(cs.log_text().contains("cannot enter"), "{}", cs.log_text());
}

#[test]
fn the_friction_event_iteration_ends_and_reinitialises_omega() {
    let p = me();
    assert_eq!(p.setup(None), Fmi2Status::Ok);
    assert_eq!(p.enter_init(), Fmi2Status::Ok);
    set(&p, &[("tau_c", 0.03), ("tau_s", 0.05), ("omega_0", 0.2)]);
    assert_eq!(p.exit_init(), Fmi2Status::Ok);
    let mut info = api::Fmi2EventInfo::default();
    unsafe {
        assert_eq!(api::new_discrete_states::<P>(p.c, &mut info), Fmi2Status::Ok);
        assert_eq!((info.new_discrete_states_needed, info.values_of_continuous_states_changed), (0, 0));
        assert_eq!(info.next_event_time_defined, 0);
        assert_eq!(api::enter_continuous_time_mode::<P>(p.c), Fmi2Status::Ok);
        // The solver carried omega across zero: z[0] changed sign, the master enters Event Mode.
        let mut z = [0.0; 2];
        assert_eq!(api::get_event_indicators::<P>(p.c, z.as_mut_ptr(), 2), Fmi2Status::Ok);
        assert!(z[0] > 0.0);
        assert_eq!(api::set_continuous_states::<P>(p.c, [0.01, -1e-7, 0.0].as_ptr(), 3), Fmi2Status::Ok);
        assert_eq!(api::get_event_indicators::<P>(p.c, z.as_mut_ptr(), 2), Fmi2Status::Ok);
        assert!(z[0] < 0.0);
        assert_eq!(api::enter_event_mode::<P>(p.c), Fmi2Status::Ok);
        // One iteration: omega re-initialised to 0, stuck, no further iteration needed.
        for k in 0..3 {
            assert_eq!(api::new_discrete_states::<P>(p.c, &mut info), Fmi2Status::Ok);
            assert_eq!(info.new_discrete_states_needed, 0, "iteration {k}");
            assert_eq!(info.values_of_continuous_states_changed, i32::from(k == 0), "iteration {k}");
        }
        let mut x = [1.0; 3];
        assert_eq!(api::get_continuous_states::<P>(p.c, x.as_mut_ptr(), 3), Fmi2Status::Ok);
        assert_eq!(x[1], 0.0);
    }
    assert!(p.log_text().contains("friction mode sliding forward -> stuck"), "{}", p.log_text());
}

/// fmi2GetDirectionalDerivative of every state derivative and output against central
/// differences of fmi2GetDerivatives and fmi2GetReal, at sin gravity and 60 degrees.
#[test]
fn directional_derivatives_match_central_differences() {
    let p = me();
    assert_eq!(p.setup(None), Fmi2Status::Ok);
    assert_eq!(p.enter_init(), Fmi2Status::Ok);
    assert_eq!(p.set_integer(&[vr::<P>("gravity")], &[2]), Fmi2Status::Ok);
    set(&p, &[("v_db", 0.5), ("u", 3.0)]);
    assert_eq!(p.exit_init(), Fmi2Status::Ok);
    assert_eq!(unsafe { api::enter_continuous_time_mode::<P>(p.c) }, Fmi2Status::Ok);
    let x0 = [60f64.to_radians(), 0.3, 1.2];
    let unknowns: Vec<u32> = ["thetadot", "thetaddot", "der(I)", "theta", "I"].iter().map(|n| vr::<P>(n)).collect();
    let knowns = [("theta", 0), ("thetadot", 1), ("I", 2), ("u", 3), ("u_dist", 4), ("tau_d", 5)];
    let eval = |dx: [f64; 6]| -> Vec<f64> {
        let x = [x0[0] + dx[0], x0[1] + dx[1], x0[2] + dx[2]];
        unsafe { api::set_continuous_states::<P>(p.c, x.as_ptr(), 3) };
        set(&p, &[("u", 3.0 + dx[3]), ("u_dist", dx[4]), ("tau_d", dx[5])]);
        let (_, y) = p.get_real(&unknowns);
        y
    };
    for (name, k) in knowns {
        let h = 1e-6;
        let mut plus = [0.0; 6];
        plus[k] = h;
        let mut minus = [0.0; 6];
        minus[k] = -h;
        let (a, b) = (eval(plus), eval(minus));
        eval([0.0; 6]);
        let known = vr::<P>(name);
        let mut dv = vec![0.0; unknowns.len()];
        let st = unsafe {
            api::get_directional_derivative::<P>(
                p.c,
                unknowns.as_ptr(),
                unknowns.len(),
                &known,
                1,
                [1.0].as_ptr(),
                dv.as_mut_ptr(),
            )
        };
        assert_eq!(st, Fmi2Status::Ok, "{}", p.log_text());
        for j in 0..unknowns.len() {
            let fd = (a[j] - b[j]) / (2.0 * h);
            assert!((dv[j] - fd).abs() <= 1e-6 * (1.0 + fd.abs()), "d unknown {j} / d {name}: {} vs {fd}", dv[j]);
        }
    }
    // A pair the model does not provide is an error naming it.
    let (unknown, known) = (vr::<P>("thetaddot"), vr::<P>("J"));
    let mut out = [0.0];
    let st =
        unsafe { api::get_directional_derivative::<P>(p.c, &unknown, 1, &known, 1, [1.0].as_ptr(), out.as_mut_ptr()) };
    assert_eq!(st, Fmi2Status::Error);
    assert!(p.log_text().contains("d thetaddot / d J is not provided"), "{}", p.log_text());
}

/// LqRviController as Model Exchange: no continuous states, a time event at every sample
/// instant, its tick in fmi2NewDiscreteStates from the inputs set in Event Mode (so u answers
/// them at once), and no second tick at the same instant.
#[test]
fn the_controller_ticks_at_its_time_events_from_the_inputs_of_that_instant() {
    use vtol_fmi::controller::LqRviController as C;
    let c = Inst::<C>::try_new("ctl", &guid::<C>(), FMI2_MODEL_EXCHANGE).expect("ME controller");
    assert_eq!(c.setup(None), Fmi2Status::Ok);
    assert_eq!(c.enter_init(), Fmi2Status::Ok);
    assert_eq!(c.set_real(&[vr::<C>("theta_ref")], &[1.0]), Fmi2Status::Ok);
    assert_eq!(c.exit_init(), Fmi2Status::Ok);
    let mut info = api::Fmi2EventInfo::default();
    let u = |c: &Inst<C>| c.get_real(&[vr::<C>("u")]).1[0];
    unsafe {
        assert_eq!(api::new_discrete_states::<C>(c.c, &mut info), Fmi2Status::Ok);
        assert_eq!((info.next_event_time_defined, info.next_event_time), (1, 0.002));
        let u0 = u(&c);
        assert_eq!(api::enter_continuous_time_mode::<C>(c.c), Fmi2Status::Ok);
        // Between instants nothing ticks, whatever the inputs.
        assert_eq!(api::set_time::<C>(c.c, 0.001), Fmi2Status::Ok);
        assert_eq!(c.set_real(&[vr::<C>("theta")], &[0.5]), Fmi2Status::Ok);
        assert_eq!(u(&c), u0);
        // At the time event the tick takes the inputs of that instant.
        assert_eq!(api::set_time::<C>(c.c, 0.002), Fmi2Status::Ok);
        assert_eq!(api::enter_event_mode::<C>(c.c), Fmi2Status::Ok);
        assert_eq!(c.set_real(&[vr::<C>("theta")], &[0.25]), Fmi2Status::Ok);
        assert_eq!(api::new_discrete_states::<C>(c.c, &mut info), Fmi2Status::Ok);
        assert!((info.next_event_time - 0.004).abs() < 1e-15);
        let u1 = u(&c);
        assert_ne!(u1, u0);
        let (_, e) = c.get_real(&[vr::<C>("e")]);
        assert_eq!(e[0], 0.75, "e = theta_ref - theta at the instant, from the input set in Event Mode");
        // A second iteration at the same instant does not tick again.
        assert_eq!(api::new_discrete_states::<C>(c.c, &mut info), Fmi2Status::Ok);
        assert_eq!(u(&c), u1);
        assert_eq!(info.new_discrete_states_needed, 0);
    }
}

/// 10,000 Model Exchange lifecycles (instantiate, initialise, event iteration, Continuous-Time
/// Mode, states, derivatives, indicators, a directional derivative, an FMU state, terminate,
/// free): the resident set stays flat.
#[test]
fn ten_thousand_model_exchange_cycles_leak_no_memory() {
    let cycle = || {
        let p = me_in(Me::W);
        let mut x = [0.0; 3];
        let mut z = [0.0; 2];
        let mut st: Fmi2FmuState = std::ptr::null_mut();
        unsafe {
            assert_eq!(api::set_continuous_states::<P>(p.c, [0.2, 0.1, 0.3].as_ptr(), 3), Fmi2Status::Ok);
            assert_eq!(api::get_derivatives::<P>(p.c, x.as_mut_ptr(), 3), Fmi2Status::Ok);
            assert_eq!(api::get_event_indicators::<P>(p.c, z.as_mut_ptr(), 2), Fmi2Status::Ok);
            let (unknown, known) = (vr::<P>("thetaddot"), vr::<P>("I"));
            let mut dv = [0.0];
            let s = api::get_directional_derivative::<P>(p.c, &unknown, 1, &known, 1, [1.0].as_ptr(), dv.as_mut_ptr());
            assert_eq!(s, Fmi2Status::Ok);
            assert_eq!(api::get_fmu_state::<P>(p.c, &mut st), Fmi2Status::Ok);
            assert_eq!(api::set_fmu_state::<P>(p.c, st), Fmi2Status::Ok);
            api::free_fmu_state::<P>(p.c, &mut st);
            assert_eq!(api::enter_event_mode::<P>(p.c), Fmi2Status::Ok);
        }
        assert_eq!(p.terminate(), Fmi2Status::Ok);
    };
    for _ in 0..500 {
        cycle();
    }
    let before = rss_kib();
    for _ in 0..10_000 {
        cycle();
    }
    let grown = rss_kib().saturating_sub(before);
    eprintln!("AeroPendulum: 10000 Model Exchange cycles, RSS grew {grown} KiB");
    assert!(grown < 1024, "RSS grew {grown} KiB over 10,000 cycles");
}

/// The Co-Simulation interface gives the same exact partials (providesDirectionalDerivative
/// on <CoSimulation> too): outputs and state derivatives against states and inputs at the
/// state the instance holds.
#[test]
fn co_simulation_gives_the_same_directional_derivatives() {
    let cs = Inst::<P>::new("cs");
    assert_eq!(cs.setup(None), Fmi2Status::Ok);
    assert_eq!(cs.enter_init(), Fmi2Status::Ok);
    set(&cs, &[("theta_0", 0.4), ("I_0", 0.7), ("u", 2.0)]);
    assert_eq!(cs.exit_init(), Fmi2Status::Ok);
    let m = me_in(Me::W);
    unsafe { api::set_continuous_states::<P>(m.c, [0.4, 0.0, 0.7].as_ptr(), 3) };
    set(&m, &[("u", 2.0)]);
    let unknowns: Vec<u32> = ["thetaddot", "der(I)", "theta"].iter().map(|n| vr::<P>(n)).collect();
    for known in ["theta", "thetadot", "I", "u", "tau_d"] {
        let k = vr::<P>(known);
        let (mut a, mut b) = (vec![0.0; 3], vec![0.0; 3]);
        unsafe {
            let s1 =
                api::get_directional_derivative::<P>(cs.c, unknowns.as_ptr(), 3, &k, 1, [1.0].as_ptr(), a.as_mut_ptr());
            let s2 =
                api::get_directional_derivative::<P>(m.c, unknowns.as_ptr(), 3, &k, 1, [1.0].as_ptr(), b.as_mut_ptr());
            assert_eq!((s1, s2), (Fmi2Status::Ok, Fmi2Status::Ok), "{}", cs.log_text());
        }
        assert_eq!(a, b, "d / d {known}");
    }
}
