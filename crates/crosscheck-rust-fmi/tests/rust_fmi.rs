//! The project's FMUs through rust-fmi's `fmi` crate (0.8, FMI 2.0 import), an
//! importer written independently of ours (its own unzip, XML schema reader,
//! bindgen bindings and logger shim):
//!
//! - the paper scenario's closed loop, stepped in the Gauss-Seidel order of
//!   SPEC §8, reproduces the helmsman master (run in-process through our own
//!   importer) for laws 1–3 to 1e-12;
//! - for every FMU of the project, the modelDescription as the `fmi` crate reads it (GUID, variables,
//!   ModelStructure, capability flags, DefaultExperiment) matches the interface
//!   tables the FMUs are generated from, and the start values it reads back
//!   from a fresh instance are the declared ones.
//!
//! A missing FMU is a failure, never a skip.

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{self, Fmi2ModelDescription, ScalarVariableElement};
use fmi::traits::FmiImport;
use fmi2::{Kind, ModelInfo};
use helmsman::master::{FmuCache, System};
use helmsman::scenario::{Scenario, Value};

/// The three FMUs of the paper scenario's closed loop.
const LOOP: [&str; 3] = ["NomotoShip", "CourseController", "HeadingReference"];
const TOLERANCE: f64 = 1e-12;

/// The packaged `.fmu` of a model (fails when it was not built).
fn fmu_path(model: &str) -> PathBuf {
    let path = helmsman::fmus::path(model).unwrap_or_else(|| panic!("{model} is not one of the project's FMUs"));
    assert!(path.is_file(), "{} is missing: build the FMUs with `cargo build --release`", path.display());
    path
}

fn import(model: &str) -> Fmi2Import {
    let path = fmu_path(model);
    fmi::import::from_path(&path).unwrap_or_else(|e| panic!("fmi cannot import {}: {e}", path.display()))
}

fn table(model: &str) -> &'static ModelInfo {
    fmu_interface::all()
        .into_iter()
        .find(|i| i.model_identifier == model)
        .unwrap_or_else(|| panic!("no interface table for {model}"))
}

/// Value reference of a variable as the `fmi` crate read it.
fn vr(md: &Fmi2ModelDescription, name: &str) -> u32 {
    md.model_variable_by_name(name).unwrap_or_else(|e| panic!("{}: {e}", md.model_name)).value_reference
}

/// The attribute text of one of our enums (`CalculatedParameter` → `calculatedParameter`).
fn attr(debug: impl std::fmt::Debug) -> String {
    let s = format!("{debug:?}");
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => s,
    }
}

// --------------------------------------------------------------------------- (a) closed loop

/// One sample: time, ψ, r, δ, δ_c, ψ_d, r_d (the columns of `helmsman simulate`).
type Row = [f64; 7];

fn check<T>(what: &str, r: Result<T, impl std::fmt::Display>) -> T {
    r.unwrap_or_else(|e| panic!("{what}: {e}"))
}

/// The paper scenario stepped through the `fmi` crate: at every t_k read the
/// reference and plant outputs, set the controller inputs, read δ_c(t_k), set
/// the plant input, record, then step all three (SPEC §8).
fn closed_loop_with_fmi(law: i32) -> Vec<Row> {
    let (ship_imp, ctrl_imp, ref_imp) = (import("NomotoShip"), import("CourseController"), import("HeadingReference"));
    let (smd, cmd, rmd) = (ship_imp.model_description(), ctrl_imp.model_description(), ref_imp.model_description());
    let de = smd.default_experiment.as_ref().expect("NomotoShip has a DefaultExperiment");
    let (start, stop, step) = (de.start_time.unwrap(), de.stop_time.unwrap(), de.step_size.unwrap());
    let n = ((stop - start) / step).round() as usize;

    let ship_out = [vr(smd, "heading"), vr(smd, "yaw_rate"), vr(smd, "rudder_angle")];
    let ship_in = [vr(smd, "rudder_command")];
    let ref_out = [vr(rmd, "heading_desired"), vr(rmd, "yaw_rate_desired"), vr(rmd, "yaw_accel_desired")];
    let ctrl_in = ["heading_desired", "yaw_rate_desired", "yaw_accel_desired", "heading", "yaw_rate", "rudder_angle"]
        .map(|v| vr(cmd, v));
    let ctrl_out = [vr(cmd, "rudder_command")];
    let law_vr = vr(cmd, "law");

    let mut ship = check("instantiate ship", ship_imp.instantiate_cs("ship", false, true));
    let mut controller = check("instantiate controller", ctrl_imp.instantiate_cs("controller", false, true));
    let mut reference = check("instantiate reference", ref_imp.instantiate_cs("reference", false, true));
    for (name, inst) in [("ship", &mut ship), ("controller", &mut controller), ("reference", &mut reference)] {
        check(name, Common::setup_experiment(inst, None, start, Some(stop)));
        check(name, Common::enter_initialization_mode(inst));
    }
    check("set law", controller.set_integer(&[law_vr], &[law]));
    let all: [&mut InstanceCS; 3] = [&mut ship, &mut controller, &mut reference];
    for inst in all {
        check("exit initialization mode", Common::exit_initialization_mode(inst));
    }

    let mut rows = Vec::with_capacity(n + 1);
    let (mut plant, mut desired, mut command) = ([0.0; 3], [0.0; 3], [0.0; 1]);
    for k in 0..=n {
        let t = start + k as f64 * step;
        check("reference get", reference.get_real(&ref_out, &mut desired));
        check("ship get", ship.get_real(&ship_out, &mut plant));
        let inputs = [desired[0], desired[1], desired[2], plant[0], plant[1], plant[2]];
        check("controller set", controller.set_real(&ctrl_in, &inputs));
        check("controller get", controller.get_real(&ctrl_out, &mut command));
        check("ship set", ship.set_real(&ship_in, &command));
        rows.push([t, plant[0], plant[1], plant[2], command[0], desired[0], desired[1]]);
        if k == n {
            break;
        }
        check("ship step", ship.do_step(t, step, true));
        check("controller step", controller.do_step(t, step, true));
        check("reference step", reference.do_step(t, step, true));
    }
    for (name, inst) in [("ship", &mut ship), ("controller", &mut controller), ("reference", &mut reference)] {
        check(name, Common::terminate(inst));
    }
    rows
}

