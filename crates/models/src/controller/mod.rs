//! Course controllers of the paper (SPEC §2): the SVM + L2-gain law
//! (eq. 11, 16, 30, 31, 33), the PD baseline (eq. 50, sign corrected) and
//! SVM + inverse dynamic compensation (eq. 51–54); plus law 4, the SVM +
//! L2-gain design made saturation-aware by command-filtered backstepping
//! (derivation in `crates/interface/doc/CourseController.html`, eq. C1–C12).
//!
//! The controller is sampled: [`CourseController::outputs`] is the direct
//! feedthrough δ_c(t_k) from the inputs at t_k and the internal state as of
//! t_k; [`CourseController::step`] then advances the on-line tuning law (33)
//! by forward Euler and shifts the support-vector history (eq. 48).
//!
//! Layout: each law is one function of `laws` (its equations cited by
//! number); law 4's command filters and compensating signals are in
//! `command_filter`; this module holds what the laws share: the parameters,
//! the SVM terms, the tuning law (33), the output clamp and V1 (19).

mod alarms;
mod command_filter;
mod laws;
pub mod wave_filter;

pub use alarms::{AlarmState, Indications};

use crate::units::deg;
use crate::{clamp, finite, math, non_negative, positive};
use command_filter::Bounded;
use laws::{Command, Errors, SvmTerms};
use serde::{Deserialize, Serialize};
pub use wave_filter::WaveFilterParams;

/// Control law selector (an Integer in the FMU interface).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Law {
    /// SVM identification + L2-gain design, eq. (31) (SPEC §2.1).
    #[default]
    SvmL2 = 1,
    /// PD baseline, eq. (50) with the sign of K (SPEC §2.2).
    Pd = 2,
    /// SVM + inverse dynamic compensation, eq. (54) (SPEC §2.3).
    SvmIdc = 3,
    /// SVM + L2-gain by command-filtered backstepping: the desired rudder
    /// passes a magnitude- and rate-limited filter, and compensating signals
    /// keep the saturation out of the errors the law and the tuning act on.
    SvmL2Filtered = 4,
}

impl Law {
    /// The law for its interface number 1, 2 or 3.
    pub fn from_i32(v: i32) -> Option<Law> {
        match v {
            1 => Some(Law::SvmL2),
            2 => Some(Law::Pd),
            3 => Some(Law::SvmIdc),
            4 => Some(Law::SvmL2Filtered),
            _ => None,
        }
    }

    /// The interface number of the law.
    pub const fn as_i32(self) -> i32 {
        self as i32
    }
}

/// Gains, SVM parameters and the controller's nominal ship model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// Which control law computes δ_c.
    pub law: Law,
    /// λ of the filtered error ζ = ė + λ·e (eq. 14).
    pub lambda: f64,
    /// λ1, gain of the ζ channel in u1 (eq. 30).
    pub lambda1: f64,
    /// λ2, gain of the ξ channel in u2 (eq. 30).
    pub lambda2: f64,
    /// σ, Gaussian kernel width (eq. 46).
    pub sigma: f64,
    /// ε1, learning rate of the tuning law (eq. 33).
    pub eps1: f64,
    /// ε2, leakage (σ-modification) rate of the tuning law (eq. 33).
    pub eps2: f64,
    /// k1, PD heading-error gain (eq. 50).
    pub k1: f64,
    /// k2, PD yaw-rate-error gain (s) (eq. 50).
    pub k2: f64,
    /// μ1, L2-gain attenuation level (eq. 21, 51).
    pub mu1: f64,
    /// r2, weight of ė in the evaluation signal z (eq. 23, 51).
    pub r2: f64,
    /// Nominal rudder gain K (1/s).
    pub k: f64,
    /// Nominal time constant T (s).
    pub t: f64,
    /// Nominal cubic coefficient α (s²/rad²) of f(r) = 1 + α·r².
    pub alpha: f64,
    /// Nominal rudder servo time constant T_E (s).
    pub t_e: f64,
    /// Whether the SVM terms Σα'·k and Σβ'·k are in the law (false: ablation, tuning frozen at 0).
    pub svm_enabled: bool,
    /// PD as printed, δ_c = k1·e + k2·ė: positive feedback for K < 0, diverges.
    pub literal_pd_sign: bool,
    /// The paper's printed ζ where the proof needs ξ: u2 = Σβ'k + λ2·T_E·ζ
    /// (eq. 30/31) for law 1, u2 = Kζ − ζ + Σβ'k + λ2·T_E·ζ (eq. 51) for law 3,
    /// and ε1·φ·ζ in the H2' law (33) for both; ‖[ζ, ξ]‖ stays. No effect on PD.
    pub literal_zeta_in_command: bool,
    /// Whether the output δ_c is clamped to ±`command_limit`.
    pub command_limit_enabled: bool,
    /// Output clamp of δ_c (rad).
    pub command_limit: f64,
    /// Support vectors: false = the two most recent samples x(k−1), x(k−2) of
    /// x = [e, ė] (eq. 47–48, the paper); true = a fixed 5×5 dictionary over
    /// x = [r/r_s, ṙ_c/a_s] (centres at 0, ±½, ±1), σ in those normalised units.
    pub svm_dictionary: bool,
    /// r_s, yaw-rate scale of the dictionary (rad/s).
    pub svm_rate_scale: f64,
    /// a_s, yaw-acceleration scale of the dictionary (rad/s²).
    pub svm_accel_scale: f64,
    /// Law 4: magnitude limit M of the command filter (rad), inside the gear's stop.
    pub filter_rudder_limit: f64,
    /// Law 4: rate limit R of the command filter (rad/s), inside the gear's rate limit.
    pub filter_rudder_rate_limit: f64,
    /// Law 4: natural frequency ω_f of the critically damped command filters (rad/s).
    pub filter_omega: f64,
    /// Law 4: share ρ of the filter's rudder limits the yaw-rate command may
    /// use (its limits follow from the nominal K, T, α, eq. R1–R3).
    pub filter_margin: f64,
    /// Law 4: weight w of the heading term in the Lyapunov function (C10); it
    /// scales the heading-error term of δ⁰ (C5). 1 is the paper's ½e².
    pub heading_weight: f64,
    /// Law 4: rate λ_h of its heading stage ē' = ζ̄ − s(ē) beyond the knee (C1); below it, `lambda`.
    pub law4_lambda: f64,
    /// Law 4: heading error (rad) up to which its heading stage keeps the rate `lambda` (C1).
    pub law4_knee: f64,
    /// Law 4: share of the yaw-rate filter's a_max its heading stage may ask for to stop a turn (C1).
    pub law4_deceleration_share: f64,
    /// Law 4's own kernel width σ of its dictionary (normalised units); laws 1 and 3 use `sigma`.
    pub law4_sigma: f64,
    /// Law 4's own λ1 (its yaw-rate stage, c2 = λ1·T + 1/(4μ1²), C5); laws 1 and 3 use `lambda1`.
    pub law4_lambda1: f64,
    /// Law 4's own μ1 (C5, C11); laws 1 and 3 use `mu1`.
    pub law4_mu1: f64,
    /// Law 4's own learning rate ε1 (C12); laws 1 and 3 use `eps1`.
    pub law4_eps1: f64,
    /// Law 4's support vectors (the 5×5 dictionary when true); laws 1 and 3 use `svm_dictionary`.
    pub law4_svm_dictionary: bool,
    /// Law 4's learning rate ε1 with the wave filter on, in place of `law4_eps1`: the
    /// tuning (C12) integrates ζ̄, which carries what the filter lets through of the waves.
    pub law4_wave_eps1: f64,
    /// Heading error |ψ_d − ψ| beyond which the off-heading alarm counts (rad).
    pub off_heading_limit: f64,
    /// How long (s) the error must stay beyond `off_heading_limit` before the alarm.
    pub off_heading_delay: f64,
    /// The wave filter: the law acts on estimated low-frequency heading and
    /// yaw rate when it is enabled ([`wave_filter`]).
    pub wave_filter: WaveFilterParams,
}

