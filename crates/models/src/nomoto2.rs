//! Nomoto's second-order ship model with a first-order rudder servo
//! (Nomoto 1957; Fossen, *Handbook of Marine Craft Hydrodynamics and Motion
//! Control*, 2011, §7.2):
//!
//! ```text
//! T1·T2·r'' + (T1 + T2)·r' + r = K·(δ + T3·δ')        ψ' = r
//! T_E·δ' = δ_c − δ                 (with optional angle and rate limits)
//! ```
//!
//! Linear, so its step response is known in closed form
//! ([`Nomoto2Params::step_response`]); the first-order approximation for a
//! controller designed on `T·r' + r = K·δ` is `T = T1 + T2 − T3`.

use crate::{clamp, finite, positive, substep_count};
use serde::{Deserialize, Serialize};

/// Largest number of internal RK4 steps one call of [`Nomoto2Ship::step`] may take.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// Parameters of the ship and its steering gear.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Nomoto2Params {
    /// Rudder gain K (1/s); positive: starboard rudder gives starboard yaw.
    pub k: f64,
    /// First time constant T1 (s).
    pub t1: f64,
    /// Second time constant T2 (s).
    pub t2: f64,
    /// Zero time constant T3 (s).
    pub t3: f64,
    /// Rudder servo time constant T_E (s).
    pub t_e: f64,
    /// Whether the rudder angle (and the command it follows) is limited to ±`rudder_limit`.
    pub rudder_limit_enabled: bool,
    /// Rudder angle limit δ_max (rad).
    pub rudder_limit: f64,
    /// Whether the rudder rate is limited to ±`rudder_rate_limit`.
    pub rudder_rate_limit_enabled: bool,
    /// Rudder rate limit δ'_max (rad/s).
    pub rudder_rate_limit: f64,
    /// Largest internal RK4 step (s).
    pub internal_step: f64,
}

impl Nomoto2Params {
    /// A fast cargo ship of Fossen's textbook class (SPEC §9): K = 0.2 1/s,
    /// T1 = 30 s, T2 = 5 s, T3 = 10 s, T_E = 1 s; gear 35°, 2.3 °/s, off.
    pub const CARGO_SHIP: Nomoto2Params = Nomoto2Params {
        k: 0.2,
        t1: 30.0,
        t2: 5.0,
        t3: 10.0,
        t_e: 1.0,
        rudder_limit_enabled: false,
        rudder_limit: 35.0_f64.to_radians(),
        rudder_rate_limit_enabled: false,
        rudder_rate_limit: 2.3_f64.to_radians(),
        internal_step: 0.01,
    };

    /// Checks that the parameters describe a ship that can be integrated.
    pub fn validate(&self) -> Result<(), String> {
        finite("K", self.k)?;
        positive("T1", self.t1)?;
        positive("T2", self.t2)?;
        finite("T3", self.t3)?;
        if self.t3 < 0.0 {
            return Err(format!("parameter T3 = {} must be >= 0", self.t3));
        }
        positive("T_E", self.t_e)?;
        positive("rudder_limit", self.rudder_limit)?;
        positive("rudder_rate_limit", self.rudder_rate_limit)?;
        positive("internal_step", self.internal_step)
    }

    /// The time constant of Nomoto's first-order approximation, T1 + T2 − T3.
    pub fn first_order_time_constant(&self) -> f64 {
        self.t1 + self.t2 - self.t3
    }

    /// State derivative of `[ψ, r, r', δ]` for the command δ_c.
    pub fn rhs(&self, x: [f64; 4], delta_c: f64) -> [f64; 4] {
        let [_, r, r_dot, delta] = x;
        let delta_c =
            if self.rudder_limit_enabled { clamp(delta_c, -self.rudder_limit, self.rudder_limit) } else { delta_c };
        let mut delta_dot = (delta_c - delta) / self.t_e;
        if self.rudder_rate_limit_enabled {
            delta_dot = clamp(delta_dot, -self.rudder_rate_limit, self.rudder_rate_limit);
        }
        let r_ddot = (self.k * (delta + self.t3 * delta_dot) - (self.t1 + self.t2) * r_dot - r) / (self.t1 * self.t2);
        [r, r_dot, r_ddot, delta_dot]
    }

