//! Writes the FMI Cross-Check artefacts of every FMU of the project (rules:
//! modelica/fmi-cross-check, FMI-CROSS-CHECK-RULES.md §9.1.4 and Appendix B):
//!
//! ```text
//! target/cross-check/fmus/2.0/cs/linux64/helmsman/<version>/<Model>/
//!     <Model>.fmu        the packaged FMU (copied from target/fmu/)
//!     <Model>_in.csv     input signals (every model has inputs)
//!     <Model>_ref.csv    our reference result: the FMU simulated alone
//!     <Model>_ref.opt    StartTime, StopTime, StepSize, RelTol, OutputIntervalLength
//!     ReadMe.md          what the model is and how the reference was made
//! ```
//!
//! and the same for the FMI 3.0 archives (target/fmu/fmi3/, the same
//! libraries), with the same inputs, options and reference — the FMI 3.0
//! FMUs step bit-identically to their FMI 2.0 twins, which
//! tests/crosstool/test_cross_check.py checks by re-simulating them:
//!
//! ```text
//! target/cross-check/fmus/3.0/cs/x86_64-linux/helmsman/<version>/<Model>/
//! ```
//!
//! ```text
//! cargo run --release --example cross_check
//! ```
//!
//! How the reference is computed (the de-facto semantics of single-FMU
//! cross-check importers, fmpy's `simulate_fmu` and the FMI Compliance Checker):
//! fixed communication step `StepSize` from `StartTime` to `StopTime`, t_k =
//! StartTime + k·StepSize; at every t_k the inputs are the linear interpolation
//! of `_in.csv` at t_k (the right-hand value at a repeated time stamp, the first
//! or last row outside the table), set before `fmi2DoStep(t_k, h)` (at t_0 in
//! initialization mode) and held over the step, since the FMUs cannot
//! interpolate inputs; the outputs of t_{k+1} are read right after that step,
//! before the inputs of t_{k+1} are set. Every break point and jump of the
//! input files lies on the communication grid, so no importer has to shorten a
//! step to hit an input event. Timing is each FMU's DefaultExperiment; the
//! reference keeps every n-th sample, n the smallest that leaves ≤ 1000 rows
//! (0.2 s for 0–150 s at 0.01 s), and only outputs, as fmpy's cross-check
//! validates the reference against the output variables. For a
//! direct-feedthrough output (the controller's `rudder_command`) this recording
//! convention matters: the value at t_(k+1) is computed from the inputs of t_k.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail, ensure};
use fmi2::import::{Causality, Fmu, Instance, VarKind};
use helmsman::master::{FmuCache, System};
use helmsman::scenario::Scenario;
use models::units::DEG_TO_RAD;

const TOOL: &str = "helmsman";
const REL_TOL: f64 = 1e-4;
/// At most this many reference rows (fmpy's cross-check report flags more than 1000).
const MAX_ROWS: usize = 1000;
const MAX_CSV_BYTES: u64 = 1 << 20;

/// Signals over time: `names[0]` is "time", `rows[i][0]` the time of row i.
struct Table {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn new(names: &[&str]) -> Self {
        Table { names: std::iter::once("time").chain(names.iter().copied()).map(String::from).collect(), rows: vec![] }
    }

    /// Appends a row (time first).
    fn push(&mut self, row: Vec<f64>) {
        assert_eq!(row.len(), self.names.len());
        self.rows.push(row);
    }

    /// Cross-check CSV: comma separated, quoted header, unquoted numbers that
    /// read back exactly (Rust's shortest round-trip form is a C literal).
    fn to_csv(&self) -> String {
        let mut s = self.names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(",");
        s.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    fn write(&self, path: &Path) -> Result<()> {
        for r in &self.rows {
            ensure!(r.iter().all(|x| x.is_finite()), "{}: non-finite value at t = {}", path.display(), r[0]);
        }
        ensure!(self.rows.windows(2).all(|w| w[1][0] >= w[0][0]), "{}: time is not monotonic", path.display());
        fs::write(path, self.to_csv()).with_context(|| format!("cannot write {}", path.display()))?;
        let size = fs::metadata(path)?.len();
        ensure!(size <= MAX_CSV_BYTES, "{} is {size} bytes, more than the 1 MB the rules allow", path.display());
        Ok(())
    }

    /// Reads a CSV written by [`Table::to_csv`] with the csv crate, as an
    /// importer would.
    fn read(path: &Path) -> Result<Self> {
        let mut r = csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
        let names: Vec<String> = r.headers()?.iter().map(String::from).collect();
        ensure!(names.first().map(String::as_str) == Some("time"), "{}: the first column is not time", path.display());
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec?;
            let row = rec.iter().map(|c| c.parse::<f64>()).collect::<Result<Vec<f64>, _>>()?;
            ensure!(row.len() == names.len(), "{}: a row has {} cells", path.display(), row.len());
            rows.push(row);
        }
        Ok(Table { names, rows })
    }

