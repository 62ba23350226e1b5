//! Measurements behind `helmsman bench` and the Criterion benches: the paper
//! scenario in-process (the limit: same math, no FMI), the same closed loop
//! through the FMUs, per-call costs of the FMI functions, and PSO 20×20.
//! Every figure is measured in the same run, so ratios compare like with like.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use anyhow::{Result, anyhow};
use fmi2::import::Instance;
use serde::Serialize;

use crate::master::{FmuCache, System};
use crate::pso::PsoOptions;
use crate::scenario::Scenario;
use crate::tune::{Fitness, Param, TuneReport, TuneSettings, tune};

/// Wall times of one measurement over repeated runs.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Spread {
    /// The fastest run: the figure reported, the least disturbed by other load.
    pub min: f64,
    /// The median run.
    pub median: f64,
    /// The slowest run.
    pub max: f64,
    /// Runs timed (after one warm-up).
    pub runs: usize,
}

impl Spread {
    fn of(mut times: Vec<f64>) -> Spread {
        times.sort_by(f64::total_cmp);
        let runs = times.len();
        Spread { min: times[0], median: times[runs / 2], max: times[runs - 1], runs }
    }

    /// Each figure divided by `n` (a batch of n calls → one call).
    fn per(self, n: usize) -> Spread {
        let n = n as f64;
        Spread { min: self.min / n, median: self.median / n, max: self.max / n, runs: self.runs }
    }

    /// median / min − 1: how much slower the typical run was than the best.
    pub fn excess(&self) -> f64 {
        self.median / self.min - 1.0
    }
}

/// A spread whose median exceeds its minimum by more than this says that
/// something else was using the machine during the measurement.
pub const BUSY_EXCESS: f64 = 0.10;

/// Wall times of `fs` run in turn (one of each per round), for at least
/// `min_rounds` rounds and until `budget` has passed: interleaving puts the
/// figures that are compared with each other under the same load.
pub fn interleaved<const N: usize>(
    min_rounds: usize,
    budget: Duration,
    fs: &mut [&mut dyn FnMut() -> Result<()>; N],
) -> Result<[Spread; N]> {
    for f in fs.iter_mut() {
        f()?; // warm-up: page in code and data
    }
    let start = Instant::now();
    let mut times: [Vec<f64>; N] = std::array::from_fn(|_| Vec::new());
    while times[0].len() < min_rounds || (start.elapsed() < budget && times[0].len() < 10_000) {
        for (f, t) in fs.iter_mut().zip(times.iter_mut()) {
            let t0 = Instant::now();
            f()?;
            t.push(t0.elapsed().as_secs_f64());
        }
    }
    Ok(times.map(Spread::of))
}

/// Wall times of `f` over repeated runs: at least `min_runs`, and until
/// `budget` has passed.
pub fn repeated(min_runs: usize, budget: Duration, mut f: impl FnMut() -> Result<()>) -> Result<Spread> {
    let [s] = interleaved(min_runs, budget, &mut [&mut f])?;
    Ok(s)
}

/// One in-process run of the paper scenario (models crate, no FMI).
pub fn inprocess_closed_loop() -> Result<models::Metrics> {
    models::simulate(&models::ClosedLoopScenario::paper(), |_| {}).map_err(|e| anyhow!(e))
}

