//! Law 4 at its start values against laws 1–3 at theirs (issue 16, items 1
//! and 2): a Monte Carlo over model mismatch, with and without the steering
//! gear, on the paper's harmonic reference and on course changes; and the
//! steering-gear study of docs/steering-gear.md with law 4 added.
//!
//! Every controller is `ControllerParams { law, ..Default::default() }` with
//! only its nominal K, T, α replaced by the mismatched ones: what a user gets
//! who picks a law and leaves everything else alone.

use std::fmt::Write as _;

use models::units::DEG_TO_RAD;
use models::{ClosedLoopScenario, ControllerParams, Law, ReferenceMode};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{ANGLES, GEAR_LIMIT, GEAR_RATE, Mismatch};

/// The controllers compared: (law, svm_enabled), all else at start values.
pub const CONTENDERS: [(i32, bool); 5] = [(1, true), (2, true), (3, true), (4, true), (4, false)];

/// A run converged when max |e| over its last [`TAIL_S`] seconds is below this (deg).
pub const TAIL_LIMIT_DEG: f64 = 2.0;
/// Length of the tail of a run that decides convergence (s).
pub const TAIL_S: f64 = 50.0;
/// Length of a course-change run (s).
const TURN_S: f64 = 300.0;
/// ψ(0) of the steering-gear study (deg), as in docs/steering-gear.md.
pub const GEAR_STUDY_HEADINGS: [f64; 11] = [5.0, 7.5, 8.0, 9.5, 10.0, 12.0, 12.5, 15.0, 20.0, 25.0, 30.0];

/// What the closed loop is asked to do.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Task {
    /// The paper's harmonic ψ_d with its 1.5 °/s pulse, 150 s, started on the reference.
    Harmonic,
    /// The paper scenario itself: the same, started at ψ(0) = 10°, r(0) = 0.
    PaperStart,
    /// A course change of this many degrees to starboard through HeadingReference
    /// mode 3 (limits from the controller's nominal model and the gear), from rest, 300 s.
    CourseChange(f64),
}

/// One scenario of the Monte Carlo: a mismatch case, a task, gear on or off.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Index into the study's mismatch cases.
    pub case: usize,
    /// Task.
    pub task: Task,
    /// The ±35°, 2.3 °/s steering gear.
    pub gear: bool,
}

/// One contender over every scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContenderRuns {
    /// Law 1–4.
    pub law: i32,
    /// svm_enabled.
    pub svm_enabled: bool,
    /// Heading RMSE of each scenario (deg), in scenario order; infinite if a model refused a step.
    pub rmse_deg: Vec<f64>,
    /// max |e| over the last 50 s of each scenario (deg).
    pub tail_deg: Vec<f64>,
}

impl ContenderRuns {
    /// Whether scenario `i` converged.
    pub fn converged(&self, i: usize) -> bool {
        self.rmse_deg[i].is_finite() && self.tail_deg[i] < TAIL_LIMIT_DEG
    }
}

/// The scenarios a summary row covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Group {
    /// Harmonic started on the reference and course changes: the RMSE measures tracking under mismatch.
    Tracking,
    /// [`Task::Harmonic`]: tracking under mismatch.
    Harmonic,
    /// [`Task::PaperStart`]: the RMSE is mostly the initial 10° transient.
    PaperStart,
    /// [`Task::CourseChange`].
    CourseChange,
}

impl Group {
    /// In table order.
    pub const ALL: [Group; 4] = [Group::Tracking, Group::Harmonic, Group::CourseChange, Group::PaperStart];

    /// Whether the group's RMSE measures tracking (not an initial transient).
    pub fn measures_tracking(self) -> bool {
        self != Group::PaperStart
    }

    /// Whether the group holds a scenario of `task`.
    pub fn holds(self, task: &Task) -> bool {
        match self {
            Group::Tracking => *task != Task::PaperStart,
            Group::Harmonic => *task == Task::Harmonic,
            Group::PaperStart => *task == Task::PaperStart,
            Group::CourseChange => matches!(task, Task::CourseChange(_)),
        }
    }

    fn label(self) -> &'static str {
        match self {
            Group::Tracking => "tracking (harmonic started on it + course change)",
            Group::Harmonic => "harmonic, started on it",
            Group::PaperStart => "harmonic, ψ(0) = 10°",
            Group::CourseChange => "course change",
        }
    }
}

