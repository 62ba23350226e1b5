//! Course controllers of the paper (SPEC §2): the SVM + L2-gain law
//! (eq. 11, 16, 30, 31, 33), the PD baseline (eq. 50, sign corrected) and
//! SVM + inverse dynamic compensation (eq. 51–54).
//!
//! The controller is sampled: [`CourseController::outputs`] is the direct
//! feedthrough δ_c(t_k) from the inputs at t_k and the internal state as of
//! t_k; [`CourseController::step`] then advances the on-line tuning law (33)
//! by forward Euler and shifts the support-vector history (eq. 48).

use crate::{clamp, finite, non_negative, positive};
use serde::{Deserialize, Serialize};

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
}

impl Law {
    /// The law for its interface number 1, 2 or 3.
    pub fn from_i32(v: i32) -> Option<Law> {
        match v {
            1 => Some(Law::SvmL2),
            2 => Some(Law::Pd),
            3 => Some(Law::SvmIdc),
            _ => None,
        }
    }

    /// The interface number of the law.
    pub fn as_i32(self) -> i32 {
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
}

impl Default for ControllerParams {
    /// The paper's gains, PSO result and nominal model (SPEC §2, §4).
    fn default() -> Self {
        Self {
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
            command_limit: 35.0_f64.to_radians(),
        }
    }
}

impl ControllerParams {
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
        Ok(())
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
    /// Desired rudder angle δ_d (rad) (eq. 11); under PD the unclamped PD command.
    pub delta_d: f64,
}

/// The sampled course controller: parameters and the tuning state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CourseController {
    /// Gains, SVM parameters and nominal model.
    pub params: ControllerParams,
    /// H1' = [α'_1, α'_2] (eq. 32), starts at 0.
    pub h1: [f64; 2],
    /// H2' = [β'_1, β'_2] (eq. 32), starts at 0.
    pub h2: [f64; 2],
    /// Support vectors [x_1, x_2] = [x(k−1), x(k−2)] for the next sample (eq. 48), x = [e, ė].
    pub history: [[f64; 2]; 2],
    /// Whether a sample has been taken; before it both support vectors are the current input.
    pub started: bool,
}

/// Everything one evaluation of the law produces, including what the tuning needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Evaluation {
    out: ControllerOutputs,
    x: [f64; 2],
    phi: [f64; 2],
}

/// Gaussian kernel k(a, b) = exp(−‖a − b‖² / (2σ²)) (eq. 46).
pub fn kernel(a: [f64; 2], b: [f64; 2], sigma: f64) -> f64 {
    let d0 = a[0] - b[0];
    let d1 = a[1] - b[1];
    (-(d0 * d0 + d1 * d1) / (2.0 * sigma * sigma)).exp()
}

impl CourseController {
    /// A controller with zero Lagrangian factors and no history.
    pub fn new(params: ControllerParams) -> Self {
        Self { params, h1: [0.0; 2], h2: [0.0; 2], history: [[0.0; 2]; 2], started: false }
    }

    /// Whether the SVM terms and their tuning are active for the chosen law.
    fn svm_active(&self) -> bool {
        self.params.svm_enabled && self.params.law != Law::Pd
    }