/// The results of `helmsman bench`: every time is the minimum over repeats
/// (its spread in `spread`, under the same key).
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// Paper scenario (15 001 samples) in-process, seconds per run.
    pub inprocess_closed_loop_s: f64,
    /// The same through the three FMUs with the Rust master, seconds per run.
    pub fmi_closed_loop_s: f64,
    /// fmi_closed_loop_s / inprocess_closed_loop_s.
    pub fmi_over_inprocess: f64,
    /// The same closed loop through the FMI 3.0 archives (`--fmi 3`), median
    /// s per run; `None` when they are not built.
    pub fmi3_closed_loop_s: Option<f64>,
    /// fmi2DoStep of NomotoShip (0.01 s step), seconds per call.
    pub do_step_ship_s: f64,
    /// fmi2DoStep of CourseController, seconds per call.
    pub do_step_controller_s: f64,
    /// fmi2DoStep of HeadingReference, seconds per call.
    pub do_step_reference_s: f64,
    /// fmi2SetReal of the controller's six inputs in one call, seconds per call.
    pub set_real_6_s: f64,
    /// fmi2GetReal of the controller's rudder_command, seconds per call.
    pub get_real_1_s: f64,
    /// fmi2GetFMUstate + fmi2SetFMUstate of the controller, seconds per pair.
    pub get_set_state_s: f64,
    /// fmi2SerializeFMUstate + fmi2DeSerializeFMUstate of the controller, seconds per pair.
    pub serialize_state_s: f64,
    /// `tune` with 20 particles × 20 iterations (421 co-simulations), wall seconds.
    pub tune_20x20_s: f64,
    /// Worker threads used by the tuning run.
    pub threads: usize,
    /// min / median / max and the number of runs of every time above, by key.
    pub spread: BTreeMap<&'static str, Spread>,
    /// Measurements whose median exceeded their minimum by more than
    /// [`BUSY_EXCESS`]: the machine was busy, rerun on a quiet one.
    pub busy: Vec<String>,
    /// What `isolate` costs, measured in the same run.
    pub isolation: IsolationCost,
}

/// The paper scenario through the FMUs with instances in child processes
/// (`isolate = true`), against the in-process FMU closed loop.
#[derive(Clone, Debug, Serialize)]
pub struct IsolationCost {
    /// The ship isolated (the usual case: a vessel model from elsewhere), s per run.
    pub ship_isolated_s: f64,
    /// All three instances isolated, s per run.
    pub all_isolated_s: f64,
    /// ship_isolated_s / fmi_closed_loop_s.
    pub ship_isolated_over_fmi: f64,
    /// all_isolated_s / fmi_closed_loop_s.
    pub all_isolated_over_fmi: f64,
}

/// Seconds per run of the paper scenario with the named instances isolated.
pub fn isolated_closed_loop(cache: &mut FmuCache, isolated: &[&str], budget: Duration) -> Result<Spread> {
    let mut scenario = Scenario::paper();
    for f in scenario.fmus.iter_mut().filter(|f| isolated.contains(&f.name.as_str())) {
        f.isolate = true;
    }
    let mut sys = System::new(&scenario, cache, &[])?;
    repeated(10, budget, || sys.run_metrics(&[]).map(|_| ()))
}

/// Seconds per call of `f`, timed in batches of `n` calls.
fn per_call(n: usize, mut f: impl FnMut() -> Result<()>) -> Result<Spread> {
    let batch = repeated(7, Duration::from_millis(300), || {
        for _ in 0..n {
            f()?;
        }
        Ok(())
    })?;
    Ok(batch.per(n))
}

/// An instance of `id` from `cache`, set up at t = 0 and initialized (stepping mode).
pub fn ready(cache: &mut FmuCache, id: &str) -> Result<Instance> {
    let fmu = cache.get(id, None)?;
    let mut i = fmu.instantiate("bench", false)?;
    i.setup_experiment(None, 0.0, None)?;
    i.enter_initialization_mode()?;
    i.exit_initialization_mode()?;
    Ok(i)
}

/// An instance that advances its own time by 0.01 s per [`Stepper::step`],
/// restarting from t = 0 (`fmi2Reset`) every 15 000 steps so times stay in
/// the paper scenario's range.
pub struct Stepper {
    inst: Instance,
    t: f64,
    k: u64,
}

impl Stepper {
    /// A stepper over a fresh instance of `id`.
    pub fn new(cache: &mut FmuCache, id: &str) -> Result<Stepper> {
        Ok(Stepper { inst: ready(cache, id)?, t: 0.0, k: 0 })
    }

