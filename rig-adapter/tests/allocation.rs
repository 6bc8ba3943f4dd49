//! No heap allocation per step of RigAdapter against the emulator on a pseudo-terminal,
//! through the FMI layer in-process: set u, fmi2DoStep (command frame out, paced, latest
//! telemetry in, the fault table checked), get the outputs. Counted on the stepping thread
//! only: the link's reader thread and the emulator allocate as they like.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

#[path = "../../tests/common/inproc.rs"]
mod inproc;

#[path = "../../tests/common/counting.rs"]
mod counting;

use std::ffi::CString;

use counting::{allocations_in, Counting};
use inproc::{vr, Inst};
use rig_adapter::emulator::{spawn, EmulatorConfig};
use rig_adapter::model::RigAdapter;
use vtol_fmi::fmi2::api;
use vtol_fmi::fmi2::ffi::Fmi2Status;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_rig_adapter_does_not_allocate_per_step() {
    let emu = spawn(EmulatorConfig::default()).expect("emulator");
    let rig = Inst::<RigAdapter>::new("alloc");
    let port = CString::new(emu.path.clone()).unwrap();
    let port_vr = vr::<RigAdapter>("port");
    unsafe { assert_eq!(api::set_string::<RigAdapter>(rig.c, &port_vr, 1, [port.as_ptr()].as_ptr()), Fmi2Status::Ok) };
    for (n, v) in [("arm_delay", 0.05), ("hello_timeout", 1.0), ("comm_timeout", 0.5), ("max_lateness", 0.5)] {
        assert_eq!(rig.set_real(&[vr::<RigAdapter>(n)], &[v]), Fmi2Status::Ok, "{n}");
    }
    assert_eq!(rig.set_integer(&[vr::<RigAdapter>("rig_watchdog_ms")], &[400]), Fmi2Status::Ok);
    assert_eq!(rig.setup(None), Fmi2Status::Ok);
    assert_eq!(rig.enter_init(), Fmi2Status::Ok);
    assert_eq!(rig.exit_init(), Fmi2Status::Ok, "{}", rig.log_text());
    let u = [vr::<RigAdapter>("u")];
    let outs: Vec<u32> =
        ["theta", "thetadot", "thetaddot", "sample_age", "u_applied"].iter().map(|n| vr::<RigAdapter>(n)).collect();
    let mut y = vec![0.0; outs.len()];
    let mut cycle = |k: usize| unsafe {
        let x = [0.5 * ((k as f64) * 0.01).sin()];
        assert_eq!(api::set_real::<RigAdapter>(rig.c, u.as_ptr(), 1, x.as_ptr()), Fmi2Status::Ok);
        let logged = rig.log_len();
        let status = api::do_step::<RigAdapter>(rig.c, k as f64 * 0.002, 0.002, 1);
        // A step that logs (a stale-telemetry report on a loaded machine, at most one every 5 s)
        // allocates its message: such a step is not a clean one.
        assert!(matches!(status, Fmi2Status::Ok | Fmi2Status::Warning), "step {k}: {}", rig.log_text());
        assert_eq!(api::get_real::<RigAdapter>(rig.c, outs.as_ptr(), outs.len(), y.as_mut_ptr()), Fmi2Status::Ok);
        status == Fmi2Status::Ok && rig.log_len() == logged
    };
    for k in 0..100 {
        cycle(k);
    }
    let mut clean_steps = 0;
    let mut allocs_in_clean_steps = 0;
    for k in 100..600 {
        let (ok, n) = allocations_in(|| cycle(k));
        if ok {
            clean_steps += 1;
            allocs_in_clean_steps += n;
        }
    }
    assert!(clean_steps > 400, "only {clean_steps} of 500 steps without a warning");
    assert_eq!(allocs_in_clean_steps, 0, "allocations in {clean_steps} steps");
    drop(rig);
    emu.stop();
}
