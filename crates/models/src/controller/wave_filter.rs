//! Wave filter: a passive observer in the style of Fossen & Strand (1999)
//! that estimates the low-frequency heading ψ̂ and yaw rate r̂ from the
//! measured heading y = ψ + ψ_w (+ noise), with a weak correction from the
//! measured yaw rate y_r = r + ψ̇_w, so that the autopilot does not
//! answer the ship's first-order wave motion with rudder (MSC.64(67) Annex 3:
//! "prevent unnecessary rudder activity caused by the normal yaw motion of
//! the ship in a seaway").
//!
//! T. I. Fossen and J. P. Strand, "Passive nonlinear observer design for
//! ships using Lyapunov methods: full-scale experiments with a supply
//! vessel", Automatica 35(1):3–16, 1999; the heading-only form of Fossen,
//! *Handbook of Marine Craft Hydrodynamics and Motion Control* (2011), §11.4:
//!
//! ```text
//! ỹ    = y − ψ̂ − ξ̂₂
//! ξ̂₁'  = ξ̂₂ + k₁·ỹ                       k₁ = −2(ζ_n − λ)·ω_c/ω₀
//! ξ̂₂'  = −ω₀²·ξ̂₁ − 2λω₀·ξ̂₂ + k₂·ỹ       k₂ = 2ω₀·(ζ_n − λ)
//! ψ̂'   = r̂ + l₁·ỹ
//! r̂'   = (K·δ − b̂)/T + l₂·ỹ + l_r·(y_r − r̂ − ψ̂̇_w)    ψ̂̇_w = −ω₀²·ξ̂₁ − 2λω₀·ξ̂₂
//! b̂'   = −l₃·ỹ
//! ```
//!
//! The wave model (ω₀, λ) is the ship FMUs' (`wave_peak_frequency`,
//! `wave_damping`); with ζ_n > λ the wave part acts as a notch at ω₀. The
//! low-frequency part is the controller's nominal rudder gain K/T with a
//! bias b̂ (in the units of T·r', like the ships' disturbance) that takes up
//! the whole yaw damping r + α·r³ + Δ(ψ, r) and slow disturbances: the
//! observer then needs no damping model, which matters because the paper's
//! ship is open-loop unstable (c_r = −2) while the controller's nominal model
//! is stable. Gains: the three poles of the linearised heading/rate/bias
//! error at −ω_o (l₁ = 3ω_o, l₂ = 3ω_o², l₃ = ω_o³·T); the notch's ω_c is
//! l₁. By default (`derive_gains`) ω_o and l_r follow from the controller's
//! nominal T and the wave model's ω₀ (see [`WaveFilterParams::gains`]), so
//! that one switch suits ships as different as the paper's (T ≈ 10 s) and
//! the Mariner (T ≈ 64 s). Fossen & Strand's observer uses the compass alone; with it alone the
//! loop of the paper's gains on the unstable ship is not stable for any ω_o
//! (the linearised closed loop has a pole at +0.04 1/s), so the measured yaw
//! rate corrects r̂ with the small gain l_r against what the wave model
//! predicts of it (linearised closed loops of PD and law 1's gains on both
//! ships, c_r from −3 to 0: every pole left of −0.045 1/s at the start
//! values). The observer is integrated over each sample with y, y_r and the
//! measured rudder angle δ held (RK4, sub-steps ≤ 0.01 s); the law sees the
//! estimate at the sample, from the measurements up to the previous one.

use super::{ControllerInputs, ControllerParams};
use crate::{math, positive, substep_count};
use serde::{Deserialize, Serialize};

/// Longest internal step of the observer (s).
const MAX_STEP: f64 = 0.01;

/// Parameters of the wave filter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveFilterParams {
    /// Whether the law acts on the estimates ψ̂, r̂ instead of the measured heading and yaw rate.
    pub enabled: bool,
    /// Peak frequency ω₀ of the observer's wave model (rad/s).
    pub peak_frequency: f64,
    /// Relative damping λ of the observer's wave model (-).
    pub damping: f64,
    /// Relative damping ζ_n of the notch, > λ (-).
    pub notch_damping: f64,
    /// Bandwidth ω_o of the low-frequency estimate (rad/s), below ω₀.
    pub bandwidth: f64,
    /// Gain l_r of the yaw-rate correction (1/s), ≥ 0.
    pub rate_gain: f64,
    /// Whether ω_o and l_r are derived from the nominal T and ω₀
    /// ([`WaveFilterParams::gains`]) instead of `bandwidth` and `rate_gain`.
    pub derive_gains: bool,
}