/// Number of support vectors of the dictionary (5 × 5 grid).
pub const DICTIONARY_SIZE: usize = 25;

/// Grid coordinates of the dictionary along each normalised axis.
const GRID: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];

/// The nominal T (s) law 4's start gains were set for: the paper's ship.
pub const LAW4_DESIGN_T: f64 = 10.31;

/// Longest internal step of law 4's command filter and compensating signals (s).
const FILTER_MAX_STEP: f64 = 0.01;

/// Largest number of internal steps one [`CourseController::step`] may take.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

impl Default for ControllerParams {
    /// [`ControllerParams::PAPER`].
    fn default() -> Self {
        Self::PAPER
    }
}

impl ControllerParams {
    /// The paper's gains, PSO result and nominal model (SPEC §2, §4): the
    /// start values of the CourseController FMU.
    pub const PAPER: ControllerParams = ControllerParams {
        law: Law::SvmL2,
        lambda: 0.1,
        lambda1: 2.0,
        lambda2: 2.0,
        sigma: 0.4356,
        eps1: 0.1,
        eps2: 0.1,
        k1: 5.0,
        k2: 50.0,
        mu1: 0.25,
        r2: 1.0,
        k: -0.95,
        t: 10.31,
        alpha: 81.75,
        t_e: 0.72,
        svm_enabled: true,
        literal_pd_sign: false,
        literal_zeta_in_command: false,
        command_limit_enabled: false,
        command_limit: deg(35.0),
        svm_dictionary: false,
        svm_rate_scale: 0.05,
        svm_accel_scale: 0.005,
        filter_rudder_limit: deg(32.0),
        filter_rudder_rate_limit: deg(2.0),
        filter_omega: 10.0,
        filter_margin: 0.8,
        heading_weight: 0.35,
        // Law 4's own gains: the settings of docs/law4.md for a ±35°, 2.3 °/s
        // gear, so that `law = 4` alone is safe (the shared λ1 = 2, μ1 = 0.25
        // ask for a bandwidth c2/T ≈ 2.4 rad/s no such gear can follow).
        // Law 4's heading stage (C1): the paper's λ up to 0.25° (steady turns at
        // a preset rate), λ_h = λ1 beyond (a start error out faster), at most
        // half of a_max to stop; its wider σ keeps ships with c_r near −3
        // converging with it (docs/law4.md, "Law 4 from ψ(0) = 10°").
        law4_lambda: 0.3,
        law4_knee: deg(0.25),
        law4_deceleration_share: 0.5,
        law4_sigma: 0.6,
        law4_lambda1: 0.3,
        law4_mu1: 2.0,
        law4_eps1: 3.0,
        law4_svm_dictionary: true,
        // In a seaway the SVM learns sixty times slower than in calm water: with
        // law4_eps1 = 3 the tuning turns what the wave filter lets through of
        // the waves into rudder rate (1.7 °/s on the paper's ship, docs/law4.md).
        // 0.05 keeps the tuning's gain ε1·Σφ² on ζ̄ that of the paper's
        // ε1 = 0.1 at the paper's σ (Σφ² = 4.5 at law4_sigma = 0.6, 2.4 at 0.4356).
        law4_wave_eps1: 0.05,
        // Off-heading alarm: 5° for 30 s. Autopilots offer limits of a few
        // degrees and a delay of tens of seconds (MSC.64(67) Annex 3 leaves
        // both to the officer of the watch); 30 s keeps the paper scenario's
        // initial 10° error (halved in about 7 s) from raising it.
        off_heading_limit: deg(5.0),
        off_heading_delay: 30.0,
        wave_filter: WaveFilterParams::OFF,
    };

    /// Checks the parameters; the message names the offending parameter and value.
    pub fn validate(&self) -> Result<(), String> {
        non_negative("lambda", self.lambda)?;
        non_negative("lambda1", self.lambda1)?;
        non_negative("lambda2", self.lambda2)?;
        positive("sigma", self.sigma)?;
        non_negative("eps1", self.eps1)?;
        non_negative("eps2", self.eps2)?;
        non_negative("k1", self.k1)?;
        non_negative("k2", self.k2)?;
        positive("mu1", self.mu1)?;
        finite("r2", self.r2)?;
        finite("K", self.k)?;
        if self.k == 0.0 {
            return Err("parameter K = 0 must be nonzero (the laws divide by K)".into());
        }
        positive("T", self.t)?;
        finite("alpha", self.alpha)?;
        positive("T_E", self.t_e)?;
        positive("command_limit", self.command_limit)?;
        positive("svm_rate_scale", self.svm_rate_scale)?;
        positive("svm_accel_scale", self.svm_accel_scale)?;
        positive("filter_rudder_limit", self.filter_rudder_limit)?;
        positive("filter_rudder_rate_limit", self.filter_rudder_rate_limit)?;
        positive("filter_omega", self.filter_omega)?;
        positive("filter_margin", self.filter_margin)?;
        positive("heading_weight", self.heading_weight)?;
        non_negative("law4_lambda", self.law4_lambda)?;
        non_negative("law4_knee", self.law4_knee)?;
        positive("law4_deceleration_share", self.law4_deceleration_share)?;
        positive("law4_sigma", self.law4_sigma)?;
        non_negative("law4_lambda1", self.law4_lambda1)?;
        positive("law4_mu1", self.law4_mu1)?;
        non_negative("law4_eps1", self.law4_eps1)?;
        non_negative("law4_wave_eps1", self.law4_wave_eps1)?;
        positive("off_heading_limit", self.off_heading_limit)?;
        non_negative("off_heading_delay", self.off_heading_delay)?;
        if self.filter_margin > 1.0 {
            return Err(format!("parameter filter_margin = {} must be <= 1", self.filter_margin));
        }
        self.wave_filter.validate_with(self.t)?;
        if self.alpha < 0.0 && self.law == Law::SvmL2Filtered {
            return Err(format!("parameter alpha = {} must be >= 0 for law 4", self.alpha));
        }
        Ok(())
    }

    /// Limits of law 4's yaw-rate command r_c (eq. R1–R3 with the filter's rudder limits).
    pub fn yaw_rate_command_limits(&self) -> crate::FilterLimits {
        crate::reference::ship_limits(
            self.k,
            self.t,
            self.alpha,
            self.filter_rudder_limit,
            self.filter_rudder_rate_limit,
            self.filter_margin,
        )
    }

    /// c2 = λ1·T + 1/(4μ1²), the ζ̄ gain of law 4 (eq. C5), with law 4's own λ1
    /// ([`ControllerParams::law4_rate`]) and μ1.
    fn c2(&self) -> f64 {
        self.law4_rate(self.law4_lambda1, Self::PAPER.law4_lambda1) * self.t
            + 1.0 / (4.0 * self.law4_mu1 * self.law4_mu1)
    }

    /// A rate gain of law 4 (λ, λ1 or w, all in 1/s) as it runs: as set in
    /// calm water; in a seaway (wave filter on) at most its start value
    /// `start` × [`LAW4_DESIGN_T`] / T. Reason: a stage of bandwidth λ1 asks
    /// λ1·T/K of rudder per rad/s of yaw rate, so on a ship slower than the
    /// one the start values were set for the same bandwidth turns what the
    /// wave filter lets through into rudder beyond law 4's rate budget (on the
    /// Mariner, T/K = 589 s²: 177 s of rudder per rad/s, against PD's 50 s).
    /// Capped, law 4 keeps the start values' λ1·T, λ·T and w·T (3.1, 1.0 and
    /// 3.6): no stage faster, against the ship's own time constant, than on
    /// the paper's ship; a gain set lower stays as set.
    fn law4_rate(&self, gain: f64, start: f64) -> f64 {
        if self.wave_filter.enabled { gain.min(start * LAW4_DESIGN_T / self.t) } else { gain }
    }

    /// λ of law 4's heading stage s(e) (C1), capped in a seaway ([`ControllerParams::law4_rate`]).
    fn law4_heading_rate(&self) -> f64 {
        self.law4_rate(self.lambda, Self::PAPER.lambda)
    }

