//! The lifecycle functions of FMI 2.0 §4.2.4 between instantiation and
//! stepping: `fmi2SetupExperiment`, `fmi2EnterInitializationMode`,
//! `fmi2ExitInitializationMode`, `fmi2Terminate` and `fmi2Reset`.

use super::instance::{Instance, call};
use super::phase::{ANY_BUT_FATAL, INIT, INSTANTIATED, Phase, STEP};
use crate::model::Model;
use crate::types::*;

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| format!("fmi2SetupExperiment(startTime={start_time}, stopTime={stop_time})"));
        set_experiment(this, start_time, (stop_time_defined != FMI2_FALSE).then_some(stop_time))?;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SetupExperiment", INSTANTIATED, body) }
}

/// Checks and takes the start and stop time (of `fmi2SetupExperiment` or
/// `fmi3EnterInitializationMode`); nothing changes if they are refused.
pub(crate) fn set_experiment<M: Model>(
    this: &mut Instance<M>,
    start_time: f64,
    stop: Option<f64>,
) -> Result<(), String> {
    if !start_time.is_finite() {
        return Err(format!("startTime {start_time} is not finite"));
    }
    if let Some(s) = stop
        && (!s.is_finite() || s < start_time)
    {
        return Err(format!("stopTime {s} is not a finite time after startTime {start_time}"));
    }
    this.start_time = start_time;
    this.stop_time = stop;
    this.time = start_time;
    Ok(())
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2EnterInitializationMode".into());
        this.time = this.start_time;
        this.set_phase(Phase::InitializationMode);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2EnterInitializationMode", INSTANTIATED, body) }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { exit_initialization_mode_as::<M>(c, "fmi2ExitInitializationMode") }
}

/// `fmi2ExitInitializationMode` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`exit_initialization_mode`].
pub unsafe fn exit_initialization_mode_as<M: Model>(c: fmi2Component, function: &'static str) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| function.into());
        this.model.exit_initialization(this.start_time)?;
        this.step_checked = None;
        this.set_phase(Phase::StepComplete);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, INIT, body) }
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { terminate_as::<M>(c, "fmi2Terminate") }
}

/// `fmi2Terminate` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`terminate`].
pub unsafe fn terminate_as<M: Model>(c: fmi2Component, function: &'static str) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| function.into());
        this.set_phase(Phase::Terminated);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, STEP, body) }
}

/// `fmi2Reset`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { reset_as::<M>(c, "fmi2Reset") }
}

/// `fmi2Reset` or its FMI 3.0 twin (by `function`).
///
/// # Safety
/// As for [`reset`].
pub unsafe fn reset_as<M: Model>(c: fmi2Component, function: &'static str) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| function.into());
        this.model = M::instantiate();
        this.step_checked = None;
        this.set_phase(Phase::Instantiated);
        this.time = 0.0;
        this.start_time = 0.0;
        this.stop_time = None;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}
