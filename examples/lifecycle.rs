//! Whole lifecycles of every FMU through the FMI C ABI, over and over, for the
//! leak check (`scripts/leakcheck.sh` runs it under valgrind): per cycle and
//! FMU, instantiate → setup → initialize → steps with set/get → get, serialize,
//! deserialize, set, overwrite and free FMU states → a refused call (the error
//! path with its message) → reset → a second run → terminate → free; every
//! 10th cycle also a refused fmi2Instantiate (wrong GUID) and a refused second
//! fmi2FreeInstance (the freed instance's memory is quarantined, then released),
//! every 2500th a fresh load of the .fmu (unzip, dlopen, dlclose: the
//! quarantine is released on unload). The same lifecycle runs through the FMI
//! 3.0 interface of every FMI 3.0 archive (fmi3InstantiateCoSimulation …
//! fmi3FreeInstance, with the FMU states and a refused call), by the dlopen
//! harness of `fmi2_testkit::fmi3`.
//!
//!     cargo run --release --example lifecycle -- [cycles]    (default 1000)

use std::error::Error;

use fmi2::import::{Causality, Fmu, Instance, VarKind};
use fmi2_testkit::fmi3::{Fmu3, Inst3};
use fmi2_testkit::probe::{self, Guid, InstantiateArgs};

/// Real inputs and outputs of an FMU, by value reference.
fn reals(fmu: &Fmu, causality: Causality) -> Vec<u32> {
    let vars = &fmu.model_description().variables;
    let real = |v: &&fmi2::import::ScalarVariable| matches!(v.kind, VarKind::Real { .. });
    vars.iter().filter(real).filter(|v| v.causality == causality).map(|v| v.value_reference).collect()
}

fn run(i: &mut Instance, inputs: &[u32], outputs: &[u32], steps: usize, k: usize) -> Result<f64, Box<dyn Error>> {
    i.setup_experiment(None, 0.0, Some(150.0))?;
    i.enter_initialization_mode()?;
    i.exit_initialization_mode()?;
    let mut u = vec![0.0; inputs.len()];
    let mut y = vec![0.0; outputs.len()];
    let mut sum = 0.0;
    for s in 0..steps {
        for (n, x) in u.iter_mut().enumerate() {
            *x = 1e-3 * ((k + s + n) % 17) as f64;
        }
        i.set_real(inputs, &u)?;
        i.do_step(s as f64 * 0.01, 0.01, true)?;
        i.get_real(outputs, &mut y)?;
        sum += y.iter().sum::<f64>();
    }
    Ok(sum)
}

fn cycle(fmu: &Fmu, inputs: &[u32], outputs: &[u32], k: usize) -> Result<f64, Box<dyn Error>> {
    let mut i = fmu.instantiate("lifecycle", k.is_multiple_of(2))?;
    let mut sum = run(&mut i, inputs, outputs, 20, k)?;
    let mut state = i.get_fmu_state()?;
    let bytes = i.serialize_fmu_state(&state)?;
    let copy = i.deserialize_fmu_state(&bytes)?;
    i.do_step(0.2, 0.01, true)?;
    i.set_fmu_state(&copy)?;
    i.update_fmu_state(&mut state)?;
    i.free_fmu_state(state)?;
    // `copy` is not freed explicitly: dropping the instance frees it.
    i.do_step(-1.0, 0.01, true).expect_err("a refused call");
    i.take_messages();
    i.reset()?;
    sum += run(&mut i, inputs, outputs, 10, k)?;
    i.terminate()?;
    if k.is_multiple_of(10) {
        let wrong = InstantiateArgs { guid: Guid::Given("{not-this-fmu}"), ..Default::default() };
        assert!(!probe::instantiate_with(fmu, &wrong).created);
        let twice = probe::free_twice(fmu);
        assert!(twice.survivor_works && !twice.messages.is_empty(), "a second free: {twice:?}");
    }
    Ok(sum)
}

