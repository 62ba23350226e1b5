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
//! * Turns at a preset rate of turn (mode 4) or turning radius (mode 5,
//!   rate U/R from the `speed` input): the rate profile of a helmsman, a
//!   braking curve r*(Δ) toward the setpoint that cruises at the preset rate
//!   and decelerates at half of a_max, followed through two lags so that ψ_d,
//!   r_d, a_d stay exact derivatives of each other ([`ReferenceParams::turn_rhs`]).
//!
//! Headings are not wrapped: a setpoint of 370° is a turn through 370°.

use crate::{clamp, finite, math, non_negative, positive, substep_count};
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
    /// As [`ReferenceMode::Setpoint`], with the rate, acceleration and jerk
    /// limits derived from the steering gear and the ship's K, T, α
    /// ([`ReferenceParams::limits`]) instead of `max_yaw_rate`, `max_yaw_accel`.
    ShipLimited = 3,
    /// Course change to `heading_setpoint` at the preset rate of turn `rate_of_turn`.
    RateOfTurn = 4,
    /// Course change to `heading_setpoint` at the preset turning radius
    /// `turn_radius`: rate of turn U/R with U the `speed` input.
    TurnRadius = 5,
}

impl ReferenceMode {
    /// The mode for its interface number 1 to 5.
    pub fn from_i32(v: i32) -> Option<ReferenceMode> {
        match v {
            1 => Some(ReferenceMode::Harmonic),
            2 => Some(ReferenceMode::Setpoint),
            3 => Some(ReferenceMode::ShipLimited),
            4 => Some(ReferenceMode::RateOfTurn),
            5 => Some(ReferenceMode::TurnRadius),
            _ => None,
        }
    }

    /// The interface number of the mode.
    pub const fn as_i32(self) -> i32 {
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
    /// Mode 3: the ship's rudder gain K (1/s); only |K| matters.
    pub ship_k: f64,
    /// Mode 3: the ship's time constant T (s).
    pub ship_t: f64,
    /// Mode 3: the ship's cubic coefficient α (s²/rad²) of H(r) = r + α·r³, ≥ 0.
    pub ship_alpha: f64,
    /// Mode 3: rudder angle limit δ_max of the steering gear (rad).
    pub rudder_limit: f64,
    /// Mode 3: rudder rate limit δ'_max of the steering gear (rad/s).
    pub rudder_rate_limit: f64,
    /// Mode 3: share ρ ∈ (0, 1] of δ_max and δ'_max the reference may use;
    /// the rest is left to the feedback.
    pub rudder_margin: f64,
    /// Mode 4: preset rate of turn (rad/s).
    pub rate_of_turn: f64,
    /// Mode 5: preset turning radius (m).
    pub turn_radius: f64,
}

/// The limits the setpoint filter enforces: |r_d| ≤ r_max, |a_d| ≤ a_max and
/// |ψ_d'''| ≤ j_max away from the rate band's knee.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FilterLimits {
    /// r_max (rad/s).
    pub max_yaw_rate: f64,
    /// a_max (rad/s²).
    pub max_yaw_accel: f64,
    /// j_max (rad/s³); infinite in mode 2.
    pub max_yaw_jerk: f64,
}

impl FilterLimits {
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
}

/// Rate, acceleration and jerk limits of a turn that needs at most ρ·δ_max of
/// rudder and ρ·δ'_max of rudder rate on the nominal ship T·r' + r + α·r³ = K·δ
/// (eq. R1–R3 of [`ReferenceParams::limits`]). Shared by the reference's mode 3
/// and law 4's yaw-rate command filter.
pub fn ship_limits(k: f64, t: f64, alpha: f64, rudder_limit: f64, rudder_rate_limit: f64, rho: f64) -> FilterLimits {
    let k = k.abs();
    let r_max = solve_cubic_rate(alpha, 0.5 * rho * k * rudder_limit);
    let slope = 1.0 + 3.0 * alpha * r_max * r_max; // H'(r_max)
    let rate_budget = rho * k * rudder_rate_limit; // |K|·ρ·δ'_max
    let a_max = (0.5 * rho * k * rudder_limit / t).min(0.5 * rate_budget / slope);
    let j_max = (rate_budget - slope * a_max) / t;
    FilterLimits { max_yaw_rate: r_max, max_yaw_accel: a_max, max_yaw_jerk: j_max }
}

