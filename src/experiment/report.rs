//! The experiments for people and for the record: EXPERIMENTS.md (with its
//! figures) and EXPERIMENTS.json, written from computed [`Studies`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use models::Sample;
use models::units::DEG_TO_RAD;
use serde::Serialize;

use super::*;
use crate::plot::{self, Panel, Series};

/// Where the figures go, relative to the report.
const FIGURES: &str = "docs/figures/experiments";

/// Writes EXPERIMENTS.json, EXPERIMENTS.md and the figures into `dir`;
/// returns the paths written (report, JSON, figure folder).
pub fn write(dir: &Path, studies: &Studies) -> Result<[PathBuf; 3]> {
    let figures = dir.join(FIGURES);
    std::fs::create_dir_all(&figures).with_context(|| format!("cannot create {}", figures.display()))?;
    for ship in [Ship::Nomoto, Ship::Mariner] {
        for reference in [Reference::Filtered, Reference::Step] {
            course_figure(&figures, ship, reference, &studies.course_runs)?;
        }
    }
    let results = &studies.results;
    mc_figure(&figures, &results.monte_carlo)?;
    landscape_figure(&figures, &results.landscapes)?;
    autopilot::figures(&figures, &studies.autopilot_runs).map_err(anyhow::Error::msg)?;
    let json = dir.join("EXPERIMENTS.json");
    std::fs::write(&json, serde_json::to_string_pretty(results)? + "\n")
        .with_context(|| format!("cannot write {}", json.display()))?;
    let md = dir.join("EXPERIMENTS.md");
    std::fs::write(&md, report(results)).with_context(|| format!("cannot write {}", md.display()))?;
    Ok([md, json, figures])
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
         (Mariner: the retuned gains of `examples/mariner-course-change.toml`), law 4 at its start values (Mariner: given \
         only its nominal K, T, α, T_E); \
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
         the ship's c_r uniformly from [−3, 0]. Scenario: the paper's (harmonic ψ_d, 10° amplitude, 100 s period, \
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
    start_values::report(&mut o, &r.start_values, r.seed);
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
    let _ = writeln!(o);
    autopilot::report(&mut o, &r.autopilot, FIGURES);
    o
}
