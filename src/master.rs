//! The co-simulation master: FMU instances loaded through the FMI 2.0 or 3.0 C ABI
//! (one system may mix them),
//! connected as a scenario says, stepped with a fixed communication step in
//! Gauss-Seidel or Jacobi coupling, with the metrics of SPEC §4.
//!
//! Everything that needs a name is resolved once in [`System::new`]; a run does
//! no lookups, hashing or allocation per step (batched `fmi2GetReal` and
//! `fmi2SetReal` per instance and dependency level).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use fmi2::import::{Causality, Exchange, ExchangeError, Fmu, VarKind};
use models::{Metrics, MetricsAccumulator, Sample};

use crate::isolate::{MemberFailure, Unit, UnitError};
use crate::scenario::{Coupling, Scenario, Simulation, Value};

/// Where the project's FMUs are looked up by model identifier: `HELMSMAN_FMU_DIR`
/// if set, else the folder the build script packaged them into.
pub fn default_fmu_dir() -> PathBuf {
    match std::env::var_os("HELMSMAN_FMU_DIR") {
        Some(d) => PathBuf::from(d),
        None => crate::fmus::dir(),
    }
}

/// Loaded FMUs shared by many systems (one unzip and dlopen per file).
#[derive(Default, Clone)]
pub struct FmuCache {
    fmu_dir: PathBuf,
    loaded: HashMap<PathBuf, Fmu>,
}

impl FmuCache {
    /// A cache resolving model identifiers in `fmu_dir`.
    pub fn new(fmu_dir: impl Into<PathBuf>) -> Self {
        FmuCache { fmu_dir: fmu_dir.into(), loaded: HashMap::new() }
    }

    /// Whether every FMU of `scenario` that is named by model identifier
    /// exists (paths are not checked).
    pub fn has_all(&self, scenario: &Scenario) -> bool {
        scenario.fmus.iter().all(|f| {
            let id = fmi3_identifier(&f.fmu);
            match id {
                Some(id) => self.fmu_dir.join("fmi3").join(format!("{id}.fmu")).is_file(),
                None if f.fmu.ends_with(".fmu") || f.fmu.contains('/') => true,
                None => self.fmu_dir.join(format!("{}.fmu", f.fmu)).is_file(),
            }
        })
    }

    /// The FMU of a scenario entry: a model identifier of `fmu_dir`
    /// (`NomotoShip`), the FMI 3.0 archive of one (`fmi3/NomotoShip`, i.e.
    /// `fmu_dir/fmi3/NomotoShip.fmu`) or a path.
    pub fn get(&mut self, spec: &str, base_dir: Option<&Path>) -> Result<Fmu> {
        let path = if let Some(id) = fmi3_identifier(spec) {
            self.fmu_dir.join("fmi3").join(format!("{id}.fmu"))
        } else if spec.ends_with(".fmu") || spec.contains('/') {
            let p = PathBuf::from(spec);
            match base_dir {
                Some(b) if p.is_relative() => b.join(p),
                _ => p,
            }
        } else {
            self.fmu_dir.join(format!("{spec}.fmu"))
        };
        if let Some(f) = self.loaded.get(&path) {
            return Ok(f.clone());
        }
        if !path.exists() {
            bail!(
                "FMU '{spec}' not found at {} (build the FMUs with `cargo build --release`, or pass --fmu-dir)",
                path.display()
            );
        }
        let fmu = Fmu::open(&path).with_context(|| format!("cannot load FMU {}", path.display()))?;
        self.loaded.insert(path, fmu.clone());
        Ok(fmu)
    }
}

/// The model identifier of an `fmi3/<ModelIdentifier>` scenario entry.
pub fn fmi3_identifier(spec: &str) -> Option<&str> {
    spec.strip_prefix("fmi3/").filter(|id| !id.is_empty() && !id.ends_with(".fmu") && !id.contains(['/', '\\']))
}

/// The error for a reference naming a variable its instance does not have.
fn unknown_variable(instance: &str, e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("instance '{instance}': {e}")
}

