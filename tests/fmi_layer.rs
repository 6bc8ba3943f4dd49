//! The FMI 2.0 export layer in-process: every function in every reachable state, argument
//! checks, instantiation checks, logging, panic containment, FMU state and reset.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use std::ffi::CString;
use std::sync::OnceLock;

use common::fsm::{expected, St, STATES};
use common::inproc::{vr, Inst};
use serde::{Deserialize, Serialize};
use vtol_fmi::fmi2::api;
use vtol_fmi::fmi2::ffi::*;
use vtol_fmi::fmi2::model_description::guid;
use vtol_fmi::fmi2::Call;
use vtol_fmi::fmu::{EnumItem, EnumType, FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Variable};
use vtol_fmi::real_var;
use vtol_fmi::units::UNITS;

/// A test model whose `behaviour` input makes the next step succeed, discard, fail,
/// panic or fail fatally, so that every lifecycle state can be reached.
#[derive(Default, Serialize, Deserialize)]
struct Probe {
    x: f64,
    behaviour: i32,
    y: f64,
    gain: f64,
    mode: i32,
    flag: bool,
    label: String,
}

static PROBE_INFO: ModelInfo = ModelInfo {
    identifier: "Probe",
    description: "test model",
    interface_date: "2026-12-12T00:00:00Z",
    default_experiment: (0.0, 1.0, 0.1),
    units: UNITS,
    enumerations: &[EnumType {
        name: "Mode",
        items: &[EnumItem { name: "a", description: "" }, EnumItem { name: "b", description: "" }],
    }],
    documentation: "",
};

impl FmuModel for Probe {
    fn info() -> &'static ModelInfo {
        &PROBE_INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        static V: OnceLock<Vec<Variable<Probe>>> = OnceLock::new();
        V.get_or_init(|| {
            vec![
                real_var!(Probe, "x", x).input().unit("V"),
                Variable::integer("behaviour", |m: &Probe| m.behaviour, Some(|m: &mut Probe, v| m.behaviour = v))
                    .input(),
                Variable::real("y", |m: &Probe| m.y, None).output(&[]),
                real_var!(Probe, "gain", gain).parameter().min(0.0).max(10.0),
                Variable::enumeration("mode", "Mode", |m: &Probe| m.mode, Some(|m: &mut Probe, v| m.mode = v))
                    .parameter(),
                Variable::boolean("flag", |m: &Probe| m.flag, Some(|m: &mut Probe, v| m.flag = v)).parameter(),
                Variable::string(
                    "label",
                    |m: &Probe| m.label.clone(),
                    Some(|m: &mut Probe, v: &str| m.label = v.into()),
                )
                .parameter(),
            ]
        })
    }

    fn new(_env: &ModelEnv) -> Self {
        Probe { gain: 1.0, mode: 1, label: "start".into(), ..Default::default() }
    }

    fn initialize(&mut self, _t: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, log: &mut ModelLog) -> Result<(), ModelError> {
        match self.behaviour {
            0 => {
                self.y += self.gain * self.x * h;
                Ok(())
            }
            1 => Err(ModelError::discard("probe discards")),
            2 => Err(ModelError::error("probe fails")),
            3 => panic!("probe panics with 100% and %s %n"),
            4 => Err(ModelError::fatal("probe is fatal")),
            _ => {
                log.warning("probe warns");
                Ok(())
            }
        }
    }

    fn capabilities() -> vtol_fmi::fmu::Capabilities<Self> {
        vtol_fmi::fmu::Capabilities::co_simulation().with_state()
    }
}

vtol_fmi::serde_fmu_state!(Probe);

const X: u32 = 0;
const BEHAVIOUR: u32 = 1;
const Y: u32 = 2;
const GAIN: u32 = 3;
const MODE: u32 = 4;
const FLAG: u32 = 5;
const LABEL: u32 = 6;

