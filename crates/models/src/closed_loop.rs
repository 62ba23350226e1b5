//! In-process closed loop of reference, controller and ship, in the
//! Gauss–Seidel order of SPEC §8, and the metrics of SPEC §4.
//!
//! At every sample t_k = k·h: read the reference and ship outputs at t_k, set
//! the controller inputs, read δ_c(t_k) (direct feedthrough), record the
//! sample, then step the controller, the ship (δ_c held over the step) and
//! the reference from t_k to t_k + h.

use crate::controller::{ControllerInputs, ControllerParams, CourseController, Evaluation};
use crate::mariner::MarinerShip;
use crate::math;
use crate::nomoto::{NomotoParams, NomotoShip};
use crate::reference::{HeadingReference, ReferenceParams};
use serde::{Deserialize, Serialize};

/// A closed-loop experiment: the three models' parameters, start state and timing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopScenario {
    /// Ship parameters.
    pub ship: NomotoParams,
    /// ψ(0) (rad).
    pub heading_start: f64,
    /// r(0) (rad/s).
    pub yaw_rate_start: f64,
    /// δ(0) (rad).
    pub rudder_angle_start: f64,
    /// Controller parameters.
    pub controller: ControllerParams,
    /// Reference parameters.
    pub reference: ReferenceParams,
    /// Constant `heading_setpoint` input of the reference (rad) (setpoint mode).
    pub heading_setpoint: f64,
    /// End time (s), a whole number of steps after 0; samples run from 0 to t_end inclusive.
    pub t_end: f64,
    /// Communication and controller sample step h (s).
    pub step: f64,
}

impl ClosedLoopScenario {
    /// The paper scenario (SPEC §4): ψ(0) = 10°, 0–150 s, step 0.01 s,
    /// every model at its defaults.
    pub fn paper() -> Self {
        Self {
            ship: NomotoParams::default(),
            heading_start: 10.0_f64.to_radians(),
            yaw_rate_start: 0.0,
            rudder_angle_start: 0.0,
            controller: ControllerParams::default(),
            reference: ReferenceParams::default(),
            heading_setpoint: 0.0,
            t_end: 150.0,
            step: 0.01,
        }
    }

    /// Number N of steps from 0 to `t_end`; samples are k = 0..=N
    /// ([`crate::step_count`], the rule the FMI master uses too).
    pub fn steps(&self) -> Result<u64, String> {
        crate::step_count(0.0, self.t_end, self.step)
    }
}

impl Default for ClosedLoopScenario {
    /// Same as [`ClosedLoopScenario::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

/// Everything recorded at one sample t_k.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// t_k (s).
    pub time: f64,
    /// ψ (rad).
    pub heading: f64,
    /// r (rad/s).
    pub yaw_rate: f64,
    /// δ (rad).
    pub rudder_angle: f64,
    /// δ_c (rad) as sent to the ship.
    pub rudder_command: f64,
    /// ψ_d (rad).
    pub heading_desired: f64,
    /// r_d (rad/s).
    pub yaw_rate_desired: f64,
    /// a_d (rad/s²).
    pub yaw_accel_desired: f64,
    /// α'_1.
    pub alpha1: f64,
    /// α'_2.
    pub alpha2: f64,
    /// β'_1.
    pub beta1: f64,
    /// β'_2.
    pub beta2: f64,
    /// e = ψ_d − ψ (rad).
    pub e: f64,
    /// ζ (rad/s).
    pub zeta: f64,
    /// ξ (rad).
    pub xi: f64,
    /// V1 (eq. 19).
    pub v1: f64,
}

/// Closed-loop metrics over all samples (SPEC §4).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// sqrt(mean((r_d − r)²)) (rad/s), eq. (49), the PSO fitness.
    pub yaw_rate_rmse: f64,
    /// sqrt(mean(e²)) (rad).
    pub heading_rmse: f64,
    /// Σ|e|·h over all samples (rectangle rule) (rad·s).
    pub heading_iae: f64,
    /// max |δ_c| (rad).
    pub max_abs_rudder_command: f64,
    /// max |δ| (rad).
    pub max_abs_rudder_angle: f64,
    /// Σ|δ_c(k) − δ_c(k−1)| (rad).
    pub rudder_command_total_variation: f64,
}

