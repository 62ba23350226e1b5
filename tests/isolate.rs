//! FMUs that misbehave on purpose, and campaigns that survive them.
//!
//! The test builds its own bad FMU: a C wrapper (compiled here with `cc`)
//! around our NomotoShip library that forwards all 34 functions (generated
//! from `fmi2::abi::SIGNATURES`) and, for chosen values of the parameter `T`,
//! dies of SIGSEGV, aborts, hangs, or returns fmi2Fatal in `fmi2DoStep`. Built
//! with `REFUSE`, the same wrapper instead refuses those values in
//! `fmi2SetReal` (fmi2Error): the well-behaved twin that the results of a
//! campaign over the bad one must equal.
//!
//! Unix only (signals, `cc`, `kill`). A missing C compiler fails the test.
#![cfg(unix)]

use std::fmt::Write as _;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const HELMSMAN: &str = env!("CARGO_BIN_EXE_helmsman");

fn helmsman(args: &[&str]) -> Output {
    Command::new(HELMSMAN).args(args).output().expect("run helmsman")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn work_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("helmsman-isolate-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// What the bad wrapper does at the first fmi2DoStep after `T` is set to a
/// value `x` with `k = floor(1000·x) mod 20`: 5, 15 → SIGSEGV; 6, 16 → abort;
/// 7, 17 → fmi2Fatal; 8, 18 → hang (the start value 10.31 behaves). With REFUSE,
/// fmi2SetReal refuses those values instead.
const BEHAVIOUR: &str = r#"
static int misbehaviour(double x) {
    long k = ((long)floor(x * 1000.0)) % 20;
    switch (k) { case 5: case 15: return 1; case 6: case 16: return 2; case 7: case 17: return 3; case 8: case 18: return 4; }
    return 0;
}
"#;

/// A value of T from 10 up with `misbehaviour(T) == want` (0 = none).
fn t_with(want: i64) -> f64 {
    (10_000..)
        .find(|k: &i64| match k % 20 {
            5 | 15 => want == 1,
            6 | 16 => want == 2,
            7 | 17 => want == 3,
            8 | 18 => want == 4,
            _ => want == 0,
        })
        .map(|k| (k as f64 + 0.5) / 1000.0)
        .unwrap()
}

/// The C types of the prototypes, without the official headers.
const PRELUDE: &str = r#"
#include <stddef.h>
#include <stdlib.h>
#include <math.h>
#include <unistd.h>
#include <dlfcn.h>
#include <stdio.h>
typedef void* fmi2Component;
typedef void* fmi2ComponentEnvironment;
typedef void* fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;
typedef int fmi2Status;
typedef int fmi2Type;
typedef int fmi2StatusKind;
typedef struct fmi2CallbackFunctions fmi2CallbackFunctions;
"#;

/// The wrapper's C source: forwarders for every function, with hooks in
/// fmi2SetReal (T), fmi2DoStep and fmi2Reset.
fn wrapper_source(real: &Path, t_vr: u32) -> String {
    let mut c = String::from(PRELUDE);
    c.push_str(BEHAVIOUR);
    writeln!(c, "static void* lib;\nstatic int pending;\nstatic int* volatile nowhere;").unwrap();
    let mut init = String::new();
    for sig in fmi2::abi::SIGNATURES {
        let params: Vec<String> = sig.c_params.iter().enumerate().map(|(i, t)| format!("{t} a{i}")).collect();
        let args: Vec<String> = (0..sig.c_params.len()).map(|i| format!("a{i}")).collect();
        let decl = if params.is_empty() { "void".to_string() } else { params.join(", ") };
        let types = if sig.c_params.is_empty() { "void".to_string() } else { sig.c_params.join(", ") };
        let (name, ret) = (sig.name, sig.c_return);
        writeln!(c, "typedef {ret} (*{name}_t)({types});\nstatic {name}_t real_{name};").unwrap();
        let hook = match name {
            "fmi2SetReal" => format!(
                "for (size_t i = 0; i < a2; i++) if (a1[i] == {t_vr}u) {{ int m = misbehaviour(a3[i]);\n\
                 #ifdef REFUSE\n if (m) return 3;\n#else\n pending = m;\n#endif\n }}"
            ),
            "fmi2Reset" => "pending = 0;".into(),
            "fmi2DoStep" => "switch (pending) { case 1: *nowhere = 1; break; case 2: abort(); \
                 case 3: return 4; case 4: for (;;) sleep(1); }"
                .into(),
            _ => String::new(),
        };
        writeln!(
            c,
            "__attribute__((visibility(\"default\"))) {ret} {name}({decl}) {{ {hook} return real_{name}({}); }}",
            args.join(", ")
        )
        .unwrap();
        writeln!(init, "    real_{name} = ({name}_t)dlsym(lib, \"{name}\");").unwrap();
    }
    writeln!(
        c,
        "__attribute__((constructor)) static void wrap_init(void) {{\n    lib = dlopen(\"{}\", RTLD_NOW | RTLD_LOCAL);\n    if (!lib) {{ fprintf(stderr, \"%s\\n\", dlerror()); abort(); }}\n{init}}}",
        real.display()
    )
    .unwrap();
    c
}

/// Unpacks NomotoShip.fmu into `dir/{bad,refusing}` (FMU folders) with the
/// wrapper, built without and with REFUSE, as their library; returns them.
fn build_wrapped(dir: &Path) -> (PathBuf, PathBuf) {
    let archive = helmsman::fmus::path("NomotoShip").expect("NomotoShip is packaged");
    let t_vr = fmi2::import::Fmu::open(&archive).unwrap().model_description().value_reference("T").unwrap();
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&archive).unwrap()).unwrap();
    let real_dir = dir.join("real");
    std::fs::create_dir_all(&real_dir).unwrap();
    let mut out = Vec::new();
    for variant in ["bad", "refusing"] {
        let fmu = dir.join(variant);
        for i in 0..zip.len() {
            let mut e = zip.by_index(i).unwrap();
            let Some(rel) = e.enclosed_name() else { continue };
            let to = fmu.join(rel);
            if e.is_dir() {
                continue;
            }
            std::fs::create_dir_all(to.parent().unwrap()).unwrap();
            let mut bytes = Vec::new();
            e.read_to_end(&mut bytes).unwrap();
            if e.name() == "binaries/linux64/NomotoShip.so" {
                std::fs::write(real_dir.join("NomotoShip.so"), &bytes).unwrap();
                continue;
            }
            std::fs::write(&to, &bytes).unwrap();
        }
        let src = dir.join("wrapper.c");
        std::fs::write(&src, wrapper_source(&real_dir.join("NomotoShip.so"), t_vr)).unwrap();
        let lib = fmu.join("binaries/linux64/NomotoShip.so");
        std::fs::create_dir_all(lib.parent().unwrap()).unwrap();
        let mut cc = Command::new("cc");
        cc.args(["-std=gnu11", "-O0", "-shared", "-fPIC", "-fvisibility=hidden", "-Wall", "-Werror", "-o"])
            .arg(&lib)
            .arg(&src);
        if variant == "refusing" {
            cc.arg("-DREFUSE");
        }
        let o = cc.arg("-ldl").arg("-lm").output().expect("a C compiler (cc) is needed to build the misbehaving FMU");
        assert!(o.status.success(), "cc failed:\n{}", String::from_utf8_lossy(&o.stderr));
        out.push(fmu);
    }
    (out.remove(0), out.remove(0))
}

