//! Bad-input battery through the raw C ABI, for every FMU of the project.
//!
//! Every case runs in a child process (this test binary re-run with
//! `--exact child` and the case in `HELMSMAN_BATTERY_CASE`), so a crash of the
//! FMU shows as a crash (a signal), a hang as a timeout, and neither takes the
//! other cases down. Each bad call must return the right status, log a
//! message naming the problem, leave the instance as it was (every variable
//! read back equal to a twin instance that never got the bad call), and leave
//! it usable as the standard allows: restoring the FMU state saved before the
//! call continues bit-identically to the twin, and `fmi2Reset` starts over.

use std::collections::HashMap;
use std::io::Read;
#[cfg(unix)]
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use fmi2::import::{CallError, Causality, Fmu, FmuState, Instance, ScalarVariable, VarKind, Variability};
use fmi2::types::{fmi2Status, fmi2StatusKind};
use fmi2_testkit::probe::{self, ArrayCall, Callbacks, Guid, InstantiateArgs, NullCall};

const CASE_VAR: &str = "HELMSMAN_BATTERY_CASE";
const CHILD_TIMEOUT: Duration = Duration::from_secs(180);

// ------------------------------------------------------------ child processes

/// How a child process ended.
#[derive(Debug)]
enum Outcome {
    Exited(i32, String),
    Signal(i32, String),
    Timeout(String),
}

/// Runs `case` for the FMU `id` in a child process.
fn spawn_case(case: &str, id: &str, timeout: Duration) -> Outcome {
    let exe = std::env::current_exe().expect("the test binary");
    let mut child = Command::new(exe)
        .args(["--exact", "child", "--nocapture", "--test-threads=1"])
        .env(CASE_VAR, format!("{case}:{id}"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn the test binary");
    // Drain both pipes while waiting, so a chatty child never blocks on a full pipe.
    let drain = |mut r: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut s = String::new();
            let _ = r.read_to_string(&mut s);
            s
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait for the child") {
            break Some(s);
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let text = format!("{}{}", out.join().unwrap_or_default(), err.join().unwrap_or_default());
    match status {
        None => Outcome::Timeout(text),
        #[cfg(not(unix))]
        Some(s) => Outcome::Exited(s.code().unwrap_or(-1), text),
        #[cfg(unix)]
        Some(s) => match s.signal() {
            Some(sig) => Outcome::Signal(sig, text),
            None => Outcome::Exited(s.code().unwrap_or(-1), text),
        },
    }
}

/// Runs `case` for every FMU, each in its own child, and asserts each passed.
fn battery(case: &str) {
    for (id, _) in helmsman::fmus::ALL {
        let t = Instant::now();
        match spawn_case(case, id, CHILD_TIMEOUT) {
            Outcome::Exited(0, out) if out.contains(&format!("BATTERY-OK {case} {id}")) => {
                let n = out.lines().filter(|l| l.starts_with("  ")).count();
                println!("{case} {id}: passed, {n} calls checked, {:.2} s", t.elapsed().as_secs_f64());
            }
            Outcome::Exited(code, out) => panic!("{case} {id}: the child exited with {code}:\n{out}"),
            Outcome::Signal(sig, out) => panic!("{case} {id}: the child CRASHED with signal {sig}:\n{out}"),
            Outcome::Timeout(out) => panic!("{case} {id}: the child HUNG (killed after {CHILD_TIMEOUT:?}):\n{out}"),
        }
    }
}

/// The entry point of the child processes; does nothing in a normal run.
#[test]
fn child() {
    let Ok(spec) = std::env::var(CASE_VAR) else { return };
    let (case, id) = spec.split_once(':').expect("case:fmu");
    match case {
        "selftest_abort" => std::process::abort(),
        "selftest_hang" => std::thread::sleep(Duration::from_secs(600)),
        _ => {}
    }
    let cx = Ctx::new(id);
    match case {
        "null_component" => null_component(&cx),
        "foreign_component" => foreign_component(&cx),
        "null_arrays" => null_arrays(&cx),
        "null_pointers" => null_pointers(&cx),
        "unknown_value_references" => unknown_value_references(&cx),
        "wrong_types" => wrong_types(&cx),
        "non_finite_values" => non_finite_values(&cx),
        "out_of_range_values" => out_of_range_values(&cx),
        "fixed_parameters_after_initialization" => fixed_parameters_after_initialization(&cx),
        "out_of_order_calls" => out_of_order_calls(&cx),
        "step_sizes" => step_sizes(&cx),
        "communication_points" => communication_points(&cx),
        "instantiate_arguments" => instantiate_arguments(&cx),
        "serialized_states" => serialized_states(&cx),
        "bit_flips" => bit_flips(&cx),
        "forged_states" => forged_states(&cx),
        "foreign_states" => foreign_states(&cx),
        "double_free" => double_free(&cx),
        other => panic!("unknown case {other}"),
    }
    println!("BATTERY-OK {case} {id}");
}

#[test]
fn the_harness_observes_a_crash_as_a_crash() {
    match spawn_case("selftest_abort", "NomotoShip", CHILD_TIMEOUT) {
        Outcome::Signal(6, _) => {}
        other => panic!("an aborting child should show SIGABRT, got {other:?}"),
    }
}

#[test]
fn the_harness_observes_a_hang_as_a_timeout() {
    let t = Instant::now();
    match spawn_case("selftest_hang", "NomotoShip", Duration::from_secs(2)) {
        Outcome::Timeout(_) => assert!(t.elapsed() < Duration::from_secs(30)),
        other => panic!("a hanging child should time out, got {other:?}"),
    }
}

macro_rules! cases {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                battery(stringify!($name));
            }
        )*
    };
}

/// One test per case, each running it for every FMU in child processes.
mod case {
    use super::battery;
    cases!(
        null_component,
        foreign_component,
        null_arrays,
        null_pointers,
        unknown_value_references,
        wrong_types,
        non_finite_values,
        out_of_range_values,
        fixed_parameters_after_initialization,
        out_of_order_calls,
        step_sizes,
        communication_points,
        instantiate_arguments,
        serialized_states,
        bit_flips,
        forged_states,
        foreign_states,
        double_free,
    );
}

// ------------------------------------------------------------ the checks

/// Lifecycle states a master can put an instance into.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Ph {
    Instantiated,
    Init,
    Stepping,
    Terminated,
    Error,
}

const PHASES: [Ph; 5] = [Ph::Instantiated, Ph::Init, Ph::Stepping, Ph::Terminated, Ph::Error];
const READABLE: &[Ph] = &[Ph::Init, Ph::Stepping, Ph::Terminated, Ph::Error];
const WRITABLE: &[Ph] = &[Ph::Instantiated, Ph::Init, Ph::Stepping];