/// The r ≥ 0 with r + α·r³ = c for c ≥ 0, α ≥ 0: Newton from r = c, which lies
/// right of the root of the convex H, so the iterates fall monotonically.
fn solve_cubic_rate(alpha: f64, c: f64) -> f64 {
    let mut r = c;
    for _ in 0..100 {
        let next = r - (r + alpha * r * r * r - c) / (1.0 + 3.0 * alpha * r * r);
        if next.partial_cmp(&r) != Some(std::cmp::Ordering::Less) {
            break;
        }
        r = next;
    }
    r
}

impl Default for ReferenceParams {
    /// [`ReferenceParams::PAPER`].
    fn default() -> Self {
        Self::PAPER
    }
}

impl ReferenceParams {
    /// Harmonic paper reference (A = 10°, P = 100 s, ψ_0 = 0). Filter values
    /// for setpoint mode: ω_n = 0.1 rad/s with ζ_n = 1 gives a 10° course
    /// change in about 60 s (the scale of the ship's T = 10 s);
    /// r_max = 1 °/s (60 °/min, an upper rate-of-turn setting of merchant
    /// autopilots) and a_max = 0.2 °/s² (full rate in 5 s, far below the
    /// ≈ 3 °/s² this ship reaches with 35° of rudder). The HeadingReference
    /// FMU's start values.
    pub const PAPER: Self = Self {
        mode: ReferenceMode::Harmonic,
        amplitude: 10.0_f64.to_radians(),
        period: 100.0,
        offset: 0.0,
        omega_n: 0.1,
        zeta_n: 1.0,
        max_yaw_rate: 1.0_f64.to_radians(),
        max_yaw_accel: 0.2_f64.to_radians(),
        heading_start: 0.0,
        ship_k: -0.95,
        ship_t: 10.31,
        ship_alpha: 81.75,
        rudder_limit: 35.0_f64.to_radians(),
        rudder_rate_limit: 2.3_f64.to_radians(),
        rudder_margin: 0.5,
        rate_of_turn: 0.5_f64.to_radians(),
        turn_radius: 1000.0,
    };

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
        finite("ship_K", self.ship_k)?;
        if self.ship_k == 0.0 {
            return Err("parameter ship_K = 0 must be nonzero (no rudder, no turn)".into());
        }
        positive("ship_T", self.ship_t)?;
        non_negative("ship_alpha", self.ship_alpha)?;
        positive("rudder_limit", self.rudder_limit)?;
        positive("rudder_rate_limit", self.rudder_rate_limit)?;
        positive("rudder_margin", self.rudder_margin)?;
        if self.rudder_margin > 1.0 {
            return Err(format!("parameter rudder_margin = {} must be <= 1", self.rudder_margin));
        }
        positive("rate_of_turn", self.rate_of_turn)?;
        positive("turn_radius", self.turn_radius)?;
        Ok(())
    }

    /// The limits in force. Modes 1 and 2: `max_yaw_rate`, `max_yaw_accel`,
    /// no jerk limit. Mode 3 derives them from the nominal ship
    /// T·r' + H(r) = K·δ, H(r) = r + α·r³, so that the rudder the reference
    /// itself needs, δ_ref = (T·a_d + H(r_d))/K, stays within ρ·δ_max and its
    /// rate δ'_ref = (T·j + H'(r_d)·a_d)/K within ρ·δ'_max:
    ///
    /// ```text
    /// H(r_max) = ½ρ|K|δ_max                      (R1) steady turn: half of ρ·δ_max
    /// a_max    = ½ρ|K|δ_max / T                  (R2) acceleration: the other half
    /// a_max   ← min(a_max, ½ρ|K|δ'_max / H'(r_max))
    /// j_max    = (ρ|K|δ'_max − H'(r_max)·a_max) / T  (R3) rudder rate
    /// ```
    ///
    /// Mode 4: r_max = `rate_of_turn`; mode 5: no fixed rate limit (it is
    /// speed/turn_radius); both with a_max = `max_yaw_accel`.
    pub fn limits(&self) -> FilterLimits {
        let max_yaw_rate = match self.mode {
            ReferenceMode::RateOfTurn => self.rate_of_turn,
            ReferenceMode::TurnRadius => f64::INFINITY,
            _ => self.max_yaw_rate,
        };
        if self.mode != ReferenceMode::ShipLimited {
            return FilterLimits { max_yaw_rate, max_yaw_accel: self.max_yaw_accel, max_yaw_jerk: f64::INFINITY };
        }
        ship_limits(
            self.ship_k,
            self.ship_t,
            self.ship_alpha,
            self.rudder_limit,
            self.rudder_rate_limit,
            self.rudder_margin,
        )
    }

    /// Filter right-hand side for the state `[ψ_d, r_d, a]` and setpoint ψ_r.
    fn filter_rhs(&self, lim: &FilterLimits, x: [f64; 3], psi_r: f64) -> [f64; 3] {
        let w = self.omega_n;
        let c = 2.0 * self.zeta_n + 1.0;
        let a = lim.applied_accel(x[1], x[2]);
        let jerk = w * w * w * (psi_r - x[0]) - c * w * w * x[1] - c * w * a;
        [x[1], a, clamp(jerk, -lim.max_yaw_jerk, lim.max_yaw_jerk)]
    }
}