    /// One `fmi2DoStep(t, 0.01)` (now and then preceded by a reset).
    pub fn step(&mut self) -> Result<()> {
        if self.k.is_multiple_of(15_000) {
            let inst = &mut self.inst;
            inst.reset()?;
            inst.setup_experiment(None, 0.0, None)?;
            inst.enter_initialization_mode()?;
            inst.exit_initialization_mode()?;
            self.t = 0.0;
        }
        self.inst.do_step(self.t, 0.01, true)?;
        self.t = (self.k % 15_000 + 1) as f64 * 0.01;
        self.k += 1;
        Ok(())
    }
}

/// Times `f` per FMI step of an instance that advances its own time.
fn do_step_cost(cache: &mut FmuCache, id: &str) -> Result<Spread> {
    let mut stepper = Stepper::new(cache, id)?;
    per_call(10_000, || stepper.step())
}

/// A CourseController instance in stepping mode with the calls whose cost
/// `helmsman bench` reports: a batched set of its six inputs, a get of
/// `rudder_command`, get/set and serialize/deserialize of its FMU state.
pub struct ControllerCalls {
    inst: Instance,
    inputs: Vec<u32>,
    out: [u32; 1],
    y: [f64; 1],
    state: fmi2::import::FmuState,
}

impl ControllerCalls {
    /// The six input values that [`ControllerCalls::set_inputs`] sets.
    pub const VALUES: [f64; 6] = [0.1, 0.01, 0.001, 0.05, 0.002, 0.01];

    /// A fresh controller instance with one FMU state taken.
    pub fn new(cache: &mut FmuCache) -> Result<ControllerCalls> {
        let mut inst = ready(cache, "CourseController")?;
        let md = inst.model_description().clone();
        let inputs: Vec<u32> =
            ["heading_desired", "yaw_rate_desired", "yaw_accel_desired", "heading", "yaw_rate", "rudder_angle"]
                .iter()
                .map(|n| md.value_reference(n))
                .collect::<Result<_, _>>()?;
        let out = [md.value_reference("rudder_command")?];
        let state = inst.get_fmu_state()?;
        Ok(ControllerCalls { inst, inputs, out, y: [0.0], state })
    }

    /// `fmi2SetReal` of the six inputs in one call.
    pub fn set_inputs(&mut self) -> Result<()> {
        self.inst.set_real(&self.inputs, &Self::VALUES)?;
        Ok(())
    }

    /// `fmi2GetReal` of `rudder_command`; returns it.
    pub fn get_command(&mut self) -> Result<f64> {
        self.inst.get_real(&self.out, &mut self.y)?;
        Ok(self.y[0])
    }

    /// `fmi2GetFMUstate` (into the state held) + `fmi2SetFMUstate`.
    pub fn get_set_state(&mut self) -> Result<()> {
        self.inst.update_fmu_state(&mut self.state)?;
        self.inst.set_fmu_state(&self.state)?;
        Ok(())
    }

    /// `fmi2SerializeFMUstate` + `fmi2DeSerializeFMUstate` (+ freeing the copy).
    pub fn serialize_state(&mut self) -> Result<()> {
        let bytes = self.inst.serialize_fmu_state(&self.state)?;
        let s = self.inst.deserialize_fmu_state(&bytes)?;
        self.inst.free_fmu_state(s)?;
        Ok(())
    }
}

/// PSO 20×20 of SPEC §5 over the paper scenario (σ, ε1, ε2 of the
/// controller, yaw-rate RMSE, seed 7), as timed by `helmsman bench`.
pub fn tune_paper(scenario: &Scenario, cache: &FmuCache, threads: Option<usize>) -> Result<TuneReport> {
    let settings =
        TuneSettings { params: Param::paper("controller"), fitness: Fitness::YawRateRmse, rudder_weight: 0.0 };
    let opts = PsoOptions { seed: 7, threads, ..PsoOptions::default() };
    tune(scenario, cache, &settings, &opts, |_| {})
}

/// Runs of the tuning measurement; its minimum is reported.
const TUNE_REPEATS: usize = 3;

