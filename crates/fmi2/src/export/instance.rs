//! The instance behind an `fmi2Component` and the guard every function passes
//! through: [`call`] checks the component, the phase the function is allowed
//! in, turns a refusal into `fmi2Error` with a logged message and a panic into
//! `fmi2Fatal`. `fmi2Instantiate` and `fmi2FreeInstance` make and free
//! instances (and keep the registry of live ones, see `registry.rs`).

use std::ffi::{CString, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::args::c_str;
use super::index::VarIndex;
use super::logging::{Category, N_CATEGORIES, initial_categories};
use super::phase::{Phase, STEP, phase_names};
use super::registry;
use super::state::Snapshot;
use super::uri::resource_path;
use crate::model::Model;
use crate::types::*;
use crate::types3::fmi3LogMessageCallback;

/// An exported FMU instance; `fmi2Component` points to one.
#[repr(C)]
pub struct Instance<M: Model> {
    /// First field, so a component of another model type is recognised; 0
    /// once freed (the memory of a freed instance stays allocated for a while,
    /// see `registry.rs`).
    pub(crate) tag: u64,
    /// `tag ^ GATE_KEY` while the phase is StepComplete and calls are not
    /// traced, else 0: one test says "this model's live instance, stepping,
    /// nothing to log" on the hot path. Second field; change the phase only
    /// with [`Instance::set_phase`] and the categories only with
    /// [`Instance::set_categories`], which keep it in step.
    pub(crate) gate: u64,
    pub(crate) model: M,
    pub(crate) phase: Phase,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) name: CString,
    pub(crate) guid: String,
    pub(crate) logger: Option<fmi2CallbackLogger>,
    /// The FMI 3.0 logger (FMI 3.0 instances only; `logger` is then None).
    pub(crate) logger3: fmi3LogMessageCallback,
    pub(crate) env: fmi2ComponentEnvironment,
    /// Made by `fmi3InstantiateCoSimulation`: answers the fmi3* functions only.
    pub(crate) fmi3: bool,
    /// The log categories switched on. Change it only with
    /// [`Instance::set_categories`], which keeps `tracing` in step.
    pub(crate) enabled: [bool; N_CATEGORIES],
    /// Calls are being logged (category logCalls on and a logger set): one
    /// byte for the hot paths to test.
    pub(crate) tracing: bool,
    /// FMU states this instance handed out and has not freed: a pointer that is
    /// not in here is refused without being dereferenced.
    pub(crate) states: Vec<*mut Snapshot<M>>,
    pub(crate) index: VarIndex,
    /// The bits of the last step size `Model::check_step` accepted, while no
    /// parameter and no state has changed since: the check is then skipped
    /// (it depends only on the step size and the parameters).
    pub(crate) step_checked: Option<u64>,
}

const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    h
}

/// The tag of model `M`'s FMI 2.0 instances: a hash of its model identifier (never 0).
pub(crate) fn tag_of<M: Model>() -> u64 {
    const { fnv1a(M::INFO.model_identifier.as_bytes()) | 1 }
}

/// The tag of model `M`'s FMI 3.0 instances: another hash, so that an
/// instance of one version handed to the other version's functions is refused.
pub(crate) fn tag3_of<M: Model>() -> u64 {
    const { fnv1a(M::INFO.model_identifier.as_bytes()) ^ 0xf3f3_0000_0000_0002 | 1 }
}

/// Mixed into the tag for [`Instance::gate`], so that no tag is a gate.
const GATE_KEY: u64 = 0x6a09_e667_f3bc_c908;

impl<M: Model> Instance<M> {
    /// Moves the instance to `phase`, keeping `gate` in step.
    #[inline]
    pub(crate) fn set_phase(&mut self, phase: Phase) {
        self.phase = phase;
        self.refresh_gate();
    }

    /// Sets `gate` from the phase, the tag and whether calls are traced.
    #[inline]
    pub(crate) fn refresh_gate(&mut self) {
        let open = self.phase == Phase::StepComplete && self.tag != 0 && !self.tracing;
        self.gate = if open { self.tag ^ GATE_KEY } else { 0 };
    }
}

/// Whether a function of the C API is an FMI 3.0 one (by its name).
#[inline(always)]
pub(crate) const fn is_fmi3(function: &str) -> bool {
    let b = function.as_bytes();
    b.len() > 3 && b[3] == b'3'
}

