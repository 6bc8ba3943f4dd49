//! The simulated ATmega328P (simavr, through `csrc/rig_sim_avr.c`) behind a safe type: the
//! firmware's pulses, UART bytes and boots arrive as events the caller drains after each run.

use std::ffi::{c_void, CString};

/// AVR clock, Hz (the Uno's crystal).
pub const F_CPU: u64 = 16_000_000;

/// What the firmware did during a run, in cycle order per kind.
#[derive(Debug, Default)]
pub struct Events {
    /// One entry per PWM period: (cycle, pulse A, pulse B) in half-microseconds; 0 = no pulse.
    pub pulses: Vec<(u64, u32, u32)>,
    /// Bytes written to UDR0: (cycle, byte).
    pub tx: Vec<(u64, u8)>,
    /// Cycles at which Timer1's clock started (boot, and after each reset).
    pub boots: Vec<u64>,
}

/// The loop profile: every loop() call, its shortest (idle) cost, and the busy cycles above it.
#[repr(C)]
#[derive(Debug, Default, Clone, Copy)]
pub struct Profile {
    /// loop() calls timed.
    pub iterations: u64,
    /// Cycles they took.
    pub cycles: u64,
    /// The shortest iteration (nothing to do), cycles.
    pub idle_min: u64,
    /// Cycles above idle_min summed over all iterations (ISRs, receive, the tick's work).
    pub busy: u64,
    /// The longest iteration, cycles.
    pub max_iteration: u64,
}

#[cfg(simavr)]
mod sys {
    use super::Profile;
    use std::ffi::{c_char, c_int, c_void};

    pub type PulseCb = extern "C" fn(*mut c_void, u32, u32, u64);
    pub type UartCb = extern "C" fn(*mut c_void, u8, u64);
    pub type BootCb = extern "C" fn(*mut c_void, u64);

    #[repr(C)]
    pub struct RsSim {
        _private: [u8; 0],
    }

    extern "C" {
        pub fn rs_new(elf: *const c_char, ctx: *mut c_void, p: PulseCb, u: UartCb, b: BootCb) -> *mut RsSim;
        pub fn rs_cycle(s: *const RsSim) -> u64;
        pub fn rs_can_profile(s: *const RsSim) -> c_int;
        pub fn rs_run(s: *mut RsSim, until: u64, profile: c_int) -> c_int;
        pub fn rs_profile(s: *const RsSim, out: *mut Profile);
        pub fn rs_set_encoder(s: *mut RsSim, a: u32, b: u32);
        pub fn rs_uart_push(s: *mut RsSim, byte: u8) -> c_int;
        pub fn rs_free(s: *mut RsSim);
        pub fn rs_reset(s: *mut RsSim);
    }
}

/// Without simavr: stand-ins with the same signatures. `rs_new` returns null, so no Avr is
/// ever made and the others are never called; `Avr::new` says what to install.
#[cfg(not(simavr))]
#[allow(clippy::missing_safety_doc)]
mod sys {
    use super::Profile;
    use std::ffi::{c_char, c_int, c_void};

    pub type PulseCb = extern "C" fn(*mut c_void, u32, u32, u64);
    pub type UartCb = extern "C" fn(*mut c_void, u8, u64);
    pub type BootCb = extern "C" fn(*mut c_void, u64);

    pub struct RsSim;

    pub unsafe fn rs_new(_: *const c_char, _: *mut c_void, _: PulseCb, _: UartCb, _: BootCb) -> *mut RsSim {
        std::ptr::null_mut()
    }
    pub unsafe fn rs_cycle(_: *const RsSim) -> u64 {
        0
    }
    pub unsafe fn rs_can_profile(_: *const RsSim) -> c_int {
        0
    }
    pub unsafe fn rs_run(_: *mut RsSim, _: u64, _: c_int) -> c_int {
        -1
    }
    pub unsafe fn rs_profile(_: *const RsSim, _: *mut Profile) {}
    pub unsafe fn rs_set_encoder(_: *mut RsSim, _: u32, _: u32) {}
    pub unsafe fn rs_uart_push(_: *mut RsSim, _: u8) -> c_int {
        0
    }
    pub unsafe fn rs_free(_: *mut RsSim) {}
}

/// The simulated MCU running the firmware.
pub struct Avr {
    sim: *mut sys::RsSim,
    /// Boxed so that its address, given to C as the callbacks' context, never moves.
    events: Box<Events>,
    profile: bool,
}

