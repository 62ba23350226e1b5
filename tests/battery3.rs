//! The bad-input battery of tests/battery.rs for the FMI 3.0 interface, through
//! the raw C API of each FMI 3.0 archive (target/fmu/fmi3/) and the dlopen
//! harness of `fmi2_testkit::fmi3`.
//!
//! Same design: every case runs in a child process (this binary re-run with
//! `--exact child`), so a crash shows as a signal and a hang as a timeout.
//! Each bad call must return the right status, log a message naming the
//! problem through the FMI 3.0 log callback, leave every variable as a twin
//! that never got the call holds it, and leave the instance usable: restoring
//! the state saved before the call continues bit-identically to the twin, and
//! `fmi3Reset` starts over.

use std::collections::HashMap;
use std::io::Read;
#[cfg(unix)]
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};
use std::ptr;
use std::time::{Duration, Instant};

use fmi2_testkit::fmi3::{Fmu3, Inst3, call_with_null_arguments, log_message};

const CASE_VAR: &str = "HELMSMAN_BATTERY3_CASE";
const CHILD_TIMEOUT: Duration = Duration::from_secs(180);

fn fmu3_path(id: &str) -> std::path::PathBuf {
    helmsman::fmus::path3(id).unwrap_or_else(|| panic!("no FMU {id}"))
}

/// How a child process ended: exit code or signal, and its output.
fn spawn_case(case: &str, id: &str) -> (Option<i32>, Option<i32>, String) {
    let exe = std::env::current_exe().expect("the test binary");
    let mut child = Command::new(exe)
        .args(["--exact", "child", "--nocapture", "--test-threads=1"])
        .env(CASE_VAR, format!("{case}:{id}"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn the test binary");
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
        if start.elapsed() > CHILD_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let text = format!("{}{}", out.join().unwrap_or_default(), err.join().unwrap_or_default());
    match status {
        None => (None, None, format!("HUNG (killed after {CHILD_TIMEOUT:?})\n{text}")),
        #[cfg(unix)]
        Some(s) if s.signal().is_some() => (None, s.signal(), text),
        Some(s) => (s.code(), None, text),
    }
}

fn battery(case: &str) {
    for (id, _) in helmsman::fmus::ALL {
        let t = Instant::now();
        match spawn_case(case, id) {
            (Some(0), _, out) if out.contains(&format!("BATTERY3-OK {case} {id}")) => {
                let n = out.lines().filter(|l| l.starts_with("  ")).count();
                println!("{case} {id}: passed, {n} calls checked, {:.2} s", t.elapsed().as_secs_f64());
            }
            (_, Some(sig), out) => panic!("{case} {id}: the child CRASHED with signal {sig}:\n{out}"),
            (code, _, out) => panic!("{case} {id}: the child failed ({code:?}):\n{out}"),
        }
    }
}

/// The entry point of the child processes; does nothing in a normal run.
#[test]
fn child() {
    let Ok(spec) = std::env::var(CASE_VAR) else { return };
    let (case, id) = spec.split_once(':').expect("case:fmu");
    // The harness's "test child ... " has no newline: start the checked lines on their own.
    println!();
    let fmu = Fmu3::open(&fmu3_path(id)).unwrap_or_else(|e| panic!("{id}: {e}"));
    let cx = Ctx::new(&fmu);
    match case {
        "null_instance" => null_instance(&cx),
        "null_arguments" => null_arguments(&cx),
        "unknown_and_mistyped_value_references" => unknown_and_mistyped_value_references(&cx),
        "value_counts" => value_counts(&cx),
        "bad_values" => bad_values(&cx),
        "out_of_order_calls" => out_of_order_calls(&cx),
        "step_arguments" => step_arguments(&cx),
        "instantiate_arguments" => instantiate_arguments(&cx),
        "serialized_states" => serialized_states(&cx),
        "version_mixing" => version_mixing(&cx),
        "double_free" => double_free(&cx),
        "variable_dependencies" => variable_dependencies(&cx),
        other => panic!("unknown case {other}"),
    }
    println!("BATTERY3-OK {case} {id}");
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
        null_instance,
        null_arguments,
        unknown_and_mistyped_value_references,
        value_counts,
        bad_values,
        out_of_order_calls,
        step_arguments,
        instantiate_arguments,
        serialized_states,
        version_mixing,
        double_free,
        variable_dependencies,
    );
}

// ------------------------------------------------------------ the checks

/// Lifecycle states (FMI 3.0 Co-Simulation without Event Mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Ph {
    Instantiated,
    Init,
    Step,
    Terminated,
    Error,
}

