//! One or more runs of the paper scenario, in-process or through the FMUs
//! (`fmi`: FMI 2.0, `fmi3`: the FMI 3.0 archives),
//! for instruction-count profiles (BENCHMARKS.md, "Profile"):
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/profile_paper fmi 3
//! ```
//!
//! The difference between the counts of `N` and `N + k` runs is the cost of
//! k runs without the one-off setup (loading, instantiation).

use std::process::ExitCode;

use helmsman::master::{FmuCache, System, default_fmu_dir};
use helmsman::scenario::Scenario;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_default();
    let runs: usize = match args.next().map(|s| s.parse()) {
        None => 1,
        Some(Ok(n)) => n,
        Some(Err(e)) => {
            eprintln!("profile_paper: the run count: {e}");
            return ExitCode::FAILURE;
        }
    };
    let result = match mode.as_str() {
        "inprocess" => (0..runs).try_for_each(|_| {
            models::simulate(&models::ClosedLoopScenario::paper(), |_| {}).map(|_| ()).map_err(|e| anyhow::anyhow!(e))
        }),
        "fmi" | "fmi3" => (|| {
            let mut cache = FmuCache::new(default_fmu_dir());
            let version = if mode == "fmi3" { 3 } else { 2 };
            let mut sys = System::new(&Scenario::paper().with_fmi_version(version)?, &mut cache, &[])?;
            (0..runs).try_for_each(|_| sys.run_metrics(&[]).map(|_| ()))
        })(),
        _ => {
            eprintln!("usage: profile_paper inprocess|fmi|fmi3 [RUNS]");
            return ExitCode::FAILURE;
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("profile_paper: {e:#}");
            ExitCode::FAILURE
        }
    }
}