impl Ph {
    /// The name the FMU uses in its messages.
    fn name(self) -> &'static str {
        match self {
            Ph::Instantiated => "instantiated",
            Ph::Init => "initialization mode",
            Ph::Stepping => "step complete",
            Ph::Terminated => "terminated",
            Ph::Error => "error",
        }
    }
}

const OK: i32 = 0;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;
const FATAL: i32 = 4;

/// The raw status of a call made through the safe wrappers.
fn st<T>(r: Result<T, CallError>) -> i32 {
    match r {
        Ok(_) => OK,
        Err(e) => {
            assert!(!e.refused, "the importer refused to make the call itself: {e}");
            e.status as i32
        }
    }
}

/// One FMU under test, with the twin values and continuations of each phase.
struct Ctx {
    id: &'static str,
    fmu: Fmu,
    vars: Vec<ScalarVariable>,
    time_vr: u32,
    inputs: Vec<u32>,
    output: u32,
    /// The instance time in the stepping phase of [`Ctx::reach`].
    t_step: f64,
    twin: HashMap<Ph, Vec<u64>>,
    after: HashMap<Ph, Vec<u64>>,
}

impl Ctx {
    fn new(id: &str) -> Ctx {
        let (id, path) = helmsman::fmus::ALL.iter().find(|(i, _)| *i == id).copied().expect("a project FMU");
        let fmu = Fmu::open(path).unwrap_or_else(|e| panic!("{id}: {e}"));
        let vars = fmu.model_description().variables.clone();
        let time_vr = vars.iter().find(|v| v.causality == Causality::Independent).expect("time").value_reference;
        let is_real = |v: &&ScalarVariable| matches!(v.kind, VarKind::Real { .. });
        let inputs = vars.iter().filter(is_real).filter(|v| v.causality == Causality::Input).map(|v| v.value_reference);
        let inputs: Vec<u32> = inputs.collect();
        let output = vars.iter().filter(is_real).find(|v| v.causality == Causality::Output).expect("an output");
        let output = output.value_reference;
        let mut cx =
            Ctx { id, fmu, vars, time_vr, inputs, output, t_step: 0.0, twin: HashMap::new(), after: HashMap::new() };
        let mut i = cx.reach(Ph::Stepping);
        cx.t_step = cx.now(&mut i);
        for ph in PHASES {
            let mut t = cx.reach(ph);
            if ph == Ph::Instantiated {
                // Not readable yet: initialization mode holds the same values.
                t.enter_initialization_mode().unwrap();
            }
            let v = cx.read_all(&mut t);
            cx.twin.insert(ph, v);
            let mut t = cx.reach(ph);
            let a = cx.continue_run(&mut t, ph);
            cx.after.insert(ph, a);
        }
        cx
    }

    fn instance(&self) -> Instance {
        self.fmu.instantiate("battery", false).unwrap()
    }

    /// Sets every Real input to a value depending on `k`, so runs are not trivial.
    fn drive(&self, i: &mut Instance, k: usize) {
        for (n, vr) in self.inputs.iter().enumerate() {
            i.set_real(&[*vr], &[0.001 * (k as f64 + 1.0) * (n as f64 + 1.0)]).unwrap();
        }
    }

    fn now(&self, i: &mut Instance) -> f64 {
        let mut t = [0.0];
        i.get_real(&[self.time_vr], &mut t).unwrap();
        t[0]
    }

    /// A fresh instance brought into `ph` by correct calls.
    fn reach(&self, ph: Ph) -> Instance {
        let mut i = self.instance();
        if ph == Ph::Instantiated {
            return i;
        }
        i.setup_experiment(None, 0.0, Some(150.0)).unwrap();
        i.enter_initialization_mode().unwrap();
        if ph == Ph::Init {
            return i;
        }
        i.exit_initialization_mode().unwrap();
        for k in 0..10 {
            self.drive(&mut i, k);
            i.do_step(k as f64 * 0.01, 0.01, true).unwrap();
        }
        match ph {
            Ph::Terminated => {
                i.terminate().unwrap();
            }
            Ph::Error => {
                i.do_step(1.0, 0.01, true).unwrap_err();
            }
            _ => {}
        }
        i.take_messages();
        i
    }

    /// Every variable read with its own type, as bits.
    fn read_all(&self, i: &mut Instance) -> Vec<u64> {
        let mut out = Vec::new();
        for v in &self.vars {
            let vr = [v.value_reference];
            match v.kind {
                VarKind::Real { .. } => {
                    let mut x = [0.0];
                    i.get_real(&vr, &mut x).unwrap_or_else(|e| panic!("{}: reading {}: {e}", self.id, v.name));
                    out.push(x[0].to_bits());
                }
                VarKind::Integer { .. } | VarKind::Enumeration { .. } => {
                    let mut x = [0];
                    i.get_integer(&vr, &mut x).unwrap_or_else(|e| panic!("{}: reading {}: {e}", self.id, v.name));
                    out.push(x[0] as u64);
                }
                VarKind::Boolean { .. } => {
                    let mut x = [false];
                    i.get_boolean(&vr, &mut x).unwrap_or_else(|e| panic!("{}: reading {}: {e}", self.id, v.name));
                    out.push(x[0] as u64);
                }
                VarKind::String { .. } => {}
            }
        }
        out
    }

    /// From `ph`, on to stepping and 10 more steps (after a reset for
    /// terminated and error), recording every variable after each step.
    fn continue_run(&self, i: &mut Instance, ph: Ph) -> Vec<u64> {
        let mut rec = Vec::new();
        if matches!(ph, Ph::Terminated | Ph::Error) {
            rec.extend(self.read_all(i));
            i.reset().unwrap();
        }
        if matches!(ph, Ph::Instantiated | Ph::Terminated | Ph::Error) {
            i.setup_experiment(None, 0.0, Some(150.0)).unwrap();
            i.enter_initialization_mode().unwrap();
        }
        if ph != Ph::Stepping {
            i.exit_initialization_mode().unwrap();
        }
        let t0 = self.now(i);
        for k in 0..10 {
            self.drive(i, 100 + k);
            i.do_step(t0 + k as f64 * 0.01, 0.01, true).unwrap();
            rec.extend(self.read_all(i));
        }
        i.take_messages();
        rec
    }