    /// w of law 4's heading term (C5, C10), capped in a seaway ([`ControllerParams::law4_rate`]).
    fn law4_heading_weight(&self) -> f64 {
        self.law4_rate(self.heading_weight, Self::PAPER.heading_weight)
    }

    /// The learning rate ε1 of the law in use (law 4 has its own, and one
    /// more for a seaway: with the wave filter on).
    fn learning_rate(&self) -> f64 {
        match self.law {
            Law::SvmL2Filtered if self.wave_filter.enabled => self.law4_wave_eps1,
            Law::SvmL2Filtered => self.law4_eps1,
            _ => self.eps1,
        }
    }

    /// The kernel width σ of the law in use (law 4 has its own).
    fn kernel_width(&self) -> f64 {
        if self.law == Law::SvmL2Filtered { self.law4_sigma } else { self.sigma }
    }

    /// Whether the law in use takes the 5×5 dictionary as support vectors (law 4 has its own switch).
    pub fn uses_dictionary(&self) -> bool {
        if self.law == Law::SvmL2Filtered { self.law4_svm_dictionary } else { self.svm_dictionary }
    }

    /// Internal step of law 4's filter for a sample of `ts`: at most 0.01 s and
    /// short against the filter (1/ω_f) and the χ2 dynamics (T/c2).
    fn filter_step_limit(&self) -> f64 {
        FILTER_MAX_STEP.min(0.1 / self.filter_omega).min(0.1 * self.t / self.c2())
    }

    /// The Lyapunov function V1 = ½e² + ½T·ζ² + ½T_E·ξ² (19), plus
    /// `heading_term`; law 4 passes w·V_e(ē) there, 0 for e and ζ̄ for ζ (C10).
    fn v1(&self, heading_term: f64, e: f64, zeta: f64, xi: f64) -> f64 {
        heading_term + 0.5 * e * e + 0.5 * self.t * zeta * zeta + 0.5 * self.t_e * xi * xi
    }
}

/// Controller inputs at one sample t_k.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerInputs {
    /// Desired heading ψ_d (rad).
    pub heading_desired: f64,
    /// Desired yaw rate r_d = ψ_d' (rad/s).
    pub yaw_rate_desired: f64,
    /// Desired yaw acceleration a_d = ψ_d'' (rad/s²).
    pub yaw_accel_desired: f64,
    /// Measured heading ψ (rad).
    pub heading: f64,
    /// Measured yaw rate r (rad/s).
    pub yaw_rate: f64,
    /// Measured rudder angle δ (rad).
    pub rudder_angle: f64,
}

/// Controller outputs at one sample t_k.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerOutputs {
    /// Rudder command δ_c (rad), after the optional output clamp.
    pub rudder_command: f64,
    /// α'_1 (0 under PD).
    pub alpha1: f64,
    /// α'_2 (0 under PD).
    pub alpha2: f64,
    /// β'_1 (0 under PD).
    pub beta1: f64,
    /// β'_2 (0 under PD).
    pub beta2: f64,
    /// Heading error e = ψ_d − ψ (rad) (eq. 12).
    pub e: f64,
    /// Filtered error ζ = ė + λ·e (rad/s) (eq. 14).
    pub zeta: f64,
    /// Servo error ξ = δ_d − δ (rad) (eq. 13); under PD δ_d is the unclamped PD command.
    pub xi: f64,
    /// Lyapunov function V1 = ½e² + ½T·ζ² + ½T_E·ξ² (eq. 19).
    pub v1: f64,
    /// Desired rudder angle δ_d (rad) (eq. 11); under PD the unclamped PD
    /// command; under law 4 the unconstrained δ⁰ (eq. C5) fed to the filter.
    pub delta_d: f64,
    /// Σα'·k, the SVM term of the heading channel (rad/s²·s, in K·δ units).
    pub svm_term_alpha: f64,
    /// Σβ'·k, the SVM term of the servo channel (rad).
    pub svm_term_beta: f64,
    /// Law 4: filtered desired rudder δ_f (rad); otherwise δ_d.
    pub delta_filtered: f64,
    /// Law 4: compensating signal χ1 (rad) (eq. C7); otherwise 0.
    pub chi1: f64,
    /// Law 4: compensating signal χ2 (rad/s) (eq. C7); otherwise 0.
    pub chi2: f64,
    /// Law 4: filtered yaw-rate command r_c (rad/s) (eq. C1); otherwise r_d + λe.
    pub yaw_rate_command: f64,
}

/// The sampled course controller: parameters and the tuning state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CourseController {
    /// Gains, SVM parameters and nominal model.
    pub params: ControllerParams,
    /// H1' = [α'_1, α'_2, …] (eq. 32), starts at 0; the paper uses the first two.
    pub h1: [f64; DICTIONARY_SIZE],
    /// H2' = [β'_1, β'_2, …] (eq. 32), starts at 0; the paper uses the first two.
    pub h2: [f64; DICTIONARY_SIZE],
    /// Support vectors [x_1, x_2] = [x(k−1), x(k−2)] for the next sample (eq. 48), x = [e, ė].
    pub history: [[f64; 2]; 2],
    /// Whether a sample has been taken; before it both support vectors are the
    /// current input and law 4's filter starts at the measured rudder.
    pub started: bool,
    /// Law 4: command filter states [δ_f, δ_f', r_c, r_c'] (rad, rad/s, rad/s, rad/s²).
    pub filter: [f64; 4],
    /// Law 4: compensating signals [χ1, χ2] (rad, rad/s).
    pub chi: [f64; 2],
    /// Wave filter: observer state [ξ̂₁, ξ̂₂, ψ̂, r̂, b̂] for the next sample.
    pub wave_filter: wave_filter::State,
}

/// What a step after a sample takes besides the weights: the history, the
/// command filter and χ, the wave filter.
struct Step {
    history: [[f64; 2]; 2],
    filter: [f64; 4],
    chi: [f64; 2],
    wave: wave_filter::State,
}

/// One evaluation of the law at a sample: the outputs δ_c(t_k) … and what
/// the step after the sample needs (the tuning's kernel values, errors and
/// filter state), so that a sample is computed once for both.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    out: ControllerOutputs,
    x: [f64; 2],
    /// φ of the paper's two support vectors (unused with the dictionary).
    phi2: [f64; 2],
    /// (r, ṙ_c), where the dictionary's kernels are evaluated.
    kernel_at: [f64; 2],
    /// The error H1' learns from: ζ, or ζ̄ = ζ − χ2 under law 4.
    err1: f64,
    /// Law 4: the filter and χ state used at this sample.
    filter: [f64; 4],
    chi: [f64; 2],
    /// Law 4: the unfiltered yaw-rate command r_c⁰ = r_d + s(e) and its derivative.
    r_c0: command_filter::RateCommand,
}

impl Evaluation {
    /// δ_c(t_k) and the monitoring signals of this sample.
    pub fn outputs(&self) -> &ControllerOutputs {
        &self.out
    }
}

/// Whether every value is finite, without a branch per value: x·0 is ±0 for
/// a finite x and NaN for ±∞ and NaN, so the sum is 0 exactly when all are
/// finite (one plain loop per slice: chaining the slices into one iterator
/// made this check a quarter of a step's cost).
fn finite_all(xs: &[f64]) -> bool {
    xs.iter().fold(0.0, |acc, v| acc + v * 0.0) == 0.0
}

/// Names the first non-finite input (out of line: `advance` checks them all at once).
#[cold]
fn non_finite_input(inp: &ControllerInputs) -> String {
    let named = [
        ("heading_desired", inp.heading_desired),
        ("yaw_rate_desired", inp.yaw_rate_desired),
        ("yaw_accel_desired", inp.yaw_accel_desired),
        ("heading", inp.heading),
        ("yaw_rate", inp.yaw_rate),
        ("rudder_angle", inp.rudder_angle),
    ];
    match named.iter().find(|(_, v)| !v.is_finite()) {
        Some((name, v)) => format!("input {name} = {v} is not finite"),
        None => "an input is not finite".into(),
    }
}