fn probe_in(state: St) -> Inst<Probe> {
    let p = Inst::<Probe>::new("probe");
    let fail_with = |b: i32, want: Fmi2Status| {
        p.init();
        assert_eq!(p.set_integer(&[BEHAVIOUR], &[b]), Fmi2Status::Ok);
        assert_eq!(p.step(0.0, 0.1), want);
    };
    match state {
        St::I => {}
        St::N => {
            assert_eq!(p.setup(None), Fmi2Status::Ok);
            assert_eq!(p.enter_init(), Fmi2Status::Ok);
        }
        St::C => p.init(),
        St::F => fail_with(1, Fmi2Status::Discard),
        St::T => {
            p.init();
            assert_eq!(p.terminate(), Fmi2Status::Ok);
        }
        St::E => fail_with(2, Fmi2Status::Error),
        St::X => fail_with(4, Fmi2Status::Fatal),
    }
    p.clear_log();
    p
}

/// A saved state of a probe in StepComplete, for the calls that need one.
fn sample_state() -> (Inst<Probe>, Fmi2FmuState, Vec<u8>) {
    let p = probe_in(St::C);
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { api::get_fmu_state::<Probe>(p.c, &mut s) }, Fmi2Status::Ok);
    let mut size = 0usize;
    assert_eq!(unsafe { api::serialized_fmu_state_size::<Probe>(p.c, s, &mut size) }, Fmi2Status::Ok);
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { api::serialize_fmu_state::<Probe>(p.c, s, bytes.as_mut_ptr() as *mut Fmi2Byte, size) },
        Fmi2Status::Ok
    );
    (p, s, bytes)
}

/// Calls `call` with valid arguments.
fn invoke(p: &Inst<Probe>, call: Call, state: Fmi2FmuState, bytes: &[u8]) -> Fmi2Status {
    let c = p.c;
    let mut r = [0.0f64; 1];
    let mut i = [0i32; 1];
    let mut s: [Fmi2String; 1] = [std::ptr::null()];
    let label = CString::new("new label").unwrap();
    unsafe {
        match call {
            Call::SetDebugLogging => api::set_debug_logging::<Probe>(c, 1, 0, std::ptr::null()),
            Call::FreeInstance => unreachable!("tested separately"),
            Call::SetupExperiment => api::setup_experiment::<Probe>(c, 0, 0.0, 0.0, 1, 1.0),
            Call::EnterInitializationMode => api::enter_initialization_mode::<Probe>(c),
            Call::ExitInitializationMode => api::exit_initialization_mode::<Probe>(c),
            Call::Terminate => api::terminate::<Probe>(c),
            Call::Reset => api::reset::<Probe>(c),
            Call::GetReal => api::get_real::<Probe>(c, &Y, 1, r.as_mut_ptr()),
            Call::GetInteger => api::get_integer::<Probe>(c, &MODE, 1, i.as_mut_ptr()),
            Call::GetBoolean => api::get_boolean::<Probe>(c, &FLAG, 1, i.as_mut_ptr()),
            Call::GetString => api::get_string::<Probe>(c, &LABEL, 1, s.as_mut_ptr()),
            Call::SetReal => api::set_real::<Probe>(c, &X, 1, [2.0].as_ptr()),
            Call::SetInteger => api::set_integer::<Probe>(c, &BEHAVIOUR, 1, [0].as_ptr()),
            Call::SetBoolean => api::set_boolean::<Probe>(c, &FLAG, 1, [1].as_ptr()),
            Call::SetString => api::set_string::<Probe>(c, &LABEL, 1, [label.as_ptr()].as_ptr()),
            Call::GetFmuState => {
                let mut mine: Fmi2FmuState = std::ptr::null_mut();
                let st = api::get_fmu_state::<Probe>(c, &mut mine);
                if !mine.is_null() {
                    api::free_fmu_state::<Probe>(c, &mut mine);
                }
                st
            }
            Call::SetFmuState => api::set_fmu_state::<Probe>(c, state),
            Call::FreeFmuState => {
                let mut none: Fmi2FmuState = std::ptr::null_mut();
                api::free_fmu_state::<Probe>(c, &mut none)
            }
            Call::SerializedFmuStateSize => {
                let mut n = 0usize;
                api::serialized_fmu_state_size::<Probe>(c, state, &mut n)
            }
            Call::SerializeFmuState => {
                let mut buf = vec![0u8; bytes.len()];
                api::serialize_fmu_state::<Probe>(c, state, buf.as_mut_ptr() as *mut Fmi2Byte, buf.len())
            }
            Call::DeSerializeFmuState => {
                let mut mine: Fmi2FmuState = std::ptr::null_mut();
                let st =
                    api::de_serialize_fmu_state::<Probe>(c, bytes.as_ptr() as *const Fmi2Byte, bytes.len(), &mut mine);
                if !mine.is_null() {
                    api::free_fmu_state::<Probe>(c, &mut mine);
                }
                st
            }
            Call::GetDirectionalDerivative => api::unsupported::<Probe>(c, call, "test"),
            Call::SetRealInputDerivatives => api::unsupported::<Probe>(c, call, "test"),
            Call::GetRealOutputDerivatives => api::unsupported::<Probe>(c, call, "test"),
            Call::DoStep => api::do_step::<Probe>(c, 0.0, 0.1, 0),
            Call::CancelStep => api::unsupported::<Probe>(c, call, "test"),
            Call::GetStatus => api::status_unsupported::<Probe>(c, call, status_kind::DO_STEP_STATUS),
            Call::GetRealStatus => api::get_real_status::<Probe>(c, status_kind::LAST_SUCCESSFUL_TIME, r.as_mut_ptr()),
            Call::GetIntegerStatus => api::status_unsupported::<Probe>(c, call, status_kind::DO_STEP_STATUS),
            Call::GetBooleanStatus => api::get_boolean_status::<Probe>(c, status_kind::TERMINATED, i.as_mut_ptr()),
            Call::GetStringStatus => api::status_unsupported::<Probe>(c, call, status_kind::PENDING_STATUS),
            Call::EnterEventMode => api::enter_event_mode::<Probe>(c),
            Call::NewDiscreteStates => {
                let mut info = api::Fmi2EventInfo::default();
                api::new_discrete_states::<Probe>(c, &mut info)
            }
            Call::EnterContinuousTimeMode => api::enter_continuous_time_mode::<Probe>(c),
            Call::CompletedIntegratorStep => {
                let (mut a, mut b) = (0, 0);
                api::completed_integrator_step::<Probe>(c, 1, &mut a, &mut b)
            }
            Call::SetTime => api::set_time::<Probe>(c, 0.5),
            Call::SetContinuousStates => api::set_continuous_states::<Probe>(c, r.as_ptr(), 0),
            Call::GetDerivatives => api::get_derivatives::<Probe>(c, r.as_mut_ptr(), 0),
            Call::GetEventIndicators => api::get_event_indicators::<Probe>(c, r.as_mut_ptr(), 0),
            Call::GetContinuousStates => api::get_continuous_states::<Probe>(c, r.as_mut_ptr(), 0),
            Call::GetNominalsOfContinuousStates => api::get_nominals::<Probe>(c, r.as_mut_ptr(), 0),
        }
    }
}