const PHASES: [Ph; 5] = [Ph::Instantiated, Ph::Init, Ph::Step, Ph::Terminated, Ph::Error];
const OK: i32 = 0;
const ERROR: i32 = 3;

struct Ctx<'a> {
    fmu: &'a Fmu3,
    inputs: Vec<u32>,
    twin: HashMap<Ph, Vec<u64>>,
    after: HashMap<Ph, Vec<u64>>,
}

impl<'a> Ctx<'a> {
    fn new(fmu: &'a Fmu3) -> Ctx<'a> {
        let inputs = fmu.vars.iter().filter(|v| v.ty == "Float64" && v.causality == "input").map(|v| v.vr).collect();
        let mut cx = Ctx { fmu, inputs, twin: HashMap::new(), after: HashMap::new() };
        for ph in PHASES {
            let mut t = cx.reach(ph);
            if ph == Ph::Instantiated {
                assert_eq!(t.enter_init(0.0, Some(150.0)), OK);
            }
            let v = t.read_all().expect("readable");
            cx.twin.insert(ph, v);
            let mut t = cx.reach(ph);
            let a = cx.continue_run(&mut t, ph);
            cx.after.insert(ph, a);
        }
        cx
    }

    fn instance(&self) -> Inst3<'a> {
        Inst3::new(self.fmu, "battery3").expect("instantiate")
    }

    fn drive(&self, i: &mut Inst3, k: usize) {
        for (n, vr) in self.inputs.iter().enumerate() {
            assert_eq!(i.set_f64(&[*vr], &[0.001 * (k as f64 + 1.0) * (n as f64 + 1.0)]), OK);
        }
    }

    fn now(&self, i: &mut Inst3) -> f64 {
        i.get_f64(&[self.fmu.vr("time")]).1[0]
    }

