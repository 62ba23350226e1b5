//! First-order nonlinear Nomoto ship with a first-order rudder servo
//! (paper eq. 3–5, SPEC §1).
//!
//! ```text
//! T·r' + r + α·r³ + Δ(ψ, r) + w = K·δ        ψ' = r          (3)
//! T_E·δ' = δ_c − δ                                            (4)
//! ```
//!
//! The paper's modelling error "Δ = ζ" depends on the controller's reference
//! and cannot live in a plant, so Δ is a state function
//! `Δ(ψ, r) = c_ψ·ψ + c_r·r + c_r3·r³`; the paper scenario uses c_r = −2
//! (an open-loop unstable ship). The disturbance w is an input plus a built-in
//! rectangular pulse.

use crate::{clamp, finite, positive, substep_count, time_tolerance};
use serde::{Deserialize, Serialize};

/// Largest number of internal RK4 steps one call of [`NomotoShip::step`] may
/// take (two more may be added where a pulse edge splits the step); a longer
/// step is refused rather than silently freezing the caller.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// Parameters of the ship, the steering gear and the built-in disturbance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NomotoParams {
    /// Rudder gain K (1/s) (eq. 3); negative is the paper's sign convention.
    pub k: f64,
    /// Time constant T (s) (eq. 3).
    pub t: f64,
    /// Cubic yaw-damping coefficient α (s²/rad²) (eq. 3; the paper's s/rad² is a typo).
    pub alpha: f64,
    /// Rudder servo time constant T_E (s) (eq. 4).
    pub t_e: f64,
    /// Modelling error coefficient c_ψ (1/s) of Δ = c_ψ·ψ + c_r·r + c_r3·r³.
    pub c_psi: f64,
    /// Modelling error coefficient c_r (-); −2 in the paper scenario.
    pub c_r: f64,
    /// Modelling error coefficient c_r3 (s²/rad²).
    pub c_r3: f64,
    /// Amplitude of the built-in rectangular yaw disturbance pulse (rad/s).
    pub disturbance_amplitude: f64,
    /// Time the pulse switches on (s) (inclusive).
    pub disturbance_start: f64,
    /// Time the pulse switches off (s) (exclusive).
    pub disturbance_end: f64,
    /// Whether the rudder angle (and the command it follows) is limited to ±`rudder_limit`.
    pub rudder_limit_enabled: bool,
    /// Rudder angle limit δ_max (rad).
    pub rudder_limit: f64,
    /// Whether the rudder rate is limited to ±`rudder_rate_limit`.
    pub rudder_rate_limit_enabled: bool,
    /// Rudder rate limit δ'_max (rad/s).
    pub rudder_rate_limit: f64,
    /// Largest internal RK4 step (s); each step is cut into equal sub-steps no longer than this.
    pub internal_step: f64,
}

impl Default for NomotoParams {
    /// [`NomotoParams::PAPER`].
    fn default() -> Self {
        Self::PAPER
    }
}

impl NomotoParams {
    /// The paper scenario (SPEC §4): the ship of [41], c_r = −2, a
    /// 1.5 °/s pulse for 50 s ≤ t < 51 s, steering-gear limits off.
    pub const PAPER: NomotoParams = NomotoParams {
        k: -0.95,
        t: 10.31,
        alpha: 81.75,
        t_e: 0.72,
        c_psi: 0.0,
        c_r: -2.0,
        c_r3: 0.0,
        disturbance_amplitude: 1.5_f64.to_radians(),
        disturbance_start: 50.0,
        disturbance_end: 51.0,
        rudder_limit_enabled: false,
        rudder_limit: 35.0_f64.to_radians(),
        rudder_rate_limit_enabled: false,
        rudder_rate_limit: 2.3_f64.to_radians(),
        internal_step: 0.01,
    };

