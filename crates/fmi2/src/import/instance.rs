//! A Co-Simulation instance and its safe wrappers around the FMI functions.

use std::ffi::{CStr, CString, c_int};
use std::ptr::{self, NonNull};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::{CallError, Fmi2Ok, ImportError};
use super::functions::{Functions, RawStatus};
use super::functions3::{Functions3, fmi3Boolean, fmi3String};
use super::logger::{Env, LogMessage, log_message3};
use super::{Api, Fmu, Inner, ModelDescription, VarKind};
use crate::types::{
    FMI2_FALSE, FMI2_TRUE, fmi2Boolean, fmi2Byte, fmi2Component, fmi2FMUstate, fmi2Status, fmi2StatusKind, fmi2String,
    fmi2Type,
};

/// An `fmi3Boolean` argument.
#[inline]
fn b3(b: bool) -> fmi3Boolean {
    u8::from(b)
}

/// Instance ids, so that an [`FmuState`] is only ever passed to its own instance.
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// One instance of a Co-Simulation FMU (`fmi2Component`); freed on drop with
/// every FMU state still outstanding.
///
/// FMI calls take `&mut self`: an instance is used by one thread at a time. It
/// can be moved to another thread (`Send`) but not shared (`!Sync`).
/// Successful calls on the hot path (`get_real`, `set_real`, `do_step`, ...)
/// do not allocate.
pub struct Instance {
    component: fmi2Component,
    env: NonNull<Env>,
    inner: Arc<Inner>,
    id: u64,
    /// FMU states taken and not freed yet: freed on drop.
    states: Vec<fmi2FMUstate>,
    /// FMI 3.0: tolerance, start and stop time given to `setup_experiment`,
    /// passed on by `fmi3EnterInitializationMode`.
    experiment: (Option<f64>, f64, Option<f64>),
    /// FMI 3.0: value references of Enumeration variables, sorted (they are
    /// read and written with the Int64 functions).
    enumerations: Vec<u32>,
}

// SAFETY: FMI 2.0 binds an instance to no thread; its functions may be called
// from any thread as long as calls do not overlap. `Instance` is not `Sync` and
// every FMI call takes `&mut self`, so only one thread calls at a time; the
// `Env` reached by the FMU's logger is synchronised (atomic + mutex) and the
// shared `Inner` is `Send + Sync`.
unsafe impl Send for Instance {}

/// A saved FMU state (`fmi2FMUstate`), taken with [`Instance::get_fmu_state`]
/// or [`Instance::deserialize_fmu_state`].
///
/// It is a token of the instance that made it and is accepted only by that
/// instance. Freeing needs the instance's component, so it is explicit
/// ([`Instance::free_fmu_state`]); a state that is merely dropped stays
/// allocated in the FMU until its instance drops, which frees all of them.
/// A state therefore can never be freed twice or used after its instance.
#[derive(Debug)]
pub struct FmuState {
    ptr: fmi2FMUstate,
    owner: u64,
}

// SAFETY: the pointer is opaque and only dereferenced by the FMU, through the
// owning instance (checked by id), which is itself `Send`.
unsafe impl Send for FmuState {}

impl FmuState {
    /// The raw `fmi2FMUstate` (for calling [`Functions`] directly).
    pub fn as_ptr(&self) -> fmi2FMUstate {
        self.ptr
    }
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name())
            .field("model", &self.inner.description.display_name())
            .field("component", &self.component)
            .finish_non_exhaustive()
    }
}

/// Refuses a call whose slices have different lengths.
#[inline]
fn same_len(function: &'static str, what: &str, n_vr: usize, n_values: usize) -> Result<(), CallError> {
    if n_vr == n_values { Ok(()) } else { Err(length_mismatch(function, what, n_vr, n_values)) }
}

#[cold]
#[inline(never)]
fn length_mismatch(function: &'static str, what: &str, n_vr: usize, n_values: usize) -> CallError {
    CallError::refused(function, format!("{n_vr} value references but {n_values} {what}"))
}

/// A stack buffer for small arrays of C ints, a heap one for large.
const SMALL: usize = 32;

/// The error of a call FMI 3.0 has no counterpart of.
#[cold]
fn not_in_fmi3(function: &'static str) -> CallError {
    CallError::refused(
        function,
        format!("{function} is an FMI 2.0 call and this is an FMI 3.0 instance, which has none"),
    )
}

/// Chooses the function name of the instance's version, for messages.
macro_rules! pick {
    ($self:ident, $f2:literal, $f3:literal) => {
        if $self.inner.fmi_version() == 3 { $f3 } else { $f2 }
    };
}

