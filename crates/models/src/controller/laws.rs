//! The control laws, one function each, in the paper's notation (SPEC §2).
//!
//! Each law takes the sample's inputs, its errors and SVM terms, and returns
//! the desired rudder δ_d, the servo error ξ and the command δ_c before the
//! output clamp; the tuning law (33), the output clamp and V1 (19) are shared
//! and live in the parent module.

use super::command_filter::Bounded;
use super::{ControllerInputs, ControllerParams};

/// The errors of one sample t_k.
#[derive(Clone, Copy, Debug)]
pub(super) struct Errors {
    /// e = ψ_d − ψ (12).
    pub e: f64,
    /// ė = r_d − r.
    pub e_dot: f64,
    /// f(ψ, ψ') = 1 + α·r² of (11).
    pub f: f64,
    /// ζ = ė + λ·e (14); law 4: r_c − r with the filtered r_c (C3).
    pub zeta: f64,
}

/// The SVM terms of one sample (0 when the SVM is inactive).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct SvmTerms {
    /// Σα'_i·k(x_i, x), the heading channel.
    pub alpha: f64,
    /// Σβ'_j·k(x_j, x), the servo channel.
    pub beta: f64,
}

/// What a law commands at one sample.
#[derive(Clone, Copy, Debug)]
pub(super) struct Command {
    /// Desired rudder δ_d (11); PD: its unclamped command; law 4: δ⁰ (C5).
    pub delta_d: f64,
    /// Servo error ξ (13); PD: the servo lag δ_c − δ; law 4: δ_f − δ (C9).
    pub xi: f64,
    /// Rudder command δ_c before the output clamp.
    pub delta_c: f64,
}

/// The servo error the command acts on: ξ, which the proof (32) needs, or
/// the printed ζ of (30)/(31) and (51).
fn servo_error(p: &ControllerParams, err: &Errors, xi: f64) -> f64 {
    if p.literal_zeta_in_command { err.zeta } else { xi }
}

/// Law 1, SVM + L2-gain (SPEC §2.1): (11) with u1 = Σα'k + λ1·T·ζ (30),
/// ξ = δ_d − δ (13), and (16) δ_c = δ_d + u2 with u2 = Σβ'k + λ2·T_E·ξ (30).
pub(super) fn svm_l2(p: &ControllerParams, inp: &ControllerInputs, err: &Errors, svm: SvmTerms) -> Command {
    let u1 = svm.alpha + p.lambda1 * p.t * err.zeta;
    let delta_d = (p.t * inp.yaw_accel_desired + err.f * inp.yaw_rate_desired + u1) / p.k;
    let xi = delta_d - inp.rudder_angle;
    let u2 = svm.beta + p.lambda2 * p.t_e * servo_error(p, err, xi);
    Command { delta_d, xi, delta_c: delta_d + u2 }
}

/// Law 2, PD (SPEC §2.2): (50) with sign(K), so that it is negative feedback
/// for K < 0. PD has no δ_d: the command plays its part, so ξ is the servo lag.
pub(super) fn pd(p: &ControllerParams, inp: &ControllerInputs, err: &Errors) -> Command {
    let raw = p.k1 * err.e + p.k2 * err.e_dot;
    let delta_c = if p.literal_pd_sign { raw } else { p.k.signum() * raw };
    Command { delta_d: delta_c, xi: delta_c - inp.rudder_angle, delta_c }
}

/// Law 3, SVM + inverse dynamic compensation (SPEC §2.3): (51)
/// u1 = Tλė − fė + e + (1/(4μ1²) + r2²)ζ − 2r2²λe + Σα'k + λ1Tζ, δ_d of (11),
/// and (54) δ_c = δ_d + Kζ − ξ + Σβ'k + λ2·T_E·ξ.
///
/// The printed variant is u2 of (51), Kζ − ζ + Σβ'k + λ2·T_E·ζ. Swapping only
/// the λ2 term would cancel the −ξ against δ_d, leaving δ' ∝ (K + λ2·T_E)·ζ,
/// an integrator of the wrong sign that diverges.
pub(super) fn svm_idc(p: &ControllerParams, inp: &ControllerInputs, err: &Errors, svm: SvmTerms) -> Command {
    let Errors { e, e_dot, f, zeta } = *err;
    let r2sq = p.r2 * p.r2;
    let u1 = p.t * p.lambda * e_dot - f * e_dot + e + (1.0 / (4.0 * p.mu1 * p.mu1) + r2sq) * zeta
        - 2.0 * r2sq * p.lambda * e
        + svm.alpha
        + p.lambda1 * p.t * zeta;
    let delta_d = (p.t * inp.yaw_accel_desired + f * inp.yaw_rate_desired + u1) / p.k;
    let xi = delta_d - inp.rudder_angle;
    let servo_err = servo_error(p, err, xi);
    let delta_c = delta_d + p.k * zeta - servo_err + svm.beta + p.lambda2 * p.t_e * servo_err;
    Command { delta_d, xi, delta_c }
}

/// What law 4 commands, with the compensated errors the tuning and V use.
#[derive(Clone, Copy, Debug)]
pub(super) struct FilteredCommand {
    /// δ⁰ (C5), ξ = δ_f − δ and δ_c (C9).
    pub command: Command,
    /// ζ̄ = ζ − χ2 (C4), the error H1' learns from.
    pub zeta_bar: f64,
    /// w·V_e(ē), the heading term of V (C10).
    pub heading_potential: f64,
}

/// Law 4, SVM + L2-gain by command-filtered backstepping (docs/law4.md):
/// compensated errors ē = e − χ1, ζ̄ = ζ − χ2 (C4), the unconstrained
/// rudder K·δ⁰ = T·ṙ_c + H(r) + Σα'k + c2·ζ + w·s(ē)/ν with H(r) = r + α·r³
/// (C5), and δ_c = δ + T_E·δ_f' + λ2·T_E·ξ + K·ζ̄ + Σβ'k with ξ = δ_f − δ
/// (C9). `filter` = [δ_f, δ_f', r_c, ṙ_c] and `chi` = [χ1, χ2] as of t_k.
pub(super) fn svm_l2_filtered(
    p: &ControllerParams,
    inp: &ControllerInputs,
    err: &Errors,
    svm: SvmTerms,
    shape: &Bounded,
    filter: [f64; 4],
    chi: [f64; 2],
) -> FilteredCommand {
    let (r, delta) = (inp.yaw_rate, inp.rudder_angle);
    let e_bar = err.e - chi[0];
    let zeta_bar = err.zeta - chi[1];
    let h_r = r + p.alpha * r * r * r;
    // The cross term w·s(ē)/ν cancels the heading stage's ē' = ζ̄ − s(ē) in V'.
    let cross = p.law4_heading_weight() * shape.s_over_nu(e_bar);
    let delta_0 = (p.t * filter[3] + h_r + svm.alpha + p.c2() * err.zeta + cross) / p.k;
    let xi = filter[0] - delta;
    let delta_c = delta + p.t_e * filter[1] + p.lambda2 * p.t_e * xi + p.k * zeta_bar + svm.beta;
    FilteredCommand {
        command: Command { delta_d: delta_0, xi, delta_c },
        zeta_bar,
        heading_potential: p.law4_heading_weight() * shape.potential(e_bar),
    }
}