/// What a body returns: a status, or the reason for refusing the call.
pub(crate) type CallResult = Result<fmi2Status, String>;

/// Runs `body` on the instance behind `c` if the call is allowed in its current
/// phase, turning refusals into fmi2Error with a logged message and panics into
/// fmi2Fatal. An `fmi3*` function accepts only FMI 3.0 instances, an `fmi2*`
/// one only FMI 2.0 instances (the statuses 0–4 are the same in both).
///
/// # Safety
/// `c` must be NULL or a component returned by this FMU's `fmi2Instantiate`
/// (or `fmi3InstantiateCoSimulation`) and not yet freed (the standard's
/// precondition on every call).
#[inline(always)]
pub(crate) unsafe fn call<M: Model>(
    c: fmi2Component,
    function: &'static str,
    allowed: u8,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { call_gated::<M>(c, function, allowed, |this, _| body(this)) }
}

/// [`call`], telling `body` whether the call came through the gate: the
/// instance is then in StepComplete with no call traced, so a fast path
/// needs to test neither.
///
/// # Safety
/// As for [`call`].
#[inline(always)]
pub(crate) unsafe fn call_gated<M: Model>(
    c: fmi2Component,
    function: &'static str,
    allowed: u8,
    body: impl FnOnce(&mut Instance<M>, bool) -> CallResult,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::fmi2Error;
    }
    let inst = c as *mut Instance<M>;
    let expected = if is_fmi3(function) { tag3_of::<M>() } else { tag_of::<M>() };
    // The hot path: a function allowed while stepping, on this model's live
    // instance in StepComplete with nothing traced, is one test of the gate
    // in place of the tag's, the phase's and the trace's.
    // SAFETY: by the precondition `c` points to a live Instance of some model
    // of ours; `gate` is its second field (repr(C), before the model), so
    // reading it is sound for all, as the tag below.
    let stepping = allowed & STEP != 0 && unsafe { (*inst).gate } == expected ^ GATE_KEY;
    // SAFETY: by the precondition `c` points to a live Instance of some model of
    // ours; `tag` is its first field (repr(C)), so reading it is sound for all.
    if !stepping && unsafe { (*inst).tag } != expected {
        return fmi2Status::fmi2Error;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the tag matched, so this is a live Instance<M> used by one
        // thread at a time (the standard forbids concurrent calls on one instance).
        let this = unsafe { &mut *inst };
        if !stepping && this.phase.bit() & allowed == 0 {
            return refuse_phase(this, function, allowed);
        }
        match body(this, stepping) {
            Ok(status) => status,
            Err(msg) => refuse(this, function, msg),
        }
    }));
    match outcome {
        Ok(status) => status,
        // SAFETY: the borrow inside the closure ended with the unwind; the
        // instance memory itself is still live.
        Err(panic) => panicked(unsafe { &mut *inst }, function, panic),
    }
}

/// A function called in a state that does not allow it (kept out of line:
/// the hot path of [`call`] stays small).
#[cold]
#[inline(never)]
fn refuse_phase<M: Model>(this: &mut Instance<M>, function: &'static str, allowed: u8) -> fmi2Status {
    let msg = format!(
        "{function} is not allowed in state '{}' (allowed in: {})",
        this.phase.name_in(this.fmi3),
        phase_names(allowed, this.fmi3)
    );
    this.log(fmi2Status::fmi2Error, Category::Error, || msg);
    if this.phase != Phase::Fatal {
        this.set_phase(Phase::Error);
    }
    fmi2Status::fmi2Error
}

/// A call its body refused: logged, and the instance in the error state.
#[cold]
#[inline(never)]
fn refuse<M: Model>(this: &mut Instance<M>, function: &'static str, msg: String) -> fmi2Status {
    this.log(fmi2Status::fmi2Error, Category::Error, || format!("{function}: {msg}"));
    this.set_phase(Phase::Error);
    fmi2Status::fmi2Error
}

/// A panic inside a call: the instance can only be freed.
#[cold]
#[inline(never)]
fn panicked<M: Model>(
    this: &mut Instance<M>,
    function: &'static str,
    panic: Box<dyn std::any::Any + Send>,
) -> fmi2Status {
    let what = panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    this.set_phase(Phase::Fatal);
    let _ = catch_unwind(AssertUnwindSafe(|| {
        this.log(fmi2Status::fmi2Fatal, Category::Fatal, || {
            format!("{function}: internal error (panic: {what}); the instance can only be freed")
        })
    }));
    fmi2Status::fmi2Fatal
}