    /// Column `c` (1-based after time) at time `t`: linear interpolation, the
    /// last row of a repeated time stamp at that time (the value after the
    /// jump), the first / last value outside the table. The same arithmetic
    /// as fmpy's `Input.interpolate(after_event=True)`.
    fn value_at(&self, c: usize, t: f64) -> f64 {
        let n = self.rows.len();
        let time = |i: usize| self.rows[i][0];
        let i0 = self.rows.partition_point(|r| r[0] < t);
        if i0 == 0 {
            return self.rows[0][c];
        }
        if i0 == n {
            return self.rows[n - 1][c];
        }
        if is_close(t, time(i0)) && i0 + 1 < n && is_close(time(i0), time(i0 + 1)) {
            let mut i = i0;
            while i + 1 < n && is_close(time(i), time(i + 1)) {
                i += 1;
            }
            return self.rows[i][c];
        }
        let (t0, t1) = (time(i0 - 1), time(i0));
        let w0 = (t1 - t) / (t1 - t0);
        let w1 = 1.0 - w0;
        w0 * self.rows[i0 - 1][c] + w1 * self.rows[i0][c]
    }
}

/// Python's `math.isclose` with its default relative tolerance.
fn is_close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// Merges piecewise-linear profiles of several inputs — (time, value) break
/// points, a repeated time being a jump, every time a whole multiple of the
/// communication step — into one table whose rows are the union of their
/// break points (jumps kept as repeated times).
fn merge(names: &[&str], profiles: &[Vec<(f64, f64)>]) -> Table {
    let mut times: Vec<f64> = profiles.iter().flatten().map(|p| p.0).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let mut table = Table::new(names);
    let single: Vec<Table> = profiles
        .iter()
        .map(|p| {
            let mut t = Table::new(&["v"]);
            p.iter().for_each(|&(time, v)| t.push(vec![time, v]));
            t
        })
        .collect();
    for &t in &times {
        // Before and after a jump of any input: two rows at the same time.
        let jumps = profiles.iter().any(|p| p.iter().filter(|q| q.0 == t).count() > 1);
        if jumps {
            let left: Vec<f64> = single.iter().map(|s| left_value(s, t)).collect();
            table.push(std::iter::once(t).chain(left).collect());
        }
        let right: Vec<f64> = single.iter().map(|s| right_value(s, t)).collect();
        table.push(std::iter::once(t).chain(right).collect());
    }
    table
}

/// The value just before time `t` (the first row of a repeated time stamp).
fn left_value(s: &Table, t: f64) -> f64 {
    match s.rows.iter().position(|r| r[0] == t) {
        Some(i) => s.rows[i][1],
        None => right_value(s, t),
    }
}

/// The value at time `t` (after a jump), exact on a constant segment.
fn right_value(s: &Table, t: f64) -> f64 {
    match s.rows.iter().rposition(|r| r[0] <= t) {
        Some(i) if i + 1 < s.rows.len() && s.rows[i][1] == s.rows[i + 1][1] => s.rows[i][1],
        _ => s.value_at(1, t),
    }
}

/// NomotoShip: a rudder-command profile (a ramp, opposite steps, a second
/// ramp, back to midships) and a yaw-disturbance step that ramps out.
fn ship_inputs() -> Table {
    let rudder = vec![
        (0.0, 0.0),
        (5.0, 0.0),
        (10.0, 10.0 * DEG_TO_RAD),
        (40.0, 10.0 * DEG_TO_RAD),
        (40.0, -10.0 * DEG_TO_RAD),
        (80.0, -10.0 * DEG_TO_RAD),
        (90.0, 5.0 * DEG_TO_RAD),
        (120.0, 5.0 * DEG_TO_RAD),
        (120.0, 0.0),
        (150.0, 0.0),
    ];
    let disturbance = vec![(0.0, 0.0), (100.0, 0.0), (100.0, 0.5 * DEG_TO_RAD), (110.0, 0.0), (150.0, 0.0)];
    merge(&["rudder_command", "yaw_disturbance"], &[rudder, disturbance])
}

