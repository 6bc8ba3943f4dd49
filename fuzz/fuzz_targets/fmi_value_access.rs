//! Random sequences of FMI calls (value access, steps, lifecycle) on the plant and the
//! controller through the export layer: statuses only, never a panic or a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vtol_fmi::controller::LqRviController;
use vtol_fmi::fmi2::api;
use vtol_fmi::fmi2::ffi::*;
use vtol_fmi::fmi2::model_description::guid;
use vtol_fmi::fmu::FmuModel;
use vtol_fmi::plant::AeroPendulum;

unsafe extern "C" fn quiet(_: *mut std::ffi::c_void, _: Fmi2String, _: u32, _: Fmi2String, _: Fmi2String, _: Fmi2String) {}

fn callbacks() -> Fmi2CallbackFunctions {
    type Six = unsafe extern "C" fn(*mut std::ffi::c_void, Fmi2String, u32, Fmi2String, Fmi2String, Fmi2String);
    // SAFETY: the layer always calls the logger with ("%s", msg); see tests/common/inproc.rs.
    let logger = unsafe {
        std::mem::transmute::<Six, unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, u32, Fmi2String, Fmi2String, ...)>(quiet)
    };
    Fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    }
}

fn run<M: FmuModel>(data: &[u8]) {
    let cb = callbacks();
    let g = std::ffi::CString::new(guid::<M>()).unwrap();
    let c = unsafe { api::instantiate::<M>(c"f".as_ptr(), FMI2_CO_SIMULATION, g.as_ptr(), std::ptr::null(), &cb, 0, 0) };
    assert!(!c.is_null());
    let n = M::variables().len() as u32 + 3;
    let mut t = 0.0f64;
    for chunk in data.chunks(10) {
        if chunk.len() < 10 {
            break;
        }
        let vr = u32::from(chunk[1]) % n;
        let x = f64::from_le_bytes(chunk[2..10].try_into().unwrap());
        unsafe {
            match chunk[0] % 12 {
                0 => drop(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0)),
                1 => drop(api::enter_initialization_mode::<M>(c)),
                2 => drop(api::exit_initialization_mode::<M>(c)),
                3 => drop(api::set_real::<M>(c, &vr, 1, &x)),
                4 => {
                    let mut out = 0.0;
                    drop(api::get_real::<M>(c, &vr, 1, &mut out));
                }
                5 => drop(api::set_integer::<M>(c, &vr, 1, &(x as i32))),
                6 => {
                    let mut out = 0;
                    drop(api::get_integer::<M>(c, &vr, 1, &mut out));
                }
                7 => {
                    let h = (x.abs() % 0.05).max(1e-6);
                    if api::do_step::<M>(c, t, h, 0) == Fmi2Status::Ok {
                        t += h;
                    }
                }
                8 => drop(api::do_step::<M>(c, x, x, 0)),
                9 => drop(api::terminate::<M>(c)),
                10 => {
                    drop(api::reset::<M>(c));
                    t = 0.0;
                }
                _ => {
                    let mut s: Fmi2FmuState = std::ptr::null_mut();
                    if api::get_fmu_state::<M>(c, &mut s) == Fmi2Status::Ok {
                        drop(api::set_fmu_state::<M>(c, s));
                        drop(api::free_fmu_state::<M>(c, &mut s));
                    }
                }
            }
        }
    }
    unsafe { api::free_instance::<M>(c) };
}

fuzz_target!(|data: &[u8]| {
    if data.first().is_some_and(|b| b & 1 == 0) {
        run::<AeroPendulum>(data);
    } else {
        run::<LqRviController>(data);
    }
});