impl ReferenceParams {
    /// The preset rate of turn (rad/s, ≥ 0) of modes 4 and 5 at the ship's
    /// `speed` (mode 5: U/R); modes 1–3 have none (0).
    pub fn preset_rate_of_turn(&self, speed: f64) -> f64 {
        match self.mode {
            ReferenceMode::RateOfTurn => self.rate_of_turn,
            ReferenceMode::TurnRadius => speed.max(0.0) / self.turn_radius,
            _ => 0.0,
        }
    }

    /// Right-hand side of the turn of modes 4 and 5 for the state
    /// `[ψ_d, r_d, a_d]`, setpoint ψ_r and preset rate R:
    ///
    /// ```text
    /// Δ  = ψ_r − ψ_d,   c = a_b/ω_n,   a_b = ½·a_max
    /// r* = sign(Δ)·min(R, √(2a_b|Δ| + c²) − c)          braking curve
    /// a* = clamp(4ω_n·(r* − r_d), ±a_max)
    /// ψ_d' = r_d,  r_d' = a_d,  a_d' = 16ω_n·(a* − a_d)
    /// ```
    ///
    /// r* cruises at R and decelerates at a_b (half of a_max, the margin for
    /// the lags), with slope ω_n at Δ = 0: the final approach is linear with
    /// the real poles of s³ + 16ω·s² + 64ω²·s + 64ω³ (−1.53ω, −4.0ω,
    /// −10.5ω), so ψ_d does not overshoot the setpoint. |a_d| ≤ a_max, and
    /// r_d rises to R without overshoot (critically damped).
    fn turn_rhs(&self, x: [f64; 3], psi_r: f64, rate: f64) -> [f64; 3] {
        let w = self.omega_n;
        let a_b = 0.5 * self.max_yaw_accel;
        let c = a_b / w;
        let gap = psi_r - x[0];
        let braking = math::sqrt(2.0 * a_b * gap.abs() + c * c) - c;
        let r_target = braking.min(rate).copysign(gap);
        let a_target = clamp(4.0 * w * (r_target - x[1]), -self.max_yaw_accel, self.max_yaw_accel);
        [x[1], x[2], 16.0 * w * (a_target - x[2])]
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
    /// `params.limits()`, computed once.
    pub limits: FilterLimits,
    /// Mode 5: the ship's speed U (m/s), an input held over a step.
    #[serde(default)]
    pub speed: f64,
}

impl HeadingReference {
    /// A reference at rest at `heading_start`.
    pub fn new(params: ReferenceParams) -> Self {
        let heading = params.heading_start;
        let limits = params.limits();
        Self { params, heading, yaw_rate: 0.0, yaw_accel: 0.0, limits, speed: 0.0 }
    }