    fn reach(&self, ph: Ph) -> Inst3<'a> {
        let mut i = self.instance();
        if ph == Ph::Instantiated {
            return i;
        }
        assert_eq!(i.enter_init(0.0, Some(150.0)), OK);
        if ph == Ph::Init {
            return i;
        }
        assert_eq!(i.exit_init(), OK);
        for k in 0..10 {
            self.drive(&mut i, k);
            let (s, out) = i.do_step(k as f64 * 0.01, 0.01);
            assert_eq!(s, OK, "{:?}", i.take_messages());
            assert!(!out.event && !out.terminate && !out.early && out.last == k as f64 * 0.01 + 0.01, "{out:?}");
        }
        match ph {
            Ph::Terminated => assert_eq!(i.terminate(), OK),
            Ph::Error => assert_eq!(i.do_step(1.0, 0.01).0, ERROR),
            _ => {}
        }
        i.take_messages();
        i
    }

    fn continue_run(&self, i: &mut Inst3, ph: Ph) -> Vec<u64> {
        let mut rec = Vec::new();
        if matches!(ph, Ph::Terminated | Ph::Error) {
            rec.extend(i.read_all().expect("readable"));
            assert_eq!(i.reset(), OK);
        }
        if matches!(ph, Ph::Instantiated | Ph::Terminated | Ph::Error) {
            assert_eq!(i.enter_init(0.0, Some(150.0)), OK);
        }
        if ph != Ph::Step {
            assert_eq!(i.exit_init(), OK);
        }
        let t0 = self.now(i);
        for k in 0..10 {
            self.drive(i, 100 + k);
            assert_eq!(i.do_step(t0 + k as f64 * 0.01, 0.01).0, OK);
            rec.extend(i.read_all().expect("readable"));
        }
        i.take_messages();
        rec
    }

    /// `bad` on an instance in `ph` must return `want`; a refusal must log an
    /// Error message containing `needle`, change no variable, and leave the
    /// instance restorable to the state saved before; then it must go on as
    /// its twin, and after fmi3Reset too.
    fn expect(&self, ph: Ph, what: &str, want: i32, needle: &str, bad: impl FnOnce(&mut Inst3) -> i32) {
        let ctx = format!("{} in {ph:?}: {what}", self.fmu.id);
        let mut v = self.reach(ph);
        let (s, saved) = v.get_state();
        assert_eq!(s, OK, "{ctx}: fmi3GetFMUState");
        v.take_messages();
        let got = bad(&mut v);
        let msgs = v.take_messages();
        let texts: Vec<&str> = msgs.iter().map(|m| m.text.as_str()).collect();
        assert_eq!(got, want, "{ctx}: status {got}, expected {want}; logged {texts:?}");
        if want == ERROR {
            assert!(
                msgs.iter().any(|m| m.status == ERROR && m.category == "logStatusError" && m.text.contains(needle)),
                "{ctx}: no Error message mentioning {needle:?}, got {texts:?}"
            );
            assert_eq!(v.read_all(), Ok(self.twin[&ph].clone()), "{ctx}: the refused call changed the instance");
            assert_eq!(v.set_state(saved), OK, "{ctx}: restoring the saved state: {:?}", v.take_messages());
        }
        assert_eq!(self.continue_run(&mut v, ph), self.after[&ph], "{ctx}: the instance does not go on as its twin");
        assert_eq!(v.free_state(saved), OK);
        assert_eq!(v.reset(), OK, "{ctx}: fmi3Reset");
        self.continue_run(&mut v, Ph::Instantiated);
        println!("  {ctx}: {got} {}", texts.last().unwrap_or(&""));
    }

    fn first(&self, ty: &str, causality: &str) -> Option<u32> {
        self.fmu.vars.iter().find(|v| v.ty == ty && v.causality == causality).map(|v| v.vr)
    }
}

fn null_instance(cx: &Ctx) {
    let f = &cx.fmu.f;
    let mut n = 0;
    for name in fmi2::abi3::Functions::NAMES {
        // SAFETY: a NULL instance is what is tested; every pointer NULL.
        if let Some(s) = unsafe { call_with_null_arguments(f, name, ptr::null_mut()) } {
            assert_eq!(s, ERROR, "{name}(NULL, …) returned {s}");
            n += 1;
        }
    }
    // SAFETY: freeing NULL is a no-op by the standard.
    unsafe { (f.fmi3FreeInstance)(ptr::null_mut()) };
    // SAFETY: a plain function with no arguments.
    let v = unsafe { std::ffi::CStr::from_ptr((f.fmi3GetVersion)()) };
    assert_eq!(v.to_str(), Ok("3.0"));
    println!("  {n} functions refuse a NULL instance");
    // An instance of another model is refused without being used.
    for (other, _) in helmsman::fmus::ALL.iter().filter(|(i, _)| *i != cx.fmu.id) {
        let o = Fmu3::open(&fmu3_path(other)).unwrap();
        let mut oi = Inst3::new(&o, "other").unwrap();
        assert_eq!(oi.enter_init(0.0, None), OK);
        for name in fmi2::abi3::Functions::NAMES {
            // SAFETY: a live instance of another library: the tag check refuses it without using it.
            if let Some(s) = unsafe { call_with_null_arguments(f, name, oi.c) } {
                assert_eq!(s, ERROR, "{name}(instance of {other}) returned {s}");
            }
        }
        assert_eq!(oi.exit_init(), OK, "the {other} instance was disturbed");
        println!("  {other}'s instance refused by every function of {}", cx.fmu.id);
    }
}

