//! The FMI 3.0 Co-Simulation face of the same export layer: what FMI 3.0 has
//! and 2.0 has not (instantiation with a log callback and an instantiation
//! token, `fmi3EnterInitializationMode` with the experiment, `fmi3DoStep`'s
//! out-arguments, the variable dependencies, the counted typed get/set) and
//! the one place that says what these FMUs refuse ([`Unsupported`]).
//! Everything else — the instance, the guard (`call`), the value checks, the
//! logging and the FMU states — is the FMI 2.0 code, called under the fmi3
//! function names; `call` accepts an `fmi3*` function only on an instance
//! made by `fmi3InstantiateCoSimulation` (its own tag), and the other way round.
//!
//! The status values 0–4 are the same in both versions, so the layer's
//! `fmi2Status` crosses as `fmi3Status` unchanged.

use std::ffi::CString;
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::args::{c_str, slice, slice_mut};
use super::instance::{DOUBLE_FREE3, Instance, Version, call, call_gated, free_tagged, tag3_of};
use super::lifecycle::set_experiment;
use super::logging::Category;
use super::phase::{ANY_BUT_FATAL, INSTANTIATED, Phase, READABLE, STEP, WRITABLE};
use super::registry;
use super::values::{CBool3, get_values, set_values};
use crate::model::{BaseType, Causality, Initial, Model, Variable};
use crate::types::fmi2Status;
use crate::types3::*;

/// `fmi3GetVersion`.
pub fn get_version() -> fmi3String {
    VERSION3.as_ptr()
}

/// The FMI 3.0 name of a base type.
fn type_name(b: BaseType) -> &'static str {
    match b {
        BaseType::Real => "Float64",
        BaseType::Integer => "Int32",
        BaseType::Boolean => "Boolean",
        BaseType::String => "String",
    }
}