    /// Closed-form heading and yaw rate at time `t` after a rudder command
    /// step to `delta_c` from rest (ψ = r = r' = δ = 0), gear limits off:
    /// the partial fractions of K·(1 + T3·s) / (s·(1 + T1·s)(1 + T2·s)(1 + T_E·s)).
    /// Needs T1, T2, T_E distinct.
    pub fn step_response(&self, t: f64, delta_c: f64) -> (f64, f64) {
        let taus = [self.t1, self.t2, self.t_e];
        let (mut r, mut psi) = (1.0, t);
        for (i, &ti) in taus.iter().enumerate() {
            let others: f64 = taus.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, &tj)| 1.0 - tj / ti).product();
            let c = (1.0 - self.t3 / ti) / others;
            r -= c * crate::math::exp(-t / ti);
            psi -= c * ti * (1.0 - crate::math::exp(-t / ti));
        }
        (self.k * delta_c * psi, self.k * delta_c * r)
    }
}

/// The ship: parameters and the state at the current time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Nomoto2Ship {
    /// Ship and steering-gear parameters.
    pub params: Nomoto2Params,
    /// State `[ψ, r, r', δ]`: heading (rad), yaw rate (rad/s), yaw acceleration (rad/s²), rudder angle (rad).
    pub state: [f64; 4],
}

impl Nomoto2Ship {
    /// A ship at rest on the heading `heading0`.
    pub fn new(params: Nomoto2Params, heading0: f64) -> Self {
        Self { params, state: [heading0, 0.0, 0.0, 0.0] }
    }

    /// Checks the parameters and that the state is finite and within the gear's stops.
    pub fn validate_state(&self) -> Result<(), String> {
        self.params.validate()?;
        if let Some(v) = self.state.iter().find(|v| !v.is_finite()) {
            return Err(format!("state value {v} is not finite"));
        }
        if self.params.rudder_limit_enabled && self.state[3].abs() > self.params.rudder_limit * (1.0 + 1e-12) {
            return Err(format!("state rudder angle {} lies outside rudder_limit", self.state[3]));
        }
        Ok(())
    }

    /// Refuses a step that is not finite and positive or needs too many internal steps.
    pub fn check_step(&self, h: f64) -> Result<(), String> {
        crate::check_substeps(h, self.params.internal_step, MAX_SUBSTEPS)
    }

    /// Advances by `h` with classical RK4 in equal sub-steps no longer than
    /// `internal_step`, the command held (zero-order hold). On error the ship is unchanged.
    pub fn step(&mut self, h: f64, rudder_command: f64) -> Result<(), String> {
        self.check_step(h)?;
        if !rudder_command.is_finite() {
            return Err(format!("input rudder_command = {rudder_command} is not finite"));
        }
        let p = &self.params;
        let n = substep_count(h, p.internal_step);
        let hs = h / n as f64;
        let mut x = self.state;
        for _ in 0..n {
            let axpy = |x: [f64; 4], s: f64, k: [f64; 4]| std::array::from_fn(|j| x[j] + s * k[j]);
            let k1 = p.rhs(x, rudder_command);
            let k2 = p.rhs(axpy(x, 0.5 * hs, k1), rudder_command);
            let k3 = p.rhs(axpy(x, 0.5 * hs, k2), rudder_command);
            let k4 = p.rhs(axpy(x, hs, k3), rudder_command);
            x = std::array::from_fn(|j| x[j] + hs / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
            if p.rudder_limit_enabled {
                x[3] = clamp(x[3], -p.rudder_limit, p.rudder_limit);
            }
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(format!("state became non-finite: {x:?}"));
        }
        self.state = x;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_follows_the_closed_form_step_response() {
        let p = Nomoto2Params::CARGO_SHIP;
        let mut ship = Nomoto2Ship::new(p.clone(), 0.0);
        let delta_c = 10.0_f64.to_radians();
        let mut worst: f64 = 0.0;
        for k in 1..=40000 {
            ship.step(0.01, delta_c).unwrap();
            let (psi, r) = p.step_response(k as f64 * 0.01, delta_c);
            worst = worst.max((ship.state[0] - psi).abs()).max((ship.state[1] - r).abs());
        }
        assert!(worst < 1e-9, "RK4 vs closed form: {worst:e}");
        // Steady turn K·δ and the response moved, so the check is not vacuous.
        assert!((ship.state[1] - p.k * delta_c).abs() < 1e-6);
    }

    #[test]
    fn closed_form_starts_at_rest() {
        let p = Nomoto2Params::CARGO_SHIP;
        let (psi, r) = p.step_response(0.0, 0.1);
        assert!(psi.abs() < 1e-15 && r.abs() < 1e-15, "{psi} {r}");
    }
}