/// Every function that takes an instance, called on an instance in Step Mode
/// with NULL pointers, counts of 1 and value reference 0: refused with a
/// message, nothing changed (fmi3Terminate and fmi3Reset take no pointer and
/// succeed).
fn null_arguments(cx: &Ctx) {
    for name in fmi2::abi3::Functions::NAMES {
        let want = if matches!(*name, "fmi3Terminate" | "fmi3Reset") { OK } else { ERROR };
        if want == OK {
            continue;
        }
        if matches!(*name, "fmi3GetVersion" | "fmi3FreeInstance") || name.starts_with("fmi3Instantiate") {
            continue;
        }
        cx.expect(Ph::Step, &format!("{name} with NULL arguments"), want, "", |i| {
            // SAFETY: as above.
            unsafe { call_with_null_arguments(&i.fmu.f, name, i.c) }.unwrap()
        });
    }
}

fn unknown_and_mistyped_value_references(cx: &Ctx) {
    cx.expect(Ph::Step, "get of an unknown Float64", ERROR, "unknown", |i| i.get_f64(&[99_999]).0);
    cx.expect(Ph::Step, "set of an unknown Float64", ERROR, "unknown", |i| i.set_f64(&[99_999], &[1.0]));
    let time = cx.fmu.vr("time");
    cx.expect(Ph::Step, "Int32 get of a Float64", ERROR, "'time' of type", |i| i.get_i32(&[time]).0);
    cx.expect(Ph::Step, "Boolean set of a Float64", ERROR, "'time' of type", |i| i.set_bool(&[time], &[true]));
    cx.expect(Ph::Step, "Float32 get of a Float64", ERROR, "not a Float32 variable", |i| {
        let mut v = [0f32];
        // SAFETY: arrays of one element.
        unsafe { (i.fmu.f.fmi3GetFloat32)(i.c, &time, 1, v.as_mut_ptr(), 1) }
    });
    cx.expect(Ph::Step, "String set of an unknown", ERROR, "no String variables", |i| {
        let s = c"x".as_ptr();
        // SAFETY: arrays of one element.
        unsafe { (i.fmu.f.fmi3SetString)(i.c, &99_999, 1, &s, 1) }
    });
    cx.expect(Ph::Step, "set of the independent variable", ERROR, "independent variable", |i| {
        i.set_f64(&[time], &[1.0])
    });
}

fn value_counts(cx: &Ctx) {
    let time = cx.fmu.vr("time");
    cx.expect(Ph::Step, "nValues > nValueReferences", ERROR, "nValues = 2", |i| {
        let mut v = [0.0; 2];
        // SAFETY: a value array of 2, a vr array of 1.
        unsafe { (i.fmu.f.fmi3GetFloat64)(i.c, &time, 1, v.as_mut_ptr(), 2) }
    });
    if let Some(u) = cx.first("Float64", "input") {
        cx.expect(Ph::Step, "nValues < nValueReferences", ERROR, "nValues = 0", |i| {
            // SAFETY: arrays of one element; 0 values announced.
            unsafe { (i.fmu.f.fmi3SetFloat64)(i.c, &u, 1, &1.0, 0) }
        });
    }
    cx.expect(Ph::Step, "empty get", OK, "", |i| i.get_f64(&[]).0);
}

fn bad_values(cx: &Ctx) {
    for v in cx.fmu.vars.iter().filter(|v| v.ty == "Float64" && matches!(v.causality.as_str(), "input" | "parameter")) {
        let ph = if v.causality == "input" || v.variability == "tunable" { Ph::Step } else { Ph::Instantiated };
        for x in [f64::NAN, f64::INFINITY] {
            cx.expect(ph, &format!("{} = {x}", v.name), ERROR, "finite", |i| i.set_f64(&[v.vr], &[x]));
        }
    }
    for v in cx.fmu.vars.iter().filter(|v| v.causality == "parameter" && v.variability == "fixed").take(3) {
        cx.expect(Ph::Step, &format!("fixed {} after initialization", v.name), ERROR, "fixed parameter", |i| {
            match v.ty.as_str() {
                "Float64" => i.set_f64(&[v.vr], &[0.5]),
                "Int32" => i.set_i32(&[v.vr], &[1]),
                _ => i.set_bool(&[v.vr], &[false]),
            }
        });
    }
    // A refused multi-value set changes none of its values.
    if let Some(u) = cx.first("Float64", "input") {
        cx.expect(Ph::Step, "a good value then a NaN", ERROR, "finite", |i| i.set_f64(&[u, u], &[0.25, f64::NAN]));
    }
}