/// The summary of one contender on one group of scenarios.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Which scenarios.
    pub group: Group,
    /// Scenarios in the group.
    pub total: usize,
    /// Of them, those on which laws 1–3 all converge.
    pub common: usize,
    /// Law 1–4.
    pub law: i32,
    /// svm_enabled.
    pub svm_enabled: bool,
    /// Scenarios of the group converged.
    pub converged: usize,
    /// Median heading RMSE (deg) on the group's scenarios where laws 1–3 all converge.
    pub median_common_deg: f64,
    /// 90th percentile there (deg).
    pub p90_common_deg: f64,
    /// Median heading RMSE over all the group's scenarios (deg).
    pub median_all_deg: f64,
    /// 90th percentile over all the group's scenarios (deg).
    pub p90_all_deg: f64,
}

/// One row of the steering-gear study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GearStudyRow {
    /// Law 1–4, at its start values.
    pub law: i32,
    /// ψ(0) (deg).
    pub heading_start_deg: f64,
    /// max |e| over 100–150 s (deg); infinite if a model refused a step.
    pub tail_deg: f64,
    /// tail_deg ≤ 1° (the study's "holds").
    pub holds: bool,
}

/// Everything this study stores in EXPERIMENTS.json.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StartValueStudy {
    /// Mismatch cases used (the first of the Monte Carlo's); the scenarios are [`scenarios`] of it.
    pub cases: usize,
    /// Each contender's runs.
    pub runs: Vec<ContenderRuns>,
    /// Each group's summary of each contender.
    pub summary: Vec<Summary>,
    /// The steering-gear study at start values.
    pub steering_gear: Vec<GearStudyRow>,
    /// Law 4 from ψ(0) = 10° with its heading stage or learning rate changed.
    #[serde(default)]
    pub paper_start_variants: Vec<PaperStartVariant>,
}

/// Law 4 on the ψ(0) = 10° scenarios with the rate λ_h of its heading stage
/// beyond the knee, the knee and its kernel width σ changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperStartVariant {
    /// λ_h (`law4_lambda`, 1/s).
    pub law4_lambda: f64,
    /// The knee (`law4_knee`, deg).
    pub law4_knee_deg: f64,
    /// σ (`law4_sigma`).
    pub law4_sigma: f64,
    /// Scenarios of the group.
    pub total: usize,
    /// Of which law 4 converged on.
    pub converged: usize,
    /// Scenarios where laws 1–3 converge.
    pub common: usize,
    /// Median heading RMSE on those (deg).
    pub median_deg: f64,
    /// p90 on those (deg).
    pub p90_deg: f64,
}

/// (λ_h, knee in deg, σ) of the ψ(0) = 10° variants: the start values first;
/// then the heading stage at the paper's λ throughout with the paper's and
/// law 4's σ, the fast stage with the paper's σ, and the neighbours of the
/// start values in σ, λ_h and the knee.
pub const PAPER_START_VARIANTS: [(f64, f64, f64); 10] = [
    (0.3, 0.25, 0.6),
    (0.1, 0.25, 0.4356),
    (0.1, 0.25, 0.6),
    (0.3, 0.25, 0.4356),
    (0.3, 0.25, 0.55),
    (0.3, 0.25, 0.65),
    (0.25, 0.25, 0.6),
    (0.35, 0.25, 0.6),
    (0.3, 0.5, 0.6),
    (0.3, 0.0, 0.6),
];

