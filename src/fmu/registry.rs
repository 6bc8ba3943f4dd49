//! Live handles of this binary: instances and FMU states. A handle that is not live (freed
//! twice, used after free, from another FMU, or garbage) is refused without being read, so
//! misuse by a master cannot turn into a use-after-free (FMI-EXPORT.md item 12 and issue 6).
//!
//! This is the library's only global: addresses, never model state. Every FMI call checks
//! its handle here, so the check is a lock-free read: a fixed open-addressing table of
//! atomic words (a static array, no heap: unloading the binary strands nothing). Writers
//! (instantiate, free, get/free FMU state) take a mutex; readers never do. Written by hand
//! because no crate offers a lock-free, allocation-free set of addresses that readers can
//! probe without a guard (the previous RwLock + hash map cost about 40 ns per FMI call).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// What a handle points to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// An instance (fmi2Component, fmi3Instance).
    Instance,
    /// An FMU state (fmi2FMUstate, fmi3FMUState).
    State,
}

impl Kind {
    /// The tag stored in the low bits of an address (handles are boxes aligned to 8).
    const fn tag(self) -> usize {
        match self {
            Kind::Instance => 2,
            Kind::State => 4,
        }
    }
}

/// Slots in the table; at most half of them may be live, so probes stay short.
const SLOTS: usize = 1 << 13;
/// Most live handles (instances and FMU states together).
pub const MAX_LIVE: usize = SLOTS / 2;
const EMPTY: usize = 0;
/// A freed slot inside a probe chain (readers must step over it).
const TOMBSTONE: usize = 1;

#[allow(clippy::declare_interior_mutable_const)] // only used to initialise the array below
const FREE_SLOT: AtomicUsize = AtomicUsize::new(EMPTY);
static TABLE: [AtomicUsize; SLOTS] = [FREE_SLOT; SLOTS];
/// Serialises writers; the count of live handles.
static WRITERS: Mutex<usize> = Mutex::new(0);
/// The key of the instance registered last while it is live (else EMPTY): checked before the
/// table, so that a binary with one instance, as in every loop of ours, finds it with one
/// load instead of a probe (about 1 ns a set/step/get cycle, docs/book/src/benchmarks.md). Only writers
/// store it, under the mutex, and `unregister` clears it before the handle leaves the table,
/// so a reader that finds its key here finds a handle that is live.
static LAST_INSTANCE: AtomicUsize = AtomicUsize::new(EMPTY);

#[inline]
fn key(addr: usize, kind: Kind) -> Option<usize> {
    // Anything not aligned to 8, or null, is not one of our boxes.
    (addr != 0 && addr & 7 == 0).then_some(addr | kind.tag())
}

#[inline]
fn home(k: usize) -> usize {
    // Fibonacci hashing of the address (boxes are 16-byte aligned: drop the low bits).
    ((k >> 4).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (usize::BITS - SLOTS.trailing_zeros())) & (SLOTS - 1)
}

/// Records a new handle; false if the table is full ([`MAX_LIVE`] handles are live).
pub fn register(addr: usize, kind: Kind) -> bool {
    let Some(k) = key(addr, kind) else { return false };
    let mut live = WRITERS.lock().unwrap_or_else(|e| e.into_inner());
    if *live >= MAX_LIVE {
        return false;
    }
    let mut i = home(k);
    loop {
        let slot = TABLE[i].load(Ordering::Relaxed);
        if slot == EMPTY || slot == TOMBSTONE {
            TABLE[i].store(k, Ordering::Release);
            if kind == Kind::Instance {
                LAST_INSTANCE.store(k, Ordering::Release);
            }
            *live += 1;
            return true;
        }
        i = (i + 1) & (SLOTS - 1);
    }
}

