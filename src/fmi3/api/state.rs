//! FMU state: get, set, free, serialise (FMI 3.0 section 2.2.6), in the bytes of
//! `fmu::state_bytes` with this front end's lifecycle codes and the instantiation token.

use super::*;
use crate::fmu::state_bytes::{free_live_blob, live_blob, new_live_blob, Snapshot};

fn require_state_support<M: FmuModel>() -> Result<(), String> {
    if M::capabilities().can_get_and_set_state() {
        Ok(())
    } else {
        Err(format!(
            "{} declares canGetAndSetFMUState=\"false\": its state cannot be saved or restored",
            M::info().identifier
        ))
    }
}

fn save<M: FmuModel>(inst: &Instance<M>) -> Result<Vec<u8>, String> {
    inst.run.save(&inst.token, inst.state.code())
}

/// Checks that `bytes` are a state this instance can enter.
fn decode<M: FmuModel>(inst: &Instance<M>, bytes: &[u8]) -> Result<(Snapshot, LifeState), String> {
    let snap = Snapshot::decode(bytes, &inst.token)?;
    let st = LifeState::from_code(snap.life_state)
        .ok_or_else(|| format!("corrupt FMU state: lifecycle code {}", snap.life_state))?;
    let me = inst.interface == Interface::ModelExchange;
    if (me && st.is_co_simulation()) || (!me && st.is_model_exchange()) {
        return Err(format!(
            "the FMU state was saved in {st:?}, which this {:?} instance cannot enter",
            inst.interface
        ));
    }
    Ok((snap, st))
}

/// fmi3GetFMUState: a new state object, or the given one overwritten.
///
/// # Safety
/// See `with_instance`; `state` null or a writable fmi3FMUState.
pub unsafe fn get_fmu_state<M: FmuModel>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; state for null, its target by the registry.
    unsafe {
        with_instance::<M>(c, Call::GetFMUState, |inst| {
            require_state_support::<M>()?;
            if state.is_null() {
                return Err("FMUState pointer is null".into());
            }
            let bytes = save(inst)?;
            if (*state).is_null() {
                *state = new_live_blob(bytes)?;
            } else {
                live_blob(*state)?.bytes = bytes;
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3SetFMUState: restores a state; a foreign or corrupt one changes nothing.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn set_fmu_state<M: FmuModel>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the state by the registry.
    unsafe {
        with_instance::<M>(c, Call::SetFMUState, |inst| {
            require_state_support::<M>()?;
            let b = live_blob(state)?;
            let (snap, st) = decode(inst, &b.bytes)?;
            inst.run.restore(&snap)?;
            inst.state = st;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3FreeFMUState: frees and nulls the state; a null state is a no-op.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn free_fmu_state<M: FmuModel>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the state by the registry.
    unsafe {
        with_instance::<M>(c, Call::FreeFMUState, |_| {
            if state.is_null() || (*state).is_null() {
                return Ok(Fmi3Status::Ok);
            }
            free_live_blob(*state)?;
            *state = std::ptr::null_mut();
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// See `with_instance`; `size` writable.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the state by the registry, size by put.
    unsafe {
        with_instance::<M>(c, Call::SerializedFMUStateSize, |_| {
            require_state_support::<M>()?;
            let n = live_blob(state)?.bytes.len();
            put(size, n, "size")?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3SerializeFMUState.
///
/// # Safety
/// See `with_instance`; `bytes` holds `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the state by the registry, the buffer
    // by its size.
    unsafe {
        with_instance::<M>(c, Call::SerializeFMUState, |_| {
            require_state_support::<M>()?;
            let b = live_blob(state)?;
            if size < b.bytes.len() {
                return Err(format!("buffer of {size} bytes is smaller than the state ({})", b.bytes.len()));
            }
            output(bytes, b.bytes.len(), "serializedState")?.copy_from_slice(&b.bytes);
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3DeserializeFMUState: checks the header and token, then makes a new state object.
///
/// # Safety
/// See `with_instance`; `bytes` holds `size` bytes.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Fmi3Instance,
    bytes: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the buffer by its size, state for null.
    unsafe {
        with_instance::<M>(c, Call::DeserializeFMUState, |inst| {
            require_state_support::<M>()?;
            if state.is_null() {
                return Err("FMUState pointer is null".into());
            }
            let data = input(bytes, size, "serializedState")?.to_vec();
            decode(inst, &data)?;
            if (*state).is_null() {
                *state = new_live_blob(data)?;
            } else {
                live_blob(*state)?.bytes = data;
            }
            Ok(Fmi3Status::Ok)
        })
    }
}
