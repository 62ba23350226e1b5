//! Criterion benchmarks of the paper scenario (SPEC §4) and the FMI calls
//! behind it — the same measurements as `helmsman bench`, with Criterion's
//! statistics:
//!
//! * `paper_scenario/inprocess`: the closed loop in-process (models crate, no FMI);
//! * `paper_scenario/fmi_rust_master`: the same through the three FMUs with
//!   the Rust master (`System::run`; the system is created once, outside the
//!   timed loop, and each run resets and re-initializes its instances);
//! * `fmi2DoStep/<Model>`: one 0.01 s step of each FMU;
//! * `fmi2/...`: SetReal of the controller's six inputs, GetReal of
//!   `rudder_command`, Get+SetFMUstate, Serialize+DeSerializeFMUstate;
//! * `pso/tune_20x20`: PSO 20 particles × 20 iterations end to end (421
//!   co-simulations through the FMUs, all cores), 10 samples.
//!
//! ```text
//! cargo bench --bench closed_loop                 # all
//! cargo bench --bench closed_loop -- fmi2DoStep   # a filter
//! ```
//!
//! Not part of the test command; nothing here asserts a timing.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use helmsman::bench::{ControllerCalls, Stepper, inprocess_closed_loop, tune_paper};
use helmsman::master::{FmuCache, System, default_fmu_dir};
use helmsman::scenario::Scenario;

fn cache() -> FmuCache {
    FmuCache::new(default_fmu_dir())
}

fn paper_scenario(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper_scenario");
    g.sample_size(30).measurement_time(Duration::from_secs(8));
    g.bench_function("inprocess", |b| b.iter(|| black_box(inprocess_closed_loop().expect("in-process run"))));
    let mut cache = cache();
    let mut sys = System::new(&Scenario::paper(), &mut cache, &[]).expect("system of the paper scenario");
    g.bench_function("fmi_rust_master", |b| b.iter(|| black_box(sys.run_metrics(&[]).expect("FMI run"))));
    g.finish();
}

fn fmi_calls(c: &mut Criterion) {
    let mut cache = cache();
    let mut g = c.benchmark_group("fmi2DoStep");
    for id in ["NomotoShip", "CourseController", "HeadingReference"] {
        let mut stepper = Stepper::new(&mut cache, id).expect("FMU instance");
        g.bench_function(id, |b| b.iter(|| stepper.step().expect("fmi2DoStep")));
    }
    g.finish();

    let mut ctl = ControllerCalls::new(&mut cache).expect("controller instance");
    let mut g = c.benchmark_group("fmi2");
    g.bench_function("SetReal_6_inputs", |b| b.iter(|| ctl.set_inputs().expect("fmi2SetReal")));
    g.bench_function("GetReal_rudder_command", |b| b.iter(|| black_box(ctl.get_command().expect("fmi2GetReal"))));
    g.bench_function("GetFMUstate_SetFMUstate", |b| b.iter(|| ctl.get_set_state().expect("get/set state")));
    g.bench_function("Serialize_DeSerializeFMUstate", |b| {
        b.iter(|| ctl.serialize_state().expect("serialize/deserialize state"))
    });
    g.finish();
}

fn pso(c: &mut Criterion) {
    let cache = cache();
    let scenario = Scenario::paper();
    let mut g = c.benchmark_group("pso");
    // One run is about a second: one iteration per sample.
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(15));
    g.bench_function("tune_20x20", |b| b.iter(|| black_box(tune_paper(&scenario, &cache, None).expect("tune"))));
    g.finish();
}

criterion_group!(benches, paper_scenario, fmi_calls, pso);
criterion_main!(benches);