/// A rudder command beyond this (rad, 180°) means the run diverged: no rudder
/// turns that far, so the controller has lost the ship (or its state blew
/// up). Ships' rudder stops are 35–45°; a converging run of the unconstrained
/// paper laws may briefly command over 90° (ψ(0) = 30°: 124°), hence the margin.
pub const DIVERGED_RUDDER_COMMAND: f64 = std::f64::consts::PI;

impl Metrics {
    /// Why the run counts as diverged, if it does: a non-finite metric, or
    /// max |δ_c| beyond [`DIVERGED_RUDDER_COMMAND`].
    pub fn divergence(&self) -> Option<String> {
        let all = [
            self.yaw_rate_rmse,
            self.heading_rmse,
            self.heading_iae,
            self.max_abs_rudder_command,
            self.max_abs_rudder_angle,
            self.rudder_command_total_variation,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Some("a metric is not finite".into());
        }
        (self.max_abs_rudder_command > DIVERGED_RUDDER_COMMAND).then(|| {
            format!(
                "max |δc| = {:.0}° is beyond {:.0}°, more than any rudder turns",
                crate::units::to_deg(self.max_abs_rudder_command),
                crate::units::to_deg(DIVERGED_RUDDER_COMMAND)
            )
        })
    }
}

/// Incremental metrics, so a co-simulation master need not store the trajectory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricsAccumulator {
    /// Sample step h used as the IAE weight (s).
    pub step: f64,
    /// Number of samples pushed.
    pub count: u64,
    /// Σ(r_d − r)².
    pub sum_sq_yaw_rate_error: f64,
    /// Σe².
    pub sum_sq_heading_error: f64,
    /// Σ|e|.
    pub sum_abs_heading_error: f64,
    /// max |δ_c| so far.
    pub max_abs_rudder_command: f64,
    /// max |δ| so far.
    pub max_abs_rudder_angle: f64,
    /// Σ|Δδ_c| so far.
    pub total_variation: f64,
    /// δ_c of the previous sample.
    pub last_rudder_command: Option<f64>,
}

impl MetricsAccumulator {
    /// An empty accumulator for samples `step` seconds apart.
    pub fn new(step: f64) -> Self {
        Self {
            step,
            count: 0,
            sum_sq_yaw_rate_error: 0.0,
            sum_sq_heading_error: 0.0,
            sum_abs_heading_error: 0.0,
            max_abs_rudder_command: 0.0,
            max_abs_rudder_angle: 0.0,
            total_variation: 0.0,
            last_rudder_command: None,
        }
    }

    /// Adds one sample (samples must come in time order for the total variation).
    pub fn push(&mut self, s: &Sample) {
        let er = s.yaw_rate_desired - s.yaw_rate;
        let e = s.heading_desired - s.heading;
        self.count += 1;
        self.sum_sq_yaw_rate_error += er * er;
        self.sum_sq_heading_error += e * e;
        self.sum_abs_heading_error += e.abs();
        // f64::max ignores NaN; a NaN command must not vanish from the metrics.
        self.max_abs_rudder_command = nan_max(self.max_abs_rudder_command, s.rudder_command.abs());
        self.max_abs_rudder_angle = nan_max(self.max_abs_rudder_angle, s.rudder_angle.abs());
        if let Some(last) = self.last_rudder_command {
            self.total_variation += (s.rudder_command - last).abs();
        }
        self.last_rudder_command = Some(s.rudder_command);
    }