/// A system over the FMI 3.0 archives of the paper scenario, or `None` if
/// `fmu_dir/fmi3/` does not hold them.
fn fmi3_system(cache: &mut FmuCache) -> Result<Option<System>> {
    let scenario = Scenario::paper().with_fmi_version(3)?;
    if !cache.has_all(&scenario) {
        return Ok(None);
    }
    System::new(&scenario, cache, &[]).map(Some)
}

/// Runs every measurement; `tune_threads` as for `helmsman tune --threads`.
/// `progress` is told the name of each measurement as it starts.
pub fn run(cache: &FmuCache, tune_threads: Option<usize>, mut progress: impl FnMut(&str)) -> Result<BenchReport> {
    let mut cache = cache.clone();
    let mut spread = BTreeMap::new();
    let mut keep = |key: &'static str, s: Spread| {
        spread.insert(key, s);
        s.min
    };

    progress("paper scenario, in-process and through the FMUs");
    let scenario = Scenario::paper();
    let mut sys = System::new(&scenario, &mut cache, &[])?;
    // The runs that are compared with each other are interleaved, so that
    // they share the machine's load.
    let budget = Duration::from_secs(3);
    let mut in_process = || inprocess_closed_loop().map(|_| ());
    let mut fmi2 = || sys.run_metrics(&[]).map(|_| ());
    let (inprocess, fmi, fmi3) = match fmi3_system(&mut cache)? {
        Some(mut sys3) => {
            let [a, b, c] =
                interleaved(20, budget, &mut [&mut in_process, &mut fmi2, &mut || sys3.run_metrics(&[]).map(|_| ())])?;
            (a, b, Some(c))
        }
        None => {
            let [a, b] = interleaved(20, budget, &mut [&mut in_process, &mut fmi2])?;
            (a, b, None)
        }
    };
    let inprocess = keep("inprocess_closed_loop_s", inprocess);
    let fmi = keep("fmi_closed_loop_s", fmi);
    let fmi3 = fmi3.map(|s| keep("fmi3_closed_loop_s", s));
    let ship_isolated = keep("ship_isolated_s", isolated_closed_loop(&mut cache, &["ship"], budget)?);
    let all_isolated =
        keep("all_isolated_s", isolated_closed_loop(&mut cache, &["ship", "controller", "reference"], budget)?);

    progress("fmi2DoStep of each FMU");
    let ship = keep("do_step_ship_s", do_step_cost(&mut cache, "NomotoShip")?);
    let controller = keep("do_step_controller_s", do_step_cost(&mut cache, "CourseController")?);
    let reference = keep("do_step_reference_s", do_step_cost(&mut cache, "HeadingReference")?);

    progress("get, set and FMU state calls");
    let mut ctl = ControllerCalls::new(&mut cache)?;
    let set6 = keep("set_real_6_s", per_call(100_000, || ctl.set_inputs())?);
    let get1 = keep("get_real_1_s", per_call(100_000, || ctl.get_command().map(|_| ()))?);
    let get_set = keep("get_set_state_s", per_call(10_000, || ctl.get_set_state())?);
    let serialize = keep("serialize_state_s", per_call(10_000, || ctl.serialize_state())?);

    progress("tune 20×20");
    let mut times = Vec::new();
    for _ in 0..TUNE_REPEATS {
        let t = Instant::now();
        tune_paper(&scenario, &cache, tune_threads)?;
        times.push(t.elapsed().as_secs_f64());
    }
    let tune_s = keep("tune_20x20_s", Spread::of(times));

    let busy = spread
        .iter()
        .filter(|(_, s)| s.excess() > BUSY_EXCESS)
        .map(|(k, s)| {
            format!(
                "{k}: median {:.0} % above the minimum over {} runs (the machine was busy; rerun on a quiet one)",
                100.0 * s.excess(),
                s.runs
            )
        })
        .collect();
    Ok(BenchReport {
        inprocess_closed_loop_s: inprocess,
        fmi_closed_loop_s: fmi,
        fmi_over_inprocess: fmi / inprocess,
        fmi3_closed_loop_s: fmi3,
        do_step_ship_s: ship,
        do_step_controller_s: controller,
        do_step_reference_s: reference,
        set_real_6_s: set6,
        get_real_1_s: get1,
        get_set_state_s: get_set,
        serialize_state_s: serialize,
        tune_20x20_s: tune_s,
        threads: tune_threads.unwrap_or_else(rayon::current_num_threads),
        spread,
        busy,
        isolation: IsolationCost {
            ship_isolated_s: ship_isolated,
            all_isolated_s: all_isolated,
            ship_isolated_over_fmi: ship_isolated / fmi,
            all_isolated_over_fmi: all_isolated / fmi,
        },
    })
}

