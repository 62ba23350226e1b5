//! First-order (wave-frequency) yaw of a ship in a seaway, and heading-sensor
//! noise: what a compass on a ship in waves measures on top of the
//! low-frequency heading ψ the manoeuvring model computes.
//!
//! The linear wave-response approximation of Fossen (*Handbook of Marine
//! Craft Hydrodynamics and Motion Control*, 2011, §8.2.3): the wave-induced
//! heading ψ_w is white noise w through
//!
//! ```text
//! h(s) = K_w·s / (s² + 2λω₀·s + ω₀²)
//! ẋ₁ = x₂,   ẋ₂ = −ω₀²·x₁ − 2λω₀·x₂ + K_w·σ·w,   ψ_w = x₂
//! ```
//!
//! with the peak (modal) frequency ω₀ of the wave spectrum, the damping λ
//! and the intensity K_w·σ (w of unit spectral density). The measured
//! heading is ψ + ψ_w + v with sensor noise v ~ N(0, σ_v²), the measured yaw
//! rate r + ψ̇_w, where ψ̇_w = −ω₀²·x₁ − 2λω₀·x₂ is the wave yaw rate without
//! the white-noise input (which has no finite value at an instant). ψ_w does
//! not act on the ship's dynamics: the first-order wave motion is an
//! oscillation about the low-frequency motion, which is why an autopilot
//! should not answer it with rudder.
//!
//! Numerics: the noise is held constant over a fixed grid t_k = t₀ + k·Δ
//! (Δ = [`WAVE_STEP`]) with the value g_k/√Δ, g_k standard normal, which
//! approximates white noise of unit intensity below 1/Δ. Over each grid
//! interval the linear system is propagated exactly (zero-order-hold
//! discretisation, the matrix exponential of the augmented system), and a
//! time between grid points is reached exactly from the last grid point. So
//! the state at every grid point is the same sequence of operations whatever
//! the communication steps, and the output at a time t depends on t alone:
//! the result does not depend on the communication step. g_k is a pure
//! function of (seed, k) — a counter-based generator (SplitMix64 finaliser as
//! the hash, Box–Muller with the project's pure-Rust `libm`) — so the same
//! seed gives the same bits on every platform, and the generator's state is
//! just the grid index, part of the serialized FMU state.

use crate::closed_loop::Plant;
use crate::{finite, math, non_negative, positive};
use serde::{Deserialize, Serialize};

/// Grid step Δ of the wave noise (s): fixed, so that the noise and the wave
/// motion do not depend on the communication step.
pub const WAVE_STEP: f64 = 0.01;

/// Seed streams of the counter-based generator.
const STREAM_WAVE: u64 = 1;
const STREAM_SENSOR: u64 = 2;
const STREAM_START: u64 = 3;

/// Parameters of the seaway and the heading sensor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveParams {
    /// Whether the wave-frequency yaw ψ_w is added to the measured heading and yaw rate.
    pub enabled: bool,
    /// Peak frequency ω₀ of the wave spectrum (rad/s).
    pub peak_frequency: f64,
    /// Relative damping λ of the wave-response filter (-).
    pub damping: f64,
    /// White-noise intensity K_w·σ (rad·s^-1/2).
    pub intensity: f64,
    /// Seed of the wave and sensor noise.
    pub seed: i32,
    /// Standard deviation σ_v of the heading sensor's noise (rad); 0 = none.
    pub heading_noise: f64,
}

impl Default for WaveParams {
    /// [`WaveParams::OFF`].
    fn default() -> Self {
        Self::OFF
    }
}

impl WaveParams {
    /// Off (no waves, a perfect compass), with typical values ready to switch
    /// on: ω₀ = 0.8 rad/s (a 7.9 s wave period), λ = 0.1 (Fossen's usual
    /// value), K_w·σ = 0.01 rad·s^-1/2, i.e. a wave yaw of about 1.0° RMS.
    pub const OFF: WaveParams =
        WaveParams { enabled: false, peak_frequency: 0.8, damping: 0.1, intensity: 0.01, seed: 1, heading_noise: 0.0 };

