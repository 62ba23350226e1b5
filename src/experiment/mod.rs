//! `helmsman experiment`: the studies beyond the paper (law 4, the SVM
//! dictionary) that write `EXPERIMENTS.md`, `EXPERIMENTS.json` and figures.
//!
//! Everything runs in-process through [`models::simulate_plant`], the same
//! code the FMUs wrap (their bit-identity with it is tested elsewhere), so
//! 2,600 Monte Carlo runs take seconds. Every number in the report is
//! computed here; `tests/experiments.rs` recomputes a subset and compares it
//! with the stored `EXPERIMENTS.json`.
//!
//! Layout: this module is the numerics ([`compute`] from plain
//! [`ExperimentOptions`]); `report` writes the Markdown, the JSON and the
//! figures. The command line lives in the binary.

pub mod autopilot;
mod report;
pub mod start_values;

pub use report::{report, write};

use anyhow::Result;
use models::units::DEG_TO_RAD;
use models::{
    ClosedLoopScenario, ControllerParams, Law, MarinerParams, MarinerShip, Metrics, NomotoShip, ReferenceMode, Sample,
    simulate_plant,
};
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::pso::{self, Bound, PsoOptions};

/// Steering gear of the studies: ±35°, 2.3 °/s (the "real steering gear").
pub const GEAR_LIMIT: f64 = 35.0 * DEG_TO_RAD;
/// Rudder rate limit of the studies (rad/s).
pub const GEAR_RATE: f64 = 2.3 * DEG_TO_RAD;

/// Mariner's identified cubic Nomoto model (`helmsman identify`, README).
const MARINER_K: f64 = 0.10942;
const MARINER_T: f64 = 64.45;
const MARINER_ALPHA: f64 = 15693.0;

/// The studies' options.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExperimentOptions {
    /// Monte Carlo cases.
    pub cases: usize,
    /// Seed of the Monte Carlo draws and the PSO runs.
    pub seed: u64,
}

impl Default for ExperimentOptions {
    /// 200 cases, seed 1: the stored EXPERIMENTS.json.
    fn default() -> Self {
        ExperimentOptions { cases: 200, seed: 1 }
    }
}

/// Every study's results, and the course-change trajectories the figures show.
pub struct Studies {
    /// What EXPERIMENTS.json holds.
    pub results: Results,
    /// Each course change with its samples.
    pub course_runs: Vec<(CourseChange, Vec<Sample>)>,
    /// The runs of the wave and turn studies the figures show.
    pub autopilot_runs: autopilot::AutopilotRuns,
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
    /// Every law at its start values: the Monte Carlo and the steering-gear study.
    pub start_values: start_values::StartValueStudy,
    /// Wave filter and turns by rate and radius (issue 16).
    #[serde(default)]
    pub autopilot: autopilot::AutopilotResults,
}

/// The controller of `law` on `ship`, clamped at the gear's 35°: laws 1–3
/// with the paper's gains on the Nomoto ship and the retuned gains of
/// examples/mariner-course-change.toml on the Mariner; law 4 at its start
/// values on both, given only the Mariner's nominal model (`helmsman identify`).
pub fn controller(ship: Ship, law: i32) -> ControllerParams {
    let mut c = ControllerParams { law: Law::from_i32(law).expect("law 1..=4"), ..Default::default() };
    c.command_limit_enabled = true;
    c.command_limit = GEAR_LIMIT;
    if ship == Ship::Mariner {
        (c.k, c.t, c.alpha, c.t_e) = (MARINER_K, MARINER_T, MARINER_ALPHA, 1.0);
        if law != 4 {
            (c.lambda, c.lambda1, c.lambda2) = (0.0735, 0.495, 0.13);
        }
    }
    c
}

/// Sets the support vectors and the learning rate ε1 of the law in use
/// (law 4 has its own `law4_*` copies).
pub fn set_svm(c: &mut ControllerParams, dictionary: bool, eps1: f64) {
    if c.law == Law::SvmL2Filtered {
        (c.law4_svm_dictionary, c.law4_eps1) = (dictionary, eps1);
    } else {
        (c.svm_dictionary, c.eps1) = (dictionary, eps1);
    }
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
        Svm::Paper => set_svm(&mut c, false, ControllerParams::default().eps1),
        Svm::PaperFast => set_svm(&mut c, false, 3.0),
        Svm::Dictionary => set_svm(&mut c, true, 3.0),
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
pub fn law4_design(x: &[f64]) -> ClosedLoopScenario {
    let mut s = mc_scenario(4, Svm::Dictionary, &HARD_CASE);
    (s.controller.law4_sigma, s.controller.law4_eps1, s.controller.eps2) = (x[0], x[1], x[2]);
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

/// Course changes run by [`compute`]: both ships, both references, laws 1–4, 10–90°.
pub const ANGLES: [f64; 4] = [10.0, 30.0, 60.0, 90.0];

/// Runs every study (in parallel); `progress` is told what runs next.
pub fn compute(opts: &ExperimentOptions, mut progress: impl FnMut(&str)) -> Result<Studies> {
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
    progress(&format!("course changes: {} runs", jobs.len()));
    let course_runs: Vec<(CourseChange, Vec<Sample>)> =
        jobs.par_iter().map(|&(s, r, l, a)| course_change(s, r, l, a)).collect();
    let course_changes: Vec<CourseChange> = course_runs.iter().map(|(c, _)| c.clone()).collect();

    let cases = mismatches(opts.seed, opts.cases);
    progress(&format!("Monte Carlo: {} cases x {} variants", cases.len(), MC_VARIANTS.len()));
    let monte_carlo: Vec<McRow> = MC_VARIANTS
        .iter()
        .map(|&(law, svm)| mc_row(law, svm, cases.par_iter().map(|m| mc_run(law, svm, m)).collect()))
        .collect();

    progress(&format!(
        "start values: {} scenarios x {} controllers",
        start_values::PER_CASE * cases.len(),
        start_values::CONTENDERS.len()
    ));
    let start_values = start_values::compute(&cases);

    progress("landscapes and PSO");
    let d = ControllerParams::default();
    let landscapes = vec![
        landscape("paper: law 1, paper SVM, paper scenario", paper_design, d.eps2),
        landscape("law 4, dictionary, hard mismatch case", law4_design, d.eps2),
    ];
    let paper_bounds = [Bound::new("sigma", 0.01, 2.0), Bound::new("eps1", 0.1, 1.0), Bound::new("eps2", 0.1, 1.0)];
    let wide_bounds = [Bound::new("sigma", 0.01, 2.0), Bound::new("eps1", 0.1, 30.0), Bound::new("eps2", 0.01, 1.0)];
    let pso = vec![
        pso_rerun(
            "paper: law 1, paper SVM, paper scenario",
            paper_design,
            [d.sigma, d.eps1, d.eps2],
            &paper_bounds,
            opts.seed,
        )?,
        pso_rerun(
            "law 4, dictionary, hard mismatch case",
            law4_design,
            [d.law4_sigma, d.law4_eps1, d.eps2],
            &wide_bounds,
            opts.seed,
        )?,
    ];
    progress("waves and turns");
    let (autopilot, autopilot_runs) = autopilot::compute(opts.seed);
    let results = Results {
        seed: opts.seed,
        course_changes,
        mismatches: cases,
        monte_carlo,
        landscapes,
        pso,
        start_values,
        autopilot,
    };
    Ok(Studies { results, course_runs, autopilot_runs })
}
