//! PSO tuning as an outer loop over co-simulations: every fitness evaluation is
//! one run of the scenario through the FMUs. Each worker thread takes a
//! [`System`] from a pool (instances are reset and reused, never re-created per
//! evaluation), so the result depends only on the seed, not on the threads.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use anyhow::{Result, anyhow, bail};
use fmi2::import::VarKind;
use models::Metrics;
use serde::Serialize;

use crate::campaign::Checkpoint;
use crate::isolate::FailureKind;
use crate::master::{FmuCache, System, Target};
use crate::pso::{self, Bound, IterationRecord, PsoOptions};
use crate::scenario::{Scenario, Value};

/// What a tuning run minimises: one metric of one co-simulation.
///
/// One spelling everywhere (command line, console, JSON): [`Fitness::name`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fitness {
    /// Yaw-rate RMSE, eq. (49) — the paper's fitness.
    #[default]
    YawRateRmse,
    /// Heading RMSE.
    HeadingRmse,
    /// Integral of |e| over the run.
    Iae,
    /// Yaw-rate RMSE plus `rudder_weight` × total variation of δ_c per second:
    /// penalises a busy rudder (wear, power).
    RudderWeighted,
}

impl Fitness {
    /// Every fitness, in the order of [`Fitness::NAMES`].
    pub const ALL: [Fitness; 4] = [Fitness::YawRateRmse, Fitness::HeadingRmse, Fitness::Iae, Fitness::RudderWeighted];

    /// Their names, as typed after `--fitness` and written to the JSON.
    pub const NAMES: [&'static str; 4] = ["yaw-rate-rmse", "heading-rmse", "iae", "rudder-weighted"];

    /// The name of this fitness (`yaw-rate-rmse`, …).
    pub fn name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|f| *f == self).unwrap_or(0)]
    }

    /// The value of this fitness for one run of `duration` seconds.
    pub fn of(self, m: &Metrics, duration: f64, rudder_weight: f64) -> f64 {
        match self {
            Fitness::YawRateRmse => m.yaw_rate_rmse,
            Fitness::HeadingRmse => m.heading_rmse,
            Fitness::Iae => m.heading_iae,
            Fitness::RudderWeighted => m.yaw_rate_rmse + rudder_weight * m.rudder_command_total_variation / duration,
        }
    }
}

impl std::fmt::Display for Fitness {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Fitness {
    type Err = String;
    fn from_str(s: &str) -> Result<Fitness, String> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|i| Self::ALL[i])
            .ok_or_else(|| format!("unknown fitness '{s}' (one of {})", Self::NAMES.join(", ")))
    }
}

/// One decision variable: an `instance.variable` with bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// `instance.variable`.
    pub name: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Param {
    /// Parses `instance.variable=lo:hi`.
    pub fn parse(text: &str) -> Result<Param> {
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| anyhow!("parameter '{text}' is not of the form instance.variable=lo:hi"))?;
        let (lo, hi) =
            range.split_once(':').ok_or_else(|| anyhow!("bounds '{range}' of '{name}' are not of the form lo:hi"))?;
        let num = |s: &str| s.trim().parse::<f64>().map_err(|_| anyhow!("bound '{s}' of '{name}' is not a number"));
        let (lo, hi) = (num(lo)?, num(hi)?);
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            bail!("bounds of '{name}' must be finite with lo < hi, got {lo}:{hi}");
        }
        Ok(Param { name: name.trim().to_string(), lo, hi })
    }

    /// The paper's decision variables (SPEC §5): σ ∈ [0.01, 2], ε1, ε2 ∈ [0.1, 1].
    pub fn paper(controller: &str) -> Vec<Param> {
        vec![
            Param { name: format!("{controller}.sigma"), lo: 0.01, hi: 2.0 },
            Param { name: format!("{controller}.eps1"), lo: 0.1, hi: 1.0 },
            Param { name: format!("{controller}.eps2"), lo: 0.1, hi: 1.0 },
        ]
    }
}

/// Settings of a tuning run besides the PSO options.
#[derive(Clone, Debug)]
pub struct TuneSettings {
    /// The decision variables.
    pub params: Vec<Param>,
    /// What is minimised.
    pub fitness: Fitness,
    /// Weight of the rudder term of [`Fitness::RudderWeighted`].
    pub rudder_weight: f64,
}

