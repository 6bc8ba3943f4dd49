//! FMU state: get, set, free, serialise (FMI 2.0 section 2.1.8).

use std::slice;

use super::*;
use crate::fmi2::fmu_state::{self, StateBlob};
use crate::fmi2::lifecycle::Call;
use crate::fmu::model::FmuModel;

fn require_state_support<M: FmuModel>() -> Result<(), String> {
    if M::capabilities().can_get_and_set_state() {
        Ok(())
    } else {
        Err(format!(
            "{} declares canGetAndSetFMUstate=\"false\": its state cannot be saved or restored",
            M::info().identifier
        ))
    }
}

/// Views an fmi2FMUstate as our blob, refusing null and foreign pointers.
unsafe fn blob<'a>(state: Fmi2FmuState) -> Result<&'a mut StateBlob, String> {
    // SAFETY: the pointer is checked against the registry before it is read.
    unsafe { crate::fmu::state_bytes::live_blob(state) }
}

/// A new state object, registered as live.
fn new_blob(bytes: Vec<u8>) -> Result<Fmi2FmuState, String> {
    crate::fmu::state_bytes::new_live_blob(bytes)
}

/// fmi2GetFMUstate: a new state object, or the given one overwritten.
///
/// # Safety
/// See `with_instance`; `state` must be null or point to a writable fmi2FMUstate.
pub unsafe fn get_fmu_state<M: FmuModel>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::GetFmuState, |inst| {
            require_state_support::<M>()?;
            if state.is_null() {
                return Err("FMUstate pointer is null".into());
            }
            let bytes = fmu_state::save(inst, &inst.guid)?;
            if (*state).is_null() {
                *state = new_blob(bytes)?;
            } else {
                blob(*state)?.bytes = bytes;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetFMUstate: restores a state; a foreign or corrupt one changes nothing.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn set_fmu_state<M: FmuModel>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::SetFmuState, |inst| {
            require_state_support::<M>()?;
            let b = blob(state)?;
            let guid = inst.guid.clone();
            fmu_state::restore(inst, &b.bytes, &guid)?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2FreeFMUstate: frees and nulls the state; a null state is a no-op.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn free_fmu_state<M: FmuModel>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::FreeFmuState, |_| {
            if state.is_null() || (*state).is_null() {
                return Ok(Fmi2Status::Ok);
            }
            crate::fmu::state_bytes::free_live_blob(*state)?;
            *state = std::ptr::null_mut();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::SerializedFmuStateSize, |_| {
            require_state_support::<M>()?;
            if size.is_null() {
                return Err("size pointer is null".into());
            }
            *size = blob(state)?.bytes.len();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// See `with_instance`; `bytes` must hold `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::SerializeFmuState, |_| {
            require_state_support::<M>()?;
            let b = blob(state)?;
            if bytes.is_null() {
                return Err("serializedState buffer is null".into());
            }
            if size < b.bytes.len() {
                return Err(format!("buffer of {size} bytes is smaller than the state ({})", b.bytes.len()));
            }
            std::ptr::copy_nonoverlapping(b.bytes.as_ptr(), bytes as *mut u8, b.bytes.len());
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2DeSerializeFMUstate: checks the header and GUID, then makes a new state object.
///
/// # Safety
/// See `with_instance`; `bytes` must hold `size` bytes.
pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::DeSerializeFmuState, |inst| {
            require_state_support::<M>()?;
            if bytes.is_null() || state.is_null() {
                return Err("null serializedState or FMUstate pointer".into());
            }
            let data = slice::from_raw_parts(bytes as *const u8, size).to_vec();
            fmu_state::check(&data, &inst.guid)?;
            if (*state).is_null() {
                *state = new_blob(data)?;
            } else {
                blob(*state)?.bytes = data;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}