    /// The heart of the battery: `bad` on an instance in `ph` must return
    /// `want`; a refusal (fmi2Error) or discard must log a message containing
    /// `needle`; the instance must hold the values of the twin that never got
    /// the call; and it must go on as the twin does, after restoring the state
    /// saved before the call (for a refusal) or directly (otherwise), and
    /// after fmi2Reset.
    fn expect(&self, ph: Ph, what: &str, want: i32, needle: &str, bad: impl FnOnce(&mut Instance, &FmuState) -> i32) {
        let ctx = format!("{} in state '{}': {what}", self.id, ph.name());
        let mut v = self.reach(ph);
        let saved = v.get_fmu_state().unwrap();
        v.take_messages();
        let got = bad(&mut v, &saved);
        let msgs = v.take_messages();
        let texts: Vec<&str> = msgs.iter().map(|m| m.message.as_str()).collect();
        assert_eq!(got, want, "{ctx}: status {got}, expected {want}; logged {texts:?}");
        if want >= DISCARD {
            assert!(
                texts.iter().any(|m| m.contains(needle)),
                "{ctx}: the logged messages should mention {needle:?}, got {texts:?}"
            );
        }
        if want == ERROR {
            assert!(msgs.iter().any(|m| m.status == fmi2Status::fmi2Error), "{ctx}: no message of status Error");
            assert_eq!(self.read_all(&mut v), self.twin[&ph], "{ctx}: the refused call changed the instance");
            v.set_fmu_state(&saved).unwrap_or_else(|e| panic!("{ctx}: restoring the saved state failed: {e}"));
        } else if ph != Ph::Instantiated {
            assert_eq!(self.read_all(&mut v), self.twin[&ph], "{ctx}: the call changed the instance");
        }
        assert_eq!(self.continue_run(&mut v, ph), self.after[&ph], "{ctx}: the instance does not go on as its twin");
        v.reset().unwrap_or_else(|e| panic!("{ctx}: fmi2Reset failed: {e}"));
        self.continue_run(&mut v, Ph::Instantiated);
        println!("  {ctx}: {got} {}", texts.last().unwrap_or(&""));
    }

    /// A value reference that is of `kind` in this FMU, if one is.
    fn vr_of(&self, kind: &str) -> Option<u32> {
        self.vars.iter().find(|v| type_name(&v.kind) == kind).map(|v| v.value_reference)
    }

    /// The other FMUs of the project.
    fn others(&self) -> Vec<Fmu> {
        helmsman::fmus::ALL.iter().filter(|(i, _)| *i != self.id).map(|(_, p)| Fmu::open(p).unwrap()).collect()
    }
}

/// The FMI base type of a variable, as the FMU names it in messages.
fn type_name(k: &VarKind) -> &'static str {
    match k {
        VarKind::Real { .. } => "Real",
        VarKind::Integer { .. } | VarKind::Enumeration { .. } => "Integer",
        VarKind::Boolean { .. } => "Boolean",
        VarKind::String { .. } => "String",
    }
}

/// Calls get (`set` false) or set of type `kind` for `vrs`, values from `x`.
fn get_or_set(i: &mut Instance, kind: &str, set: bool, vrs: &[u32], x: f64) -> i32 {
    let n = vrs.len();
    match (kind, set) {
        ("Real", false) => st(i.get_real(vrs, &mut vec![0.0; n])),
        ("Real", true) => st(i.set_real(vrs, &vec![x; n])),
        ("Integer", false) => st(i.get_integer(vrs, &mut vec![0; n])),
        ("Integer", true) => st(i.set_integer(vrs, &vec![x as i32; n])),
        ("Boolean", false) => st(i.get_boolean(vrs, &mut vec![false; n])),
        ("Boolean", true) => st(i.set_boolean(vrs, &vec![x != 0.0; n])),
        (_, false) => st(i.get_string(vrs)),
        (_, true) => st(i.set_string(vrs, &vec!["x"; n])),
    }
}

const TYPES: [&str; 4] = ["Real", "Integer", "Boolean", "String"];

// ------------------------------------------------------------ the cases

/// Every function with a NULL component returns fmi2Error (nothing to log to);
/// a live instance next to it is untouched.
fn null_component(cx: &Ctx) {
    let mut live = cx.reach(Ph::Stepping);
    let before = cx.read_all(&mut live);
    for (function, status) in probe::null_component(&cx.fmu) {
        let want = if function == "fmi2FreeInstance" { 0 } else { ERROR };
        assert_eq!(status, want, "{}: {function}(NULL) returned {status}", cx.id);
        println!("  {function}(NULL): {status}");
    }
    assert_eq!(cx.read_all(&mut live), before, "{}: a NULL-component call changed a live instance", cx.id);
    assert_eq!(cx.continue_run(&mut live, Ph::Stepping), cx.after[&Ph::Stepping]);
}

/// Every function given the component of another FMU returns fmi2Error and
/// leaves that instance alone (fmi2FreeInstance does not free it).
fn foreign_component(cx: &Ctx) {
    for other in cx.others() {
        let mut o = other.instantiate("other", false).unwrap();
        o.setup_experiment(None, 0.0, None).unwrap();
        o.enter_initialization_mode().unwrap();
        o.exit_initialization_mode().unwrap();
        o.do_step(0.0, 0.01, true).unwrap();
        let state = o.get_fmu_state().unwrap();
        let before = o.serialize_fmu_state(&state).unwrap();
        for (function, status) in probe::foreign_component(&cx.fmu, &o) {
            let want = if function == "fmi2FreeInstance" { 0 } else { ERROR };
            assert_eq!(status, want, "{}: {function}(a {} component) returned {status}", cx.id, other.path().display());
            println!("  {function}(foreign): {status}");
        }
        let now = o.get_fmu_state().unwrap();
        assert_eq!(o.serialize_fmu_state(&now).unwrap()[..], before[..], "{}: the foreign instance changed", cx.id);
        o.do_step(0.01, 0.01, true).unwrap();
    }
}

/// NULL value-reference or value arrays with n > 0 are refused; n = 0 with
/// NULL arrays is allowed and changes nothing.
fn null_arrays(cx: &Ctx) {
    let calls = [
        (ArrayCall::GetReal, "Real", false),
        (ArrayCall::SetReal, "Real", true),
        (ArrayCall::GetInteger, "Integer", false),
        (ArrayCall::SetInteger, "Integer", true),
        (ArrayCall::GetBoolean, "Boolean", false),
        (ArrayCall::SetBoolean, "Boolean", true),
    ];
    for (call, kind, set) in calls {
        let phases = if set { WRITABLE } else { READABLE };
        // A value reference the call could legitimately take, if there is one.
        let vr = if set && kind == "Real" { cx.inputs.first().copied() } else { cx.vr_of(kind) }.unwrap_or(0);
        for &ph in phases {
            for (null_refs, null_values) in [(true, false), (false, true), (true, true)] {
                let what = format!("{call:?} n=2 refs {} values {}", nul(null_refs), nul(null_values));
                cx.expect(ph, &what, ERROR, "is NULL", |i, _| {
                    probe::null_arrays(i, call, 2, vr, null_refs, null_values)
                });
            }
            cx.expect(ph, &format!("{call:?} n=0 NULL arrays"), OK, "", |i, _| {
                probe::null_arrays(i, call, 0, vr, true, true)
            });
        }
    }
}

fn nul(b: bool) -> &'static str {
    if b { "NULL" } else { "valid" }
}

