//! `helmsman experiment`: the studies beyond the paper (law 4, the SVM
//! dictionary) that write `EXPERIMENTS.md`, `EXPERIMENTS.json` and figures.
//!
//! Everything runs in-process through [`models::simulate_plant`], the same
//! code the FMUs wrap (their bit-identity with it is tested elsewhere), so
//! 2,600 Monte Carlo runs take seconds. Every number in the report is
//! computed here; `tests/experiments.rs` recomputes a subset and compares it
//! with the stored `EXPERIMENTS.json`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use models::units::DEG_TO_RAD;
use models::{
    ClosedLoopScenario, ControllerParams, Law, MarinerParams, MarinerShip, Metrics, NomotoShip, ReferenceMode, Sample,
    simulate_plant,
};
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::plot::{self, Panel, Series};
use crate::pso::{self, Bound, PsoOptions};

/// Steering gear of the studies: ±35°, 2.3 °/s (the "real steering gear").
pub const GEAR_LIMIT: f64 = 35.0 * DEG_TO_RAD;
/// Rudder rate limit of the studies (rad/s).
pub const GEAR_RATE: f64 = 2.3 * DEG_TO_RAD;

/// Mariner's identified cubic Nomoto model (`helmsman identify`, README).
const MARINER_K: f64 = 0.10942;
const MARINER_T: f64 = 64.45;
const MARINER_ALPHA: f64 = 15693.0;

/// Arguments of `helmsman experiment`.
#[derive(clap::Args, Debug)]
pub struct ExperimentArgs {
    /// Folder for EXPERIMENTS.md, EXPERIMENTS.json and docs/figures/experiments/ (created if missing).
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// Monte Carlo cases.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..))]
    pub cases: u32,
    /// Seed of the Monte Carlo draws and the PSO runs.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// The two ships of the course-change study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ship {
    /// NomotoShip at the paper's values: c_r = −2, open-loop unstable.
    Nomoto,
    /// The 3-DOF Mariner-class cargo ship.
    Mariner,
}

/// How the course change reaches the controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reference {
    /// HeadingReference mode 3: limits from the gear and the nominal K, T, α.
    Filtered,
    /// ψ_d jumps to the new course at t = 0 (the paper's ψ(0) ≠ ψ_d(0) case).
    Step,
}

/// One course change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CourseChange {
    /// Ship.
    pub ship: Ship,
    /// Reference.
    pub reference: Reference,
    /// Law 1–4.
    pub law: i32,
    /// Course change (deg), to starboard.
    pub angle_deg: f64,
    /// max (ψ − ψ_target) beyond the target (deg), ≥ 0.
    pub overshoot_deg: f64,
    /// Last time |ψ − ψ_target| > 1° (s); `None` if that is in the last 100 s.
    pub settle_time_s: Option<f64>,
    /// Peak-to-peak heading over the last 100 s (deg): a sustained oscillation shows here.
    pub tail_peak_to_peak_deg: f64,
    /// max |δ| (deg).
    pub max_rudder_deg: f64,
    /// Settled, overshoot < 5°, tail peak-to-peak < 0.5°.
    pub completed: bool,
}

/// One SVM variant of the Monte Carlo.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Svm {
    /// SVM terms off (svm_enabled = false).
    Off,
    /// The paper's support vectors x(k−1), x(k−2) and ε1.
    Paper,
    /// The paper's support vectors with ε1 = 3.
    PaperFast,
    /// The 5×5 dictionary with ε1 = 3.
    Dictionary,
}

impl Svm {
    fn label(self) -> &'static str {
        match self {
            Svm::Off => "off",
            Svm::Paper => "paper (x(k−1), x(k−2); ε1 = 0.1)",
            Svm::PaperFast => "paper support vectors, ε1 = 3",
            Svm::Dictionary => "dictionary 5×5, ε1 = 3",
        }
    }
}