fn out_of_order_calls(cx: &Ctx) {
    let time = cx.fmu.vr("time");
    cx.expect(Ph::Instantiated, "fmi3DoStep", ERROR, "not allowed in state 'instantiated'", |i| i.do_step(0.0, 0.01).0);
    cx.expect(Ph::Instantiated, "fmi3GetFloat64", ERROR, "not allowed", |i| i.get_f64(&[time]).0);
    cx.expect(Ph::Instantiated, "fmi3ExitInitializationMode", ERROR, "not allowed", |i| i.exit_init());
    cx.expect(Ph::Instantiated, "fmi3Terminate", ERROR, "not allowed", |i| i.terminate());
    cx.expect(
        Ph::Init,
        "fmi3EnterInitializationMode twice",
        ERROR,
        "not allowed in state 'initialization mode'",
        |i| i.enter_init(0.0, None),
    );
    cx.expect(Ph::Init, "fmi3DoStep", ERROR, "not allowed", |i| i.do_step(0.0, 0.01).0);
    cx.expect(Ph::Step, "fmi3EnterInitializationMode", ERROR, "not allowed in state 'step mode'", |i| {
        i.enter_init(0.0, None)
    });
    cx.expect(Ph::Terminated, "fmi3DoStep", ERROR, "not allowed in state 'terminated'", |i| i.do_step(0.1, 0.01).0);
    cx.expect(Ph::Error, "fmi3DoStep", ERROR, "not allowed in state 'error'", |i| i.do_step(0.1, 0.01).0);
    // SAFETY (each): a live instance; no pointer arguments are read.
    cx.expect(Ph::Step, "fmi3EnterEventMode", ERROR, "no Event Mode", |i| unsafe { (i.fmu.f.fmi3EnterEventMode)(i.c) });
    cx.expect(Ph::Instantiated, "fmi3EnterConfigurationMode", ERROR, "no structural parameters", |i| unsafe {
        (i.fmu.f.fmi3EnterConfigurationMode)(i.c)
    });
    cx.expect(Ph::Step, "fmi3SetTime (Model Exchange)", ERROR, "Co-Simulation only", |i| unsafe {
        (i.fmu.f.fmi3SetTime)(i.c, 1.0)
    });
    cx.expect(Ph::Step, "fmi3GetDirectionalDerivative", ERROR, "providesDirectionalDerivatives", |i| unsafe {
        (i.fmu.f.fmi3GetDirectionalDerivative)(i.c, &time, 1, &time, 1, &1.0, 1, &mut 0.0, 1)
    });
    cx.expect(Ph::Step, "fmi3ActivateModelPartition", ERROR, "Scheduled Execution", |i| unsafe {
        (i.fmu.f.fmi3ActivateModelPartition)(i.c, 0, 0.0)
    });
    cx.expect(Ph::Step, "fmi3SetIntervalDecimal", ERROR, "no clocks", |i| unsafe {
        (i.fmu.f.fmi3SetIntervalDecimal)(i.c, &time, 1, &1.0)
    });
}