/// One record of the history, with names.
#[derive(Clone, Debug, Serialize)]
pub struct HistoryEntry {
    /// 0 = the initial swarm.
    pub iteration: usize,
    /// Best fitness so far.
    pub best_fitness: f64,
    /// Mean fitness of the swarm in this iteration.
    pub mean_fitness: f64,
    /// Best parameters so far.
    pub best_parameters: BTreeMap<String, f64>,
}

/// The result of `helmsman tune`, as written to JSON. Deterministic for a seed:
/// no timings in here.
#[derive(Clone, Debug, Serialize)]
pub struct TuneReport {
    /// Best parameters found, by `instance.variable`.
    pub best_parameters: BTreeMap<String, f64>,
    /// Their fitness.
    pub best_fitness: f64,
    /// The fitness of the scenario's own values (particle 0's start).
    pub initial_fitness: f64,
    /// Which fitness.
    pub fitness: Fitness,
    /// PSO seed.
    pub seed: u64,
    /// Swarm size.
    pub particles: usize,
    /// Update rounds after the initial swarm.
    pub iterations: usize,
    /// PSO evaluations: particles · (iterations + 1).
    pub evaluations: usize,
    /// Every co-simulation run: the PSO's evaluations plus the one at the
    /// scenario's own values that gives `initial_fitness`.
    pub co_simulations: usize,
    /// Co-simulations the FMUs refused (a parameter out of their domain, or a
    /// state that diverged into a refused one), each scored +∞.
    pub refused: usize,
    /// Co-simulations that failed, of any kind (each scored +∞).
    pub failed: usize,
    /// Failed co-simulations by kind: `refused` (fmi2Error/fmi2Discard),
    /// `fatal` (fmi2Fatal), `crash` (an isolated FMU's process died: signal,
    /// abort, exit) and `timeout` (a call passed its time limit).
    pub failures: BTreeMap<String, usize>,
    /// Per-iteration history.
    pub history: Vec<HistoryEntry>,
    /// One refused candidate (the smallest position) and the FMU's message,
    /// for the warning on the console; not in the JSON.
    #[serde(skip)]
    pub refused_example: Option<(BTreeMap<String, f64>, String)>,
    /// For each kind that occurred: its name, count, and the failure at the
    /// smallest position with its message, for the console; not in the JSON.
    #[serde(skip)]
    pub failure_examples: Vec<(&'static str, usize, BTreeMap<String, f64>, String)>,
}

/// Where a tuning run keeps its state, and what stops it.
#[derive(Clone, Debug, Default)]
pub struct Campaign {
    /// Write the PSO state here after every round (atomically).
    pub checkpoint: Option<PathBuf>,
    /// Continue from this checkpoint (the same settings; `iterations` may grow).
    pub resume: Option<PathBuf>,
    /// Set (by a signal handler) to stop at the next evaluation; the run then
    /// ends with [`Interrupted`], its last completed round in the checkpoint.
    pub stop: Option<Arc<AtomicBool>>,
}

/// A tuning run stopped through [`Campaign::stop`].
#[derive(Debug)]
pub struct Interrupted {
    /// The checkpoint written, if any.
    pub checkpoint: Option<PathBuf>,
    /// The last round it holds.
    pub round: Option<usize>,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (&self.checkpoint, self.round) {
            (Some(p), Some(k)) => write!(
                f,
                "interrupted: the checkpoint {} holds round {k}; continue with --resume {}",
                p.display(),
                p.display()
            ),
            (Some(p), None) => {
                write!(f, "interrupted before the first round completed: {} was not written", p.display())
            }
            (None, _) => write!(f, "interrupted"),
        }
    }
}

impl std::error::Error for Interrupted {}