/// The gains the observer runs with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Bandwidth ω_o of the low-frequency estimate (rad/s).
    pub bandwidth: f64,
    /// Relative damping ζ_n of the notch (-).
    pub notch_damping: f64,
    /// Gain l_r of the yaw-rate correction (1/s).
    pub rate_gain: f64,
}

impl WaveFilterParams {
    /// Off, with the gains derived from the nominal model
    /// ([`WaveFilterParams::gains`]). The explicit gains, used with
    /// `derive_gains = false`, are those hand-tuned for the paper's ship in the ships' typical seaway
    /// (ω₀ = 0.8 rad/s, λ = 0.1): ζ_n = 0.3, ω_o = 0.2 rad/s, l_r = 0.1 1/s,
    /// the best of a grid over ω_o ∈ [0.1, 0.3], ζ_n ∈ [0.3, 2],
    /// l_r ∈ [0, 0.2] for the linearised loops of PD and of law 1's gains
    /// with c_r ∈ {−3, −2, 0}: every pole left of −0.02 1/s, and the
    /// rudder-rate response to ψ_w over 0.5–1.2 rad/s cut to 13–15 % of the
    /// unfiltered law's. A slower, stable ship takes a slower, wider filter
    /// ([`WaveFilterParams::SLOW_SHIP`]).
    pub const OFF: WaveFilterParams = WaveFilterParams {
        enabled: false,
        peak_frequency: 0.8,
        damping: 0.1,
        notch_damping: 0.3,
        bandwidth: 0.2,
        rate_gain: 0.1,
        derive_gains: true,
    };

    /// The same grid's best for the Mariner (T ≈ 64 s, stable): ζ_n = 1,
    /// ω_o = 0.1 rad/s, no yaw-rate correction; every pole left of −0.04 1/s,
    /// the rudder-rate response to the waves cut to 2–3 %. Enabled.
    pub const SLOW_SHIP: WaveFilterParams = WaveFilterParams {
        enabled: true,
        peak_frequency: 0.8,
        damping: 0.1,
        notch_damping: 1.0,
        bandwidth: 0.1,
        rate_gain: 0.0,
        derive_gains: false,
    };

    /// The gains for a nominal time constant `t` (s). With `derive_gains`:
    ///
    /// ```text
    /// ω_o = √(ω₀ / T)      l_r = 1 / T      (ζ_n as set)
    /// ```
    ///
    /// Reason: the estimate must pass the low-frequency motion, whose scale is
    /// the ship's corner frequency 1/T (an autopilot's loop works at a few
    /// times it), and stop the waves at ω₀. The geometric mean of the two is
    /// equally far (the factor √(ω₀·T)) from both on a log scale: 0.28 rad/s
    /// for the paper's ship (T = 10.31 s), 0.11 rad/s for the Mariner
    /// (T = 64.45 s), in a seaway of ω₀ = 0.8 rad/s. The yaw-rate
    /// correction as strong as the ship's own linear damping 1/T gives the
    /// open-loop unstable paper ship the damping the loop needs (without it
    /// the linearised loop has a pole at +0.04 1/s), and stays weak on a slow
    /// ship, where a fixed 0.1 1/s would pass the wave yaw rate to the
    /// rudder (measured on the Mariner with ζ_n = 0.3, ω_o = 0.1 rad/s: the
    /// PD loop's rudder-rate cut is 69 % with l_r = 0, 35 % with
    /// l_r = 0.1 1/s). Hand tuning found the same region: ω_o = 0.2,
    /// l_r = 0.1 for the paper ship; ω_o = 0.1, l_r = 0 for the Mariner.
    pub fn gains(&self, t: f64) -> Gains {
        if self.derive_gains {
            Gains {
                bandwidth: math::sqrt(self.peak_frequency / t),
                notch_damping: self.notch_damping,
                rate_gain: 1.0 / t,
            }
        } else {
            Gains { bandwidth: self.bandwidth, notch_damping: self.notch_damping, rate_gain: self.rate_gain }
        }
    }