/// Forgets a handle; false if it was not live with that kind.
pub fn unregister(addr: usize, kind: Kind) -> bool {
    let Some(k) = key(addr, kind) else { return false };
    let mut live = WRITERS.lock().unwrap_or_else(|e| e.into_inner());
    let Some(i) = find(k) else { return false };
    if LAST_INSTANCE.load(Ordering::Relaxed) == k {
        LAST_INSTANCE.store(EMPTY, Ordering::Release);
    }
    TABLE[i].store(TOMBSTONE, Ordering::Release);
    *live -= 1;
    // A run of tombstones that ends at an empty slot is on no live handle's probe chain
    // (chains are unbroken runs of occupied slots): turn it back into empty slots, from the
    // end, so that every reader's chain stays unbroken while this runs.
    let mut j = i;
    if TABLE[(j + 1) & (SLOTS - 1)].load(Ordering::Relaxed) == EMPTY {
        while TABLE[j].load(Ordering::Relaxed) == TOMBSTONE {
            TABLE[j].store(EMPTY, Ordering::Release);
            j = j.wrapping_sub(1) & (SLOTS - 1);
        }
    }
    true
}

#[inline]
fn find(k: usize) -> Option<usize> {
    let mut i = home(k);
    for _ in 0..SLOTS {
        match TABLE[i].load(Ordering::Acquire) {
            EMPTY => return None,
            slot if slot == k => return Some(i),
            _ => i = (i + 1) & (SLOTS - 1),
        }
    }
    None
}

/// Whether `addr` is a live handle of that kind: atomic loads only, no lock.
#[inline]
pub fn is_live(addr: usize, kind: Kind) -> bool {
    key(addr, kind).is_some_and(|k| LAST_INSTANCE.load(Ordering::Acquire) == k || find(k).is_some())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handles_come_and_go_and_kinds_do_not_mix() {
        let boxes: Vec<Box<[u64; 4]>> = (0..3000).map(|i| Box::new([i; 4])).collect();
        let addrs: Vec<usize> = boxes.iter().map(|b| &**b as *const _ as usize).collect();
        for &a in &addrs {
            assert!(register(a, Kind::Instance));
        }
        for &a in &addrs {
            assert!(is_live(a, Kind::Instance));
            assert!(!is_live(a, Kind::State));
            assert!(!is_live(a + 8, Kind::Instance));
        }
        for &a in addrs.iter().step_by(2) {
            assert!(unregister(a, Kind::Instance));
            assert!(!unregister(a, Kind::Instance), "freed twice");
        }
        for (n, &a) in addrs.iter().enumerate() {
            assert_eq!(is_live(a, Kind::Instance), n % 2 == 1);
        }
        for &a in addrs.iter().skip(1).step_by(2) {
            assert!(unregister(a, Kind::Instance));
        }
        assert!(!is_live(0, Kind::Instance) && !is_live(3, Kind::State));
    }

    #[test]
    fn the_last_instance_is_live_until_freed_and_only_as_an_instance() {
        let boxes: Vec<Box<[u64; 4]>> = (0..3).map(|i| Box::new([i; 4])).collect();
        let [a, b, s] = [0, 1, 2].map(|i| &*boxes[i] as *const _ as usize);
        assert!(register(a, Kind::Instance) && register(b, Kind::Instance));
        // b is the last instance: live, and not as a state.
        assert!(is_live(b, Kind::Instance) && !is_live(b, Kind::State));
        // A state registered after it leaves it the last instance.
        assert!(register(s, Kind::State));
        assert!(is_live(b, Kind::Instance) && is_live(s, Kind::State) && !is_live(s, Kind::Instance));
        assert!(unregister(b, Kind::Instance));
        assert!(!is_live(b, Kind::Instance), "freed while the last instance");
        assert!(is_live(a, Kind::Instance));
        // Registered again at the same address: live again.
        assert!(register(b, Kind::Instance) && is_live(b, Kind::Instance));
        for (addr, kind) in [(a, Kind::Instance), (b, Kind::Instance), (s, Kind::State)] {
            assert!(unregister(addr, kind));
            assert!(!is_live(addr, kind));
        }
    }
}