fn step_arguments(cx: &Ctx) {
    for (h, needle) in [(0.0, "> 0"), (-0.01, "> 0"), (f64::NAN, "> 0"), (f64::INFINITY, "> 0")] {
        cx.expect(Ph::Step, &format!("fmi3DoStep h = {h}"), ERROR, needle, |i| {
            let t = cx.now(i);
            i.do_step(t, h).0
        });
    }
    cx.expect(Ph::Step, "fmi3DoStep at another time", ERROR, "is not the instance time", |i| i.do_step(5.0, 0.01).0);
    cx.expect(Ph::Step, "fmi3DoStep at a NaN time", ERROR, "not finite", |i| i.do_step(f64::NAN, 0.01).0);
    let names = ["eventHandlingNeeded", "terminateSimulation", "earlyReturn", "lastSuccessfulTime"];
    for (k, name) in names.iter().enumerate() {
        let needle = format!("the {name} pointer is NULL");
        cx.expect(Ph::Step, &format!("fmi3DoStep with out-pointer {k} NULL"), ERROR, &needle, |i| {
            let t = cx.now(i);
            let (mut a, mut b, mut c, mut d) = (0u8, 0u8, 0u8, 0.0);
            let p = |j, x: *mut u8| if j == k { ptr::null_mut() } else { x };
            let q = if k == 3 { ptr::null_mut() } else { &mut d as *mut f64 };
            // SAFETY: valid out-pointers but the one NULL under test.
            unsafe { (i.fmu.f.fmi3DoStep)(i.c, t, 0.01, 1, p(0, &mut a), p(1, &mut b), p(2, &mut c), q) }
        });
    }
    // Round-off of accumulated times is accepted, and lastSuccessfulTime is the new time.
    let mut i = cx.reach(Ph::Step);
    let t = cx.now(&mut i);
    let (s, out) = i.do_step(t + 1e-13, 0.01);
    assert_eq!(s, OK, "{:?}", i.take_messages());
    assert_eq!(out.last, t + 1e-13 + 0.01);
    assert!(!out.event && !out.terminate && !out.early);
    println!("  fmi3DoStep at t + 1e-13: OK, lastSuccessfulTime {}", out.last);
}