/// The same scenario through the helmsman master (our importer, Gauss-Seidel).
fn closed_loop_with_master(law: i32) -> Vec<Row> {
    let mut scenario = Scenario::paper();
    scenario.parameters.insert("controller.law".into(), Value::Int(law.into()));
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    for m in LOOP {
        fmu_path(m);
    }
    let mut system = check("helmsman master", System::new(&scenario, &mut cache, &[]));
    let mut rows = Vec::new();
    check("helmsman run", system.run(&[], |t, c| rows.push([t, c[0], c[1], c[2], c[3], c[4], c[5]])));
    rows
}

/// Largest |a − b| over all samples and columns (NaN counts as infinite).
fn max_difference(a: &[Row], b: &[Row]) -> f64 {
    assert_eq!(a.len(), b.len(), "different numbers of samples");
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, |m, d| if d.is_nan() { f64::INFINITY } else { m.max(d) })
}

#[test]
fn closed_loop_through_rust_fmi_reproduces_the_helmsman_master() {
    for law in 1..=3 {
        let theirs = closed_loop_with_fmi(law);
        let ours = closed_loop_with_master(law);
        assert_eq!(theirs.len(), 15001, "law {law}: 0..150 s in steps of 0.01 s");
        assert!(theirs.iter().flatten().all(|x| x.is_finite()), "law {law}: non-finite sample");
        let d = max_difference(&theirs, &ours);
        println!("law {law}: rust-fmi vs helmsman master, max |difference| = {d:e}");
        assert!(d <= TOLERANCE, "law {law}: rust-fmi and the helmsman master differ by {d:e}");
        // The loop really controls the ship: the heading follows the reference.
        let last = theirs.last().unwrap();
        assert!((last[1] - last[5]).abs() < 0.05, "law {law}: final heading error {}", last[1] - last[5]);
    }
}

// --------------------------------------------------------------------------- (b) modelDescription

