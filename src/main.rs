//! `helmsman`: runs ship course-keeping co-simulations of FMI 2.0 and 3.0 FMUs, tunes
//! them with PSO and reproduces the figures of Luo & Cong (2016).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use helmsman::master::{FmuCache, System, check_variable, default_fmu_dir};
use helmsman::plot::{self, Panel, Series};
use helmsman::pso::PsoOptions;
use helmsman::scenario::{Coupling, Scenario, Value};
use helmsman::tune::{Fitness, Param, TuneSettings, tune};
use models::Metrics;
use models::units::RAD_TO_DEG;

mod cli;

#[derive(Parser)]
#[command(
    name = "helmsman",
    version,
    about = "Ship course-keeping co-simulation of FMI 2.0 and 3.0 FMUs, with PSO tuning"
)]
struct Cli {
    /// Folder of the FMUs that scenarios name by model identifier (default: $HELMSMAN_FMU_DIR, else where the build put them).
    #[arg(long, global = true)]
    fmu_dir: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one co-simulation; print the metrics, optionally write CSV and a plot.
    Simulate(SimulateArgs),
    /// Tune FMU parameters with PSO, each evaluation one co-simulation.
    Tune(TuneArgs),
    /// Run the paper scenario for all three laws; write the paper's figures and a table.
    Compare(CompareArgs),
    /// Identify Nomoto K, T (and α) of a ship FMU from zig-zag manoeuvres.
    Identify(cli::identify::IdentifyArgs),
    /// Measure the closed loop in-process and through the FMUs, per-call costs and PSO 20×20.
    Bench(BenchArgs),
    /// Run the studies beyond the paper (law 4, SVM dictionary, Monte Carlo, PSO landscape); write EXPERIMENTS.md.
    Experiment(cli::experiment::ExperimentArgs),
}

#[derive(Args)]
struct BenchArgs {
    /// Print machine-readable JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Worker threads of the tuning measurement (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
}

fn bench(a: BenchArgs, fmu_dir: &Path) -> Result<()> {
    let stages = indicatif::ProgressBar::new(4).with_style(
        indicatif::ProgressStyle::with_template("bench [{pos}/{len}] {msg} [{elapsed}]")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let report = helmsman::bench::run(&FmuCache::new(fmu_dir), a.threads.map(|t| t as usize), |stage| {
        stages.inc(1);
        stages.set_message(stage.to_string());
    })?;
    stages.finish_and_clear();
    for b in &report.busy {
        eprintln!("warning: {b}");
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", report.table());
    }
    Ok(())
}

#[derive(Clone, Copy, ValueEnum)]
enum LawArg {
    /// 1: SVM + L2-gain.
    Svm,
    /// 2: PD.
    Pd,
    /// 3: SVM + inverse dynamic compensation.
    Idc,
    /// 4: SVM + L2-gain with command filters (saturation-aware; safe at its start values, docs/law4.md).
    Filtered,
}

impl LawArg {
    fn number(self) -> i64 {
        match self {
            LawArg::Svm => 1,
            LawArg::Pd => 2,
            LawArg::Idc => 3,
            LawArg::Filtered => 4,
        }
    }
    fn label(n: i64) -> &'static str {
        match n {
            1 => "SVM + L2-gain",
            2 => "PD",
            3 => "SVM + inverse dynamics",
            4 => "SVM + L2-gain, command-filtered",
            _ => "?",
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum CouplingArg {
    GaussSeidel,
    Jacobi,
}

#[derive(Args)]
struct ScenarioArgs {
    /// Scenario file (TOML); default: the paper scenario.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Control law of the CourseController instance.
    #[arg(long, value_enum)]
    law: Option<LawArg>,
    /// Set a parameter or start value: instance.variable=value (repeatable).
    #[arg(long = "set", value_name = "INSTANCE.VARIABLE=VALUE")]
    set: Vec<String>,
    /// Coupling at communication points.
    #[arg(long, value_enum)]
    coupling: Option<CouplingArg>,
    #[command(flatten)]
    fmi: FmiArg,
}

#[derive(Args)]
struct FmiArg {
    /// FMI version of the FMUs the scenario names by model identifier: 2 (target/fmu/<Model>.fmu, the
    /// built-in scenario's) or 3 (target/fmu/fmi3/<Model>.fmu); paths in a scenario file are kept.
    #[arg(long = "fmi", value_name = "2|3", value_parser = clap::value_parser!(u8).range(2..=3))]
    version: Option<u8>,
}

#[derive(Args)]
struct SimulateArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Write every sample to this CSV file.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write a plot (SVG) of heading, yaw rate and rudder.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Also record these variables (instance.variable, repeatable) in the CSV.
    #[arg(long = "record", value_name = "INSTANCE.VARIABLE")]
    record: Vec<String>,
}

#[derive(Args)]
struct TuneArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Swarm size.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..))]
    particles: u32,
    /// Update rounds after the initial swarm.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..))]
    iterations: u32,
    /// Seed of the PSO's random numbers; the result depends only on it.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: all cores); does not change the result.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
    /// Decision variable with bounds: instance.variable=lo:hi (repeatable; default: the paper's σ, ε1, ε2).
    #[arg(long = "param", value_name = "INSTANCE.VARIABLE=LO:HI")]
    params: Vec<String>,
    /// What to minimise.
    #[arg(long, default_value_t = Fitness::YawRateRmse, value_parser = fitness_parser())]
    fitness: Fitness,
    /// Weight of the rudder total variation per second in the rudder-weighted fitness.
    #[arg(long, default_value_t = 0.01)]
    rudder_weight: f64,
    /// Write the result (best parameters, fitness, history) as JSON here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the convergence plot (the paper's Fig. 2) as SVG here.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct CompareArgs {
    /// Scenario file (TOML); default: the paper scenario.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Set a parameter or start value: instance.variable=value (repeatable).
    #[arg(long = "set", value_name = "INSTANCE.VARIABLE=VALUE")]
    set: Vec<String>,
    /// Folder for the figures (SVG) and summary.md.
    #[arg(long, default_value = "figs")]
    plot: PathBuf,
    #[command(flatten)]
    fmi: FmiArg,
}