impl Instance {
    pub(crate) fn new(inner: Arc<Inner>, instance_name: &str, logging_on: bool) -> Result<Self, ImportError> {
        let only_once =
            inner.description.co_simulation.as_ref().is_some_and(|cs| cs.can_be_instantiated_only_once_per_process);
        let model = inner.description.display_name().to_owned();
        if only_once {
            if inner.live_instances.compare_exchange(0, 1, Ordering::AcqRel, Ordering::Acquire).is_err() {
                return Err(ImportError::InstantiatedOnlyOnce { model });
            }
        } else {
            inner.live_instances.fetch_add(1, Ordering::AcqRel);
        }
        let release = |inner: &Inner| inner.live_instances.fetch_sub(1, Ordering::AcqRel);

        let Ok(name_c) = CString::new(instance_name) else {
            release(&inner);
            return Err(ImportError::InvalidArgument {
                message: format!("instance name {instance_name:?} contains a NUL byte"),
            });
        };
        let env = Env::new_raw(name_c);
        // SAFETY: `env` is live until `Env::free`; only shared references exist.
        let env_ref = unsafe { env.as_ref() };
        let mark = env_ref.mark();
        // SAFETY: every pointer argument is a NUL-terminated string or the
        // callbacks struct, all alive until after fmi2FreeInstance (the strings
        // in `Inner` and `Env`, the callbacks in `Env`).
        let component = match &inner.api {
            // SAFETY: see above.
            Api::Fmi2(f) => unsafe {
                (f.fmi2Instantiate)(
                    env_ref.instance_name.as_ptr(),
                    fmi2Type::fmi2CoSimulation as c_int,
                    inner.guid_c.as_ptr(),
                    inner.resource_location_c.as_ptr(),
                    &env_ref.callbacks,
                    FMI2_FALSE,
                    if logging_on { FMI2_TRUE } else { FMI2_FALSE },
                )
            },
            // SAFETY: the strings and `env` (the instanceEnvironment the logger
            // gets back) live until after fmi3FreeInstance; no intermediate
            // variables are requested (NULL, 0), no intermediate update callback.
            Api::Fmi3(f) => unsafe {
                (f.fmi3InstantiateCoSimulation)(
                    env_ref.instance_name.as_ptr(),
                    inner.guid_c.as_ptr(),
                    inner.resource_location_c.as_ptr(),
                    b3(false),
                    b3(logging_on),
                    b3(false),
                    b3(false),
                    ptr::null(),
                    0,
                    env.as_ptr().cast(),
                    Some(log_message3),
                    None,
                )
            },
        };
        if component.is_null() {
            let messages = env_ref.texts_since(mark);
            // SAFETY: no instance was created, so the FMU holds no use of `env`.
            unsafe { Env::free(env) };
            release(&inner);
            return Err(ImportError::Instantiate { model, instance: instance_name.to_owned(), messages });
        }
        let mut enumerations: Vec<u32> = inner
            .description
            .variables
            .iter()
            .filter(|v| matches!(v.kind, VarKind::Enumeration { .. }))
            .map(|v| v.value_reference)
            .collect();
        enumerations.sort_unstable();
        Ok(Self {
            component,
            env,
            inner,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            states: Vec::new(),
            experiment: (None, 0.0, None),
            enumerations,
        })
    }

    /// The logger's count of messages (its mark), for [`super::Exchange`],
    /// which reads it before its calls; it lives as long as the instance.
    pub(crate) fn logged_ptr(&self) -> NonNull<std::sync::atomic::AtomicU64> {
        NonNull::from(self.env().logged())
    }

    #[inline]
    fn env(&self) -> &Env {
        // SAFETY: `env` is live until `drop`, and only shared references exist.
        unsafe { self.env.as_ref() }
    }

    /// The FMI 2.0 functions, or the refusal of `function` on an FMI 3.0 instance.
    #[inline]
    fn f2(&self, function: &'static str) -> Result<&Functions, CallError> {
        self.inner.functions2().ok_or_else(|| not_in_fmi3(function))
    }

    #[inline]
    pub(crate) fn api(&self) -> &Api {
        &self.inner.api
    }