    /// The metrics of the samples pushed so far (all zero if none).
    pub fn finish(&self) -> Metrics {
        if self.count == 0 {
            return Metrics::default();
        }
        let n = self.count as f64;
        Metrics {
            yaw_rate_rmse: math::sqrt(self.sum_sq_yaw_rate_error / n),
            heading_rmse: math::sqrt(self.sum_sq_heading_error / n),
            heading_iae: self.sum_abs_heading_error * self.step,
            max_abs_rudder_command: self.max_abs_rudder_command,
            max_abs_rudder_angle: self.max_abs_rudder_angle,
            rudder_command_total_variation: self.total_variation,
        }
    }
}

fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) }
}

/// A ship the in-process loop can steer: measured heading, yaw rate and
/// rudder angle, and a step with the rudder command held.
pub trait Plant {
    /// ψ (rad).
    fn heading(&self) -> f64;
    /// r (rad/s).
    fn yaw_rate(&self) -> f64;
    /// δ (rad), helm sign.
    fn rudder_angle(&self) -> f64;
    /// Advances from `t` to `t + h` with δ_c held; unchanged on error.
    fn advance(&mut self, t: f64, h: f64, rudder_command: f64) -> Result<(), String>;
}

impl Plant for NomotoShip {
    fn heading(&self) -> f64 {
        self.heading
    }
    fn yaw_rate(&self) -> f64 {
        self.yaw_rate
    }
    fn rudder_angle(&self) -> f64 {
        self.rudder_angle
    }
    fn advance(&mut self, t: f64, h: f64, rudder_command: f64) -> Result<(), String> {
        self.step(t, h, rudder_command, 0.0)
    }
}

impl Plant for MarinerShip {
    fn heading(&self) -> f64 {
        MarinerShip::heading(self)
    }
    fn yaw_rate(&self) -> f64 {
        MarinerShip::yaw_rate(self)
    }
    fn rudder_angle(&self) -> f64 {
        MarinerShip::rudder_angle(self)
    }
    fn advance(&mut self, _t: f64, h: f64, rudder_command: f64) -> Result<(), String> {
        self.step(h, rudder_command)
    }
}

/// Runs the scenario, calling `on_sample` at every sample k = 0..=N, and
/// returns the metrics. Fails (naming the model and time) if a parameter is
/// invalid or a model refuses a step, e.g. because its state diverged.
pub fn simulate(s: &ClosedLoopScenario, on_sample: impl FnMut(&Sample)) -> Result<Metrics, String> {
    s.ship.validate().map_err(|e| format!("ship: {e}"))?;
    let mut ship = NomotoShip::new(s.ship.clone(), s.heading_start, s.yaw_rate_start, s.rudder_angle_start);
    ship.validate_state().map_err(|e| format!("ship: {e}"))?;
    ship.check_step(s.step).map_err(|e| format!("ship: {e}"))?;
    simulate_plant(&mut ship, s, on_sample)
}