/// Logs through an FMI 3.0 callback when there is no instance (yet).
fn log_without_instance(log: fmi3LogMessageCallback, env: fmi3InstanceEnvironment, message: &str) {
    let Some(log) = log else { return };
    let Ok(text) = CString::new(message.replace('\0', " ")) else { return };
    // SAFETY: the importer's callback, called with two NUL-terminated strings
    // that outlive the call.
    unsafe { log(env, fmi3Status::fmi3Error as fmi3StatusC, c"logStatusError".as_ptr(), text.as_ptr()) };
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`:
/// these FMUs are Co-Simulation only, so both return NULL with a logged reason.
pub fn instantiate_refused<M: Model>(
    function: &str,
    interface: &str,
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let msg = format!(
            "{function}: {} does not support {interface}; it is an FMI 3.0 Co-Simulation FMU only \
             (use fmi3InstantiateCoSimulation)",
            M::INFO.model_identifier
        );
        log_without_instance(log, env, &msg);
    }));
    std::ptr::null_mut()
}

/// `fmi3InstantiateCoSimulation`: the instantiation token must be this
/// binary's; Event Mode, early return and intermediate variables are refused
/// (hasEventMode, canReturnEarlyAfterIntermediateUpdate and
/// providesIntermediateUpdate are false); `resourcePath` may be NULL (these
/// FMUs need no resources).
///
/// # Safety
/// Pointer arguments must be NULL or valid for the duration of the call.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required: *const fmi3ValueReference,
    n_required: usize,
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a non-NULL name is NUL-terminated by the caller's contract.
        let name_ok = unsafe { c_str(instance_name, "instanceName") };
        let inst = Instance::<M>::fresh(Version::Fmi3(log), name_ok.as_deref().ok(), env, logging_on != FMI3_FALSE);
        let refuse = |inst: &Instance<M>, msg: String| {
            inst.log(fmi2Status::fmi2Error, Category::Error, || format!("fmi3InstantiateCoSimulation: {msg}"));
            std::ptr::null_mut()
        };
        if let Err(e) = name_ok {
            return refuse(&inst, e);
        }
        // SAFETY: a non-NULL token is NUL-terminated by the caller's contract.
        match unsafe { c_str(token, "instantiationToken") } {
            Err(e) => return refuse(&inst, e),
            Ok(t) if t != inst.guid => {
                let msg = format!(
                    "instantiationToken '{t}' does not match this binary's '{}': the modelDescription.xml belongs to another build",
                    inst.guid
                );
                return refuse(&inst, msg);
            }
            Ok(_) => {}
        }
        if event_mode_used != FMI3_FALSE {
            return refuse(&inst, "eventModeUsed = true, but this FMU has no Event Mode (hasEventMode = false)".into());
        }
        if early_return_allowed != FMI3_FALSE {
            return refuse(
                &inst,
                "earlyReturnAllowed = true, but this FMU never returns early \
                 (canReturnEarlyAfterIntermediateUpdate = false)"
                    .into(),
            );
        }
        if n_required > 0 {
            return refuse(
                &inst,
                format!(
                    "{n_required} required intermediate variables were named, but this FMU provides no \
                     intermediate update (providesIntermediateUpdate = false)"
                ),
            );
        }
        if !resource_path.is_null() {
            // SAFETY: non-NULL and NUL-terminated by the caller's contract.
            match unsafe { c_str(resource_path, "resourcePath") } {
                Ok(p) => inst.trace(|| format!("resources at {p}")),
                Err(e) => inst.log(fmi2Status::fmi2Warning, Category::Warning, || {
                    format!("fmi3InstantiateCoSimulation: {e}; this FMU needs no resources, continuing")
                }),
            }
        }
        inst.trace(|| format!("fmi3InstantiateCoSimulation: {} instantiated", M::INFO.model_identifier));
        let c = Box::into_raw(Box::new(inst));
        registry::register(c as usize, tag3_of::<M>());
        c as fmi3Instance
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi3FreeInstance` (the guarantees of `fmi2FreeInstance`, see `registry.rs`).
///
/// # Safety
/// `c` must be NULL or an instance of this FMU; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    // SAFETY: forwarded contract.
    unsafe { free_tagged::<M>(c, tag3_of::<M>(), "fmi3FreeInstance", DOUBLE_FREE3) }
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// `c` must be NULL or a live instance of this model; `categories` must hold `n` strings when non-NULL.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    let status =
        unsafe { super::logging::set_debug_logging_as::<M>(c, "fmi3SetDebugLogging", on != FMI3_FALSE, n, categories) };
    status as fmi3StatusC
}

/// `fmi3EnterInitializationMode`: the experiment of FMI 2.0's
/// `fmi2SetupExperiment` and the entry into Initialization Mode in one call.
/// A defined tolerance must be finite and > 0 (it is otherwise unused: the
/// models integrate with their own fixed step).
///
/// # Safety
/// `c` must be NULL or a live instance of this model.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3StatusC {
    let body = |this: &mut Instance<M>| {
        let stop = (stop_time_defined != FMI3_FALSE).then_some(stop_time);
        this.trace(|| format!("fmi3EnterInitializationMode(startTime={start_time}, stopTime={stop:?})"));
        if tolerance_defined != FMI3_FALSE && !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(format!("tolerance {tolerance} must be finite and > 0"));
        }
        set_experiment(this, start_time, stop)?;
        this.set_phase(Phase::InitializationMode);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi3EnterInitializationMode", INSTANTIATED, body) as fmi3StatusC }
}

/// `fmi3ExitInitializationMode`: into Step Mode (there is no Event Mode).
///
/// # Safety
/// `c` must be NULL or a live instance of this model.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    unsafe { super::lifecycle::exit_initialization_mode_as::<M>(c, "fmi3ExitInitializationMode") as fmi3StatusC }
}

/// `fmi3Terminate`.
///
/// # Safety
/// `c` must be NULL or a live instance of this model.
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    unsafe { super::lifecycle::terminate_as::<M>(c, "fmi3Terminate") as fmi3StatusC }
}

/// `fmi3Reset`.
///
/// # Safety
/// `c` must be NULL or a live instance of this model.
pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    unsafe { super::lifecycle::reset_as::<M>(c, "fmi3Reset") as fmi3StatusC }
}

