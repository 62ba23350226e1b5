//! Ship plant, course controllers and heading reference of Luo & Cong,
//! "Control for Ship Course-Keeping Using Optimized Support Vector Machines",
//! Algorithms 9(3):52, 2016, as plain safe Rust; plus the Mariner-class cargo
//! vessel ([`mariner`]), a 3-DOF nonlinear manoeuvring model on which the
//! controller, designed on a Nomoto model, is tested.
//!
//! Equation numbers in the comments are the paper's; where the paper is
//! ambiguous or wrong the project specification (`SPEC.md`) decides, and the
//! printed variant is kept behind a parameter for study.
//!
//! Conventions: SI units, angles in radians, `f64` everywhere. Step and output
//! functions never allocate (fixed-size arrays only); they allocate an error
//! message only when they refuse to act, and then leave the object unchanged.
//! This crate knows nothing about FMI: an adapter elsewhere exposes the public
//! parameter fields as FMI variables.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod closed_loop;
pub mod controller;
pub mod mariner;
pub mod math;
pub mod nomoto;
pub mod nomoto2;
pub mod reference;
pub mod units;
pub mod waves;

pub use closed_loop::{
    ClosedLoopScenario, DIVERGED_RUDDER_COMMAND, Metrics, MetricsAccumulator, Plant, Sample, simulate,
    simulate_collect, simulate_plant,
};
pub use controller::{
    AlarmState, ControllerInputs, ControllerOutputs, ControllerParams, CourseController, Indications, Law,
    WaveFilterParams,
};
pub use mariner::{MarinerParams, MarinerShip};
pub use nomoto::{NomotoParams, NomotoShip};
pub use nomoto2::{Nomoto2Params, Nomoto2Ship};
pub use reference::{FilterLimits, HeadingReference, ReferenceMode, ReferenceParams};
pub use waves::{InSeaway, WaveParams, Waves};

/// Number N of communication steps of `step` from `start` to `stop`, with
/// samples at start + k·step, k = 0..=N: the one rule of the in-process
/// closed loop and of the FMI co-simulation master. Refuses non-finite
/// timing, step ≤ 0, stop ≤ start, a span that is not a whole number of
/// steps (to 1e-6 relative: 150/0.01 is 15000.000000000002) and more than
/// 10⁹ steps.
pub fn step_count(start: f64, stop: f64, step: f64) -> Result<u64, String> {
    if !(start.is_finite() && stop.is_finite() && step.is_finite()) {
        return Err(format!("simulation start, stop and step must be finite (got {start}, {stop}, {step})"));
    }
    if step <= 0.0 {
        return Err(format!("simulation step must be > 0 (got {step})"));
    }
    if stop <= start {
        return Err(format!("simulation stop ({stop}) must be after start ({start})"));
    }
    let n = (stop - start) / step;
    if (n - n.round()).abs() > 1e-6 * n.max(1.0) {
        return Err(format!("stop − start = {} s is not a whole number of steps of {step} s", stop - start));
    }
    if n.round() > 1e9 {
        return Err(format!("{} steps are too many for one run", n.round()));
    }
    Ok(n.round() as u64)
}

/// Number of equal sub-steps of at most `max_step` that cover `h` exactly.
///
/// A relative tolerance keeps `0.01 / 0.01` (or `0.03 / 0.01`, which is
/// `3.0000000000000004` in floating point) from asking for one sub-step too
/// many. Callers have checked that both arguments are finite and positive.
#[inline]
pub(crate) fn substep_count(h: f64, max_step: f64) -> u64 {
    let ratio = h / max_step;
    let n = (ratio * (1.0 - 1e-9)).ceil();
    if n < 1.0 { 1 } else { n as u64 }
}

/// Refuses a communication step `h` that is not finite and positive or that
/// would need more than `max_substeps` internal steps of `internal_step`, so a
/// caller is never frozen by an absurd step.
#[inline]
pub(crate) fn check_substeps(h: f64, internal_step: f64, max_substeps: u64) -> Result<(), String> {
    if !h.is_finite() || h <= 0.0 {
        return Err(format!("step size h = {h} must be finite and > 0"));
    }
    let ratio = h / internal_step;
    if !ratio.is_finite() || ratio * (1.0 - 1e-9) > max_substeps as f64 {
        return Err(format!(
            "step size h = {h} would need {:.0} internal steps of {internal_step} s, more than the maximum {max_substeps}",
            ratio.ceil()
        ));
    }
    Ok(())
}

/// Tolerance under which two times are the same instant: an edge this close
/// to a step boundary must not create a sliver sub-step.
pub(crate) fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// `x` limited to `[lo, hi]`, without `f64::clamp`'s panic on NaN or
/// inverted bounds (parameters may be unvalidated when outputs are read) and
/// without hiding a NaN `x`.
pub(crate) fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x.is_nan() { x } else { x.max(lo).min(hi) }
}

/// Refuses a non-finite value, naming the parameter.
pub(crate) fn finite(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() { Ok(()) } else { Err(format!("parameter {name} = {v} is not finite")) }
}

/// Refuses a value that is not finite and strictly positive.
pub(crate) fn positive(name: &str, v: f64) -> Result<(), String> {
    finite(name, v)?;
    if v > 0.0 { Ok(()) } else { Err(format!("parameter {name} = {v} must be > 0")) }
}

/// Refuses a value that is not finite and non-negative.
pub(crate) fn non_negative(name: &str, v: f64) -> Result<(), String> {
    finite(name, v)?;
    if v >= 0.0 { Ok(()) } else { Err(format!("parameter {name} = {v} must be >= 0")) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substep_count_is_exact_for_round_ratios() {
        assert_eq!(substep_count(0.01, 0.01), 1);
        assert_eq!(substep_count(0.03, 0.01), 3);
        assert_eq!(substep_count(0.1, 0.01), 10);
        assert_eq!(substep_count(1.0, 0.01), 100);
        assert_eq!(substep_count(0.0100001, 0.01), 2);
        assert_eq!(substep_count(0.003, 0.01), 1);
        assert_eq!(substep_count(1e-12, 0.01), 1);
    }
}