    /// Checks the parameters; the message names the offending parameter.
    pub fn validate(&self) -> Result<(), String> {
        positive("wave_peak_frequency", self.peak_frequency)?;
        positive("wave_damping", self.damping)?;
        non_negative("wave_intensity", self.intensity)?;
        non_negative("heading_noise", self.heading_noise)?;
        Ok(())
    }

    /// Whether anything is added to the measurements.
    pub fn active(&self) -> bool {
        self.enabled || self.heading_noise > 0.0
    }

    /// Stationary standard deviation of ψ_w (rad): K_w·σ / √(4λω₀)
    /// (continuous white noise; the discretisation changes it by O(ω₀Δ)).
    pub fn heading_std(&self) -> f64 {
        self.intensity / math::sqrt(4.0 * self.damping * self.peak_frequency)
    }

    /// The augmented system matrix [[A, E], [0, 0]] times τ.
    fn augmented(&self, tau: f64) -> [[f64; 3]; 3] {
        let w = self.peak_frequency;
        [[0.0, tau, 0.0], [-w * w * tau, -2.0 * self.damping * w * tau, self.intensity * tau], [0.0; 3]]
    }

    /// [Φ(τ) | Γ(τ)]: x(t + τ) = Φ·x(t) + Γ·u for the input u held over τ.
    fn transition(&self, tau: f64) -> [[f64; 3]; 2] {
        let e = expm3(self.augmented(tau));
        [e[0], e[1]]
    }
}