/// `fmi3GetFloat64` (FMI 2.0's Real variables).
///
/// # Safety
/// `c` must be NULL or a live instance of this model; arrays must hold their counts when non-NULL.
// Inlined into the exported symbol: one call layer less on the hot path
// (FMI 3.0 runs 1 % faster over four code layouts, FMI 2.0 unchanged).
#[inline(always)]
pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    v: *mut fmi3Float64,
    nv: usize,
) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    unsafe { get_values::<M, f64>(c, "fmi3GetFloat64", vr, nvr, v, Some(nv)) as fmi3StatusC }
}

/// `fmi3GetInt32` (FMI 2.0's Integer variables).
///
/// # Safety
/// As for [`get_float64`].
pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    v: *mut fmi3Int32,
    nv: usize,
) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    unsafe { get_values::<M, i32>(c, "fmi3GetInt32", vr, nvr, v, Some(nv)) as fmi3StatusC }
}

/// `fmi3GetBoolean`.
///
/// # Safety
/// As for [`get_float64`].
pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    v: *mut fmi3Boolean,
    nv: usize,
) -> fmi3StatusC {
    // SAFETY: forwarded contract; CBool3 is repr(transparent) over the byte.
    unsafe { get_values::<M, CBool3>(c, "fmi3GetBoolean", vr, nvr, v as *mut CBool3, Some(nv)) as fmi3StatusC }
}

/// `fmi3SetFloat64`.
///
/// # Safety
/// As for [`get_float64`].
// Inlined as `get_float64` is.
#[inline(always)]
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    v: *const fmi3Float64,
    nv: usize,
) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    unsafe { set_values::<M, f64>(c, "fmi3SetFloat64", vr, nvr, v, Some(nv)) as fmi3StatusC }
}

/// `fmi3SetInt32`.
///
/// # Safety
/// As for [`get_float64`].
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    v: *const fmi3Int32,
    nv: usize,
) -> fmi3StatusC {
    // SAFETY: forwarded contract.
    unsafe { set_values::<M, i32>(c, "fmi3SetInt32", vr, nvr, v, Some(nv)) as fmi3StatusC }
}

/// `fmi3SetBoolean`.
///
/// # Safety
/// As for [`get_float64`].
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    v: *const fmi3Boolean,
    nv: usize,
) -> fmi3StatusC {
    // SAFETY: forwarded contract; CBool3 is repr(transparent) over the byte.
    unsafe { set_values::<M, CBool3>(c, "fmi3SetBoolean", vr, nvr, v as *const CBool3, Some(nv)) as fmi3StatusC }
}

/// The typed get/set of a type these FMUs declare no variable of (Float32,
/// Int8 … UInt64 but Int32, String, Binary, Clock): an empty call is OK,
/// any value reference is refused with a message naming what it is.
///
/// # Safety
/// `c` must be NULL or a live instance of this model; `vr` must hold `nvr` elements when non-NULL.
pub unsafe fn no_such_variables<M: Model>(
    c: fmi3Instance,
    function: &'static str,
    type_name3: &'static str,
    writing: bool,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3StatusC {
    let body = |_: &mut Instance<M>| {
        // SAFETY: an array of nvr elements by contract.
        let vrs = unsafe { slice(vr, nvr, "the value reference array")? };
        match vrs.first() {
            None => Ok(fmi2Status::fmi2OK),
            Some(&r) => Err(match M::INFO.any_variable(r) {
                Some(v) => format!(
                    "value reference {r} is '{}' of type {}, not a {type_name3} variable",
                    v.name,
                    type_name(v.base_type())
                ),
                None => format!("unknown {type_name3} value reference {r} (this FMU has no {type_name3} variables)"),
            }),
        }
    };
    let allowed = if writing { WRITABLE } else { READABLE };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, allowed, body) as fmi3StatusC }
}

