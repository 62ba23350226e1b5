//! The MarinerShip FMU through its C ABI (loaded with `fmi2::import`): the
//! standard manoeuvres of `mariner.md` §6 to the specification's precision,
//! the Nomoto identification of §7.2, and the course-change example with the
//! CourseController on this ship.

use fmi2::import::{Fmu, Instance};
use models::units::DEG_TO_RAD;

/// Communication step of the manoeuvres: the reference results' RK4 step.
const H: f64 = 0.05;

fn open(id: &str) -> Fmu {
    Fmu::open(helmsman::fmus::path(id).unwrap()).unwrap_or_else(|e| panic!("{id}: {e}"))
}

/// A MarinerShip in step mode at t = 0, start A (straight at U0, all zero).
fn mariner(fmu: &Fmu) -> Instance {
    let mut i = fmu.instantiate("mariner", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

struct Vrs {
    cmd: u32,
    heading: u32,
    north: u32,
    east: u32,
}

impl Vrs {
    fn of(fmu: &Fmu) -> Self {
        let md = fmu.model_description();
        let vr = |n: &str| md.value_reference(n).unwrap();
        Vrs { cmd: vr("rudder_command"), heading: vr("heading"), north: vr("north"), east: vr("east") }
    }
}

fn get(i: &mut Instance, vr: u32) -> f64 {
    let mut y = [0.0];
    i.get_real(&[vr], &mut y).unwrap();
    y[0]
}

/// A zig-zag result: the overshoots after each reversal (deg) and the
/// reversal times (s).
struct ZigZagResult {
    overshoots: Vec<f64>,
    reversals: Vec<f64>,
}

/// The δ/ψ_s zig-zag of §6, starboard first (`first` = +1) or port first
/// (−1), from start A. A reversal is located inside the step by linear
/// interpolation of ψ, and the step is split there (FMU state restored, the
/// part before the reversal stepped again with the old command).
fn zigzag(delta: f64, psi_s: f64, first: f64, reversals: usize) -> ZigZagResult {
    let fmu = open("MarinerShip");
    let v = Vrs::of(&fmu);
    let mut i = mariner(&fmu);
    let mut side = first; // the side the current rudder turns the ship to
    i.set_real(&[v.cmd], &[side * delta * DEG_TO_RAD]).unwrap();
    let (mut t, mut psi) = (0.0, 0.0);
    let mut out = ZigZagResult { overshoots: Vec::new(), reversals: Vec::new() };
    let mut peak = f64::NEG_INFINITY; // of (previous side)·ψ after a reversal
    let mut state = i.get_fmu_state().unwrap();
    while out.overshoots.len() < reversals {
        i.update_fmu_state(&mut state).unwrap();
        i.do_step(t, H, true).unwrap();
        let next = get(&mut i, v.heading) / DEG_TO_RAD;
        if side * next >= psi_s && side * psi < psi_s {
            let f = (psi_s - side * psi) / (side * next - side * psi);
            i.set_fmu_state(&state).unwrap();
            if f * H > 1e-9 {
                i.do_step(t, f * H, true).unwrap();
            }
            t += f * H;
            psi = get(&mut i, v.heading) / DEG_TO_RAD;
            if !out.reversals.is_empty() {
                out.overshoots.push(peak - psi_s);
            }
            out.reversals.push(t);
            side = -side;
            peak = f64::NEG_INFINITY;
            i.set_real(&[v.cmd], &[side * delta * DEG_TO_RAD]).unwrap();
            continue;
        }
        t += H;
        psi = next;
        if !out.reversals.is_empty() {
            peak = peak.max(-side * psi);
        }
    }
    out
}

#[test]
fn zig_zag_overshoots_match_the_specification() {
    // (δ, ψ_s, first side, [1st, 2nd, 3rd overshoot] deg, t of the 1st reversal) of §6, start A.
    let cases = [
        (10.0, 10.0, 1.0, [4.93, 4.46, 6.17], 30.0),
        (20.0, 20.0, 1.0, [7.78, 6.31, 7.20], 34.2),
        (10.0, 10.0, -1.0, [3.43, 6.19, 4.46], 34.9),
        (5.0, 5.0, 1.0, [3.07, 2.35, 4.98], 27.5),
    ];
    for (delta, psi_s, first, want, t_rev) in cases {
        let z = zigzag(delta, psi_s, first, 3);
        let side = if first > 0.0 { "stbd" } else { "port" };
        println!(
            "{delta}/{psi_s} {side}: overshoots {:.3?} deg (spec {want:?}), 1st reversal at {:.2} s (spec {t_rev})",
            z.overshoots, z.reversals[0]
        );
        for (n, (got, want)) in z.overshoots.iter().zip(want).enumerate() {
            assert!((got - want).abs() <= 0.1, "{delta}/{psi_s} {side}: overshoot {} = {got:.3}°, spec {want}°", n + 1);
        }
        assert!((z.reversals[0] - t_rev).abs() <= 0.1, "1st reversal at {} s, spec {t_rev}", z.reversals[0]);
    }
}

/// Linear interpolation of (x, y) where ψ crosses `level` between two samples.
fn at_crossing(prev: (f64, f64, f64), next: (f64, f64, f64), level: f64) -> (f64, f64) {
    let f = (level - prev.0) / (next.0 - prev.0);
    (prev.1 + f * (next.1 - prev.1), prev.2 + f * (next.2 - prev.2))
}

#[test]
fn turning_circle_matches_the_specification() {
    // 35° rudder step at t = 0 from start A; advance and transfer at 90°,
    // tactical diameter at 180° of heading change, from the execute point.
    for (side, advance, transfer, tactical) in [(1.0, 570.0, 420.0, 1029.0), (-1.0, 597.0, 440.0, 1070.0)] {
        let fmu = open("MarinerShip");
        let v = Vrs::of(&fmu);
        let mut i = mariner(&fmu);
        i.set_real(&[v.cmd], &[side * 35.0 * DEG_TO_RAD]).unwrap();
        let mut prev = (0.0, 0.0, 0.0);
        let (mut at90, mut at180) = (None, None);
        let mut t = 0.0;
        while at180.is_none() {
            i.do_step(t, H, true).unwrap();
            t += H;
            let next = (side * get(&mut i, v.heading) / DEG_TO_RAD, get(&mut i, v.north), side * get(&mut i, v.east));
            if prev.0 < 90.0 && next.0 >= 90.0 {
                at90 = Some((at_crossing(prev, next, 90.0), t));
            }
            if prev.0 < 180.0 && next.0 >= 180.0 {
                at180 = Some((at_crossing(prev, next, 180.0), t));
            }
            prev = next;
            assert!(t < 1000.0, "the ship never turned through 180°");
        }
        let ((adv, tr), t90) = at90.unwrap();
        let ((_, td), t180) = at180.unwrap();
        println!(
            "35° {}: advance {adv:.1} m (spec {advance}), transfer {tr:.1} m (spec {transfer}), tactical diameter {td:.1} m (spec {tactical}); t(90°) {t90:.1} s, t(180°) {t180:.1} s",
            if side > 0.0 { "stbd" } else { "port" }
        );
        for (name, got, want) in
            [("advance", adv, advance), ("transfer", tr, transfer), ("tactical diameter", td, tactical)]
        {
            assert!((got / want - 1.0).abs() <= 0.01, "{name} {got:.1} m vs spec {want} m");
        }
    }
}

// ---------------------------------------------------------------- identification

use helmsman::identify::{self, FitModel, Settings, ShipSignals, ZigZag, ZigZagShip};
use helmsman::master::FmuCache;
use helmsman::scenario::Value;

fn plant(id: &str, parameters: &[(&str, f64)]) -> ZigZagShip {
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    let params = parameters.iter().map(|(k, v)| (k.to_string(), Value::Real(*v))).collect();
    ZigZagShip::new(&mut cache, id, None, params, ShipSignals::default()).unwrap()
}

fn rel(got: f64, want: f64) -> f64 {
    (got / want - 1.0).abs()
}

/// The NomotoShip without its modelling error and disturbance is exactly the
/// identification model (servo aside: the fit is driven by the actual rudder).
const NOMOTO_AS_FIT_MODEL: [(&str, f64); 3] =
    [("modeling_error_yaw_rate", 0.0), ("disturbance_amplitude", 0.0), ("heading_start", 0.0)];

#[test]
fn identify_recovers_k_and_t_of_the_linear_nomoto_ship() {
    let mut params = NOMOTO_AS_FIT_MODEL.to_vec();
    params.push(("alpha", 0.0));
    let report = identify::identify(&plant("NomotoShip", &params), &Settings::default()).unwrap();
    print!("{}", identify::table(&report));
    for f in &report.fits {
        let n = f.nomoto;
        assert!(
            rel(n.k, -0.95) < 0.02 && rel(n.t, 10.31) < 0.02,
            "{}: K = {}, T = {} (truth −0.95, 10.31)",
            f.name,
            n.k,
            n.t
        );
        assert!(n.delta0.abs() < 0.01 * DEG_TO_RAD && n.alpha < 1.0, "{}: δ0 = {}, α = {}", f.name, n.delta0, n.alpha);
    }
}

#[test]
fn identify_recovers_k_t_and_alpha_of_the_cubic_nomoto_ship() {
    let report = identify::identify(&plant("NomotoShip", &NOMOTO_AS_FIT_MODEL), &Settings::default()).unwrap();
    print!("{}", identify::table(&report));
    let n = report.cubic().nomoto;
    assert_eq!(report.cubic().model, FitModel::Cubic);
    assert!(rel(n.k, -0.95) < 0.02 && rel(n.t, 10.31) < 0.02, "K = {}, T = {} (truth −0.95, 10.31)", n.k, n.t);
    assert!(rel(n.alpha, 81.75) < 0.05, "α = {} (truth 81.75)", n.alpha);
    // The rudder-to-yaw sign was found from the first swing (K < 0).
    assert!(report.runs.iter().all(|r| r.gain_sign < 0.0 && r.reversals.len() > 10));
}

#[test]
fn identify_gives_the_mariner_fits_of_the_specification() {
    let report = identify::identify(&plant("MarinerShip", &[]), &Settings::default()).unwrap();
    print!("{}", identify::table(&report));
    // mariner.md §7.2: K is determined to about ±5 %, T to about ±15 %.
    for (name, k, t) in
        [("10/10 linear", 0.0601, 31.1), ("20/20 linear", 0.0360, 23.1), ("10/10 + 20/20 linear", 0.0428, 25.6)]
    {
        let n = report.fit(name).unwrap_or_else(|| panic!("no fit {name}")).nomoto;
        assert!(rel(n.k, k) < 0.05, "{name}: K = {} vs {k}", n.k);
        assert!(rel(n.t, t) < 0.15, "{name}: T = {} vs {t}", n.t);
        assert!((n.delta0 / DEG_TO_RAD - 1.0).abs() < 0.2, "{name}: δ0 = {}° (spec about +1°)", n.delta0 / DEG_TO_RAD);
    }
    let c = report.cubic().nomoto;
    assert!(rel(c.k, 0.1094) < 0.05 && rel(c.t, 64.4) < 0.15, "cubic: K = {}, T = {}", c.k, c.t);
    assert!(rel(c.alpha, 1.57e4) < 0.15, "cubic: α = {}", c.alpha);
    // The zig-zag runs themselves reproduce §6 (no step splitting here: 0.05 s).
    let z10 = &report.runs[0];
    assert!((z10.overshoots[0] - 4.93).abs() < 0.1 && (z10.overshoots[1] - 4.46).abs() < 0.1, "{:?}", z10.overshoots);
}

#[test]
fn zig_zag_labels_parse() {
    let z: ZigZag = "20/20".parse().unwrap();
    assert_eq!((z.rudder, z.heading), (20.0, 20.0));
    assert!("20".parse::<ZigZag>().is_err());
    assert!("0/10".parse::<ZigZag>().is_err());
}

// ---------------------------------------------------------------- the command line

use std::path::PathBuf;
use std::process::{Command, Output};

fn helmsman(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_helmsman")).args(args).output().expect("run helmsman")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("helmsman-mariner-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn example() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/mariner-course-change.toml").display().to_string()
}

#[test]
fn the_mariner_course_change_settles_within_1_deg_and_stays_inside_the_rudder_limit() {
    let csv = tmp("course-change.csv");
    let o = helmsman(&["simulate", "--scenario", &example(), "--out", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let data = std::fs::read_to_string(&csv).unwrap();
    let mut lines = data.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,heading,yaw_rate,rudder_angle,rudder_command,heading_desired,yaw_rate_desired",
        "the paper scenario's columns"
    );
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 4001);
    let target = 30.0;
    // Settling: the last time |ψ − 30°| > 1°, after which it stays inside.
    let settled = rows.iter().rposition(|r| (r[1] / DEG_TO_RAD - target).abs() > 1.0).map_or(0.0, |i| rows[i + 1][0]);
    let max_cmd = rows.iter().map(|r| r[4].abs() / DEG_TO_RAD).fold(0.0, f64::max);
    let max_rudder = rows.iter().map(|r| r[3].abs() / DEG_TO_RAD).fold(0.0, f64::max);
    let last = rows.last().unwrap();
    println!(
        "settled within 1° at {settled} s; final heading {:.4}°; max |δ_c| {max_cmd:.2}°, max |δ| {max_rudder:.2}°",
        last[1] / DEG_TO_RAD
    );
    assert!(settled > 0.0 && settled < 150.0, "settling time {settled} s");
    assert!((last[1] / DEG_TO_RAD - target).abs() < 0.05, "final heading {}°", last[1] / DEG_TO_RAD);
    // The command clamp (35°) lies inside the steering gear's 40° stop.
    assert!(max_cmd <= 35.0 + 1e-9, "max |δ_c| = {max_cmd}° beyond the command limit, rudder limit 40°");
    assert!(max_rudder < 40.0);
    // It turned to starboard and the rudder did work (the test is not vacuous).
    assert!(max_cmd > 5.0 && rows.iter().all(|r| r[1] / DEG_TO_RAD > -0.5));
}

#[test]
fn identify_on_the_command_line_writes_json_for_an_fmu_and_for_a_scenario() {
    let json = tmp("nomoto-fit.json");
    let o = helmsman(&[
        "identify",
        "--fmu",
        "NomotoShip",
        "--set",
        "ship.modeling_error_yaw_rate=0",
        "--set",
        "ship.disturbance_amplitude=0",
        "--set",
        "ship.alpha=0",
        "--zigzag",
        "10/10",
        "--duration",
        "300",
        "--out",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("10/10 linear"), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let first = &v["fits"][0];
    assert_eq!(first["name"], "10/10 linear");
    let (k, t) = (first["k"].as_f64().unwrap(), first["t"].as_f64().unwrap());
    assert!(rel(k, -0.95) < 0.02 && rel(t, 10.31) < 0.02, "K = {k}, T = {t}");

    // The ship of a scenario: the instance behind [signals] heading.
    let o = helmsman(&["identify", "--scenario", &example(), "--zigzag", "10/10", "--duration", "400"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("MarinerShip (mariner of"), "{}", text(&o));

    // Errors name the problem.
    let o = helmsman(&["identify", "--fmu", "NomotoShip", "--yaw-rate", "nope"]);
    assert!(!o.status.success() && text(&o).contains("nope"), "{}", text(&o));
    let o = helmsman(&["identify", "--fmu", "NomotoShip", "--zigzag", "10"]);
    assert!(!o.status.success() && text(&o).contains("RUDDER/HEADING"), "{}", text(&o));
    let o = helmsman(&["identify"]);
    assert!(!o.status.success() && text(&o).contains("--fmu"), "{}", text(&o));
}