    /// The function name of this instance's version, of an (FMI 2.0, FMI 3.0) pair.
    #[cold]
    fn pick(&self, names: (&'static str, &'static str)) -> &'static str {
        if self.inner.fmi_version() == 3 { names.1 } else { names.0 }
    }

    /// [`finish`](Self::finish) naming the function of the instance's version.
    #[inline]
    fn finish_either(
        &self,
        names: (&'static str, &'static str),
        mark: u64,
        status: RawStatus,
    ) -> Result<Fmi2Ok, CallError> {
        match status {
            0 => Ok(Fmi2Ok::Ok),
            1 => Ok(Fmi2Ok::Warning),
            _ => Err(self.failure(self.pick(names), mark, status)),
        }
    }

    /// Turns a raw status into the result of a call.
    #[inline]
    fn finish(&self, function: &'static str, mark: u64, status: RawStatus) -> Result<Fmi2Ok, CallError> {
        match status {
            0 => Ok(Fmi2Ok::Ok),
            1 => Ok(Fmi2Ok::Warning),
            _ => Err(self.failure(function, mark, status)),
        }
    }

    #[cold]
    #[inline(never)]
    pub(crate) fn failure(&self, function: &'static str, mark: u64, status: RawStatus) -> CallError {
        let mut messages = self.env().texts_since(mark);
        // fmi3Status has no Pending (5).
        let fmi3 = self.inner.fmi_version() == 3;
        let known = if fmi3 && status > 4 { None } else { fmi2Status::from_raw(status) };
        let status = known.unwrap_or_else(|| {
            let kind = if fmi3 { "fmi3Status" } else { "fmi2Status" };
            messages.push(format!("{function} returned {status}, which is not an {kind}"));
            fmi2Status::fmi2Error
        });
        CallError { function, status, messages, refused: false }
    }

    /// A call that returned OK but an unusable result.
    #[cold]
    fn bad_result(&self, function: &'static str, mark: u64, problem: String) -> CallError {
        let mut messages = self.env().texts_since(mark);
        messages.push(format!("{function} {problem}"));
        CallError { function, status: fmi2Status::fmi2Error, messages, refused: false }
    }

    fn check_owner(&self, function: &'static str, state: &FmuState) -> Result<(), CallError> {
        if state.owner == self.id {
            Ok(())
        } else {
            Err(CallError::refused(function, "the FMU state belongs to another instance".into()))
        }
    }

    /// Runs a call that takes only the component (both versions' such
    /// functions have this ABI: a `void*` in, an `int` status out).
    #[inline]
    fn simple(
        &mut self,
        function: &'static str,
        f: unsafe extern "C" fn(fmi2Component) -> RawStatus,
    ) -> Result<Fmi2Ok, CallError> {
        let mark = self.env().mark();
        // SAFETY: the component is live (freed only in drop).
        let s = unsafe { f(self.component) };
        self.finish(function, mark, s)
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        self.env().instance_name.to_str().unwrap_or("")
    }

    /// The raw `fmi2Component` (for calling [`Functions`] directly; it stays
    /// valid while this instance lives).
    pub fn component(&self) -> fmi2Component {
        self.component
    }

    /// The FMU's FMI 2.0 functions.
    ///
    /// # Panics
    /// On an FMI 3.0 instance (see [`Instance::fmi_version`], [`Instance::functions3`]).
    pub fn functions(&self) -> &Functions {
        self.inner.functions2().expect("Instance::functions called on an FMI 3.0 instance; use Instance::functions3")
    }

    /// The FMU's FMI 3.0 functions, if it is an FMI 3.0 instance.
    pub fn functions3(&self) -> Option<&Functions3> {
        match self.api() {
            Api::Fmi3(f) => Some(f),
            Api::Fmi2(_) => None,
        }
    }

    /// The major version of FMI the instance speaks: 2 or 3.
    pub fn fmi_version(&self) -> u8 {
        self.inner.fmi_version()
    }

    /// The FMU's model description.
    pub fn model_description(&self) -> &ModelDescription {
        &self.inner.description
    }

    /// The FMU this instance belongs to.
    pub fn fmu(&self) -> Fmu {
        Fmu { inner: Arc::clone(&self.inner) }
    }

    /// The last messages the FMU logged for this instance, oldest first.
    pub fn messages(&self) -> Vec<LogMessage> {
        self.env().messages()
    }

    /// The last messages the FMU logged for this instance, removing them.
    pub fn take_messages(&self) -> Vec<LogMessage> {
        self.env().take_messages()
    }

    /// `fmi2SetDebugLogging` (`fmi3SetDebugLogging`): logging on or off, for
    /// `categories` (all if empty).
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2SetDebugLogging", "fmi3SetDebugLogging");
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<Result<_, _>>()
            .map_err(|_| CallError::refused(name, "a category contains a NUL byte".into()))?;
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; `ptrs` holds `ptrs.len()` NUL-terminated strings.
            Api::Fmi2(f) => unsafe {
                (f.fmi2SetDebugLogging)(
                    self.component,
                    if logging_on { FMI2_TRUE } else { FMI2_FALSE },
                    ptrs.len(),
                    ptrs.as_ptr(),
                )
            },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe {
                (f.fmi3SetDebugLogging)(self.component, b3(logging_on), ptrs.len(), ptrs.as_ptr())
            },
        };
        self.finish(name, mark, s)
    }

    /// `fmi2SetupExperiment`. On an FMI 3.0 instance, which has no such call,
    /// the values are kept for `fmi3EnterInitializationMode`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Fmi2Ok, CallError> {
        let f = match self.api() {
            Api::Fmi2(f) => f.fmi2SetupExperiment,
            Api::Fmi3(_) => {
                self.experiment = (tolerance, start_time, stop_time);
                return Ok(Fmi2Ok::Ok);
            }
        };
        let mark = self.env().mark();
        let flag = |o: Option<f64>| if o.is_some() { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: live component; plain values.
        let s = unsafe {
            f(
                self.component,
                flag(tolerance),
                tolerance.unwrap_or(0.0),
                start_time,
                flag(stop_time),
                stop_time.unwrap_or(0.0),
            )
        };
        self.finish("fmi2SetupExperiment", mark, s)
    }

    /// `fmi2EnterInitializationMode`; on FMI 3.0 `fmi3EnterInitializationMode`
    /// with the tolerance, start and stop time of [`Instance::setup_experiment`].
    pub fn enter_initialization_mode(&mut self) -> Result<Fmi2Ok, CallError> {
        match self.api() {
            Api::Fmi2(f) => {
                let f = f.fmi2EnterInitializationMode;
                self.simple("fmi2EnterInitializationMode", f)
            }
            Api::Fmi3(f) => {
                let f = f.fmi3EnterInitializationMode;
                let (tolerance, start, stop) = self.experiment;
                let mark = self.env().mark();
                // SAFETY: live component; plain values.
                let s = unsafe {
                    f(
                        self.component,
                        b3(tolerance.is_some()),
                        tolerance.unwrap_or(0.0),
                        start,
                        b3(stop.is_some()),
                        stop.unwrap_or(0.0),
                    )
                };
                self.finish("fmi3EnterInitializationMode", mark, s)
            }
        }
    }

    /// `fmi2ExitInitializationMode` (`fmi3ExitInitializationMode`).
    pub fn exit_initialization_mode(&mut self) -> Result<Fmi2Ok, CallError> {
        let (name, f) = match self.api() {
            Api::Fmi2(f) => ("fmi2ExitInitializationMode", f.fmi2ExitInitializationMode),
            Api::Fmi3(f) => ("fmi3ExitInitializationMode", f.fmi3ExitInitializationMode),
        };
        self.simple(name, f)
    }

    /// `fmi2Terminate` (`fmi3Terminate`).
    pub fn terminate(&mut self) -> Result<Fmi2Ok, CallError> {
        let (name, f) = match self.api() {
            Api::Fmi2(f) => ("fmi2Terminate", f.fmi2Terminate),
            Api::Fmi3(f) => ("fmi3Terminate", f.fmi3Terminate),
        };
        self.simple(name, f)
    }

    /// `fmi2Reset` (`fmi3Reset`).
    pub fn reset(&mut self) -> Result<Fmi2Ok, CallError> {
        let (name, f) = match self.api() {
            Api::Fmi2(f) => ("fmi2Reset", f.fmi2Reset),
            Api::Fmi3(f) => ("fmi3Reset", f.fmi3Reset),
        };
        self.simple(name, f)
    }

    /// `fmi2CancelStep` (FMI 2.0 only).
    pub fn cancel_step(&mut self) -> Result<Fmi2Ok, CallError> {
        let f = self.f2("fmi2CancelStep")?.fmi2CancelStep;
        self.simple("fmi2CancelStep", f)
    }

    /// `fmi2DoStep` from `current_communication_point` over `step_size`.
    ///
    /// On FMI 3.0, `fmi3DoStep`: the instance was made without event mode and
    /// early return, so `eventHandlingNeeded` has nothing to enter and is
    /// ignored, while `earlyReturn` (the step did not reach its end) and
    /// `terminateSimulation` (the FMU asks to stop) end the step with an error
    /// of status `fmi2Discard` naming `lastSuccessfulTime`: the master must
    /// not go on as if the step had been taken.
    #[inline]
    pub fn do_step(
        &mut self,
        current_communication_point: f64,
        step_size: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<Fmi2Ok, CallError> {
        let mark = self.env().mark();
        match self.api() {
            Api::Fmi2(f) => {
                // SAFETY: live component; plain values.
                let s = unsafe {
                    (f.fmi2DoStep)(
                        self.component,
                        current_communication_point,
                        step_size,
                        if no_set_fmu_state_prior_to_current_point { FMI2_TRUE } else { FMI2_FALSE },
                    )
                };
                self.finish("fmi2DoStep", mark, s)
            }
            Api::Fmi3(f) => {
                const F: &str = "fmi3DoStep";
                let mut event: fmi3Boolean = 0;
                let mut terminate: fmi3Boolean = 0;
                let mut early: fmi3Boolean = 0;
                let mut last = f64::NAN;
                // SAFETY: live component; plain values and four valid out-parameters.
                let s = unsafe {
                    (f.fmi3DoStep)(
                        self.component,
                        current_communication_point,
                        step_size,
                        b3(no_set_fmu_state_prior_to_current_point),
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                };
                let ok = self.finish(F, mark, s)?;
                if terminate != 0 || early != 0 {
                    return Err(self.step_cut_short(
                        mark,
                        terminate != 0,
                        current_communication_point + step_size,
                        last,
                    ));
                }
                Ok(ok)
            }
        }
    }

    #[cold]
    #[inline(never)]
    pub(crate) fn step_cut_short(&self, mark: u64, terminate: bool, target: f64, last: f64) -> CallError {
        let mut messages = self.env().texts_since(mark);
        messages.push(if terminate {
            format!(
                "fmi3DoStep set terminateSimulation: the FMU asks to end the simulation (lastSuccessfulTime {last})"
            )
        } else {
            format!("fmi3DoStep returned early at {last} instead of {target}, although early return was not allowed")
        });
        CallError { function: "fmi3DoStep", status: fmi2Status::fmi2Discard, messages, refused: false }
    }

    /// `fmi2GetReal` (`fmi3GetFloat64`): `values[i]` receives the variable `vr[i]`.
    #[inline]
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<Fmi2Ok, CallError> {
        // The name is picked only for an error: not on the hot path.
        let names = ("fmi2GetReal", "fmi3GetFloat64");
        if vr.len() != values.len() {
            return Err(length_mismatch(self.pick(names), "values", vr.len(), values.len()));
        }
        let mark = self.env().mark();
        let n = vr.len();
        let s = match self.api() {
            // SAFETY: live component; `vr` and `values` both hold `n` elements.
            Api::Fmi2(f) => unsafe { (f.fmi2GetReal)(self.component, vr.as_ptr(), n, values.as_mut_ptr()) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3GetFloat64)(self.component, vr.as_ptr(), n, values.as_mut_ptr(), n) },
        };
        self.finish_either(names, mark, s)
    }

    /// `fmi2SetReal` (`fmi3SetFloat64`): sets the variable `vr[i]` to `values[i]`.
    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<Fmi2Ok, CallError> {
        // The name is picked only for an error: not on the hot path.
        let names = ("fmi2SetReal", "fmi3SetFloat64");
        if vr.len() != values.len() {
            return Err(length_mismatch(self.pick(names), "values", vr.len(), values.len()));
        }
        let mark = self.env().mark();
        let n = vr.len();
        let s = match self.api() {
            // SAFETY: live component; `vr` and `values` both hold `n` elements.
            Api::Fmi2(f) => unsafe { (f.fmi2SetReal)(self.component, vr.as_ptr(), n, values.as_ptr()) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3SetFloat64)(self.component, vr.as_ptr(), n, values.as_ptr(), n) },
        };
        self.finish_either(names, mark, s)
    }

    /// Whether a call on these value references needs the FMI 3.0 Int64
    /// functions for some (Enumeration variables).
    #[inline]
    fn has_enumeration(&self, vr: &[u32]) -> bool {
        !self.enumerations.is_empty() && vr.iter().any(|r| self.enumerations.binary_search(r).is_ok())
    }

    /// `fmi2GetInteger` (also for Enumeration variables); on FMI 3.0
    /// `fmi3GetInt32`, and `fmi3GetInt64` for Enumeration variables (one call
    /// per value when a batch mixes them).
    #[inline]
    pub fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2GetInteger", "fmi3GetInt32");
        same_len(name, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        let f = match self.api() {
            Api::Fmi2(f) => {
                // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
                let s = unsafe { (f.fmi2GetInteger)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
                return self.finish(name, mark, s);
            }
            Api::Fmi3(f) => *f,
        };
        if !self.has_enumeration(vr) {
            // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
            let s = unsafe { (f.fmi3GetInt32)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr(), vr.len()) };
            return self.finish(name, mark, s);
        }
        let mut worst = Fmi2Ok::Ok;
        for (r, v) in vr.iter().zip(values.iter_mut()) {
            let ok = if self.enumerations.binary_search(r).is_ok() {
                let mut wide = 0i64;
                // SAFETY: live component; one value reference, one value.
                let s = unsafe { (f.fmi3GetInt64)(self.component, r, 1, &mut wide, 1) };
                let ok = self.finish("fmi3GetInt64", mark, s)?;
                *v = i32::try_from(wide).map_err(|_| {
                    self.bad_result("fmi3GetInt64", mark, format!("gave {wide} for Enumeration {r}, beyond 32 bits"))
                })?;
                ok
            } else {
                // SAFETY: live component; one value reference, one value.
                let s = unsafe { (f.fmi3GetInt32)(self.component, r, 1, v, 1) };
                self.finish(name, mark, s)?
            };
            if ok == Fmi2Ok::Warning {
                worst = ok;
            }
        }
        Ok(worst)
    }

    /// `fmi2SetInteger` (also for Enumeration variables); on FMI 3.0
    /// `fmi3SetInt32`, and `fmi3SetInt64` for Enumeration variables.
    #[inline]
    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2SetInteger", "fmi3SetInt32");
        same_len(name, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        let f = match self.api() {
            Api::Fmi2(f) => {
                // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
                let s = unsafe { (f.fmi2SetInteger)(self.component, vr.as_ptr(), vr.len(), values.as_ptr()) };
                return self.finish(name, mark, s);
            }
            Api::Fmi3(f) => *f,
        };
        if !self.has_enumeration(vr) {
            // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
            let s = unsafe { (f.fmi3SetInt32)(self.component, vr.as_ptr(), vr.len(), values.as_ptr(), vr.len()) };
            return self.finish(name, mark, s);
        }
        let mut worst = Fmi2Ok::Ok;
        for (r, v) in vr.iter().zip(values) {
            let ok = if self.enumerations.binary_search(r).is_ok() {
                let wide = i64::from(*v);
                // SAFETY: live component; one value reference, one value.
                let s = unsafe { (f.fmi3SetInt64)(self.component, r, 1, &wide, 1) };
                self.finish("fmi3SetInt64", mark, s)?
            } else {
                // SAFETY: live component; one value reference, one value.
                let s = unsafe { (f.fmi3SetInt32)(self.component, r, 1, v, 1) };
                self.finish(name, mark, s)?
            };
            if ok == Fmi2Ok::Warning {
                worst = ok;
            }
        }
        Ok(worst)
    }

    /// `fmi2GetBoolean` (`fmi3GetBoolean`); allocates only for more than 32 values.
    pub fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2GetBoolean", "fmi3GetBoolean");
        same_len(name, "values", vr.len(), values.len())?;
        let n = vr.len();
        let mark = self.env().mark();
        let ok = match self.api() {
            Api::Fmi2(f) => {
                let mut stack = [FMI2_FALSE; SMALL];
                let mut heap = Vec::new();
                let buf: &mut [fmi2Boolean] = if n <= SMALL {
                    &mut stack[..n]
                } else {
                    heap.resize(n, FMI2_FALSE);
                    &mut heap
                };
                // SAFETY: live component; `vr` and `buf` both hold `n` elements.
                let s = unsafe { (f.fmi2GetBoolean)(self.component, vr.as_ptr(), n, buf.as_mut_ptr()) };
                let ok = self.finish(name, mark, s)?;
                for (v, b) in values.iter_mut().zip(buf.iter()) {
                    *v = *b != FMI2_FALSE;
                }
                ok
            }
            Api::Fmi3(f) => {
                // Bytes, not `bool`: the FMU may store any byte.
                let mut stack = [0 as fmi3Boolean; SMALL];
                let mut heap = Vec::new();
                let buf: &mut [fmi3Boolean] = if n <= SMALL {
                    &mut stack[..n]
                } else {
                    heap.resize(n, 0);
                    &mut heap
                };
                // SAFETY: live component; `vr` and `buf` both hold `n` elements.
                let s = unsafe { (f.fmi3GetBoolean)(self.component, vr.as_ptr(), n, buf.as_mut_ptr(), n) };
                let ok = self.finish(name, mark, s)?;
                for (v, b) in values.iter_mut().zip(buf.iter()) {
                    *v = *b != 0;
                }
                ok
            }
        };
        Ok(ok)
    }

    /// `fmi2SetBoolean` (`fmi3SetBoolean`); allocates only for more than 32 values.
    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2SetBoolean", "fmi3SetBoolean");
        same_len(name, "values", vr.len(), values.len())?;
        let n = vr.len();
        let mark = self.env().mark();
        let s = match self.api() {
            Api::Fmi2(f) => {
                let mut stack = [FMI2_FALSE; SMALL];
                let mut heap = Vec::new();
                let buf: &mut [fmi2Boolean] = if n <= SMALL {
                    &mut stack[..n]
                } else {
                    heap.resize(n, FMI2_FALSE);
                    &mut heap
                };
                for (b, v) in buf.iter_mut().zip(values) {
                    *b = if *v { FMI2_TRUE } else { FMI2_FALSE };
                }
                // SAFETY: live component; `vr` and `buf` both hold `n` elements.
                unsafe { (f.fmi2SetBoolean)(self.component, vr.as_ptr(), n, buf.as_ptr()) }
            }
            Api::Fmi3(f) => {
                let mut stack = [0 as fmi3Boolean; SMALL];
                let mut heap = Vec::new();
                let buf: &mut [fmi3Boolean] = if n <= SMALL {
                    &mut stack[..n]
                } else {
                    heap.resize(n, 0);
                    &mut heap
                };
                for (b, v) in buf.iter_mut().zip(values) {
                    *b = b3(*v);
                }
                // SAFETY: live component; `vr` and `buf` both hold `n` elements.
                unsafe { (f.fmi3SetBoolean)(self.component, vr.as_ptr(), n, buf.as_ptr(), n) }
            }
        };
        self.finish(name, mark, s)
    }

    /// `fmi2GetString` (`fmi3GetString`): the strings are copied before the next call.
    pub fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>, CallError> {
        let name = pick!(self, "fmi2GetString", "fmi3GetString");
        let n = vr.len();
        let mut ptrs: Vec<fmi2String> = vec![ptr::null(); n];
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; `vr` and `ptrs` both hold `n` elements.
            Api::Fmi2(f) => unsafe { (f.fmi2GetString)(self.component, vr.as_ptr(), n, ptrs.as_mut_ptr()) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe {
                (f.fmi3GetString)(self.component, vr.as_ptr(), n, ptrs.as_mut_ptr().cast::<fmi3String>(), n)
            },
        };
        self.finish(name, mark, s)?;
        let mut out = Vec::with_capacity(n);
        for (p, r) in ptrs.iter().zip(vr) {
            if p.is_null() {
                return Err(self.bad_result(name, mark, format!("gave NULL for value reference {r}")));
            }
            // SAFETY: a non-NULL result is a NUL-terminated string, valid until
            // the next call into the instance; it is copied now.
            out.push(unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned());
        }
        Ok(out)
    }

    /// `fmi2SetString` (`fmi3SetString`).
    pub fn set_string(&mut self, vr: &[u32], values: &[&str]) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2SetString", "fmi3SetString");
        same_len(name, "values", vr.len(), values.len())?;
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<Result<_, _>>()
            .map_err(|_| CallError::refused(name, "a value contains a NUL byte".into()))?;
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let n = vr.len();
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; `vr` and `ptrs` both hold `n` elements,
            // each a NUL-terminated string alive during the call.
            Api::Fmi2(f) => unsafe { (f.fmi2SetString)(self.component, vr.as_ptr(), n, ptrs.as_ptr()) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3SetString)(self.component, vr.as_ptr(), n, ptrs.as_ptr(), n) },
        };
        self.finish(name, mark, s)
    }

    /// `fmi2GetDirectionalDerivative` (`fmi3GetDirectionalDerivative`):
    /// `dv_unknown` = ∂unknown/∂known · `dv_known`.
    pub fn get_directional_derivative(
        &mut self,
        unknown: &[u32],
        known: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2GetDirectionalDerivative", "fmi3GetDirectionalDerivative");
        same_len(name, "seed values (dvKnown)", known.len(), dv_known.len())?;
        same_len(name, "result values (dvUnknown)", unknown.len(), dv_unknown.len())?;
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; each array holds the length passed with it.
            Api::Fmi2(f) => unsafe {
                (f.fmi2GetDirectionalDerivative)(
                    self.component,
                    unknown.as_ptr(),
                    unknown.len(),
                    known.as_ptr(),
                    known.len(),
                    dv_known.as_ptr(),
                    dv_unknown.as_mut_ptr(),
                )
            },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe {
                (f.fmi3GetDirectionalDerivative)(
                    self.component,
                    unknown.as_ptr(),
                    unknown.len(),
                    known.as_ptr(),
                    known.len(),
                    dv_known.as_ptr(),
                    dv_known.len(),
                    dv_unknown.as_mut_ptr(),
                    dv_unknown.len(),
                )
            },
        };
        self.finish(name, mark, s)
    }

    /// `fmi2SetRealInputDerivatives` (FMI 2.0 only).
    pub fn set_real_input_derivatives(
        &mut self,
        vr: &[u32],
        order: &[i32],
        values: &[f64],
    ) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetRealInputDerivatives";
        let f = self.f2(F)?.fmi2SetRealInputDerivatives;
        same_len(F, "orders", vr.len(), order.len())?;
        same_len(F, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; all three arrays hold `vr.len()` elements.
        let s = unsafe { f(self.component, vr.as_ptr(), vr.len(), order.as_ptr(), values.as_ptr()) };
        self.finish(F, mark, s)
    }

    /// `fmi2GetRealOutputDerivatives` (`fmi3GetOutputDerivatives`).
    pub fn get_real_output_derivatives(
        &mut self,
        vr: &[u32],
        order: &[i32],
        values: &mut [f64],
    ) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives");
        same_len(name, "orders", vr.len(), order.len())?;
        same_len(name, "values", vr.len(), values.len())?;
        let n = vr.len();
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; all three arrays hold `n` elements.
            Api::Fmi2(f) => unsafe {
                (f.fmi2GetRealOutputDerivatives)(self.component, vr.as_ptr(), n, order.as_ptr(), values.as_mut_ptr())
            },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe {
                (f.fmi3GetOutputDerivatives)(self.component, vr.as_ptr(), n, order.as_ptr(), values.as_mut_ptr(), n)
            },
        };
        self.finish(name, mark, s)
    }

    /// `fmi2GetStatus` (FMI 2.0 only).
    pub fn get_status(&mut self, kind: fmi2StatusKind) -> Result<fmi2Status, CallError> {
        const F: &str = "fmi2GetStatus";
        let f = self.f2(F)?.fmi2GetStatus;
        let mut value: RawStatus = 0;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { f(self.component, kind as c_int, &mut value) };
        self.finish(F, mark, s)?;
        fmi2Status::from_raw(value)
            .ok_or_else(|| self.bad_result(F, mark, format!("gave {value}, which is not an fmi2Status")))
    }

    /// `fmi2GetRealStatus` (e.g. `fmi2LastSuccessfulTime`; FMI 2.0 only).
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> Result<f64, CallError> {
        const F: &str = "fmi2GetRealStatus";
        let f = self.f2(F)?.fmi2GetRealStatus;
        let mut value = 0.0;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { f(self.component, kind as c_int, &mut value) };
        self.finish(F, mark, s).map(|_| value)
    }

    /// `fmi2GetIntegerStatus` (FMI 2.0 only).
    pub fn get_integer_status(&mut self, kind: fmi2StatusKind) -> Result<i32, CallError> {
        const F: &str = "fmi2GetIntegerStatus";
        let f = self.f2(F)?.fmi2GetIntegerStatus;
        let mut value = 0;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { f(self.component, kind as c_int, &mut value) };
        self.finish(F, mark, s).map(|_| value)
    }

    /// `fmi2GetBooleanStatus` (e.g. `fmi2Terminated`; FMI 2.0 only).
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> Result<bool, CallError> {
        const F: &str = "fmi2GetBooleanStatus";
        let f = self.f2(F)?.fmi2GetBooleanStatus;
        let mut value = FMI2_FALSE;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { f(self.component, kind as c_int, &mut value) };
        self.finish(F, mark, s).map(|_| value != FMI2_FALSE)
    }

    /// `fmi2GetStringStatus` (e.g. `fmi2PendingStatus`; FMI 2.0 only); NULL gives "".
    pub fn get_string_status(&mut self, kind: fmi2StatusKind) -> Result<String, CallError> {
        const F: &str = "fmi2GetStringStatus";
        let f = self.f2(F)?.fmi2GetStringStatus;
        let mut value: fmi2String = ptr::null();
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { f(self.component, kind as c_int, &mut value) };
        self.finish(F, mark, s)?;
        if value.is_null() {
            return Ok(String::new());
        }
        // SAFETY: a non-NULL result is a NUL-terminated string; copied now.
        Ok(unsafe { CStr::from_ptr(value) }.to_string_lossy().into_owned())
    }

    /// `fmi2GetFMUstate` (`fmi3GetFMUState`) with `*state` as given.
    fn raw_get_state(&self, state: &mut fmi2FMUstate) -> RawStatus {
        match self.api() {
            // SAFETY: live component; `state` is NULL or a live state of this instance.
            Api::Fmi2(f) => unsafe { (f.fmi2GetFMUstate)(self.component, state) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3GetFMUState)(self.component, state) },
        }
    }

    /// `fmi2GetFMUstate` (`fmi3GetFMUState`) into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, CallError> {
        let name = pick!(self, "fmi2GetFMUstate", "fmi3GetFMUState");
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mark = self.env().mark();
        let s = self.raw_get_state(&mut state);
        self.finish(name, mark, s)?;
        if state.is_null() {
            return Err(self.bad_result(name, mark, "gave a NULL state".into()));
        }
        self.states.push(state);
        Ok(FmuState { ptr: state, owner: self.id })
    }

    /// `fmi2GetFMUstate` (`fmi3GetFMUState`) overwriting an existing state of this instance.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2GetFMUstate", "fmi3GetFMUState");
        self.check_owner(name, state)?;
        let mut p = state.ptr;
        let mark = self.env().mark();
        // The FMU made `p` and has not freed it; it overwrites it.
        let s = self.raw_get_state(&mut p);
        let ok = self.finish(name, mark, s)?;
        if p.is_null() {
            return Err(self.bad_result(name, mark, "gave a NULL state".into()));
        }
        if p != state.ptr {
            if let Some(slot) = self.states.iter_mut().find(|s| **s == state.ptr) {
                *slot = p;
            }
            state.ptr = p;
        }
        Ok(ok)
    }

    /// `fmi2SetFMUstate` (`fmi3SetFMUState`): restores a state of this instance.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2SetFMUstate", "fmi3SetFMUState");
        self.check_owner(name, state)?;
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; the state is this instance's and not freed.
            Api::Fmi2(f) => unsafe { (f.fmi2SetFMUstate)(self.component, state.ptr) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3SetFMUState)(self.component, state.ptr) },
        };
        self.finish(name, mark, s)
    }

    /// `fmi2FreeFMUstate` (`fmi3FreeFMUState`).
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Fmi2Ok, CallError> {
        let name = pick!(self, "fmi2FreeFMUstate", "fmi3FreeFMUState");
        self.check_owner(name, &state)?;
        if let Some(i) = self.states.iter().position(|s| *s == state.ptr) {
            self.states.swap_remove(i);
        }
        let mut p = state.ptr;
        let mark = self.env().mark();
        // The state is this instance's, removed from the outstanding list so it
        // is freed exactly once.
        let s = free_state(self.api(), self.component, &mut p);
        self.finish(name, mark, s)
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate` (or their FMI 3.0 twins).
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, CallError> {
        let size_name = pick!(self, "fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize");
        let name = pick!(self, "fmi2SerializeFMUstate", "fmi3SerializeFMUState");
        self.check_owner(size_name, state)?;
        let mut size = 0usize;
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; own, live state; `size` is a valid out-parameter.
            Api::Fmi2(f) => unsafe { (f.fmi2SerializedFMUstateSize)(self.component, state.ptr, &mut size) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3SerializedFMUStateSize)(self.component, state.ptr, &mut size) },
        };
        self.finish(size_name, mark, s)?;
        let mut bytes = Vec::new();
        if bytes.try_reserve_exact(size).is_err() {
            return Err(self.bad_result(size_name, mark, format!("gave {size} bytes, more than can be allocated")));
        }
        bytes.resize(size, 0u8);
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; own, live state; `bytes` holds `size` bytes.
            Api::Fmi2(f) => unsafe {
                (f.fmi2SerializeFMUstate)(self.component, state.ptr, bytes.as_mut_ptr().cast::<fmi2Byte>(), size)
            },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3SerializeFMUState)(self.component, state.ptr, bytes.as_mut_ptr(), size) },
        };
        self.finish(name, mark, s)?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` (`fmi3DeserializeFMUState`) into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, CallError> {
        let name = pick!(self, "fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState");
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mark = self.env().mark();
        let s = match self.api() {
            // SAFETY: live component; `bytes` holds `bytes.len()` bytes; `state`
            // is NULL, asking for a new state.
            Api::Fmi2(f) => unsafe {
                (f.fmi2DeSerializeFMUstate)(self.component, bytes.as_ptr().cast::<fmi2Byte>(), bytes.len(), &mut state)
            },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe {
                (f.fmi3DeserializeFMUState)(self.component, bytes.as_ptr(), bytes.len(), &mut state)
            },
        };
        self.finish(name, mark, s)?;
        if state.is_null() {
            return Err(self.bad_result(name, mark, "gave a NULL state".into()));
        }
        self.states.push(state);
        Ok(FmuState { ptr: state, owner: self.id })
    }

    /// The value reference of `name`, if it is of a type `accepts`.
    fn lookup(
        &self,
        function: &'static str,
        name: &str,
        wanted: &str,
        accepts: fn(&VarKind) -> bool,
    ) -> Result<u32, CallError> {
        let v = self.inner.description.variable(name).map_err(|e| CallError::refused(function, e.to_string()))?;
        if accepts(&v.kind) {
            Ok(v.value_reference)
        } else {
            Err(CallError::refused(function, format!("variable '{name}' is {}, not {wanted}", v.kind.type_name())))
        }
    }

    /// Reads one Real variable by name.
    pub fn get_real_by_name(&mut self, name: &str) -> Result<f64, CallError> {
        let vr = self.lookup(pick!(self, "fmi2GetReal", "fmi3GetFloat64"), name, "Real", |k| {
            matches!(k, VarKind::Real { .. })
        })?;
        let mut v = [0.0];
        self.get_real(&[vr], &mut v)?;
        Ok(v[0])
    }

    /// Sets one Real variable by name.
    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup(pick!(self, "fmi2SetReal", "fmi3SetFloat64"), name, "Real", |k| {
            matches!(k, VarKind::Real { .. })
        })?;
        self.set_real(&[vr], &[value])
    }

    /// Reads one Integer or Enumeration variable by name.
    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32, CallError> {
        let vr = self.lookup(pick!(self, "fmi2GetInteger", "fmi3GetInt32"), name, "Integer", is_integer)?;
        let mut v = [0];
        self.get_integer(&[vr], &mut v)?;
        Ok(v[0])
    }

    /// Sets one Integer or Enumeration variable by name.
    pub fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup(pick!(self, "fmi2SetInteger", "fmi3SetInt32"), name, "Integer", is_integer)?;
        self.set_integer(&[vr], &[value])
    }

    /// Reads one Boolean variable by name.
    pub fn get_boolean_by_name(&mut self, name: &str) -> Result<bool, CallError> {
        let vr = self.lookup(pick!(self, "fmi2GetBoolean", "fmi3GetBoolean"), name, "Boolean", |k| {
            matches!(k, VarKind::Boolean { .. })
        })?;
        let mut v = [false];
        self.get_boolean(&[vr], &mut v)?;
        Ok(v[0])
    }

    /// Sets one Boolean variable by name.
    pub fn set_boolean_by_name(&mut self, name: &str, value: bool) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup(pick!(self, "fmi2SetBoolean", "fmi3SetBoolean"), name, "Boolean", |k| {
            matches!(k, VarKind::Boolean { .. })
        })?;
        self.set_boolean(&[vr], &[value])
    }

    /// Reads one String variable by name.
    pub fn get_string_by_name(&mut self, name: &str) -> Result<String, CallError> {
        let vr = self.lookup(pick!(self, "fmi2GetString", "fmi3GetString"), name, "String", |k| {
            matches!(k, VarKind::String { .. })
        })?;
        let mut v = self.get_string(&[vr])?;
        Ok(v.pop().unwrap_or_default())
    }

    /// Sets one String variable by name.
    pub fn set_string_by_name(&mut self, name: &str, value: &str) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup(pick!(self, "fmi2SetString", "fmi3SetString"), name, "String", |k| {
            matches!(k, VarKind::String { .. })
        })?;
        self.set_string(&[vr], &[value])
    }
}

