//! Heading reference (SPEC §3): ψ_d with consistent derivatives r_d = ψ_d'
//! and a_d = ψ_d''.
//!
//! * Harmonic: ψ_d = ψ_0 + A·sin(2πt/P), the paper's scenario, evaluated
//!   analytically at the output time.
//! * Setpoint: the setpoint passes through a third-order reference filter,
//!   a first-order low-pass in cascade with a mass–spring–damper
//!   (Fossen style), all poles tied to ω_n:
//!
//!   ```text
//!   ψ_d''' = ω³(ψ_r − ψ_d) − (2ζ+1)ω²·r_d − (2ζ+1)ω·a_d
//!   ```
//!
//!   with the autopilot's rate and acceleration limits. To keep the three
//!   outputs exact derivatives of each other, the limits act on the
//!   acceleration actually applied to r_d:
//!   `a_d = clamp(a, lo(r_d), hi(r_d))` with
//!   `hi = min(a_max, k_b·(r_max − r_d))`, `lo = max(−a_max, −k_b·(r_max + r_d))`.
//!   r_d therefore approaches ±r_max exponentially and never crosses it,
//!   |a_d| ≤ a_max, and r_d' = a_d, ψ_d' = r_d hold exactly. The internal
//!   acceleration state is projected into the band after every sub-step
//!   (anti-windup), so the filter leaves a limit as soon as its own jerk
//!   asks for it.
//!
//! Headings are not wrapped: a setpoint of 370° is a turn through 370°.

use crate::{clamp, finite, positive, substep_count};
use serde::{Deserialize, Serialize};

/// Longest internal RK4 sub-step of the reference filter (s).
pub const MAX_INTERNAL_STEP: f64 = 0.01;

/// Largest number of internal sub-steps one call of [`HeadingReference::step`] may take.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// Ratio between the band gain k_b and a_max/r_max: the acceleration starts
/// to fade at 90 % of r_max, so the rate limit is met with a smooth knee.
const BAND_FACTOR: f64 = 10.0;

/// Upper bound of k_b (1/s), so that k_b·h ≤ 0.5 for RK4 at h = 0.01 s.
const BAND_GAIN_MAX: f64 = 50.0;

/// How the desired heading is produced (an Integer in the FMU interface).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReferenceMode {
    /// ψ_d = offset + A·sin(2πt/P) (paper scenario).
    #[default]
    Harmonic = 1,
    /// `heading_setpoint` through the third-order, rate- and acceleration-limited filter.
    Setpoint = 2,
}

impl ReferenceMode {
    /// The mode for its interface number 1 or 2.
    pub fn from_i32(v: i32) -> Option<ReferenceMode> {
        match v {
            1 => Some(ReferenceMode::Harmonic),
            2 => Some(ReferenceMode::Setpoint),
            _ => None,
        }
    }

    /// The interface number of the mode.
    pub fn as_i32(self) -> i32 {
        self as i32
    }
}

/// Parameters of the heading reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReferenceParams {
    /// Harmonic or setpoint mode.
    pub mode: ReferenceMode,
    /// Harmonic amplitude A (rad).
    pub amplitude: f64,
    /// Harmonic period P (s).
    pub period: f64,
    /// Harmonic mean heading ψ_0 (rad).
    pub offset: f64,
    /// Filter natural frequency ω_n (rad/s).
    pub omega_n: f64,
    /// Filter relative damping ζ_n (-).
    pub zeta_n: f64,
    /// Rate limit r_max of the filter (rad/s).
    pub max_yaw_rate: f64,
    /// Acceleration limit a_max of the filter (rad/s²).
    pub max_yaw_accel: f64,
    /// Filter start heading ψ_d(0) (rad) (r_d(0) = a_d(0) = 0).
    pub heading_start: f64,
}

impl Default for ReferenceParams {
    /// Harmonic paper reference (A = 10°, P = 100 s, ψ_0 = 0). Filter values
    /// for setpoint mode: ω_n = 0.1 rad/s with ζ_n = 1 gives a 10° course
    /// change in about 60 s (the scale of the ship's T = 10 s);
    /// r_max = 1 °/s (60 °/min, an upper rate-of-turn setting of merchant
    /// autopilots) and a_max = 0.2 °/s² (full rate in 5 s, far below the
    /// ≈ 3 °/s² this ship reaches with 35° of rudder).
    fn default() -> Self {
        Self {
            mode: ReferenceMode::Harmonic,
            amplitude: 10.0_f64.to_radians(),
            period: 100.0,
            offset: 0.0,
            omega_n: 0.1,
            zeta_n: 1.0,
            max_yaw_rate: 1.0_f64.to_radians(),
            max_yaw_accel: 0.2_f64.to_radians(),
            heading_start: 0.0,
        }
    }
}