/// Gaussian kernel k(a, b) = exp(−‖a − b‖² / (2σ²)) (eq. 46).
pub fn kernel(a: [f64; 2], b: [f64; 2], sigma: f64) -> f64 {
    let d0 = a[0] - b[0];
    let d1 = a[1] - b[1];
    math::exp(-(d0 * d0 + d1 * d1) / (2.0 * sigma * sigma))
}

impl CourseController {
    /// A controller with zero Lagrangian factors and no history.
    pub fn new(params: ControllerParams) -> Self {
        Self {
            params,
            h1: [0.0; DICTIONARY_SIZE],
            h2: [0.0; DICTIONARY_SIZE],
            history: [[0.0; 2]; 2],
            started: false,
            filter: [0.0; 4],
            chi: [0.0; 2],
            wave_filter: [0.0; 5],
        }
    }

    /// The wave filter's state at the sample of `inp`: [ξ̂₁, ξ̂₂, ψ̂, r̂, b̂]
    /// (started from `inp` at the first sample).
    pub fn wave_estimate(&self, inp: &ControllerInputs) -> wave_filter::State {
        if self.started { self.wave_filter } else { wave_filter::start(&self.params, inp) }
    }

    /// Whether the SVM terms and their tuning are active for the chosen law.
    fn svm_active(&self) -> bool {
        self.params.svm_enabled && self.params.law != Law::Pd
    }

    /// Kernel values φ_i of the dictionary's centres at x = [r/r_s, ṙ_c/a_s].
    fn dictionary_kernels(&self, r: f64, r_c_dot: f64) -> [f64; DICTIONARY_SIZE] {
        let p = &self.params;
        let x = [r / p.svm_rate_scale, r_c_dot / p.svm_accel_scale];
        let mut phi = [0.0; DICTIONARY_SIZE];
        for (i, v) in phi.iter_mut().enumerate() {
            *v = kernel([GRID[i / 5], GRID[i % 5]], x, p.kernel_width());
        }
        phi
    }

    /// The SVM terms at x = [e, ė] (the paper's support vectors x(k−1),
    /// x(k−2), eq. 47–48) or at `kernel_at` = (r, ṙ_c) (the dictionary), and
    /// φ of the paper's two support vectors for the tuning. The paper's case
    /// stays scalar: it is the hot path of every tuning run.
    fn svm_terms(&self, x: [f64; 2], kernel_at: [f64; 2]) -> (SvmTerms, [f64; 2]) {
        let p = &self.params;
        if p.uses_dictionary() {
            if !self.svm_active() {
                return (SvmTerms::default(), [0.0; 2]);
            }
            let phi = self.dictionary_kernels(kernel_at[0], kernel_at[1]);
            let dot = |h: &[f64; DICTIONARY_SIZE]| h.iter().zip(&phi).map(|(h, k)| h * k).sum::<f64>();
            return (SvmTerms { alpha: dot(&self.h1), beta: dot(&self.h2) }, [0.0; 2]);
        }
        let [x1, x2] = if self.started { self.history } else { [x, x] };
        let sigma = p.kernel_width();
        let phi2 = [kernel(x1, x, sigma), kernel(x2, x, sigma)];
        if !self.svm_active() {
            return (SvmTerms::default(), phi2);
        }
        let terms = SvmTerms {
            alpha: self.h1[0] * phi2[0] + self.h1[1] * phi2[1],
            beta: self.h2[0] * phi2[0] + self.h2[1] * phi2[1],
        };
        (terms, phi2)
    }

    /// The law's evaluation at the inputs of t_k (one function per law):
    /// pass it to [`CourseController::advance`] to step without computing
    /// the sample again.
    pub fn evaluate(&self, inp: &ControllerInputs) -> Evaluation {
        let mut ev = Evaluation::default();
        self.evaluate_into(inp, &mut ev);
        ev
    }

    /// [`CourseController::evaluate`] written into `ev` in place: a loop
    /// that keeps one evaluation per sample avoids copying it (a copy of
    /// the freshly written fields cost a store-forwarding stall).
    pub fn evaluate_into(&self, inp: &ControllerInputs, ev: &mut Evaluation) {
        // With the wave filter the law acts on the estimated low-frequency motion.
        let estimated;
        let inp = if self.params.wave_filter.enabled {
            estimated = wave_filter::estimated(inp, &self.wave_estimate(inp));
            &estimated
        } else {
            inp
        };
        let law = self.params.law;
        match law {
            Law::SvmL2 => self.evaluate_paper_law(inp, laws::svm_l2, ev),
            Law::Pd => self.evaluate_paper_law(inp, |p, inp, err, _| laws::pd(p, inp, err), ev),
            Law::SvmIdc => self.evaluate_paper_law(inp, laws::svm_idc, ev),
            Law::SvmL2Filtered => self.evaluate_filtered(inp, ev),
        }
    }

    /// e (12), ė and f (11) of a sample, with ζ given.
    fn errors(&self, inp: &ControllerInputs, zeta: impl FnOnce(f64, f64) -> f64) -> Errors {
        let r = inp.yaw_rate;
        let e = inp.heading_desired - inp.heading;
        let e_dot = inp.yaw_rate_desired - r;
        Errors { e, e_dot, f: 1.0 + self.params.alpha * r * r, zeta: zeta(e, e_dot) }
    }

    /// Laws 1–3: ζ = ė + λe (14), the law, the output clamp and V1 (19).
    fn evaluate_paper_law(
        &self,
        inp: &ControllerInputs,
        law: impl FnOnce(&ControllerParams, &ControllerInputs, &Errors, SvmTerms) -> Command,
        ev: &mut Evaluation,
    ) {
        let p = &self.params;
        let err = self.errors(inp, |e, e_dot| e_dot + p.lambda * e);
        let Errors { e, e_dot, zeta, .. } = err;
        let r_c0 = inp.yaw_rate_desired + p.lambda * e;
        // The dictionary's kernels sit at (r, ṙ_c), ṙ_c = a_d + λė.
        let kernel_at = [inp.yaw_rate, inp.yaw_accel_desired + p.lambda * e_dot];
        let (svm, phi2) = self.svm_terms([e, e_dot], kernel_at);
        let cmd = law(p, inp, &err, svm);
        // Laws 1–3 keep the filter state at its start values; it is unused.
        let (filter, chi) =
            if self.started { (self.filter, self.chi) } else { command_filter::start(p, inp, f64::INFINITY) };
        self.outputs_into(&err, svm, cmd, p.v1(0.0, e, zeta, cmd.xi), cmd.delta_d, [0.0; 2], r_c0, &mut ev.out);
        ev.x = [e, e_dot];
        ev.phi2 = phi2;
        ev.kernel_at = kernel_at;
        ev.err1 = zeta;
        ev.filter = filter;
        ev.chi = chi;
        ev.r_c0 = command_filter::RateCommand { value: r_c0, derivative: 0.0 };
    }

    /// Law 4: the yaw-rate command r_c⁰ = r_d + s(e) bounded smoothly (C1),
    /// so that a large course error asks for a turn the ship can make instead
    /// of winding up χ1; ζ = r_c − r with the filtered r_c (C3); the law
    /// (C4, C5, C9); V of (C10) with the compensated errors and w·V_e(ē) for ½e².
    fn evaluate_filtered(&self, inp: &ControllerInputs, ev: &mut Evaluation) {
        let p = &self.params;
        // The limits cost a cubic solve, kept off the paper laws' path.
        let lim = p.yaw_rate_command_limits();
        let r_max = lim.max_yaw_rate;
        let shape = Bounded::with_limits(p, &lim);
        let (filter, chi) = if self.started { (self.filter, self.chi) } else { command_filter::start(p, inp, r_max) };
        let err = self.errors(inp, |_, _| filter[2] - inp.yaw_rate);
        let (e, e_dot) = (err.e, err.e_dot);
        let r_c0 = command_filter::RateCommand {
            value: inp.yaw_rate_desired + shape.s(e),
            derivative: inp.yaw_accel_desired + shape.slope(e) * e_dot,
        };
        let kernel_at = [inp.yaw_rate, filter[3]];
        let (svm, phi2) = self.svm_terms([e, e_dot], kernel_at);
        let law = laws::svm_l2_filtered(p, inp, &err, svm, &shape, filter, chi);
        let cmd = law.command;
        let v = p.v1(law.heading_potential, 0.0, law.zeta_bar, cmd.xi);
        self.outputs_into(&err, svm, cmd, v, filter[0], chi, filter[2], &mut ev.out);
        ev.x = [e, e_dot];
        ev.phi2 = phi2;
        ev.kernel_at = kernel_at;
        ev.err1 = law.zeta_bar;
        ev.filter = filter;
        ev.chi = chi;
        ev.r_c0 = r_c0;
    }

