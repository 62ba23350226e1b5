//! Law 4's command filters and compensating signals (docs/law4.md, eq. C1,
//! C6, C7): the virtual controls r_c⁰ (yaw rate) and δ⁰ (rudder) pass
//! critically damped filters limited in magnitude and rate, and χ1, χ2 carry
//! what the limits removed, so that the errors the law and the tuning act on
//! stay free of the saturation.

use super::{ControllerInputs, ControllerParams};
use crate::{clamp, math};

/// Law 4's heading feedback s(x) (C1) and its potential V_e(x) = (1/ν)∫₀ˣ s
/// (C10), odd in x. Its pieces for x ≥ 0, each ending where the next begins:
/// λx up to the knee x_k (small errors keep the paper's λ), then a slope λ_h
/// (a larger error is taken out faster; λ_h = λ with the wave filter on), then
/// from where s·s' would exceed a = share·a_max the curve
/// s² = s_1² + 2a(x − x_1) of a constant deceleration a, so that an error is
/// taken out no faster than the yaw-rate filter can stop the turn, and last
/// r_max. s is continuous and non-decreasing, with
/// x·s(x) > 0 for x ≠ 0 and s' ≤ ν = max(λ, λ_h); V_e and the cross term
/// s/ν of (C5) are normalised by ν. ν = 0 is the limit s = 0, s/ν = x,
/// V_e = ½x².
#[derive(Clone, Copy, Debug)]
pub(super) struct Bounded {
    nu: f64,
    r_max: f64,
    /// Deceleration a (rad/s²) the heading stage may ask for.
    a: f64,
    /// The pieces: start x, s there, slope (NaN: the deceleration curve, 0: r_max).
    pieces: [(f64, f64, f64); 4],
}

impl Bounded {
    /// s with law 4's λ, λ_h, knee and the yaw-rate command limits `lim` (R1–R3).
    pub(super) fn with_limits(p: &ControllerParams, lim: &crate::FilterLimits) -> Self {
        let lambda = p.law4_heading_rate();
        // With the wave filter the law acts on an estimate of bandwidth ω_o (0.11–0.28 rad/s on the
        // ships here): a heading stage as fast as λ_h would outrun it, so it keeps λ throughout.
        let lambda_h = if p.wave_filter.enabled { lambda } else { p.law4_lambda };
        let (r_max, a) = (lim.max_yaw_rate, p.law4_deceleration_share * lim.max_yaw_accel);
        let mut pieces = [(f64::INFINITY, r_max, 0.0); 4];
        let (mut x, mut sx) = (0.0, 0.0);
        let mut n = 0;
        // The linear pieces, each cut where s reaches r_max or s·s' reaches a.
        for (slope, end) in [(lambda, p.law4_knee), (lambda_h, f64::INFINITY)] {
            if slope <= 0.0 || sx >= r_max || slope * sx >= a {
                continue;
            }
            let stop = ((r_max.min(a / slope) - sx) / slope + x).min(end.max(x));
            if stop > x {
                pieces[n] = (x, sx, slope);
                n += 1;
                sx += slope * (stop - x);
                x = stop;
            }
        }
        if sx < r_max && sx > 0.0 {
            pieces[n] = (x, sx, f64::NAN);
            n += 1;
            x += (r_max * r_max - sx * sx) / (2.0 * a);
        }
        pieces[n] = (x, r_max, 0.0);
        Self { nu: lambda.max(lambda_h), r_max, a, pieces }
    }

    /// The piece that holds u ≥ 0.
    fn piece(&self, u: f64) -> (f64, f64, f64) {
        let mut k = self.pieces[0];
        for q in self.pieces.iter().skip(1) {
            if u >= q.0 {
                k = *q;
            } else {
                break;
            }
        }
        k
    }

    /// s(x) (C1).
    pub(super) fn s(&self, x: f64) -> f64 {
        if self.nu == 0.0 {
            return 0.0;
        }
        let u = x.abs();
        let (x0, s0, slope) = self.piece(u);
        let m = if slope.is_nan() { math::sqrt(s0 * s0 + 2.0 * self.a * (u - x0)) } else { s0 + slope * (u - x0) };
        m.min(self.r_max).copysign(x)
    }

    /// s'(x), for the yaw-rate command's derivative in a seaway: the slope of the
    /// piece that holds |x| (a/s on the deceleration curve, 0 at r_max).
    pub(super) fn slope(&self, x: f64) -> f64 {
        if self.nu == 0.0 {
            return 0.0;
        }
        let u = x.abs();
        let (_, _, slope) = self.piece(u);
        let s = self.s(u);
        if s >= self.r_max {
            0.0
        } else if slope.is_nan() {
            self.a / s
        } else {
            slope
        }
    }

    /// s(x)/ν, the cross term of (C5), finite at ν = 0.
    pub(super) fn s_over_nu(&self, x: f64) -> f64 {
        if self.nu == 0.0 { x } else { self.s(x) / self.nu }
    }

    /// V_e(x) = (1/ν)∫₀ˣ s, piece by piece (the deceleration curve's integral is (s³ − s0³)/(3a)).
    pub(super) fn potential(&self, x: f64) -> f64 {
        if self.nu == 0.0 {
            return 0.5 * x * x;
        }
        let u = x.abs();
        let mut total = 0.0;
        for (i, &(x0, s0, slope)) in self.pieces.iter().enumerate() {
            if u <= x0 {
                break;
            }
            let end = self.pieces.get(i + 1).map_or(u, |q| q.0.min(u));
            let d = end - x0;
            total += if slope.is_nan() {
                let s1 = math::sqrt(s0 * s0 + 2.0 * self.a * d);
                (s1 * s1 * s1 - s0 * s0 * s0) / (3.0 * self.a)
            } else {
                s0 * d + 0.5 * slope * d * d
            };
        }
        total / self.nu
    }
}