/// Law 4 on the group's scenarios with (λ_h, knee, σ) changed.
pub fn paper_start_variant(
    cases: &[Mismatch],
    scenarios: &[Scenario],
    runs: &[ContenderRuns],
    (lambda_h, knee_deg, sigma): (f64, f64, f64),
) -> PaperStartVariant {
    let paper: Vec<&ContenderRuns> = runs.iter().filter(|r| r.law <= 3).collect();
    let members: Vec<usize> = (0..scenarios.len()).filter(|&i| Group::PaperStart.holds(&scenarios[i].task)).collect();
    let r: Vec<(usize, f64, f64)> = members
        .par_iter()
        .map(|&i| {
            let sc = &scenarios[i];
            let mut s = scenario(4, true, &cases[sc.case], sc);
            let c = &mut s.controller;
            (c.law4_lambda, c.law4_knee, c.law4_sigma) = (lambda_h, knee_deg * DEG_TO_RAD, sigma);
            let (rmse, tail) = rmse_and_tail(&s, TAIL_S);
            (i, rmse, tail)
        })
        .collect();
    let common: Vec<f64> = r.iter().filter(|x| paper.iter().all(|p| p.converged(x.0))).map(|x| x.1).collect();
    PaperStartVariant {
        law4_lambda: lambda_h,
        law4_knee_deg: knee_deg,
        law4_sigma: sigma,
        total: members.len(),
        converged: r.iter().filter(|x| x.1.is_finite() && x.2 < TAIL_LIMIT_DEG).count(),
        common: common.len(),
        median_deg: quantile(common.iter().copied(), 0.5),
        p90_deg: quantile(common.iter().copied(), 0.9),
    }
}

/// Scenarios per mismatch case.
pub const PER_CASE: usize = 6;

/// The scenarios of `cases` mismatch cases: the harmonic reference started
/// on it and from the paper's ψ(0) = 10°, and one course change (10, 30, 60,
/// 90° in turn), each without and with the gear.
pub fn scenarios(cases: usize) -> Vec<Scenario> {
    let mut v = Vec::with_capacity(PER_CASE * cases);
    for case in 0..cases {
        for task in [Task::Harmonic, Task::PaperStart, Task::CourseChange(ANGLES[case % ANGLES.len()])] {
            for gear in [false, true] {
                v.push(Scenario { case, task, gear });
            }
        }
    }
    v
}