/// What a checkpoint must agree on to be continued (threads and the number of
/// iterations may differ: neither changes the rounds already done).
fn setup_of(scenario: &Scenario, settings: &TuneSettings, opts: &PsoOptions) -> Result<Vec<(String, String)>> {
    let params: Vec<String> = settings.params.iter().map(|p| format!("{}={:?}:{:?}", p.name, p.lo, p.hi)).collect();
    // Where an instance runs changes no result: a campaign may be resumed isolated.
    let mut what = scenario.clone();
    for f in &mut what.fmus {
        (f.isolate, f.timeout_s) = (false, None);
    }
    Ok(vec![
        ("scenario".into(), what.to_toml()?),
        ("decision variables".into(), params.join(", ")),
        ("fitness".into(), format!("{} (rudder weight {:?})", settings.fitness, settings.rudder_weight)),
        (
            "PSO options".into(),
            format!(
                "{} particles, seed {}, inertia {:?}, c1 {:?}, c2 {:?}, velocity fraction {:?}",
                opts.particles, opts.seed, opts.inertia, opts.c1, opts.c2, opts.velocity_fraction
            ),
        ),
    ])
}

fn named_values(settings: &TuneSettings, x: &[f64]) -> BTreeMap<String, f64> {
    settings.params.iter().zip(x).map(|(p, v)| (p.name.clone(), *v)).collect()
}

/// The start value a scenario gives a parameter: its `[parameters]` entry, else
/// the FMU's start value.
fn start_value(scenario: &Scenario, cache: &mut FmuCache, name: &str) -> Result<f64> {
    if let Some(v) = scenario.parameters.get(name) {
        return Ok(v.as_f64());
    }
    let (i, var) = scenario.split(name)?;
    let fmu = cache.get(&scenario.fmus[i].fmu, scenario.base_dir.as_deref())?;
    let v = fmu.model_description().variable(var).map_err(|e| anyhow!("'{name}': {e}"))?;
    match &v.kind {
        VarKind::Real { start: Some(s), .. } => Ok(*s),
        VarKind::Integer { start: Some(s), .. } => Ok(*s as f64),
        _ => bail!("'{name}' has no Real or Integer start value to tune from"),
    }
}

/// Tunes `settings.params` of `scenario` with PSO; `progress` sees every
/// iteration record (on the calling thread).
pub fn tune(
    scenario: &Scenario,
    cache: &FmuCache,
    settings: &TuneSettings,
    opts: &PsoOptions,
    progress: impl FnMut(&IterationRecord),
) -> Result<TuneReport> {
    tune_campaign(scenario, cache, settings, opts, &Campaign::default(), progress)
}