/// [`simulate`] with any [`Plant`] in place of the scenario's Nomoto ship
/// (`s.ship` and the start state are then unused).
pub fn simulate_plant(
    ship: &mut impl Plant,
    s: &ClosedLoopScenario,
    mut on_sample: impl FnMut(&Sample),
) -> Result<Metrics, String> {
    s.controller.validate().map_err(|e| format!("controller: {e}"))?;
    s.reference.validate().map_err(|e| format!("reference: {e}"))?;
    let n = s.steps()?;
    let h = s.step;
    let mut ctrl = CourseController::new(s.controller.clone());
    let mut reference = HeadingReference::new(s.reference.clone());
    reference.check_step(h).map_err(|e| format!("reference: {e}"))?;

    let mut acc = MetricsAccumulator::new(h);
    let mut ev = Evaluation::default();
    for k in 0..=n {
        // t_k = k·h, not a running sum, so t_N is t_end to round-off.
        let t = k as f64 * h;
        let (psi_d, r_d, a_d) = reference.outputs(t);
        let inputs = ControllerInputs {
            heading_desired: psi_d,
            yaw_rate_desired: r_d,
            yaw_accel_desired: a_d,
            heading: ship.heading(),
            yaw_rate: ship.yaw_rate(),
            rudder_angle: ship.rudder_angle(),
        };
        // One evaluation per sample serves the outputs and the step.
        ctrl.evaluate_into(&inputs, &mut ev);
        let out = ev.outputs();
        let sample = Sample {
            time: t,
            heading: inputs.heading,
            yaw_rate: inputs.yaw_rate,
            rudder_angle: inputs.rudder_angle,
            rudder_command: out.rudder_command,
            heading_desired: psi_d,
            yaw_rate_desired: r_d,
            yaw_accel_desired: a_d,
            alpha1: out.alpha1,
            alpha2: out.alpha2,
            beta1: out.beta1,
            beta2: out.beta2,
            e: out.e,
            zeta: out.zeta,
            xi: out.xi,
            v1: out.v1,
        };
        on_sample(&sample);
        acc.push(&sample);
        if k == n {
            break;
        }
        let command = out.rudder_command;
        ctrl.advance(&inputs, &ev, h).map_err(|e| format!("controller at t={t}: {e}"))?;
        ship.advance(t, h, command).map_err(|e| format!("ship at t={t}: {e}"))?;
        reference.step(t, h, s.heading_setpoint).map_err(|e| format!("reference at t={t}: {e}"))?;
    }
    Ok(acc.finish())
}

/// [`simulate`] that also returns every sample.
pub fn simulate_collect(s: &ClosedLoopScenario) -> Result<(Vec<Sample>, Metrics), String> {
    let mut samples = Vec::with_capacity(s.steps()?.saturating_add(1).min(1 << 24) as usize);
    let metrics = simulate(s, |x| samples.push(x.clone()))?;
    Ok((samples, metrics))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accumulator_matches_direct_formulas() {
        let samples: Vec<Sample> = (0..5)
            .map(|k| Sample {
                time: k as f64,
                heading: 0.1 * k as f64,
                yaw_rate: 0.01 * k as f64,
                rudder_command: [0.0, 0.2, -0.1, 0.3, 0.3][k],
                rudder_angle: -0.05 * k as f64,
                ..Default::default()
            })
            .collect();
        let mut acc = MetricsAccumulator::new(0.5);
        samples.iter().for_each(|s| acc.push(s));
        let m = acc.finish();
        let n = 5.0;
        let rmse_r = ((0..5).map(|k| (0.01 * k as f64).powi(2)).sum::<f64>() / n).sqrt();
        assert!((m.yaw_rate_rmse - rmse_r).abs() < 1e-15);
        assert!((m.heading_iae - (0.0 + 0.1 + 0.2 + 0.3 + 0.4) * 0.5).abs() < 1e-15);
        assert!((m.rudder_command_total_variation - (0.2 + 0.3 + 0.4 + 0.0)).abs() < 1e-15);
        assert_eq!(m.max_abs_rudder_command, 0.3);
        assert_eq!(m.max_abs_rudder_angle, 0.2);
        assert_eq!(MetricsAccumulator::new(0.1).finish(), Metrics::default());
    }

    #[test]
    fn samples_cover_zero_to_t_end_on_the_k_h_grid() {
        let s = ClosedLoopScenario { t_end: 1.0, step: 0.1, ..ClosedLoopScenario::paper() };
        let (samples, _) = simulate_collect(&s).unwrap();
        assert_eq!(samples.len(), 11);
        for (k, x) in samples.iter().enumerate() {
            assert_eq!(x.time, k as f64 * 0.1);
        }
        assert_eq!(samples[0].heading, 10.0_f64.to_radians());
        assert!(simulate(&ClosedLoopScenario { step: 0.0, ..ClosedLoopScenario::paper() }, |_| {}).is_err());
        let bad = ClosedLoopScenario {
            controller: ControllerParams { sigma: -1.0, ..Default::default() },
            ..ClosedLoopScenario::paper()
        };
        assert!(simulate(&bad, |_| {}).unwrap_err().contains("sigma"));
    }
}