/// Checks that `reference` (`instance.variable`) names a variable of an FMU
/// of `scenario`, loading only model descriptions; the error names the
/// instance, its FMU and the nearest names.
pub fn check_variable(scenario: &Scenario, cache: &mut FmuCache, reference: &str) -> Result<()> {
    let (i, var) = scenario.split(reference)?;
    let fmu = cache.get(&scenario.fmus[i].fmu, scenario.base_dir.as_deref())?;
    fmu.model_description().variable(var).map_err(|e| unknown_variable(&scenario.fmus[i].name, e))?;
    Ok(())
}

/// A resolved `instance.variable`, to set a value without name lookups.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    member: usize,
    vr: u32,
    kind: Base,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Base {
    Real,
    Integer,
    Boolean,
}

/// One FMU instance of the system, with its scenario name for messages.
struct Member {
    name: String,
    instance: Unit,
}

/// A failed call, keeping its kind (refused, fatal, crash, timeout) for campaigns.
fn fail(context: String, error: UnitError) -> anyhow::Error {
    anyhow::Error::new(MemberFailure { context, error })
}

/// A failed call where the master met it: `instance 'name'`, with the time
/// for a step (cold: the hot loop only moves the boxed error).
#[cold]
#[inline(never)]
#[allow(clippy::boxed_local)] // the hot loop hands the box over unopened
fn failed(name: &str, time: Option<f64>, error: Box<UnitError>) -> anyhow::Error {
    match time {
        Some(t) => fail(format!("instance '{name}' at t = {t} s"), *error),
        None => fail(format!("instance '{name}'"), *error),
    }
}

/// How the stepping loop calls an instance; the error is boxed so that a
/// result is one register on the hot path.
trait Calls {
    fn get_real(u: &mut Unit, vr: &[u32], values: &mut [f64]) -> Result<(), Box<UnitError>>;
    fn set_real(u: &mut Unit, vr: &[u32], values: &[f64]) -> Result<(), Box<UnitError>>;
    fn do_step(u: &mut Unit, t: f64, h: f64) -> Result<(), Box<UnitError>>;
}

/// Through [`Unit`]: isolated instances, time limits.
struct ViaUnit;

impl Calls for ViaUnit {
    fn get_real(u: &mut Unit, vr: &[u32], values: &mut [f64]) -> Result<(), Box<UnitError>> {
        u.get_real(vr, values).map(|_| ()).map_err(Box::new)
    }
    fn set_real(u: &mut Unit, vr: &[u32], values: &[f64]) -> Result<(), Box<UnitError>> {
        u.set_real(vr, values).map(|_| ()).map_err(Box::new)
    }
    fn do_step(u: &mut Unit, t: f64, h: f64) -> Result<(), Box<UnitError>> {
        u.do_step(t, h, true).map(|_| ()).map_err(Box::new)
    }
}

/// One batched read of several outputs of one instance into value slots.
struct ReadBatch {
    member: usize,
    vrs: Vec<u32>,
    slots: Vec<usize>,
    buf: Vec<f64>,
    /// The first slot when `slots` is a contiguous run: the values are then
    /// read into `values` in place, without the copy through `buf`.
    start: Option<usize>,
}

impl ReadBatch {
    fn new(member: usize, vrs: Vec<u32>, slots: Vec<usize>) -> ReadBatch {
        ReadBatch { member, buf: vec![0.0; vrs.len()], vrs, start: contiguous(&slots), slots }
    }
}

/// One batched write of several inputs of one instance from value slots.
struct WriteBatch {
    member: usize,
    vrs: Vec<u32>,
    slots: Vec<usize>,
    buf: Vec<f64>,
    /// The first slot when `slots` is a contiguous run: the values are then
    /// passed from `values` in place.
    start: Option<usize>,
}

impl WriteBatch {
    fn new(member: usize, vrs: Vec<u32>, slots: Vec<usize>) -> WriteBatch {
        WriteBatch { member, buf: vec![0.0; vrs.len()], vrs, start: contiguous(&slots), slots }
    }
}

/// The first slot of `slots` when they are consecutive.
fn contiguous(slots: &[usize]) -> Option<usize> {
    slots.first().copied().filter(|&s0| slots.iter().enumerate().all(|(i, &s)| s == s0 + i))
}

/// The reads, then the writes, of one dependency level.
struct Level {
    reads: Vec<ReadBatch>,
    writes: Vec<WriteBatch>,
}

/// One transfer of the propagation, in the order it runs (the levels flattened).
enum Transfer {
    Read(ReadBatch),
    Write(WriteBatch),
}