#[test]
fn every_function_in_every_state() {
    let (owner, state, bytes) = sample_state();
    let mut checked = 0;
    // The Model Exchange functions too: a Co-Simulation instance refuses them in every state.
    for call in Call::ALL.into_iter().chain(Call::MODEL_EXCHANGE) {
        if call == Call::FreeInstance {
            continue;
        }
        for st in STATES {
            let p = probe_in(st);
            let status = invoke(&p, call, state, &bytes);
            let log = p.log_text();
            let illegal = format!("{}: Illegal call sequence.", call.name());
            if expected(call).contains(&st) {
                assert!(!log.contains("Illegal call sequence"), "{} in {st:?} refused: {log}", call.name());
            } else {
                assert_eq!(status, Fmi2Status::Error, "{} in {st:?} must be refused", call.name());
                assert!(log.contains(&illegal), "{} in {st:?}: log {log:?}", call.name());
            }
            checked += 1;
        }
    }
    assert_eq!(checked, (30 + 10) * 7);
    drop(owner);
}

#[test]
fn free_instance_in_every_state_and_null() {
    for st in STATES {
        let p = probe_in(st);
        drop(p); // Inst::drop calls fmi2FreeInstance
    }
    unsafe { api::free_instance::<Probe>(std::ptr::null_mut()) };
}

