//! FMU states (`fmi2GetFMUstate` … `fmi2DeSerializeFMUstate`): what a state
//! holds ([`Snapshot`]), the instance's registry of the states it handed out
//! (a pointer not in it is refused without being dereferenced), and the
//! decoding and validation of a serialized state, which is untrusted input.
//! The byte frame around the payload is [`super::framing`].

use serde::{Deserialize, Serialize};

use super::args::{slice, slice_mut};
use super::framing::{frame, unframe};
use super::instance::{Instance, call};
use super::phase::{ANY_BUT_FATAL, Phase};
use super::values::settable_values;
use crate::model::Model;
use crate::types::*;

/// What an FMU state holds: everything that decides the future of the instance.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub(crate) struct Snapshot<M: Model> {
    pub(crate) model: M,
    pub(crate) phase: Phase,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
}

impl<M: Model> Instance<M> {
    pub(crate) fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            phase: self.phase,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
        }
    }

    pub(crate) fn restore(&mut self, s: &Snapshot<M>) {
        self.model = s.model.clone();
        self.step_checked = None;
        self.set_phase(s.phase);
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
    }

    pub(crate) fn owns(&self, state: fmi2FMUstate) -> bool {
        !state.is_null() && self.states.contains(&(state as *mut Snapshot<M>))
    }

    /// Stores `snap` in `*slot`, reusing the state already there if it is ours.
    pub(crate) fn store_state(&mut self, slot: *mut fmi2FMUstate, snap: Snapshot<M>) {
        // SAFETY: `slot` was checked to be non-NULL by the caller and points to the
        // master's fmi2FMUstate variable for the duration of the call.
        let current = unsafe { *slot };
        if self.owns(current) {
            // SAFETY: pointers in `states` come from Box::into_raw and are live.
            unsafe { *(current as *mut Snapshot<M>) = snap };
        } else {
            let p = Box::into_raw(Box::new(snap));
            self.states.push(p);
            // SAFETY: as above, `slot` is a valid pointer to write the new state to.
            unsafe { *slot = p as fmi2FMUstate };
        }
    }
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); `state` must be NULL or point to an fmi2FMUstate variable.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_fmu_state_as::<M>("fmi2GetFMUstate", c, state) }
}

/// `fmi2GetFMUstate` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`get_fmu_state`].
pub unsafe fn get_fmu_state_as<M: Model>(
    function: &'static str,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| function.into());
        if state.is_null() {
            return Err("the FMUstate pointer is NULL".into());
        }
        let snap = this.snapshot();
        this.store_state(state, snap);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_fmu_state_as::<M>("fmi2SetFMUstate", c, state) }
}

/// `fmi2SetFMUstate` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`set_fmu_state`].
pub unsafe fn set_fmu_state_as<M: Model>(function: &'static str, c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| function.into());
        if !this.owns(state) {
            return Err("the FMU state was not created by this instance (or was freed)".into());
        }
        // SAFETY: `owns` confirmed a live pointer from Box::into_raw.
        let snap = unsafe { &*(state as *const Snapshot<M>) }.clone();
        this.restore(&snap);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); `state` must be NULL or point to an fmi2FMUstate variable.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { free_fmu_state_as::<M>("fmi2FreeFMUstate", c, state) }
}

/// `fmi2FreeFMUstate` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`free_fmu_state`].
pub unsafe fn free_fmu_state_as<M: Model>(
    function: &'static str,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| function.into());
        if state.is_null() {
            return Err("the FMUstate pointer is NULL".into());
        }
        // SAFETY: non-NULL pointer to the master's variable.
        let s = unsafe { *state };
        if s.is_null() {
            return Ok(fmi2Status::fmi2OK);
        }
        if !this.owns(s) {
            return Err("the FMU state was not created by this instance (or was freed already)".into());
        }
        this.states.retain(|p| *p != s as *mut Snapshot<M>);
        // SAFETY: owned pointer from Box::into_raw, removed from the registry, freed once.
        drop(unsafe { Box::from_raw(s as *mut Snapshot<M>) });
        // SAFETY: non-NULL pointer to the master's variable.
        unsafe { *state = std::ptr::null_mut() };
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}

fn serialize_state<M: Model>(guid: &str, snap: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let payload = postcard::to_stdvec(snap).map_err(|e| format!("cannot serialize the state: {e}"))?;
    Ok(frame(guid, &payload))
}

