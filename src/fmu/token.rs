//! FMI 2.0's guid and FMI 3.0's instantiationToken: a UUID v5 of the model description written
//! without it, so that it changes exactly when the interface does. Written once per model and
//! process: every instantiation checks the master's token against it, and writing the
//! description for it takes far longer than the rest of an instantiation.

use std::sync::Mutex;

/// The braced UUID v5 of a canonical description.
pub fn of_description(canonical: &str) -> String {
    let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, canonical.as_bytes());
    format!("{{{}}}", id.hyphenated())
}

/// A braced UUID's length: "{" 36 "}".
const LEN: usize = 38;
/// Models whose tokens are kept (a binary exports one; the tests' processes hold a few more).
const SLOTS: usize = 16;

/// One kept token: (standard, model type) and the token's bytes.
type Slot = Option<((&'static str, &'static str), [u8; LEN])>;

/// The kept tokens, in a static array and not on the heap: a global's heap would be stranded
/// when a master unloads the binary (valgrind counts it as lost, as tests/hardening.sh runs).
static TOKENS: Mutex<[Slot; SLOTS]> = Mutex::new([None; SLOTS]);

/// The token of model type `M` in `standard`, computed by `compute` the first time only (or
/// every time, past SLOTS models in one process).
pub fn cached<M>(standard: &'static str, compute: impl FnOnce() -> String) -> String {
    let key = (standard, std::any::type_name::<M>());
    let mut slots = TOKENS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, bytes)) = slots.iter().flatten().find(|(k, _)| *k == key) {
        return String::from_utf8_lossy(bytes).into_owned();
    }
    let token = compute();
    if let (Ok(bytes), Some(free)) = (<[u8; LEN]>::try_from(token.as_bytes()), slots.iter_mut().find(|s| s.is_none())) {
        *free = Some((key, bytes));
    }
    token
}