/// Heading-RMSE distribution of one law and SVM variant over the cases.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct McRow {
    /// Law.
    pub law: i32,
    /// SVM variant.
    pub svm: Svm,
    /// Median heading RMSE (deg).
    pub median_deg: f64,
    /// 10th percentile (deg).
    pub p10_deg: f64,
    /// 90th percentile (deg).
    pub p90_deg: f64,
    /// Worst case (deg); infinite if a run failed.
    pub max_deg: f64,
    /// Runs that diverged (a model refused a step).
    pub failed: usize,
    /// Every case's heading RMSE (deg), in case order.
    pub values_deg: Vec<f64>,
}

/// One Monte Carlo case: the controller's model off by factors, the ship's c_r.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mismatch {
    /// Controller K = ship K × this.
    pub k_factor: f64,
    /// Controller T = ship T × this.
    pub t_factor: f64,
    /// Controller α = ship α × this.
    pub alpha_factor: f64,
    /// Ship c_r.
    pub c_r: f64,
}

/// Fitness over a (σ, ε1) grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Landscape {
    /// Which design and scenario.
    pub design: String,
    /// σ values (rows).
    pub sigma: Vec<f64>,
    /// ε1 values (columns).
    pub eps1: Vec<f64>,
    /// Yaw-rate RMSE (rad/s), `fitness[i][j]` at σ_i, ε1_j.
    pub fitness: Vec<Vec<f64>>,
    /// max/min over the grid.
    pub spread: f64,
}

/// A PSO run over σ, ε1, ε2.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PsoRerun {
    /// Which design and scenario.
    pub design: String,
    /// Fitness at the design's default σ, ε1, ε2.
    pub start_fitness: f64,
    /// Best fitness found.
    pub best_fitness: f64,
    /// Best [σ, ε1, ε2].
    pub best_position: Vec<f64>,
}

/// Everything the report shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// Seed of the draws.
    pub seed: u64,
    /// Course changes.
    pub course_changes: Vec<CourseChange>,
    /// The Monte Carlo cases.
    pub mismatches: Vec<Mismatch>,
    /// Heading-RMSE distributions.
    pub monte_carlo: Vec<McRow>,
    /// Fitness landscapes.
    pub landscapes: Vec<Landscape>,
    /// PSO re-runs.
    pub pso: Vec<PsoRerun>,
}

/// Law 4's settings for the paper ship with the ±35°, 2.3 °/s gear (docs/law4.md).
pub fn law4_nomoto(c: &mut ControllerParams) {
    c.law = Law::SvmL2Filtered;
    c.lambda1 = 0.3;
    c.mu1 = 2.0;
    c.eps1 = 3.0;
    c.svm_dictionary = true;
}

/// The controller of `law` on `ship` (laws 1–3: the paper's gains on the
/// Nomoto ship, the retuned gains of examples/mariner-course-change.toml on
/// the Mariner), clamped at the gear's 35°.
pub fn controller(ship: Ship, law: i32) -> ControllerParams {
    let mut c = ControllerParams { law: Law::from_i32(law).expect("law 1..=4"), ..Default::default() };
    c.command_limit_enabled = true;
    c.command_limit = GEAR_LIMIT;
    match ship {
        Ship::Nomoto => {
            if law == 4 {
                law4_nomoto(&mut c);
            }
        }
        Ship::Mariner => {
            (c.k, c.t, c.alpha, c.t_e) = (MARINER_K, MARINER_T, MARINER_ALPHA, 1.0);
            (c.lambda, c.lambda1, c.lambda2) = (0.0735, 0.495, 0.13);
            if law == 4 {
                c.law = Law::SvmL2Filtered;
                // ε1 = 0.5 already ends 30–90° turns in a limit cycle on this ship.
                c.eps1 = 0.1;
                c.svm_dictionary = true;
                (c.svm_rate_scale, c.svm_accel_scale) = (0.01, 0.0005);
            }
        }
    }
    c
}