/// The variables `var` depends on in `phase`, sorted by value reference as
/// the modelDescription lists them: an output's `<Output>` dependencies,
/// in Initialization Mode those of its `<InitialUnknown>` (no list: every
/// input and parameter).
fn dependencies_of<M: Model>(var: &Variable, phase: Phase) -> Result<Vec<u32>, String> {
    let initial = phase == Phase::InitializationMode
        && matches!(var.effective_initial(), Some(Initial::Calculated | Initial::Approx));
    let mut deps: Vec<u32> = match (var.causality, initial) {
        (Causality::Output, false) => var.output_dependencies.to_vec(),
        (Causality::Output | Causality::CalculatedParameter, true) => match var.initial_dependencies {
            Some(d) => d.to_vec(),
            None => M::INFO
                .variables
                .iter()
                .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
                .map(|v| v.value_reference)
                .collect(),
        },
        (c, _) => {
            return Err(format!(
                "'{}' is {c:?}: dependencies are declared for outputs (and, in initialization mode, \
                 initial unknowns) only",
                var.name
            )
            .to_lowercase());
        }
    };
    deps.sort_unstable();
    Ok(deps)
}

/// `fmi3GetNumberOfVariableDependencies`.
///
/// # Safety
/// `c` must be NULL or a live instance of this model; `n` must be NULL or writable.
pub unsafe fn get_number_of_variable_dependencies<M: Model>(
    c: fmi3Instance,
    vr: fmi3ValueReference,
    n: *mut usize,
) -> fmi3StatusC {
    let body = |this: &mut Instance<M>| {
        if n.is_null() {
            return Err("the nDependencies pointer is NULL".into());
        }
        let var = M::INFO.any_variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
        let deps = dependencies_of::<M>(var, this.phase)?;
        // SAFETY: non-NULL and writable by contract.
        unsafe { *n = deps.len() };
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi3GetNumberOfVariableDependencies", ANY_BUT_FATAL, body) as fmi3StatusC }
}

/// `fmi3GetVariableDependencies`: every dependency is of kind `dependent`,
/// element indices 0 (scalars).
///
/// # Safety
/// `c` must be NULL or a live instance of this model; the arrays must hold `n` elements when non-NULL.
pub unsafe fn get_variable_dependencies<M: Model>(
    c: fmi3Instance,
    vr: fmi3ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_of_independents: *mut usize,
    kinds: *mut fmi3DependencyKindC,
    n: usize,
) -> fmi3StatusC {
    let body = |this: &mut Instance<M>| {
        let var = M::INFO.any_variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
        let deps = dependencies_of::<M>(var, this.phase)?;
        if n != deps.len() {
            return Err(format!("nDependencies = {n}, but '{}' has {} dependencies", var.name, deps.len()));
        }
        // SAFETY (four calls): arrays of n elements by contract (NULL refused).
        let e_dep = unsafe { slice_mut(element_of_dependent, n, "elementIndicesOfDependent")? };
        // SAFETY: as above.
        let ind = unsafe { slice_mut(independents, n, "independents")? };
        // SAFETY: as above.
        let e_ind = unsafe { slice_mut(element_of_independents, n, "elementIndicesOfIndependents")? };
        // SAFETY: as above.
        let k = unsafe { slice_mut(kinds, n, "dependencyKinds")? };
        for (i, d) in deps.iter().enumerate() {
            e_dep[i] = 0;
            ind[i] = *d;
            e_ind[i] = 0;
            k[i] = FMI3_DEPENDENT;
        }
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi3GetVariableDependencies", ANY_BUT_FATAL, body) as fmi3StatusC }
}

/// `fmi3DoStep`: the FMI 2.0 step with its checks; on success the
/// out-arguments say no event, no termination, no early return, and
/// `lastSuccessfulTime` = the new time. All four pointers are required.
///
/// # Safety
/// `c` must be NULL or a live instance of this model; the out-pointers must be NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3StatusC {
    let body = |this: &mut Instance<M>, stepping: bool| {
        if !stepping {
            this.trace(move || format!("fmi3DoStep(currentCommunicationPoint={t}, communicationStepSize={h})"));
        }
        let nulls = [
            event_handling_needed.is_null(),
            terminate_simulation.is_null(),
            early_return.is_null(),
            last_successful_time.is_null(),
        ];
        if nulls.contains(&true) {
            return Err(null_out_pointer(nulls));
        }
        super::cosim::step(this, t, h)?;
        // SAFETY: all four checked non-NULL above, writable by contract.
        unsafe {
            *event_handling_needed = FMI3_FALSE;
            *terminate_simulation = FMI3_FALSE;
            *early_return = FMI3_FALSE;
            *last_successful_time = this.time;
        }
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call_gated::<M>(c, "fmi3DoStep", STEP, body) as fmi3StatusC }
}

/// Which of fmi3DoStep's out-pointers is NULL (out of line: built only on a
/// refusal, so the hot path tests four pointers and nothing more).
#[cold]
#[inline(never)]
fn null_out_pointer(nulls: [bool; 4]) -> String {
    let names = ["eventHandlingNeeded", "terminateSimulation", "earlyReturn", "lastSuccessfulTime"];
    let what = names.iter().zip(nulls).find(|(_, null)| *null).map_or("an out", |(n, _)| *n);
    format!("the {what} pointer is NULL")
}

/// `fmi3GetOutputDerivatives`: none (maxOutputDerivativeOrder = 0); an empty call is OK.
///
/// # Safety
/// `c` must be NULL or a live instance of this model.
pub unsafe fn get_output_derivatives<M: Model>(c: fmi3Instance, nvr: usize) -> fmi3StatusC {
    let body = |_: &mut Instance<M>| match nvr {
        0 => Ok(fmi2Status::fmi2OK),
        _ => Err("output derivatives are not provided (maxOutputDerivativeOrder = 0)".into()),
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi3GetOutputDerivatives", READABLE, body) as fmi3StatusC }
}

/// What these FMUs do not support: each group's functions return
/// `fmi3Error` with this reason logged (the instance then is in the error
/// state, as after any refused call).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unsupported {
    /// The Model Exchange functions (fmi3SetTime, fmi3GetContinuousStates, …).
    ModelExchange,
    /// fmi3ActivateModelPartition.
    ScheduledExecution,
    /// fmi3EnterEventMode, fmi3EnterStepMode, fmi3UpdateDiscreteStates.
    EventMode,
    /// fmi3EvaluateDiscreteStates.
    EvaluateDiscreteStates,
    /// fmi3EnterConfigurationMode, fmi3ExitConfigurationMode.
    ConfigurationMode,
    /// The clock functions (fmi3GetIntervalDecimal … fmi3SetShiftFraction).
    Clocks,
    /// fmi3GetDirectionalDerivative.
    DirectionalDerivatives,
    /// fmi3GetAdjointDerivative.
    AdjointDerivatives,
}

impl Unsupported {
    /// The reason logged.
    pub fn reason(self) -> &'static str {
        match self {
            Unsupported::ModelExchange => "this FMU is Co-Simulation only: Model Exchange functions are not supported",
            Unsupported::ScheduledExecution => "this FMU is Co-Simulation only: Scheduled Execution is not supported",
            Unsupported::EventMode => "this FMU has no Event Mode (hasEventMode = false)",
            Unsupported::EvaluateDiscreteStates => "not provided (providesEvaluateDiscreteStates = false)",
            Unsupported::ConfigurationMode => "this FMU has no structural parameters, so it has no Configuration Mode",
            Unsupported::Clocks => "this FMU has no clocks",
            Unsupported::DirectionalDerivatives => {
                "directional derivatives are not provided (providesDirectionalDerivatives = false)"
            }
            Unsupported::AdjointDerivatives => {
                "adjoint derivatives are not provided (providesAdjointDerivatives = false)"
            }
        }
    }
}

/// A function of an [`Unsupported`] group: `fmi3Error` with the reason
/// logged, its pointer arguments never read.
///
/// # Safety
/// `c` must be NULL or a live instance of this model.
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, function: &'static str, what: Unsupported) -> fmi3StatusC {
    let body = |_: &mut Instance<M>| Err(what.reason().to_string());
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) as fmi3StatusC }
}
