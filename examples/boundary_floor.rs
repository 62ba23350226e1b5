//! The floor of the FMI boundary on the paper scenario (BENCHMARKS.md,
//! "The floor of the boundary"): the run in-process, through the FMUs with
//! the master (`System::run_metrics`, what `helmsman bench` times), and
//! through the same FMUs with a bare loop — the scenario's five transfers
//! and three steps written out as one `fmi2::import::Exchange`, the metrics
//! straight from its value array, none of the master's generality. Given a
//! second folder of FMUs (`bench/floor.sh` builds them with every check of
//! the export layer removed), it times both loops over those too. All runs
//! are interleaved, so that they share the machine's load; each figure is
//! the minimum over the runs.
//!
//! ```text
//! cargo run --release --example boundary_floor [-- SECONDS [FMU_DIR]]
//! ```

use std::path::Path;
use std::time::Duration;

use anyhow::{Context, Result, anyhow, ensure};
use fmi2::import::{Exchange, Fmu, Instance};
use helmsman::bench::{inprocess_closed_loop, interleaved};
use helmsman::master::{FmuCache, System, default_fmu_dir};
use helmsman::scenario::Scenario;
use models::{Metrics, MetricsAccumulator, Sample};

/// The paper scenario's three instances (ship, controller, reference) and
/// the value references of its connections.
struct Bare {
    instances: [Instance; 3],
    reference_out: [u32; 3],
    ship_out: [u32; 3],
    controller_in: [u32; 6],
    controller_out: u32,
    ship_in: u32,
}

impl Bare {
    fn new(dir: &Path) -> Result<Bare> {
        let open =
            |id: &str| Fmu::open(dir.join(format!("{id}.fmu"))).with_context(|| format!("{id} in {}", dir.display()));
        let (ship, controller, reference) = (open("NomotoShip")?, open("CourseController")?, open("HeadingReference")?);
        let vr = |f: &Fmu, name: &str| f.model_description().value_reference(name).map_err(|e| anyhow!("{e}"));
        let vrs = |f: &Fmu, names: &[&str]| names.iter().map(|n| vr(f, n)).collect::<Result<Vec<u32>>>();
        let desired = ["heading_desired", "yaw_rate_desired", "yaw_accel_desired"];
        let measured = ["heading", "yaw_rate", "rudder_angle"];
        let controller_in: Vec<u32> = vrs(&controller, &[desired, measured].concat())?;
        Ok(Bare {
            reference_out: vrs(&reference, &desired)?.try_into().map_err(|_| anyhow!("three outputs"))?,
            ship_out: vrs(&ship, &measured)?.try_into().map_err(|_| anyhow!("three outputs"))?,
            controller_in: controller_in.try_into().map_err(|_| anyhow!("six inputs"))?,
            controller_out: vr(&controller, "rudder_command")?,
            ship_in: vr(&ship, "rudder_command")?,
            instances: [
                ship.instantiate("ship", false)?,
                controller.instantiate("controller", false)?,
                reference.instantiate("reference", false)?,
            ],
        })
    }

    /// One paper run: t = 0 … 150 s by 0.01 s, Gauss-Seidel as the master runs it.
    fn run(&mut self) -> Result<Metrics> {
        let (h, n) = (0.01, 15_000);
        for i in &mut self.instances {
            i.reset()?;
            i.setup_experiment(None, 0.0, Some(150.0))?;
            i.enter_initialization_mode()?;
            i.exit_initialization_mode()?;
        }
        let [ship, controller, reference] = &mut self.instances;
        // Value slots: 0–2 the reference's outputs, 3–5 the ship's, 6 the command.
        let mut ex = Exchange::new(vec![ship, controller, reference], 7);
        ex.push_get(2, &self.reference_out, &[0, 1, 2])?;
        ex.push_get(0, &self.ship_out, &[3, 4, 5])?;
        ex.push_set(1, &self.controller_in, &[0, 1, 2, 3, 4, 5])?;
        ex.push_get(1, &[self.controller_out], &[6])?;
        ex.push_set(0, &[self.ship_in], &[6])?;
        ex.set_step_order(&[1, 0, 2])?;
        let mut metrics = MetricsAccumulator::new(h);
        for k in 0..=n {
            let t = k as f64 * h;
            ex.run(0..5)?;
            let v = ex.values();
            metrics.push(&Sample {
                time: t,
                heading: v[3],
                yaw_rate: v[4],
                rudder_angle: v[5],
                rudder_command: v[6],
                heading_desired: v[0],
                yaw_rate_desired: v[1],
                ..Sample::default()
            });
            if k == n {
                break;
            }
            ex.step(t, h)?;
        }
        Ok(metrics.finish())
    }
}

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = match args.next() {
        Some(s) => s.parse().with_context(|| format!("SECONDS: '{s}'"))?,
        None => 5.0,
    };
    let other = args.next();
    let dir = default_fmu_dir();
    let mut cache = FmuCache::new(dir.clone());
    let mut system = System::new(&Scenario::paper(), &mut cache, &[])?;
    let mut bare = Bare::new(&dir)?;
    let expected = system.run_metrics(&[])?;
    ensure!(
        format!("{:?}", bare.run()?) == format!("{expected:?}"),
        "the bare loop's metrics differ from the master's"
    );

    let mut in_process = || inprocess_closed_loop().map(|_| ());
    let mut through_system = || system.run_metrics(&[]).map(|_| ());
    let mut through_bare = || bare.run().map(|_| ());
    let budget = Duration::from_secs_f64(seconds);
    let row = |name: &str, t: f64, base: f64| println!("{name:<48} {:>7.3} ms  {:>5.3}×", t * 1e3, t / base);
    match other {
        None => {
            let [a, b, c] = interleaved(20, budget, &mut [&mut in_process, &mut through_system, &mut through_bare])?;
            row("in-process", a.min, a.min);
            row("through the FMUs, master (helmsman bench)", b.min, a.min);
            row("through the FMUs, bare loop", c.min, a.min);
        }
        Some(other) => {
            let other = Path::new(&other);
            let mut cache2 = FmuCache::new(other.to_path_buf());
            let mut system2 = System::new(&Scenario::paper(), &mut cache2, &[])?;
            let mut bare2 = Bare::new(other)?;
            ensure!(
                format!("{:?}", bare2.run()?) == format!("{expected:?}"),
                "the FMUs of {} give other metrics",
                other.display()
            );
            let mut system_other = || system2.run_metrics(&[]).map(|_| ());
            let mut bare_other = || bare2.run().map(|_| ());
            let [a, b, c, d, e] = interleaved(
                20,
                budget,
                &mut [&mut in_process, &mut through_system, &mut through_bare, &mut system_other, &mut bare_other],
            )?;
            row("in-process", a.min, a.min);
            row("through the FMUs, master (helmsman bench)", b.min, a.min);
            row("through the FMUs, bare loop", c.min, a.min);
            row(&format!("through {}, master", other.display()), d.min, a.min);
            row(&format!("through {}, bare loop", other.display()), e.min, a.min);
        }
    }
    Ok(())
}