fn run3(i: &mut Inst3, inputs: &[u32], outputs: &[u32], steps: usize, k: usize) -> Result<f64, String> {
    let ok = |s: i32, what: &str| if s == 0 { Ok(()) } else { Err(format!("{what} returned {s}")) };
    ok(i.enter_init(0.0, Some(150.0)), "fmi3EnterInitializationMode")?;
    ok(i.exit_init(), "fmi3ExitInitializationMode")?;
    let mut sum = 0.0;
    for s in 0..steps {
        let u: Vec<f64> = (0..inputs.len()).map(|n| 1e-3 * ((k + s + n) % 17) as f64).collect();
        ok(i.set_f64(inputs, &u), "fmi3SetFloat64")?;
        ok(i.do_step(s as f64 * 0.01, 0.01).0, "fmi3DoStep")?;
        let (st, y) = i.get_f64(outputs);
        ok(st, "fmi3GetFloat64")?;
        sum += y.iter().sum::<f64>();
    }
    Ok(sum)
}

/// One FMI 3.0 lifecycle of the FMU, as `cycle` does for FMI 2.0.
fn cycle3(fmu: &Fmu3, inputs: &[u32], outputs: &[u32], k: usize) -> Result<f64, String> {
    let mut i = Inst3::new(fmu, "lifecycle3").ok_or("fmi3InstantiateCoSimulation failed")?;
    let mut sum = run3(&mut i, inputs, outputs, 20, k)?;
    let (st, state) = i.get_state();
    let (st2, bytes) = i.serialize(state);
    let (st3, copy) = i.deserialize(&bytes);
    if (st, st2, st3) != (0, 0, 0) {
        return Err(format!("FMU states: {st} {st2} {st3}"));
    }
    i.do_step(0.2, 0.01);
    if i.set_state(copy) != 0 || i.free_state(state) != 0 {
        return Err("fmi3SetFMUState or fmi3FreeFMUState failed".into());
    }
    // `copy` is not freed explicitly: fmi3FreeInstance frees it.
    if i.do_step(-1.0, 0.01).0 != 3 || i.take_messages().is_empty() {
        return Err("a refused fmi3DoStep was not refused with a message".into());
    }
    i.reset();
    sum += run3(&mut i, inputs, outputs, 10, k)?;
    i.terminate();
    if k.is_multiple_of(10) {
        let c = i.c;
        i.free();
        // SAFETY: a second free of a just-freed instance: quarantined, logged.
        unsafe { (fmu.f.fmi3FreeInstance)(c) };
        if i.take_messages().is_empty() {
            return Err("a second fmi3FreeInstance was not logged".into());
        }
    }
    Ok(sum)
}

fn main() -> Result<(), Box<dyn Error>> {
    let cycles: usize = match std::env::args().nth(1) {
        Some(a) => a.parse().map_err(|_| format!("cycles must be a number, not {a:?}"))?,
        None => 1000,
    };
    let open = || -> Result<Vec<Fmu>, Box<dyn Error>> {
        helmsman::fmus::ALL.iter().map(|(_, p)| Fmu::open(p).map_err(Into::into)).collect()
    };
    let mut fmus = open()?;
    let ports: Vec<(Vec<u32>, Vec<u32>)> =
        fmus.iter().map(|f| (reals(f, Causality::Input), reals(f, Causality::Output))).collect();
    let open3 = || -> Result<Vec<Fmu3>, Box<dyn Error>> {
        helmsman::fmus::ALL
            .iter()
            .map(|(id, _)| Fmu3::open(&helmsman::fmus::path3(id).unwrap_or_default()).map_err(Into::into))
            .collect()
    };
    let mut fmus3 = open3()?;
    let ports3: Vec<(Vec<u32>, Vec<u32>)> = fmus3
        .iter()
        .map(|f| {
            let of = |c: &str| f.vars.iter().filter(|v| v.ty == "Float64" && v.causality == c).map(|v| v.vr).collect();
            (of("input"), of("output"))
        })
        .collect();
    let mut checksum = 0.0;
    for k in 0..cycles {
        if k > 0 && k.is_multiple_of(2500) {
            fmus = open()?;
            fmus3 = open3()?;
        }
        for (fmu, (inputs, outputs)) in fmus.iter().zip(&ports) {
            checksum += cycle(fmu, inputs, outputs, k)?;
        }
        for (fmu, (inputs, outputs)) in fmus3.iter().zip(&ports3) {
            checksum += cycle3(fmu, inputs, outputs, k)?;
        }
    }
    for fmu in &fmus {
        assert_eq!(fmu.live_instances(), 0, "an instance outlived its cycle");
    }
    println!(
        "{cycles} lifecycles of {} FMUs through FMI 2.0 and of {} through FMI 3.0 done (checksum {checksum:.6e})",
        fmus.len(),
        fmus3.len()
    );
    Ok(())
}