#[test]
fn instantiate_refuses_with_a_logged_reason() {
    let err = Inst::<Probe>::try_new("p", "{00000000-0000-0000-0000-000000000000}", FMI2_CO_SIMULATION)
        .err()
        .expect("wrong GUID refused");
    assert!(err.iter().any(|(s, _, m)| *s == Fmi2Status::Error as i32 && m.contains("GUID mismatch")), "{err:?}");

    let err = Inst::<Probe>::try_new("p", &guid::<Probe>(), FMI2_MODEL_EXCHANGE).err().expect("ME refused");
    assert!(err.iter().any(|(_, _, m)| m.contains("Co-Simulation")), "{err:?}");

    let err = Inst::<Probe>::try_new("", &guid::<Probe>(), FMI2_CO_SIMULATION).err().expect("empty name refused");
    assert!(err.iter().any(|(_, _, m)| m.contains("instanceName")), "{err:?}");

    // Null callbacks and a null logger: nothing to log to, NULL all the same.
    let g = CString::new(guid::<Probe>()).unwrap();
    let c = unsafe {
        api::instantiate::<Probe>(
            c"p".as_ptr(),
            FMI2_CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
    let cb = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let c = unsafe {
        api::instantiate::<Probe>(c"p".as_ptr(), FMI2_CO_SIMULATION, g.as_ptr(), std::ptr::null(), &cb, 0, 0)
    };
    assert!(c.is_null());
    // A null GUID.
    let sink = common::inproc::Sink::default();
    let cb = common::inproc::callbacks(&sink);
    let c = unsafe {
        api::instantiate::<Probe>(c"p".as_ptr(), FMI2_CO_SIMULATION, std::ptr::null(), std::ptr::null(), &cb, 0, 1)
    };
    assert!(c.is_null());
    assert!(sink.lock().unwrap().iter().any(|(_, _, m)| m.contains("fmuGUID is null")));
}

#[test]
fn value_access_errors_name_the_problem_and_change_nothing() {
    let p = probe_in(St::C);
    // Unknown value reference.
    assert_eq!(p.get_real(&[999]).0, Fmi2Status::Error);
    assert!(p.last_message().contains("unknown value reference 999"), "{}", p.last_message());
    // nvr = 0 with null arrays is a no-op.
    assert_eq!(unsafe { api::get_real::<Probe>(p.c, std::ptr::null(), 0, std::ptr::null_mut()) }, Fmi2Status::Ok);
    assert_eq!(unsafe { api::set_real::<Probe>(p.c, std::ptr::null(), 0, std::ptr::null()) }, Fmi2Status::Ok);
    // Null arrays with nvr > 0.
    assert_eq!(unsafe { api::get_real::<Probe>(p.c, std::ptr::null(), 1, std::ptr::null_mut()) }, Fmi2Status::Error);
    // NaN and infinite inputs are refused; the old value stays.
    assert_eq!(p.set_real(&[X], &[3.0]), Fmi2Status::Ok);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(p.set_real(&[X], &[bad]), Fmi2Status::Error);
        assert!(p.last_message().contains("not finite"), "{}", p.last_message());
    }
    // A rejected multi-value call writes none of its values.
    assert_eq!(p.set_real(&[X, Y], &[5.0, 1.0]), Fmi2Status::Error);
    assert!(p.last_message().contains("'y'") && p.last_message().contains("output"), "{}", p.last_message());
    assert_eq!(p.step(0.0, 0.5), Fmi2Status::Ok);
    assert_eq!(p.get_real(&[Y]), (Fmi2Status::Ok, vec![1.5]), "x stayed 3.0");
    // Wrong type.
    assert_eq!(p.get_real(&[MODE]).0, Fmi2Status::Error);
    assert!(p.last_message().contains("Enumeration"), "{}", p.last_message());
    // A fixed parameter after initialisation.
    assert_eq!(p.set_real(&[GAIN], &[2.0]), Fmi2Status::Error);
    assert!(p.last_message().contains("'gain'") && p.last_message().contains("fixed"), "{}", p.last_message());
}

#[test]
fn bounds_and_enumerations_are_checked() {
    let p = probe_in(St::I);
    // Outside [min, max]: fmi2Discard (section 2.2.7), the value not taken.
    let before = p.get_real(&[GAIN]).1[0];
    assert_eq!(p.set_real(&[GAIN], &[11.0]), Fmi2Status::Discard);
    assert!(p.last_message().contains("outside [0, 10]"), "{}", p.last_message());
    assert_eq!(p.sink.lock().unwrap().last().map(|m| m.1.clone()).as_deref(), Some("logStatusDiscard"));
    assert_eq!(p.get_real(&[GAIN]).1[0], before, "gain kept its value");
    // Not finite: an error.
    assert_eq!(p.set_real(&[GAIN], &[f64::NAN]), Fmi2Status::Error);
    assert_eq!(p.set_integer(&[MODE], &[3]), Fmi2Status::Error);
    assert!(p.last_message().contains("1=a, 2=b"), "{}", p.last_message());
    assert_eq!(p.set_integer(&[MODE], &[2]), Fmi2Status::Ok);
    p.init();
    assert_eq!(p.get_integer(&[MODE]), (Fmi2Status::Ok, vec![2]));
    let mut s: [Fmi2String; 1] = [std::ptr::null()];
    assert_eq!(unsafe { api::get_string::<Probe>(p.c, &LABEL, 1, s.as_mut_ptr()) }, Fmi2Status::Ok);
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(s[0]) }.to_str().unwrap(), "start");
}