/// Where the signals the metrics need sit in a recorded row, found once by
/// column name (the `[signals]` roles of the scenario), in the order of
/// [`SignalColumns::ROLES`].
#[derive(Clone, Copy, Debug)]
struct SignalColumns([usize; 6]);

impl SignalColumns {
    /// The recorded columns of the metrics' signals.
    const ROLES: [&'static str; 6] =
        ["heading", "yaw_rate", "rudder_angle", "rudder_command", "heading_desired", "yaw_rate_desired"];

    fn find(columns: &[String]) -> Result<SignalColumns> {
        let mut at = [0; 6];
        for (slot, name) in at.iter_mut().zip(Self::ROLES) {
            *slot = columns
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| anyhow!("no recorded column '{name}' for the metrics"))?;
        }
        Ok(SignalColumns(at))
    }

    /// The same signals in the array the row is copied from (`slots`: the
    /// row's slot in it, by column).
    fn through(&self, slots: &[usize]) -> SignalColumns {
        SignalColumns(self.0.map(|column| slots[column]))
    }

    /// The metrics' view of `row` at `time` (the other fields zero): a
    /// recorded row, or the value array through [`SignalColumns::through`].
    /// Built in registers: a sample written field by field to memory and
    /// read back by the metrics' vector loads stalled on store forwarding.
    #[inline(always)]
    fn sample(&self, time: f64, row: &[f64]) -> Sample {
        // Each field loaded on its own: an array of the six values went
        // through the stack and stalled as before (0.05× of the run).
        let c = &self.0;
        Sample {
            time,
            heading: row[c[0]],
            yaw_rate: row[c[1]],
            rudder_angle: row[c[2]],
            rudder_command: row[c[3]],
            heading_desired: row[c[4]],
            yaw_rate_desired: row[c[5]],
            ..Sample::default()
        }
    }
}

/// A co-simulation of connected FMU instances.
pub struct System {
    scenario: Scenario,
    members: Vec<Member>,
    /// The propagation: each level's reads, then its writes, level by level.
    plan: Vec<Transfer>,
    /// Reads of the recorded columns that no connection reads already.
    record: Vec<ReadBatch>,
    /// For each recorded column, its slot in `values` (a connection's slot when
    /// the propagation reads that output anyway, so it is not read twice).
    row_slots: Vec<usize>,
    /// (member, value reference) of each connection's source, by slot.
    sources: Vec<(usize, u32)>,
    values: Vec<f64>,
    columns: Vec<String>,
    signals: SignalColumns,
    parameters: Vec<(Target, Value, String)>,
    /// The order of the instances' steps (see [`step_order`]).
    step_order: Vec<usize>,
    runs: usize,
}

/// The order in which the instances step: in the reverse order of the
/// first read of their outputs at a communication point (instances never
/// read first, then in their scenario order). The steps are independent, so
/// the order changes no result; it leaves the instance whose outputs are
/// read first to step last, so that its computation overlaps with the
/// master's reads instead of with the other instances' steps. On the paper
/// scenario (controller, ship, reference instead of ship, controller,
/// reference) this made the run through the FMUs 6 % faster on the machine
/// of BENCHMARKS.md.
fn step_order(plan: &[Transfer], record: &[ReadBatch], members: usize) -> Vec<usize> {
    let reads = plan
        .iter()
        .filter_map(|t| match t {
            Transfer::Read(r) => Some(r.member),
            Transfer::Write(_) => None,
        })
        .chain(record.iter().map(|r| r.member));
    let mut first = vec![usize::MAX; members];
    for (i, m) in reads.enumerate() {
        if let Some(f) = first.get_mut(m) {
            *f = (*f).min(i);
        }
    }
    let mut order: Vec<usize> = (0..members).collect();
    // Never read (usize::MAX) first; then the latest first read first.
    order.sort_by_key(|&m| std::cmp::Reverse(first[m]));
    order
}

fn base_of(kind: &VarKind) -> Option<Base> {
    match kind {
        VarKind::Real { .. } => Some(Base::Real),
        VarKind::Integer { .. } | VarKind::Enumeration { .. } => Some(Base::Integer),
        VarKind::Boolean { .. } => Some(Base::Boolean),
        VarKind::String { .. } => None,
    }
}