/// Which interface makes an instance, with its logger.
pub(crate) enum Version {
    Fmi2(Option<fmi2CallbackLogger>),
    Fmi3(fmi3LogMessageCallback),
}

impl<M: Model> Instance<M> {
    /// A new instance in the Instantiated state, before its arguments are
    /// checked (so refusals can be logged the usual way); `name` is None when
    /// the instance name was refused.
    pub(crate) fn fresh(version: Version, name: Option<&str>, env: fmi2ComponentEnvironment, logging_on: bool) -> Self {
        let fmi3 = matches!(version, Version::Fmi3(_));
        let (logger, logger3) = match version {
            Version::Fmi2(l) => (l, None),
            Version::Fmi3(l) => (None, l),
        };
        let enabled = initial_categories(logging_on);
        Instance {
            tag: if fmi3 { tag3_of::<M>() } else { tag_of::<M>() },
            gate: 0,
            model: M::instantiate(),
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            name: CString::new(name.unwrap_or("?")).unwrap_or_default(),
            guid: if fmi3 { M::INFO.instantiation_token() } else { M::INFO.guid() },
            logger,
            logger3,
            env,
            fmi3,
            tracing: enabled[Category::Calls as usize] && (logger.is_some() || logger3.is_some()),
            enabled,
            states: Vec::new(),
            index: VarIndex::new::<M>(),
            step_checked: None,
        }
    }
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> fmi2String {
    TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> fmi2String {
    VERSION.as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointer arguments must be NULL or valid for the duration of the call.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, and the standard requires it to point to the struct;
        // it is copied so the importer's struct need not outlive this call.
        let cb = unsafe { *functions };
        // A provisional instance, so refusals below can be logged the usual way.
        // SAFETY: a non-NULL name is NUL-terminated by the caller's contract.
        let name_ok = unsafe { c_str(instance_name, "instanceName") };
        let inst = Instance::<M>::fresh(
            Version::Fmi2(cb.logger),
            name_ok.as_deref().ok(),
            cb.componentEnvironment,
            logging_on != FMI2_FALSE,
        );
        let refuse = |inst: &Instance<M>, msg: String| {
            inst.log(fmi2Status::fmi2Error, Category::Error, || format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        if let Err(e) = name_ok {
            return refuse(&inst, e);
        }
        if fmu_type != fmi2Type::fmi2CoSimulation as c_int {
            let kind =
                if fmu_type == fmi2Type::fmi2ModelExchange as c_int { "Model Exchange" } else { "an unknown type" };
            return refuse(
                &inst,
                format!(
                    "{kind} (fmuType = {fmu_type}) was requested, but {} is a Co-Simulation FMU only",
                    M::INFO.model_identifier
                ),
            );
        }
        // SAFETY: a non-NULL GUID is NUL-terminated by the caller's contract.
        match unsafe { c_str(fmu_guid, "fmuGUID") } {
            Err(e) => return refuse(&inst, e),
            Ok(g) if g != inst.guid => {
                let msg = format!(
                    "fmuGUID '{g}' does not match this binary's GUID '{}': the modelDescription.xml belongs to another build",
                    inst.guid
                );
                return refuse(&inst, msg);
            }
            Ok(_) => {}
        }
        if !resource_location.is_null() {
            // SAFETY: non-NULL and NUL-terminated by the caller's contract.
            let uri = unsafe { c_str(resource_location, "fmuResourceLocation") };
            match uri.and_then(resource_path) {
                Ok(p) => inst.trace(|| format!("resources at {}", p.display())),
                Err(e) => inst.log(fmi2Status::fmi2Warning, Category::Warning, || {
                    format!("fmi2Instantiate: {e}; this FMU needs no resources, continuing")
                }),
            }
        }
        inst.trace(|| format!("fmi2Instantiate: {} instantiated", M::INFO.model_identifier));
        let c = Box::into_raw(Box::new(inst));
        registry::register(c as usize, tag_of::<M>());
        c as fmi2Component
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// Frees a quarantined instance for good (see [`registry::hold`]).
///
/// # Safety
/// `addr` comes from `Box::into_raw` of an `Instance<M>` freed by
/// `free_instance` and is released once.
unsafe fn release<M: Model>(addr: usize) {
    // SAFETY: per the contract, the unique owner of the allocation.
    drop(unsafe { Box::from_raw(addr as *mut Instance<M>) });
}

/// Logs an error through a quarantined instance's callbacks.
///
/// # Safety
/// `addr` is a quarantined `Instance<M>`, still allocated.
unsafe fn report<M: Model>(addr: usize, message: &str) {
    // SAFETY: per the contract the memory is a (freed, tag-cleared) Instance<M>
    // whose logger fields are intact; it is only read.
    let this = unsafe { &*(addr as *const Instance<M>) };
    let _ = catch_unwind(AssertUnwindSafe(|| this.log(fmi2Status::fmi2Error, Category::Error, || message.into())));
}

/// What a refused second `fmi2FreeInstance` logs.
pub(crate) const DOUBLE_FREE: &str = "fmi2FreeInstance: this instance was freed already; the call is ignored \
(a second fmi2FreeInstance on the same component is undefined behaviour in FMI 2.0)";

/// What a refused second `fmi3FreeInstance` logs.
pub(crate) const DOUBLE_FREE3: &str = "fmi3FreeInstance: this instance was freed already; the call is ignored \
(a second fmi3FreeInstance on the same instance is undefined behaviour in FMI 3.0)";

/// `fmi2FreeInstance`. A pointer that is not a live instance of this model is
/// refused without being read (see `registry.rs`); a second free of a
/// recently freed instance is logged.
///
/// # Safety
/// `c` must be NULL or a component of this FMU; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: forwarded contract.
    unsafe { free_tagged::<M>(c, tag_of::<M>(), "fmi2FreeInstance", DOUBLE_FREE) }
}

/// `fmi2FreeInstance` or `fmi3FreeInstance`, by the tag of the version's instances.
///
/// # Safety
/// As for [`free_instance`].
pub(crate) unsafe fn free_tagged<M: Model>(c: fmi2Component, tag: u64, function: &str, double_free: &str) {
    if c.is_null() {
        return;
    }
    // Everything inside catch_unwind: no panic (not even one in a model's Drop
    // when an evicted instance is released) may unwind into the caller.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if !registry::claim(c as usize, tag, double_free) {
            return;
        }
        let inst = c as *mut Instance<M>;
        // SAFETY: the registry confirmed a live Instance<M> and unregistered it,
        // so this is its only free; the standard forbids concurrent calls on it.
        let this = unsafe { &mut *inst };
        this.trace(|| function.into());
        this.tag = 0;
        this.gate = 0;
        for s in this.states.drain(..) {
            // SAFETY: every pointer in `states` came from Box::into_raw and is freed once.
            drop(unsafe { Box::from_raw(s) });
        }
        this.states = Vec::new();
        // SAFETY: the allocation came from Box::into_raw in `instantiate` and is
        // now owned by the quarantine alone, which releases it once.
        unsafe { registry::hold(inst as usize, tag, release::<M>, report::<M>) };
    }));
}