    /// The outputs of a sample: δ_c after the optional output clamp, the
    /// Lagrangian factors in use (0 under PD) and the monitoring signals.
    #[allow(clippy::too_many_arguments)]
    fn outputs_into(
        &self,
        err: &Errors,
        svm: SvmTerms,
        cmd: Command,
        v1: f64,
        delta_filtered: f64,
        chi: [f64; 2],
        yaw_rate_command: f64,
        out: &mut ControllerOutputs,
    ) {
        let p = &self.params;
        let rudder_command =
            if p.command_limit_enabled { clamp(cmd.delta_c, -p.command_limit, p.command_limit) } else { cmd.delta_c };
        let (h1, h2) =
            if p.law == Law::Pd { ([0.0; 2], [0.0; 2]) } else { ([self.h1[0], self.h1[1]], [self.h2[0], self.h2[1]]) };
        *out = ControllerOutputs {
            rudder_command,
            alpha1: h1[0],
            alpha2: h1[1],
            beta1: h2[0],
            beta2: h2[1],
            e: err.e,
            zeta: err.zeta,
            xi: cmd.xi,
            v1,
            delta_d: cmd.delta_d,
            svm_term_alpha: svm.alpha,
            svm_term_beta: svm.beta,
            delta_filtered,
            chi1: chi[0],
            chi2: chi[1],
            yaw_rate_command,
        };
    }

    /// H1', H2' after forward Euler of the tuning law (33) over `ts` with the
    /// kernel values `phi` of the sample (unchanged if the SVM is inactive).
    fn tuned<const N: usize>(
        &self,
        ev: &Evaluation,
        ts: f64,
        h1: &[f64; N],
        h2: &[f64; N],
        phi: &[f64; N],
    ) -> ([f64; N], [f64; N]) {
        let p = &self.params;
        let (mut h1, mut h2) = (*h1, *h2);
        let eps1 = p.learning_rate();
        if self.svm_active() {
            // Law 4 learns from ζ̄, so that a saturated rudder winds up neither
            // the command nor the weights.
            let (zeta, xi) = (ev.err1, ev.out.xi);
            // H2' learns from ξ (the error its u2 term acts on, as in (32));
            // the printed variant keeps the paper's ζ throughout.
            let err2 = if p.literal_zeta_in_command && p.law != Law::SvmL2Filtered { zeta } else { xi };
            let norm = math::sqrt(zeta * zeta + xi * xi); // ‖[ζ, ξ]‖, eq. (34)
            for i in 0..N {
                // (33) H1' ← H1' + Ts(ε1·φ·ζ − ε2·|ζ|·H1').
                h1[i] += ts * (eps1 * phi[i] * zeta - p.eps2 * zeta.abs() * h1[i]);
                // (33) H2' ← H2' + Ts(ε1·φ·ξ − ε2·‖[ζ, ξ]‖·H2').
                h2[i] += ts * (eps1 * phi[i] * err2 - p.eps2 * norm * h2[i]);
            }
        }
        (h1, h2)
    }

    /// δ_c(t_k) and the monitoring signals from the inputs at t_k and the
    /// internal state as of t_k (direct feedthrough; no mutation).
    pub fn outputs(&self, inp: &ControllerInputs) -> ControllerOutputs {
        self.evaluate(inp).out
    }

    /// Advances the controller over one sample period `ts` after the sample
    /// at t_k: forward Euler of the tuning law (33) with the t_k values of
    /// φ, ζ, ξ, then the history shift so that the next sample sees
    /// x_1 = x(k), x_2 = x(k−1) (at k = 1 both are x(0)). Refuses, leaving
    /// the controller unchanged, a bad `ts`, non-finite inputs or results.
    ///
    /// The parameters must have passed `validate()`: they are not re-checked
    /// on this hot path (an invalid one shows up as a refused non-finite state).
    pub fn step(&mut self, inp: &ControllerInputs, ts: f64) -> Result<(), String> {
        let ev = self.evaluate(inp);
        self.advance(inp, &ev, ts)
    }

    /// [`CourseController::step`] with the sample's evaluation already made:
    /// `ev` must be `self.evaluate(inp)` of the controller as it is now (the
    /// caller caches it between reading the outputs and stepping).
    pub fn advance(&mut self, inp: &ControllerInputs, ev: &Evaluation, ts: f64) -> Result<(), String> {
        debug_assert_eq!(*ev, self.evaluate(inp), "advance needs the evaluation of this sample");
        if !ts.is_finite() || ts <= 0.0 {
            return Err(format!("sample time ts = {ts} must be finite and > 0"));
        }
        if self.params.law == Law::SvmL2Filtered {
            crate::check_substeps(ts, self.params.filter_step_limit(), MAX_SUBSTEPS)
                .map_err(|e| format!("law 4 command filter: {e}"))?;
        }
        let i = inp;
        if !finite_all(&[
            i.heading_desired,
            i.yaw_rate_desired,
            i.yaw_accel_desired,
            i.heading,
            i.yaw_rate,
            i.rudder_angle,
        ]) {
            return Err(non_finite_input(inp));
        }
        let p = &self.params;
        let history = if self.started { [ev.x, self.history[0]] } else { [ev.x, ev.x] };
        let (filter, chi) = if p.law == Law::SvmL2Filtered {
            command_filter::advance(p, ev.out.delta_d, ev.r_c0, ev.out.e, (ev.filter, ev.chi), ts)
        } else {
            (ev.filter, ev.chi)
        };
        let wave = if p.wave_filter.enabled {
            wave_filter::advance(p, &self.wave_estimate(inp), inp, ts)
        } else {
            self.wave_filter
        };
        let next = Step { history, filter, chi, wave };
        // The tuning works on a copy of the weights in use (2, or 25 with the
        // dictionary), so that a refused step leaves the controller as it was.
        if p.uses_dictionary() {
            let phi = self.dictionary_kernels(ev.kernel_at[0], ev.kernel_at[1]);
            let (h1, h2) = self.tuned(ev, ts, &self.h1, &self.h2, &phi);
            self.commit(&h1, &h2, next, ev.x)
        } else {
            let (h1, h2) = self.tuned(ev, ts, &[self.h1[0], self.h1[1]], &[self.h2[0], self.h2[1]], &ev.phi2);
            self.commit(&h1, &h2, next, ev.x)
        }
    }

    /// Takes the state of a step computed by `advance` if every value of it
    /// is finite (monomorphised for the 2 paper weights and the 25 of the
    /// dictionary, so neither is copied through a common type).
    fn commit<const N: usize>(&mut self, h1: &[f64; N], h2: &[f64; N], next: Step, x: [f64; 2]) -> Result<(), String> {
        let Step { history, filter, chi, wave } = next;
        let all_finite =
            [&h1[..], &h2[..], history.as_flattened(), &filter, &chi, &wave].iter().all(|xs| finite_all(xs));
        if !all_finite {
            return Err(format!(
                "controller state became non-finite (alpha' = {:?}, beta' = {:?}, x = {:?})",
                &h1[..],
                &h2[..],
                x
            ));
        }
        self.h1[..N].copy_from_slice(h1);
        self.h2[..N].copy_from_slice(h2);
        self.history = history;
        self.filter = filter;
        self.chi = chi;
        self.wave_filter = wave;
        self.started = true;
        Ok(())
    }