fn course_scenario(ship: Ship, reference: Reference, c: ControllerParams, angle_deg: f64) -> ClosedLoopScenario {
    let target = angle_deg * DEG_TO_RAD;
    let mut s = ClosedLoopScenario::paper();
    s.controller = c;
    s.heading_start = 0.0;
    s.heading_setpoint = target;
    let r = &mut s.reference;
    match reference {
        Reference::Filtered => {
            r.mode = ReferenceMode::ShipLimited;
            (r.ship_k, r.ship_t, r.ship_alpha) = (s.controller.k, s.controller.t, s.controller.alpha);
            (r.rudder_limit, r.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
        }
        Reference::Step => {
            r.mode = ReferenceMode::Harmonic;
            r.amplitude = 0.0;
            r.offset = target;
        }
    }
    (s.t_end, s.step) = match ship {
        Ship::Nomoto => (400.0, 0.01),
        Ship::Mariner => (800.0, 0.1),
    };
    s
}

/// Runs `s` on `ship` (gear on, no disturbance pulse), returning every sample.
fn run_ship(ship: Ship, s: &ClosedLoopScenario) -> (Vec<Sample>, Result<Metrics, String>) {
    let mut samples = Vec::new();
    let res = match ship {
        Ship::Nomoto => {
            let mut p = s.ship.clone();
            p.rudder_limit_enabled = true;
            p.rudder_rate_limit_enabled = true;
            (p.rudder_limit, p.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
            p.disturbance_amplitude = 0.0;
            let mut plant = NomotoShip::new(p, s.heading_start, 0.0, 0.0);
            simulate_plant(&mut plant, s, |x| samples.push(x.clone()))
        }
        Ship::Mariner => {
            let p = MarinerParams { rudder_limit: GEAR_LIMIT, rudder_rate_limit: GEAR_RATE, ..Default::default() };
            let mut plant = MarinerShip::new(p, [0.0; 7]);
            simulate_plant(&mut plant, s, |x| samples.push(x.clone()))
        }
    };
    (samples, res)
}

/// One course change of `angle_deg` to starboard and its figures of merit.
pub fn course_change(ship: Ship, reference: Reference, law: i32, angle_deg: f64) -> (CourseChange, Vec<Sample>) {
    course_change_with(ship, reference, controller(ship, law), angle_deg)
}

/// [`course_change`] with any controller settings.
pub fn course_change_with(
    ship: Ship,
    reference: Reference,
    c: ControllerParams,
    angle_deg: f64,
) -> (CourseChange, Vec<Sample>) {
    let law = c.law.as_i32();
    let s = course_scenario(ship, reference, c, angle_deg);
    let (samples, res) = run_ship(ship, &s);
    let target = angle_deg * DEG_TO_RAD;
    let t_end = samples.last().map_or(0.0, |x| x.time);
    let overshoot = samples.iter().map(|x| x.heading - target).fold(0.0, f64::max) / DEG_TO_RAD;
    let last_out =
        samples.iter().filter(|x| (x.heading - target).abs() > DEG_TO_RAD).map(|x| x.time).fold(0.0, f64::max);
    let tail = samples.iter().filter(|x| x.time >= t_end - 100.0).map(|x| x.heading);
    let (lo, hi) = tail.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let max_rudder = samples.iter().map(|x| x.rudder_angle.abs()).fold(0.0, f64::max) / DEG_TO_RAD;
    let settle = (res.is_ok() && last_out < t_end - 100.0).then_some(last_out);
    let tail_pp = if res.is_ok() { (hi - lo) / DEG_TO_RAD } else { f64::INFINITY };
    let completed = settle.is_some() && overshoot < 5.0 && tail_pp < 0.5;
    let cc = CourseChange {
        ship,
        reference,
        law,
        angle_deg,
        overshoot_deg: overshoot,
        settle_time_s: settle,
        tail_peak_to_peak_deg: tail_pp,
        max_rudder_deg: max_rudder,
        completed,
    };
    (cc, samples)
}

/// The Monte Carlo cases: K, T, α factors uniform in [0.7, 1.3], c_r uniform in [−3, 0].
pub fn mismatches(seed: u64, cases: usize) -> Vec<Mismatch> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut u = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (0..cases)
        .map(|_| Mismatch {
            k_factor: 0.7 + 0.6 * u(),
            t_factor: 0.7 + 0.6 * u(),
            alpha_factor: 0.7 + 0.6 * u(),
            c_r: -3.0 * u(),
        })
        .collect()
}

/// The Monte Carlo scenario: the paper's (harmonic ψ_d, 1.5 °/s pulse at
/// 50 s, 150 s) with the gear on, started on the reference so that the RMSE
/// measures tracking under mismatch rather than the initial 10° transient.
pub fn mc_scenario(law: i32, svm: Svm, m: &Mismatch) -> ClosedLoopScenario {
    let mut s = ClosedLoopScenario::paper();
    s.heading_start = 0.0;
    s.yaw_rate_start = s.reference.amplitude * 2.0 * std::f64::consts::PI / s.reference.period;
    s.ship.c_r = m.c_r;
    s.ship.rudder_limit_enabled = true;
    s.ship.rudder_rate_limit_enabled = true;
    (s.ship.rudder_limit, s.ship.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
    let mut c = controller(Ship::Nomoto, law);
    c.k = s.ship.k * m.k_factor;
    c.t = s.ship.t * m.t_factor;
    c.alpha = s.ship.alpha * m.alpha_factor;
    match svm {
        Svm::Off => c.svm_enabled = false,
        Svm::Paper => {
            (c.svm_dictionary, c.eps1) = (false, ControllerParams::default().eps1);
        }
        Svm::PaperFast => (c.svm_dictionary, c.eps1) = (false, 3.0),
        Svm::Dictionary => (c.svm_dictionary, c.eps1) = (true, 3.0),
    }
    s.controller = c;
    s
}

/// Heading RMSE (deg) of one Monte Carlo run; infinite if it diverged.
pub fn mc_run(law: i32, svm: Svm, m: &Mismatch) -> f64 {
    let s = mc_scenario(law, svm, m);
    models::simulate(&s, |_| {}).map_or(f64::INFINITY, |x| x.heading_rmse / DEG_TO_RAD)
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

/// The distribution row of `values` (deg).
pub fn mc_row(law: i32, svm: Svm, values: Vec<f64>) -> McRow {
    let mut sorted = values.clone();
    sorted.sort_by(f64::total_cmp);
    McRow {
        law,
        svm,
        median_deg: quantile(&sorted, 0.5),
        p10_deg: quantile(&sorted, 0.1),
        p90_deg: quantile(&sorted, 0.9),
        max_deg: *sorted.last().unwrap_or(&f64::NAN),
        failed: values.iter().filter(|v| !v.is_finite()).count(),
        values_deg: values,
    }
}

/// The variants of the Monte Carlo, in table order.
pub const MC_VARIANTS: [(i32, Svm); 13] = [
    (1, Svm::Off),
    (1, Svm::Paper),
    (1, Svm::PaperFast),
    (1, Svm::Dictionary),
    (2, Svm::Off),
    (3, Svm::Off),
    (3, Svm::Paper),
    (3, Svm::PaperFast),
    (3, Svm::Dictionary),
    (4, Svm::Off),
    (4, Svm::Paper),
    (4, Svm::PaperFast),
    (4, Svm::Dictionary),
];

/// The "hard" mismatch of the landscape and PSO runs: the ship more unstable
/// and the controller's model off in every parameter.
pub const HARD_CASE: Mismatch = Mismatch { k_factor: 0.8, t_factor: 1.2, alpha_factor: 1.2, c_r: -3.0 };

fn yaw_rate_fitness(s: &ClosedLoopScenario) -> f64 {
    models::simulate(s, |_| {}).map_or(f64::INFINITY, |m| m.yaw_rate_rmse)
}

/// The paper's design (law 1, paper SVM, paper scenario) at σ, ε1, ε2.
fn paper_design(x: &[f64]) -> ClosedLoopScenario {
    let mut s = ClosedLoopScenario::paper();
    (s.controller.sigma, s.controller.eps1, s.controller.eps2) = (x[0], x[1], x[2]);
    s
}

/// Law 4 with the dictionary on the hard mismatch case at σ, ε1, ε2.
fn law4_design(x: &[f64]) -> ClosedLoopScenario {
    let mut s = mc_scenario(4, Svm::Dictionary, &HARD_CASE);
    (s.controller.sigma, s.controller.eps1, s.controller.eps2) = (x[0], x[1], x[2]);
    s
}

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect()
}

fn landscape(design: &str, f: fn(&[f64]) -> ClosedLoopScenario, eps2: f64) -> Landscape {
    let sigma = log_grid(0.05, 2.0, 7);
    let eps1 = log_grid(0.1, 30.0, 9);
    let fitness: Vec<Vec<f64>> =
        sigma.par_iter().map(|&sg| eps1.iter().map(|&e1| yaw_rate_fitness(&f(&[sg, e1, eps2]))).collect()).collect();
    let flat = fitness.iter().flatten().copied();
    let (lo, hi) = flat.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    Landscape { design: design.into(), sigma, eps1, fitness, spread: hi / lo }
}

fn pso_rerun(
    design: &str,
    f: fn(&[f64]) -> ClosedLoopScenario,
    start: [f64; 3],
    bounds: &[Bound],
    seed: u64,
) -> Result<PsoRerun> {
    let opts = PsoOptions { seed, initial: Some(start.to_vec()), ..Default::default() };
    let res = pso::minimize(bounds, &opts, |x| Ok(yaw_rate_fitness(&f(x))), |_| {})
        .map_err(|e| anyhow::anyhow!("PSO on {design}: {e:?}"))?;
    Ok(PsoRerun {
        design: design.into(),
        start_fitness: yaw_rate_fitness(&f(&start)),
        best_fitness: res.best_fitness,
        best_position: res.best_position,
    })
}

/// Where the figures go, relative to the report.
const FIGURES: &str = "docs/figures/experiments";

/// Course changes run by [`run`]: both ships, both references, laws 1–4, 10–90°.
pub const ANGLES: [f64; 4] = [10.0, 30.0, 60.0, 90.0];

/// Runs every study and writes the report into `a.out`.
pub fn run(a: ExperimentArgs) -> Result<()> {
    let figures = a.out.join(FIGURES);
    std::fs::create_dir_all(&figures).with_context(|| format!("cannot create {}", figures.display()))?;
    let mut jobs = Vec::new();
    for ship in [Ship::Nomoto, Ship::Mariner] {
        for reference in [Reference::Filtered, Reference::Step] {
            for law in 1..=4 {
                for angle in ANGLES {
                    jobs.push((ship, reference, law, angle));
                }
            }
        }
    }
    eprintln!("course changes: {} runs", jobs.len());
    let runs: Vec<(CourseChange, Vec<Sample>)> =
        jobs.par_iter().map(|&(s, r, l, a)| course_change(s, r, l, a)).collect();
    for ship in [Ship::Nomoto, Ship::Mariner] {
        for reference in [Reference::Filtered, Reference::Step] {
            course_figure(&figures, ship, reference, &runs)?;
        }
    }
    let course_changes: Vec<CourseChange> = runs.into_iter().map(|(c, _)| c).collect();

    let cases = mismatches(a.seed, a.cases as usize);
    eprintln!("Monte Carlo: {} cases x {} variants", cases.len(), MC_VARIANTS.len());
    let monte_carlo: Vec<McRow> = MC_VARIANTS
        .iter()
        .map(|&(law, svm)| mc_row(law, svm, cases.par_iter().map(|m| mc_run(law, svm, m)).collect()))
        .collect();
    mc_figure(&figures, &monte_carlo)?;

    eprintln!("landscapes and PSO");
    let d = ControllerParams::default();
    let landscapes = vec![
        landscape("paper: law 1, paper SVM, paper scenario", paper_design, d.eps2),
        landscape("law 4, dictionary, hard mismatch case", law4_design, d.eps2),
    ];
    landscape_figure(&figures, &landscapes)?;
    let paper_bounds = [Bound::new("sigma", 0.01, 2.0), Bound::new("eps1", 0.1, 1.0), Bound::new("eps2", 0.1, 1.0)];
    let wide_bounds = [Bound::new("sigma", 0.01, 2.0), Bound::new("eps1", 0.1, 30.0), Bound::new("eps2", 0.01, 1.0)];
    let pso = vec![
        pso_rerun(
            "paper: law 1, paper SVM, paper scenario",
            paper_design,
            [d.sigma, d.eps1, d.eps2],
            &paper_bounds,
            a.seed,
        )?,
        pso_rerun("law 4, dictionary, hard mismatch case", law4_design, [d.sigma, 3.0, d.eps2], &wide_bounds, a.seed)?,
    ];

    let results = Results { seed: a.seed, course_changes, mismatches: cases, monte_carlo, landscapes, pso };
    let json = a.out.join("EXPERIMENTS.json");
    std::fs::write(&json, serde_json::to_string_pretty(&results)? + "\n")
        .with_context(|| format!("cannot write {}", json.display()))?;
    let md = a.out.join("EXPERIMENTS.md");
    std::fs::write(&md, report(&results)).with_context(|| format!("cannot write {}", md.display()))?;
    println!("wrote {}, {} and {}", md.display(), json.display(), figures.display());
    Ok(())
}

fn ship_name(s: Ship) -> &'static str {
    match s {
        Ship::Nomoto => "NomotoShip (c_r = −2)",
        Ship::Mariner => "MarinerShip",
    }
}

fn reference_name(r: Reference) -> &'static str {
    match r {
        Reference::Filtered => "ship-limited reference (HeadingReference mode 3)",
        Reference::Step => "raw step of ψ_d",
    }
}