#[test]
fn model_description_read_by_rust_fmi_matches_ours() {
    for (model, _) in helmsman::fmus::ALL {
        let imp = import(model);
        let md = imp.model_description();
        let info = table(model);
        let ours = check(model, fmi2::import::Fmu::open(fmu_path(model)));
        let ours = ours.model_description();

        assert_eq!(md.fmi_version, "2.0", "{model}");
        assert_eq!(md.model_name, model);
        assert_eq!(md.guid, info.guid(), "{model}: GUID differs from the one derived from the interface table");
        assert_eq!(md.guid, ours.guid, "{model}: GUID differs from what our importer reads");
        assert!(md.model_exchange.is_none(), "{model} must be Co-Simulation only");
        let cs = md.co_simulation.as_ref().unwrap_or_else(|| panic!("{model} has no CoSimulation element"));
        assert_eq!(cs.model_identifier, model);
        assert_eq!(cs.can_handle_variable_communication_step_size, Some(true), "{model}");
        assert_eq!(cs.can_get_and_set_fmu_state, Some(true), "{model}");
        assert_eq!(cs.can_serialize_fmu_state, Some(true), "{model}");
        assert_eq!(cs.can_be_instantiated_only_once_per_process, Some(false), "{model}");
        assert_eq!(cs.can_not_use_memory_management_functions, Some(true), "{model}");
        let de = md.default_experiment.as_ref().unwrap_or_else(|| panic!("{model} has no DefaultExperiment"));
        let want = info.default_experiment;
        assert_eq!(
            (de.start_time, de.stop_time, de.step_size),
            (Some(want.start_time), Some(want.stop_time), Some(want.step_size)),
            "{model}: DefaultExperiment"
        );

        let vars = &md.model_variables.variables;
        assert_eq!(vars.len(), info.variables.len(), "{model}: number of variables");
        for (v, t) in vars.iter().zip(info.variables) {
            let at = format!("{model}.{}", t.name);
            assert_eq!(v.name, t.name, "{model}: variable order");
            assert_eq!(v.value_reference, t.value_reference, "{at}: value reference");
            assert_eq!(v.causality.to_string(), attr(t.causality), "{at}: causality");
            let variability = v.variability.unwrap_or(schema::Variability::Continuous);
            assert_eq!(variability.to_string(), attr(t.variability), "{at}: variability");
            assert_eq!(v.initial.as_ref().map(|i| i.to_string()), t.initial.map(attr), "{at}: initial");
            match (&v.elem, t.kind) {
                (ScalarVariableElement::Real(r), Kind::Real { start, .. }) => {
                    assert_eq!(r.start.map(f64::to_bits), start.map(f64::to_bits), "{at}: start {:?}", r.start)
                }
                (ScalarVariableElement::Integer(i), Kind::Integer { start, .. }) => {
                    assert_eq!(i.start, start, "{at}: start")
                }
                (ScalarVariableElement::Boolean(b), Kind::Boolean { start }) => {
                    assert_eq!(b.start, start, "{at}: start")
                }
                (e, k) => panic!("{at}: type {e:?} in the XML, {k:?} in the table"),
            }
            // Our importer agrees on every variable too.
            let o = ours.variable(t.name).unwrap_or_else(|e| panic!("{at}: {e}"));
            assert_eq!(
                (o.value_reference, o.causality.as_str()),
                (v.value_reference, v.causality.to_string().as_str())
            );
        }

        // ModelStructure/Outputs: every output, with the same dependencies.
        let outputs = &md.model_structure.outputs.unknowns;
        assert_eq!(outputs.len(), ours.outputs.len(), "{model}: number of outputs");
        for (u, o) in outputs.iter().zip(&ours.outputs) {
            let name = &vars[u.index as usize - 1].name;
            assert_eq!(u.index as usize, o.variable + 1, "{model}: output {name}");
            assert_eq!(vars[u.index as usize - 1].causality, schema::Causality::Output, "{model}: {name}");
            let deps: Vec<usize> = o.dependencies.iter().flatten().map(|d| d.variable + 1).collect();
            assert_eq!(u.dependencies.iter().map(|d| *d as usize).collect::<Vec<_>>(), deps, "{model}: {name}");
            // In the table's terms: the value references of the inputs it depends on.
            let t = info.variables.iter().find(|t| t.name == name.as_str()).unwrap();
            let dep_vrs: Vec<u32> = u.dependencies.iter().map(|d| vars[*d as usize - 1].value_reference).collect();
            assert_eq!(dep_vrs, t.output_dependencies, "{model}: {name} dependencies");
        }
        let n_outputs = info.variables.iter().filter(|t| t.causality == fmi2::Causality::Output).count();
        assert_eq!(outputs.len(), n_outputs, "{model}: outputs in ModelStructure");
    }
}

#[test]
fn a_fresh_instance_read_through_rust_fmi_holds_the_declared_start_values() {
    for (model, _) in helmsman::fmus::ALL {
        let imp = import(model);
        let md = imp.model_description();
        let mut inst = check(model, imp.instantiate_cs("probe", false, true));
        assert_eq!(Common::get_version(&inst), "2.0", "{model}");
        assert_eq!(Common::get_types_platform(&inst), "default", "{model}");
        check(model, Common::setup_experiment(&mut inst, None, 0.0, Some(150.0)));
        check(model, Common::enter_initialization_mode(&mut inst));
        for v in &md.model_variables.variables {
            let at = format!("{model}.{}", v.name);
            match &v.elem {
                ScalarVariableElement::Real(r) if r.start.is_some() => {
                    let mut x = [f64::NAN];
                    check(&at, inst.get_real(&[v.value_reference], &mut x));
                    assert_eq!(x[0].to_bits(), r.start.unwrap().to_bits(), "{at}: {} vs {:?}", x[0], r.start);
                }
                ScalarVariableElement::Integer(i) if i.start.is_some() => {
                    let mut x = [i32::MIN];
                    check(&at, inst.get_integer(&[v.value_reference], &mut x));
                    assert_eq!(Some(x[0]), i.start, "{at}");
                }
                ScalarVariableElement::Boolean(b) if b.start.is_some() => {
                    let mut x = [-1];
                    check(&at, inst.get_boolean(&[v.value_reference], &mut x));
                    assert_eq!(Some(x[0] != 0), b.start, "{at}");
                }
                _ => {}
            }
        }
        check(model, Common::exit_initialization_mode(&mut inst));
        // One communication step through the fmi crate's CoSimulation trait.
        let step = md.default_experiment.as_ref().and_then(|d| d.step_size).unwrap_or(0.01);
        check(model, inst.do_step(0.0, step, true));
        check(model, Common::terminate(&mut inst));
    }
}