/// MarinerShip: opposite rudder steps (two turning manoeuvres), then back to midships.
fn mariner_inputs() -> Table {
    let rudder = vec![
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 10.0 * DEG_TO_RAD),
        (100.0, 10.0 * DEG_TO_RAD),
        (100.0, -10.0 * DEG_TO_RAD),
        (200.0, -10.0 * DEG_TO_RAD),
        (220.0, 0.0),
        (300.0, 0.0),
    ];
    merge(&["rudder_command"], &[rudder])
}

/// HeadingReference: a heading setpoint of steps (30°, then −15°) and a
/// constant speed of 7.7 m/s (the Mariner's service speed). In the default
/// mode 1 (harmonic, the paper scenario) neither is used.
fn reference_inputs() -> Table {
    let setpoint = vec![
        (0.0, 0.0),
        (20.0, 0.0),
        (20.0, 30.0 * DEG_TO_RAD),
        (90.0, 30.0 * DEG_TO_RAD),
        (90.0, -15.0 * DEG_TO_RAD),
        (150.0, -15.0 * DEG_TO_RAD),
    ];
    let speed = vec![(0.0, 7.7), (150.0, 7.7)];
    merge(&["heading_setpoint", "speed"], &[setpoint, speed])
}

/// CourseController: the ship motion and reference of the paper scenario's
/// closed loop (law 1, through the helmsman master), every 0.2 s.
fn controller_inputs() -> Result<Table> {
    let scenario = Scenario::paper();
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    let extra = ["reference.yaw_accel_desired".to_string()];
    let mut system = System::new(&scenario, &mut cache, &extra)?;
    let names = ["heading_desired", "yaw_rate_desired", "yaw_accel_desired", "heading", "yaw_rate", "rudder_angle"];
    let mut table = Table::new(&names);
    let mut k = 0usize;
    system.run(&[], |t, c| {
        // columns: heading, yaw_rate, rudder_angle, rudder_command, heading_desired, yaw_rate_desired, yaw_accel_desired
        if k.is_multiple_of(20) {
            table.push(vec![t, c[4], c[5], c[6], c[0], c[1], c[2]]);
        }
        k += 1;
    })?;
    Ok(table)
}

/// Start, stop, communication step and the number of steps between two
/// reference samples: the FMU's DefaultExperiment, and the smallest whole number
/// of steps that keeps the reference within [`MAX_ROWS`].
#[derive(Clone, Copy)]
struct Timing {
    start: f64,
    stop: f64,
    step: f64,
    steps: usize,
    every: usize,
}

impl Timing {
    fn of(md: &fmi2::import::ModelDescription) -> Result<Timing> {
        let de = md.default_experiment.unwrap_or_default();
        let (Some(start), Some(stop), Some(step)) = (de.start_time, de.stop_time, de.step_size) else {
            bail!("{}: the DefaultExperiment must give startTime, stopTime and stepSize", md.model_name);
        };
        let n = (stop - start) / step;
        ensure!(
            step > 0.0 && n >= 1.0 && (n - n.round()).abs() < 1e-9 * n,
            "{}: {start}–{stop} s is not a whole number of steps of {step} s",
            md.model_name
        );
        let steps = n.round() as usize;
        let mut every = steps.div_ceil(MAX_ROWS - 1).max(1);
        while !steps.is_multiple_of(every) {
            every += 1;
        }
        Ok(Timing { start, stop, step, steps, every })
    }

    fn at(&self, k: usize) -> f64 {
        self.start + k as f64 * self.step
    }

    fn output_interval(&self) -> f64 {
        self.step * self.every as f64
    }
}

