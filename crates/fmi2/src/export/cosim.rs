//! Co-Simulation proper: `fmi2DoStep` (with its checks of the communication
//! point and step size), `fmi2CancelStep`, the `fmi2Get*Status` functions, and
//! the derivative functions these FMUs do not provide.

use std::ffi::c_int;

use super::instance::{Instance, call, call_gated};
use super::logging::Category;
use super::phase::{ERROR, READABLE, STEP, TERMINATED, WRITABLE};
use crate::model::Model;
use crate::types::*;

/// Tolerance for comparing a communication point with the instance time: masters
/// pass k·h or running sums, whose round-off is far below this.
pub(crate) fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// `fmi2GetDirectionalDerivative`: not provided (providesDirectionalDerivative = false).
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        Err("directional derivatives are not provided (providesDirectionalDerivative = false)".into())
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2GetDirectionalDerivative", READABLE, body) }
}

/// `fmi2SetRealInputDerivatives`: inputs are held constant (canInterpolateInputs = false).
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component, nvr: usize) -> fmi2Status {
    let body = |_: &mut Instance<M>| match nvr {
        0 => Ok(fmi2Status::fmi2OK),
        _ => Err("input derivatives are not supported (canInterpolateInputs = false)".into()),
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SetRealInputDerivatives", WRITABLE, body) }
}

/// `fmi2GetRealOutputDerivatives`: none (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component, nvr: usize) -> fmi2Status {
    let body = |_: &mut Instance<M>| match nvr {
        0 => Ok(fmi2Status::fmi2OK),
        _ => Err("output derivatives are not provided (maxOutputDerivativeOrder = 0)".into()),
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2GetRealOutputDerivatives", STEP | TERMINATED | ERROR, body) }
}

/// `fmi2DoStep`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
    let body = |this: &mut Instance<M>, stepping: bool| {
        // Through the gate nothing is traced.
        if !stepping {
            this.trace(move || format!("fmi2DoStep(currentCommunicationPoint={t}, communicationStepSize={h})"));
        }
        step(this, t, h)?;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call_gated::<M>(c, "fmi2DoStep", STEP, body) }
}

/// One communication step from `t` by `h`, with every check of `fmi2DoStep`
/// and `fmi3DoStep`: a refused step changes nothing.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub(crate) fn step<M: Model>(this: &mut Instance<M>, t: f64, h: f64) -> Result<(), String> {
    // Plain comparisons (NaN fails them all): this runs on every step. A
    // finite `t + h` also says that t and h are finite (an infinite or NaN
    // one makes the sum infinite or NaN), so those are not tested apart.
    if !(h > 0.0 && (t - this.time).abs() <= time_tolerance(this.time) && (t + h).abs() <= f64::MAX) {
        return Err(bad_step(this.time, t, h));
    }
    if this.step_checked != Some(h.to_bits()) {
        this.model.check_step(h)?;
        this.step_checked = Some(h.to_bits());
    }
    this.model.do_step(t, h)?;
    this.time = t + h;
    Ok(())
}

/// Why a step's time arguments are refused (out of line: the checks above
/// are the hot path).
#[cold]
#[inline(never)]
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn bad_step(time: f64, t: f64, h: f64) -> String {
    if !(t.abs() <= f64::MAX) {
        return format!("currentCommunicationPoint {t} is not finite");
    }
    if !(h > 0.0 && h <= f64::MAX) {
        return format!("communicationStepSize {h} must be finite and > 0");
    }
    if (t - time).abs() > time_tolerance(time) {
        return format!("currentCommunicationPoint {t} is not the instance time {time} (difference {:e} s)", t - time);
    }
    format!("the step to {t} + {h} leaves the range of time")
}

/// `fmi2CancelStep`: steps are synchronous, so there is never one to cancel.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition).
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { call::<M>(c, "fmi2CancelStep", 0, |_| Ok(fmi2Status::fmi2OK)) }
}

/// The fmi2Get*Status functions: only `fmi2LastSuccessfulTime` (Real) and
/// `fmi2Terminated` (Boolean) have an answer; other kinds return fmi2Discard.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); `write` is called only with a checked non-NULL `value`.
pub unsafe fn get_status<M: Model, T>(
    c: fmi2Component,
    function: &'static str,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(c_int, f64) -> Option<T>,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if value.is_null() {
            return Err("the value pointer is NULL".into());
        }
        match answer(kind, this.time) {
            Some(v) => {
                // SAFETY: non-NULL and writable by contract.
                unsafe { *value = v };
                Ok(fmi2Status::fmi2OK)
            }
            None => {
                this.log(fmi2Status::fmi2Discard, Category::Discard, || {
                    format!("{function}: status kind {kind} is not available (steps are synchronous)")
                });
                Ok(fmi2Status::fmi2Discard)
            }
        }
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, STEP | TERMINATED, body) }
}

/// Answers of the status functions, shared by the macro.
pub mod status {
    use super::*;
    /// fmi2GetStatus (an `fmi2Status` out-parameter, as a C int): nothing is
    /// ever pending.
    pub fn status(_: c_int, _: f64) -> Option<fmi2StatusC> {
        None
    }
    /// fmi2GetRealStatus: the last successful time is the instance time.
    pub fn real(kind: c_int, t: f64) -> Option<fmi2Real> {
        (kind == fmi2StatusKind::fmi2LastSuccessfulTime as c_int).then_some(t)
    }
    /// fmi2GetIntegerStatus: no integer status exists.
    pub fn integer(_: c_int, _: f64) -> Option<fmi2Integer> {
        None
    }
    /// fmi2GetBooleanStatus: the slave never asks to terminate.
    pub fn boolean(kind: c_int, _: f64) -> Option<fmi2Boolean> {
        (kind == fmi2StatusKind::fmi2Terminated as c_int).then_some(FMI2_FALSE)
    }
    /// fmi2GetStringStatus: nothing is ever pending.
    pub fn string(_: c_int, _: f64) -> Option<fmi2String> {
        None
    }
}