    /// Checks that the parameters describe a plant that can be integrated;
    /// the message names the offending parameter and its value.
    pub fn validate(&self) -> Result<(), String> {
        finite("K", self.k)?;
        if self.k == 0.0 {
            return Err("parameter K = 0 must be nonzero (the rudder would have no effect)".into());
        }
        positive("T", self.t)?;
        finite("alpha", self.alpha)?;
        positive("T_E", self.t_e)?;
        finite("modeling_error_heading", self.c_psi)?;
        finite("modeling_error_yaw_rate", self.c_r)?;
        finite("modeling_error_yaw_rate3", self.c_r3)?;
        finite("disturbance_amplitude", self.disturbance_amplitude)?;
        finite("disturbance_start", self.disturbance_start)?;
        finite("disturbance_end", self.disturbance_end)?;
        if self.disturbance_end < self.disturbance_start {
            return Err(format!(
                "parameter disturbance_end = {} must be >= disturbance_start = {}",
                self.disturbance_end, self.disturbance_start
            ));
        }
        positive("rudder_limit", self.rudder_limit)?;
        positive("rudder_rate_limit", self.rudder_rate_limit)?;
        positive("internal_step", self.internal_step)?;
        Ok(())
    }

    /// The built-in rectangular pulse at time `t`: on for start ≤ t < end.
    pub fn pulse(&self, t: f64) -> f64 {
        if t >= self.disturbance_start && t < self.disturbance_end { self.disturbance_amplitude } else { 0.0 }
    }

    /// Modelling error Δ(ψ, r) = c_ψ·ψ + c_r·r + c_r3·r³ (replaces the paper's "Δ = ζ").
    pub fn modeling_error(&self, psi: f64, r: f64) -> f64 {
        self.c_psi * psi + self.c_r * r + self.c_r3 * r * r * r
    }

    /// Right-hand side of eq. (3)–(4) with the steering gear, for the state
    /// `[ψ, r, δ]`, command δ_c and total disturbance w (input + pulse).
    pub fn rhs(&self, state: [f64; 3], delta_c: f64, w: f64) -> [f64; 3] {
        let [psi, r, delta] = state;
        // The rudder cannot be commanded past its stops, so the servo follows
        // the clamped command and δ settles at the limit at most.
        let delta_c =
            if self.rudder_limit_enabled { clamp(delta_c, -self.rudder_limit, self.rudder_limit) } else { delta_c };
        // (4): T_E·δ' = δ_c − δ, with the steering-gear rate limit.
        let mut delta_dot = (delta_c - delta) / self.t_e;
        if self.rudder_rate_limit_enabled {
            delta_dot = clamp(delta_dot, -self.rudder_rate_limit, self.rudder_rate_limit);
        }
        // (3): T·r' = K·δ − r − α·r³ − Δ(ψ, r) − w.
        let r_dot = (self.k * delta - r - self.alpha * r * r * r - self.modeling_error(psi, r) - w) / self.t;
        [r, r_dot, delta_dot]
    }
}

/// The ship: parameters and the state (ψ, r, δ) at the current time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NomotoShip {
    /// Ship, steering-gear and disturbance parameters.
    pub params: NomotoParams,
    /// Heading ψ (rad).
    pub heading: f64,
    /// Yaw rate r = ψ' (rad/s).
    pub yaw_rate: f64,
    /// Rudder angle δ (rad).
    pub rudder_angle: f64,
}

impl NomotoShip {
    /// A ship with the given parameters and start state ψ(0), r(0), δ(0).
    pub fn new(params: NomotoParams, heading0: f64, yaw_rate0: f64, rudder0: f64) -> Self {
        Self { params, heading: heading0, yaw_rate: yaw_rate0, rudder_angle: rudder0 }
    }

    /// The state `[ψ, r, δ]`.
    pub fn state(&self) -> [f64; 3] {
        [self.heading, self.yaw_rate, self.rudder_angle]
    }

    /// State derivative at time `t` (the pulse is evaluated at `t` and added
    /// to the input disturbance `w`), so tests can build their own integrator.
    pub fn derivatives(&self, t: f64, state: [f64; 3], delta_c: f64, w: f64) -> [f64; 3] {
        self.params.rhs(state, delta_c, w + self.params.pulse(t))
    }