/// The filter state [δ_f, δ_f', r_c, ṙ_c] and [χ1, χ2] before the first
/// sample: at the measured rudder and yaw rate (inside the limits), at rest, χ = 0.
pub(super) fn start(p: &ControllerParams, inp: &ControllerInputs, r_max: f64) -> ([f64; 4], [f64; 2]) {
    let m = p.filter_rudder_limit;
    ([clamp(inp.rudder_angle, -m, m), 0.0, clamp(inp.yaw_rate, -r_max, r_max), 0.0], [0.0; 2])
}

/// The yaw-rate command r_c⁰ = r_d + s(e) of a sample and its derivative
/// ṙ_c⁰ = a_d + s'(e)·(r_d − r), computed from the yaw rate r the law is given
/// (the wave filter's estimate r̂ in a seaway).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct RateCommand {
    pub value: f64,
    pub derivative: f64,
}

/// How the yaw-rate command filter (C2) follows r_c⁰: `gain` on the error
/// r_c⁰ − r_c plus `feedforward`·ṙ_c⁰, its derivative smoothed at 2·`omega`.
/// Without the wave filter: the critically damped filter at ω_f
/// (gain ½ω_f, no feedforward). In a seaway (wave filter on) the filter may
/// not be faster than the estimate ψ̂, r̂ it is fed: ψ̂' carries the
/// observer's innovation l₁·ỹ (compass noise and what is left of the waves),
/// and ω_f = 10 rad/s differentiates it into T·ṙ_c, which reaches δ⁰ with the
/// gain T/K (11 s² on the paper's ship, 589 s² on the Mariner). There r_c
/// follows the analytic derivative of r_c⁰, which needs the smooth r̂
/// instead of ψ̂', corrects toward r_c⁰ at ω_o/3 and smooths at 2·ω_o, with
/// ω_o the wave filter's bandwidth.
struct RateFollowing {
    gain: f64,
    feedforward: f64,
    omega: f64,
}

fn rate_following(p: &ControllerParams) -> RateFollowing {
    if p.wave_filter.enabled {
        let wo = p.wave_filter.gains(p.t).bandwidth;
        RateFollowing { gain: wo / 3.0, feedforward: 1.0, omega: wo }
    } else {
        RateFollowing { gain: 0.5 * p.filter_omega, feedforward: 0.0, omega: p.filter_omega }
    }
}

/// The filters (C6) driven over one sample `ts` by the held targets δ⁰ and
/// r_c⁰, and the compensating signals (C7) with e held, by forward Euler in
/// sub-steps short against the filter and the χ2 dynamics.
pub(super) fn advance(
    p: &ControllerParams,
    delta_0: f64,
    r_c0: RateCommand,
    e: f64,
    (filter, chi): ([f64; 4], [f64; 2]),
    ts: f64,
) -> ([f64; 4], [f64; 2]) {
    let (m, rate, w) = (p.filter_rudder_limit, p.filter_rudder_rate_limit, p.filter_omega);
    let lim = p.yaw_rate_command_limits();
    let delta_target = clamp(delta_0, -m, m);
    let r_target = clamp(r_c0.value, -lim.max_yaw_rate, lim.max_yaw_rate);
    let follow = rate_following(p);
    let feedforward = follow.feedforward * r_c0.derivative;
    let n = crate::substep_count(ts, p.filter_step_limit());
    let hs = ts / n as f64;
    let c2 = p.c2();
    let shape = Bounded::with_limits(p, &lim);
    let s_e = shape.s(e);
    let ([mut q1, mut q2, mut rc, mut rc_dot], [mut chi1, mut chi2]) = (filter, chi);
    for _ in 0..n {
        // (C6) critically damped, rate- and magnitude-limited:
        // q' = q_dot, q_dot' = 2ω(S_R(½ω(S_M(q⁰) − q)) − q_dot).
        let q2_target = clamp(0.5 * w * (delta_target - q1), -rate, rate);
        let rc_dot_target = clamp(feedforward + follow.gain * (r_target - rc), -lim.max_yaw_accel, lim.max_yaw_accel);
        // (C7) T·χ2' = −c2·χ2 − K(δ_f − δ⁰), χ1' = −(s(e) − s(e − χ1)) + χ2 − (r_c − r_c⁰)
        // (−λ·χ1 + … where s is linear), with e held over the sample.
        let chi2_dot = (-c2 * chi2 - p.k * (q1 - delta_0)) / p.t;
        let chi1_dot = -(s_e - shape.s(e - chi1)) + chi2 - (rc - r_c0.value);
        q1 = clamp(q1 + hs * q2, -m, m);
        q2 += hs * 2.0 * w * (q2_target - q2);
        rc = clamp(rc + hs * rc_dot, -lim.max_yaw_rate, lim.max_yaw_rate);
        rc_dot += hs * 2.0 * follow.omega * (rc_dot_target - rc_dot);
        chi1 += hs * chi1_dot;
        chi2 += hs * chi2_dot;
    }
    ([q1, q2, rc, rc_dot], [chi1, chi2])
}