fn file_stem(ship: Ship, reference: Reference) -> String {
    format!("{}-{}", serde_plain(ship), serde_plain(reference))
}

fn serde_plain<T: Serialize>(v: T) -> String {
    serde_json::to_string(&v).unwrap_or_default().trim_matches('"').to_string()
}

fn course_figure(dir: &Path, ship: Ship, reference: Reference, runs: &[(CourseChange, Vec<Sample>)]) -> Result<()> {
    let pick = |law: i32| {
        runs.iter()
            .find(|(c, _)| c.ship == ship && c.reference == reference && c.law == law && c.angle_deg == 90.0)
            .map(|(_, s)| s)
    };
    let thin = |s: &[Sample], f: fn(&Sample) -> f64| {
        let step = (s.len() / 2000).max(1);
        let v: Vec<&Sample> = s.iter().step_by(step).collect();
        (v.iter().map(|x| x.time).collect::<Vec<_>>(), v.iter().map(|x| f(x)).collect::<Vec<_>>())
    };
    let mut heading = Vec::new();
    let mut rudder = Vec::new();
    for law in 1..=4 {
        if let Some(s) = pick(law) {
            let (t, y) = thin(s, |x| x.heading / DEG_TO_RAD);
            heading.push(Series::new(format!("law {law}"), t, y));
            let (t, y) = thin(s, |x| x.rudder_angle / DEG_TO_RAD);
            rudder.push(Series::new(format!("law {law}"), t, y));
        }
    }
    let path = dir.join(format!("course-change-{}.svg", file_stem(ship, reference)));
    let title = format!("90° course change, {}, {}, gear ±35°, 2.3 °/s", ship_name(ship), reference_name(reference));
    plot::write_svg(
        &path,
        &title,
        &[Panel::new("heading", "t [s]", "ψ [deg]", heading), Panel::new("rudder", "t [s]", "δ [deg]", rudder)],
        900,
        300,
    )
    .map_err(anyhow::Error::msg)
}

