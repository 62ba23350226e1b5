//! A Co-Simulation instance and its safe wrappers around the FMI functions.

use std::ffi::{CStr, CString, c_int};
use std::ptr::{self, NonNull};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::{CallError, Fmi2Ok, ImportError};
use super::functions::{Functions, RawStatus};
use super::logger::{Env, LogMessage};
use super::{Fmu, Inner, ModelDescription, VarKind};
use crate::types::{
    FMI2_FALSE, FMI2_TRUE, fmi2Boolean, fmi2Byte, fmi2Component, fmi2FMUstate, fmi2Status, fmi2StatusKind, fmi2String,
    fmi2Type,
};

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
        let component = unsafe {
            (inner.functions.fmi2Instantiate)(
                env_ref.instance_name.as_ptr(),
                fmi2Type::fmi2CoSimulation as c_int,
                inner.guid_c.as_ptr(),
                inner.resource_uri_c.as_ptr(),
                &env_ref.callbacks,
                FMI2_FALSE,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        if component.is_null() {
            let messages = env_ref.texts_since(mark);
            // SAFETY: no instance was created, so the FMU holds no use of `env`.
            unsafe { Env::free(env) };
            release(&inner);
            return Err(ImportError::Instantiate { model, instance: instance_name.to_owned(), messages });
        }
        Ok(Self { component, env, inner, id: NEXT_ID.fetch_add(1, Ordering::Relaxed), states: Vec::new() })
    }

    #[inline]
    fn env(&self) -> &Env {
        // SAFETY: `env` is live until `drop`, and only shared references exist.
        unsafe { self.env.as_ref() }
    }

    #[inline]
    fn f(&self) -> &Functions {
        &self.inner.functions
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
    fn failure(&self, function: &'static str, mark: u64, status: RawStatus) -> CallError {
        let mut messages = self.env().texts_since(mark);
        let status = fmi2Status::from_raw(status).unwrap_or_else(|| {
            messages.push(format!("{function} returned {status}, which is not an fmi2Status"));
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

    /// Runs a call that takes only the component.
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

    /// The FMU's functions.
    pub fn functions(&self) -> &Functions {
        self.f()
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

    /// `fmi2SetDebugLogging`: logging on or off, for `categories` (all if empty).
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetDebugLogging";
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<Result<_, _>>()
            .map_err(|_| CallError::refused(F, "a category contains a NUL byte".into()))?;
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.env().mark();
        // SAFETY: live component; `ptrs` holds `ptrs.len()` NUL-terminated strings.
        let s = unsafe {
            (self.f().fmi2SetDebugLogging)(
                self.component,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
                ptrs.len(),
                ptrs.as_ptr(),
            )
        };
        self.finish(F, mark, s)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Fmi2Ok, CallError> {
        let mark = self.env().mark();
        let flag = |o: Option<f64>| if o.is_some() { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: live component; plain values.
        let s = unsafe {
            (self.f().fmi2SetupExperiment)(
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

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<Fmi2Ok, CallError> {
        let f = self.f().fmi2EnterInitializationMode;
        self.simple("fmi2EnterInitializationMode", f)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Fmi2Ok, CallError> {
        let f = self.f().fmi2ExitInitializationMode;
        self.simple("fmi2ExitInitializationMode", f)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<Fmi2Ok, CallError> {
        let f = self.f().fmi2Terminate;
        self.simple("fmi2Terminate", f)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<Fmi2Ok, CallError> {
        let f = self.f().fmi2Reset;
        self.simple("fmi2Reset", f)
    }

    /// `fmi2CancelStep`.
    pub fn cancel_step(&mut self) -> Result<Fmi2Ok, CallError> {
        let f = self.f().fmi2CancelStep;
        self.simple("fmi2CancelStep", f)
    }

    /// `fmi2DoStep` from `current_communication_point` over `step_size`.
    #[inline]
    pub fn do_step(
        &mut self,
        current_communication_point: f64,
        step_size: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<Fmi2Ok, CallError> {
        let mark = self.env().mark();
        // SAFETY: live component; plain values.
        let s = unsafe {
            (self.f().fmi2DoStep)(
                self.component,
                current_communication_point,
                step_size,
                if no_set_fmu_state_prior_to_current_point { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        self.finish("fmi2DoStep", mark, s)
    }

    /// `fmi2GetReal`: `values[i]` receives the variable `vr[i]`.
    #[inline]
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2GetReal";
        same_len(F, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
        let s = unsafe { (self.f().fmi2GetReal)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        self.finish(F, mark, s)
    }

    /// `fmi2SetReal`: sets the variable `vr[i]` to `values[i]`.
    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetReal";
        same_len(F, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
        let s = unsafe { (self.f().fmi2SetReal)(self.component, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.finish(F, mark, s)
    }

    /// `fmi2GetInteger` (also for Enumeration variables).
    #[inline]
    pub fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2GetInteger";
        same_len(F, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
        let s = unsafe { (self.f().fmi2GetInteger)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        self.finish(F, mark, s)
    }

    /// `fmi2SetInteger` (also for Enumeration variables).
    #[inline]
    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetInteger";
        same_len(F, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `values` both hold `vr.len()` elements.
        let s = unsafe { (self.f().fmi2SetInteger)(self.component, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.finish(F, mark, s)
    }

    /// `fmi2GetBoolean`; allocates only for more than 32 values.
    pub fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2GetBoolean";
        same_len(F, "values", vr.len(), values.len())?;
        let mut stack = [FMI2_FALSE; SMALL];
        let mut heap = Vec::new();
        let buf: &mut [fmi2Boolean] = if vr.len() <= SMALL {
            &mut stack[..vr.len()]
        } else {
            heap.resize(vr.len(), FMI2_FALSE);
            &mut heap
        };
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `buf` both hold `vr.len()` elements.
        let s = unsafe { (self.f().fmi2GetBoolean)(self.component, vr.as_ptr(), vr.len(), buf.as_mut_ptr()) };
        let ok = self.finish(F, mark, s)?;
        for (v, b) in values.iter_mut().zip(buf.iter()) {
            *v = *b != FMI2_FALSE;
        }
        Ok(ok)
    }

    /// `fmi2SetBoolean`; allocates only for more than 32 values.
    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetBoolean";
        same_len(F, "values", vr.len(), values.len())?;
        let mut stack = [FMI2_FALSE; SMALL];
        let mut heap = Vec::new();
        let buf: &mut [fmi2Boolean] = if vr.len() <= SMALL {
            &mut stack[..vr.len()]
        } else {
            heap.resize(vr.len(), FMI2_FALSE);
            &mut heap
        };
        for (b, v) in buf.iter_mut().zip(values) {
            *b = if *v { FMI2_TRUE } else { FMI2_FALSE };
        }
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `buf` both hold `vr.len()` elements.
        let s = unsafe { (self.f().fmi2SetBoolean)(self.component, vr.as_ptr(), vr.len(), buf.as_ptr()) };
        self.finish(F, mark, s)
    }

    /// `fmi2GetString`: the strings are copied before the next call.
    pub fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>, CallError> {
        const F: &str = "fmi2GetString";
        let mut ptrs: Vec<fmi2String> = vec![ptr::null(); vr.len()];
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `ptrs` both hold `vr.len()` elements.
        let s = unsafe { (self.f().fmi2GetString)(self.component, vr.as_ptr(), vr.len(), ptrs.as_mut_ptr()) };
        self.finish(F, mark, s)?;
        let mut out = Vec::with_capacity(vr.len());
        for (p, r) in ptrs.iter().zip(vr) {
            if p.is_null() {
                return Err(self.bad_result(F, mark, format!("gave NULL for value reference {r}")));
            }
            // SAFETY: a non-NULL result is a NUL-terminated string, valid until
            // the next call into the instance; it is copied now.
            out.push(unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned());
        }
        Ok(out)
    }

    /// `fmi2SetString`.
    pub fn set_string(&mut self, vr: &[u32], values: &[&str]) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetString";
        same_len(F, "values", vr.len(), values.len())?;
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<Result<_, _>>()
            .map_err(|_| CallError::refused(F, "a value contains a NUL byte".into()))?;
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.env().mark();
        // SAFETY: live component; `vr` and `ptrs` both hold `vr.len()` elements,
        // each a NUL-terminated string alive during the call.
        let s = unsafe { (self.f().fmi2SetString)(self.component, vr.as_ptr(), vr.len(), ptrs.as_ptr()) };
        self.finish(F, mark, s)
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown` = ∂unknown/∂known · `dv_known`.
    pub fn get_directional_derivative(
        &mut self,
        unknown: &[u32],
        known: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2GetDirectionalDerivative";
        same_len(F, "seed values (dvKnown)", known.len(), dv_known.len())?;
        same_len(F, "result values (dvUnknown)", unknown.len(), dv_unknown.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; each array holds the length passed with it.
        let s = unsafe {
            (self.f().fmi2GetDirectionalDerivative)(
                self.component,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                dv_known.as_ptr(),
                dv_unknown.as_mut_ptr(),
            )
        };
        self.finish(F, mark, s)
    }

    /// `fmi2SetRealInputDerivatives`.
    pub fn set_real_input_derivatives(
        &mut self,
        vr: &[u32],
        order: &[i32],
        values: &[f64],
    ) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetRealInputDerivatives";
        same_len(F, "orders", vr.len(), order.len())?;
        same_len(F, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; all three arrays hold `vr.len()` elements.
        let s = unsafe {
            (self.f().fmi2SetRealInputDerivatives)(
                self.component,
                vr.as_ptr(),
                vr.len(),
                order.as_ptr(),
                values.as_ptr(),
            )
        };
        self.finish(F, mark, s)
    }

    /// `fmi2GetRealOutputDerivatives`.
    pub fn get_real_output_derivatives(
        &mut self,
        vr: &[u32],
        order: &[i32],
        values: &mut [f64],
    ) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2GetRealOutputDerivatives";
        same_len(F, "orders", vr.len(), order.len())?;
        same_len(F, "values", vr.len(), values.len())?;
        let mark = self.env().mark();
        // SAFETY: live component; all three arrays hold `vr.len()` elements.
        let s = unsafe {
            (self.f().fmi2GetRealOutputDerivatives)(
                self.component,
                vr.as_ptr(),
                vr.len(),
                order.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        self.finish(F, mark, s)
    }

    /// `fmi2GetStatus`.
    pub fn get_status(&mut self, kind: fmi2StatusKind) -> Result<fmi2Status, CallError> {
        const F: &str = "fmi2GetStatus";
        let mut value: RawStatus = 0;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { (self.f().fmi2GetStatus)(self.component, kind as c_int, &mut value) };
        self.finish(F, mark, s)?;
        fmi2Status::from_raw(value)
            .ok_or_else(|| self.bad_result(F, mark, format!("gave {value}, which is not an fmi2Status")))
    }

    /// `fmi2GetRealStatus` (e.g. `fmi2LastSuccessfulTime`).
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> Result<f64, CallError> {
        let mut value = 0.0;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { (self.f().fmi2GetRealStatus)(self.component, kind as c_int, &mut value) };
        self.finish("fmi2GetRealStatus", mark, s).map(|_| value)
    }

    /// `fmi2GetIntegerStatus`.
    pub fn get_integer_status(&mut self, kind: fmi2StatusKind) -> Result<i32, CallError> {
        let mut value = 0;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { (self.f().fmi2GetIntegerStatus)(self.component, kind as c_int, &mut value) };
        self.finish("fmi2GetIntegerStatus", mark, s).map(|_| value)
    }

    /// `fmi2GetBooleanStatus` (e.g. `fmi2Terminated`).
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> Result<bool, CallError> {
        let mut value = FMI2_FALSE;
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { (self.f().fmi2GetBooleanStatus)(self.component, kind as c_int, &mut value) };
        self.finish("fmi2GetBooleanStatus", mark, s).map(|_| value != FMI2_FALSE)
    }

    /// `fmi2GetStringStatus` (e.g. `fmi2PendingStatus`); NULL gives "".
    pub fn get_string_status(&mut self, kind: fmi2StatusKind) -> Result<String, CallError> {
        let mut value: fmi2String = ptr::null();
        let mark = self.env().mark();
        // SAFETY: live component; `value` is a valid out-parameter.
        let s = unsafe { (self.f().fmi2GetStringStatus)(self.component, kind as c_int, &mut value) };
        self.finish("fmi2GetStringStatus", mark, s)?;
        if value.is_null() {
            return Ok(String::new());
        }
        // SAFETY: a non-NULL result is a NUL-terminated string; copied now.
        Ok(unsafe { CStr::from_ptr(value) }.to_string_lossy().into_owned())
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, CallError> {
        const F: &str = "fmi2GetFMUstate";
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mark = self.env().mark();
        // SAFETY: live component; `state` is NULL, asking the FMU for a new one.
        let s = unsafe { (self.f().fmi2GetFMUstate)(self.component, &mut state) };
        self.finish(F, mark, s)?;
        if state.is_null() {
            return Err(self.bad_result(F, mark, "gave a NULL state".into()));
        }
        self.states.push(state);
        Ok(FmuState { ptr: state, owner: self.id })
    }

    /// `fmi2GetFMUstate` overwriting an existing state of this instance.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2GetFMUstate";
        self.check_owner(F, state)?;
        let mut p = state.ptr;
        let mark = self.env().mark();
        // SAFETY: live component; `p` is a state this instance's FMU made and
        // has not freed, which it overwrites.
        let s = unsafe { (self.f().fmi2GetFMUstate)(self.component, &mut p) };
        let ok = self.finish(F, mark, s)?;
        if p.is_null() {
            return Err(self.bad_result(F, mark, "gave a NULL state".into()));
        }
        if p != state.ptr {
            if let Some(slot) = self.states.iter_mut().find(|s| **s == state.ptr) {
                *slot = p;
            }
            state.ptr = p;
        }
        Ok(ok)
    }

    /// `fmi2SetFMUstate`: restores a state of this instance.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2SetFMUstate";
        self.check_owner(F, state)?;
        let mark = self.env().mark();
        // SAFETY: live component; the state is this instance's and not freed.
        let s = unsafe { (self.f().fmi2SetFMUstate)(self.component, state.ptr) };
        self.finish(F, mark, s)
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Fmi2Ok, CallError> {
        const F: &str = "fmi2FreeFMUstate";
        self.check_owner(F, &state)?;
        if let Some(i) = self.states.iter().position(|s| *s == state.ptr) {
            self.states.swap_remove(i);
        }
        let mut p = state.ptr;
        let mark = self.env().mark();
        // SAFETY: live component; the state is this instance's, removed from the
        // outstanding list so it is freed exactly once.
        let s = unsafe { (self.f().fmi2FreeFMUstate)(self.component, &mut p) };
        self.finish(F, mark, s)
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, CallError> {
        const SIZE: &str = "fmi2SerializedFMUstateSize";
        const F: &str = "fmi2SerializeFMUstate";
        self.check_owner(SIZE, state)?;
        let mut size = 0usize;
        let mark = self.env().mark();
        // SAFETY: live component; own, live state; `size` is a valid out-parameter.
        let s = unsafe { (self.f().fmi2SerializedFMUstateSize)(self.component, state.ptr, &mut size) };
        self.finish(SIZE, mark, s)?;
        let mut bytes = Vec::new();
        if bytes.try_reserve_exact(size).is_err() {
            return Err(self.bad_result(SIZE, mark, format!("gave {size} bytes, more than can be allocated")));
        }
        bytes.resize(size, 0u8);
        let mark = self.env().mark();
        // SAFETY: live component; own, live state; `bytes` holds `size` bytes.
        let s = unsafe {
            (self.f().fmi2SerializeFMUstate)(self.component, state.ptr, bytes.as_mut_ptr().cast::<fmi2Byte>(), size)
        };
        self.finish(F, mark, s)?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, CallError> {
        const F: &str = "fmi2DeSerializeFMUstate";
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mark = self.env().mark();
        // SAFETY: live component; `bytes` holds `bytes.len()` bytes; `state` is
        // NULL, asking for a new state.
        let s = unsafe {
            (self.f().fmi2DeSerializeFMUstate)(
                self.component,
                bytes.as_ptr().cast::<fmi2Byte>(),
                bytes.len(),
                &mut state,
            )
        };
        self.finish(F, mark, s)?;
        if state.is_null() {
            return Err(self.bad_result(F, mark, "gave a NULL state".into()));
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
        let vr = self.lookup("fmi2GetReal", name, "Real", |k| matches!(k, VarKind::Real { .. }))?;
        let mut v = [0.0];
        self.get_real(&[vr], &mut v)?;
        Ok(v[0])
    }

    /// Sets one Real variable by name.
    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup("fmi2SetReal", name, "Real", |k| matches!(k, VarKind::Real { .. }))?;
        self.set_real(&[vr], &[value])
    }

    /// Reads one Integer or Enumeration variable by name.
    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32, CallError> {
        let vr = self.lookup("fmi2GetInteger", name, "Integer", is_integer)?;
        let mut v = [0];
        self.get_integer(&[vr], &mut v)?;
        Ok(v[0])
    }

    /// Sets one Integer or Enumeration variable by name.
    pub fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup("fmi2SetInteger", name, "Integer", is_integer)?;
        self.set_integer(&[vr], &[value])
    }

    /// Reads one Boolean variable by name.
    pub fn get_boolean_by_name(&mut self, name: &str) -> Result<bool, CallError> {
        let vr = self.lookup("fmi2GetBoolean", name, "Boolean", |k| matches!(k, VarKind::Boolean { .. }))?;
        let mut v = [false];
        self.get_boolean(&[vr], &mut v)?;
        Ok(v[0])
    }

    /// Sets one Boolean variable by name.
    pub fn set_boolean_by_name(&mut self, name: &str, value: bool) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup("fmi2SetBoolean", name, "Boolean", |k| matches!(k, VarKind::Boolean { .. }))?;
        self.set_boolean(&[vr], &[value])
    }

    /// Reads one String variable by name.
    pub fn get_string_by_name(&mut self, name: &str) -> Result<String, CallError> {
        let vr = self.lookup("fmi2GetString", name, "String", |k| matches!(k, VarKind::String { .. }))?;
        let mut v = self.get_string(&[vr])?;
        Ok(v.pop().unwrap_or_default())
    }

    /// Sets one String variable by name.
    pub fn set_string_by_name(&mut self, name: &str, value: &str) -> Result<Fmi2Ok, CallError> {
        let vr = self.lookup("fmi2SetString", name, "String", |k| matches!(k, VarKind::String { .. }))?;
        self.set_string(&[vr], &[value])
    }
}

fn is_integer(k: &VarKind) -> bool {
    matches!(k, VarKind::Integer { .. } | VarKind::Enumeration { .. })
}

impl Drop for Instance {
    fn drop(&mut self) {
        let f = *self.f();
        for mut state in self.states.drain(..) {
            // SAFETY: live component; each outstanding state is freed once here.
            unsafe { (f.fmi2FreeFMUstate)(self.component, &mut state) };
        }
        // SAFETY: the component is live and freed exactly once, here.
        unsafe { (f.fmi2FreeInstance)(self.component) };
        // SAFETY: the instance is freed, so the FMU no longer uses `env`.
        unsafe { Env::free(self.env) };
        self.inner.live_instances.fetch_sub(1, Ordering::AcqRel);
    }
}