#[test]
fn do_step_checks_h_and_the_communication_point() {
    let p = probe_in(St::I);
    assert_eq!(p.setup(Some(1.0)), Fmi2Status::Ok);
    assert_eq!(p.enter_init(), Fmi2Status::Ok);
    assert_eq!(p.exit_init(), Fmi2Status::Ok);
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(p.step(0.0, h), Fmi2Status::Error, "h = {h}");
        assert!(p.last_message().contains("communicationStepSize"), "{}", p.last_message());
    }
    assert_eq!(p.step(0.5, 0.1), Fmi2Status::Error);
    assert!(p.last_message().contains("not the end of the previous step"), "{}", p.last_message());
    // The instance is still usable: errors in arguments lose nothing.
    assert_eq!(p.step(0.0, 0.5), Fmi2Status::Ok);
    // Float jitter in the communication point is accepted.
    assert_eq!(p.step(0.5 + 1e-15, 0.25), Fmi2Status::Ok);
    assert_eq!(p.step(0.75, 0.5), Fmi2Status::Error);
    assert!(p.last_message().contains("stopTime"), "{}", p.last_message());
    assert_eq!(p.step(0.75, 0.25), Fmi2Status::Ok);
    let mut t = 0.0;
    assert_eq!(
        unsafe { api::get_real_status::<Probe>(p.c, status_kind::LAST_SUCCESSFUL_TIME, &mut t) },
        Fmi2Status::Ok
    );
    assert_eq!(t, 1.0);
}

#[test]
fn a_panic_in_the_model_is_contained() {
    let p = probe_in(St::C);
    assert_eq!(p.set_integer(&[BEHAVIOUR], &[3]), Fmi2Status::Ok);
    assert_eq!(p.step(0.0, 0.1), Fmi2Status::Error);
    let log = p.log_text();
    assert!(log.contains("contained panic") && log.contains("100% and %s %n"), "{log}");
    // Now in Error: stepping is illegal, getting values and reset are allowed.
    assert_eq!(p.step(0.0, 0.1), Fmi2Status::Error);
    assert!(p.last_message().contains("Illegal call sequence"));
    assert_eq!(p.get_real(&[Y]).0, Fmi2Status::Ok);
    assert_eq!(p.reset(), Fmi2Status::Ok);
    p.init();
    assert_eq!(p.step(0.0, 0.1), Fmi2Status::Ok);
}

