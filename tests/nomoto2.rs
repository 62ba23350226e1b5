//! The Nomoto2Ship FMU (docs/new-fmu.md's worked example) through its C ABI:
//!
//! ```text
//! T1·T2·r'' + (T1 + T2)·r' + r = K·(δ + T3·δ')      ψ' = r      T_E·δ' = δ_c − δ
//! ```
//!
//! Its open-loop step response against the closed-form solution of the linear
//! model (partial fractions written out here again, independently of the
//! models crate), and its closed loop with the CourseController through the
//! helmsman master (`examples/nomoto2-course-change.toml`).

use std::path::PathBuf;
use std::process::Command;

use fmi2::import::Fmu;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// ψ(t), r(t) after a step of the rudder command to `d` from rest: the inverse
/// Laplace transform of K·d·(1 + T3·s) / (s²·(1 + T1·s)(1 + T2·s)(1 + T_E·s)) and
/// of s times it, for distinct T1, T2, T_E.
fn closed_form(t: f64, d: f64, k: f64, t1: f64, t2: f64, t3: f64, te: f64) -> (f64, f64) {
    let poles = [t1, t2, te];
    let mut psi = t;
    let mut r = 1.0;
    for i in 0..3 {
        let ti = poles[i];
        let mut denom = 1.0;
        for (j, tj) in poles.iter().enumerate() {
            if j != i {
                denom *= 1.0 - tj / ti;
            }
        }
        let c = (1.0 - t3 / ti) / denom;
        r -= c * (-t / ti).exp();
        psi -= c * ti * (1.0 - (-t / ti).exp());
    }
    (k * d * psi, k * d * r)
}

#[test]
fn the_step_response_through_the_c_abi_matches_the_closed_form() {
    let fmu = Fmu::open(helmsman::fmus::path("Nomoto2Ship").unwrap()).unwrap();
    let md = fmu.model_description();
    let vr = |n: &str| md.value_reference(n).unwrap();
    let mut i = fmu.instantiate("step", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let mut p = [0.0; 5];
    i.get_real(&[vr("K"), vr("T1"), vr("T2"), vr("T3"), vr("T_E")], &mut p).unwrap();
    assert_eq!(p, [0.2, 30.0, 5.0, 10.0, 1.0], "SPEC §9 start values");
    let d = 10.0 * DEG;
    i.set_real(&[vr("rudder_command")], &[d]).unwrap();
    let (mut worst, mut out) = (0.0f64, [0.0; 3]);
    // Irregular communication steps: the internal RK4 grid covers each exactly.
    let mut t = 0.0;
    for k in 0..9000 {
        let h = [0.05, 0.1, 0.013][k % 3];
        i.do_step(t, h, true).unwrap();
        t += h;
        i.get_real(&[vr("heading"), vr("yaw_rate"), vr("rudder_angle")], &mut out).unwrap();
        let (psi, r) = closed_form(t, d, p[0], p[1], p[2], p[3], p[4]);
        worst = worst.max((out[0] - psi).abs()).max((out[1] - r).abs());
    }
    println!("t = {t:.1} s: max |error| against the closed form {worst:e}; ψ = {:.3}°", out[0] / DEG);
    assert!(worst < 1e-8, "max error {worst:e}");
    // The ship turned: r settled near K·δ, δ followed the command.
    assert!((out[1] - p[0] * d).abs() < 1e-3 * p[0] * d && (out[2] - d).abs() < 1e-12);
}

fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/nomoto2-course-change.toml")
}

#[test]
fn the_course_controller_steers_the_second_order_ship_through_a_course_change() {
    let csv = std::env::temp_dir().join(format!("helmsman-nomoto2-{}.csv", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_helmsman"))
        .args(["simulate", "--scenario", example().to_str().unwrap(), "--out", csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    let data = std::fs::read_to_string(&csv).unwrap();
    let mut lines = data.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (t, psi, cmd) = (col("time"), col("heading"), col("rudder_command"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let target = 20.0;
    let settled = rows.iter().rposition(|r| (r[psi] / DEG - target).abs() > 1.0).map_or(0.0, |i| rows[i + 1][t]);
    let overshoot = rows.iter().map(|r| r[psi] / DEG - target).fold(f64::MIN, f64::max);
    let max_cmd = rows.iter().map(|r| r[cmd].abs() / DEG).fold(0.0, f64::max);
    let last = rows.last().unwrap()[psi] / DEG;
    println!("settled within 1° at {settled} s, overshoot {overshoot:.3}°, final {last:.4}°, max |δ_c| {max_cmd:.2}°");
    assert!(settled > 0.0 && settled < 250.0, "settling time {settled} s");
    assert!(overshoot < 1.0, "overshoot {overshoot}°");
    assert!((last - target).abs() < 0.1, "final heading {last}°");
    assert!(max_cmd > 1.0 && max_cmd <= 35.0 + 1e-9, "max |δ_c| {max_cmd}°");
}