    fn evaluate(&self, inp: &ControllerInputs) -> Evaluation {
        let p = &self.params;
        let (psi_d, r_d, a_d) = (inp.heading_desired, inp.yaw_rate_desired, inp.yaw_accel_desired);
        let (r, delta) = (inp.yaw_rate, inp.rudder_angle);
        let e = psi_d - inp.heading; // (12)
        let e_dot = r_d - r;
        let zeta = e_dot + p.lambda * e; // (14)
        let f = 1.0 + p.alpha * r * r; // f(ψ, ψ') of (11)

        // (47), (48): x = [e, ė]; support vectors x(k−1), x(k−2).
        let x = [e, e_dot];
        let [x1, x2] = if self.started { self.history } else { [x, x] };
        let phi = [kernel(x1, x, p.sigma), kernel(x2, x, p.sigma)];
        let (sum_alpha, sum_beta) = if self.svm_active() {
            (self.h1[0] * phi[0] + self.h1[1] * phi[1], self.h2[0] * phi[0] + self.h2[1] * phi[1])
        } else {
            (0.0, 0.0)
        };

        let (delta_d, xi, delta_c) = match p.law {
            Law::SvmL2 => {
                // (11) with u1 = Σα'k + λ1·T·ζ (30).
                let u1 = sum_alpha + p.lambda1 * p.t * zeta;
                let delta_d = (p.t * a_d + f * r_d + u1) / p.k;
                let xi = delta_d - delta; // (13)
                // (30) u2 = Σβ'k + λ2·T_E·ξ (printed: ζ); (16) δ_c = δ_d + u2.
                let servo_err = if p.literal_zeta_in_command { zeta } else { xi };
                let u2 = sum_beta + p.lambda2 * p.t_e * servo_err;
                (delta_d, xi, delta_d + u2)
            }
            Law::Pd => {
                // (50) with sign(K) so that it is negative feedback for K < 0.
                let raw = p.k1 * e + p.k2 * e_dot;
                let delta_c = if p.literal_pd_sign { raw } else { p.k.signum() * raw };
                // No δ_d in PD: the command itself plays its part, so ξ is the servo lag.
                (delta_c, delta_c - delta, delta_c)
            }
            Law::SvmIdc => {
                // (51) u1 = Tλė − fė + e + (1/(4μ1²) + r2²)ζ − 2r2²λe + Σα'k + λ1Tζ.
                let r2sq = p.r2 * p.r2;
                let u1 = p.t * p.lambda * e_dot - f * e_dot + e + (1.0 / (4.0 * p.mu1 * p.mu1) + r2sq) * zeta
                    - 2.0 * r2sq * p.lambda * e
                    + sum_alpha
                    + p.lambda1 * p.t * zeta;
                let delta_d = (p.t * a_d + f * r_d + u1) / p.k; // (11)
                let xi = delta_d - delta; // (13)
                // (54) δ_c = δ_d + Kζ − ξ + Σβ'k + λ2·T_E·ξ. Printed variant: u2 of
                // (51), Kζ − ζ + Σβ'k + λ2·T_E·ζ. Swapping only the λ2 term would
                // cancel the −ξ against δ_d, leaving δ' ∝ (K + λ2·T_E)·ζ, an
                // integrator of the wrong sign that diverges.
                let servo_err = if p.literal_zeta_in_command { zeta } else { xi };
                let delta_c = delta_d + p.k * zeta - servo_err + sum_beta + p.lambda2 * p.t_e * servo_err;
                (delta_d, xi, delta_c)
            }
        };

        let rudder_command =
            if p.command_limit_enabled { clamp(delta_c, -p.command_limit, p.command_limit) } else { delta_c };
        let (h1, h2) = if p.law == Law::Pd { ([0.0; 2], [0.0; 2]) } else { (self.h1, self.h2) };
        let v1 = 0.5 * e * e + 0.5 * p.t * zeta * zeta + 0.5 * p.t_e * xi * xi; // (19)
        Evaluation {
            out: ControllerOutputs {
                rudder_command,
                alpha1: h1[0],
                alpha2: h1[1],
                beta1: h2[0],
                beta2: h2[1],
                e,
                zeta,
                xi,
                v1,
                delta_d,
            },
            x,
            phi,
        }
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
        if !ts.is_finite() || ts <= 0.0 {
            return Err(format!("sample time ts = {ts} must be finite and > 0"));
        }
        for (name, v) in [
            ("heading_desired", inp.heading_desired),
            ("yaw_rate_desired", inp.yaw_rate_desired),
            ("yaw_accel_desired", inp.yaw_accel_desired),
            ("heading", inp.heading),
            ("yaw_rate", inp.yaw_rate),
            ("rudder_angle", inp.rudder_angle),
        ] {
            if !v.is_finite() {
                return Err(format!("input {name} = {v} is not finite"));
            }
        }
        let ev = self.evaluate(inp);
        let p = &self.params;
        let (mut h1, mut h2) = (self.h1, self.h2);
        if self.svm_active() {
            let (zeta, xi) = (ev.out.zeta, ev.out.xi);
            // H2' learns from ξ (the error its u2 term acts on, as in (32));
            // the printed variant keeps the paper's ζ throughout.
            let err2 = if p.literal_zeta_in_command { zeta } else { xi };
            let norm = (zeta * zeta + xi * xi).sqrt(); // ‖[ζ, ξ]‖, eq. (34)
            for i in 0..2 {
                // (33) H1' ← H1' + Ts(ε1·φ·ζ − ε2·|ζ|·H1').
                h1[i] += ts * (p.eps1 * ev.phi[i] * zeta - p.eps2 * zeta.abs() * h1[i]);
                // (33) H2' ← H2' + Ts(ε1·φ·ξ − ε2·‖[ζ, ξ]‖·H2').
                h2[i] += ts * (p.eps1 * ev.phi[i] * err2 - p.eps2 * norm * h2[i]);
            }
        }
        let history = if self.started { [ev.x, self.history[0]] } else { [ev.x, ev.x] };
        let all_finite = h1.iter().chain(&h2).chain(history.iter().flatten()).all(|v| v.is_finite());
        if !all_finite {
            return Err(format!(
                "controller state became non-finite (alpha' = {h1:?}, beta' = {h2:?}, x = {:?})",
                ev.x
            ));
        }
        self.h1 = h1;
        self.h2 = h2;
        self.history = history;
        self.started = true;
        Ok(())
    }

    /// Checks the parameters and that every internal value is finite (e.g.
    /// after deserialising a saved state).
    pub fn validate_state(&self) -> Result<(), String> {
        self.params.validate()?;
        let named = [
            ("alpha1", self.h1[0]),
            ("alpha2", self.h1[1]),
            ("beta1", self.h2[0]),
            ("beta2", self.h2[1]),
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
    fn law_numbers_round_trip() {
        for l in [Law::SvmL2, Law::Pd, Law::SvmIdc] {
            assert_eq!(Law::from_i32(l.as_i32()), Some(l));
        }
        assert_eq!(Law::from_i32(0), None);
        assert_eq!(Law::from_i32(4), None);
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
        assert_eq!((c.h1, c.h2), ([0.0; 2], [0.0; 2]));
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
        let cases: [Mutation; 9] = [
            ("sigma", |p| p.sigma = 0.0),
            ("K", |p| p.k = 0.0),
            ("T", |p| p.t = -1.0),
            ("T_E", |p| p.t_e = 0.0),
            ("mu1", |p| p.mu1 = 0.0),
            ("eps1", |p| p.eps1 = -0.1),
            ("eps2", |p| p.eps2 = f64::NAN),
            ("command_limit", |p| p.command_limit = 0.0),
            ("lambda", |p| p.lambda = f64::INFINITY),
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
}