/// A row of the table: label, key of the figure, unit formatting.
type Row<'a> = (&'a str, &'a str, &'a dyn Fn(f64) -> String);

impl BenchReport {
    /// A human-readable table: the minimum of each time, with its median and
    /// maximum, then any busy-machine warnings.
    pub fn table(&self) -> String {
        let us = |s: f64| format!("{:.3} µs", s * 1e6);
        let ms = |s: f64| format!("{:.3} ms", s * 1e3);
        let sec = |s: f64| format!("{s:.3} s");
        let tune = format!("tune 20×20 (421 co-simulations, {} threads)", self.threads);
        let rows: [Row; 13] = [
            ("paper scenario in-process (15 001 samples)", "inprocess_closed_loop_s", &ms),
            ("paper scenario through the FMUs (Rust master)", "fmi_closed_loop_s", &ms),
            ("paper scenario through the FMI 3.0 FMUs (Rust master)", "fmi3_closed_loop_s", &ms),
            ("fmi2DoStep NomotoShip", "do_step_ship_s", &us),
            ("fmi2DoStep CourseController", "do_step_controller_s", &us),
            ("fmi2DoStep HeadingReference", "do_step_reference_s", &us),
            ("fmi2SetReal, 6 controller inputs", "set_real_6_s", &us),
            ("fmi2GetReal, rudder_command", "get_real_1_s", &us),
            ("fmi2GetFMUstate + fmi2SetFMUstate", "get_set_state_s", &us),
            ("fmi2SerializeFMUstate + fmi2DeSerializeFMUstate", "serialize_state_s", &us),
            (&tune, "tune_20x20_s", &sec),
            ("paper scenario, ship isolated (child process)", "ship_isolated_s", &ms),
            ("paper scenario, all three isolated", "all_isolated_s", &ms),
        ];
        let mut out = String::from("| measurement | min | median | max | runs |\n|---|---|---|---|---|\n");
        for (label, key, unit) in rows {
            if let Some(s) = self.spread.get(key) {
                out.push_str(&format!(
                    "| {label} | {} | {} | {} | {} |\n",
                    unit(s.min),
                    unit(s.median),
                    unit(s.max),
                    s.runs
                ));
            }
            if key == "fmi_closed_loop_s" {
                out.push_str(&format!("| ratio FMI / in-process (minima) | {:.2}× | | | |\n", self.fmi_over_inprocess));
            }
            let iso = &self.isolation;
            match key {
                "ship_isolated_s" => out.push_str(&format!(
                    "| ratio ship isolated / in-process FMUs (minima) | {:.2}× | | | |\n",
                    iso.ship_isolated_over_fmi
                )),
                "all_isolated_s" => out.push_str(&format!(
                    "| ratio all isolated / in-process FMUs (minima) | {:.2}× | | | |\n",
                    iso.all_isolated_over_fmi
                )),
                _ => {}
            }
            if let (true, Some(s3)) = (key == "fmi3_closed_loop_s", self.fmi3_closed_loop_s) {
                out.push_str(&format!(
                    "| ratio FMI 3.0 / FMI 2.0 (minima) | {:.2}× | | | |\n",
                    s3 / self.fmi_closed_loop_s
                ));
            }
        }
        for b in &self.busy {
            out.push_str(&format!("\nwarning: {b}\n"));
        }
        out
    }
}