/// Decodes and validates a serialized state for the FMU with this GUID.
pub(crate) fn deserialize_state<M: Model>(guid: &str, bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let framed = unframe(bytes)?;
    if framed.guid != guid {
        return Err(format!("the serialized state belongs to FMU {}, not to this one ({guid})", framed.guid));
    }
    let (snap, rest): (Snapshot<M>, _) = postcard::take_from_bytes(framed.payload)
        .map_err(|e| format!("the serialized state cannot be decoded: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("the serialized state cannot be decoded: {} bytes follow its end", rest.len()));
    }
    if !(snap.time.is_finite() && snap.start_time.is_finite() && snap.stop_time.is_none_or(f64::is_finite)) {
        return Err("the serialized state holds a non-finite time".into());
    }
    if snap.phase == Phase::Fatal {
        return Err("the serialized state is of a fatally failed instance".into());
    }
    // Every state an instance can reach holds parameters and inputs that passed
    // the checks of fmi2Set*, so a blob is held to those; only after
    // initialization (fmi2ExitInitializationMode checks the parameters
    // together) must the whole model be valid. An error state may come from
    // either side of initialization.
    let invalid = |e: String| format!("the serialized state is invalid: {e}");
    settable_values(&snap.model).map_err(invalid)?;
    if matches!(snap.phase, Phase::StepComplete | Phase::Terminated) {
        snap.model.validate_state().map_err(invalid)?;
    }
    Ok(snap)
}

/// Why `fmi2DeSerializeFMUstate` of an instance of `M` would refuse `bytes`
/// (`None`: it would accept them). For tools and test harnesses, which may
/// want the reason when the instance's error logging is off.
pub fn check_serialized<M: Model>(bytes: &[u8]) -> Option<String> {
    deserialize_state::<M>(&M::INFO.guid(), bytes).err()
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); `size` must be NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { serialized_fmu_state_size_as::<M>("fmi2SerializedFMUstateSize", c, state, size) }
}

/// `fmi2SerializedFMUstateSize` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`serialized_fmu_state_size`].
pub unsafe fn serialized_fmu_state_size_as<M: Model>(
    function: &'static str,
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if size.is_null() {
            return Err("the size pointer is NULL".into());
        }
        if !this.owns(state) {
            return Err("the FMU state was not created by this instance (or was freed)".into());
        }
        // SAFETY: `owns` confirmed a live pointer from Box::into_raw.
        let bytes = serialize_state(&this.guid, unsafe { &*(state as *const Snapshot<M>) })?;
        // SAFETY: non-NULL, writable by contract.
        unsafe { *size = bytes.len() };
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); `out` must hold `size` writable bytes when non-NULL.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { serialize_fmu_state_as::<M>("fmi2SerializeFMUstate", c, state, out, size) }
}

/// `fmi2SerializeFMUstate` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`serialize_fmu_state`].
pub unsafe fn serialize_fmu_state_as<M: Model>(
    function: &'static str,
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if !this.owns(state) {
            return Err("the FMU state was not created by this instance (or was freed)".into());
        }
        // SAFETY: `owns` confirmed a live pointer from Box::into_raw.
        let bytes = serialize_state(&this.guid, unsafe { &*(state as *const Snapshot<M>) })?;
        if size < bytes.len() {
            return Err(format!("the buffer has {size} bytes, the state needs {}", bytes.len()));
        }
        // SAFETY: `size` writable bytes by contract (NULL refused by `slice_mut`).
        let dst = unsafe { slice_mut(out as *mut u8, size, "the serializedState buffer")? };
        dst[..bytes.len()].copy_from_slice(&bytes);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); `data` must hold `size` bytes when non-NULL and `state` must be
/// NULL or point to an fmi2FMUstate variable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    data: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { deserialize_fmu_state_as::<M>("fmi2DeSerializeFMUstate", c, data, size, state) }
}

/// `fmi2DeSerializeFMUstate` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`deserialize_fmu_state`].
pub unsafe fn deserialize_fmu_state_as<M: Model>(
    function: &'static str,
    c: fmi2Component,
    data: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if state.is_null() {
            return Err("the FMUstate pointer is NULL".into());
        }
        // SAFETY: `size` readable bytes by contract (NULL refused by `slice`).
        let bytes = unsafe { slice(data as *const u8, size, "the serializedState buffer")? };
        let snap = deserialize_state::<M>(&this.guid, bytes)?;
        this.store_state(state, snap);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}