/// The paper scenario over `ship` (an FMU folder), `stop` seconds long.
fn scenario(dir: &Path, name: &str, ship: &Path, stop: f64) -> PathBuf {
    let base = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper.toml")).unwrap();
    let mut s = helmsman::scenario::Scenario::from_toml(&base).unwrap();
    s.simulation.stop = stop;
    s.fmus[0].fmu = ship.display().to_string();
    let p = dir.join(name);
    std::fs::write(&p, s.to_toml().unwrap()).unwrap();
    p
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn each_misbehaviour_fails_one_run_naming_instance_call_and_signal() {
    let dir = work_dir("single");
    let (bad, _) = build_wrapped(&dir);
    let sc = scenario(&dir, "bad.toml", &bad, 2.0);
    let sc = sc.to_str().unwrap();
    let cases = [
        (1, vec!["instance 'ship'", "fmi2DoStep", "signal 11 (SIGSEGV)"]),
        (2, vec!["instance 'ship'", "fmi2DoStep", "signal 6 (SIGABRT)"]),
        (3, vec!["instance 'ship'", "fmi2DoStep returned fmi2Fatal"]),
        (4, vec!["instance 'ship'", "fmi2DoStep did not return within the time limit of 2 s", "killed"]),
    ];
    for (m, expect) in cases {
        let t = format!("ship.T={}", t_with(m));
        let o = helmsman(&["simulate", "--scenario", sc, "--isolate", "ship", "--timeout", "2", "--set", &t]);
        assert!(!o.status.success(), "misbehaviour {m} did not fail: {}", text(&o));
        for e in expect {
            assert!(text(&o).contains(e), "misbehaviour {m}: no '{e}' in {}", text(&o));
        }
    }
    // A value that behaves gives the result of the real FMU, bit for bit.
    let t = format!("ship.T={}", t_with(0));
    let csv_iso = dir.join("iso.csv");
    let csv_real = dir.join("real.csv");
    let o =
        helmsman(&["simulate", "--scenario", sc, "--isolate", "ship", "--set", &t, "--out", csv_iso.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let o = helmsman(&["simulate", "--set", &t, "--out", csv_real.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let iso = std::fs::read_to_string(&csv_iso).unwrap();
    let real = std::fs::read_to_string(&csv_real).unwrap();
    assert_eq!(iso.lines().count(), real.lines().count().min(202));
    assert!(real.starts_with(&iso), "the isolated wrapped run differs from the in-process real one");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_paper_scenario_isolated_is_bit_identical_to_in_process() {
    let dir = work_dir("bits");
    let (a, b) = (dir.join("in.csv"), dir.join("iso.csv"));
    let o = helmsman(&["simulate", "--law", "idc", "--out", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let mut args = vec!["simulate", "--law", "idc", "--out", b.to_str().unwrap(), "--timeout", "30"];
    args.extend(["--isolate", "ship", "--isolate", "controller", "--isolate", "reference"]);
    let o = helmsman(&args);
    assert!(o.status.success(), "{}", text(&o));
    let (x, y) = (std::fs::read_to_string(&a).unwrap(), std::fs::read_to_string(&b).unwrap());
    assert_eq!(x.lines().count(), 15_002);
    assert!(x == y, "the isolated run differs from the in-process one");
    let o = helmsman(&["simulate", "--isolate", "boat"]);
    assert!(!o.status.success() && text(&o).contains("--isolate 'boat': no such instance"), "{}", text(&o));
    let o = helmsman(&["simulate", "--timeout", "0"]);
    assert!(!o.status.success() && text(&o).contains("--timeout must be"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_in_process_hang_is_reported_not_stopped() {
    let dir = work_dir("hang");
    let (bad, _) = build_wrapped(&dir);
    let sc = scenario(&dir, "bad.toml", &bad, 2.0);
    let t = format!("ship.T={}", t_with(4));
    let mut child = Command::new(HELMSMAN)
        .args(["simulate", "--scenario", sc.to_str().unwrap(), "--timeout", "1", "--set", &t])
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let warning = lines.next().expect("a warning").unwrap();
    assert!(child.try_wait().unwrap().is_none(), "the in-process hang ended by itself");
    child.kill().unwrap();
    child.wait().unwrap();
    for e in ["instance 'ship'", "fmi2DoStep", "more than 1 s", "cannot be stopped", "--isolate ship"] {
        assert!(warning.contains(e), "no '{e}' in: {warning}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_tune_over_a_crashing_and_hanging_fmu_equals_one_where_they_are_refused() {
    let dir = work_dir("tune");
    let (bad, refusing) = build_wrapped(&dir);
    let sc_bad = scenario(&dir, "bad.toml", &bad, 5.0);
    let sc_ref = scenario(&dir, "refusing.toml", &refusing, 5.0);
    let common = [
        "tune",
        "--param",
        "ship.T=9.9:10.6",
        "--param",
        "controller.lambda=0.05:0.3",
        "--particles",
        "8",
        "--iterations",
        "4",
        "--seed",
        "3",
        "--threads",
        "2",
    ];
    let out_bad = dir.join("bad.json");
    let out_ref = dir.join("refusing.json");
    let started = Instant::now();
    let mut args = common.to_vec();
    args.extend(["--scenario", sc_bad.to_str().unwrap(), "--isolate", "ship", "--timeout", "2"]);
    args.extend(["--out", out_bad.to_str().unwrap()]);
    let o = helmsman(&args);
    assert!(o.status.success(), "{}", text(&o));
    let bad_log = text(&o);
    eprintln!("isolated tune over the bad FMU: {:.1} s", started.elapsed().as_secs_f64());
    let mut args = common.to_vec();
    args.extend(["--scenario", sc_ref.to_str().unwrap(), "--out", out_ref.to_str().unwrap()]);
    let o = helmsman(&args);
    assert!(o.status.success(), "{}", text(&o));

    let (a, b) = (json(&out_bad), json(&out_ref));
    for key in ["best_parameters", "best_fitness", "initial_fitness", "history", "co_simulations", "evaluations"] {
        assert_eq!(a[key], b[key], "{key} differs");
    }
    let f = &a["failures"];
    eprintln!("failures over the bad FMU: {f}; over the refusing twin: {}", b["failures"]);
    let n = |v: &serde_json::Value| v.as_u64().unwrap();
    assert!(n(&f["crash"]) >= 2, "{f}");
    assert!(n(&f["fatal"]) >= 1, "{f}");
    assert!(n(&f["timeout"]) >= 1, "{f}");
    assert_eq!(n(&f["refused"]), 0, "{f}");
    assert_eq!(n(&a["failed"]), n(&f["crash"]) + n(&f["fatal"]) + n(&f["timeout"]));
    assert_eq!(n(&b["refused"]), n(&a["failed"]), "the refusing twin refuses exactly the bad candidates");
    assert_eq!(n(&b["failed"]), n(&b["refused"]));
    assert!(a["best_fitness"].as_f64().unwrap().is_finite());
    for e in ["(crash)", "(fatal)", "(timeout)", "instance 'ship'", "fmi2DoStep"] {
        assert!(bad_log.contains(e), "no '{e}' on stderr: {bad_log}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A tune of the paper's variables (10 particles, 12 iterations) with `extra` args.
fn paper_tune(sc: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(HELMSMAN);
    c.args(["tune", "--scenario", sc.to_str().unwrap(), "--particles", "10", "--iterations", "12", "--seed", "5"])
        .args(["--threads", "1", "--out", out.to_str().unwrap()])
        .args(extra);
    c
}

/// Waits until `file` exists (the first checkpoint), at most `limit`.
fn wait_for(file: &Path, limit: Duration) {
    let t = Instant::now();
    while !file.exists() {
        assert!(t.elapsed() < limit, "no checkpoint {} after {limit:?}", file.display());
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn a_killed_tune_resumes_to_the_json_of_an_uninterrupted_one() {
    let dir = work_dir("resume");
    let real = helmsman::fmus::path("NomotoShip").unwrap();
    let sc = scenario(&dir, "paper60.toml", &real, 60.0);
    let whole = dir.join("whole.json");
    let o = paper_tune(&sc, &whole, &[]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));

    // SIGINT goes to the whole process group, as Ctrl-C does: the isolated
    // children die of it too, and the round they were in must not be saved.
    for (signal, isolate) in [("KILL", false), ("TERM", true), ("INT", true)] {
        let cp = dir.join(format!("{signal}.checkpoint"));
        let out = dir.join(format!("{signal}.json"));
        let mut extra = vec!["--checkpoint", cp.to_str().unwrap()];
        if isolate {
            extra.extend(["--isolate", "ship"]);
        }
        let mut cmd = paper_tune(&sc, &out, &extra);
        std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
        let mut child = cmd.stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
        wait_for(&cp, Duration::from_secs(120));
        assert!(child.try_wait().unwrap().is_none(), "the tune ended before it could be killed");
        let target = if signal == "INT" { format!("-{}", child.id()) } else { child.id().to_string() };
        let k = Command::new("kill").arg(format!("-{signal}")).arg("--").arg(target).status().unwrap();
        assert!(k.success());
        let status = child.wait().unwrap();
        let mut err = String::new();
        child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
        assert!(!status.success(), "SIG{signal}: {err}");
        assert!(!out.exists(), "SIG{signal}: the killed run wrote its JSON");
        let saved = helmsman::campaign::Checkpoint::read(&cp).unwrap();
        assert!(saved.state.iteration < 12, "SIG{signal}: the run had finished");
        if signal != "KILL" {
            assert!(err.contains("interrupted") && err.contains("--resume"), "{err}");
        }
        let o = paper_tune(&sc, &out, &["--resume", cp.to_str().unwrap(), "--checkpoint", cp.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        assert_eq!(
            std::fs::read_to_string(&out).unwrap(),
            std::fs::read_to_string(&whole).unwrap(),
            "SIG{signal} after round {}: the resumed JSON differs",
            saved.state.iteration
        );
        assert_eq!(helmsman::campaign::Checkpoint::read(&cp).unwrap().state.iteration, 12);
    }
    // A checkpoint refuses other settings, naming them.
    let cp = dir.join("KILL.checkpoint");
    let o = helmsman(&["tune", "--scenario", sc.to_str().unwrap(), "--seed", "6", "--resume", cp.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(text(&o).contains("PSO options") && text(&o).contains("seed 5"), "{}", text(&o));
    std::fs::write(&cp, b"HMTUNE01garbage").unwrap();
    let o = helmsman(&["tune", "--scenario", sc.to_str().unwrap(), "--resume", cp.to_str().unwrap()]);
    assert!(text(&o).contains("corrupt"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}