/// Groups (member, vr, slot) triples into one batch per member, keeping first-seen order.
fn batches(items: &[(usize, u32, usize)]) -> Vec<(usize, Vec<u32>, Vec<usize>)> {
    let mut out: Vec<(usize, Vec<u32>, Vec<usize>)> = Vec::new();
    for &(u, vr, slot) in items {
        match out.iter_mut().find(|b| b.0 == u) {
            Some(b) => {
                b.1.push(vr);
                b.2.push(slot);
            }
            None => out.push((u, vec![vr], vec![slot])),
        }
    }
    out
}

impl System {
    /// Loads and instantiates every FMU of `scenario`, resolves connections,
    /// parameters and recorded columns (`extra_columns` are `instance.variable`
    /// references recorded after the six signals), and plans the propagation.
    pub fn new(scenario: &Scenario, cache: &mut FmuCache, extra_columns: &[String]) -> Result<System> {
        // Only a file is worth naming: the built-in scenario has no settings
        // of its own, so an error there comes from the command line's.
        let built = Self::build(scenario, cache, extra_columns);
        match &scenario.source {
            Some(p) => built.with_context(|| format!("scenario file {}", p.display())),
            None => built,
        }
    }

    fn build(scenario: &Scenario, cache: &mut FmuCache, extra_columns: &[String]) -> Result<System> {
        scenario.check()?;
        let mut members = Vec::new();
        for entry in &scenario.fmus {
            let fmu = cache.get(&entry.fmu, scenario.base_dir.as_deref())?;
            let instance = Unit::new(&fmu, &entry.name, entry.isolate, entry.timeout())
                .with_context(|| format!("cannot instantiate '{}' ({})", entry.name, entry.fmu))?;
            members.push(Member { name: entry.name.clone(), instance });
        }
        let columns: Vec<String> = scenario
            .signals
            .columns()
            .iter()
            .map(|(c, _)| c.to_string())
            .chain(extra_columns.iter().cloned())
            .collect();
        let mut sys = System {
            scenario: scenario.clone(),
            members,
            plan: Vec::new(),
            record: Vec::new(),
            row_slots: Vec::new(),
            sources: Vec::new(),
            values: Vec::new(),
            signals: SignalColumns::find(&columns)?,
            columns,
            parameters: Vec::new(),
            step_order: Vec::new(),
            runs: 0,
        };
        for (name, value) in &scenario.parameters {
            let t = sys.resolve(name).context("in [parameters]")?;
            sys.check_value(t, *value, name)?;
            sys.parameters.push((t, *value, name.clone()));
        }
        sys.plan_connections()?;
        let mut recorded: Vec<String> = scenario.signals.columns().iter().map(|(_, v)| v.to_string()).collect();
        recorded.extend(extra_columns.iter().cloned());
        let mut items = Vec::new();
        for r in &recorded {
            let t = sys.resolve(r).with_context(|| format!("recorded column '{r}'"))?;
            if t.kind != Base::Real {
                bail!("recorded column '{r}' is not a Real variable");
            }
            // A propagated output holds its final value at t_k in both couplings
            // (Gauss-Seidel reads it after everything it depends on is set;
            // Jacobi reads all outputs before setting any input).
            match sys.sources.iter().position(|s| *s == (t.member, t.vr)) {
                Some(slot) => sys.row_slots.push(slot),
                None => {
                    let slot = match items.iter().find(|(u, v, _)| (*u, *v) == (t.member, t.vr)) {
                        Some((_, _, slot)) => *slot,
                        None => {
                            items.push((t.member, t.vr, sys.values.len()));
                            sys.values.push(0.0);
                            sys.values.len() - 1
                        }
                    };
                    sys.row_slots.push(slot);
                }
            }
        }
        sys.record =
            batches(&items).into_iter().map(|(member, vrs, slots)| ReadBatch::new(member, vrs, slots)).collect();
        sys.step_order = step_order(&sys.plan, &sys.record, sys.members.len());
        Ok(sys)
    }

    /// The scenario this system runs.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Names of the recorded columns, in the order `run` passes them.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Resolves `instance.variable` to a [`Target`], with a clear error for an
    /// unknown instance or variable.
    pub fn resolve(&self, reference: &str) -> Result<Target> {
        let (member, var) = self.scenario.split(reference)?;
        let md = self.members[member].instance.model_description();
        let v = md.variable(var).map_err(|e| unknown_variable(&self.members[member].name, e))?;
        let kind =
            base_of(&v.kind).ok_or_else(|| anyhow!("'{reference}' is a String variable, which is not supported"))?;
        Ok(Target { member, vr: v.value_reference, kind })
    }

