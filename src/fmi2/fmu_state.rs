//! FMU state (FMI 2.0 section 2.1.8): an instance to and from the bytes of
//! `fmu::state_bytes`.

use super::instance::Instance;
use super::lifecycle::LifeState;
use crate::fmu::model::FmuModel;
use crate::fmu::state_bytes::Snapshot;

pub use crate::fmu::state_bytes::StateBlob;

/// Serializes the instance's state.
pub(crate) fn save<M: FmuModel>(inst: &Instance<M>, guid: &str) -> Result<Vec<u8>, String> {
    inst.run.save(guid, inst.state.code())
}

fn decode(bytes: &[u8], guid: &str) -> Result<(Snapshot, LifeState), String> {
    let snap = Snapshot::decode(bytes, guid)?;
    let state = LifeState::from_code(snap.life_state)
        .ok_or_else(|| format!("corrupt FMU state: lifecycle code {}", snap.life_state))?;
    Ok((snap, state))
}

/// Checks that `bytes` is a state of this model, without applying it.
pub(crate) fn check(bytes: &[u8], guid: &str) -> Result<(), String> {
    decode(bytes, guid).map(|_| ())
}

/// Restores the instance from `bytes`; on error nothing changes.
pub(crate) fn restore<M: FmuModel>(inst: &mut Instance<M>, bytes: &[u8], guid: &str) -> Result<(), String> {
    let (snap, st) = decode(bytes, guid)?;
    // A state of the other interface's machine cannot be entered (FMI 2.0 sections 3.2.3 and
    // 4.2.4): a Model Exchange instance never steps, a Co-Simulation one has no Event Mode.
    let me = inst.interface == super::instance::Interface::ModelExchange;
    if (me && st.is_co_simulation()) || (!me && st.is_model_exchange()) {
        return Err(format!(
            "the FMU state was saved in {st:?}, which this {:?} instance cannot enter",
            inst.interface
        ));
    }
    inst.run.restore(&snap)?;
    inst.state = st;
    Ok(())
}