fn instantiate_arguments(cx: &Ctx) {
    let f = &cx.fmu.f;
    let log = Box::<fmi2_testkit::fmi3::Log>::default();
    let env = &*log as *const _ as *mut std::ffi::c_void;
    let token = std::ffi::CString::new(cx.fmu.token.as_str()).unwrap();
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    #[allow(clippy::type_complexity)]
    let attempts: [(&str, *const std::ffi::c_char, *const std::ffi::c_char, u8, u8, usize, &str); 6] = [
        ("a foreign token", c"x".as_ptr(), wrong.as_ptr(), 0, 0, 0, "does not match"),
        ("a NULL token", c"x".as_ptr(), ptr::null(), 0, 0, 0, "instantiationToken is NULL"),
        ("a NULL name", ptr::null(), token.as_ptr(), 0, 0, 0, "instanceName is NULL"),
        ("eventModeUsed", c"x".as_ptr(), token.as_ptr(), 1, 0, 0, "hasEventMode = false"),
        ("earlyReturnAllowed", c"x".as_ptr(), token.as_ptr(), 0, 1, 0, "never returns early"),
        ("required intermediate variables", c"x".as_ptr(), token.as_ptr(), 0, 0, 1, "intermediate update"),
    ];
    for (what, name, tok, event, early, n_req, needle) in attempts {
        let req = [0u32];
        // SAFETY: valid or NULL strings (NULL is the bad input), a live Log as environment.
        let c = unsafe {
            (f.fmi3InstantiateCoSimulation)(
                name,
                tok,
                ptr::null(),
                0,
                0,
                event,
                early,
                req.as_ptr(),
                n_req,
                env,
                Some(log_message),
                None,
            )
        };
        assert!(c.is_null(), "{what}: an instance was made");
        let m = log.take();
        assert!(m.iter().any(|m| m.status == ERROR && m.text.contains(needle)), "{what}: logged {m:?}");
        println!("  fmi3InstantiateCoSimulation with {what}: NULL, {}", m[0].text);
    }
    // SAFETY: valid strings and callback.
    let me = unsafe {
        (f.fmi3InstantiateModelExchange)(c"me".as_ptr(), token.as_ptr(), ptr::null(), 0, 0, env, Some(log_message))
    };
    assert!(me.is_null());
    // SAFETY: valid strings and callback; the preemption callbacks may be NULL.
    let se = unsafe {
        (f.fmi3InstantiateScheduledExecution)(
            c"se".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            0,
            0,
            env,
            Some(log_message),
            None,
            None,
            None,
        )
    };
    assert!(se.is_null());
    let m = log.take();
    assert!(m.len() == 2 && m.iter().all(|m| m.text.contains("Co-Simulation FMU only")), "{m:?}");
    println!("  Model Exchange and Scheduled Execution: NULL, {}", m[0].text);
    // No callback at all: still no crash, still no instance for a bad token.
    // SAFETY: as above, without a logger.
    let c = unsafe {
        (f.fmi3InstantiateCoSimulation)(
            c"x".as_ptr(),
            wrong.as_ptr(),
            ptr::null(),
            0,
            0,
            0,
            0,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(c.is_null());
    // A resource path is accepted (none is needed).
    // SAFETY: valid strings.
    let c = unsafe {
        (f.fmi3InstantiateCoSimulation)(
            c"x".as_ptr(),
            token.as_ptr(),
            c"/nonexistent/".as_ptr(),
            0,
            0,
            0,
            0,
            ptr::null(),
            0,
            env,
            Some(log_message),
            None,
        )
    };
    assert!(!c.is_null());
    // SAFETY: the instance just made, freed once.
    unsafe { (f.fmi3FreeInstance)(c) };
}

fn serialized_states(cx: &Ctx) {
    let mut src = cx.reach(Ph::Step);
    let (_, s) = src.get_state();
    let (st, blob) = src.serialize(s);
    assert_eq!(st, OK);
    drop(src);
    cx.expect(Ph::Step, "a good serialized state", OK, "", |i| {
        let (s, st) = i.deserialize(&blob);
        assert_eq!(i.free_state(st), OK);
        s
    });
    for n in [0, 1, 8, blob.len() / 2, blob.len() - 1] {
        cx.expect(Ph::Step, &format!("a state truncated to {n} bytes"), ERROR, "serialized state", |i| {
            i.deserialize(&blob[..n]).0
        });
    }
    for bit in [70usize, 8 * blob.len() / 2, 8 * blob.len() - 1] {
        let mut b = blob.clone();
        b[bit / 8] ^= 1 << (bit % 8);
        cx.expect(Ph::Step, &format!("a state with bit {bit} flipped"), ERROR, "", |i| i.deserialize(&b).0);
    }
    // An FMI 2.0 state of the same model names the GUID, not this token.
    let (_, path2) = helmsman::fmus::ALL.iter().find(|(i, _)| *i == cx.fmu.id).unwrap();
    let fmu2 = fmi2::import::Fmu::open(path2).unwrap();
    let mut i2 = fmu2.instantiate("fmi2", false).unwrap();
    let st2 = i2.get_fmu_state().unwrap();
    let blob2 = i2.serialize_fmu_state(&st2).unwrap();
    cx.expect(Ph::Step, "an FMI 2.0 state of the same model", ERROR, "belongs to FMU", |i| i.deserialize(&blob2).0);
    cx.expect(Ph::Step, "a state pointer of nobody", ERROR, "not created by this instance", |i| {
        let mut x = 0u64;
        i.set_state(&mut x as *mut u64 as *mut std::ffi::c_void)
    });
}

fn version_mixing(cx: &Ctx) {
    let f2 = &cx.fmu.f2;
    let mut i = cx.reach(Ph::Step);
    let before = i.read_all().unwrap();
    let mut v = [0.0];
    // SAFETY (each): a live FMI 3.0 instance passed to FMI 2.0 functions: refused by the tag check.
    unsafe {
        assert_eq!((f2.fmi2GetReal)(i.c, &0, 1, v.as_mut_ptr()), ERROR);
        assert_eq!((f2.fmi2SetReal)(i.c, &0, 1, &1.0), ERROR);
        assert_eq!((f2.fmi2Terminate)(i.c), ERROR);
        (f2.fmi2FreeInstance)(i.c);
    }
    assert_eq!(i.read_all().unwrap(), before, "the FMI 2.0 functions changed an FMI 3.0 instance");
    let t = cx.now(&mut i);
    assert_eq!(i.do_step(t, 0.01).0, OK, "fmi2FreeInstance freed an FMI 3.0 instance");
    println!("  fmi2GetReal, fmi2SetReal, fmi2Terminate, fmi2FreeInstance refuse an FMI 3.0 instance");
}

fn double_free(cx: &Ctx) {
    let mut i = cx.reach(Ph::Step);
    let c = i.c;
    i.free();
    // SAFETY: a second free of a recently freed instance: recognised by the quarantine and logged.
    unsafe { (cx.fmu.f.fmi3FreeInstance)(c) };
    let m = i.take_messages();
    assert!(m.iter().any(|m| m.text.contains("freed already")), "{m:?}");
    // SAFETY: any other function with the freed instance reads the cleared tag and refuses.
    assert_eq!(unsafe { (cx.fmu.f.fmi3Terminate)(c) }, ERROR);
    println!("  second fmi3FreeInstance: {}", m.last().unwrap().text);
}

fn variable_dependencies(cx: &Ctx) {
    let xml = &cx.fmu.xml;
    let i = cx.reach(Ph::Step);
    let mut checked = 0;
    for line in xml.lines().map(str::trim).filter(|l| l.starts_with("<Output ")) {
        let vr: u32 = line.split("valueReference=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
        let deps: Vec<u32> = line
            .split("dependencies=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split_whitespace()
            .map(|d| d.parse().unwrap())
            .collect();
        let mut n = usize::MAX;
        // SAFETY: a live instance and a valid out-variable.
        assert_eq!(unsafe { (cx.fmu.f.fmi3GetNumberOfVariableDependencies)(i.c, vr, &mut n) }, OK);
        assert_eq!(n, deps.len(), "output {vr}");
        let (mut e, mut ind, mut ei, mut k) = (vec![9; n], vec![0u32; n], vec![9; n], vec![0; n]);
        // SAFETY: arrays of n elements.
        let s = unsafe {
            (cx.fmu.f.fmi3GetVariableDependencies)(
                i.c,
                vr,
                e.as_mut_ptr(),
                ind.as_mut_ptr(),
                ei.as_mut_ptr(),
                k.as_mut_ptr(),
                n,
            )
        };
        assert_eq!(s, OK);
        assert_eq!(ind, deps, "output {vr}");
        assert!(e.iter().chain(&ei).all(|x| *x == 0) && k.iter().all(|x| *x == fmi2::types3::FMI3_DEPENDENT));
        checked += 1;
    }
    assert!(checked > 0);
    drop(i);
    println!("  {checked} outputs' dependencies equal the modelDescription's");
    let out = cx.fmu.vars.iter().find(|v| v.causality == "output").unwrap().vr;
    cx.expect(Ph::Step, "fmi3GetVariableDependencies with a wrong count", ERROR, "nDependencies", |i| {
        let mut x = [0usize; 99];
        let mut y = [0u32; 99];
        let mut z = [0usize; 99];
        let mut w = [0; 99];
        // SAFETY: arrays of 99 elements.
        unsafe {
            (i.fmu.f.fmi3GetVariableDependencies)(
                i.c,
                out,
                x.as_mut_ptr(),
                y.as_mut_ptr(),
                z.as_mut_ptr(),
                w.as_mut_ptr(),
                99,
            )
        }
    });
    let input = cx.first("Float64", "input").or_else(|| cx.first("Float64", "parameter")).unwrap();
    cx.expect(Ph::Step, "dependencies of an input", ERROR, "dependencies are declared for outputs", |i| {
        let mut n = 0;
        // SAFETY: a valid out-variable.
        unsafe { (i.fmu.f.fmi3GetNumberOfVariableDependencies)(i.c, input, &mut n) }
    });
}