    /// `instance.variable` of a resolved target, for messages.
    pub fn name_of(&self, t: Target) -> String {
        let m = &self.members[t.member];
        let var = m
            .instance
            .model_description()
            .variables
            .iter()
            .find(|v| v.value_reference == t.vr && base_of(&v.kind) == Some(t.kind));
        match var {
            Some(v) => format!("{}.{}", m.name, v.name),
            None => format!("{}.vr{}", m.name, t.vr),
        }
    }

    fn check_value(&self, t: Target, value: Value, name: &str) -> Result<()> {
        match (t.kind, value) {
            (Base::Integer, Value::Real(x)) if x.fract() != 0.0 => bail!("'{name}' is an Integer variable, {x} is not"),
            (Base::Boolean, Value::Real(_)) => bail!("'{name}' is a Boolean variable: use true or false"),
            (Base::Boolean, Value::Int(i)) if i != 0 && i != 1 => {
                bail!("'{name}' is a Boolean variable: use true or false")
            }
            _ => Ok(()),
        }
    }

    fn apply(&mut self, t: Target, value: Value, name: &str) -> Result<()> {
        let inst = &mut self.members[t.member].instance;
        let r = match t.kind {
            Base::Real => inst.set_real(&[t.vr], &[value.as_f64()]),
            Base::Integer => inst.set_integer(&[t.vr], &[value.as_f64() as i32]),
            Base::Boolean => inst.set_boolean(&[t.vr], &[value.as_f64() != 0.0]),
        };
        r.map(|_| ()).map_err(|e| fail(format!("cannot set '{name}' = {}", value.as_f64()), e))
    }

    /// Splits the connections into dependency levels: a connection from an output
    /// that depends (ModelStructure) on an input fed by another connection comes
    /// after that connection. Jacobi coupling uses one level for all.
    fn plan_connections(&mut self) -> Result<()> {
        let conns = self.scenario.connections.clone();
        let mut ends = Vec::new();
        for c in &conns {
            let from = self.resolve(&c.from).context("in a [[connection]]")?;
            let to = self.resolve(&c.to).context("in a [[connection]]")?;
            let md_from = self.members[from.member].instance.model_description();
            let md_to = self.members[to.member].instance.model_description();
            let vf =
                md_from.variables.iter().find(|v| v.value_reference == from.vr && base_of(&v.kind) == Some(from.kind));
            let vt = md_to.variables.iter().find(|v| v.value_reference == to.vr && base_of(&v.kind) == Some(to.kind));
            if vt.is_some_and(|v| v.causality != Causality::Input) {
                bail!("connection {} → {}: '{}' is not an input", c.from, c.to, c.to);
            }
            if vf.is_some_and(|v| !matches!(v.causality, Causality::Output | Causality::Local)) {
                bail!("connection {} → {}: '{}' is not an output", c.from, c.to, c.from);
            }
            if from.kind != Base::Real || to.kind != Base::Real {
                bail!("connection {} → {}: only Real variables can be connected", c.from, c.to);
            }
            ends.push((from, to));
        }
        self.sources = ends.iter().map(|(f, _)| (f.member, f.vr)).collect();
        // Which inputs each connection's source output depends on.
        let depends = |sys: &System, from: Target, input: Target| -> bool {
            if from.member != input.member {
                return false;
            }
            let md = sys.members[from.member].instance.model_description();
            match md.outputs.iter().find(|o| o.value_reference == from.vr) {
                Some(o) => o.dependencies.as_ref().is_none_or(|d| d.iter().any(|d| d.value_reference == input.vr)),
                None => true,
            }
        };
        let n = ends.len();
        let mut level = vec![0usize; n];
        if self.scenario.simulation.coupling == Coupling::GaussSeidel {
            // Longest-path layering; more than n rounds of change means a cycle.
            for round in 0..=n {
                let mut changed = false;
                for i in 0..n {
                    for j in 0..n {
                        if depends(self, ends[i].0, ends[j].1) && level[i] < level[j] + 1 {
                            level[i] = level[j] + 1;
                            changed = true;
                        }
                    }
                }
                if !changed {
                    break;
                }
                if round == n {
                    bail!(
                        "the connections form an algebraic loop through direct feedthrough; use coupling = \"jacobi\""
                    );
                }
            }
        }
        self.values = vec![0.0; n];
        let depth = level.iter().copied().max().map_or(0, |m| m + 1);
        let mut levels = Vec::new();
        for l in 0..depth {
            let reads: Vec<(usize, u32, usize)> =
                (0..n).filter(|i| level[*i] == l).map(|i| (ends[i].0.member, ends[i].0.vr, i)).collect();
            let writes: Vec<(usize, u32, usize)> =
                (0..n).filter(|i| level[*i] == l).map(|i| (ends[i].1.member, ends[i].1.vr, i)).collect();
            levels.push(Level {
                reads: batches(&reads)
                    .into_iter()
                    .map(|(member, vrs, slots)| ReadBatch::new(member, vrs, slots))
                    .collect(),
                writes: batches(&writes)
                    .into_iter()
                    .map(|(member, vrs, slots)| WriteBatch::new(member, vrs, slots))
                    .collect(),
            });
        }
        // Renumber the slots so that each read batch fills a contiguous run
        // of `values` (every connection is read by exactly one batch).
        let mut perm = vec![0; n];
        let mut next = 0;
        for r in levels.iter().flat_map(|l: &Level| &l.reads) {
            for &slot in &r.slots {
                perm[slot] = next;
                next += 1;
            }
        }
        let mut sources = self.sources.clone();
        for (old, &new) in perm.iter().enumerate() {
            sources[new] = self.sources[old];
        }
        self.sources = sources;
        for level in levels {
            for r in level.reads {
                let slots = r.slots.iter().map(|&s| perm[s]).collect();
                self.plan.push(Transfer::Read(ReadBatch::new(r.member, r.vrs, slots)));
            }
            for w in level.writes {
                let slots = w.slots.iter().map(|&s| perm[s]).collect();
                self.plan.push(Transfer::Write(WriteBatch::new(w.member, w.vrs, slots)));
            }
        }
        Ok(())
    }