/// The closed loop of one scenario for the contender (law, svm_enabled).
pub fn scenario(law: i32, svm_enabled: bool, m: &Mismatch, sc: &Scenario) -> ClosedLoopScenario {
    let mut s = ClosedLoopScenario::paper();
    s.ship.c_r = m.c_r;
    if sc.gear {
        s.ship.rudder_limit_enabled = true;
        s.ship.rudder_rate_limit_enabled = true;
        (s.ship.rudder_limit, s.ship.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
    }
    let mut c = ControllerParams { law: Law::from_i32(law).expect("law 1..=4"), svm_enabled, ..Default::default() };
    (c.k, c.t, c.alpha) = (s.ship.k * m.k_factor, s.ship.t * m.t_factor, s.ship.alpha * m.alpha_factor);
    s.heading_start = 0.0;
    match sc.task {
        Task::Harmonic => {
            s.yaw_rate_start = s.reference.amplitude * 2.0 * std::f64::consts::PI / s.reference.period;
        }
        Task::PaperStart => s.heading_start = ClosedLoopScenario::paper().heading_start,
        Task::CourseChange(angle_deg) => {
            s.ship.disturbance_amplitude = 0.0;
            s.heading_setpoint = angle_deg * DEG_TO_RAD;
            let r = &mut s.reference;
            r.mode = ReferenceMode::ShipLimited;
            (r.ship_k, r.ship_t, r.ship_alpha) = (c.k, c.t, c.alpha);
            (r.rudder_limit, r.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
            s.t_end = TURN_S;
        }
    }
    s.controller = c;
    s
}

/// Heading RMSE (deg) and max |e| over the last `tail_s` seconds (deg) of `s`; infinite if it diverged.
fn rmse_and_tail(s: &ClosedLoopScenario, tail_s: f64) -> (f64, f64) {
    let from = s.t_end - tail_s - 1e-9;
    let mut tail: f64 = 0.0;
    let res = models::simulate(s, |x| {
        if x.time >= from {
            tail = tail.max((x.heading_desired - x.heading).abs());
        }
    });
    match res {
        Ok(m) if m.heading_rmse.is_finite() => (m.heading_rmse / DEG_TO_RAD, tail / DEG_TO_RAD),
        _ => (f64::INFINITY, f64::INFINITY),
    }
}

/// Heading RMSE and tail error (deg) of one Monte Carlo run.
pub fn run(law: i32, svm_enabled: bool, m: &Mismatch, sc: &Scenario) -> (f64, f64) {
    rmse_and_tail(&scenario(law, svm_enabled, m, sc), TAIL_S)
}

fn quantile(values: impl Iterator<Item = f64>, q: f64) -> f64 {
    let mut v: Vec<f64> = values.collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// The summaries of `runs` over `scenarios` (laws 1–3 must be among the runs), group by group.
pub fn summarize(scenarios: &[Scenario], runs: &[ContenderRuns]) -> Vec<Summary> {
    let paper: Vec<&ContenderRuns> = runs.iter().filter(|r| r.law <= 3).collect();
    let mut out = Vec::new();
    for group in Group::ALL {
        let members: Vec<usize> = (0..scenarios.len()).filter(|&i| group.holds(&scenarios[i].task)).collect();
        let common: Vec<usize> = members.iter().copied().filter(|&i| paper.iter().all(|r| r.converged(i))).collect();
        out.extend(runs.iter().map(|r| Summary {
            group,
            total: members.len(),
            common: common.len(),
            law: r.law,
            svm_enabled: r.svm_enabled,
            converged: members.iter().filter(|&&i| r.converged(i)).count(),
            median_common_deg: quantile(common.iter().map(|&i| r.rmse_deg[i]), 0.5),
            p90_common_deg: quantile(common.iter().map(|&i| r.rmse_deg[i]), 0.9),
            median_all_deg: quantile(members.iter().map(|&i| r.rmse_deg[i]), 0.5),
            p90_all_deg: quantile(members.iter().map(|&i| r.rmse_deg[i]), 0.9),
        }));
    }
    out
}

/// The steering-gear study's run: the paper scenario with the gear, ψ(0) given, law at its start values.
pub fn gear_study_run(law: i32, heading_start_deg: f64) -> GearStudyRow {
    let mut s = ClosedLoopScenario::paper();
    s.controller.law = Law::from_i32(law).expect("law 1..=4");
    s.ship.rudder_limit_enabled = true;
    s.ship.rudder_rate_limit_enabled = true;
    s.heading_start = heading_start_deg * DEG_TO_RAD;
    let (_, tail) = rmse_and_tail(&s, s.t_end - 100.0);
    GearStudyRow { law, heading_start_deg, tail_deg: tail, holds: tail <= 1.0 }
}

/// Runs the study on the mismatch cases `cases` (in parallel).
pub fn compute(cases: &[Mismatch]) -> StartValueStudy {
    let scenarios = scenarios(cases.len());
    let runs: Vec<ContenderRuns> = CONTENDERS
        .iter()
        .map(|&(law, svm)| {
            let r: Vec<(f64, f64)> = scenarios.par_iter().map(|sc| run(law, svm, &cases[sc.case], sc)).collect();
            ContenderRuns {
                law,
                svm_enabled: svm,
                rmse_deg: r.iter().map(|x| x.0).collect(),
                tail_deg: r.iter().map(|x| x.1).collect(),
            }
        })
        .collect();
    let summary = summarize(&scenarios, &runs);
    let jobs: Vec<(i32, f64)> = (1..=4).flat_map(|l| GEAR_STUDY_HEADINGS.map(|h| (l, h))).collect();
    let steering_gear = jobs.par_iter().map(|&(l, h)| gear_study_run(l, h)).collect();
    let paper_start_variants =
        PAPER_START_VARIANTS.iter().map(|&v| paper_start_variant(cases, &scenarios, &runs, v)).collect();
    StartValueStudy { cases: cases.len(), runs, summary, steering_gear, paper_start_variants }
}

fn contender_name(law: i32, svm_enabled: bool) -> String {
    match (law, svm_enabled) {
        (2, _) => "2 (PD)".into(),
        (l, true) => format!("{l}"),
        (l, false) => format!("{l}, svm_enabled = false"),
    }
}

/// The report's section.
pub fn report(o: &mut String, st: &StartValueStudy, seed: u64) {
    let cases = st.cases;
    let n = PER_CASE * cases;
    let _ = writeln!(o, "## Every law at its start values\n");
    let _ = writeln!(
        o,
        "Each controller is the CourseController at its start values with only `law` set (and `svm_enabled` for \
         the ablation); its nominal K, T, α are the ship's times the factors of the first {cases} Monte Carlo cases \
         above (seed {seed}: uniform in [0.7, 1.3], c_r uniform in [−3, 0]). Each case runs six scenarios ({n} in \
         all): the paper's harmonic reference with its 1.5 °/s pulse, started on it (as above) and from the paper's \
         ψ(0) = 10° (the RMSE then includes the initial transient), and a course change of 10, 30, 60 or 90° (in \
         turn) through HeadingReference mode 3 from rest (300 s, no pulse), each without and with the ±35°, \
         2.3 °/s gear. A run *converges* when max |e| over its last {TAIL_S} s is below \
         {TAIL_LIMIT_DEG}°. Medians and p90 of the heading RMSE over the scenarios of each group on which laws 1–3 \
         all converge (*common*), and over all of the group's. From ψ(0) = 10° the RMSE is mostly that of the \
         initial transient, not of tracking under mismatch: that group shows which laws survive it.\n"
    );
    let _ = writeln!(
        o,
        "| scenarios | law | converged | median [deg], common | p90, common | median [deg], all | p90, all |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---|---|");
    for s in &st.summary {
        let _ = writeln!(
            o,
            "| {} ({} common of {}) | {} | {} | {:.4} | {:.4} | {:.4} | {:.4} |",
            s.group.label(),
            s.common,
            s.total,
            contender_name(s.law, s.svm_enabled),
            s.converged,
            s.median_common_deg,
            s.p90_common_deg,
            s.median_all_deg,
            s.p90_all_deg
        );
    }
    let _ = writeln!(o);
    for group in Group::ALL {
        let rows: Vec<&Summary> = st.summary.iter().filter(|s| s.group == group).collect();
        let paper = rows.iter().filter(|s| s.law <= 3);
        let best_median = paper.clone().min_by(|a, b| a.median_common_deg.total_cmp(&b.median_common_deg));
        let best_p90 = paper.min_by(|a, b| a.p90_common_deg.total_cmp(&b.p90_common_deg));
        let on = rows.iter().find(|s| s.law == 4 && s.svm_enabled);
        let off = rows.iter().find(|s| s.law == 4 && !s.svm_enabled);
        if let (Some(bm), Some(bp), Some(on), Some(off)) = (best_median, best_p90, on, off) {
            let _ = writeln!(
                o,
                "- {}: law 4 converges on {} of {}; where laws 1–3 converge its median is {:.4}° against the best \
                 paper law's {:.4}° (law {}), its p90 {:.4}° against {:.4}° (law {}); switching its SVM off changes \
                 its median over all by {:+.0} %.",
                group.label(),
                on.converged,
                on.total,
                on.median_common_deg,
                bm.median_common_deg,
                bm.law,
                on.p90_common_deg,
                bp.p90_common_deg,
                bp.law,
                100.0 * (off.median_all_deg / on.median_all_deg - 1.0)
            );
        }
    }
    let _ = writeln!(o);
    paper_start_report(o, st);
    let _ = writeln!(
        o,
        "### The steering-gear study at start values\n\nThe paper scenario (harmonic reference, c_r = −2, pulse, \
         150 s) with the ±35°, 2.3 °/s gear and ψ(0) varied, as in [docs/steering-gear.md](docs/steering-gear.md); \
         max |e| over 100–150 s [deg], *holds* ≤ 1°.\n"
    );
    let _ = write!(o, "| law |");
    for h in GEAR_STUDY_HEADINGS {
        let _ = write!(o, " ψ(0) = {h}° |");
    }
    let _ = writeln!(o, "\n|---|{}", "---|".repeat(GEAR_STUDY_HEADINGS.len()));
    for law in 1..=4 {
        let _ = write!(o, "| {law} |");
        for r in st.steering_gear.iter().filter(|r| r.law == law) {
            let v = if r.tail_deg.is_finite() { format!("{:.2}", r.tail_deg) } else { "diverged".into() };
            let _ = write!(o, " {}{} |", v, if r.holds { "" } else { " **fails**" });
        }
        let _ = writeln!(o);
    }
    let _ = writeln!(o);
}

/// The section on law 4's start transient from ψ(0) = 10°.
fn paper_start_report(o: &mut String, st: &StartValueStudy) {
    let Some(first) = st.paper_start_variants.first() else { return };
    let rows: Vec<&Summary> = st.summary.iter().filter(|s| s.group == Group::PaperStart).collect();
    let paper = rows.iter().filter(|s| s.law <= 3);
    let Some(best) = paper.clone().min_by(|a, b| a.median_common_deg.total_cmp(&b.median_common_deg)) else {
        return;
    };
    let best_p90 = paper.map(|s| s.p90_common_deg).fold(f64::INFINITY, f64::min);
    // e(t) = e0·exp(−λt) from |e0| = 10° over 0–150 s: RMSE = 10°·√((1 − exp(−2λ·150))/(2λ·150)).
    let (e0, t_f) = (10.0_f64, 150.0_f64);
    let ideal = |lambda: f64| e0 * ((1.0 - (-2.0 * lambda * t_f).exp()) / (2.0 * lambda * t_f)).sqrt();
    // The λ whose exponential decay gives an RMSE of m (the exp(−2λ·150) term is negligible here).
    let equivalent = |m: f64| (e0 / m).powi(2) / (2.0 * t_f);
    let p = ControllerParams::PAPER;
    let _ = writeln!(
        o,
        "### Law 4 from ψ(0) = 10°: the start transient\n\nFrom ψ(0) = 10° the RMSE is that of the initial \
         transient. A heading error that decays as exp(−λt) from 10° has, over 150 s, an RMSE of {:.3}° at the \
         shared λ = {} (PD's median is {:.3}°); law {}'s median of {:.3}° on the {} common scenarios is the decay \
         of λ ≈ {:.3} 1/s (its u1, eq. 51, adds heading terms to the paper's), law 4's {:.3}° that of λ ≈ {:.3} \
         1/s. Law 4's heading stage ē' = ζ̄ − s(ē) (docs/law4.md, C1) keeps the paper's λ = {} for errors up to \
         the knee `law4_knee` = {}°, takes a larger error out at λ_h = `law4_lambda` = {} 1/s, but never faster \
         than a constant deceleration of `law4_deceleration_share` = {} of the yaw-rate filter's a_max can stop; \
         its dictionary's kernels have the width `law4_sigma` = {} (the paper's σ = {}). With λ_h = λ the stage \
         is the paper's throughout (with the deceleration bound). Law 4 with λ_h, the knee or σ changed \
         (everything else at start values), on all {} scenarios of the group (median and p90 on the common \
         ones):\n",
        ideal(p.lambda),
        p.lambda,
        rows.iter().find(|s| s.law == 2).map_or(f64::NAN, |s| s.median_common_deg),
        best.law,
        best.median_common_deg,
        first.common,
        equivalent(best.median_common_deg),
        first.median_deg,
        equivalent(first.median_deg),
        p.lambda,
        p.law4_knee / DEG_TO_RAD,
        p.law4_lambda,
        p.law4_deceleration_share,
        p.law4_sigma,
        p.sigma,
        first.total,
    );
    let _ = writeln!(o, "| λ_h [1/s] | knee [deg] | σ | converged | median [deg], common | p90, common |");
    let _ = writeln!(o, "|---|---|---|---|---|---|");
    for v in &st.paper_start_variants {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} of {} | {:.4} | {:.4} |",
            v.law4_lambda, v.law4_knee_deg, v.law4_sigma, v.converged, v.total, v.median_deg, v.p90_deg
        );
    }
    let meets = |v: &&PaperStartVariant| {
        v.converged == v.total && v.median_deg <= 0.99 * best.median_common_deg && v.p90_deg <= 0.99 * best_p90
    };
    let ok: Vec<String> = st
        .paper_start_variants
        .iter()
        .filter(meets)
        .map(|v| format!("(λ_h {}, knee {}°, σ {})", v.law4_lambda, v.law4_knee_deg, v.law4_sigma))
        .collect();
    let _ = writeln!(
        o,
        "\nAt its start values law 4 converges on {} of {} and its median and p90 on the common scenarios are \
         {:+.1} % and {:+.1} % against the best paper law's ({:.4}°, {:.4}°). Converging everywhere with median and \
         p90 at least 1 % below those: {}. The margin is narrow: the few scenarios the variants lose are ships with \
         c_r near −3, and σ = 0.65, which converges here, loses a raw course change and turns on the \
         MarinerShip; a smaller knee costs the steady rate of turn in the turns at a preset rate \
         (docs/law4.md).\n",
        first.converged,
        first.total,
        100.0 * (first.median_deg / best.median_common_deg - 1.0),
        100.0 * (first.p90_deg / best_p90 - 1.0),
        best.median_common_deg,
        best_p90,
        if ok.is_empty() { "none".to_string() } else { ok.join(", ") },
    );
}