#[test]
fn debug_logging_categories() {
    let p = probe_in(St::C);
    let bad = CString::new("noSuch%s%n").unwrap();
    let cats = [bad.as_ptr()];
    assert_eq!(unsafe { api::set_debug_logging::<Probe>(p.c, 1, 1, cats.as_ptr()) }, Fmi2Status::Error);
    assert!(p.last_message().contains("unknown log category 'noSuch%s%n'"), "{}", p.last_message());
    // Every category off: warnings and errors are silent (section 2.1.5).
    assert_eq!(unsafe { api::set_debug_logging::<Probe>(p.c, 0, 0, std::ptr::null()) }, Fmi2Status::Ok);
    assert_eq!(p.set_integer(&[BEHAVIOUR], &[9]), Fmi2Status::Ok);
    p.clear_log();
    assert_eq!(p.step(0.0, 0.1), Fmi2Status::Warning);
    assert_eq!(p.get_real(&[9999]).0, Fmi2Status::Error);
    assert!(p.log_text().is_empty(), "{}", p.log_text());
    let warn = CString::new("logStatusWarning").unwrap();
    let cats = [warn.as_ptr()];
    assert_eq!(unsafe { api::set_debug_logging::<Probe>(p.c, 1, 1, cats.as_ptr()) }, Fmi2Status::Ok);
    assert_eq!(p.step(0.1, 0.1), Fmi2Status::Warning);
    let got = p.sink.lock().unwrap().last().cloned().unwrap();
    assert_eq!(
        (got.0, got.1.as_str(), got.2.as_str()),
        (Fmi2Status::Warning as i32, "logStatusWarning", "probe warns")
    );
    // Errors only once their category is on.
    p.clear_log();
    assert_eq!(p.get_real(&[9999]).0, Fmi2Status::Error);
    assert!(p.log_text().is_empty(), "{}", p.log_text());
    let err = CString::new("logStatusError").unwrap();
    let cats = [err.as_ptr()];
    assert_eq!(unsafe { api::set_debug_logging::<Probe>(p.c, 1, 1, cats.as_ptr()) }, Fmi2Status::Ok);
    assert_eq!(p.get_real(&[9999]).0, Fmi2Status::Error);
    let got = p.sink.lock().unwrap().last().cloned().unwrap();
    assert_eq!((got.0, got.1.as_str()), (Fmi2Status::Error as i32, "logStatusError"));
    assert!(got.2.contains("unknown value reference 9999"), "{}", got.2);
    // fmi2SetDebugLogging(fmi2False, {"logStatusError"}) silences errors again.
    assert_eq!(unsafe { api::set_debug_logging::<Probe>(p.c, 0, 1, cats.as_ptr()) }, Fmi2Status::Ok);
    p.clear_log();
    assert_eq!(p.get_real(&[9999]).0, Fmi2Status::Error);
    assert!(p.log_text().is_empty(), "{}", p.log_text());
    // nCategories = 0 switches everything off.
    assert_eq!(unsafe { api::set_debug_logging::<Probe>(p.c, 0, 0, std::ptr::null()) }, Fmi2Status::Ok);
    p.clear_log();
    assert_eq!(p.step(0.2, 0.1), Fmi2Status::Warning);
    assert!(p.log_text().is_empty());
}

#[test]
fn logging_off_at_instantiation_silences_errors_too() {
    let p = Inst::<Probe>::try_new_logging("quiet", &guid::<Probe>(), FMI2_CO_SIMULATION, false).expect("instantiate");
    assert_eq!(p.get_real(&[9999]).0, Fmi2Status::Error);
    assert_eq!(p.step(0.0, 0.1), Fmi2Status::Error, "illegal in Instantiated");
    assert!(p.log_text().is_empty(), "{}", p.log_text());
}

