//! The paper scenario (SPEC §4) for each law against the reference table.

use models::closed_loop::{ClosedLoopScenario, Metrics, simulate};
use models::controller::Law;
use models::reference::ReferenceMode;

fn run(law: Law) -> Metrics {
    let mut s = ClosedLoopScenario::paper();
    s.controller.law = law;
    simulate(&s, |_| {}).unwrap()
}

fn check(law: Law, rmse: f64, max_cmd_deg: f64) {
    let m = run(law);
    let got_cmd = m.max_abs_rudder_command.to_degrees();
    let d_rmse = (m.yaw_rate_rmse - rmse) / rmse;
    let d_cmd = (got_cmd - max_cmd_deg) / max_cmd_deg;
    println!(
        "{law:?}: yaw-rate RMSE {:.6} rad/s ({:+.3} %), max |delta_c| {:.3} deg ({:+.3} %), heading RMSE {:.6} rad, IAE {:.4}, max |delta| {:.3} deg, TV {:.4}",
        m.yaw_rate_rmse,
        100.0 * d_rmse,
        got_cmd,
        100.0 * d_cmd,
        m.heading_rmse,
        m.heading_iae,
        m.max_abs_rudder_angle.to_degrees(),
        m.rudder_command_total_variation
    );
    assert!(d_rmse.abs() < 0.03, "{law:?} RMSE {} vs {rmse}", m.yaw_rate_rmse);
    assert!(d_cmd.abs() < 0.03, "{law:?} max cmd {got_cmd} vs {max_cmd_deg}");
}

#[test]
fn svm_l2_reproduces_table() {
    check(Law::SvmL2, 0.003189, 18.07);
}

#[test]
fn pd_reproduces_table() {
    check(Law::Pd, 0.003215, 18.58);
}

#[test]
fn svm_idc_reproduces_table() {
    check(Law::SvmIdc, 0.003652, 25.93);
}

/// Relative change of the yaw-rate RMSE when the SVM terms are switched off.
fn ablation(law: Law) -> f64 {
    let on = run(law);
    let mut s = ClosedLoopScenario::paper();
    s.controller.law = law;
    s.controller.svm_enabled = false;
    let off = simulate(&s, |_| {}).unwrap();
    let rel = (off.yaw_rate_rmse - on.yaw_rate_rmse) / on.yaw_rate_rmse;
    println!(
        "{law:?} ablation: RMSE on {:.7}, off {:.7}, relative change {:+.4e} ({:+.4} %)",
        on.yaw_rate_rmse,
        off.yaw_rate_rmse,
        rel,
        100.0 * rel
    );
    // The ablation really removed something.
    assert!(off != on);
    rel
}

#[test]
fn svm_ablation_changes_rmse_by_less_than_a_tenth_of_a_percent() {
    // SPEC §4's finding, for the paper's main law (31).
    let rel = ablation(Law::SvmL2);
    assert!(rel.abs() < 1e-3, "relative change {rel}");
}

#[test]
fn svm_ablation_for_inverse_dynamics_is_below_one_percent() {
    // Law (54) feeds ξ with more gain, so the leaky integrators matter a
    // little more (measured +0.44 %), still far from an identifier's effect.
    let rel = ablation(Law::SvmIdc);
    assert!(rel.abs() < 1e-2, "relative change {rel}");
}

#[test]
fn support_vectors_sit_on_top_of_the_input() {
    // SPEC §4 finding: at 0.01 s every kernel value is >= 0.9999997, so the
    // tuning is a leaky integrator of ζ and ξ. Checked through α'_1 ≈ α'_2.
    let mut worst: f64 = 0.0;
    simulate(&ClosedLoopScenario::paper(), |x| {
        worst = worst.max((x.alpha1 - x.alpha2).abs());
    })
    .unwrap();
    println!("max |alpha'_1 - alpha'_2| = {worst:e}");
    assert!(worst < 1e-6);
}

#[test]
fn literal_pd_sign_diverges() {
    let mut s = ClosedLoopScenario::paper();
    s.controller.law = Law::Pd;
    s.controller.literal_pd_sign = true;
    let mut max_e: f64 = 0.0;
    let result = simulate(&s, |x| max_e = max_e.max(x.e.abs()));
    println!("literal PD: {result:?}, max |e| = {max_e:e} rad");
    assert!(result.is_err() || max_e > 90.0_f64.to_radians() || max_e.is_nan(), "literal PD stayed bounded");
    // And the sign-corrected law stays within a few degrees.
    s.controller.literal_pd_sign = false;
    let mut max_e_ok: f64 = 0.0;
    simulate(&s, |x| {
        if x.time > 60.0 {
            max_e_ok = max_e_ok.max(x.e.abs())
        }
    })
    .unwrap();
    assert!(max_e_ok < 1.0_f64.to_radians(), "{max_e_ok}");
}

#[test]
fn literal_zeta_variant_is_stable_but_different() {
    for law in [Law::SvmL2, Law::SvmIdc] {
        let mut s = ClosedLoopScenario::paper();
        s.controller.law = law;
        s.controller.literal_zeta_in_command = true;
        let m = simulate(&s, |_| {}).unwrap();
        let base = run(law);
        println!(
            "{law:?} literal zeta: RMSE {:.6}, max cmd {:.3} deg",
            m.yaw_rate_rmse,
            m.max_abs_rudder_command.to_degrees()
        );
        assert!(m.yaw_rate_rmse < 1.1 * base.yaw_rate_rmse);
        assert!(m.max_abs_rudder_command < 20.0_f64.to_radians());
        assert!(m != base);
    }
}

#[test]
fn course_change_through_the_reference_filter() {
    let mut s = ClosedLoopScenario::paper();
    s.reference.mode = ReferenceMode::Setpoint;
    s.heading_start = 0.0;
    s.heading_setpoint = 30.0_f64.to_radians();
    s.ship.disturbance_amplitude = 0.0;
    s.t_end = 200.0;
    let mut last = None;
    let m = simulate(&s, |x| last = Some(x.clone())).unwrap();
    let last = last.unwrap();
    assert!((last.heading - s.heading_setpoint).abs() < 0.1_f64.to_radians(), "{}", last.heading);
    assert!(m.max_abs_rudder_command < 35.0_f64.to_radians());
}

#[test]
fn limited_steering_gear_still_keeps_course() {
    let mut s = ClosedLoopScenario::paper();
    s.ship.rudder_limit_enabled = true;
    s.ship.rudder_rate_limit_enabled = true;
    s.ship.rudder_rate_limit = 7.0_f64.to_radians();
    s.controller.command_limit_enabled = true;
    let m = simulate(&s, |x| assert!(x.rudder_angle.abs() <= 35.0_f64.to_radians())).unwrap();
    println!("limited gear: RMSE {:.6}", m.yaw_rate_rmse);
    assert!(m.yaw_rate_rmse < 0.01);
}