/// What a refused call must leave unchanged, as seen from inside an instance:
/// for test harnesses (the fuzz targets) that check the export layer's promise
/// that a refused call changes nothing but the phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Inspection {
    /// The lifecycle state.
    pub phase: Phase,
    /// The instance time.
    pub time: f64,
    /// Whether a refusal is logged (a logger is set and logStatusError is on).
    pub logs_errors: bool,
    /// Everything but the phase that a refused call must leave alone, encoded:
    /// the model, times, log categories and the number of FMU states handed out.
    pub state: Vec<u8>,
}

/// Looks inside a live instance (see [`Inspection`]).
///
/// # Safety
/// `c` must be a live component made by [`instantiate::<M>`](instantiate).
pub unsafe fn inspect<M: Model>(c: fmi2Component) -> Inspection {
    // SAFETY: per the contract `c` is a live Instance<M>, only read here.
    let this = unsafe { &*(c as *const Instance<M>) };
    let mut snap = this.snapshot();
    snap.phase = Phase::Instantiated;
    let mut state = postcard::to_stdvec(&snap).unwrap_or_default();
    state.extend(this.enabled.iter().map(|&on| on as u8));
    state.extend_from_slice(&this.states.len().to_le_bytes());
    Inspection {
        phase: this.phase,
        time: this.time,
        logs_errors: (this.logger.is_some() || this.logger3.is_some()) && this.enabled[Category::Error as usize],
        state,
    }
}