    /// Checks the parameters and that every internal value is finite (e.g.
    /// after deserialising a saved state).
    pub fn validate_state(&self) -> Result<(), String> {
        self.params.validate()?;
        if let Some(i) = self.h1.iter().chain(&self.h2).position(|v| !v.is_finite()) {
            let (which, j) = if i < DICTIONARY_SIZE { ("alpha", i) } else { ("beta", i - DICTIONARY_SIZE) };
            return Err(format!("state {which}{} is not finite", j + 1));
        }
        let named = [
            ("filter delta_f", self.filter[0]),
            ("filter delta_f'", self.filter[1]),
            ("filter r_c", self.filter[2]),
            ("filter r_c'", self.filter[3]),
            ("chi1", self.chi[0]),
            ("chi2", self.chi[1]),
            ("history x(k-1) e", self.history[0][0]),
            ("history x(k-1) e_dot", self.history[0][1]),
            ("history x(k-2) e", self.history[1][0]),
            ("history x(k-2) e_dot", self.history[1][1]),
        ];
        for (name, v) in named {
            if !v.is_finite() {
                return Err(format!("state {name} = {v} is not finite"));
            }
        }
        if !finite_all(&self.wave_filter) {
            return Err(format!("wave filter state {:?} is not finite", self.wave_filter));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A parameter name and a change that makes it invalid.
    type Mutation = (&'static str, fn(&mut ControllerParams));

    fn inputs(e: f64, e_dot: f64) -> ControllerInputs {
        ControllerInputs { heading_desired: e, yaw_rate_desired: e_dot, ..Default::default() }
    }

    #[test]
    fn paper_constant_is_the_default_with_the_old_literals() {
        let p = ControllerParams::PAPER;
        assert_eq!(ControllerParams::default(), p);
        assert_eq!(p.command_limit.to_bits(), 35.0_f64.to_radians().to_bits());
        assert_eq!(p.filter_rudder_limit.to_bits(), 32.0_f64.to_radians().to_bits());
        assert_eq!(p.filter_rudder_rate_limit.to_bits(), 2.0_f64.to_radians().to_bits());
        assert_eq!(p.sigma, 0.4356);
    }

    #[test]
    fn law_numbers_round_trip() {
        for l in [Law::SvmL2, Law::Pd, Law::SvmIdc] {
            assert_eq!(Law::from_i32(l.as_i32()), Some(l));
        }
        assert_eq!(Law::from_i32(0), None);
        assert_eq!(Law::from_i32(4), Some(Law::SvmL2Filtered));
        assert_eq!(Law::from_i32(5), None);
        assert_eq!(Law::SvmIdc.as_i32(), 3);
    }

    #[test]
    fn outputs_are_pure_and_history_follows_eq_48() {
        let mut c = CourseController::new(ControllerParams::default());
        let i0 = inputs(0.1, 0.01);
        let i1 = inputs(0.2, 0.02);
        let i2 = inputs(0.3, 0.03);
        let before = c.clone();
        let o = c.outputs(&i0);
        assert_eq!(c, before);
        assert_eq!(c.outputs(&i0), o);
        c.step(&i0, 0.01).unwrap();
        assert_eq!(c.history, [[0.1, 0.01], [0.1, 0.01]]);
        c.step(&i1, 0.01).unwrap();
        assert_eq!(c.history, [[0.2, 0.02], [0.1, 0.01]]);
        c.step(&i2, 0.01).unwrap();
        assert_eq!(c.history, [[0.3, 0.03], [0.2, 0.02]]);
    }

    #[test]
    fn first_tuning_step_is_forward_euler_of_eq_33() {
        let p = ControllerParams::default();
        let mut c = CourseController::new(p.clone());
        let inp = ControllerInputs { rudder_angle: 0.05, ..inputs(0.1, 0.01) };
        let o = c.outputs(&inp);
        c.step(&inp, 0.5).unwrap();
        // At k = 0 both kernels are 1 and H' = 0, so H' = Ts·ε1·(ζ or ξ).
        assert!((c.h1[0] - 0.5 * p.eps1 * o.zeta).abs() < 1e-15);
        assert!((c.h2[1] - 0.5 * p.eps1 * o.xi).abs() < 1e-15);
        assert!(o.xi != o.zeta);
        let o1 = c.outputs(&inp);
        assert_eq!((o1.alpha1, o1.beta2), (c.h1[0], c.h2[1]));
    }

    #[test]
    fn svm_l2_law_matches_hand_computation() {
        let p = ControllerParams::default();
        let c = CourseController::new(p.clone());
        let inp = ControllerInputs {
            heading_desired: 0.1,
            yaw_rate_desired: 0.01,
            yaw_accel_desired: -0.001,
            heading: 0.05,
            yaw_rate: 0.02,
            rudder_angle: 0.03,
        };
        let o = c.outputs(&inp);
        let e = 0.05;
        let e_dot = -0.01;
        let zeta = e_dot + 0.1 * e;
        let f = 1.0 + 81.75 * 0.02 * 0.02;
        let delta_d = (10.31 * -0.001 + f * 0.01 + 2.0 * 10.31 * zeta) / -0.95;
        let xi = delta_d - 0.03;
        let delta_c = delta_d + 2.0 * 0.72 * xi;
        assert!((o.rudder_command - delta_c).abs() < 1e-14);
        assert!((o.v1 - (0.5 * e * e + 0.5 * 10.31 * zeta * zeta + 0.5 * 0.72 * xi * xi)).abs() < 1e-14);
        let lit = CourseController::new(ControllerParams { literal_zeta_in_command: true, ..p });
        let ol = lit.outputs(&inp);
        assert!((ol.rudder_command - (delta_d + 2.0 * 0.72 * zeta)).abs() < 1e-14);
    }

    #[test]
    fn pd_sign_and_literal_variant() {
        let p = ControllerParams { law: Law::Pd, ..Default::default() };
        let c = CourseController::new(p.clone());
        let o = c.outputs(&inputs(0.1, 0.01));
        // K < 0: a positive heading error needs negative rudder.
        assert!((o.rudder_command - -(5.0 * 0.1 + 50.0 * 0.01)).abs() < 1e-15);
        assert_eq!((o.alpha1, o.beta1), (0.0, 0.0));
        assert_eq!(o.xi, o.rudder_command);
        let lit = CourseController::new(ControllerParams { literal_pd_sign: true, ..p });
        assert!((lit.outputs(&inputs(0.1, 0.01)).rudder_command - 1.0).abs() < 1e-15);
    }

    #[test]
    fn command_clamp() {
        let p = ControllerParams { law: Law::Pd, command_limit_enabled: true, ..Default::default() };
        let c = CourseController::new(p.clone());
        let o = c.outputs(&inputs(1.0, 0.0));
        assert_eq!(o.rudder_command, -p.command_limit);
        assert_eq!(o.delta_d, -5.0);
    }

    #[test]
    fn svm_disabled_freezes_and_removes_the_terms() {
        let p = ControllerParams { svm_enabled: false, ..Default::default() };
        let mut c = CourseController::new(p);
        for k in 0..10 {
            c.step(&inputs(0.1 * k as f64, 0.01), 0.01).unwrap();
        }
        assert_eq!((c.h1, c.h2), ([0.0; DICTIONARY_SIZE], [0.0; DICTIONARY_SIZE]));
        let mut on = CourseController::new(ControllerParams::default());
        for k in 0..10 {
            on.step(&inputs(0.1 * k as f64, 0.01), 0.01).unwrap();
        }
        assert!(on.h1[0] != 0.0 && on.h2[0] != 0.0);
        let i = inputs(0.5, 0.0);
        assert!(on.outputs(&i).rudder_command != c.outputs(&i).rudder_command);
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let cases: [Mutation; 16] = [
            ("sigma", |p| p.sigma = 0.0),
            ("K", |p| p.k = 0.0),
            ("T", |p| p.t = -1.0),
            ("T_E", |p| p.t_e = 0.0),
            ("mu1", |p| p.mu1 = 0.0),
            ("eps1", |p| p.eps1 = -0.1),
            ("eps2", |p| p.eps2 = f64::NAN),
            ("command_limit", |p| p.command_limit = 0.0),
            ("lambda", |p| p.lambda = f64::INFINITY),
            ("law4_lambda", |p| p.law4_lambda = -0.1),
            ("law4_deceleration_share", |p| p.law4_deceleration_share = 0.0),
            ("law4_sigma", |p| p.law4_sigma = 0.0),
            ("law4_mu1", |p| p.law4_mu1 = 0.0),
            ("law4_eps1", |p| p.law4_eps1 = -1.0),
            ("off_heading_limit", |p| p.off_heading_limit = 0.0),
            ("off_heading_delay", |p| p.off_heading_delay = -1.0),
        ];
        for (name, f) in cases {
            let mut p = ControllerParams::default();
            f(&mut p);
            let err = p.validate().unwrap_err();
            assert!(err.contains(name), "{err} should name {name}");
            let mut c = CourseController::new(p);
            // Debug text, because NaN parameters make `==` false.
            let before = format!("{c:?}");
            // step() does not re-validate (hot path): it must not panic, and
            // whatever it refuses leaves the object unchanged.
            if c.step(&inputs(0.1, 0.0), 0.01).is_err() {
                assert_eq!(format!("{c:?}"), before);
            }
        }
        assert!(ControllerParams::default().validate().is_ok());
    }

    #[test]
    fn outputs_with_unvalidated_parameters_do_not_panic() {
        let p = ControllerParams { command_limit_enabled: true, command_limit: f64::NAN, ..Default::default() };
        let o = CourseController::new(p).outputs(&inputs(0.1, 0.0));
        assert!(o.rudder_command.is_finite());
        let p = ControllerParams { sigma: 0.0, k: 0.0, ..Default::default() };
        let o = CourseController::new(p).outputs(&inputs(0.1, 0.0));
        assert!(!o.rudder_command.is_finite());
    }

    #[test]
    fn bad_step_leaves_the_controller_unchanged() {
        let mut c = CourseController::new(ControllerParams::default());
        c.step(&inputs(0.1, 0.0), 0.01).unwrap();
        let before = c.clone();
        assert!(c.step(&inputs(0.1, 0.0), 0.0).unwrap_err().contains("ts"));
        assert!(c.step(&inputs(0.1, 0.0), f64::NAN).is_err());
        let bad = ControllerInputs { yaw_rate: f64::NAN, ..inputs(0.1, 0.0) };
        assert!(c.step(&bad, 0.01).unwrap_err().contains("yaw_rate"));
        // Finite inputs whose tuning overflows: e = 1e308 − (−1e308) = inf.
        let huge = ControllerInputs { heading_desired: 1e308, heading: -1e308, ..Default::default() };
        assert!(c.step(&huge, 0.01).unwrap_err().contains("non-finite"));
        assert_eq!(c, before);
        assert!(c.validate_state().is_ok());
        c.h2[1] = f64::NAN;
        assert!(c.validate_state().unwrap_err().contains("beta2"));
    }

    #[test]
    fn law4_at_its_start_values_survives_the_mismatch_that_broke_it() {
        // Issue 16: `law = 4` alone on the paper scenario, the controller's
        // K, T, α off by −30 %, +30 %, +30 %: the shared λ1 = 2, μ1 = 0.25
        // lost the reference (RMSE ≈ 33°); law 4's own gains hold it.
        use crate::closed_loop::{ClosedLoopScenario, simulate};
        let rmse = |c: ControllerParams| {
            let mut s = ClosedLoopScenario::paper();
            s.controller = ControllerParams { k: s.ship.k * 0.7, t: s.ship.t * 1.3, alpha: s.ship.alpha * 1.3, ..c };
            simulate(&s, |_| {}).map_or(f64::INFINITY, |m| m.heading_rmse.to_degrees())
        };
        let start = ControllerParams { law: Law::SvmL2Filtered, ..Default::default() };
        let shared = ControllerParams { law4_lambda1: 2.0, law4_mu1: 0.25, ..start.clone() };
        let pd = ControllerParams { law: Law::Pd, ..Default::default() };
        let (ok, bad, pd) = (rmse(start), rmse(shared), rmse(pd));
        println!("heading RMSE: law 4 at start values {ok:.3}°, with the shared λ1, μ1 {bad:.3}°, PD {pd:.3}°");
        assert!(bad > 20.0, "the failure this guards against no longer shows");
        assert!(ok < 1.1 * pd, "law 4 at its start values: {ok}° against PD's {pd}°");
    }

    #[test]
    fn law4_in_a_seaway_caps_its_rates_at_the_paper_ships_time_scale() {
        let calm = ControllerParams { law: Law::SvmL2Filtered, t: 64.45, ..Default::default() };
        let sea = ControllerParams {
            wave_filter: WaveFilterParams { enabled: true, ..WaveFilterParams::OFF },
            ..calm.clone()
        };
        // Calm water: as set, whatever T.
        assert_eq!((calm.law4_heading_rate(), calm.law4_heading_weight()), (calm.lambda, calm.heading_weight));
        assert_eq!(calm.c2(), calm.law4_lambda1 * calm.t + 1.0 / (4.0 * calm.law4_mu1 * calm.law4_mu1));
        // A seaway on a ship slower than the paper's: λ·T, λ1·T and w·T of the paper's ship.
        let kappa = LAW4_DESIGN_T / 64.45;
        assert!((sea.law4_heading_rate() - 0.1 * kappa).abs() < 1e-15);
        assert!((sea.law4_heading_weight() - 0.35 * kappa).abs() < 1e-15);
        assert!((sea.c2() - (0.3 * kappa * 64.45 + 1.0 / 16.0)).abs() < 1e-12);
        // A gain set below the cap stays as set; a faster ship keeps its start values.
        let low = ControllerParams { lambda: 0.01, ..sea.clone() };
        assert_eq!(low.law4_heading_rate(), 0.01);
        let fast = ControllerParams { t: 5.0, ..sea.clone() };
        assert_eq!((fast.law4_heading_rate(), fast.law4_heading_weight()), (0.1, 0.35));
        // The seaway's learning rate replaces law4_eps1 only with the filter on, and only for law 4.
        assert_eq!((calm.learning_rate(), sea.learning_rate()), (calm.law4_eps1, sea.law4_wave_eps1));
        let law1 = ControllerParams { law: Law::SvmL2, ..sea.clone() };
        assert_eq!(law1.learning_rate(), law1.eps1);
    }

    #[test]
    fn law4_in_a_seaway_takes_its_yaw_rate_commands_derivative_from_the_estimate() {
        use command_filter::{RateCommand, advance};
        let calm = ControllerParams { law: Law::SvmL2Filtered, ..Default::default() };
        let sea = ControllerParams {
            wave_filter: WaveFilterParams { enabled: true, ..WaveFilterParams::OFF },
            ..calm.clone()
        };
        let wo = sea.wave_filter.gains(sea.t).bandwidth;
        // r_c on its command, moving at ṙ_c⁰ = 1e-4 rad/s²: in a seaway the
        // filter keeps following the analytic derivative; in calm water it
        // only sees the (here zero) error r_c⁰ − r_c and ṙ_c decays.
        let (r, a) = (0.01, 1e-4);
        let filter = [0.0, 0.0, r, a];
        let cmd = RateCommand { value: r, derivative: a };
        let ([.., rc, rc_dot], _) = advance(&sea, 0.0, cmd, 0.0, (filter, [0.0; 2]), 0.1);
        assert!((rc_dot - a).abs() < 1e-3 * a && (rc - (r + 0.1 * a)).abs() < 1e-9, "{rc} {rc_dot}");
        let ([.., rc_dot_calm], _) = advance(&calm, 0.0, cmd, 0.0, (filter, [0.0; 2]), 0.1);
        assert!(rc_dot_calm < 0.5 * a, "{rc_dot_calm}");
        // A jump of the command (what compass noise makes of s(e) at a
        // sample): in a seaway ṙ_c answers with at most ω_o/3 per unit of it,
        // in calm water with the 10 rad/s filter's ½ω_f, over fifty times more.
        let jump = RateCommand { value: r + 1e-5, derivative: 0.0 };
        let at_rest = [0.0, 0.0, r, 0.0];
        let ([.., kick_sea], _) = advance(&sea, 0.0, jump, 0.0, (at_rest, [0.0; 2]), 0.1);
        let ([.., kick_calm], _) = advance(&calm, 0.0, jump, 0.0, (at_rest, [0.0; 2]), 0.1);
        assert!(kick_sea <= wo / 3.0 * 1e-5 && kick_calm > 50.0 * kick_sea, "{kick_sea} vs {kick_calm}");
    }

    fn law4() -> ControllerParams {
        ControllerParams { law: Law::SvmL2Filtered, law4_svm_dictionary: false, law4_eps1: 0.1, ..Default::default() }
    }

    #[test]
    fn law4_first_sample_starts_the_filters_at_the_measurements() {
        let p = law4();
        let c = CourseController::new(p.clone());
        let inp = ControllerInputs { rudder_angle: 0.05, yaw_rate: 0.01, ..inputs(0.3, 0.0) };
        let o = c.outputs(&inp);
        // δ_f = δ, δ_f' = 0, χ = 0, r_c = r: (C9) reduces to δ + K·ζ with ζ = r_c − r = 0.
        assert_eq!((o.delta_filtered, o.chi1, o.chi2, o.yaw_rate_command), (0.05, 0.0, 0.0, 0.01));
        assert_eq!(o.zeta, 0.0);
        assert!((o.rudder_command - 0.05).abs() < 1e-15);
        // (C5) with ṙ_c = 0, ζ = 0, ē = e: K·δ⁰ = H(r) + w·s(e)/ν. At e = 0.3 rad s is past
        // the knee (slope λ) and the steeper λ_h: on the curve of constant deceleration a.
        let h = 0.01 + p.alpha * 1e-6;
        let lim = p.yaw_rate_command_limits();
        let (r_max, a) = (lim.max_yaw_rate, 0.5 * lim.max_yaw_accel);
        let s_knee = p.lambda * p.law4_knee;
        let (s1, x1) = (a / p.law4_lambda, p.law4_knee + (a / p.law4_lambda - s_knee) / p.law4_lambda);
        let s = (s1 * s1 + 2.0 * a * (0.3 - x1)).sqrt().min(r_max);
        let cross = p.heading_weight * s / p.law4_lambda;
        assert!((o.delta_d - (h + cross) / p.k).abs() < 1e-15, "{} vs {}", o.delta_d, (h + cross) / p.k);
        assert!(cross < p.heading_weight * 0.3, "s bounds the heading feedback");
    }

    #[test]
    fn law4_heading_feedback_is_continuous_monotone_and_within_its_deceleration() {
        // (C1): the pieces join, s never falls, s' ≤ ν = max(λ, λ_h), s·s' ≤ a beyond the
        // steep piece, and V_e' = s/ν (C10) where V_e is computed piece by piece.
        for p in [law4(), ControllerParams { k: 0.10942, t: 64.45, alpha: 15693.0, ..law4() }] {
            let lim = p.yaw_rate_command_limits();
            let shape = Bounded::with_limits(&p, &lim);
            let (nu, a) = (p.lambda.max(p.law4_lambda), 0.5 * lim.max_yaw_accel);
            let h = 1e-6;
            let mut prev = 0.0;
            for i in 1..20_000 {
                let x = i as f64 * 1e-4;
                let s = shape.s(x);
                assert!(s >= prev && s > 0.0 && s <= lim.max_yaw_rate, "s({x}) = {s}");
                assert!(s - prev <= nu * 1e-4 * (1.0 + 1e-9), "slope at {x}");
                let slope = (shape.s(x + h) - shape.s(x - h)) / (2.0 * h);
                if x > p.law4_knee && s < lim.max_yaw_rate * (1.0 - 1e-6) {
                    assert!(s * slope <= a * (1.0 + 1e-4) || slope <= p.law4_lambda * (1.0 + 1e-6), "s·s' at {x}");
                }
                let dv = (shape.potential(x + h) - shape.potential(x - h)) / (2.0 * h);
                assert!((dv - s / nu).abs() <= 1e-6 * (s / nu).max(1e-3), "V_e' at {x}: {dv} vs {}", s / nu);
                assert_eq!(shape.s(-x), -s);
                prev = s;
            }
            assert_eq!((shape.s(0.0), shape.potential(0.0)), (0.0, 0.0));
            // Below the knee the paper's λ, unchanged.
            assert_eq!(shape.s(0.5 * p.law4_knee), p.lambda * 0.5 * p.law4_knee);
        }
    }

    #[test]
    fn law4_filters_respect_their_limits_on_a_large_step() {
        let p = law4();
        let lim = p.yaw_rate_command_limits();
        let mut c = CourseController::new(p.clone());
        // A 90° error and a fast turn the wrong way (r = −0.3 rad/s), held for
        // 200 samples of 0.1 s: the rudder target H(r)/K saturates.
        let inp = ControllerInputs { yaw_rate: -0.3, ..inputs(90.0_f64.to_radians(), 0.0) };
        let mut prev = c.outputs(&inp).delta_filtered;
        let mut clipped = false;
        for _ in 0..200 {
            c.step(&inp, 0.1).unwrap();
            let o = c.outputs(&inp);
            assert!(o.delta_filtered.abs() <= p.filter_rudder_limit);
            assert!((o.delta_filtered - prev).abs() <= p.filter_rudder_rate_limit * 0.1 * (1.0 + 1e-12));
            assert!(c.filter[1].abs() <= p.filter_rudder_rate_limit * (1.0 + 1e-12));
            assert!(o.yaw_rate_command.abs() <= lim.max_yaw_rate);
            assert!(c.filter[3].abs() <= lim.max_yaw_accel * (1.0 + 1e-12));
            clipped |= o.delta_d.abs() > p.filter_rudder_limit;
            prev = o.delta_filtered;
        }
        assert!(clipped, "the unconstrained δ⁰ must have exceeded the limit");
        assert!(c.chi.iter().all(|v| v.is_finite() && *v != 0.0));
        assert!(c.validate_state().is_ok());
    }

    #[test]
    fn law4_lyapunov_function_decreases_on_the_nominal_ship_despite_saturation() {
        // The ship is the controller's nominal model (c_r = 0), SVM off: (C11)
        // says V of (C10) never grows, whatever the filters clip.
        use crate::nomoto::{NomotoParams, NomotoShip};
        let p = ControllerParams { svm_enabled: false, ..law4() };
        let ship_p = NomotoParams { c_r: 0.0, disturbance_amplitude: 0.0, ..NomotoParams::PAPER };
        // Spinning at 0.3 rad/s to port: δ⁰ = H(r)/K + … is far beyond the filter's 32°.
        let mut ship = NomotoShip::new(ship_p, 0.0, -0.3, 0.0);
        let mut c = CourseController::new(p);
        let h = 0.01;
        let mut v_prev = f64::INFINITY;
        let mut worst: f64 = 0.0;
        let mut saturated = 0;
        for k in 0..20_000 {
            let inp = ControllerInputs {
                heading_desired: 60.0_f64.to_radians(),
                heading: ship.heading,
                yaw_rate: ship.yaw_rate,
                rudder_angle: ship.rudder_angle,
                ..Default::default()
            };
            let o = c.outputs(&inp);
            if k > 0 {
                worst = worst.max(o.v1 - v_prev);
            }
            if o.delta_d.abs() > c.params.filter_rudder_limit {
                saturated += 1;
            }
            v_prev = o.v1;
            c.step(&inp, h).unwrap();
            ship.step(k as f64 * h, h, o.rudder_command, 0.0).unwrap();
        }
        println!("largest one-sample growth of V: {worst:e}; {saturated} saturated samples");
        assert!(saturated > 20, "the test must exercise the saturation");
        assert!(worst < 1e-6, "V grew by {worst}");
        assert!((ship.heading - 60.0_f64.to_radians()).abs() < 1e-3);
    }
}