#[test]
fn fmu_state_round_trips_and_refuses_foreign_bytes() {
    let p = probe_in(St::C);
    assert_eq!(p.set_real(&[X], &[1.0]), Fmi2Status::Ok);
    assert_eq!(p.step(0.0, 0.1), Fmi2Status::Ok);
    let (_, saved_state, bytes) = {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(unsafe { api::get_fmu_state::<Probe>(p.c, &mut s) }, Fmi2Status::Ok);
        let mut n = 0;
        unsafe { api::serialized_fmu_state_size::<Probe>(p.c, s, &mut n) };
        let mut b = vec![0u8; n];
        unsafe { api::serialize_fmu_state::<Probe>(p.c, s, b.as_mut_ptr() as *mut Fmi2Byte, n) };
        ((), s, b)
    };
    assert_eq!(p.step(0.1, 0.1), Fmi2Status::Ok);
    let after_two = p.get_real(&[Y]).1[0];
    assert_eq!(unsafe { api::set_fmu_state::<Probe>(p.c, saved_state) }, Fmi2Status::Ok);
    assert_eq!(p.step(0.1, 0.1), Fmi2Status::Ok);
    assert_eq!(p.get_real(&[Y]).1[0].to_bits(), after_two.to_bits());

    // Too small a buffer, corrupt bytes, a wrong GUID: errors, nothing changes.
    let mut small = vec![0u8; 3];
    assert_eq!(
        unsafe { api::serialize_fmu_state::<Probe>(p.c, saved_state, small.as_mut_ptr() as *mut Fmi2Byte, 3,) },
        Fmi2Status::Error
    );
    let mut out: Fmi2FmuState = std::ptr::null_mut();
    let mut corrupt = bytes.clone();
    corrupt.truncate(bytes.len() - 3);
    assert_eq!(
        unsafe {
            api::de_serialize_fmu_state::<Probe>(p.c, corrupt.as_ptr() as *const Fmi2Byte, corrupt.len(), &mut out)
        },
        Fmi2Status::Error
    );
    assert!(out.is_null());
    // Every single-byte corruption is refused by the checksum, nothing changes.
    for i in 0..bytes.len() {
        for flip in [0x01u8, 0x80, 0xff] {
            let mut bad = bytes.clone();
            bad[i] ^= flip;
            let status = unsafe {
                api::de_serialize_fmu_state::<Probe>(p.c, bad.as_ptr() as *const Fmi2Byte, bad.len(), &mut out)
            };
            assert_eq!(status, Fmi2Status::Error, "byte {i} ^ {flip:#x} accepted");
            assert!(out.is_null());
        }
    }
    assert!(p.last_message().contains("corrupt FMU state"), "{}", p.last_message());
    // Another GUID, correctly checksummed: refused by name.
    let mut other_guid = bytes[..bytes.len() - 4].to_vec();
    if let Some(pos) = other_guid.iter().position(|&b| b == b'{') {
        other_guid[pos + 1] ^= 1;
    }
    let crc = crc32fast::hash(&other_guid);
    other_guid.extend_from_slice(&crc.to_le_bytes());
    assert_eq!(
        unsafe {
            api::de_serialize_fmu_state::<Probe>(
                p.c,
                other_guid.as_ptr() as *const Fmi2Byte,
                other_guid.len(),
                &mut out,
            )
        },
        Fmi2Status::Error
    );
    assert!(p.last_message().contains("GUID"), "{}", p.last_message());
    let mut s = saved_state;
    assert_eq!(unsafe { api::free_fmu_state::<Probe>(p.c, &mut s) }, Fmi2Status::Ok);
    assert!(s.is_null());
}

#[test]
fn reset_restores_every_start_value() {
    let p = probe_in(St::I);
    assert_eq!(p.set_real(&[GAIN], &[4.0]), Fmi2Status::Ok);
    p.init();
    assert_eq!(p.set_real(&[X], &[1.0]), Fmi2Status::Ok);
    assert_eq!(p.step(0.0, 0.1), Fmi2Status::Ok);
    assert_eq!(p.reset(), Fmi2Status::Ok);
    assert_eq!(unsafe { api::enter_initialization_mode::<Probe>(p.c) }, Fmi2Status::Ok);
    let (_, v) = p.get_real(&[GAIN, X, Y]);
    assert_eq!(v, vec![1.0, 0.0, 0.0]);
    let _ = vr::<Probe>("gain");
}

/// A model whose construction panics, to see fmi2Instantiate contain it.
struct Fragile;

static FRAGILE_INFO: ModelInfo = ModelInfo {
    identifier: "Fragile",
    description: "a model whose construction panics",
    interface_date: "2026-12-12T00:00:00Z",
    default_experiment: (0.0, 1.0, 0.1),
    units: UNITS,
    enumerations: &[],
    documentation: "",
};

impl FmuModel for Fragile {
    fn info() -> &'static ModelInfo {
        &FRAGILE_INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        &[]
    }

    fn new(_env: &ModelEnv) -> Self {
        panic!("the model could not be built")
    }

    fn initialize(&mut self, _start_time: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
        Ok(())
    }

    fn capabilities() -> vtol_fmi::fmu::Capabilities<Self> {
        vtol_fmi::fmu::Capabilities::co_simulation()
    }
}

#[test]
fn a_panic_in_instantiate_is_contained_and_logged() {
    // (Its GUID cannot even be computed: the description needs a model; instantiate panics there.)
    let err = Inst::<Fragile>::try_new("f", "{any}", FMI2_CO_SIMULATION).err().expect("NULL");
    assert!(
        err.iter().any(|(s, _, m)| *s == Fmi2Status::Error as i32
            && m.contains("contained panic")
            && m.contains("the model could not be built")),
        "{err:?}"
    );
}