/// `--fitness` takes the library's names, so the help lists them and the JSON spells them the same.
fn fitness_parser() -> impl clap::builder::TypedValueParser<Value = Fitness> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(Fitness::NAMES).map(|s| s.parse::<Fitness>().unwrap_or_default())
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let fmu_dir = cli.fmu_dir.clone().unwrap_or_else(default_fmu_dir);
    let result = match cli.command {
        Command::Simulate(a) => simulate(a, &fmu_dir),
        Command::Tune(a) => run_tune(a, &fmu_dir),
        Command::Compare(a) => compare(a, &fmu_dir),
        Command::Identify(a) => cli::identify::run(a, &fmu_dir),
        Command::Experiment(a) => cli::experiment::run(a),
        Command::Bench(a) => bench(a, &fmu_dir),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The scenario with --fmi, --law, --set and --coupling applied; a --set naming a
/// variable no FMU of the scenario has is blamed on that --set.
fn load_scenario(
    path: Option<&Path>,
    law: Option<LawArg>,
    set: &[String],
    coupling: Option<CouplingArg>,
    fmi: &FmiArg,
    fmu_dir: &Path,
) -> Result<Scenario> {
    let mut s = match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::paper(),
    };
    if let Some(v) = fmi.version {
        s = s.with_fmi_version(v)?;
    }
    if let Some(law) = law {
        let ctl = s
            .instance_of("CourseController")
            .ok_or_else(|| anyhow!("--law needs a CourseController FMU in the scenario"))?;
        s.parameters.insert(format!("{ctl}.law"), Value::Int(law.number()));
    }
    for item in set {
        let (name, value) =
            item.split_once('=').ok_or_else(|| anyhow!("--set '{item}' is not of the form instance.variable=value"))?;
        s.split(name.trim()).with_context(|| format!("--set '{item}'"))?;
        check_variable(&s, &mut FmuCache::new(fmu_dir), name.trim()).with_context(|| format!("--set '{item}'"))?;
        let v = Value::parse(value).with_context(|| format!("--set '{item}'"))?;
        s.parameters.insert(name.trim().to_string(), v);
    }
    if let Some(c) = coupling {
        s.simulation.coupling = match c {
            CouplingArg::GaussSeidel => Coupling::GaussSeidel,
            CouplingArg::Jacobi => Coupling::Jacobi,
        };
    }
    s.check()?;
    Ok(s)
}

/// Warns on stderr when a run diverged ([`Metrics::divergence`]); the run
/// still counts (exit 0): a diverged run is a result, e.g. of a study.
fn warn_if_diverged(label: &str, m: &Metrics) {
    if let Some(why) = m.divergence() {
        eprintln!("warning: {label} diverged: {why}; its metrics describe a lost ship, not course keeping");
    }
}

