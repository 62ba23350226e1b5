//! The master speaks FMI 2.0 and 3.0: the importer on the project's FMI 3.0
//! archives (target/fmu/fmi3/), the paper scenario through them bit for bit
//! equal to the FMI 2.0 run, mixed-version systems, `tune`, `compare` and
//! `simulate --fmi 3` through the binary, and broken 3.0 archives refused
//! with errors that name the problem.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use fmi2::import::{Causality, Fmu, ImportError, VarKind};
use helmsman::master::{FmuCache, System};
use helmsman::pso::PsoOptions;
use helmsman::scenario::{Scenario, Value};
use helmsman::tune::{Fitness, Param, TuneSettings, tune};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("helmsman-fmi3-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn helmsman(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_helmsman")).args(args).output().expect("run helmsman")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn open3(id: &str) -> Fmu {
    Fmu::open(helmsman::fmus::path3(id).unwrap()).unwrap()
}

/// Every sample of a run (time and recorded columns, as bits) and its
/// metrics, which [`System::run_metrics`] must repeat.
fn run(scenario: &Scenario, record: &[String]) -> (Vec<Vec<u64>>, models::Metrics) {
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    let mut sys = System::new(scenario, &mut cache, record).unwrap();
    let mut rows = Vec::new();
    let m = sys
        .run(&[], |t, row| rows.push(std::iter::once(t).chain(row.iter().copied()).map(f64::to_bits).collect()))
        .unwrap();
    // The metrics alone (tune, bench): the same instances again, the same bits.
    let alone = sys.run_metrics(&[]).unwrap();
    assert!(format!("{alone:?}") == format!("{m:?}"), "run_metrics {alone:?} differs from run {m:?}");
    (rows, m)
}