extern "C" fn on_pulse(ctx: *mut c_void, a: u32, b: u32, cycle: u64) {
    // SAFETY: ctx is the Box<Events> of the Avr that registered this callback; simavr calls it
    // only from rs_run, while that Avr is borrowed mutably by run() and nothing else touches it.
    let e = unsafe { &mut *(ctx as *mut Events) };
    e.pulses.push((cycle, a, b));
}

extern "C" fn on_uart(ctx: *mut c_void, byte: u8, cycle: u64) {
    // SAFETY: as in on_pulse.
    let e = unsafe { &mut *(ctx as *mut Events) };
    e.tx.push((cycle, byte));
}

extern "C" fn on_boot(ctx: *mut c_void, cycle: u64) {
    // SAFETY: as in on_pulse.
    let e = unsafe { &mut *(ctx as *mut Events) };
    e.boots.push(cycle);
}

impl Avr {
    /// Loads the firmware ELF into a new ATmega328P at 16 MHz.
    pub fn new(elf: &std::path::Path, profile: bool) -> Result<Avr, String> {
        let path = CString::new(elf.to_string_lossy().as_bytes()).map_err(|_| "the ELF path has a NUL byte")?;
        let mut events = Box::<Events>::default();
        let ctx = (&mut *events as *mut Events).cast::<c_void>();
        // SAFETY: path is a valid C string for the call; ctx points into a Box owned by the
        // returned Avr, which frees the simulator (and so the callbacks) before the Box.
        let sim = unsafe { sys::rs_new(path.as_ptr(), ctx, on_pulse, on_uart, on_boot) };
        if sim.is_null() && !cfg!(simavr) {
            return Err("rig-sim was built without simavr: apt-get install simavr libsimavr-dev libsimavrparts1 \
                        libelf-dev, then rebuild (cargo build --release -p rig-sim)"
                .into());
        }
        if sim.is_null() {
            return Err(format!("simavr could not load {}", elf.display()));
        }
        // SAFETY: sim is a live simulator.
        if profile && unsafe { sys::rs_can_profile(sim) } == 0 {
            // SAFETY: made by rs_new above, freed once.
            unsafe { sys::rs_free(sim) };
            return Err("the ELF has no loop() symbol: the profile needs it".into());
        }
        Ok(Avr { sim, events, profile })
    }

    /// The current cycle.
    pub fn cycle(&self) -> u64 {
        // SAFETY: self.sim is live for self's lifetime.
        unsafe { sys::rs_cycle(self.sim) }
    }

    /// Runs the core until `until` (a cycle); an error if it stopped or crashed.
    pub fn run(&mut self, until: u64) -> Result<(), String> {
        // SAFETY: self.sim is live; the callbacks write only into self.events, which this
        // &mut self borrow keeps exclusive for the call.
        let st = unsafe { sys::rs_run(self.sim, until, i32::from(self.profile)) };
        if st != 0 {
            return Err(format!("the AVR core stopped or crashed at cycle {}", self.cycle()));
        }
        Ok(())
    }

    /// The events since the last call.
    pub fn events(&mut self) -> &mut Events {
        &mut self.events
    }

    /// The loop profile so far.
    pub fn profile(&self) -> Profile {
        let mut p = Profile::default();
        // SAFETY: self.sim is live; p is a valid, writable Profile (same layout as rs_profile_t).
        unsafe { sys::rs_profile(self.sim, &mut p) };
        p
    }

    /// Sets the encoder's A and B lines.
    pub fn set_encoder(&mut self, a: bool, b: bool) {
        // SAFETY: self.sim is live.
        unsafe { sys::rs_set_encoder(self.sim, u32::from(a), u32::from(b)) };
    }

    /// Resets the MCU (the RESET pin): the firmware starts again.
    pub fn reset(&mut self) {
        // SAFETY: self.sim is live.
        unsafe { sys::rs_reset(self.sim) };
    }

    /// Offers a byte to the UART receiver; false if its FIFO is full.
    pub fn uart_push(&mut self, byte: u8) -> bool {
        // SAFETY: self.sim is live.
        unsafe { sys::rs_uart_push(self.sim, byte) != 0 }
    }
}

impl Drop for Avr {
    fn drop(&mut self) {
        // SAFETY: self.sim came from rs_new and is freed once, here.
        unsafe { sys::rs_free(self.sim) };
    }
}