    /// With the filter enabled and derived gains, refuses a nominal T for
    /// which ω_o = √(ω₀/T) would not be below ω₀ (ω₀·T ≤ 1: the waves are
    /// not faster than the ship).
    pub fn validate_with(&self, t: f64) -> Result<(), String> {
        self.validate()?;
        if self.enabled && self.derive_gains && self.peak_frequency * t <= 1.0 {
            return Err(format!(
                "wave_filter_derive_gains: the derived bandwidth sqrt(wave_filter_peak_frequency / T) = {} is not below \
                 wave_filter_peak_frequency = {} (T = {t} s): the waves are not faster than the ship; set the gains \
                 with wave_filter_derive_gains = false",
                math::sqrt(self.peak_frequency / t),
                self.peak_frequency
            ));
        }
        Ok(())
    }

    /// Checks the parameters; the message names the offending one.
    pub fn validate(&self) -> Result<(), String> {
        positive("wave_filter_peak_frequency", self.peak_frequency)?;
        positive("wave_filter_damping", self.damping)?;
        positive("wave_filter_notch_damping", self.notch_damping)?;
        positive("wave_filter_bandwidth", self.bandwidth)?;
        crate::non_negative("wave_filter_rate_gain", self.rate_gain)?;
        if self.notch_damping <= self.damping {
            return Err(format!(
                "parameter wave_filter_notch_damping = {} must be > wave_filter_damping = {} (else there is no notch)",
                self.notch_damping, self.damping
            ));
        }
        if self.bandwidth >= self.peak_frequency {
            return Err(format!(
                "parameter wave_filter_bandwidth = {} must be below wave_filter_peak_frequency = {} (the estimate must not follow the waves)",
                self.bandwidth, self.peak_frequency
            ));
        }
        Ok(())
    }
}

impl Default for WaveFilterParams {
    /// [`WaveFilterParams::OFF`].
    fn default() -> Self {
        Self::OFF
    }
}

/// Observer state [ξ̂₁, ξ̂₂, ψ̂, r̂, b̂].
pub type State = [f64; 5];

/// The state at the first sample: ψ̂ = y, r̂ = 0, no wave, and the bias
/// that puts the model at rest (r̂' = 0): the filter is engaged on a steady
/// course. Not r̂ = y_r: in a seaway the measured yaw rate at one instant is
/// mostly the waves' (0.8 °/s RMS in the ships' typical sea, against a
/// low-frequency rate of 0 on a steady course), an error the estimate sheds
/// only at ω_o (in about 30 s on the Mariner) while the law answers it with
/// rudder: on the Mariner, whose damping H(r) = r + α·r³ has α = 15693 s²,
/// up to 8° the wrong way in the first seconds, a heading error of 5° and
/// an LF error over the wave study of 0.9–6.7° instead of 0.4–1.2° (law 4,
/// seeds 1–6). A ship that is turning when the filter starts costs the
/// estimate the same decay the other way.
pub(super) fn start(p: &ControllerParams, inp: &ControllerInputs) -> State {
    [0.0, 0.0, inp.heading, 0.0, p.k * inp.rudder_angle]
}

/// `inp` with the heading and yaw rate replaced by the estimates of `x`.
pub(super) fn estimated(inp: &ControllerInputs, x: &State) -> ControllerInputs {
    ControllerInputs { heading: x[2], yaw_rate: x[3], ..inp.clone() }
}

/// The observer's right-hand side for the measured heading y, yaw rate y_r
/// and rudder angle δ.
fn rhs(p: &ControllerParams, g: &Gains, x: &State, y: f64, y_r: f64, delta: f64) -> State {
    let f = &p.wave_filter;
    let (w0, lam, wo) = (f.peak_frequency, f.damping, g.bandwidth);
    let (l1, l2, l3) = (3.0 * wo, 3.0 * wo * wo, math::powi(wo, 3) * p.t);
    let k1 = -2.0 * (g.notch_damping - lam) * l1 / w0;
    let k2 = 2.0 * w0 * (g.notch_damping - lam);
    let [x1, x2, psi, r, b] = *x;
    let innovation = y - psi - x2;
    let wave_rate = -w0 * w0 * x1 - 2.0 * lam * w0 * x2;
    [
        x2 + k1 * innovation,
        wave_rate + k2 * innovation,
        r + l1 * innovation,
        (p.k * delta - b) / p.t + l2 * innovation + g.rate_gain * (y_r - r - wave_rate),
        -l3 * innovation,
    ]
}