impl ReferenceParams {
    /// Checks the parameters; the message names the offending parameter and value.
    pub fn validate(&self) -> Result<(), String> {
        finite("amplitude", self.amplitude)?;
        positive("period", self.period)?;
        finite("offset", self.offset)?;
        positive("omega_n", self.omega_n)?;
        positive("zeta_n", self.zeta_n)?;
        positive("max_yaw_rate", self.max_yaw_rate)?;
        positive("max_yaw_accel", self.max_yaw_accel)?;
        finite("heading_start", self.heading_start)?;
        Ok(())
    }

    /// Gain k_b (1/s) of the band that fades the acceleration near ±r_max.
    fn band_gain(&self) -> f64 {
        (BAND_FACTOR * self.max_yaw_accel / self.max_yaw_rate).min(BAND_GAIN_MAX)
    }

    /// Applied acceleration: the internal one clamped into the band allowed at rate `r`.
    fn applied_accel(&self, r: f64, a: f64) -> f64 {
        let kb = self.band_gain();
        let hi = self.max_yaw_accel.min(kb * (self.max_yaw_rate - r).max(0.0));
        let lo = (-self.max_yaw_accel).max(-kb * (self.max_yaw_rate + r).max(0.0));
        clamp(a, lo, hi)
    }

    /// Filter right-hand side for the state `[ψ_d, r_d, a]` and setpoint ψ_r.
    fn filter_rhs(&self, x: [f64; 3], psi_r: f64) -> [f64; 3] {
        let w = self.omega_n;
        let c = 2.0 * self.zeta_n + 1.0;
        let a = self.applied_accel(x[1], x[2]);
        let jerk = w * w * w * (psi_r - x[0]) - c * w * w * x[1] - c * w * a;
        [x[1], a, jerk]
    }
}

/// The heading reference: parameters and the filter state at the current time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadingReference {
    /// Mode and parameters.
    pub params: ReferenceParams,
    /// Filter state ψ_d (rad) (setpoint mode).
    pub heading: f64,
    /// Filter state r_d (rad/s) (setpoint mode).
    pub yaw_rate: f64,
    /// Filter's internal acceleration state (rad/s²) before the band clamp (setpoint mode).
    pub yaw_accel: f64,
}

impl HeadingReference {
    /// A reference at rest at `heading_start`.
    pub fn new(params: ReferenceParams) -> Self {
        let heading = params.heading_start;
        Self { params, heading, yaw_rate: 0.0, yaw_accel: 0.0 }
    }

    /// (ψ_d, r_d, a_d) at time `t`, the reference's current time. Harmonic
    /// mode evaluates the analytic signal at `t`; setpoint mode returns the
    /// filter state (which is at `t`).
    pub fn outputs(&self, t: f64) -> (f64, f64, f64) {
        let p = &self.params;
        match p.mode {
            ReferenceMode::Harmonic => {
                let w = 2.0 * std::f64::consts::PI / p.period;
                let (s, c) = (w * t).sin_cos();
                (p.offset + p.amplitude * s, p.amplitude * w * c, -p.amplitude * w * w * s)
            }
            ReferenceMode::Setpoint => (self.heading, self.yaw_rate, p.applied_accel(self.yaw_rate, self.yaw_accel)),
        }
    }

    /// Refuses a step that is not finite and positive or that needs more
    /// than [`MAX_SUBSTEPS`] sub-steps.
    pub fn check_step(&self, h: f64) -> Result<(), String> {
        if !h.is_finite() || h <= 0.0 {
            return Err(format!("step size h = {h} must be finite and > 0"));
        }
        let ratio = h / MAX_INTERNAL_STEP;
        if ratio * (1.0 - 1e-9) > MAX_SUBSTEPS as f64 {
            return Err(format!(
                "step size h = {h} would need {:.0} internal steps of {MAX_INTERNAL_STEP} s, more than the maximum {MAX_SUBSTEPS}",
                ratio.ceil()
            ));
        }
        Ok(())
    }