    #[inline(always)]
    fn read<C: Calls>(members: &mut [Member], values: &mut [f64], reads: &mut [ReadBatch]) -> Result<()> {
        for r in reads {
            Self::read_one::<C>(members, values, r)?;
        }
        Ok(())
    }

    #[inline(always)]
    fn read_one<C: Calls>(members: &mut [Member], values: &mut [f64], r: &mut ReadBatch) -> Result<()> {
        let u = &mut members[r.member];
        if let Some(start) = r.start {
            let run = &mut values[start..start + r.vrs.len()];
            return C::get_real(&mut u.instance, &r.vrs, run).map_err(|e| failed(&u.name, None, e));
        }
        C::get_real(&mut u.instance, &r.vrs, &mut r.buf).map_err(|e| failed(&u.name, None, e))?;
        for (slot, v) in r.slots.iter().zip(&r.buf) {
            values[*slot] = *v;
        }
        Ok(())
    }

    #[inline(always)]
    fn write_one<C: Calls>(members: &mut [Member], values: &[f64], w: &mut WriteBatch) -> Result<()> {
        let u = &mut members[w.member];
        if let Some(start) = w.start {
            let run = &values[start..start + w.vrs.len()];
            return C::set_real(&mut u.instance, &w.vrs, run).map_err(|e| failed(&u.name, None, e));
        }
        for (b, slot) in w.buf.iter_mut().zip(&w.slots) {
            *b = values[*slot];
        }
        C::set_real(&mut u.instance, &w.vrs, &w.buf).map_err(|e| failed(&u.name, None, e))
    }

    /// Passes outputs to inputs at the current communication point.
    #[inline(always)]
    fn propagate<C: Calls>(&mut self) -> Result<()> {
        for t in &mut self.plan {
            match t {
                Transfer::Read(r) => Self::read_one::<C>(&mut self.members, &mut self.values, r)?,
                Transfer::Write(w) => Self::write_one::<C>(&mut self.members, &self.values, w)?,
            }
        }
        Ok(())
    }