/// Every other pointer argument NULL: categories, strings, status values,
/// state pointers, sizes, buffers.
fn null_pointers(cx: &Ctx) {
    for call in NullCall::ALL {
        let needle = match call {
            NullCall::SetStringEntry => "String",
            NullCall::SetFmuState | NullCall::StateSizeOfNull => "not created by this instance",
            NullCall::SerializeBuffer => "buffer",
            _ => "NULL",
        };
        cx.expect(Ph::Stepping, &format!("{call:?}"), ERROR, needle, |i, s| probe::null_pointer(i, call, s));
    }
}

/// Unknown value references, alone and in a batch with a valid one (nothing
/// of the batch is applied).
fn unknown_value_references(cx: &Ctx) {
    let unknown = |vr: u32| !cx.vars.iter().any(|v| v.value_reference == vr);
    for kind in TYPES {
        for bad in [9999u32, 1 << 20, u32::MAX] {
            if !unknown(bad) {
                continue;
            }
            for (ph, set) in [(Ph::Stepping, false), (Ph::Init, true), (Ph::Stepping, true)] {
                let what = format!("{}{kind}([{bad}])", if set { "set" } else { "get" });
                cx.expect(ph, &what, ERROR, &format!("unknown {kind} value reference {bad}"), |i, _| {
                    get_or_set(i, kind, set, &[bad], 0.5)
                });
            }
        }
    }
    if let Some(&input) = cx.inputs.first() {
        cx.expect(Ph::Stepping, "setReal([input, 9999])", ERROR, "unknown", |i, _| {
            st(i.set_real(&[input, 9999], &[0.75, 0.5]))
        });
        cx.expect(Ph::Stepping, "getReal([output, 9999])", ERROR, "unknown", |i, _| {
            st(i.get_real(&[cx.output, 9999], &mut [0.0, 0.0]))
        });
    }
}

/// Every variable got and set with every other type its value reference does
/// not have.
fn wrong_types(cx: &Ctx) {
    for v in &cx.vars {
        for kind in TYPES {
            let taken = cx.vars.iter().any(|w| w.value_reference == v.value_reference && type_name(&w.kind) == kind);
            if taken {
                continue;
            }
            let needle = format!("not a {kind} variable");
            for (ph, set) in [(Ph::Stepping, false), (Ph::Init, true)] {
                let what = format!("{}{kind}('{}')", if set { "set" } else { "get" }, v.name);
                cx.expect(ph, &what, ERROR, &needle, |i, _| get_or_set(i, kind, set, &[v.value_reference], 1.0));
            }
        }
    }
}

/// NaN and ±∞ for every Real input and parameter (alone, and after a valid
/// value in the same batch), in every phase where it is settable; and as the
/// times of fmi2SetupExperiment.
fn non_finite_values(cx: &Ctx) {
    for v in &cx.vars {
        if !matches!(v.kind, VarKind::Real { .. }) {
            continue;
        }
        let phases: &[Ph] = match (v.causality, v.variability) {
            (Causality::Input, _) | (Causality::Parameter, Variability::Tunable) => WRITABLE,
            (Causality::Parameter, _) => &[Ph::Instantiated, Ph::Init],
            _ => &[],
        };
        for &ph in phases {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let vr = v.value_reference;
                cx.expect(ph, &format!("set '{}' = {bad}", v.name), ERROR, "finite", |i, _| {
                    st(i.set_real(&[vr], &[bad]))
                });
                if let Some(&input) = cx.inputs.iter().find(|&&x| x != vr) {
                    cx.expect(ph, &format!("set [input, '{}'] = [0.3, {bad}]", v.name), ERROR, "finite", |i, _| {
                        st(i.set_real(&[input, vr], &[0.3, bad]))
                    });
                }
            }
        }
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        cx.expect(Ph::Instantiated, &format!("setupExperiment(start = {bad})"), ERROR, "startTime", |i, _| {
            st(i.setup_experiment(None, bad, None))
        });
        cx.expect(Ph::Instantiated, &format!("setupExperiment(stop = {bad})"), ERROR, "stopTime", |i, _| {
            st(i.setup_experiment(None, 0.0, Some(bad)))
        });
    }
    cx.expect(Ph::Instantiated, "setupExperiment(start 10, stop 5)", ERROR, "stopTime", |i, _| {
        st(i.setup_experiment(None, 10.0, Some(5.0)))
    });
}

/// Values outside a variable's declared min/max, for every bounded parameter
/// and input, before initialization.
fn out_of_range_values(cx: &Ctx) {
    let mut n = 0;
    for v in &cx.vars {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let vr = v.value_reference;
        match v.kind {
            VarKind::Real { min, max, .. } => {
                for bad in [min.map(|lo| lo - 1.0 - lo.abs()), max.map(|hi| hi + 1.0 + hi.abs())].into_iter().flatten()
                {
                    cx.expect(Ph::Init, &format!("set '{}' = {bad}", v.name), ERROR, "outside its range", |i, _| {
                        st(i.set_real(&[vr], &[bad]))
                    });
                    n += 1;
                }
            }
            VarKind::Integer { min, max, .. } if min.is_some() || max.is_some() => {
                let lo = min.and_then(|m| m.checked_sub(1));
                let hi = max.and_then(|m| m.checked_add(1));
                for bad in [lo, hi, Some(i32::MIN), Some(i32::MAX)].into_iter().flatten() {
                    if min.is_some_and(|m| bad >= m) && max.is_some_and(|m| bad <= m) {
                        continue;
                    }
                    cx.expect(Ph::Init, &format!("set '{}' = {bad}", v.name), ERROR, &v.name, |i, _| {
                        st(i.set_integer(&[vr], &[bad]))
                    });
                    n += 1;
                }
            }
            _ => {}
        }
    }
    println!("  {n} out-of-range values refused");
}

/// Every fixed parameter, set after initialization (to its current value,
/// even), is refused; in the terminated state no variable can be set.
fn fixed_parameters_after_initialization(cx: &Ctx) {
    let mut n = 0;
    for v in &cx.vars {
        if v.causality != Causality::Parameter || v.variability != Variability::Fixed {
            continue;
        }
        let vr = v.value_reference;
        let kind = type_name(&v.kind);
        let start = match v.kind {
            VarKind::Real { start, .. } => start.unwrap_or(0.0),
            VarKind::Integer { start, .. } | VarKind::Enumeration { start, .. } => start.unwrap_or(0) as f64,
            VarKind::Boolean { start } => start.unwrap_or(false) as i32 as f64,
            VarKind::String { .. } => 0.0,
        };
        cx.expect(Ph::Stepping, &format!("set fixed '{}' = {start}", v.name), ERROR, "fixed parameter", |i, _| {
            get_or_set(i, kind, true, &[vr], start)
        });
        cx.expect(
            Ph::Terminated,
            &format!("set fixed '{}'", v.name),
            ERROR,
            "not allowed in state 'terminated'",
            |i, _| get_or_set(i, kind, true, &[vr], start),
        );
        n += 1;
    }
    assert!(n > 0, "{}: no fixed parameter", cx.id);
}