fn is_integer(k: &VarKind) -> bool {
    matches!(k, VarKind::Integer { .. } | VarKind::Enumeration { .. })
}

/// `fmi2FreeFMUstate` (`fmi3FreeFMUState`) of `state`, which the caller
/// frees exactly once.
fn free_state(api: &Api, component: fmi2Component, state: &mut fmi2FMUstate) -> RawStatus {
    match api {
        // SAFETY: per the caller, a live component and its not yet freed state.
        Api::Fmi2(f) => unsafe { (f.fmi2FreeFMUstate)(component, state) },
        // SAFETY: as above.
        Api::Fmi3(f) => unsafe { (f.fmi3FreeFMUState)(component, state) },
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        for mut state in std::mem::take(&mut self.states) {
            // Live component; each outstanding state is freed once here.
            free_state(&self.inner.api, self.component, &mut state);
        }
        match &self.inner.api {
            // SAFETY: the component is live and freed exactly once, here.
            Api::Fmi2(f) => unsafe { (f.fmi2FreeInstance)(self.component) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.fmi3FreeInstance)(self.component) },
        }
        // SAFETY: the instance is freed, so the FMU no longer uses `env`.
        unsafe { Env::free(self.env) };
        self.inner.live_instances.fetch_sub(1, Ordering::AcqRel);
    }
}