    /// Runs the scenario once with `overrides` applied after its parameters, and
    /// calls `on_sample(t, columns)` at every communication point (t = start …
    /// stop inclusive). The instances are reset and reused across runs.
    pub fn run(&mut self, overrides: &[(Target, Value)], on_sample: impl FnMut(f64, &[f64])) -> Result<Metrics> {
        self.run_with::<true>(overrides, on_sample)
    }

    /// [`System::run`] for the metrics alone (tuning, benchmarks): the same
    /// calls and the same bits, without copying a row of the recorded
    /// columns at every communication point.
    pub fn run_metrics(&mut self, overrides: &[(Target, Value)]) -> Result<Metrics> {
        self.run_with::<false>(overrides, |_, _| {})
    }

    /// [`System::run`]; `ROWS`: whether `on_sample` is called (with a row).
    fn run_with<const ROWS: bool>(
        &mut self,
        overrides: &[(Target, Value)],
        mut on_sample: impl FnMut(f64, &[f64]),
    ) -> Result<Metrics> {
        let sim = self.scenario.simulation.clone();
        let n = sim.steps()?;
        if self.runs > 0 {
            for u in &mut self.members {
                u.instance.reset().map_err(|e| fail(format!("instance '{}'", u.name), e))?;
            }
        }
        self.runs += 1;
        for u in &mut self.members {
            let name = &u.name;
            u.instance
                .setup_experiment(None, sim.start, Some(sim.stop))
                .map_err(|e| fail(format!("instance '{name}'"), e))?;
            u.instance.enter_initialization_mode().map_err(|e| fail(format!("instance '{name}'"), e))?;
        }
        let params = std::mem::take(&mut self.parameters);
        let applied = params.iter().try_for_each(|(t, v, name)| self.apply(*t, *v, name));
        self.parameters = params;
        applied?;
        for (t, v) in overrides {
            self.check_value(*t, *v, "override")?;
            let name = self.name_of(*t);
            self.apply(*t, *v, &name)?;
        }
        for u in &mut self.members {
            u.instance.exit_initialization_mode().map_err(|e| fail(format!("instance '{}'", u.name), e))?;
        }
        // In-process instances without a time limit are called directly;
        // the results are the same bits either way (only the dispatch differs).
        let metrics = if self.members.iter().all(|m| m.instance.is_direct()) {
            self.steps_exchanged::<ROWS>(&sim, n, &mut on_sample)?
        } else {
            self.steps::<ViaUnit, ROWS>(&sim, n, &mut on_sample)?
        };
        for u in &mut self.members {
            u.instance.terminate().map_err(|e| fail(format!("instance '{}'", u.name), e))?;
        }
        Ok(metrics)
    }