fn print_metrics(label: &str, m: &Metrics) {
    println!(
        "{label:<26} yaw-rate RMSE {:.6} rad/s | heading RMSE {:.5} rad | IAE {:.4} rad·s | max|δc| {:.2}° | max|δ| {:.2}° | TV(δc) {:.4} rad",
        m.yaw_rate_rmse,
        m.heading_rmse,
        m.heading_iae,
        m.max_abs_rudder_command * RAD_TO_DEG,
        m.max_abs_rudder_angle * RAD_TO_DEG,
        m.rudder_command_total_variation
    );
}

/// Samples of one run: time and the recorded columns.
#[derive(Default)]
struct Trace {
    t: Vec<f64>,
    columns: Vec<Vec<f64>>,
}

impl Trace {
    fn push(&mut self, t: f64, row: &[f64]) {
        if self.columns.is_empty() {
            self.columns = vec![Vec::new(); row.len()];
        }
        self.t.push(t);
        for (c, v) in self.columns.iter_mut().zip(row) {
            c.push(*v);
        }
    }
    fn series(&self, label: &str, col: usize, scale: f64) -> Series {
        Series::new(label, self.t.clone(), self.columns[col].iter().map(|v| v * scale).collect())
    }
}

fn simulate(a: SimulateArgs, fmu_dir: &Path) -> Result<()> {
    let s = &a.scenario;
    let scenario = load_scenario(s.scenario.as_deref(), s.law, &s.set, s.coupling, &s.fmi, fmu_dir)?;
    let mut cache = FmuCache::new(fmu_dir);
    let mut sys = System::new(&scenario, &mut cache, &a.record)?;
    let columns = sys.columns().to_vec();
    let mut writer = match &a.out {
        Some(p) => {
            let mut w = csv::Writer::from_path(p).with_context(|| format!("cannot write {}", p.display()))?;
            let header: Vec<&str> = std::iter::once("time").chain(columns.iter().map(String::as_str)).collect();
            w.write_record(&header)?;
            Some(w)
        }
        None => None,
    };
    let mut trace = Trace::default();
    let mut write_err = None;
    let metrics = sys.run(&[], |t, row| {
        if let Some(w) = writer.as_mut() {
            let rec = std::iter::once(t).chain(row.iter().copied()).map(|v| format!("{v:?}"));
            if let Err(e) = w.write_record(rec) {
                write_err.get_or_insert(e);
            }
        }
        if a.plot.is_some() {
            trace.push(t, row);
        }
    })?;
    if let Some(e) = write_err {
        bail!("cannot write the CSV: {e}");
    }
    if let (Some(mut w), Some(p)) = (writer, &a.out) {
        w.flush().with_context(|| format!("cannot write {}", p.display()))?;
        eprintln!("wrote {}", p.display());
    }
    let law = scenario
        .instance_of("CourseController")
        .and_then(|c| scenario.parameters.get(&format!("{c}.law")))
        .map_or(1, |v| v.as_f64() as i64);
    let label = format!("law {law} ({})", LawArg::label(law));
    print_metrics(&label, &metrics);
    warn_if_diverged(&label, &metrics);
    if let Some(p) = &a.plot {
        let panels = vec![
            Panel::new(
                "Heading",
                "time [s]",
                "[deg]",
                vec![trace.series("ψ_d", 4, RAD_TO_DEG), trace.series("ψ", 0, RAD_TO_DEG)],
            ),
            Panel::new(
                "Yaw rate",
                "time [s]",
                "[deg/s]",
                vec![trace.series("r_d", 5, RAD_TO_DEG), trace.series("r", 1, RAD_TO_DEG)],
            ),
            Panel::new(
                "Rudder",
                "time [s]",
                "[deg]",
                vec![trace.series("δ_c", 3, RAD_TO_DEG), trace.series("δ", 2, RAD_TO_DEG)],
            ),
        ];
        plot::write_svg(p, "helmsman simulate", &panels, 1000, 260).map_err(|e| anyhow!(e))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

fn run_tune(a: TuneArgs, fmu_dir: &Path) -> Result<()> {
    let s = &a.scenario;
    let scenario = load_scenario(s.scenario.as_deref(), s.law, &s.set, s.coupling, &s.fmi, fmu_dir)?;
    let params = if a.params.is_empty() {
        let ctl = scenario
            .instance_of("CourseController")
            .ok_or_else(|| anyhow!("no --param given and the scenario has no CourseController to tune"))?;
        Param::paper(ctl)
    } else {
        a.params.iter().map(|p| Param::parse(p)).collect::<Result<_>>()?
    };
    if !(a.rudder_weight.is_finite() && a.rudder_weight >= 0.0) {
        bail!("--rudder-weight must be a finite number >= 0, got {}", a.rudder_weight);
    }
    let settings = TuneSettings { params, fitness: a.fitness, rudder_weight: a.rudder_weight };
    let opts = PsoOptions {
        particles: a.particles as usize,
        iterations: a.iterations as usize,
        seed: a.seed,
        threads: a.threads.map(|t| t as usize),
        ..PsoOptions::default()
    };
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new((opts.iterations + 1) as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} iterations, best {msg} [{elapsed_precise}]")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let cache = FmuCache::new(fmu_dir);
    let started = Instant::now();
    let report = tune(&scenario, &cache, &settings, &opts, |r| {
        bar.set_message(format!("{:.6}", r.best_fitness));
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    eprintln!(
        "{} co-simulations ({} PSO evaluations + 1 at the scenario's own values) in {wall:.2} s ({:.1} ms each on average over {} threads)",
        report.co_simulations,
        report.evaluations,
        wall * 1e3 / report.co_simulations.max(1) as f64,
        opts.threads.unwrap_or_else(rayon::current_num_threads)
    );
    if let Some((at, message)) = &report.refused_example {
        let at: Vec<String> = at.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        eprintln!(
            "warning: the FMUs refused {} of {} co-simulations, each scored +inf (wasted); e.g. at {}: {message}",
            report.refused,
            report.co_simulations,
            at.join(", ")
        );
    }
    println!("best {} = {:.7} (start {:.7})", report.fitness, report.best_fitness, report.initial_fitness);
    for (k, v) in &report.best_parameters {
        println!("  {k} = {v}");
    }
    let json = serde_json::to_string_pretty(&report)?;
    match &a.out {
        Some(p) => {
            std::fs::write(p, json + "\n").with_context(|| format!("cannot write {}", p.display()))?;
            eprintln!("wrote {}", p.display());
        }
        None => println!("{json}"),
    }
    if let Some(p) = &a.plot {
        let it: Vec<f64> = report.history.iter().map(|h| h.iteration as f64).collect();
        let mut panels = vec![Panel::new(
            "PSO convergence",
            "iteration",
            "fitness",
            vec![
                Series::new("best", it.clone(), report.history.iter().map(|h| h.best_fitness).collect()),
                Series::new("swarm mean", it.clone(), report.history.iter().map(|h| h.mean_fitness).collect()),
            ],
        )];
        for name in report.best_parameters.keys() {
            let y = report.history.iter().map(|h| h.best_parameters[name]).collect();
            panels.push(Panel::new(
                format!("best {name}"),
                "iteration",
                name.as_str(),
                vec![Series::new(name.as_str(), it.clone(), y)],
            ));
        }
        plot::write_svg(p, "helmsman tune", &panels, 900, 220).map_err(|e| anyhow!(e))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

/// Expected values of SPEC §4 (yaw-rate RMSE [rad/s], max |δ_c| [deg]) by law.
const SPEC: [(f64, f64); 3] = [(0.003189, 18.07), (0.003215, 18.58), (0.003652, 25.93)];

fn compare(a: CompareArgs, fmu_dir: &Path) -> Result<()> {
    let base = load_scenario(a.scenario.as_deref(), None, &a.set, None, &a.fmi, fmu_dir)?;
    let ctl = base
        .instance_of("CourseController")
        .ok_or_else(|| anyhow!("compare needs a CourseController FMU"))?
        .to_string();
    let extra: Vec<String> = ["alpha1", "alpha2", "beta1", "beta2"].iter().map(|v| format!("{ctl}.{v}")).collect();
    std::fs::create_dir_all(&a.plot).with_context(|| format!("cannot create {}", a.plot.display()))?;
    let mut cache = FmuCache::new(fmu_dir);
    let mut traces = Vec::new();
    let mut table = String::from(
        "| law | yaw-rate RMSE [rad/s] | heading RMSE [rad] | IAE [rad·s] | max abs δ_c [deg] | max abs δ [deg] | TV(δ_c) [rad] | SPEC §4 RMSE / max δ_c |\n|---|---|---|---|---|---|---|---|\n",
    );
    for law in 1..=3i64 {
        let mut s = base.clone();
        s.parameters.insert(format!("{ctl}.law"), Value::Int(law));
        let mut sys = System::new(&s, &mut cache, &extra)?;
        let mut trace = Trace::default();
        let m = sys.run(&[], |t, row| trace.push(t, row))?;
        let label = format!("law {law} ({})", LawArg::label(law));
        print_metrics(&label, &m);
        warn_if_diverged(&label, &m);
        let (rmse, dc) = SPEC[(law - 1) as usize];
        table.push_str(&format!(
            "| {law} {} | {:.6} | {:.5} | {:.4} | {:.2} | {:.2} | {:.4} | {rmse} ({:+.2} %) / {dc} ({:+.2} %) |\n",
            LawArg::label(law),
            m.yaw_rate_rmse,
            m.heading_rmse,
            m.heading_iae,
            m.max_abs_rudder_command * RAD_TO_DEG,
            m.max_abs_rudder_angle * RAD_TO_DEG,
            m.rudder_command_total_variation,
            100.0 * (m.yaw_rate_rmse / rmse - 1.0),
            100.0 * (m.max_abs_rudder_command * RAD_TO_DEG / dc - 1.0),
        ));
        traces.push(trace);
    }
    let short = ["SVM+L2", "PD", "SVM+IDC"];
    let per_law = |col: usize, scale: f64| -> Vec<Series> {
        traces.iter().zip(short).map(|(t, l)| t.series(l, col, scale)).collect()
    };
    let mut heading = vec![traces[0].series("ψ_d", 4, RAD_TO_DEG)];
    heading.extend(per_law(0, RAD_TO_DEG));
    let mut yaw = vec![traces[0].series("r_d", 5, RAD_TO_DEG)];
    yaw.extend(per_law(1, RAD_TO_DEG));
    let figures: Vec<(&str, &str, Vec<Panel>)> = vec![
        (
            "fig3_tracking.svg",
            "Course keeping: heading and yaw rate (cf. paper Fig. 3-4)",
            vec![
                Panel::new("Heading ψ", "time [s]", "[deg]", heading),
                Panel::new("Yaw rate r", "time [s]", "[deg/s]", yaw),
                Panel::new("Heading error e = ψ_d − ψ", "time [s]", "[deg]", {
                    // An unlabelled zero line first keeps each law's colour as above.
                    let t = &traces[0].t;
                    let zero = Series::new("", vec![t[0], t[t.len() - 1]], vec![0.0, 0.0]);
                    std::iter::once(zero)
                        .chain(traces.iter().zip(short).map(|(t, l)| {
                            Series::new(
                                l,
                                t.t.clone(),
                                t.columns[4].iter().zip(&t.columns[0]).map(|(d, p)| (d - p) * RAD_TO_DEG).collect(),
                            )
                        }))
                        .collect()
                }),
            ],
        ),
        (
            "fig4_rudder.svg",
            "Rudder command δ_c and rudder angle δ (cf. paper Fig. 5)",
            traces
                .iter()
                .zip(short)
                .map(|(t, l)| {
                    Panel::new(
                        l.to_string(),
                        "time [s]",
                        "[deg]",
                        vec![t.series("δ_c", 3, RAD_TO_DEG), t.series("δ", 2, RAD_TO_DEG)],
                    )
                })
                .collect(),
        ),
        (
            "fig5_lagrangian.svg",
            "Lagrangian factors of the SVM (cf. paper Fig. 3)",
            [0usize, 2]
                .iter()
                .map(|&i| {
                    let t = &traces[i];
                    Panel::new(
                        format!("{}: α'1, α'2, β'1, β'2", short[i]),
                        "time [s]",
                        "[-]",
                        vec![
                            t.series("α'1", 6, 1.0),
                            t.series("α'2", 7, 1.0),
                            t.series("β'1", 8, 1.0),
                            t.series("β'2", 9, 1.0),
                        ],
                    )
                })
                .collect(),
        ),
    ];
    for (file, title, panels) in &figures {
        let p = a.plot.join(file);
        plot::write_svg(&p, title, panels, 1000, 260).map_err(|e| anyhow!(e))?;
        eprintln!("wrote {}", p.display());
    }
    let summary = a.plot.join("summary.md");
    let text = format!(
        "# Paper scenario, three laws (helmsman compare)\n\nCoupling: {}, step {} s, 0-{} s.\n\n{table}",
        base.simulation.coupling, base.simulation.step, base.simulation.stop
    );
    std::fs::write(&summary, &text).with_context(|| format!("cannot write {}", summary.display()))?;
    println!("\n{table}");
    eprintln!("wrote {}", summary.display());
    Ok(())
}