    /// Checks the parameters and that the state is finite (e.g. after
    /// deserialising a saved state).
    pub fn validate_state(&self) -> Result<(), String> {
        self.params.validate()?;
        for (name, v) in [("heading", self.heading), ("yaw_rate", self.yaw_rate), ("rudder_angle", self.rudder_angle)] {
            if !v.is_finite() {
                return Err(format!("state {name} = {v} is not finite"));
            }
        }
        if self.params.rudder_limit_enabled && self.rudder_angle.abs() > self.params.rudder_limit * (1.0 + 1e-12) {
            return Err(format!(
                "state rudder_angle = {} lies outside the enabled rudder_limit = {}",
                self.rudder_angle, self.params.rudder_limit
            ));
        }
        Ok(())
    }

    /// Refuses a communication step that is not finite and positive or that
    /// would need more than [`MAX_SUBSTEPS`] internal steps.
    pub fn check_step(&self, h: f64) -> Result<(), String> {
        crate::check_substeps(h, self.params.internal_step, MAX_SUBSTEPS)
    }

    /// Advances the ship from `t` to `t + h` with classical RK4, the rudder
    /// command and the input disturbance held constant (zero-order hold).
    ///
    /// The step is split at pulse edges strictly inside (t, t + h) and each
    /// piece is cut into equal sub-steps no longer than `internal_step`, so
    /// the pulse is constant within every RK4 step and any sequence of step
    /// sizes gives the same trajectory to RK4 accuracy. On error the ship is
    /// unchanged.
    ///
    /// The parameters must have passed `validate()`: they are not re-checked
    /// on this hot path (an invalid one shows up as a refused non-finite state).
    pub fn step(&mut self, t: f64, h: f64, rudder_command: f64, yaw_disturbance: f64) -> Result<(), String> {
        let p = &self.params;
        self.check_step(h)?;
        if !t.is_finite() {
            return Err(format!("time t = {t} is not finite"));
        }
        if !rudder_command.is_finite() {
            return Err(format!("input rudder_command = {rudder_command} is not finite"));
        }
        if !yaw_disturbance.is_finite() {
            return Err(format!("input yaw_disturbance = {yaw_disturbance} is not finite"));
        }

        // Segment boundaries: t, the pulse edges strictly inside, t + h.
        let t_end = t + h;
        let tol = time_tolerance(t);
        let mut bounds = [t, t_end, t_end, t_end];
        let mut nb = 1;
        for edge in [p.disturbance_start, p.disturbance_end] {
            if edge > t + tol && edge < t_end - tol && edge > bounds[nb - 1] {
                bounds[nb] = edge;
                nb += 1;
            }
        }
        bounds[nb] = t_end;

        let mut x = self.state();
        for seg in 0..nb {
            let (a, b) = (bounds[seg], bounds[seg + 1]);
            // Piecewise-constant pulse: its value inside this segment.
            let w = yaw_disturbance + p.pulse(0.5 * (a + b));
            let n = substep_count(b - a, p.internal_step);
            let hs = (b - a) / n as f64;
            for i in 0..n {
                x = rk4(p, x, hs, rudder_command, w);
                if p.rudder_limit_enabled {
                    // RK4 follows the clamped command without overshoot for
                    // h < T_E; the clamp only removes round-off at the stop.
                    x[2] = clamp(x[2], -p.rudder_limit, p.rudder_limit);
                }
                if !(x[0].is_finite() && x[1].is_finite() && x[2].is_finite()) {
                    let ti = a + (i + 1) as f64 * hs;
                    return Err(format!(
                        "state became non-finite at t={ti} (heading={}, yaw_rate={}, rudder_angle={})",
                        x[0], x[1], x[2]
                    ));
                }
            }
        }
        [self.heading, self.yaw_rate, self.rudder_angle] = x;
        Ok(())
    }
}