    /// [`System::steps`] for a system whose instances are all in process
    /// without a time limit: the transfers and steps are resolved once per
    /// run into an [`Exchange`], so that a communication point makes only
    /// the FMI calls themselves (the same calls in the same order, so the
    /// same bits as the general loop).
    fn steps_exchanged<const ROWS: bool>(
        &mut self,
        sim: &Simulation,
        n: usize,
        on_sample: &mut impl FnMut(f64, &[f64]),
    ) -> Result<Metrics> {
        let mut names = Vec::with_capacity(self.members.len());
        let mut instances = Vec::with_capacity(self.members.len());
        for m in &mut self.members {
            names.push(m.name.as_str());
            match m.instance.instance_mut() {
                Some(i) => instances.push(i),
                None => bail!("instance '{}' is not in process", m.name),
            }
        }
        let mut ex = Exchange::new(instances, self.values.len());
        ex.set_step_order(&self.step_order).map_err(|e| fail("the exchange".into(), UnitError::Call(e)))?;
        let batches = self.plan.iter().map(|t| match t {
            Transfer::Read(r) => (true, r.member, &r.vrs, &r.slots),
            Transfer::Write(w) => (false, w.member, &w.vrs, &w.slots),
        });
        let record = self.record.iter().map(|r| (true, r.member, &r.vrs, &r.slots));
        for (get, member, vrs, slots) in batches.chain(record) {
            let pushed = if get { ex.push_get(member, vrs, slots) } else { ex.push_set(member, vrs, slots) };
            pushed.map_err(|e| fail(format!("instance '{}'", names[member]), UnitError::Call(e)))?;
        }
        let plan = 0..self.plan.len();
        let record = plan.end..ex.len();
        let failed = |e: ExchangeError, t: Option<f64>| match names.get(e.member) {
            Some(name) => failed(name, t, Box::new(UnitError::Call(e.error))),
            None => fail("the exchange".into(), UnitError::Call(e.error)),
        };
        let jacobi = sim.coupling == Coupling::Jacobi;
        if jacobi {
            // Settle the connections at t0 as libcosim does (one sweep per FMU).
            for _ in 0..names.len() {
                ex.run(plan.clone()).map_err(|e| failed(e, None))?;
            }
        }
        let mut metrics = MetricsAccumulator::new(sim.step);
        let mut row = vec![0.0; self.columns.len()];
        // The metrics read the exchange's values, not the row copied from
        // them: loads of pairs of the row's freshly stored values stalled on
        // store forwarding (≈ 4 ns a step; the copy itself, which
        // `run_metrics` skips, ≈ 2 ns more).
        let signals = self.signals.through(&self.row_slots);
        for k in 0..=n {
            let t = sim.start + k as f64 * sim.step;
            // As in `steps`: Jacobi records what was passed on, Gauss-Seidel
            // the settled values.
            let exchanged =
                if jacobi { ex.run(record.clone()).and_then(|()| ex.run(plan.clone())) } else { ex.run(0..record.end) };
            exchanged.map_err(|e| failed(e, None))?;
            let values = ex.values();
            metrics.push(&signals.sample(t, values));
            if ROWS {
                for (r, slot) in row.iter_mut().zip(&self.row_slots) {
                    *r = values[*slot];
                }
                on_sample(t, &row);
            }
            if k == n {
                break;
            }
            ex.step(t, sim.step).map_err(|e| failed(e, Some(t)))?;
        }
        Ok(metrics.finish())
    }

    /// The communication points t = start … stop of one run, after initialization.
    fn steps<C: Calls, const ROWS: bool>(
        &mut self,
        sim: &Simulation,
        n: usize,
        on_sample: &mut impl FnMut(f64, &[f64]),
    ) -> Result<Metrics> {
        if sim.coupling == Coupling::Jacobi {
            // Settle the connections at t0 as libcosim does (one sweep per FMU),
            // so the first step already sees δ_c(t0) of the initial state.
            for _ in 0..self.members.len() {
                self.propagate::<C>()?;
            }
        }

        let mut metrics = MetricsAccumulator::new(sim.step);
        let mut row = vec![0.0; self.columns.len()];
        let signals = self.signals.through(&self.row_slots);
        for k in 0..=n {
            let t = sim.start + k as f64 * sim.step;
            // Jacobi records what was passed on (outputs before this point's
            // inputs are set); Gauss-Seidel records the settled values.
            if sim.coupling == Coupling::Jacobi {
                Self::read::<C>(&mut self.members, &mut self.values, &mut self.record)?;
                self.propagate::<C>()?;
            } else {
                self.propagate::<C>()?;
                Self::read::<C>(&mut self.members, &mut self.values, &mut self.record)?;
            }
            metrics.push(&signals.sample(t, &self.values));
            if ROWS {
                for (r, slot) in row.iter_mut().zip(&self.row_slots) {
                    *r = self.values[*slot];
                }
                on_sample(t, &row);
            }
            if k == n {
                break;
            }
            for &m in &self.step_order {
                let u = &mut self.members[m];
                if let Err(e) = C::do_step(&mut u.instance, t, sim.step) {
                    return Err(failed(&u.name, Some(t), e));
                }
            }
        }
        Ok(metrics.finish())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instances_step_in_the_reverse_order_of_their_first_read() {
        let read = |m| Transfer::Read(ReadBatch::new(m, vec![1], vec![0]));
        let write = |m| Transfer::Write(WriteBatch::new(m, vec![1], vec![0]));
        // The paper scenario: reference (2) and ship (0) read, the controller
        // (1) written, read, the ship written.
        let plan = [read(2), read(0), write(1), read(1), write(0)];
        assert_eq!(step_order(&plan, &[], 3), vec![1, 0, 2]);
        // An instance never read steps first; a recorded read counts after the plan.
        let record = [ReadBatch::new(3, vec![1], vec![0])];
        assert_eq!(step_order(&plan[..2], &record, 5), vec![1, 4, 3, 0, 2]);
    }
}