/// A call of the standard's table with correct arguments.
type Call = fn(&Ctx, &mut Instance, &FmuState) -> i32;

/// Every function of FMI 2.0 Co-Simulation with the phases where the standard
/// (§4.2.4) allows it, written out here independently of the FMU.
fn calls() -> Vec<(&'static str, &'static [Ph], Call)> {
    use Ph::*;
    fn c(name: &'static str, phases: &'static [Ph], f: Call) -> (&'static str, &'static [Ph], Call) {
        (name, phases, f)
    }
    const ALL: &[Ph] = &[Instantiated, Init, Stepping, Terminated, Error];
    const STEPPED: &[Ph] = &[Stepping, Terminated, Error];
    const STATUS: &[Ph] = &[Stepping, Terminated];
    vec![
        c("fmi2SetDebugLogging", ALL, |_, i, _| st(i.set_debug_logging(true, &[]))),
        c("fmi2SetupExperiment", &[Instantiated], |_, i, _| st(i.setup_experiment(None, 0.0, None))),
        c("fmi2EnterInitializationMode", &[Instantiated], |_, i, _| st(i.enter_initialization_mode())),
        c("fmi2ExitInitializationMode", &[Init], |_, i, _| st(i.exit_initialization_mode())),
        c("fmi2Terminate", &[Stepping], |_, i, _| st(i.terminate())),
        c("fmi2Reset", ALL, |_, i, _| st(i.reset())),
        c("fmi2GetReal", READABLE, |cx, i, _| st(i.get_real(&[cx.output], &mut [0.0]))),
        c("fmi2GetInteger", READABLE, |_, i, _| st(i.get_integer(&[], &mut []))),
        c("fmi2GetBoolean", READABLE, |_, i, _| st(i.get_boolean(&[], &mut []))),
        c("fmi2GetString", READABLE, |_, i, _| st(i.get_string(&[]))),
        c("fmi2SetReal", WRITABLE, |cx, i, _| match cx.inputs.first() {
            Some(&vr) => st(i.set_real(&[vr], &[0.2])),
            None => st(i.set_real(&[], &[])),
        }),
        c("fmi2SetInteger", WRITABLE, |_, i, _| st(i.set_integer(&[], &[]))),
        c("fmi2SetBoolean", WRITABLE, |_, i, _| st(i.set_boolean(&[], &[]))),
        c("fmi2SetString", WRITABLE, |_, i, _| st(i.set_string(&[], &[]))),
        c("fmi2GetFMUstate", ALL, |_, i, _| st(i.get_fmu_state())),
        c("fmi2SetFMUstate", ALL, |_, i, s| st(i.set_fmu_state(s))),
        c("fmi2FreeFMUstate", ALL, |_, i, _| {
            let s = i.get_fmu_state().unwrap();
            st(i.free_fmu_state(s))
        }),
        c("fmi2SerializeFMUstate", ALL, |_, i, s| st(i.serialize_fmu_state(s))),
        c("fmi2DeSerializeFMUstate", ALL, |_, i, s| {
            let bytes = i.serialize_fmu_state(s).unwrap();
            st(i.deserialize_fmu_state(&bytes))
        }),
        c("fmi2GetDirectionalDerivative", READABLE, |_, i, _| st(i.get_directional_derivative(&[], &[], &[], &mut []))),
        c("fmi2SetRealInputDerivatives", WRITABLE, |_, i, _| st(i.set_real_input_derivatives(&[], &[], &[]))),
        c("fmi2GetRealOutputDerivatives", STEPPED, |_, i, _| st(i.get_real_output_derivatives(&[], &[], &mut []))),
        c("fmi2DoStep", &[Stepping], |cx, i, _| st(i.do_step(cx.t_step, 0.01, true))),
        c("fmi2CancelStep", &[], |_, i, _| st(i.cancel_step())),
        c("fmi2GetStatus", STATUS, |_, i, _| st(i.get_status(fmi2StatusKind::fmi2DoStepStatus))),
        c("fmi2GetRealStatus", STATUS, |_, i, _| st(i.get_real_status(fmi2StatusKind::fmi2LastSuccessfulTime))),
        c("fmi2GetIntegerStatus", STATUS, |_, i, _| st(i.get_integer_status(fmi2StatusKind::fmi2DoStepStatus))),
        c("fmi2GetBooleanStatus", STATUS, |_, i, _| st(i.get_boolean_status(fmi2StatusKind::fmi2Terminated))),
        c("fmi2GetStringStatus", STATUS, |_, i, _| st(i.get_string_status(fmi2StatusKind::fmi2PendingStatus))),
    ]
}

/// Every function in every phase: where the standard forbids it, fmi2Error
/// with "not allowed in state '...'" and nothing changed (doStep before
/// initialization, exit without enter, anything after terminate or after an
/// error, ...); where it allows it, no such refusal.
fn out_of_order_calls(cx: &Ctx) {
    let (mut refused, mut allowed) = (0, 0);
    for ph in PHASES {
        for (name, phases, call) in calls() {
            if phases.contains(&ph) {
                let mut i = cx.reach(ph);
                let s = i.get_fmu_state().unwrap();
                i.take_messages();
                let got = call(cx, &mut i, &s);
                let texts: Vec<String> = i.take_messages().into_iter().map(|m| m.message).collect();
                assert!(got != FATAL, "{} {name} in '{}': fmi2Fatal {texts:?}", cx.id, ph.name());
                assert!(
                    !texts.iter().any(|m| m.contains("not allowed")),
                    "{} {name} is allowed in '{}' by the standard, but was refused: {texts:?}",
                    cx.id,
                    ph.name()
                );
                println!("  {name} in '{}': allowed, {got}", ph.name());
                allowed += 1;
            } else {
                let needle = format!("{name} is not allowed in state '{}'", ph.name());
                let needle = if name == "fmi2SerializeFMUstate" { "not allowed".to_string() } else { needle };
                cx.expect(ph, name, ERROR, &needle, |i, s| call(cx, i, s));
                refused += 1;
            }
        }
    }
    println!("  {refused} refused and {allowed} allowed calls");
}

