//! Measurements behind `helmsman bench` and the Criterion benches: the paper
//! scenario in-process (the limit: same math, no FMI), the same closed loop
//! through the FMUs, per-call costs of the FMI functions, and PSO 20×20.
//! Every figure is measured in the same run, so ratios compare like with like.

use std::time::{Duration, Instant};

use anyhow::{Result, anyhow};
use fmi2::import::Instance;
use serde::Serialize;

use crate::master::{FmuCache, System};
use crate::pso::PsoOptions;
use crate::scenario::Scenario;
use crate::tune::{Fitness, Param, TuneReport, TuneSettings, tune};

/// Median wall time of `f` over repeated runs: at least `min_runs`, and until
/// `budget` has passed.
pub fn median_time(min_runs: usize, budget: Duration, mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    f()?; // warm-up: page in code and data
    let start = Instant::now();
    let mut times = Vec::new();
    while times.len() < min_runs || start.elapsed() < budget {
        let t = Instant::now();
        f()?;
        times.push(t.elapsed().as_secs_f64());
        if times.len() >= 10_000 {
            break;
        }
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// One in-process run of the paper scenario (models crate, no FMI).
pub fn inprocess_closed_loop() -> Result<models::Metrics> {
    models::simulate(&models::ClosedLoopScenario::paper(), |_| {}).map_err(|e| anyhow!(e))
}

/// The results of `helmsman bench`.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// Paper scenario (15 001 samples) in-process, median seconds per run.
    pub inprocess_closed_loop_s: f64,
    /// The same through the three FMUs with the Rust master, median s per run.
    pub fmi_closed_loop_s: f64,
    /// fmi_closed_loop_s / inprocess_closed_loop_s.
    pub fmi_over_inprocess: f64,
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
    /// `tune` with 20 particles × 20 iterations (420 co-simulations), wall seconds.
    pub tune_20x20_s: f64,
    /// Worker threads used by the tuning run.
    pub threads: usize,
    /// What `isolate` costs, measured in the same run.
    pub isolation: IsolationCost,
}

/// The paper scenario through the FMUs with instances in child processes
/// (`isolate = true`), against the in-process FMU closed loop.
#[derive(Clone, Debug, Serialize)]
pub struct IsolationCost {
    /// The ship isolated (the usual case: a vessel model from elsewhere), median s per run.
    pub ship_isolated_s: f64,
    /// All three instances isolated, median s per run.
    pub all_isolated_s: f64,
    /// ship_isolated_s / fmi_closed_loop_s.
    pub ship_isolated_over_fmi: f64,
    /// all_isolated_s / fmi_closed_loop_s.
    pub all_isolated_over_fmi: f64,
}

/// Median seconds per run of the paper scenario with the named instances isolated.
pub fn isolated_closed_loop(cache: &mut FmuCache, isolated: &[&str], budget: Duration) -> Result<f64> {
    let mut scenario = Scenario::paper();
    for f in scenario.fmus.iter_mut().filter(|f| isolated.contains(&f.name.as_str())) {
        f.isolate = true;
    }
    let mut sys = System::new(&scenario, cache, &[])?;
    median_time(10, budget, || sys.run(&[], |_, _| {}).map(|_| ()))
}

fn per_call(n: usize, mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    let total = median_time(5, Duration::from_millis(300), || {
        for _ in 0..n {
            f()?;
        }
        Ok(())
    })?;
    Ok(total / n as f64)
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
fn do_step_cost(cache: &mut FmuCache, id: &str) -> Result<f64> {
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

/// Runs every measurement; `tune_threads` as for `helmsman tune --threads`.
pub fn run(cache: &FmuCache, tune_threads: Option<usize>) -> Result<BenchReport> {
    let mut cache = cache.clone();
    let budget = Duration::from_secs(2);
    let inprocess = median_time(20, budget, || inprocess_closed_loop().map(|_| ()))?;
    let scenario = Scenario::paper();
    let mut sys = System::new(&scenario, &mut cache, &[])?;
    let fmi = median_time(20, budget, || sys.run(&[], |_, _| {}).map(|_| ()))?;
    let ship_isolated = isolated_closed_loop(&mut cache, &["ship"], budget)?;
    let all_isolated = isolated_closed_loop(&mut cache, &["ship", "controller", "reference"], budget)?;

    let ship = do_step_cost(&mut cache, "NomotoShip")?;
    let controller = do_step_cost(&mut cache, "CourseController")?;
    let reference = do_step_cost(&mut cache, "HeadingReference")?;

    let mut ctl = ControllerCalls::new(&mut cache)?;
    let set6 = per_call(100_000, || ctl.set_inputs())?;
    let get1 = per_call(100_000, || ctl.get_command().map(|_| ()))?;
    let get_set = per_call(10_000, || ctl.get_set_state())?;
    let serialize = per_call(10_000, || ctl.serialize_state())?;

    let t = Instant::now();
    tune_paper(&scenario, &cache, tune_threads)?;
    let tune_s = t.elapsed().as_secs_f64();

    Ok(BenchReport {
        inprocess_closed_loop_s: inprocess,
        fmi_closed_loop_s: fmi,
        fmi_over_inprocess: fmi / inprocess,
        do_step_ship_s: ship,
        do_step_controller_s: controller,
        do_step_reference_s: reference,
        set_real_6_s: set6,
        get_real_1_s: get1,
        get_set_state_s: get_set,
        serialize_state_s: serialize,
        tune_20x20_s: tune_s,
        threads: tune_threads.unwrap_or_else(rayon::current_num_threads),
        isolation: IsolationCost {
            ship_isolated_s: ship_isolated,
            all_isolated_s: all_isolated,
            ship_isolated_over_fmi: ship_isolated / fmi,
            all_isolated_over_fmi: all_isolated / fmi,
        },
    })
}

impl BenchReport {
    /// A human-readable table.
    pub fn table(&self) -> String {
        let us = |s: f64| format!("{:.3} µs", s * 1e6);
        let ms = |s: f64| format!("{:.3} ms", s * 1e3);
        let rows = [
            ("paper scenario in-process (15 001 samples)", ms(self.inprocess_closed_loop_s)),
            ("paper scenario through the FMUs (Rust master)", ms(self.fmi_closed_loop_s)),
            ("  ratio FMI / in-process", format!("{:.2}×", self.fmi_over_inprocess)),
            ("fmi2DoStep NomotoShip", us(self.do_step_ship_s)),
            ("fmi2DoStep CourseController", us(self.do_step_controller_s)),
            ("fmi2DoStep HeadingReference", us(self.do_step_reference_s)),
            ("fmi2SetReal, 6 controller inputs", us(self.set_real_6_s)),
            ("fmi2GetReal, rudder_command", us(self.get_real_1_s)),
            ("fmi2GetFMUstate + fmi2SetFMUstate", us(self.get_set_state_s)),
            ("fmi2SerializeFMUstate + fmi2DeSerializeFMUstate", us(self.serialize_state_s)),
            ("tune 20×20 (420 co-simulations)", format!("{:.3} s on {} threads", self.tune_20x20_s, self.threads)),
            ("paper scenario, ship isolated (child process)", ms(self.isolation.ship_isolated_s)),
            ("  ratio ship isolated / in-process FMUs", format!("{:.2}×", self.isolation.ship_isolated_over_fmi)),
            ("paper scenario, all three isolated", ms(self.isolation.all_isolated_s)),
            ("  ratio all isolated / in-process FMUs", format!("{:.2}×", self.isolation.all_isolated_over_fmi)),
        ];
        let mut out = String::from("| measurement | median |\n|---|---|\n");
        for (k, v) in rows {
            out.push_str(&format!("| {k} | {v} |\n"));
        }
        out
    }
}