#[test]
fn every_fmi3_archive_loads_as_fmi3_with_the_2_0_interface() {
    for &(id, _) in &helmsman::fmus::ALL {
        let fmu2 = Fmu::open(helmsman::fmus::path(id).unwrap()).unwrap();
        let fmu3 = open3(id);
        assert_eq!((fmu2.fmi_version(), fmu3.fmi_version()), (2, 3), "{id}");
        assert!(fmu3.binary_path().to_string_lossy().contains(fmi2::import::PLATFORM3), "{id}");
        assert!(fmu3.functions3().is_some() && fmu2.functions3().is_none());
        let (md2, md3) = (fmu2.model_description(), fmu3.model_description());
        assert!(md3.is_fmi3() && !md2.is_fmi3());
        assert_eq!(md3.model_identifier(), Some(id));
        assert_ne!(md3.guid, "", "{id}: instantiationToken");
        let cs = md3.co_simulation.as_ref().unwrap();
        assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
        assert!(cs.can_handle_variable_communication_step_size);
        // Same variables: names, value references, causality, variability and
        // type with start values and ranges; the outputs and their dependencies.
        let view = |md: &fmi2::import::ModelDescription| {
            md.variables
                .iter()
                .map(|v| (v.name.clone(), v.value_reference, v.causality, v.variability, v.kind.clone()))
                .collect::<Vec<_>>()
        };
        assert_eq!(view(md3), view(md2), "{id}");
        let outputs = |md: &fmi2::import::ModelDescription| {
            md.outputs
                .iter()
                .map(|o| {
                    let deps = o.dependencies.as_ref().map(|d| d.iter().map(|d| d.value_reference).collect::<Vec<_>>());
                    (o.value_reference, deps)
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(outputs(md3), outputs(md2), "{id}");
        assert_eq!(md3.default_experiment, md2.default_experiment, "{id}");
    }
}

#[test]
fn an_fmi3_instance_speaks_through_the_2_0_api() {
    let fmu = open3("CourseController");
    let md = fmu.model_description().clone();
    let vr = |n: &str| md.value_reference(n).unwrap();
    let mut c = fmu.instantiate("c3", true).unwrap();
    assert_eq!(c.fmi_version(), 3);
    c.set_debug_logging(true, &[]).unwrap();
    c.setup_experiment(None, 0.0, Some(150.0)).unwrap();
    c.enter_initialization_mode().unwrap();
    // Typed set and get of each kind the master uses: Float64, Int32, Boolean.
    c.set_integer(&[vr("law")], &[2]).unwrap();
    c.set_boolean(&[vr("svm_enabled")], &[false]).unwrap();
    c.set_real(&[vr("sigma")], &[0.5]).unwrap();
    assert_eq!(c.get_integer_by_name("law").unwrap(), 2);
    assert!(!c.get_boolean_by_name("svm_enabled").unwrap());
    assert_eq!(c.get_real_by_name("sigma").unwrap(), 0.5);
    c.exit_initialization_mode().unwrap();
    let inputs: Vec<u32> =
        ["heading_desired", "yaw_rate_desired", "yaw_accel_desired", "heading", "yaw_rate", "rudder_angle"]
            .iter()
            .map(|n| vr(n))
            .collect();
    c.set_real(&inputs, &[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    let mut y = [0.0];
    c.get_real(&[vr("rudder_command")], &mut y).unwrap();
    // PD (law 2): δc = sign(K)·k1·e with K < 0, k1 = 5.
    assert_eq!(y[0], -0.5);

    // FMU state: taken, stepped past, restored, serialized and read back.
    let state = c.get_fmu_state().unwrap();
    c.do_step(0.0, 0.01, true).unwrap();
    c.set_real(&inputs, &[0.2, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    c.get_real(&[vr("rudder_command")], &mut y).unwrap();
    assert_eq!(y[0], -1.0);
    let bytes = c.serialize_fmu_state(&state).unwrap();
    assert!(!bytes.is_empty());
    c.set_fmu_state(&state).unwrap();
    c.get_real(&[vr("heading_desired")], &mut y).unwrap();
    assert_eq!(y[0], 0.1, "the restored state holds the inputs of its time");
    let copy = c.deserialize_fmu_state(&bytes).unwrap();
    c.set_fmu_state(&copy).unwrap();
    c.free_fmu_state(copy).unwrap();
    // A step from the restored state starts at its time, t = 0.
    c.do_step(0.0, 0.01, true).unwrap();

    // A refused call: the FMU's message comes back through the FMI 3.0 logger.
    let e = c.set_real(&[9999], &[1.0]).unwrap_err();
    assert_eq!(e.function, "fmi3SetFloat64");
    assert!(!e.refused && !e.messages.is_empty(), "{e}");
    assert!(e.to_string().starts_with("fmi3SetFloat64 returned fmi3Error"), "{e}");
    let e = c.do_step(5.0, 0.01, true).unwrap_err();
    assert_eq!(e.function, "fmi3DoStep");
    assert!(!e.messages.is_empty(), "{e}");
    // FMI 2.0-only calls are refused, naming why, without calling the FMU.
    let e = c.cancel_step().unwrap_err();
    assert!(e.refused && e.to_string().contains("FMI 3.0 instance"), "{e}");
    let e = c.get_real_status(fmi2::types::fmi2StatusKind::fmi2LastSuccessfulTime).unwrap_err();
    assert!(e.refused, "{e}");
    assert!(std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| c.functions().fmi2DoStep)).is_err());

    c.reset().unwrap();
    c.setup_experiment(None, 0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    assert_eq!(c.get_integer_by_name("law").unwrap(), 1, "reset restores the start values");
    c.terminate().unwrap();
    drop(c);
    assert_eq!(fmu.live_instances(), 0);
}

#[test]
fn the_paper_scenario_through_fmi3_is_bit_identical_to_fmi2_and_reproduces_spec() {
    let record: Vec<String> = ["alpha1", "beta1", "V1"].iter().map(|v| format!("controller.{v}")).collect();
    // SPEC §4, each law.
    for (law, rmse, dc_deg) in [(1, 0.003189, 18.07), (2, 0.003215, 18.58), (3, 0.003652, 25.93)] {
        let mut s2 = Scenario::paper();
        s2.parameters.insert("controller.law".into(), Value::Int(law));
        let s3 = s2.clone().with_fmi_version(3).unwrap();
        let (rows2, m2) = run(&s2, &record);
        let (rows3, m3) = run(&s3, &record);
        assert_eq!(rows3.len(), 15_001);
        assert!(rows2 == rows3, "law {law}: FMI 3.0 run differs from the FMI 2.0 run");
        assert_eq!(m3.yaw_rate_rmse.to_bits(), m2.yaw_rate_rmse.to_bits());
        assert!((m3.yaw_rate_rmse / rmse - 1.0).abs() < 0.03, "law {law}: {}", m3.yaw_rate_rmse);
        let dc = m3.max_abs_rudder_command.to_degrees();
        assert!((dc / dc_deg - 1.0).abs() < 0.03, "law {law}: {dc}");
    }
}

#[test]
fn a_mixed_version_system_equals_the_pure_runs() {
    let pure = Scenario::paper();
    let (rows, _) = run(&pure, &[]);
    for mixed_instance in ["controller", "ship", "reference"] {
        let mut s = pure.clone();
        let f = s.fmus.iter_mut().find(|f| f.name == mixed_instance).unwrap();
        f.fmu = format!("fmi3/{}", f.fmu);
        let mut cache = FmuCache::new(helmsman::fmus::dir());
        let versions: Vec<u8> = s.fmus.iter().map(|f| cache.get(&f.fmu, None).unwrap().fmi_version()).collect();
        assert_eq!(versions.iter().filter(|v| **v == 3).count(), 1, "{versions:?}");
        let (mixed, _) = run(&s, &[]);
        assert!(mixed == rows, "an FMI 3.0 {mixed_instance} changes the run");
    }
    // The shipped example of an FMI 3.0 controller on an FMI 2.0 ship.
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper-fmi3-controller.toml");
    let example = Scenario::from_file(&file).unwrap();
    assert_eq!(example.fmus[1].fmu, "fmi3/CourseController");
    assert!(run(&example, &[]).0 == rows);
    // Jacobi coupling too, by path to the archive rather than by identifier.
    let mut j2 = pure.clone();
    j2.simulation.coupling = helmsman::scenario::Coupling::Jacobi;
    let mut j3 = j2.clone();
    j3.fmus[1].fmu = helmsman::fmus::path3("CourseController").unwrap().to_string_lossy().into_owned();
    assert!(run(&j2, &[]).0 == run(&j3, &[]).0);
}

#[test]
fn tune_on_fmi3_gives_the_fmi2_result() {
    let settings =
        TuneSettings { params: Param::paper("controller"), fitness: Fitness::YawRateRmse, rudder_weight: 0.0 };
    let opts = PsoOptions { seed: 3, particles: 4, iterations: 2, threads: Some(2), ..PsoOptions::default() };
    let mut s = Scenario::paper();
    s.simulation.stop = 20.0;
    let cache = FmuCache::new(helmsman::fmus::dir());
    let r2 = tune(&s, &cache, &settings, &opts, |_| {}).unwrap();
    let r3 = tune(&s.with_fmi_version(3).unwrap(), &cache, &settings, &opts, |_| {}).unwrap();
    assert_eq!(r2.co_simulations, 4 * 3 + 1);
    assert_eq!(serde_json::to_string(&r3).unwrap(), serde_json::to_string(&r2).unwrap());
}

#[test]
fn simulate_tune_and_compare_take_fmi_3_on_the_command_line() {
    let (c2, c3) = (tmp("sim2.csv"), tmp("sim3.csv"));
    let o2 = helmsman(&["simulate", "--out", c2.to_str().unwrap()]);
    let o3 = helmsman(&["simulate", "--fmi", "3", "--out", c3.to_str().unwrap()]);
    assert!(o2.status.success() && o3.status.success(), "{}{}", text(&o2), text(&o3));
    assert_eq!(std::fs::read(&c3).unwrap(), std::fs::read(&c2).unwrap(), "CSV of --fmi 3 differs");
    assert!(String::from_utf8_lossy(&o3.stdout).contains("yaw-rate RMSE 0.003189"), "{}", text(&o3));

    let (j2, j3) = (tmp("tune2.json"), tmp("tune3.json"));
    let tune_args = ["tune", "--particles", "3", "--iterations", "1", "--set", "ship.heading_start=0.2"];
    let mut a2 = tune_args.to_vec();
    a2.extend(["--out", j2.to_str().unwrap()]);
    let mut a3 = tune_args.to_vec();
    a3.extend(["--fmi", "3", "--out", j3.to_str().unwrap()]);
    let (o2, o3) = (helmsman(&a2), helmsman(&a3));
    assert!(o2.status.success() && o3.status.success(), "{}{}", text(&o2), text(&o3));
    assert_eq!(std::fs::read_to_string(&j3).unwrap(), std::fs::read_to_string(&j2).unwrap());

    let (d2, d3) = (tmp("cmp2"), tmp("cmp3"));
    let o2 = helmsman(&["compare", "--plot", d2.to_str().unwrap()]);
    let o3 = helmsman(&["compare", "--fmi", "3", "--plot", d3.to_str().unwrap()]);
    assert!(o2.status.success() && o3.status.success(), "{}{}", text(&o2), text(&o3));
    let summary = |d: &Path| std::fs::read_to_string(d.join("summary.md")).unwrap();
    assert_eq!(summary(&d3), summary(&d2));

    let o = helmsman(&["simulate", "--fmi", "4"]);
    assert!(!o.status.success() && text(&o).contains("--fmi"), "{}", text(&o));
    let o = helmsman(&["simulate", "--fmi", "3", "--fmu-dir", tmp("empty").to_str().unwrap()]);
    assert!(!o.status.success() && text(&o).contains("fmi3/NomotoShip"), "{}", text(&o));
}

/// The entries of the FMI 3.0 CourseController.fmu.
fn entries3() -> Vec<(String, Vec<u8>)> {
    let f = std::fs::File::open(helmsman::fmus::path3("CourseController").unwrap()).unwrap();
    let mut z = zip::ZipArchive::new(f).unwrap();
    (0..z.len())
        .map(|i| {
            let mut e = z.by_index(i).unwrap();
            let mut data = Vec::new();
            e.read_to_end(&mut data).unwrap();
            (e.name().to_string(), data)
        })
        .collect()
}

/// The 3.0 CourseController with `edit` applied, opened and instantiated: the error.
fn broken(name: &str, edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>)) -> ImportError {
    let mut files = entries3();
    edit(&mut files);
    let path = tmp(name);
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    for (n, data) in &files {
        z.start_file(n.as_str(), zip::write::SimpleFileOptions::default()).unwrap();
        z.write_all(data).unwrap();
    }
    z.finish().unwrap();
    match Fmu::open(&path) {
        Ok(f) => match f.instantiate("x", false) {
            Ok(_) => panic!("{name}: a broken FMI 3.0 FMU loaded and instantiated"),
            Err(e) => e,
        },
        Err(e) => e,
    }
}

fn edit_xml(files: &mut [(String, Vec<u8>)], f: impl Fn(String) -> String) {
    let md = files.iter_mut().find(|(n, _)| n == "modelDescription.xml").unwrap();
    md.1 = f(String::from_utf8(md.1.clone()).unwrap()).into_bytes();
}

#[test]
fn broken_fmi3_archives_are_refused_with_the_reason() {
    let e = broken("nobin.fmu", |f| f.retain(|(n, _)| !n.starts_with("binaries/x86_64-linux/")));
    assert!(matches!(e, ImportError::MissingBinary { .. }) && e.to_string().contains("x86_64-linux"), "{e}");

    let e =
        broken("token.fmu", |f| edit_xml(f, |x| x.replacen("instantiationToken=\"{", "instantiationToken=\"{0", 1)));
    assert!(matches!(e, ImportError::Instantiate { .. }), "{e:?}");
    assert!(e.to_string().contains("returned NULL: "), "the FMU's message is passed on: {e}");

    let e = broken("me.fmu", |f| edit_xml(f, |x| x.replace("<CoSimulation ", "<ModelExchange ")));
    assert!(matches!(e, ImportError::NoCoSimulation { .. }), "{e:?}");

    let e = broken("array.fmu", |f| {
        edit_xml(f, |x| {
            x.replacen(
                r#"causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>"#,
                r#"causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"><Dimension start="2"/></Float64>"#,
                1,
            )
        })
    });
    assert!(matches!(e, ImportError::Unsupported { .. }) && e.to_string().contains("is an array"), "{e}");

    let e = broken("uint.fmu", |f| edit_xml(f, |x| x.replace("<Int32 ", "<UInt16 ")));
    assert!(e.to_string().contains("is UInt16"), "{e}");

    let e = broken("version.fmu", |f| edit_xml(f, |x| x.replacen("fmiVersion=\"3.0\"", "fmiVersion=\"1.0\"", 1)));
    assert!(matches!(e, ImportError::NotFmi2 { .. }), "{e:?}");

    // The hardened limits apply to 3.0 archives as to 2.0 ones.
    let limits = fmi2::import::Limits { max_model_description_bytes: 1000, ..Default::default() };
    let e = Fmu::open_with(helmsman::fmus::path3("CourseController").unwrap(), &limits).unwrap_err();
    assert!(matches!(e, ImportError::LimitExceeded { .. }), "{e:?}");
}

#[test]
fn fmi3_variables_keep_their_2_0_kinds_for_the_master() {
    let fmu = open3("CourseController");
    let md = fmu.model_description();
    let law = md.variable("law").unwrap();
    assert!(matches!(law.kind, VarKind::Integer { start: Some(1), .. }), "{law:?}");
    assert_eq!(law.causality, Causality::Parameter);
    assert!(matches!(md.variable("svm_enabled").unwrap().kind, VarKind::Boolean { start: Some(true) }));
    let time = md.variables.iter().find(|v| v.causality == Causality::Independent).unwrap();
    assert_eq!(time.name, "time");
}