fn mc_figure(dir: &Path, rows: &[McRow]) -> Result<()> {
    let mut panels = Vec::new();
    for law in [1, 3, 4] {
        let series = rows
            .iter()
            .filter(|r| r.law == law)
            .map(|r| {
                let mut v = r.values_deg.clone();
                v.sort_by(f64::total_cmp);
                let n = v.len() as f64;
                let q: Vec<f64> = (0..v.len()).map(|i| (i as f64 + 0.5) / n).collect();
                Series::new(r.svm.label(), v.iter().map(|x| x.min(10.0)).collect(), q)
            })
            .collect();
        panels.push(Panel::new(
            format!("law {law}"),
            "heading RMSE [deg] (clipped at 10)",
            "fraction of cases",
            series,
        ));
    }
    plot::write_svg(&dir.join("monte-carlo.svg"), "Heading RMSE under model mismatch (CDF)", &panels, 900, 300)
        .map_err(anyhow::Error::msg)
}

fn landscape_figure(dir: &Path, ls: &[Landscape]) -> Result<()> {
    let panels: Vec<Panel> = ls
        .iter()
        .map(|l| {
            let series = l
                .sigma
                .iter()
                .zip(&l.fitness)
                .map(|(s, row)| {
                    Series::new(format!("σ = {s:.3}"), l.eps1.iter().map(|e| e.log10()).collect(), row.clone())
                })
                .collect();
            Panel::new(l.design.clone(), "log10 ε1", "yaw-rate RMSE [rad/s]", series)
        })
        .collect();
    plot::write_svg(&dir.join("landscape.svg"), "PSO fitness over σ and ε1 (ε2 = 0.1)", &panels, 900, 320)
        .map_err(anyhow::Error::msg)
}