/// Simulates one FMU alone with `inputs` applied; returns the reference table.
fn simulate(fmu_path: &Path, inputs: &Table) -> Result<Table> {
    let fmu = Fmu::open(fmu_path)?;
    let md = fmu.model_description().clone();
    let timing = Timing::of(&md)?;
    let input_vrs: Vec<u32> = inputs.names[1..].iter().map(|n| md.value_reference(n)).collect::<Result<_, _>>()?;
    let declared: Vec<&str> =
        md.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.as_str()).collect();
    ensure!(
        declared == inputs.names[1..].iter().map(String::as_str).collect::<Vec<_>>(),
        "{}: the input file must give exactly the inputs {declared:?}",
        md.model_name
    );
    // The rules recommend at most 10 reference variables; every table lists
    // its key outputs first (CourseController: δ_c and the paper's signals,
    // then law 4's monitoring outputs), so the first 10 are the ones to check.
    let outputs: Vec<&str> = md
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && matches!(v.kind, VarKind::Real { .. }))
        .map(|v| v.name.as_str())
        .take(10)
        .collect();
    let output_vrs: Vec<u32> = outputs.iter().map(|n| md.value_reference(n)).collect::<Result<_, _>>()?;

    let mut inst = fmu.instantiate(&format!("{}-cross-check", md.model_name), false)?;
    let set_inputs = |inst: &mut Instance, t: f64| -> Result<()> {
        let values: Vec<f64> = (1..inputs.names.len()).map(|c| inputs.value_at(c, t)).collect();
        inst.set_real(&input_vrs, &values).with_context(|| format!("setting the inputs at t = {t}"))?;
        Ok(())
    };
    let mut reference = Table::new(&outputs);
    let mut y = vec![0.0; output_vrs.len()];
    let mut record = |inst: &mut Instance, t: f64, table: &mut Table| -> Result<()> {
        inst.get_real(&output_vrs, &mut y)?;
        table.push(std::iter::once(t).chain(y.iter().copied()).collect());
        Ok(())
    };

    let Timing { start, stop, step, steps, every } = timing;
    inst.setup_experiment(Some(REL_TOL), start, Some(stop))?;
    inst.enter_initialization_mode()?;
    set_inputs(&mut inst, start)?;
    inst.exit_initialization_mode()?;
    record(&mut inst, start, &mut reference)?;
    for k in 0..steps {
        let t = timing.at(k);
        set_inputs(&mut inst, t)?;
        inst.do_step(t, step, true).with_context(|| format!("{}: fmi2DoStep at t = {t}", md.model_name))?;
        if (k + 1).is_multiple_of(every) {
            record(&mut inst, timing.at(k + 1), &mut reference)?;
        }
    }
    inst.terminate()?;
    let last = reference.rows.last().map_or(f64::NAN, |r| r[0]);
    ensure!(
        (last - stop).abs() < 1e-9 * stop.abs().max(1.0),
        "{}: the reference ends at {last}, not {stop}",
        md.model_name
    );
    Ok(reference)
}

/// The placeholder of the FMI 3.0 sentence in a ReadMe (empty in the FMI 2.0 tree).
const FMI3_NOTE: &str = "<!-- fmi3 -->";

/// The FMI 3.0 tree's ReadMe from the FMI 2.0 one.
fn read_me3(text: &str, version: &str) -> String {
    text.replace(
        &format!("FMI 2.0 Co-Simulation, linux64, exported by {TOOL} {version} (Rust).\n\n{FMI3_NOTE}\n"),
        &format!(
            "FMI 3.0 Co-Simulation, x86_64-linux, exported by {TOOL} {version} (Rust).\n\n\
             The FMU is the FMI 3.0 archive of the same library as the FMI 2.0 one of \
             fmus/2.0/cs/linux64/{TOOL}/{version}; it steps bit-identically, so the reference \
             below (computed through FMI 2.0) is its reference too.\n"
        ),
    )
}