/// Step sizes 0, negative, NaN, ±∞ and absurdly large are refused; a tiny
/// positive one is a valid (empty) step.
fn step_sizes(cx: &Ctx) {
    let bad = [0.0, -0.0, -0.01, -1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for h in bad {
        cx.expect(Ph::Stepping, &format!("doStep(h = {h})"), ERROR, "communicationStepSize", |i, _| {
            let t = cx.now(i);
            st(i.do_step(t, h, true))
        });
    }
    for h in [1e7, 1e12, 1e300, f64::MAX] {
        cx.expect(Ph::Stepping, &format!("doStep(h = {h:e})"), ERROR, "fmi2DoStep", |i, _| {
            let t = cx.now(i);
            st(i.do_step(t, h, true))
        });
    }
    // A tiny positive step is valid: it is taken, or refused with a reason
    // (a controller cannot differentiate over 1e-300 s); never a crash.
    for h in [5e-324, 1e-300, 1e-12] {
        let mut i = cx.reach(Ph::Stepping);
        let t = cx.now(&mut i);
        match i.do_step(t, h, true) {
            Ok(_) => {
                let t = cx.now(&mut i);
                i.do_step(t, 0.01, true).unwrap();
                println!("  doStep(h = {h:e}): accepted, continues");
            }
            Err(e) => {
                assert_eq!(e.status, fmi2Status::fmi2Error, "{}: doStep(h = {h:e}): {e}", cx.id);
                assert!(!e.messages.is_empty(), "{}: doStep(h = {h:e}) refused without a message", cx.id);
                i.reset().unwrap();
                println!("  doStep(h = {h:e}): refused, {}", e.messages.last().unwrap());
            }
        }
    }
}

/// A communication point that is not the instance time is refused; round-off
/// (1e-13 s) is not a mismatch.
fn communication_points(cx: &Ctx) {
    type Shift = fn(f64) -> f64;
    let offsets: [(&str, Shift); 8] = [
        ("t + 0.5", |t| t + 0.5),
        ("0", |_| 0.0),
        ("-t", |t| -t),
        ("t + 2e-9", |t| t + 2e-9),
        ("t - 2e-9", |t| t - 2e-9),
        ("t + 1e6", |t| t + 1e6),
        ("t - 1e300", |t| t - 1e300),
        ("t + 0.01", |t| t + 0.01),
    ];
    for (what, f) in offsets {
        cx.expect(Ph::Stepping, &format!("doStep(t = {what})"), ERROR, "is not the instance time", |i, _| {
            let t = cx.now(i);
            st(i.do_step(f(t), 0.01, true))
        });
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        cx.expect(Ph::Stepping, &format!("doStep(t = {bad})"), ERROR, "not finite", |i, _| {
            st(i.do_step(bad, 0.01, true))
        });
    }
    for off in [1e-13, -1e-13, 5e-10] {
        let mut i = cx.reach(Ph::Stepping);
        let t = cx.now(&mut i);
        i.do_step(t + off, 0.01, true).unwrap_or_else(|e| panic!("{}: doStep(t {off:+e}): {e}", cx.id));
        println!("  doStep(t {off:+e}): accepted");
    }
}

/// fmi2Instantiate with a wrong, empty or NULL GUID, a NULL name, NULL
/// callbacks, Model Exchange or an unknown type is refused (with a message
/// where a logger was given); odd resource locations only warn.
fn instantiate_arguments(cx: &Ctx) {
    let guid = cx.fmu.model_description().guid.clone();
    let mut flipped = guid.clone().into_bytes();
    flipped[5] = if flipped[5] == b'0' { b'1' } else { b'0' };
    let flipped = String::from_utf8(flipped).unwrap();
    let refused: Vec<(&str, InstantiateArgs, &str)> = vec![
        (
            "wrong GUID",
            InstantiateArgs { guid: Guid::Given("{00000000-0000-0000-0000-000000000000}"), ..Default::default() },
            "does not match",
        ),
        (
            "GUID off by one character",
            InstantiateArgs { guid: Guid::Given(&flipped), ..Default::default() },
            "does not match",
        ),
        ("empty GUID", InstantiateArgs { guid: Guid::Given(""), ..Default::default() }, "does not match"),
        ("NULL GUID", InstantiateArgs { guid: Guid::Null, ..Default::default() }, "fmuGUID is NULL"),
        ("NULL instance name", InstantiateArgs { name: None, ..Default::default() }, "instanceName is NULL"),
        ("Model Exchange", InstantiateArgs { fmu_type: 0, ..Default::default() }, "Model Exchange"),
        ("fmuType 7", InstantiateArgs { fmu_type: 7, ..Default::default() }, "unknown type"),
        ("fmuType -1", InstantiateArgs { fmu_type: -1, ..Default::default() }, "unknown type"),
        ("NULL callbacks", InstantiateArgs { callbacks: Callbacks::Null, ..Default::default() }, ""),
    ];
    for (what, args, needle) in refused {
        let o = probe::instantiate_with(&cx.fmu, &args);
        assert!(!o.created, "{}: instantiate with {what} was accepted", cx.id);
        if args.callbacks != Callbacks::Null {
            let all = o.messages.join(" | ");
            assert!(all.contains(needle), "{}: instantiate with {what}: expected {needle:?} in {all:?}", cx.id);
        }
        println!("  instantiate with {what}: refused, {:?}", o.messages.last());
        // A correct call still works afterwards.
        assert!(probe::instantiate_with(&cx.fmu, &InstantiateArgs::default()).created);
    }
    let accepted: Vec<(&str, InstantiateArgs, &str)> = vec![
        ("NULL resource location", InstantiateArgs { null_resources: true, ..Default::default() }, ""),
        ("empty instance name", InstantiateArgs { name: Some(""), ..Default::default() }, ""),
        ("no logger", InstantiateArgs { callbacks: Callbacks::NoLogger, logging_on: true, ..Default::default() }, ""),
        (
            "http resources",
            InstantiateArgs { resources: Some("http://host/r"), logging_on: true, ..Default::default() },
            "not a file: URI",
        ),
        (
            "remote file URI",
            InstantiateArgs { resources: Some("file://far/r"), logging_on: true, ..Default::default() },
            // Windows has a path for another host (UNC); elsewhere it is refused.
            if cfg!(windows) { r"\\far\r" } else { "remote host" },
        ),
        (
            "relative resources",
            InstantiateArgs { resources: Some("file:res"), logging_on: true, ..Default::default() },
            "absolute",
        ),
        (
            "bad percent-escape",
            InstantiateArgs { resources: Some("file:///r%zz"), logging_on: true, ..Default::default() },
            "percent-escape",
        ),
    ];
    for (what, args, needle) in accepted {
        let o = probe::instantiate_with(&cx.fmu, &args);
        assert!(o.created, "{}: instantiate with {what} was refused: {:?}", cx.id, o.messages);
        let all = o.messages.join(" | ");
        assert!(all.contains(needle) && !all.contains("does not work"), "{}: {what}: {all:?}", cx.id);
        println!("  instantiate with {what}: accepted, {:?}", o.messages.last());
    }
}

// ------------------------------------------------------------ serialized states

/// CRC-32 (IEEE), as the serialized format uses.
fn crc32(data: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 { (c >> 1) ^ 0xEDB8_8320 } else { c >> 1 };
        }
    }
    !c
}