/// One classical fourth-order Runge–Kutta step of eq. (5) with δ_c and w constant.
fn rk4(p: &NomotoParams, x: [f64; 3], h: f64, delta_c: f64, w: f64) -> [f64; 3] {
    let add = |x: [f64; 3], k: [f64; 3], s: f64| [x[0] + s * k[0], x[1] + s * k[1], x[2] + s * k[2]];
    let k1 = p.rhs(x, delta_c, w);
    let k2 = p.rhs(add(x, k1, 0.5 * h), delta_c, w);
    let k3 = p.rhs(add(x, k2, 0.5 * h), delta_c, w);
    let k4 = p.rhs(add(x, k3, h), delta_c, w);
    let mut out = x;
    for i in 0..3 {
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent fixed-step RK4 on `derivatives`, written separately from
    /// the crate's integrator. The fine grid contains the pulse edges and
    /// every stage takes the pulse at the fine step's midpoint, so the
    /// reference has no edge error of its own.
    fn reference_rk4(ship: &NomotoShip, t0: f64, t1: f64, h: f64, delta_c: f64) -> [f64; 3] {
        let n = ((t1 - t0) / h).round() as usize;
        let f = |t: f64, x: [f64; 3]| ship.derivatives(t, x, delta_c, 0.0);
        let axpy = |x: [f64; 3], s: f64, k: [f64; 3]| std::array::from_fn(|j| x[j] + s * k[j]);
        let mut x = ship.state();
        for i in 0..n {
            let t = t0 + i as f64 * h;
            let tm = t + 0.5 * h;
            let k1 = f(tm, x);
            let k2 = f(tm, axpy(x, 0.5 * h, k1));
            let k3 = f(tm, axpy(x, 0.5 * h, k2));
            let k4 = f(tm, axpy(x, h, k3));
            x = std::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        }
        x
    }

    /// A parameter name and a change that makes it invalid.
    type Mutation = (&'static str, fn(&mut NomotoParams));

    fn max_diff(a: [f64; 3], b: [f64; 3]) -> f64 {
        (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn defaults_are_the_paper_scenario() {
        let p = NomotoParams::default();
        assert!(p.validate().is_ok());
        assert!((p.disturbance_amplitude - 0.026180).abs() < 1e-6);
        assert_eq!((p.k, p.t, p.alpha, p.t_e, p.c_r), (-0.95, 10.31, 81.75, 0.72, -2.0));
        assert!(!p.rudder_limit_enabled && !p.rudder_rate_limit_enabled);
    }

    #[test]
    fn rk4_matches_fine_independent_integration() {
        let p = NomotoParams { disturbance_amplitude: 0.0, ..Default::default() };
        let ship0 = NomotoShip::new(p, 0.1, 0.0, 0.0);
        let delta_c = 10.0_f64.to_radians();
        let fine = reference_rk4(&ship0, 0.0, 30.0, 1e-4, delta_c);
        let mut ship = ship0.clone();
        for k in 0..3000 {
            ship.step(k as f64 * 0.01, 0.01, delta_c, 0.0).unwrap();
        }
        let d = max_diff(ship.state(), fine);
        println!("RK4(0.01) vs RK4(1e-4) over 30 s: {d:e}");
        assert!(d < 1e-6, "difference {d}");
        // The response actually moved, so the comparison is not vacuous.
        assert!(ship.yaw_rate.abs() > 0.01);
    }

    #[test]
    fn pulse_response_matches_fine_integration() {
        let ship0 = NomotoShip::new(NomotoParams::default(), 0.0, 0.0, 0.0);
        let fine = reference_rk4(&ship0, 0.0, 60.0, 1e-4, 0.0);
        let mut ship = ship0.clone();
        let mut t = 0.0;
        for k in 1..=600 {
            let t1 = k as f64 * 0.1;
            let h = t1 - t;
            ship.step(t, h, 0.0, 0.0).unwrap();
            t = t1;
        }
        // Steps of 0.7 s straddle both edges (49.7..50.4 and 50.4..51.1).
        let mut coarse = ship0.clone();
        for k in 0..85 {
            coarse.step(k as f64 * 0.7, 0.7, 0.0, 0.0).unwrap();
        }
        coarse.step(59.5, 0.5, 0.0, 0.0).unwrap();
        let dc = max_diff(coarse.state(), fine);
        println!("pulse: 0.7 s steps vs fine: {dc:e}");
        assert!(dc < 1e-7, "difference {dc}");
        let d = max_diff(ship.state(), fine);
        println!("pulse: 0.1 s steps vs fine: {d:e}");
        assert!(d < 1e-7, "difference {d}");
        assert!(ship.heading.abs() > 1e-3, "the pulse must have turned the ship");
    }

    #[test]
    fn irregular_steps_give_the_same_trajectory() {
        let base = NomotoShip::new(NomotoParams::default(), 0.2, 0.01, 0.0);
        let delta_c = -5.0_f64.to_radians();
        // Pattern of steps; common times are multiples of the pattern sum.
        let pattern = [0.003, 0.017, 0.25, 1.0, 0.03, 0.7];
        let period: f64 = pattern.iter().sum();
        let mut a = base.clone();
        let mut b = base.clone();
        let mut t = 0.0;
        let mut worst: f64 = 0.0;
        for cycle in 1..=30 {
            for h in pattern {
                a.step(t, h, delta_c, 0.0).unwrap();
                t += h;
            }
            let t_common = cycle as f64 * period;
            // b takes one step per cycle, starting where a's cycle began.
            b.step((cycle - 1) as f64 * period, period, delta_c, 0.0).unwrap();
            worst = worst.max(max_diff(a.state(), b.state()));
            assert!((t - t_common).abs() < 1e-9);
        }
        println!("irregular vs one-step-per-cycle: {worst:e}");
        assert!(worst < 1e-9, "difference {worst}");
        assert!(a.heading.abs() > 0.05, "trajectory crossed the pulse and moved");
    }

    #[test]
    fn one_step_equals_many_steps_exactly_for_round_ratios() {
        let base = NomotoShip::new(NomotoParams::default(), 0.1, 0.0, 0.0);
        let mut a = base.clone();
        let mut b = base.clone();
        a.step(0.0, 0.1, 0.2, 0.0).unwrap();
        for k in 0..10 {
            b.step(k as f64 * 0.01, 0.01, 0.2, 0.0).unwrap();
        }
        assert!(max_diff(a.state(), b.state()) < 1e-14);
    }

    #[test]
    fn edge_at_step_end_creates_no_sliver() {
        // 50.0 reached by accumulated 0.01 steps is 50.0000000000xx: the edge
        // lies within tolerance of the step end and must not split it.
        let mut ship = NomotoShip::new(NomotoParams::default(), 0.0, 0.0, 0.0);
        let mut t = 0.0;
        for _ in 0..5100 {
            ship.step(t, 0.01, 0.0, 0.0).unwrap();
            t += 0.01;
        }
        let mut exact = NomotoShip::new(NomotoParams::default(), 0.0, 0.0, 0.0);
        for k in 0..5100 {
            exact.step(k as f64 * 0.01, 0.01, 0.0, 0.0).unwrap();
        }
        assert!(max_diff(ship.state(), exact.state()) < 1e-12);
        // A pulse of 1 s at 1.5 °/s through T = 10.31 s gives a visible turn.
        assert!(ship.yaw_rate.abs() > 1e-3);
    }

    #[test]
    fn steering_gear_limits_hold() {
        let p = NomotoParams { rudder_limit_enabled: true, rudder_rate_limit_enabled: true, ..Default::default() };
        let lim = p.rudder_limit;
        let rate = p.rudder_rate_limit;
        let mut ship = NomotoShip::new(p, 0.0, 0.0, 0.0);
        let mut t = 0.0;
        let mut reached = false;
        for k in 0..4000 {
            // Hard-over commands beyond the stops, alternating every 30 s.
            let cmd = if (k / 1500) % 2 == 0 { 1.0 } else { -1.0 };
            let h = [0.01, 0.05, 0.013][k % 3];
            let before = ship.rudder_angle;
            ship.step(t, h, cmd, 0.0).unwrap();
            t += h;
            assert!(ship.rudder_angle.abs() <= lim, "|delta| = {} > {lim}", ship.rudder_angle);
            let r = (ship.rudder_angle - before).abs() / h;
            assert!(r <= rate * (1.0 + 1e-9), "rate {r} > {rate}");
            reached |= ship.rudder_angle.abs() > lim - 1e-6;
        }
        assert!(reached, "the rudder must reach the stop");
    }

    #[test]
    fn unlimited_rudder_exceeds_the_limit() {
        // Control case for the limit test: without limits the same command
        // drives δ beyond 35°, so the limit test is not vacuous.
        let mut ship = NomotoShip::new(NomotoParams::default(), 0.0, 0.0, 0.0);
        ship.step(0.0, 10.0, 1.0, 0.0).unwrap();
        assert!(ship.rudder_angle > 35.0_f64.to_radians());
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let cases: [Mutation; 8] = [
            ("K", |p| p.k = 0.0),
            ("T", |p| p.t = -1.0),
            ("T_E", |p| p.t_e = 0.0),
            ("alpha", |p| p.alpha = f64::NAN),
            ("internal_step", |p| p.internal_step = 0.0),
            ("rudder_limit", |p| p.rudder_limit = -0.1),
            ("rudder_rate_limit", |p| p.rudder_rate_limit = 0.0),
            ("disturbance_end", |p| p.disturbance_end = 10.0),
        ];
        for (name, f) in cases {
            let mut p = NomotoParams::default();
            f(&mut p);
            let err = p.validate().unwrap_err();
            assert!(err.contains(name), "{err} should name {name}");
            let mut ship = NomotoShip::new(p, 0.0, 0.0, 0.0);
            // Debug text, because NaN parameters make `==` false.
            let before = format!("{ship:?}");
            // step() does not re-validate (hot path): it must not panic, and
            // whatever it refuses leaves the object unchanged.
            if ship.step(0.0, 0.01, 0.0, 0.0).is_err() {
                assert_eq!(format!("{ship:?}"), before);
            }
        }
    }

    #[test]
    fn bad_steps_are_refused() {
        let ship = NomotoShip::new(NomotoParams::default(), 0.0, 0.0, 0.0);
        assert!(ship.check_step(0.0).is_err());
        assert!(ship.check_step(-0.01).is_err());
        assert!(ship.check_step(f64::NAN).is_err());
        assert!(ship.check_step(f64::INFINITY).is_err());
        assert!(ship.check_step(10_000.0).is_ok());
        let err = ship.check_step(10_000.01).unwrap_err();
        assert!(err.contains("1000001"), "{err}");
        let mut s = ship.clone();
        assert!(s.step(0.0, 0.01, f64::NAN, 0.0).unwrap_err().contains("rudder_command"));
        assert!(s.step(0.0, 0.01, 0.0, f64::INFINITY).unwrap_err().contains("yaw_disturbance"));
        assert!(s.step(f64::NAN, 0.01, 0.0, 0.0).is_err());
        assert_eq!(s, ship);
    }

    #[test]
    fn non_finite_result_leaves_the_ship_unchanged() {
        // A huge command with α < 0 (anti-damping) blows r up within the step.
        let p = NomotoParams { alpha: -1e6, ..Default::default() };
        let mut ship = NomotoShip::new(p, 0.0, 1.0, 0.5);
        let before = ship.clone();
        let err = ship.step(0.0, 100.0, 1e6, 0.0).unwrap_err();
        assert!(err.contains("non-finite"), "{err}");
        assert_eq!(ship, before);
    }
}