/// e^M for a 3×3 matrix: Taylor series after scaling M to norm ≤ ½, then
/// squaring back (plain arithmetic, so the same bits everywhere).
fn expm3(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let norm = m.iter().map(|row| row.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 && squarings < 64 {
        scale *= 0.5;
        squarings += 1;
    }
    let a: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] * scale));
    let mul = |x: &[[f64; 3]; 3], y: &[[f64; 3]; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| x[i][0] * y[0][j] + x[i][1] * y[1][j] + x[i][2] * y[2][j]))
    };
    let mut result: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }));
    let mut term = result;
    // ‖A‖ ≤ ½: the 18th term is below 1e-21 of the first.
    for n in 1..=18 {
        term = mul(&term, &a);
        let inv = 1.0 / n as f64;
        for row in term.iter_mut() {
            for v in row.iter_mut() {
                *v *= inv;
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                result[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..squarings {
        result = mul(&result, &result);
    }
    result
}

/// SplitMix64's finaliser: a bijective 64-bit mix.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A standard normal number that depends only on (seed, stream, index):
/// two hashed uniforms through Box–Muller.
pub fn gaussian(seed: i32, stream: u64, index: i64) -> f64 {
    let key = mix(mix((seed as u32 as u64) ^ (stream << 32)).wrapping_add(0x9e37_79b9_7f4a_7c15));
    let a = mix(key ^ mix((index as u64).wrapping_mul(2)));
    let b = mix(key ^ mix((index as u64).wrapping_mul(2).wrapping_add(1)));
    let unit = 1.0 / (1u64 << 53) as f64;
    let u1 = ((a >> 11) + 1) as f64 * unit; // (0, 1]: ln is finite
    let u2 = (b >> 11) as f64 * unit;
    math::sqrt(-2.0 * math::ln(u1)) * math::cos(2.0 * std::f64::consts::PI * u2)
}

/// The seaway and sensor state of one ship: the wave state at the last grid
/// point, the grid index (the generator's whole state) and the outputs now.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waves {
    /// Seaway and sensor parameters.
    pub params: WaveParams,
    /// Time of grid point 0 (the start time) (s).
    pub origin: f64,
    /// Index k of the grid point t_k = origin + k·Δ where `state` is.
    pub index: i64,
    /// Wave state [x₁, x₂] at t_k (ψ_w = x₂).
    pub state: [f64; 2],
    /// Current time (s), in [t_k, t_{k+1}).
    pub time: f64,
    /// At `time`: ψ_w (rad), ψ̇_w (rad/s), sensor noise v (rad).
    pub output: [f64; 3],
    /// [Φ(Δ) | Γ(Δ)], derived from the parameters.
    step_map: [[f64; 3]; 2],
}

/// The seaway one step on, not yet taken: see [`Waves::advanced`].
#[derive(Clone, Copy, Debug)]
pub struct WaveAdvance {
    index: i64,
    state: [f64; 2],
    time: f64,
    /// None when the seaway is off (its outputs stay zero).
    output: Option<[f64; 3]>,
}

impl Waves {
    /// The seaway at `origin`, its state drawn from the stationary
    /// distribution (x₁ ~ N(0, q/ω₀²), x₂ ~ N(0, q), q = (K_w·σ)²/(4λω₀)), so
    /// that the waves are fully developed from the start. The parameters must
    /// have passed `validate()`.
    pub fn new(params: WaveParams, origin: f64) -> Self {
        let std = params.heading_std();
        let state = if params.enabled {
            [
                std / params.peak_frequency * gaussian(params.seed, STREAM_START, 0),
                std * gaussian(params.seed, STREAM_START, 1),
            ]
        } else {
            [0.0; 2]
        };
        let step_map = params.transition(WAVE_STEP);
        let mut w = Self { params, origin, index: 0, state, time: origin, output: [0.0; 3], step_map };
        w.output = w.output_at(origin, state);
        w
    }

    /// Measured heading ψ + ψ_w + v for the low-frequency heading ψ; exactly
    /// ψ when nothing is active.
    pub fn measured_heading(&self, heading: f64) -> f64 {
        if self.params.active() { heading + self.output[0] + self.output[2] } else { heading }
    }

    /// Measured yaw rate r + ψ̇_w; exactly r when the waves are off.
    pub fn measured_yaw_rate(&self, yaw_rate: f64) -> f64 {
        if self.params.enabled { yaw_rate + self.output[1] } else { yaw_rate }
    }

    /// ψ_w now (rad).
    pub fn wave_heading(&self) -> f64 {
        self.output[0]
    }

    /// Noise of grid interval k, scaled to unit intensity.
    fn noise(&self, k: i64) -> f64 {
        gaussian(self.params.seed, STREAM_WAVE, k) / math::sqrt(WAVE_STEP)
    }

    /// ψ_w, ψ̇_w, v at time t from the state `x` reached there.
    fn output_at(&self, t: f64, x: [f64; 2]) -> [f64; 3] {
        let p = &self.params;
        let w = p.peak_frequency;
        let (psi_w, rate_w) = if p.enabled { (x[1], -w * w * x[0] - 2.0 * p.damping * w * x[1]) } else { (0.0, 0.0) };
        let noise = if p.heading_noise > 0.0 {
            p.heading_noise * gaussian(p.seed, STREAM_SENSOR, self.grid_index(t))
        } else {
            0.0
        };
        [psi_w, rate_w, noise]
    }

    /// Index of the grid interval holding t (a time within 1e-9 s of a grid
    /// point counts as that point).
    fn grid_index(&self, t: f64) -> i64 {
        ((t - self.origin) / WAVE_STEP + 1e-7).floor() as i64
    }

    /// Advances the seaway to time `t` ≥ the current time. Unchanged on error.
    pub fn advance_to(&mut self, t: f64) -> Result<(), String> {
        let next = self.advanced(t)?;
        self.commit(next);
        Ok(())
    }

    /// The seaway at time `t` ≥ the current time, to [`commit`](Self::commit)
    /// once the rest of a step is accepted (so a refused step changes nothing,
    /// without a copy of the whole seaway).
    #[inline]
    pub fn advanced(&self, t: f64) -> Result<WaveAdvance, String> {
        self.check_target(t)?;
        if !self.params.active() {
            // No seaway and no noise: only the clock moves.
            return Ok(WaveAdvance { index: self.index, state: self.state, time: t, output: None });
        }
        self.advanced_active(t)
    }

    /// Refuses a target time that is not finite or lies before the clock.
    #[inline]
    fn check_target(&self, t: f64) -> Result<(), String> {
        if !t.is_finite() || t < self.time - 1e-9 * self.time.abs().max(1.0) {
            return Err(self.bad_target(t));
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn bad_target(&self, t: f64) -> String {
        format!("wave time {t} is not finite or lies before the current time {}", self.time)
    }

    /// [`advanced`](Self::advanced) with the seaway or the sensor noise on.
    fn advanced_active(&self, t: f64) -> Result<WaveAdvance, String> {
        let target = self.grid_index(t);
        let (mut k, mut x) = (self.index, self.state);
        if self.params.enabled {
            let m = &self.step_map;
            while k < target {
                let u = self.noise(k);
                x = [m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * u, m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * u];
                k += 1;
            }
        } else {
            k = target;
        }
        let tau = t - (self.origin + k as f64 * WAVE_STEP);
        let now = if self.params.enabled && tau > 1e-9 {
            let (m, u) = (self.params.transition(tau), self.noise(k));
            [m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * u, m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * u]
        } else {
            x
        };
        if !(x.iter().chain(&now).all(|v| v.is_finite())) {
            return Err(format!("wave state became non-finite at t={t}"));
        }
        Ok(WaveAdvance { index: k, state: x, time: t, output: Some(self.output_at(t, now)) })
    }

    /// Runs `step` (the rest of a step to time `t`: the ship) and takes the
    /// seaway to `t` only if both succeed: a refused step changes nothing.
    #[inline]
    pub fn advance_with(&mut self, t: f64, step: impl FnOnce() -> Result<(), String>) -> Result<(), String> {
        if !self.params.active() {
            // No seaway and no noise: only the clock moves (checked first,
            // with no advance of the seaway built and dropped).
            self.check_target(t)?;
            step()?;
            self.time = t;
            return Ok(());
        }
        self.check_target(t)?;
        let next = self.advanced_active(t)?;
        step()?;
        self.commit(next);
        Ok(())
    }

    /// Takes the seaway to the time of `next` (from [`advanced`](Self::advanced) on this state).
    pub fn commit(&mut self, next: WaveAdvance) {
        (self.index, self.state, self.time) = (next.index, next.state, next.time);
        if let Some(output) = next.output {
            self.output = output;
        }
    }

    /// Checks a restored state: parameters, finite values, the clock on the
    /// grid and the derived step map (a state from other parameters is refused).
    pub fn validate_state(&self) -> Result<(), String> {
        self.params.validate()?;
        finite("wave origin", self.origin)?;
        finite("wave time", self.time)?;
        for v in self.state.iter().chain(&self.output) {
            finite("wave state", *v)?;
        }
        if self.grid_index(self.time) != self.index && self.params.enabled {
            return Err(format!("wave grid index {} does not hold time {}", self.index, self.time));
        }
        if self.step_map != self.params.transition(WAVE_STEP) {
            return Err("the wave state does not belong to its parameters".into());
        }
        Ok(())
    }
}

/// A ship in a seaway, for the in-process loop: the plant's heading and yaw
/// rate as the sensors measure them (what the FMUs' `heading` and `yaw_rate`
/// outputs are), and the true low-frequency heading for the metrics.
#[derive(Clone, Debug)]
pub struct InSeaway<P> {
    /// The ship.
    pub ship: P,
    /// Its seaway and heading sensor.
    pub waves: Waves,
}

impl<P: Plant> InSeaway<P> {
    /// `ship` in `waves` from time `origin`; the parameters must be valid.
    pub fn new(ship: P, waves: WaveParams, origin: f64) -> Self {
        Self { ship, waves: Waves::new(waves, origin) }
    }

    /// The low-frequency heading ψ (the FMUs' `heading_low_frequency`).
    pub fn heading_low_frequency(&self) -> f64 {
        self.ship.heading()
    }
}

impl<P: Plant> Plant for InSeaway<P> {
    fn heading(&self) -> f64 {
        self.waves.measured_heading(self.ship.heading())
    }
    fn yaw_rate(&self) -> f64 {
        self.waves.measured_yaw_rate(self.ship.yaw_rate())
    }
    fn rudder_angle(&self) -> f64 {
        self.ship.rudder_angle()
    }
    fn advance(&mut self, t: f64, h: f64, rudder_command: f64) -> Result<(), String> {
        let ship = &mut self.ship;
        self.waves.advance_with(t + h, || ship.advance(t, h, rudder_command))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on(seed: i32) -> WaveParams {
        WaveParams { enabled: true, seed, ..WaveParams::OFF }
    }

    #[test]
    fn transition_is_the_closed_form_of_the_damped_oscillator() {
        let p = WaveParams { peak_frequency: 1.3, damping: 0.2, ..on(1) };
        let (w, l) = (p.peak_frequency, p.damping);
        let wd = w * (1.0 - l * l).sqrt();
        for tau in [1e-4, 0.01, 0.37, 3.0, 40.0] {
            let m = p.transition(tau);
            let (s, c, e) = ((wd * tau).sin(), (wd * tau).cos(), (-l * w * tau).exp());
            let phi = [[e * (c + l * w / wd * s), e * s / wd], [-e * w * w / wd * s, e * (c - l * w / wd * s)]];
            // Γ = ∫Φ(s)·E ds = K·[∫Φ01, ∫Φ11]; ∫Φ01 = (1 − Φ00)/ω₀², ∫Φ11 = Φ01.
            let gamma = [p.intensity * (1.0 - phi[0][0]) / (w * w), p.intensity * phi[0][1]];
            for i in 0..2 {
                for j in 0..2 {
                    assert!((m[i][j] - phi[i][j]).abs() < 1e-13, "τ = {tau}: Φ{i}{j} {} vs {}", m[i][j], phi[i][j]);
                }
                assert!((m[i][2] - gamma[i]).abs() < 1e-14, "τ = {tau}: Γ{i} {} vs {}", m[i][2], gamma[i]);
            }
        }
    }

    #[test]
    fn gaussian_numbers_are_standard_normal_and_uncorrelated() {
        let n = 200_000;
        let g: Vec<f64> = (0..n).map(|k| gaussian(7, STREAM_WAVE, k)).collect();
        let mean = g.iter().sum::<f64>() / n as f64;
        let var = g.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        let lag1 = g.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / n as f64;
        let tail = g.iter().filter(|x| x.abs() > 3.0).count() as f64 / n as f64;
        println!("mean {mean:.4}, var {var:.4}, lag-1 {lag1:.4}, P(|g| > 3) {tail:.5}");
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.02 && lag1.abs() < 0.01);
        assert!((tail - 0.0027).abs() < 0.0008, "tail {tail}");
        // Other seeds and streams are other sequences.
        assert_ne!(gaussian(7, STREAM_WAVE, 5), gaussian(8, STREAM_WAVE, 5));
        assert_ne!(gaussian(7, STREAM_WAVE, 5), gaussian(7, STREAM_SENSOR, 5));
        assert_eq!(gaussian(7, STREAM_WAVE, 5).to_bits(), gaussian(7, STREAM_WAVE, 5).to_bits());
    }

    #[test]
    fn stationary_spread_is_the_theoretical_one() {
        let p = WaveParams { peak_frequency: 1.0, damping: 0.3, intensity: 0.02, ..on(3) };
        let mut w = Waves::new(p.clone(), 0.0);
        let (mut sum2, mut n) = (0.0, 0);
        for k in 1..=500_000 {
            w.advance_to(k as f64 * WAVE_STEP).unwrap();
            sum2 += w.wave_heading() * w.wave_heading();
            n += 1;
        }
        let std = (sum2 / n as f64).sqrt();
        println!("ψ_w RMS {std:.5} vs K_w·σ/√(4λω₀) = {:.5}", p.heading_std());
        assert!((std / p.heading_std() - 1.0).abs() < 0.1);
    }

    #[test]
    fn any_communication_steps_give_the_same_waves() {
        let p = WaveParams { heading_noise: 0.001, ..on(11) };
        let mut fine = Waves::new(p.clone(), 2.0);
        let mut coarse = Waves::new(p.clone(), 2.0);
        let mut odd = Waves::new(p, 2.0);
        let pattern = [0.003, 0.017, 0.25, 1.0, 0.03, 0.7];
        let (mut t_odd, mut worst) = (2.0, 0.0_f64);
        for cycle in 1..=20 {
            for h in pattern {
                t_odd += h;
                odd.advance_to(t_odd).unwrap();
            }
            let t = 2.0 + cycle as f64 * 2.0;
            for k in 1..=200 {
                fine.advance_to(t - 2.0 + k as f64 * 0.01).unwrap();
            }
            coarse.advance_to(t).unwrap();
            // Steps that are whole grid steps: the same bits.
            assert_eq!(fine.output, coarse.output, "t = {t}");
            assert_eq!(fine.state, coarse.state);
            worst = worst.max((odd.output[0] - fine.output[0]).abs()).max((odd.output[1] - fine.output[1]).abs());
            assert_eq!(odd.output[2], fine.output[2], "sensor noise is a function of time");
        }
        // Off the grid: the same time reached in one step or in many.
        let (mut a, mut b) = (fine.clone(), fine.clone());
        a.advance_to(42.3456).unwrap();
        for k in 1..=3456 {
            b.advance_to(42.0 + k as f64 * 1e-4).unwrap();
        }
        worst = worst.max((a.output[0] - b.output[0]).abs()).max((a.output[1] - b.output[1]).abs());
        println!("irregular steps vs 0.01 s: max difference {worst:e}");
        assert!(worst < 1e-12);
        assert!(fine.output[0].abs() > 1e-4, "the waves moved");
    }

    #[test]
    fn off_changes_nothing_and_a_seed_fixes_the_sea() {
        let mut off = Waves::new(WaveParams::OFF, 0.0);
        off.advance_to(10.0).unwrap();
        assert_eq!(off.measured_heading(0.3).to_bits(), 0.3_f64.to_bits());
        assert_eq!(off.measured_yaw_rate(-0.0).to_bits(), (-0.0_f64).to_bits());
        let run = |seed| {
            let mut w = Waves::new(on(seed), 0.0);
            w.advance_to(30.0).unwrap();
            w.output
        };
        assert_eq!(run(5), run(5));
        assert_ne!(run(5), run(6));
    }

    #[test]
    fn bad_parameters_and_states_are_refused() {
        for (name, p) in [
            ("wave_peak_frequency", WaveParams { peak_frequency: 0.0, ..on(1) }),
            ("wave_damping", WaveParams { damping: -0.1, ..on(1) }),
            ("wave_intensity", WaveParams { intensity: f64::NAN, ..on(1) }),
            ("heading_noise", WaveParams { heading_noise: -1.0, ..on(1) }),
        ] {
            assert!(p.validate().unwrap_err().contains(name));
        }
        let mut w = Waves::new(on(1), 0.0);
        w.advance_to(1.0).unwrap();
        assert!(w.validate_state().is_ok());
        let before = w.clone();
        assert!(w.advance_to(0.5).is_err());
        assert!(w.advance_to(f64::NAN).is_err());
        assert_eq!(w, before);
        let mut other = w.clone();
        other.params.peak_frequency = 0.5;
        assert!(other.validate_state().is_err(), "a state must match its parameters");
        let mut shifted = w.clone();
        shifted.index += 3;
        assert!(shifted.validate_state().is_err());
    }
}
