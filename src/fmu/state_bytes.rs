//! The bytes of an FMU state (FMI 2.0 section 2.1.8, FMI 3.0 section 2.2.6): a snapshot of
//! plain values with a versioned header and the model's GUID or instantiation token, so it
//! round-trips bit-identically into a fresh process and a snapshot of another model, revision
//! or standard is refused (FMI-EXPORT.md item 10). A CRC-32 over all the bytes ends the
//! snapshot, so a corrupted state is refused instead of loaded.

use serde::{Deserialize, Serialize};

/// First bytes of every serialized state.
const STATE_MAGIC: &[u8; 8] = b"VTOLSTAT";
/// Layout version of the bytes after the magic (2: CRC-32 trailer).
const STATE_FORMAT: u16 = 2;
/// Marks a live state object handed to the master.
const BLOB_MAGIC: u64 = 0x5354_4154_452d_424c; // "STATE-BL"

/// What an FMU state handle points to.
pub struct StateBlob {
    magic: u64,
    /// The serialized snapshot.
    pub bytes: Vec<u8>,
}

impl StateBlob {
    /// A live state holding `bytes`.
    pub fn new(bytes: Vec<u8>) -> Self {
        StateBlob { magic: BLOB_MAGIC, bytes }
    }

    /// Whether it is a live state of this binary.
    pub fn is_valid(&self) -> bool {
        self.magic == BLOB_MAGIC
    }

    /// Marks it freed.
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }
}

/// What a snapshot holds besides the model: the instance's lifecycle and times.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Snapshot {
    format: u16,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) it belongs to.
    pub guid: String,
    /// The front end's code of the lifecycle state.
    pub life_state: u8,
    /// The current time.
    pub time: f64,
    /// The start time.
    pub start_time: f64,
    /// The stop time, if defined.
    pub stop_time: Option<f64>,
    /// The end of the last successful step.
    pub last_successful_time: f64,
    /// Whether a failed step asked to terminate.
    pub terminate_requested: bool,
    /// The model's own bytes (`FmuModel::save_state`).
    pub model: Vec<u8>,
}

impl Snapshot {
    /// A snapshot of the current layout.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        guid: &str,
        life_state: u8,
        time: f64,
        start_time: f64,
        stop_time: Option<f64>,
        last_successful_time: f64,
        terminate_requested: bool,
        model: Vec<u8>,
    ) -> Self {
        Snapshot {
            format: STATE_FORMAT,
            guid: guid.to_string(),
            life_state,
            time,
            start_time,
            stop_time,
            last_successful_time,
            terminate_requested,
            model,
        }
    }

    /// The serialized bytes: magic, postcard body, CRC-32.
    pub fn encode(&self) -> Result<Vec<u8>, String> {
        let mut out = STATE_MAGIC.to_vec();
        postcard::to_io(self, &mut out).map_err(|e| format!("cannot serialize the state: {e}"))?;
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        Ok(out)
    }

    /// Reads bytes written by `encode` for the model `guid`.
    pub fn decode(bytes: &[u8], guid: &str) -> Result<Snapshot, String> {
        if !bytes.starts_with(STATE_MAGIC.as_slice()) {
            return Err("not an FMU state of this exporter (bad header)".into());
        }
        let (signed, trailer) = bytes.split_at_checked(bytes.len().saturating_sub(4)).unwrap_or((bytes, &[]));
        let stored = <[u8; 4]>::try_from(trailer).map(u32::from_le_bytes).map_err(|_| "FMU state truncated")?;
        if signed.len() < STATE_MAGIC.len() || crc32fast::hash(signed) != stored {
            return Err("corrupt FMU state: checksum mismatch (the bytes changed after serialization)".into());
        }
        let body = &signed[STATE_MAGIC.len()..];
        let snap: Snapshot = postcard::from_bytes(body).map_err(|e| format!("corrupt FMU state: {e}"))?;
        if snap.format != STATE_FORMAT {
            return Err(format!("FMU state format {} is not {STATE_FORMAT}", snap.format));
        }
        if snap.guid != guid {
            return Err(format!("FMU state belongs to GUID {}, this FMU is {guid}", snap.guid));
        }
        Ok(snap)
    }
}

/// A new state object, registered as live in `registry`; the pointer is the standard's
/// FMU-state handle.
pub fn new_live_blob(bytes: Vec<u8>) -> Result<*mut std::ffi::c_void, String> {
    use super::registry::{self, Kind};
    let p = Box::into_raw(Box::new(StateBlob::new(bytes)));
    if registry::register(p as usize, Kind::State) {
        Ok(p as *mut std::ffi::c_void)
    } else {
        // SAFETY: just made by Box::into_raw above and never handed out.
        drop(unsafe { Box::from_raw(p) });
        Err(format!("{} instances and FMU states are live already: free some FMU states", registry::MAX_LIVE))
    }
}

/// Views an FMU-state handle as our blob, refusing null, freed and foreign pointers.
///
/// # Safety
/// `state` is a pointer the master passes back; it is only dereferenced when the registry
/// holds it as a live state of this binary.
pub unsafe fn live_blob<'a>(state: *mut std::ffi::c_void) -> Result<&'a mut StateBlob, String> {
    use super::registry::{self, Kind};
    if state.is_null() {
        return Err("FMUstate is null".into());
    }
    if !registry::is_live(state as usize, Kind::State) {
        return Err("FMUstate is not a live state of this FMU (freed or foreign)".into());
    }
    // SAFETY: a live state made by new_live_blob of this binary (registry above).
    let b = unsafe { &mut *(state as *mut StateBlob) };
    if !b.is_valid() {
        return Err("FMUstate is not a live state of this FMU (freed or foreign)".into());
    }
    Ok(b)
}

/// Frees a live state (refusing anything else, which is then left alone).
///
/// # Safety
/// As `live_blob`.
pub unsafe fn free_live_blob(state: *mut std::ffi::c_void) -> Result<(), String> {
    // SAFETY: the caller's contract is live_blob's.
    let b = unsafe { live_blob(state) }?;
    b.invalidate();
    super::registry::unregister(state as usize, super::registry::Kind::State);
    // SAFETY: made by Box::into_raw in new_live_blob, now unregistered: freed exactly once.
    drop(unsafe { Box::from_raw(b as *mut StateBlob) });
    Ok(())
}
