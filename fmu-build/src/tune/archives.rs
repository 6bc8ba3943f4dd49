//! The packaged FMUs unzipped once per process: every trial of every search of a tuning or
//! a study instantiates them from the same archives (opening one unzips it and parses its
//! modelDescription, about as long as a 40 s trial).

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use crate::run::{Archives, RunOptions};

type Key = (PathBuf, PathBuf, String, String);

/// The archives `base` runs on, opened on first use.
pub fn shared(base: &RunOptions) -> Result<Arc<Archives>, String> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Arc<Archives>>>> = OnceLock::new();
    let key =
        (base.fmi.dir(&base.dist), base.plant_fmu.clone(), base.fmi.label().to_string(), base.source().to_string());
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(a) = cache.lock().map_err(|_| "the archive cache is poisoned")?.get(&key) {
        return Ok(Arc::clone(a));
    }
    // Opened outside the lock (two threads may both open; the first kept wins).
    let opened = Arc::new(Archives::open(base)?);
    let mut map = cache.lock().map_err(|_| "the archive cache is poisoned")?;
    Ok(Arc::clone(map.entry(key).or_insert(opened)))
}