    /// Advances from `t` to `t + h` with `heading_setpoint` held constant,
    /// by RK4 in equal sub-steps of at most [`MAX_INTERNAL_STEP`]. Harmonic
    /// mode has no state and only checks its arguments. Unchanged on error.
    ///
    /// The parameters must have passed `validate()`: they are not re-checked
    /// on this hot path (an invalid one shows up as a refused non-finite state).
    pub fn step(&mut self, t: f64, h: f64, heading_setpoint: f64) -> Result<(), String> {
        let p = &self.params;
        self.check_step(h)?;
        if !t.is_finite() {
            return Err(format!("time t = {t} is not finite"));
        }
        if !heading_setpoint.is_finite() {
            return Err(format!("input heading_setpoint = {heading_setpoint} is not finite"));
        }
        if p.mode == ReferenceMode::Harmonic {
            return Ok(());
        }
        let n = substep_count(h, MAX_INTERNAL_STEP);
        let hs = h / n as f64;
        let mut x = [self.heading, self.yaw_rate, self.yaw_accel];
        let axpy = |x: [f64; 3], s: f64, k: [f64; 3]| [x[0] + s * k[0], x[1] + s * k[1], x[2] + s * k[2]];
        for i in 0..n {
            let k1 = p.filter_rhs(x, heading_setpoint);
            let k2 = p.filter_rhs(axpy(x, 0.5 * hs, k1), heading_setpoint);
            let k3 = p.filter_rhs(axpy(x, 0.5 * hs, k2), heading_setpoint);
            let k4 = p.filter_rhs(axpy(x, hs, k3), heading_setpoint);
            for j in 0..3 {
                x[j] += hs / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
            // Guarantees of the limits: RK4 does not overshoot the band for
            // k_b·h ≤ 0.5, the clamps only remove round-off; the projection
            // of the internal acceleration is the anti-windup.
            x[1] = clamp(x[1], -p.max_yaw_rate, p.max_yaw_rate);
            x[2] = p.applied_accel(x[1], x[2]);
            if !x.iter().all(|v| v.is_finite()) {
                return Err(format!("reference state became non-finite at t={}", t + (i + 1) as f64 * hs));
            }
        }
        [self.heading, self.yaw_rate, self.yaw_accel] = x;
        Ok(())
    }

    /// Checks the parameters and that the filter state is finite and within
    /// the limits (e.g. after deserialising a saved state).
    pub fn validate_state(&self) -> Result<(), String> {
        let p = &self.params;
        p.validate()?;
        for (name, v) in [("heading", self.heading), ("yaw_rate", self.yaw_rate), ("yaw_accel", self.yaw_accel)] {
            if !v.is_finite() {
                return Err(format!("state {name} = {v} is not finite"));
            }
        }
        if self.yaw_rate.abs() > p.max_yaw_rate * (1.0 + 1e-12) {
            return Err(format!("state yaw_rate = {} exceeds max_yaw_rate = {}", self.yaw_rate, p.max_yaw_rate));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A parameter name and a change that makes it invalid.
    type Mutation = (&'static str, fn(&mut ReferenceParams));

    fn setpoint_params() -> ReferenceParams {
        ReferenceParams { mode: ReferenceMode::Setpoint, ..Default::default() }
    }

    #[test]
    fn mode_numbers_round_trip() {
        assert_eq!(ReferenceMode::from_i32(1), Some(ReferenceMode::Harmonic));
        assert_eq!(ReferenceMode::from_i32(2), Some(ReferenceMode::Setpoint));
        assert_eq!(ReferenceMode::from_i32(3), None);
        assert_eq!(ReferenceMode::Setpoint.as_i32(), 2);
    }

    #[test]
    fn harmonic_is_exact_and_consistent() {
        let r = HeadingReference::new(ReferenceParams::default());
        let a = 10.0_f64.to_radians();
        let w = 2.0 * std::f64::consts::PI / 100.0;
        for t in [0.0, 12.345, 25.0, 149.99] {
            let (psi, rd, ad) = r.outputs(t);
            assert!((psi - a * (w * t).sin()).abs() < 1e-15);
            let d = 1e-5;
            let (p1, r1, _) = r.outputs(t + d);
            let (p0, r0, _) = r.outputs(t - d);
            assert!(((p1 - p0) / (2.0 * d) - rd).abs() < 1e-9);
            assert!(((r1 - r0) / (2.0 * d) - ad).abs() < 1e-9);
        }
        assert!((r.outputs(25.0).1).abs() < 1e-15);
        assert!((r.outputs(0.0).1 - a * w).abs() < 1e-15);
    }

    /// Runs the filter toward `setpoint` with irregular steps, checking the
    /// limits at every output, and returns the sampled (t, ψ_d, r_d, a_d).
    fn run(setpoint: f64, t_end: f64, steps: &[f64]) -> Vec<(f64, f64, f64, f64)> {
        let mut r = HeadingReference::new(setpoint_params());
        let p = r.params.clone();
        let mut t = 0.0;
        let mut out = vec![(0.0, r.outputs(0.0).0, r.outputs(0.0).1, r.outputs(0.0).2)];
        let mut i = 0;
        while t < t_end - 1e-9 {
            let h = steps[i % steps.len()];
            i += 1;
            r.step(t, h, setpoint).unwrap();
            t += h;
            let (psi, rd, ad) = r.outputs(t);
            assert!(rd.abs() <= p.max_yaw_rate, "r_d = {rd}");
            assert!(ad.abs() <= p.max_yaw_accel, "a_d = {ad}");
            out.push((t, psi, rd, ad));
        }
        out
    }

    #[test]
    fn large_course_change_respects_limits_and_settles() {
        let sp = 90.0_f64.to_radians();
        let traj = run(sp, 400.0, &[0.01]);
        let p = ReferenceParams::default();
        let peak_rate = traj.iter().map(|s| s.2.abs()).fold(0.0, f64::max);
        let peak_acc = traj.iter().map(|s| s.3.abs()).fold(0.0, f64::max);
        // A 90° turn saturates both limits (the linear filter alone would peak at ≈2.4 °/s).
        assert!(peak_rate > 0.99 * p.max_yaw_rate, "peak rate {peak_rate}");
        assert!(peak_acc > 0.99 * p.max_yaw_accel, "peak accel {peak_acc}");
        let last = traj.last().unwrap();
        assert!((last.1 - sp).abs() < 1e-4, "final heading {}", last.1);
        assert!(last.2.abs() < 1e-5);
        let overshoot = traj.iter().map(|s| s.1 - sp).fold(f64::MIN, f64::max);
        println!("90 deg course change: overshoot {:.3} deg", overshoot.to_degrees());
        assert!(overshoot < 2.0_f64.to_radians());
    }

    #[test]
    fn derivatives_are_consistent() {
        let traj = run(-60.0_f64.to_radians(), 200.0, &[0.01]);
        // Central differences of ψ_d and r_d against r_d and a_d.
        let mut worst_r: f64 = 0.0;
        let mut worst_a: f64 = 0.0;
        for w in traj.windows(3) {
            let h = w[2].0 - w[0].0;
            worst_r = worst_r.max(((w[2].1 - w[0].1) / h - w[1].2).abs());
            worst_a = worst_a.max(((w[2].2 - w[0].2) / h - w[1].3).abs());
        }
        println!("finite-difference mismatch: r_d {worst_r:e}, a_d {worst_a:e}");
        assert!(worst_r < 1e-7, "r_d mismatch {worst_r}");
        // a_d has knees where the band engages; their width is a few samples.
        assert!(worst_a < 1e-4, "a_d mismatch {worst_a}");
    }

    #[test]
    fn any_step_sizes_give_the_same_trajectory() {
        let fine = run(0.5, 120.0, &[0.01]);
        let mut r = HeadingReference::new(setpoint_params());
        let mut t = 0.0;
        for h in [0.003, 0.017, 0.25, 1.0, 0.73, 2.0, 5.0] {
            r.step(t, h, 0.5).unwrap();
            t += h;
        }
        let left = 120.0 - t;
        r.step(t, left, 0.5).unwrap();
        let end = fine.last().unwrap();
        let (psi, rd, _) = r.outputs(120.0);
        assert!((psi - end.1).abs() < 1e-6 && (rd - end.2).abs() < 1e-7, "{psi} vs {}", end.1);
        assert!(psi > 0.49);
    }

    #[test]
    fn bad_inputs_are_refused_and_leave_state_unchanged() {
        let mut r = HeadingReference::new(setpoint_params());
        r.step(0.0, 1.0, 0.3).unwrap();
        let before = r.clone();
        assert!(r.step(1.0, 0.0, 0.3).is_err());
        assert!(r.step(1.0, f64::NAN, 0.3).is_err());
        assert!(r.step(1.0, 0.01, f64::INFINITY).unwrap_err().contains("heading_setpoint"));
        assert!(r.step(1.0, 1e5, 0.3).unwrap_err().contains("10000000"));
        assert_eq!(r, before);
        let cases: [Mutation; 5] = [
            ("period", |p| p.period = 0.0),
            ("omega_n", |p| p.omega_n = -1.0),
            ("zeta_n", |p| p.zeta_n = 0.0),
            ("max_yaw_rate", |p| p.max_yaw_rate = f64::NAN),
            ("max_yaw_accel", |p| p.max_yaw_accel = 0.0),
        ];
        for (name, f) in cases {
            let mut p = setpoint_params();
            f(&mut p);
            assert!(p.validate().unwrap_err().contains(name));
        }
        assert!(r.validate_state().is_ok());
        r.yaw_rate = 1.0;
        assert!(r.validate_state().unwrap_err().contains("yaw_rate"));
    }
}