/// The serialized format (README): "HLMSFMU2", format version (u16), GUID
/// length (u16), GUID, payload length (u32), payload, CRC-32 of all before.
fn frame(guid: &[u8], payload: &[u8], version: u16) -> Vec<u8> {
    let mut out = b"HLMSFMU2".to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid);
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// GUID and payload of a serialized state.
fn unframe(blob: &[u8]) -> (Vec<u8>, Vec<u8>) {
    let glen = u16::from_le_bytes([blob[10], blob[11]]) as usize;
    (blob[12..12 + glen].to_vec(), blob[16 + glen..blob.len() - 4].to_vec())
}

/// A real serialized state of `cx`'s FMU in `ph`.
fn blob(cx: &Ctx, ph: Ph) -> Vec<u8> {
    let mut i = cx.reach(ph);
    let s = i.get_fmu_state().unwrap();
    let b = i.serialize_fmu_state(&s).unwrap();
    let (g, p) = unframe(&b);
    assert_eq!(frame(&g, &p, 1), b, "the test's framing differs from the FMU's");
    b
}

/// Deserializes `bytes` into an instance in `ph` and expects a refusal.
fn refuse_blob(cx: &Ctx, ph: Ph, what: &str, bytes: &[u8], needle: &str) {
    cx.expect(ph, what, ERROR, needle, |i, _| st(i.deserialize_fmu_state(bytes)));
}

/// Round trips in every phase (a state taken before initialization with
/// parameters that are only jointly invalid included), and empty, truncated,
/// garbage and foreign blobs refused.
fn serialized_states(cx: &Ctx) {
    for ph in PHASES {
        let b = blob(cx, ph);
        let mut i = cx.instance();
        let s = i.deserialize_fmu_state(&b).unwrap_or_else(|e| panic!("{}: own {ph:?} state refused: {e}", cx.id));
        i.set_fmu_state(&s).unwrap();
        assert_eq!(i.serialize_fmu_state(&s).unwrap(), b, "{}: {ph:?} state does not round-trip", cx.id);
        assert_eq!(cx.continue_run(&mut i, ph), cx.after[&ph], "{}: restored {ph:?} state goes on differently", cx.id);
        println!("  {ph:?} state: {} bytes, round trip bit-identical", b.len());
    }
    // Each parameter at a value its setter accepts but that initialization may
    // refuse together with the others: the state is still the FMU's to restore.
    for v in &cx.vars {
        if v.causality != Causality::Parameter || !matches!(v.kind, VarKind::Real { .. }) {
            continue;
        }
        let VarKind::Real { min, max, .. } = v.kind else { continue };
        for x in [1e6, -1e6, 1e-6] {
            if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                continue;
            }
            let mut i = cx.reach(Ph::Init);
            if i.set_real(&[v.value_reference], &[x]).is_err() {
                continue;
            }
            let s = i.get_fmu_state().unwrap();
            let b = i.serialize_fmu_state(&s).unwrap();
            let mut j = cx.instance();
            let r = j.deserialize_fmu_state(&b);
            assert!(r.is_ok(), "{}: a state with '{}' = {x} before initialization is refused: {r:?}", cx.id, v.name);
            println!("  state with '{}' = {x} before initialization: round trip ok", v.name);
        }
    }
    let b = blob(cx, Ph::Stepping);
    refuse_blob(cx, Ph::Stepping, "empty state", &[], "truncated");
    for n in 1..b.len() {
        refuse_blob(cx, Ph::Stepping, &format!("state truncated to {n} bytes"), &b[..n], "serialized state");
    }
    let mut longer = b.clone();
    longer.push(0);
    refuse_blob(cx, Ph::Stepping, "state with a byte appended", &longer, "header announces");
    refuse_blob(cx, Ph::Stepping, "zeros", &[0; 64], "magic");
    refuse_blob(cx, Ph::Stepping, "0xFF x 4096", &[0xFF; 4096], "magic");
    refuse_blob(cx, Ph::Stepping, "text", b"hello, this is not an FMU state at all", "magic");
    let mut huge = b"HLMSFMU2\x01\x00\x00\x00".to_vec();
    huge.extend_from_slice(&u32::MAX.to_le_bytes());
    refuse_blob(cx, Ph::Stepping, "payload length 2^32-1", &huge, "truncated");
    let mut huge_guid = b"HLMSFMU2\x01\x00\xff\xff".to_vec();
    huge_guid.extend_from_slice(&[b'x'; 100]);
    refuse_blob(cx, Ph::Stepping, "GUID length 65535", &huge_guid, "truncated");
    for other in cx.others() {
        let mut o = other.instantiate("other", false).unwrap();
        let s = o.get_fmu_state().unwrap();
        let foreign = o.serialize_fmu_state(&s).unwrap();
        refuse_blob(cx, Ph::Stepping, &format!("state of {}", other.path().display()), &foreign, "belongs to FMU");
        refuse_blob(cx, Ph::Instantiated, "foreign state into an instantiated one", &foreign, "belongs to FMU");
    }
}

/// Every bit of every byte of real states flipped, one at a time (and every
/// byte set to 0x00 and 0xFF): each refused with a message, the instance
/// unchanged, and restoring the saved state continues.
fn bit_flips(cx: &Ctx) {
    for src in [Ph::Stepping, Ph::Instantiated] {
        let b = blob(cx, src);
        let mut v = cx.reach(Ph::Stepping);
        let saved = v.get_fmu_state().unwrap();
        let before = cx.read_all(&mut v);
        let mut n = 0;
        let mut check = |v: &mut Instance, what: &str, bytes: &[u8]| {
            let e = v.deserialize_fmu_state(bytes).map(|_| ()).expect_err(what);
            assert_eq!(e.status, fmi2Status::fmi2Error, "{}: {what}: {e}", cx.id);
            assert!(e.messages.iter().any(|m| m.contains("serialized state")), "{}: {what}: {:?}", cx.id, e.messages);
            assert_eq!(cx.read_all(v), before, "{}: {what} changed the instance", cx.id);
            v.set_fmu_state(&saved).unwrap();
            n += 1;
        };
        for pos in 0..b.len() {
            for bit in 0..8 {
                let mut f = b.clone();
                f[pos] ^= 1 << bit;
                check(&mut v, &format!("{src:?} state, bit {bit} of byte {pos} flipped"), &f);
            }
            for byte in [0x00, 0xFF] {
                if b[pos] != byte {
                    let mut f = b.clone();
                    f[pos] = byte;
                    check(&mut v, &format!("{src:?} state, byte {pos} = {byte:#04x}"), &f);
                }
            }
        }
        assert_eq!(cx.continue_run(&mut v, Ph::Stepping), cx.after[&Ph::Stepping]);
        println!("  {src:?} state of {} bytes: {n} corruptions refused, instance unchanged, continues", b.len());
    }
}

