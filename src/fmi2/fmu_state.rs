//! FMU state (FMI 2.0 section 2.1.8): a snapshot of plain values with a versioned header
//! and the GUID, so it round-trips bit-identically into a fresh process and a snapshot of
//! another model or revision is refused (FMI-EXPORT.md item 10). A CRC-32 over all the
//! bytes ends the snapshot, so a corrupted state is refused instead of loaded.

use serde::{Deserialize, Serialize};

use super::instance::Instance;
use super::lifecycle::LifeState;
use super::model::FmuModel;

/// First bytes of every serialized state.
const STATE_MAGIC: &[u8; 8] = b"VTOLSTAT";
/// Layout version of the bytes after the magic (2: CRC-32 trailer).
const STATE_FORMAT: u16 = 2;
/// Marks a live state object handed to the master.
const BLOB_MAGIC: u64 = 0x5354_4154_452d_424c; // "STATE-BL"

/// What fmi2FMUstate points to.
pub struct StateBlob {
    pub(crate) magic: u64,
    /// The serialized snapshot.
    pub bytes: Vec<u8>,
}

impl StateBlob {
    pub(crate) fn new(bytes: Vec<u8>) -> Self {
        StateBlob { magic: BLOB_MAGIC, bytes }
    }

    pub(crate) fn is_valid(&self) -> bool {
        self.magic == BLOB_MAGIC
    }

    pub(crate) fn invalidate(&mut self) {
        self.magic = 0;
    }
}

#[derive(Serialize, Deserialize)]
struct Snapshot {
    format: u16,
    guid: String,
    life_state: u8,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    terminate_requested: bool,
    model: Vec<u8>,
}

/// Serializes the instance's state.
pub(crate) fn save<M: FmuModel>(inst: &Instance<M>, guid: &str) -> Result<Vec<u8>, String> {
    let snap = Snapshot {
        format: STATE_FORMAT,
        guid: guid.to_string(),
        life_state: inst.state.code(),
        time: inst.time,
        start_time: inst.start_time,
        stop_time: inst.stop_time,
        last_successful_time: inst.last_successful_time,
        terminate_requested: inst.terminate_requested,
        model: inst.model.save_state()?,
    };
    let mut out = STATE_MAGIC.to_vec();
    postcard::to_io(&snap, &mut out).map_err(|e| format!("cannot serialize the state: {e}"))?;
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

fn decode(bytes: &[u8], guid: &str) -> Result<Snapshot, String> {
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
    if LifeState::from_code(snap.life_state).is_none() {
        return Err(format!("corrupt FMU state: lifecycle code {}", snap.life_state));
    }
    Ok(snap)
}

/// Checks that `bytes` is a state of this model, without applying it.
pub(crate) fn check(bytes: &[u8], guid: &str) -> Result<(), String> {
    decode(bytes, guid).map(|_| ())
}

/// Restores the instance from `bytes`; on error nothing changes.
pub(crate) fn restore<M: FmuModel>(inst: &mut Instance<M>, bytes: &[u8], guid: &str) -> Result<(), String> {
    let snap = decode(bytes, guid)?;
    // A state of the other interface's machine cannot be entered (FMI 2.0 sections 3.2.3 and
    // 4.2.4): a Model Exchange instance never steps, a Co-Simulation one has no Event Mode.
    if let Some(st) = LifeState::from_code(snap.life_state) {
        let me = inst.interface == crate::fmi2::instance::Interface::ModelExchange;
        if (me && st.is_co_simulation()) || (!me && st.is_model_exchange()) {
            return Err(format!(
                "the FMU state was saved in {st:?}, which this {:?} instance cannot enter",
                inst.interface
            ));
        }
    }
    inst.model.restore_state(&snap.model)?;
    inst.state = LifeState::from_code(snap.life_state).unwrap_or(inst.state);
    inst.time = snap.time;
    inst.start_time = snap.start_time;
    inst.stop_time = snap.stop_time;
    inst.last_successful_time = snap.last_successful_time;
    inst.terminate_requested = snap.terminate_requested;
    Ok(())
}