/// The observer over one sample `ts` with the measured heading and rudder
/// angle of `inp` held, by RK4 in equal sub-steps ≤ 0.01 s.
pub(super) fn advance(p: &ControllerParams, x: &State, inp: &ControllerInputs, ts: f64) -> State {
    let n = substep_count(ts, MAX_STEP);
    let h = ts / n as f64;
    let (y, y_r, delta) = (inp.heading, inp.yaw_rate, inp.rudder_angle);
    let g = p.wave_filter.gains(p.t);
    let axpy = |x: &State, s: f64, k: &State| -> State { std::array::from_fn(|i| x[i] + s * k[i]) };
    let mut x = *x;
    for _ in 0..n {
        let k1 = rhs(p, &g, &x, y, y_r, delta);
        let k2 = rhs(p, &g, &axpy(&x, 0.5 * h, &k1), y, y_r, delta);
        let k3 = rhs(p, &g, &axpy(&x, 0.5 * h, &k2), y, y_r, delta);
        let k4 = rhs(p, &g, &axpy(&x, h, &k3), y, y_r, delta);
        x = std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> ControllerParams {
        ControllerParams {
            wave_filter: WaveFilterParams { enabled: true, ..WaveFilterParams::OFF },
            ..Default::default()
        }
    }

    /// Runs the observer on y(t) and y_r(t) with δ = 0 and returns (t, ψ̂, r̂) samples.
    fn run(p: &ControllerParams, y: impl Fn(f64) -> f64, y_r: impl Fn(f64) -> f64, t_end: f64) -> Vec<(f64, f64, f64)> {
        let ts = 0.01;
        let inp = |t: f64| ControllerInputs { heading: y(t), yaw_rate: y_r(t), ..Default::default() };
        let mut x = start(p, &inp(0.0));
        let n = (t_end / ts).round() as usize;
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let t = k as f64 * ts;
            out.push((t, x[2], x[3]));
            x = advance(p, &x, &inp(t), ts);
        }
        out
    }

    #[test]
    fn the_notch_removes_the_wave_frequency_and_passes_the_low_frequency() {
        // (filter, nominal T, largest share of the wave's heading and of its
        // rate that may reach ψ̂ and r̂): the explicit narrow notch (ζ_n = 0.3),
        // kept narrow for the loop's phase on the unstable ship, the slow
        // ship's wide one, and the derived gains (start values) for both ships.
        let start = WaveFilterParams { enabled: true, ..WaveFilterParams::OFF };
        let explicit = WaveFilterParams { derive_gains: false, ..start.clone() };
        for (filter, t, heading_share, rate_share) in [
            (explicit, 10.31, 0.3, 0.12),
            (WaveFilterParams::SLOW_SHIP, 10.31, 0.1, 0.03),
            (start.clone(), 10.31, 0.35, 0.15),
            (start, 64.45, 0.2, 0.05),
        ] {
            let p = ControllerParams { wave_filter: filter.clone(), t, ..Default::default() };
            let w0 = filter.peak_frequency;
            // A slow heading change plus a 2° oscillation at ω₀, with δ = 0: the
            // model knows nothing of the turn, the bias must take it up.
            let slow = |t: f64| 0.2 * (1.0 - (-t / 60.0).exp());
            let slow_rate = |t: f64| 0.2 / 60.0 * (-t / 60.0).exp();
            let amplitude = 2.0_f64.to_radians();
            let wave = |t: f64| amplitude * (w0 * t).sin();
            let wave_rate = |t: f64| amplitude * w0 * (w0 * t).cos();
            let out = run(&p, |t| slow(t) + wave(t), |t| slow_rate(t) + wave_rate(t), 900.0);
            let tail: Vec<_> = out.iter().filter(|s| s.0 > 600.0).collect();
            let err = tail.iter().map(|s| (s.1 - slow(s.0)).abs()).fold(0.0, f64::max);
            let rate = tail.iter().map(|s| (s.2 - slow_rate(s.0)).abs()).fold(0.0, f64::max);
            let (h, r) = (err / amplitude, rate / (amplitude * w0));
            let g = filter.gains(t);
            println!(
                "T = {t}, ζ_n = {}, ω_o = {:.3}, l_r = {:.3}: {:.1} % of the wave heading, {:.1} % of its rate pass",
                g.notch_damping,
                g.bandwidth,
                g.rate_gain,
                100.0 * h,
                100.0 * r
            );
            assert!(h < heading_share && r < rate_share, "{filter:?}: {h}, {r}");
            // Control case: without the wave the estimate follows the slow heading.
            let without = run(&p, slow, slow_rate, 900.0);
            let last = without.last().unwrap();
            assert!((last.1 - slow(last.0)).abs() < 1e-3);
        }
    }

    #[test]
    fn the_filter_starts_on_a_steady_course() {
        // The measured yaw rate at the first sample is taken for the waves':
        // r̂ = 0, ψ̂ = y, the bias at rest.
        let p = params();
        let inp = ControllerInputs { heading: 0.02, yaw_rate: 0.01, rudder_angle: 0.03, ..Default::default() };
        assert_eq!(start(&p, &inp), [0.0, 0.0, 0.02, 0.0, p.k * 0.03]);
    }

    #[test]
    fn the_error_decays_from_a_wrong_start() {
        let p = params();
        // y = 0.3 rad constant, observer started at 0.
        let mut x = [0.0; 5];
        let inp = ControllerInputs { heading: 0.3, ..Default::default() };
        for _ in 0..20_000 {
            x = advance(&p, &x, &inp, 0.01);
        }
        assert!((x[2] - 0.3).abs() < 1e-4 && x[3].abs() < 1e-5 && x[1].abs() < 1e-4, "{x:?}");
    }

    #[test]
    fn sample_time_only_changes_the_integration() {
        let p = params();
        let inp = ControllerInputs { heading: 0.1, rudder_angle: 0.05, ..Default::default() };
        let x0 = start(&p, &ControllerInputs::default());
        let one = advance(&p, &x0, &inp, 0.1);
        let mut ten = x0;
        for _ in 0..10 {
            ten = advance(&p, &ten, &inp, 0.01);
        }
        assert!((0..5).all(|i| (one[i] - ten[i]).abs() < 1e-15), "{one:?} vs {ten:?}");
    }

    #[test]
    fn derived_gains_follow_the_nominal_time_constant() {
        let f = WaveFilterParams { enabled: true, ..WaveFilterParams::OFF };
        assert!(f.derive_gains, "the start value derives the gains");
        for t in [10.31, 64.45] {
            let g = f.gains(t);
            assert!((g.bandwidth - (0.8 / t).sqrt()).abs() < 1e-15 && (g.rate_gain - 1.0 / t).abs() < 1e-15);
            assert_eq!(g.notch_damping, f.notch_damping);
            // Between the ship's corner frequency and the waves, equally far from both.
            assert!(1.0 / t < g.bandwidth && g.bandwidth < f.peak_frequency);
            assert!((g.bandwidth * t - f.peak_frequency / g.bandwidth).abs() < 1e-12);
        }
        // Explicit gains are used as set.
        let set = WaveFilterParams { derive_gains: false, ..f.clone() };
        assert_eq!(set.gains(64.45), Gains { bandwidth: 0.2, notch_damping: 0.3, rate_gain: 0.1 });
        // A ship as fast as the waves has no derived filter: refused by name, only when it is used.
        assert!(f.validate_with(1.0).unwrap_err().contains("wave_filter_derive_gains"));
        assert!(WaveFilterParams { enabled: false, ..f.clone() }.validate_with(1.0).is_ok());
        assert!(set.validate_with(1.0).is_ok());
        assert!(f.validate_with(10.31).is_ok());
    }

    #[test]
    fn parameters_without_a_notch_are_refused() {
        let ok = WaveFilterParams::OFF;
        assert!(ok.validate().is_ok());
        let bad = WaveFilterParams { notch_damping: 0.05, ..ok.clone() };
        assert!(bad.validate().unwrap_err().contains("wave_filter_notch_damping"));
        let bad = WaveFilterParams { bandwidth: 1.0, ..ok.clone() };
        assert!(bad.validate().unwrap_err().contains("wave_filter_bandwidth"));
        let bad = WaveFilterParams { peak_frequency: f64::NAN, ..ok };
        assert!(bad.validate().unwrap_err().contains("wave_filter_peak_frequency"));
    }
}