/// Blobs with a correct frame and checksum but a forged content: another
/// format version, another FMU's GUID, another FMU's payload, cut payloads,
/// and every payload byte flipped. Refused with a message, or, where the
/// forgery decodes to a state the FMU accepts, restorable, readable and
/// steppable without a crash; either way the instance goes on.
fn forged_states(cx: &Ctx) {
    let b = blob(cx, Ph::Stepping);
    let (guid, payload) = unframe(&b);
    refuse_blob(cx, Ph::Stepping, "format version 2", &frame(&guid, &payload, 2), "format 2");
    refuse_blob(cx, Ph::Stepping, "format version 0", &frame(&guid, &payload, 0), "format 0");
    for other in cx.others() {
        let mut o = other.instantiate("other", false).unwrap();
        let s = o.get_fmu_state().unwrap();
        let (og, op) = unframe(&o.serialize_fmu_state(&s).unwrap());
        refuse_blob(cx, Ph::Stepping, "own payload, other GUID", &frame(&og, &payload, 1), "belongs to FMU");
        refuse_blob(cx, Ph::Stepping, "other payload, own GUID", &frame(&guid, &op, 1), "serialized state");
    }
    for n in 0..payload.len() {
        refuse_blob(
            cx,
            Ph::Stepping,
            &format!("payload cut to {n} bytes"),
            &frame(&guid, &payload[..n], 1),
            "serialized state",
        );
    }
    let mut extra = payload.clone();
    extra.push(0);
    refuse_blob(cx, Ph::Stepping, "payload with a byte appended", &frame(&guid, &extra, 1), "serialized state");

    let mut v = cx.reach(Ph::Stepping);
    let saved = v.get_fmu_state().unwrap();
    let (mut refused, mut accepted) = (0, 0);
    for pos in 0..payload.len() {
        for bit in 0..8 {
            let mut p = payload.clone();
            p[pos] ^= 1 << bit;
            let what = format!("payload bit {bit} of byte {pos} flipped");
            v.take_messages();
            match v.deserialize_fmu_state(&frame(&guid, &p, 1)) {
                Err(e) => {
                    assert_eq!(e.status, fmi2Status::fmi2Error, "{}: {what}: {e}", cx.id);
                    assert!(!e.messages.is_empty(), "{}: {what}: refused without a message", cx.id);
                    refused += 1;
                }
                Ok(s) => {
                    // A state that decodes and validates: restoring, reading and
                    // stepping it must not crash; refusals must be explained.
                    v.set_fmu_state(&s)
                        .unwrap_or_else(|e| panic!("{}: {what}: accepted but not restorable: {e}", cx.id));
                    let mut calls: Vec<i32> = Vec::new();
                    for var in &cx.vars {
                        calls.push(get_or_set(&mut v, type_name(&var.kind), false, &[var.value_reference], 0.0));
                    }
                    let t = cx.now_lenient(&mut v);
                    calls.push(st(v.do_step(t, 0.01, true)));
                    assert!(!calls.contains(&FATAL), "{}: {what}: fmi2Fatal after restoring", cx.id);
                    accepted += 1;
                    v.free_fmu_state(s).unwrap();
                }
            }
            v.set_fmu_state(&saved).unwrap();
        }
    }
    assert_eq!(cx.continue_run(&mut v, Ph::Stepping), cx.after[&Ph::Stepping]);
    println!(
        "  {} payload bit flips with a valid checksum: {refused} refused, {accepted} accepted and safe",
        payload.len() * 8
    );
}

impl Ctx {
    /// The instance time, or 0 where it cannot be read.
    fn now_lenient(&self, i: &mut Instance) -> f64 {
        let mut t = [0.0];
        i.get_real(&[self.time_vr], &mut t).map_or(0.0, |_| t[0])
    }
}

/// State pointers of another instance (of this FMU and of the others) and a
/// freed state pointer are refused without being used; the owner's state stays
/// valid.
fn foreign_states(cx: &Ctx) {
    let mut owners: Vec<(String, Instance)> = vec![("another instance".into(), cx.reach(Ph::Stepping))];
    for other in cx.others() {
        let mut o = other.instantiate("other", false).unwrap();
        o.setup_experiment(None, 0.0, None).unwrap();
        o.enter_initialization_mode().unwrap();
        o.exit_initialization_mode().unwrap();
        owners.push((other.path().display().to_string(), o));
    }
    for (who, owner) in &mut owners {
        let theirs = owner.get_fmu_state().unwrap();
        let their_bytes = owner.serialize_fmu_state(&theirs).unwrap();
        let names = ["fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate"];
        for (k, name) in names.iter().enumerate() {
            cx.expect(
                Ph::Stepping,
                &format!("{name}(state of {who})"),
                ERROR,
                "not created by this instance",
                |i, _| probe::foreign_state_calls(i, &theirs)[k],
            );
        }
        // Asked to overwrite a state it does not own, fmi2GetFMUstate makes a new one.
        let mut i = cx.reach(Ph::Stepping);
        assert_eq!(
            probe::foreign_state_calls(&mut i, &theirs)[4],
            OK,
            "{}: fmi2GetFMUstate over a foreign state",
            cx.id
        );
        owner.set_fmu_state(&theirs).unwrap();
        assert_eq!(owner.serialize_fmu_state(&theirs).unwrap(), their_bytes, "{}: the owner's state changed", cx.id);
        println!("  states of {who}: refused, the owner's state intact");
    }
    let mut i = cx.reach(Ph::Stepping);
    let s = i.get_fmu_state().unwrap();
    let [freed, set, free] = probe::stale_state(&mut i, s);
    assert_eq!([freed, set, free], [OK, ERROR, ERROR], "{}: a freed state was not refused", cx.id);
    let msgs: Vec<String> = i.take_messages().into_iter().map(|m| m.message).collect();
    assert!(msgs.iter().filter(|m| m.contains("freed")).count() >= 2, "{}: {msgs:?}", cx.id);
    i.reset().unwrap();
    println!("  a freed state: refused twice with a message");
}

/// A second fmi2FreeInstance of a freed component (undefined behaviour in FMI
/// 2.0, made as harmless as the standard allows): no crash, a message naming
/// it, and the instance made in between (the one a plain allocator would put
/// at the freed address) is neither freed nor disturbed.
fn double_free(cx: &Ctx) {
    let seen = probe::free_twice(&cx.fmu);
    assert!(seen.survivor_works, "{}: the second free disturbed a new instance", cx.id);
    assert!(
        seen.messages.iter().any(|m| m.contains("freed already") && m.contains("undefined behaviour")),
        "{}: the second free was not logged: {:?}",
        cx.id,
        seen.messages
    );
    println!("  fmi2FreeInstance twice: refused, logged ({:?}), the new instance intact", seen.messages);
    // And a live instance keeps working after others were freed twice.
    let mut live = cx.reach(Ph::Stepping);
    let _ = probe::free_twice(&cx.fmu);
    assert_eq!(cx.continue_run(&mut live, Ph::Stepping), cx.after[&Ph::Stepping]);
}