fn read_me(model: &str, version: &str, about: &str, inputs: &str, reference: &Table, timing: Timing) -> String {
    let Timing { start, stop, step, .. } = timing;
    let mut s = String::new();
    let _ = writeln!(s, "# {model} — {TOOL} {version}\n");
    let _ = writeln!(s, "{about}\n");
    let _ = writeln!(s, "FMI 2.0 Co-Simulation, linux64, exported by {TOOL} {version} (Rust).\n");
    let _ = writeln!(s, "{FMI3_NOTE}\n");
    let _ = writeln!(s, "## Inputs (`{model}_in.csv`)\n\n{inputs}\n");
    let _ = writeln!(
        s,
        "## Reference (`{model}_ref.csv`)\n\n\
         Outputs {} from {start} s to {stop} s, every {} s.\n\n\
         Computed by the exporting tool itself: the FMU alone, loaded through its \
         FMI 2.0 C API, every parameter at its start value, fixed communication step \
         {step} s (`StepSize`), t_k = StartTime + k·StepSize. \
         At every t_k the inputs are the linear interpolation of `{model}_in.csv` at t_k \
         (at a repeated time stamp the value after the jump), set before `fmi2DoStep(t_k, h)` \
         (at t_0 in initialization mode) and held over the step — the FMU cannot interpolate \
         inputs. The outputs of t_(k+1) are read right after that step, before the inputs of \
         t_(k+1) are set, as fmpy's `simulate_fmu` and the FMI Compliance Checker do. All \
         break points and jumps of the input file lie on the communication grid, so an \
         importer needs no extra communication points.\n\n\
         `RelTol` is not used by the FMU (fixed-step RK4 inside the ship, sampled laws \
         elsewhere); `OutputIntervalLength` is the spacing of the reference samples.\n",
        reference.names[1..].iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "),
        timing.output_interval()
    );
    s
}

/// What the ReadMe says about a model and its input signals, and the signals.
struct Case {
    about: String,
    inputs_text: String,
    inputs: Table,
}

/// The designed inputs of each FMU; an FMU without a design (a model added
/// later) gets its inputs held at their start values, which is still a valid
/// cross-check of its free response.
fn case(model: &str, md: &fmi2::import::ModelDescription, timing: Timing) -> Result<Case> {
    let text = |about: &str, inputs: &str| (about.to_string(), inputs.to_string());
    let ((about, inputs_text), inputs) = match model {
        "NomotoShip" => (
            text(
                "First-order nonlinear Nomoto ship with rudder servo, modelling error and a yaw-disturbance \
                 pulse (Luo & Cong 2016, eq. 3–5), RK4 with a 0.01 s internal step. Start values: the paper \
                 scenario (ψ(0) = 10°, c_r = −2: open-loop unstable, 1.5 °/s disturbance at 50–51 s).",
                "`rudder_command` [rad]: 0, a ramp to 10° at 5–10 s, a step to −10° at 40 s, a ramp to 5° \
                 at 80–90 s, back to 0 at 120 s. `yaw_disturbance` [rad/s]: a step to 0.5 °/s at 100 s \
                 ramping out by 110 s (on top of the internal pulse).",
            ),
            ship_inputs(),
        ),
        "CourseController" => (
            text(
                "Course-keeping controller of Luo & Cong (2016); start value law = 1: SVM identifier with \
                 on-line tuned Lagrangian factors + L2-gain design. `rudder_command` has direct feedthrough. \
                 `StepSize` is the sample time of the law: use it as the communication step. At another \
                 step the Lagrangian factors (`alpha1`, `alpha2`, `beta1`, `beta2`, integrated once per \
                 sample) take other values; fmpy's cross-check runner, which for Co-Simulation steps at \
                 0.16 s here, puts `beta1` and `beta2` outside its epsilon band.",
                "The reference and ship motion of the paper scenario's closed loop (law 1, all three FMUs \
                 through the helmsman master), sampled every 0.2 s: `heading_desired`, \
                 `yaw_rate_desired`, `yaw_accel_desired`, `heading`, `yaw_rate`, `rudder_angle`.",
            ),
            controller_inputs()?,
        ),
        "HeadingReference" => (
            text(
                "Heading reference ψ_d, r_d, a_d. Start value mode = 1: the paper's harmonic reference \
                 (10°, 100 s), which does not use `heading_setpoint` (mode 2, the rate- and \
                 acceleration-limited setpoint filter, would need a parameter change, which a cross-check \
                 run does not make).",
                "`heading_setpoint` [rad]: 0, a step to 30° at 20 s, a step to −15° at 90 s; `speed` [m/s]: \
                 7.7 throughout (neither is used in the default mode 1).",
            ),
            reference_inputs(),
        ),
        "MarinerShip" => (
            text(
                &md.description.clone().unwrap_or_default(),
                "`rudder_command` [rad]: 0, a step to 10° at 10 s, a step to −10° at 100 s, a ramp back to 0 \
                 at 200–220 s.",
            ),
            mariner_inputs(),
        ),
        _ => {
            let inputs: Vec<(&str, f64)> = md
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .map(|v| match v.kind {
                    VarKind::Real { start, .. } => Ok((v.name.as_str(), start.unwrap_or(0.0))),
                    _ => bail!("{model}: input '{}' is not Real", v.name),
                })
                .collect::<Result<_>>()?;
            let names: Vec<&str> = inputs.iter().map(|i| i.0).collect();
            let mut table = Table::new(&names);
            for t in [timing.start, timing.stop] {
                table.push(std::iter::once(t).chain(inputs.iter().map(|i| i.1)).collect());
            }
            let about = md.description.clone().unwrap_or_default();
            ((about, "Every input held at its start value.".to_string()), table)
        }
    };
    Ok(Case { about, inputs_text, inputs })
}