    /// (ψ_d, r_d, a_d) at time `t`, the reference's current time. Harmonic
    /// mode evaluates the analytic signal at `t`; setpoint mode returns the
    /// filter state (which is at `t`).
    pub fn outputs(&self, t: f64) -> (f64, f64, f64) {
        let p = &self.params;
        match p.mode {
            ReferenceMode::Harmonic => {
                let w = 2.0 * std::f64::consts::PI / p.period;
                let (s, c) = math::sin_cos(w * t);
                (p.offset + p.amplitude * s, p.amplitude * w * c, -p.amplitude * w * w * s)
            }
            ReferenceMode::Setpoint | ReferenceMode::ShipLimited => {
                (self.heading, self.yaw_rate, self.limits.applied_accel(self.yaw_rate, self.yaw_accel))
            }
            ReferenceMode::RateOfTurn | ReferenceMode::TurnRadius => (self.heading, self.yaw_rate, self.yaw_accel),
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
        let lim = &self.limits;
        let mut x = [self.heading, self.yaw_rate, self.yaw_accel];
        let axpy = |x: [f64; 3], s: f64, k: [f64; 3]| [x[0] + s * k[0], x[1] + s * k[1], x[2] + s * k[2]];
        if matches!(p.mode, ReferenceMode::RateOfTurn | ReferenceMode::TurnRadius) {
            if !self.speed.is_finite() {
                return Err(format!("input speed = {} is not finite", self.speed));
            }
            let rate = p.preset_rate_of_turn(self.speed);
            for i in 0..n {
                let k1 = p.turn_rhs(x, heading_setpoint, rate);
                let k2 = p.turn_rhs(axpy(x, 0.5 * hs, k1), heading_setpoint, rate);
                let k3 = p.turn_rhs(axpy(x, 0.5 * hs, k2), heading_setpoint, rate);
                let k4 = p.turn_rhs(axpy(x, hs, k3), heading_setpoint, rate);
                for j in 0..3 {
                    x[j] += hs / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
                }
                // The lags keep |a_d| ≤ a_max and r_d below R; the clamps
                // only remove round-off.
                x[2] = clamp(x[2], -p.max_yaw_accel, p.max_yaw_accel);
                if p.mode == ReferenceMode::RateOfTurn {
                    x[1] = clamp(x[1], -rate, rate);
                }
                if !x.iter().all(|v| v.is_finite()) {
                    return Err(format!("reference state became non-finite at t={}", t + (i + 1) as f64 * hs));
                }
            }
            [self.heading, self.yaw_rate, self.yaw_accel] = x;
            return Ok(());
        }
        for i in 0..n {
            let k1 = p.filter_rhs(lim, x, heading_setpoint);
            let k2 = p.filter_rhs(lim, axpy(x, 0.5 * hs, k1), heading_setpoint);
            let k3 = p.filter_rhs(lim, axpy(x, 0.5 * hs, k2), heading_setpoint);
            let k4 = p.filter_rhs(lim, axpy(x, hs, k3), heading_setpoint);
            for j in 0..3 {
                x[j] += hs / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
            // Guarantees of the limits: RK4 does not overshoot the band for
            // k_b·h ≤ 0.5, the clamps only remove round-off; the projection
            // of the internal acceleration is the anti-windup.
            x[1] = clamp(x[1], -lim.max_yaw_rate, lim.max_yaw_rate);
            x[2] = lim.applied_accel(x[1], x[2]);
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
        if self.limits != p.limits() {
            return Err("state limits do not follow from the parameters".into());
        }
        if !(self.speed.is_finite() && self.speed >= 0.0) {
            return Err(format!("input speed = {} must be finite and >= 0", self.speed));
        }
        if self.yaw_rate.abs() > self.limits.max_yaw_rate * (1.0 + 1e-12) {
            return Err(format!(
                "state yaw_rate = {} exceeds max_yaw_rate = {}",
                self.yaw_rate, self.limits.max_yaw_rate
            ));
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
        assert_eq!(ReferenceMode::from_i32(3), Some(ReferenceMode::ShipLimited));
        assert_eq!(ReferenceMode::from_i32(4), Some(ReferenceMode::RateOfTurn));
        assert_eq!(ReferenceMode::from_i32(5), Some(ReferenceMode::TurnRadius));
        assert_eq!(ReferenceMode::from_i32(6), None);
        assert_eq!(ReferenceMode::from_i32(0), None);
        assert_eq!(ReferenceMode::Setpoint.as_i32(), 2);
        assert_eq!(ReferenceMode::TurnRadius.as_i32(), 5);
    }

    #[test]
    fn harmonic_is_exact_and_consistent() {
        let r = HeadingReference::new(ReferenceParams::default());
        let a = 10.0_f64.to_radians();
        let w = 2.0 * std::f64::consts::PI / 100.0;
        for t in [0.0, 12.345, 25.0, 149.99] {
            let (psi, rd, ad) = r.outputs(t);
            assert!((psi - a * math::sin(w * t)).abs() < 1e-15);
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

    #[test]
    fn ship_limited_mode_keeps_the_reference_rudder_within_the_margin() {
        let p = ReferenceParams { mode: ReferenceMode::ShipLimited, ..Default::default() };
        let lim = p.limits();
        let (k, t, a, rho) = (p.ship_k.abs(), p.ship_t, p.ship_alpha, p.rudder_margin);
        let h = |r: f64| r + a * r * r * r;
        // (R1)–(R3) hold with equality where they bind.
        assert!((h(lim.max_yaw_rate) - 0.5 * rho * k * p.rudder_limit).abs() < 1e-15);
        let slope = 1.0 + 3.0 * a * math::powi(lim.max_yaw_rate, 2);
        assert!((t * lim.max_yaw_jerk + slope * lim.max_yaw_accel - rho * k * p.rudder_rate_limit).abs() < 1e-15);
        assert!(lim.max_yaw_jerk > 0.0 && lim.max_yaw_accel <= 0.5 * rho * k * p.rudder_limit / t);
        // A 90° change: the rudder the reference itself needs stays within ρ·δ_max,
        // and its rate within ρ·δ'_max except at the rate band's knee.
        let mut r = HeadingReference::new(p.clone());
        let dt = 0.01;
        let (mut worst_d, mut worst_rate, mut prev) = (0.0_f64, 0.0_f64, None::<f64>);
        for i in 0..20_000 {
            let (_, rd, ad) = r.outputs(i as f64 * dt);
            assert!(rd.abs() <= lim.max_yaw_rate && ad.abs() <= lim.max_yaw_accel);
            let d = (t * ad + h(rd)) / k;
            worst_d = worst_d.max(d.abs());
            if let Some(last) = prev {
                worst_rate = worst_rate.max(((d - last) / dt).abs());
            }
            prev = Some(d);
            r.step(i as f64 * dt, dt, 90.0_f64.to_radians()).unwrap();
        }
        let (d_share, rate_share) = (worst_d / p.rudder_limit, worst_rate / p.rudder_rate_limit);
        println!("reference rudder: {:.3} of δ_max, rate {:.3} of δ'_max", d_share, rate_share);
        assert!(d_share <= rho * (1.0 + 1e-9));
        assert!(rate_share <= 1.0, "the knee must stay inside the gear's rate");
        assert!((r.outputs(200.0).0 - 90.0_f64.to_radians()).abs() < 1e-3);
    }

    /// Runs a turn of mode 4 or 5 to `setpoint` at `speed`, checking the
    /// limits at every sample; returns (t, ψ_d, r_d, a_d).
    fn turn(p: &ReferenceParams, setpoint: f64, speed: f64, t_end: f64) -> Vec<(f64, f64, f64, f64)> {
        let mut r = HeadingReference::new(p.clone());
        r.speed = speed;
        let rate = p.preset_rate_of_turn(speed);
        let n = (t_end / 0.01).round() as usize;
        let mut out = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let t = k as f64 * 0.01;
            let (psi, rd, ad) = r.outputs(t);
            assert!(rd.abs() <= rate * (1.0 + 1e-12), "r_d = {rd} beyond the preset {rate}");
            assert!(ad.abs() <= p.max_yaw_accel, "a_d = {ad}");
            out.push((t, psi, rd, ad));
            r.step(t, 0.01, setpoint).unwrap();
        }
        out
    }

    #[test]
    fn turns_at_the_preset_rate_without_overshoot() {
        let p = ReferenceParams { mode: ReferenceMode::RateOfTurn, ..Default::default() };
        let rate = p.rate_of_turn;
        for deg in [-90.0_f64, -10.0, 5.0, 10.0, 30.0, 90.0, 180.0] {
            let sp = deg.to_radians();
            let traj = turn(&p, sp, 0.0, 40.0 + 1.5 * deg.abs() / rate.to_degrees());
            let overshoot = traj.iter().map(|s| (s.1 - sp) * sp.signum()).fold(f64::MIN, f64::max);
            let peak = traj.iter().map(|s| s.2.abs()).fold(0.0, f64::max);
            let last = traj.last().unwrap();
            println!("{deg}°: overshoot {:.2e} rad, peak rate {:.4} of the preset", overshoot, peak / rate);
            assert!(overshoot <= 1e-9, "{deg}°: ψ_d overshoots by {overshoot}");
            assert!((last.1 - sp).abs() < 1e-3, "{deg}°: ends at {}", last.1);
            if deg.abs() >= 30.0 {
                // A long turn cruises at the preset rate.
                let at_rate = traj.iter().filter(|s| (s.2.abs() - rate).abs() < 1e-6 * rate).count();
                assert!(at_rate as f64 * 0.01 > 0.5 * (deg.abs().to_radians() / rate - 20.0), "{deg}°: {at_rate}");
            }
            // ψ_d, r_d, a_d are derivatives of each other.
            for w in traj.windows(3) {
                assert!(((w[2].1 - w[0].1) / 0.02 - w[1].2).abs() < 1e-6);
                assert!(((w[2].2 - w[0].2) / 0.02 - w[1].3).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn turns_at_the_preset_radius_follow_the_speed() {
        let p = ReferenceParams { mode: ReferenceMode::TurnRadius, turn_radius: 800.0, ..Default::default() };
        let traj = turn(&p, 2.0, 8.0, 400.0);
        // 2 rad at 0.01 rad/s: cruising from ≈ 10 s until braking ≈ 0.26 rad before the end.
        let cruise = traj.iter().filter(|s| s.0 > 50.0 && s.0 < 150.0).map(|s| s.2);
        for rd in cruise {
            assert!((rd - 0.01).abs() < 1e-9, "r_d = {rd}, U/R = 0.01");
        }
        // No speed, no turn.
        let still = turn(&p, 1.0, 0.0, 50.0);
        assert!(still.iter().all(|s| s.1 == 0.0));
        let mut r = HeadingReference::new(p);
        r.speed = f64::NAN;
        assert!(r.step(0.0, 0.01, 1.0).unwrap_err().contains("speed"));
        assert!(r.validate_state().is_err());
    }
}