fn opt(v: Option<f64>) -> String {
    v.map_or("—".into(), |x| format!("{x:.0}"))
}

/// The Markdown report.
pub fn report(r: &Results) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "# Experiments beyond the paper\n");
    let _ = writeln!(
        o,
        "Written by `cargo run --release -- experiment --seed {}` (in-process, the models the FMUs wrap). Do not edit: re-run it. \
         Law 4 and the SVM dictionary are derived in [docs/law4.md](docs/law4.md).\n",
        r.seed
    );
    let _ = writeln!(o, "## Summary\n");
    let _ = writeln!(
        o,
        "| law | course changes completed (of 16: 2 ships × 2 references × 4 angles) | Monte Carlo median heading RMSE, SVM off → best SVM variant |"
    );
    let _ = writeln!(o, "|---|---|---|");
    for law in 1..=4 {
        let done = r.course_changes.iter().filter(|c| c.law == law && c.completed).count();
        let total = r.course_changes.iter().filter(|c| c.law == law).count();
        let rows: Vec<&McRow> = r.monte_carlo.iter().filter(|x| x.law == law).collect();
        let off = rows.iter().find(|x| x.svm == Svm::Off).map(|x| x.median_deg);
        let best = rows.iter().filter(|x| x.svm != Svm::Off).min_by(|a, b| a.median_deg.total_cmp(&b.median_deg));
        let mc = match (off, best) {
            (Some(off), Some(b)) => format!(
                "{off:.4}° → {:.4}° ({}; {:+.0} %)",
                b.median_deg,
                b.svm.label(),
                100.0 * (b.median_deg / off - 1.0)
            ),
            (Some(off), None) => format!("{off:.4}° (no SVM)"),
            _ => "—".into(),
        };
        let _ = writeln!(o, "| {law} | {done} of {total} | {mc} |");
    }
    let _ = writeln!(o);
    let _ = writeln!(o, "## Course changes with a ±35°, 2.3 °/s steering gear\n");
    let _ = writeln!(
        o,
        "Both ships start at rest on course 0 and turn to starboard; no disturbance. Laws 1–3 with the paper's gains \
         (Mariner: the retuned gains of `examples/mariner-course-change.toml`), law 4 with the settings of docs/law4.md; \
         every command clamped at 35°. *Completed* = within 1° for the last 100 s, overshoot < 5°, heading \
         peak-to-peak over the last 100 s < 0.5° (no sustained oscillation). NomotoShip runs 400 s at 0.01 s, \
         MarinerShip 800 s at 0.1 s.\n"
    );
    for ship in [Ship::Nomoto, Ship::Mariner] {
        for reference in [Reference::Filtered, Reference::Step] {
            let _ = writeln!(o, "### {}, {}\n", ship_name(ship), reference_name(reference));
            let _ = writeln!(
                o,
                "| law | change | overshoot [deg] | settled (1°) [s] | tail p-p [deg] | max δ [deg] | completed |"
            );
            let _ = writeln!(o, "|---|---|---|---|---|---|---|");
            for c in r.course_changes.iter().filter(|c| c.ship == ship && c.reference == reference) {
                let _ = writeln!(
                    o,
                    "| {} | {}° | {:.2} | {} | {:.3} | {:.1} | {} |",
                    c.law,
                    c.angle_deg,
                    c.overshoot_deg,
                    opt(c.settle_time_s),
                    c.tail_peak_to_peak_deg,
                    c.max_rudder_deg,
                    if c.completed { "yes" } else { "**no**" }
                );
            }
            let _ = writeln!(o, "\n![90° course change]({FIGURES}/course-change-{}.svg)\n", file_stem(ship, reference));
        }
    }
    let _ = writeln!(o, "## Monte Carlo over model mismatch\n");
    let _ = writeln!(
        o,
        "{} cases (seed {}): the controller's K, T, α are the ship's times factors drawn uniformly from [0.7, 1.3], \
         the ship's c_r uniformly from [−3, 0]. ClosedLoopScenario: the paper's (harmonic ψ_d, 10° amplitude, 100 s period, \
         1.5 °/s pulse at 50–51 s, 150 s at 0.01 s) with the ±35°, 2.3 °/s gear, started on the reference (ψ(0) = 0, \
         r(0) = r_d(0)) so that the heading RMSE measures tracking under mismatch, not the initial transient.\n",
        r.mismatches.len(),
        r.seed
    );
    let _ = writeln!(o, "| law | SVM | median [deg] | p10 | p90 | worst | failed | median vs off |");
    let _ = writeln!(o, "|---|---|---|---|---|---|---|---|");
    for row in &r.monte_carlo {
        let off = r.monte_carlo.iter().find(|x| x.law == row.law && x.svm == Svm::Off).map(|x| x.median_deg);
        let change = off.map_or("—".into(), |off| format!("{:+.0} %", 100.0 * (row.median_deg / off - 1.0)));
        let _ = writeln!(
            o,
            "| {} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {} | {} |",
            row.law,
            row.svm.label(),
            row.median_deg,
            row.p10_deg,
            row.p90_deg,
            row.max_deg,
            row.failed,
            change
        );
    }
    let _ = writeln!(o, "\n![Monte Carlo]({FIGURES}/monte-carlo.svg)\n");
    let _ = writeln!(o, "## The PSO landscape\n");
    let _ = writeln!(
        o,
        "Yaw-rate RMSE (the paper's fitness, eq. 49) on a 7 × 9 grid of σ ∈ [0.05, 2] and ε1 ∈ [0.1, 30] (log-spaced), ε2 = 0.1:\n"
    );
    let _ = writeln!(o, "| design | min [rad/s] | max [rad/s] | max/min |");
    let _ = writeln!(o, "|---|---|---|---|");
    for l in &r.landscapes {
        let flat = l.fitness.iter().flatten().copied();
        let (lo, hi) = flat.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let _ = writeln!(o, "| {} | {:.6} | {:.6} | {:.3} |", l.design, lo, hi, l.spread);
    }
    let _ = writeln!(o, "\n![landscape]({FIGURES}/landscape.svg)\n");
    let _ = writeln!(o, "PSO (20 particles × 20 iterations, particle 0 at the design's settings) over σ, ε1, ε2:\n");
    let _ = writeln!(o, "| design | start fitness | best fitness | change | best σ, ε1, ε2 |");
    let _ = writeln!(o, "|---|---|---|---|---|");
    for p in &r.pso {
        let _ = writeln!(
            o,
            "| {} | {:.7} | {:.7} | {:+.2} % | {:.4}, {:.4}, {:.4} |",
            p.design,
            p.start_fitness,
            p.best_fitness,
            100.0 * (p.best_fitness / p.start_fitness - 1.0),
            p.best_position[0],
            p.best_position[1],
            p.best_position[2]
        );
    }
    o
}
