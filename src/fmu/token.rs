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

/// (standard, model type) -> token, for the models of this process (one per FMU binary).
static TOKENS: Mutex<Vec<((&str, &str), String)>> = Mutex::new(Vec::new());

/// The token of model type `M` in `standard`, computed by `compute` the first time only.
pub fn cached<M>(standard: &'static str, compute: impl FnOnce() -> String) -> String {
    let key = (standard, std::any::type_name::<M>());
    let mut tokens = TOKENS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, t)) = tokens.iter().find(|(k, _)| *k == key) {
        return t.clone();
    }
    let t = compute();
    tokens.push((key, t.clone()));
    t
}
