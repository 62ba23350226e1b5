//! The process-global registry of live instances, so that `fmi2FreeInstance`
//! recognises a pointer that is not (or no longer) a live instance of this
//! library without reading the memory it points to.
//!
//! FMI 2.0 makes a second `fmi2FreeInstance` on the same component undefined
//! behaviour; an FMU can still make it harmless in the common cases:
//!
//! - every instance's address (with its model's tag) is recorded by
//!   `fmi2Instantiate` and removed by the `fmi2FreeInstance` that frees it; a
//!   free of any other pointer is refused without touching it;
//! - the memory of the last [`QUARANTINE`] freed instances is kept allocated
//!   (their FMU states and everything else freed, the tag cleared), so the
//!   allocator cannot hand their address to a new instance while a stale
//!   pointer to it may still be around: a second free of such a pointer is
//!   recognised as one and logged through the callbacks that instance was
//!   given (category `logStatusError`), and any other function called with it
//!   reads the cleared tag and is refused.
//!
//! What stays undefined: a pointer freed longer ago than the quarantine
//! reaches, whose address a new instance may have taken by now (it is then
//! indistinguishable from that instance), and a master whose logger
//! environment is gone by the time of the second free.
//!
//! This is the one piece of writable static data of the export layer. It is
//! touched only by `fmi2Instantiate` and `fmi2FreeInstance` (never on the
//! stepping path), behind a mutex; instances share nothing else.
//! [`release_quarantine`] frees the quarantine; `export_fmu!` calls it when
//! the library is unloaded (ELF `.fini_array`), so a `dlclose` leaks nothing.

use std::collections::VecDeque;
use std::sync::{Mutex, MutexGuard, PoisonError};

/// How many freed instances are kept allocated.
pub const QUARANTINE: usize = 8;

/// A freed instance whose memory is kept, type-erased.
struct Held {
    addr: usize,
    tag: u64,
    /// Frees the memory (`Box::from_raw` of the right type).
    release: unsafe fn(usize),
    /// Logs an error message through the instance's callbacks.
    report: unsafe fn(usize, &str),
}

struct Registry {
    /// Address and model tag of every live instance.
    live: Vec<(usize, u64)>,
    /// The last freed instances, oldest first.
    quarantine: VecDeque<Held>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry { live: Vec::new(), quarantine: VecDeque::new() });

fn lock() -> MutexGuard<'static, Registry> {
    // Every update below leaves the registry consistent, so a panic elsewhere
    // while it was held does not make it unusable.
    REGISTRY.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Records a new live instance.
pub(crate) fn register(addr: usize, tag: u64) {
    lock().live.push((addr, tag));
}

/// Claims `addr` for freeing: true if it is a live instance with this tag
/// (now unregistered: the caller frees it). Otherwise the free is refused; if
/// `addr` is a quarantined instance of this model (freed already), `message`
/// is logged through that instance's callbacks.
pub(crate) fn claim(addr: usize, tag: u64, message: &str) -> bool {
    let mut r = lock();
    if let Some(i) = r.live.iter().position(|&e| e == (addr, tag)) {
        r.live.swap_remove(i);
        if r.live.is_empty() {
            // No heap memory stays behind once every instance is freed.
            r.live.shrink_to_fit();
        }
        return true;
    }
    if let Some(h) = r.quarantine.iter().find(|h| h.addr == addr && h.tag == tag) {
        // The lock stays held while logging, so the memory cannot be released
        // meanwhile (a logger calling back into fmi2Instantiate or
        // fmi2FreeInstance would deadlock; the standard allows no such call).
        // SAFETY: `addr` is held in quarantine, so its memory is a live
        // allocation of the type `report` was made for.
        unsafe { (h.report)(h.addr, message) };
    }
    false
}

/// Whether `addr` is a live instance with this tag (for tests).
#[cfg(test)]
pub(crate) fn is_live(addr: usize, tag: u64) -> bool {
    lock().live.contains(&(addr, tag))
}

/// Whether `addr` is held in quarantine (for tests).
#[cfg(test)]
pub(crate) fn is_held(addr: usize) -> bool {
    lock().quarantine.iter().any(|h| h.addr == addr)
}

/// Keeps a freed instance's memory; releases the oldest one beyond [`QUARANTINE`].
///
/// # Safety
/// `addr` must be the address of an allocation that `release(addr)` frees and
/// that nothing else frees; `report(addr, _)` must be sound until then.
pub(crate) unsafe fn hold(addr: usize, tag: u64, release: unsafe fn(usize), report: unsafe fn(usize, &str)) {
    let evicted = {
        let mut r = lock();
        r.quarantine.push_back(Held { addr, tag, release, report });
        if r.quarantine.len() > QUARANTINE { r.quarantine.pop_front() } else { None }
    };
    if let Some(h) = evicted {
        // SAFETY: taken out of the quarantine, so it is released exactly once.
        unsafe { (h.release)(h.addr) };
    }
}

/// Frees the memory of every quarantined instance. Called when the library is
/// unloaded; afterwards a second free of those pointers is refused without a
/// message (it is no longer recognised). Does nothing if the registry is busy
/// (a thread inside fmi2Instantiate or fmi2FreeInstance at process exit).
pub fn release_quarantine() {
    let held: Vec<Held> = match REGISTRY.try_lock() {
        Ok(mut r) => {
            let q = std::mem::take(&mut r.quarantine);
            if r.live.is_empty() {
                r.live = Vec::new();
            }
            q.into()
        }
        Err(_) => return,
    };
    for h in held {
        // SAFETY: taken out of the quarantine, so each is released exactly once.
        unsafe { (h.release)(h.addr) };
    }
}