/// [`tune`] with checkpoints, resumption and a stop flag. A co-simulation that
/// fails (refused, fatal, crashed, timed out) scores +∞ and is counted by
/// kind; it never ends the campaign. The report of a resumed run equals that
/// of an uninterrupted one.
pub fn tune_campaign(
    scenario: &Scenario,
    cache: &FmuCache,
    settings: &TuneSettings,
    opts: &PsoOptions,
    campaign: &Campaign,
    progress: impl FnMut(&IterationRecord),
) -> Result<TuneReport> {
    if settings.params.is_empty() {
        bail!("nothing to tune: give at least one --param instance.variable=lo:hi");
    }
    let setup = setup_of(scenario, settings, opts)?;
    let resumed = match &campaign.resume {
        Some(p) => {
            let c = Checkpoint::read(p)?;
            c.check_setup(&setup, p)?;
            Some(c)
        }
        None => None,
    };
    let mut cache = cache.clone();
    let first = System::new(scenario, &mut cache, &[])?;
    let targets: Vec<Target> = settings.params.iter().map(|p| first.resolve(&p.name)).collect::<Result<_>>()?;
    let start: Vec<f64> =
        settings.params.iter().map(|p| start_value(scenario, &mut cache, &p.name)).collect::<Result<_>>()?;
    let duration = scenario.simulation.stop - scenario.simulation.start;
    let pool = Mutex::new(vec![first]);
    let runs = AtomicUsize::new(resumed.as_ref().map_or(0, |c| c.co_simulations));
    let failures = Mutex::new(resumed.as_ref().map(|c| c.failures.clone()).unwrap_or_default());
    let abort = AtomicBool::new(false);
    let stopped = || abort.load(Ordering::Relaxed) || campaign.stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed));
    let make = || -> Result<System> {
        let mut c = cache.clone();
        System::new(scenario, &mut c, &[])
    };
    let evaluate = |x: &[f64]| -> Result<f64, String> {
        if stopped() {
            return Err("interrupted".into());
        }
        let taken = pool.lock().map_err(|_| "worker pool poisoned".to_string())?.pop();
        let mut sys = match taken {
            Some(s) => s,
            None => make().map_err(|e| format!("{e:#}"))?,
        };
        let overrides: Vec<(Target, Value)> = targets.iter().zip(x).map(|(t, v)| (*t, Value::Real(*v))).collect();
        // A parameter the FMU refuses, a run that diverges into a refused
        // state, a crash or a hang is a bad candidate, not a failed campaign.
        runs.fetch_add(1, Ordering::Relaxed);
        let (f, reuse) = match sys.run_metrics(&overrides) {
            Ok(m) => (settings.fitness.of(&m, duration, settings.rudder_weight), true),
            Err(e) => {
                let kind = FailureKind::of(&e);
                if let Ok(mut r) = failures.lock() {
                    r.add(kind, x, format!("{e:#}"));
                }
                // After a fatal status or a dead process, start afresh.
                (f64::INFINITY, kind == FailureKind::Refused)
            }
        };
        if reuse && let Ok(mut p) = pool.lock() {
            p.push(sys);
        }
        Ok(f)
    };
    let initial_fitness = match &resumed {
        Some(c) => c.initial_fitness,
        None => evaluate(&start).map_err(|e| anyhow!(e))?,
    };
    let bounds: Vec<Bound> = settings.params.iter().map(|p| Bound::new(p.name.clone(), p.lo, p.hi)).collect();
    let opts = PsoOptions { initial: Some(start), ..opts.clone() };
    let mut round = resumed.as_ref().map(|c| c.state.iteration);
    let mut write_error = None;
    let on_round = |st: &pso::PsoState| {
        // A signal may have reached the isolated children too (Ctrl-C goes to
        // the whole process group): a round it ran into is not saved.
        if stopped() {
            return;
        }
        let Some(path) = &campaign.checkpoint else {
            round = Some(st.iteration);
            return;
        };
        let cp = Checkpoint {
            setup: setup.clone(),
            initial_fitness,
            co_simulations: runs.load(Ordering::Relaxed),
            failures: failures.lock().map(|f| f.clone()).unwrap_or_default(),
            state: st.clone(),
        };
        match cp.write(path) {
            Ok(()) => round = Some(st.iteration),
            Err(e) => {
                abort.store(true, Ordering::Relaxed);
                write_error.get_or_insert(e);
            }
        }
    };
    let result = pso::minimize_from(&bounds, &opts, resumed.map(|c| c.state), evaluate, progress, on_round);
    if let Some(e) = write_error {
        return Err(e.context("tune stopped: the checkpoint could not be written"));
    }
    let result = match result {
        Ok(r) => r,
        Err(_) if stopped() => return Err(Interrupted { checkpoint: campaign.checkpoint.clone(), round }.into()),
        Err(e) => bail!("{e}"),
    };
    let failures = failures.into_inner().unwrap_or_default();
    let refused_example =
        failures.of(FailureKind::Refused).example.as_ref().map(|(x, m)| (named_values(settings, x), m.clone()));
    let failure_examples = FailureKind::ALL
        .iter()
        .filter_map(|k| {
            let t = failures.of(*k);
            t.example.as_ref().map(|(x, m)| (k.name(), t.count, named_values(settings, x), m.clone()))
        })
        .collect();
    let named = |x: &[f64]| settings.params.iter().zip(x).map(|(p, v)| (p.name.clone(), *v)).collect();
    Ok(TuneReport {
        best_parameters: named(&result.best_position),
        best_fitness: result.best_fitness,
        initial_fitness,
        fitness: settings.fitness,
        seed: opts.seed,
        particles: opts.particles,
        iterations: opts.iterations,
        evaluations: result.evaluations,
        co_simulations: runs.load(Ordering::Relaxed),
        refused: failures.of(FailureKind::Refused).count,
        failed: failures.total(),
        failures: failures.counts(),
        refused_example,
        failure_examples,
        history: result
            .history
            .iter()
            .map(|h| HistoryEntry {
                iteration: h.iteration,
                best_fitness: h.best_fitness,
                mean_fitness: h.mean_fitness,
                best_parameters: named(&h.best_position),
            })
            .collect(),
    })
}