fn main() -> Result<()> {
    let version = env!("CARGO_PKG_VERSION");
    let fmu_dir = helmsman::fmus::dir();
    let target = fmu_dir.parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("target"));
    if fmi2::import::PLATFORM != "linux64" {
        bail!("the FMUs are built for linux64 only, not {}", fmi2::import::PLATFORM);
    }
    let base = target.join("cross-check/fmus/2.0/cs/linux64").join(TOOL).join(version);
    let base3 = target.join("cross-check/fmus/3.0/cs/x86_64-linux").join(TOOL).join(version);
    for (model, path) in helmsman::fmus::ALL {
        ensure!(Path::new(path).is_file(), "{model}: {path} is missing (build the FMUs with `cargo build --release`)");
    }

    for (model, source) in helmsman::fmus::ALL {
        let dir = base.join(model);
        if dir.exists() {
            fs::remove_dir_all(&dir).with_context(|| format!("cannot clear {}", dir.display()))?;
        }
        fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let fmu = dir.join(format!("{model}.fmu"));
        fs::copy(source, &fmu).with_context(|| format!("cannot copy {source}"))?;
        let md = Fmu::open(&fmu)?.model_description().clone();
        let timing = Timing::of(&md)?;
        let case = case(model, &md, timing)?;

        // The reference reads the input file back, so it uses exactly what the file says.
        let inputs = if case.inputs.names.len() > 1 {
            let in_csv = dir.join(format!("{model}_in.csv"));
            case.inputs.write(&in_csv)?;
            Table::read(&in_csv)?
        } else {
            case.inputs
        };
        let reference = simulate(&fmu, &inputs).with_context(|| format!("simulating {model}"))?;
        reference.write(&dir.join(format!("{model}_ref.csv")))?;
        let Timing { start, stop, step, .. } = timing;
        let opt = format!(
            "StartTime, {start:?}\nStopTime, {stop:?}\nStepSize, {step:?}\nRelTol, {REL_TOL:?}\nOutputIntervalLength, {:?}\n",
            timing.output_interval()
        );
        fs::write(dir.join(format!("{model}_ref.opt")), opt)?;
        let text = read_me(model, version, &case.about, &case.inputs_text, &reference, timing);
        fs::write(dir.join("ReadMe.md"), text.replace(&format!("{FMI3_NOTE}\n\n"), ""))?;

        // The FMI 3.0 twin: its archive, the same inputs, options and reference.
        let dir3 = base3.join(model);
        if dir3.exists() {
            fs::remove_dir_all(&dir3).with_context(|| format!("cannot clear {}", dir3.display()))?;
        }
        fs::create_dir_all(&dir3).with_context(|| format!("cannot create {}", dir3.display()))?;
        let source3 = helmsman::fmus::path3(model).context("an FMU of the registry")?;
        ensure!(source3.is_file(), "{model}: {} is missing (`cargo build --release`)", source3.display());
        fs::copy(&source3, dir3.join(format!("{model}.fmu")))
            .with_context(|| format!("cannot copy {}", source3.display()))?;
        for f in [format!("{model}_in.csv"), format!("{model}_ref.csv"), format!("{model}_ref.opt")] {
            if dir.join(&f).is_file() {
                fs::copy(dir.join(&f), dir3.join(&f))?;
            }
        }
        fs::write(dir3.join("ReadMe.md"), read_me3(&text, version))?;
        println!(
            "{model}: {} input rows, {} reference rows × {} outputs → {}",
            inputs.rows.len(),
            reference.rows.len(),
            reference.names.len() - 1,
            dir.display()
        );
    }
    println!("FMI 3.0 twins → {}", base3.display());
    Ok(())
}
