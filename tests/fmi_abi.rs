//! The built FMUs through their C ABI (loaded with `fmi2::import`, never linked):
//! NomotoShip's accuracy against an independent integration for fixed and
//! irregular communication steps, bit-identical replay from serialized states,
//! and the refusal of every bad input of SPEC §6 by every FMU.

use fmi2::import::{CallError, Fmu, Instance};
use fmi2_testkit::probe::{self, ArrayCall};

const DEG: f64 = std::f64::consts::PI / 180.0;
/// Every FMU of the project, from the one list.
const MODELS: [&str; helmsman::fmus::ALL.len()] = {
    let mut ids = [""; helmsman::fmus::ALL.len()];
    let mut i = 0;
    while i < ids.len() {
        ids[i] = helmsman::fmus::ALL[i].0;
        i += 1;
    }
    ids
};

fn open(id: &str) -> Fmu {
    Fmu::open(helmsman::fmus::path(id).unwrap()).unwrap_or_else(|e| panic!("{id}: {e}"))
}

fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.model_description().value_reference(name).unwrap()
}

/// An instance in step mode at t = 0 with its default (paper-scenario) values.
fn ready(fmu: &Fmu, setup: impl FnOnce(&mut Instance)) -> Instance {
    let mut i = fmu.instantiate("test", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    setup(&mut i);
    i.exit_initialization_mode().unwrap();
    i
}

fn assert_refused(r: Result<impl std::fmt::Debug, CallError>, needle: &str) {
    let e = r.expect_err("the call should have been refused");
    assert_eq!(e.status, fmi2::types::fmi2Status::fmi2Error, "{e}");
    let all = e.messages.join(" | ");
    assert!(all.contains(needle), "the logged message should mention {needle:?}, got: {all:?}");
}

// ---------------------------------------------------------------- accuracy

/// SPEC §1 written out again, independently of the models crate.
fn nomoto_rhs(x: [f64; 3], delta_c: f64) -> [f64; 3] {
    let (k, t, alpha, t_e, c_r) = (-0.95, 10.31, 81.75, 0.72, -2.0);
    let [_, r, d] = x;
    [r, (k * d - r - alpha * r * r * r - c_r * r) / t, (delta_c - d) / t_e]
}

/// Classical RK4 with steps of at most 1e-4 s from `t0` to `t1` (exactly).
fn fine(x: [f64; 3], t0: f64, t1: f64, delta_c: f64) -> [f64; 3] {
    let n = ((t1 - t0) / 1e-4).ceil().max(1.0) as usize;
    let h = (t1 - t0) / n as f64;
    let add = |a: [f64; 3], b: [f64; 3], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
    let mut x = x;
    for _ in 0..n {
        let k1 = nomoto_rhs(x, delta_c);
        let k2 = nomoto_rhs(add(x, k1, h / 2.0), delta_c);
        let k3 = nomoto_rhs(add(x, k2, h / 2.0), delta_c);
        let k4 = nomoto_rhs(add(x, k3, h), delta_c);
        for i in 0..3 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    x
}

/// Runs NomotoShip with a constant 5° rudder command over the given step
/// sizes and returns the largest heading error against [`fine`].
fn open_loop_error(steps: impl Iterator<Item = f64>) -> (f64, usize) {
    let fmu = open("NomotoShip");
    let cmd = 5.0 * DEG;
    let mut ship = ready(&fmu, |i| {
        i.set_real(&[vr(&fmu, "rudder_command")], &[cmd]).unwrap();
    });
    let outs = [vr(&fmu, "heading"), vr(&fmu, "yaw_rate"), vr(&fmu, "rudder_angle")];
    let mut x = [10.0 * DEG, 0.0, 0.0];
    let (mut t, mut worst, mut n) = (0.0f64, 0.0f64, 0);
    for h in steps {
        ship.do_step(t, h, true).unwrap();
        x = fine(x, t, t + h, cmd);
        t += h;
        let mut y = [0.0; 3];
        ship.get_real(&outs, &mut y).unwrap();
        worst = worst.max((y[0] - x[0]).abs());
        n += 1;
    }
    assert!((t - 30.0).abs() < 1e-9, "the steps should cover 0-30 s, covered {t}");
    (worst, n)
}

#[test]
fn open_loop_matches_an_independent_integration_with_fixed_steps() {
    let (err, n) = open_loop_error(std::iter::repeat_n(0.01, 3000));
    println!("fixed 0.01 s steps: max |heading error| = {err:.3e} rad over {n} steps");
    assert!(err < 1e-6, "heading error {err:e} rad");
}

#[test]
fn open_loop_matches_an_independent_integration_with_irregular_steps() {
    let pattern = [0.003, 0.017, 0.25, 1.0, 0.0071, 0.4, 0.05];
    let mut steps = Vec::new();
    let mut t = 0.0;
    for h in pattern.iter().cycle() {
        if t + h >= 30.0 {
            steps.push(30.0 - t);
            break;
        }
        steps.push(*h);
        t += h;
    }
    let (err, n) = open_loop_error(steps.into_iter());
    println!("irregular steps: max |heading error| = {err:.3e} rad over {n} steps");
    assert!(err < 1e-6, "heading error {err:e} rad");
}

// ---------------------------------------------------------------- replay

fn trajectory(i: &mut Instance, outs: &[u32], t0: f64, n: usize) -> Vec<u64> {
    let mut bits = Vec::new();
    let mut y = vec![0.0; outs.len()];
    for k in 0..n {
        i.do_step(t0 + k as f64 * 0.01, 0.01, true).unwrap();
        i.get_real(outs, &mut y).unwrap();
        bits.extend(y.iter().map(|v| v.to_bits()));
    }
    bits
}

#[test]
fn serialized_state_replays_bit_identically() {
    let fmu = open("NomotoShip");
    let outs = [vr(&fmu, "heading"), vr(&fmu, "yaw_rate"), vr(&fmu, "rudder_angle")];
    let cmd = vr(&fmu, "rudder_command");
    let mut ship = ready(&fmu, |_| {});
    ship.set_real(&[cmd], &[-3.0 * DEG]).unwrap();
    trajectory(&mut ship, &outs, 0.0, 1000);
    let state = ship.get_fmu_state().unwrap();
    let bytes = ship.serialize_fmu_state(&state).unwrap();
    let original = trajectory(&mut ship, &outs, 10.0, 2000);

    // Restored in the same instance, from the in-memory and the serialized state.
    ship.set_fmu_state(&state).unwrap();
    assert_eq!(trajectory(&mut ship, &outs, 10.0, 2000), original);
    let restored = ship.deserialize_fmu_state(&bytes).unwrap();
    ship.set_fmu_state(&restored).unwrap();
    assert_eq!(trajectory(&mut ship, &outs, 10.0, 2000), original);

    // And in a fresh instance: the blob carries everything, inputs included.
    let mut other = fmu.instantiate("other", false).unwrap();
    let s = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&s).unwrap();
    assert_eq!(trajectory(&mut other, &outs, 10.0, 2000), original);
}

// ---------------------------------------------------------------- bad input

/// The first Real input of an FMU (every FMU has one).
fn first_input(fmu: &Fmu) -> u32 {
    let v = fmu.model_description().variables.iter().find(|v| format!("{:?}", v.causality) == "Input").unwrap();
    v.value_reference
}

fn first_fixed_parameter(fmu: &Fmu) -> (u32, String) {
    let v = fmu
        .model_description()
        .variables
        .iter()
        .find(|v| format!("{:?}", v.causality) == "Parameter" && format!("{:?}", v.variability) == "Fixed")
        .unwrap();
    (v.value_reference, format!("{:?}", v.kind))
}

#[test]
fn unknown_and_mistyped_value_references_are_refused() {
    for id in MODELS {
        let fmu = open(id);
        let mut i = ready(&fmu, |_| {});
        assert_refused(i.get_real(&[9999], &mut [0.0]), "unknown Real value reference 9999");
        i.reset().unwrap();
        let mut i = ready(&fmu, |_| {});
        let real = first_input(&fmu);
        assert_refused(i.get_integer(&[real], &mut [0]), "not a Integer variable");
        let mut i = ready(&fmu, |_| {});
        assert_refused(i.set_real(&[12345], &[1.0]), "unknown");
        let mut i = ready(&fmu, |_| {});
        assert_refused(i.get_string(&[1]), "String");
    }
}

#[test]
fn non_finite_values_are_refused_and_change_nothing() {
    for id in MODELS {
        let fmu = open(id);
        let input = first_input(&fmu);
        let mut i = ready(&fmu, |_| {});
        i.set_real(&[input], &[0.25]).unwrap();
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            // A batch with one bad value applies none of them.
            assert_refused(i.set_real(&[input, input], &[0.5, bad]), "finite");
            let mut y = [0.0];
            i.get_real(&[input], &mut y).unwrap();
            assert_eq!(y[0], 0.25, "{id}: a refused set changed the value");
            // The refusal put the instance into the error state; reset recovers.
            assert_refused(i.do_step(0.0, 0.01, true), "not allowed in state 'error'");
            i.reset().unwrap();
            i.setup_experiment(None, 0.0, None).unwrap();
            i.enter_initialization_mode().unwrap();
            i.set_real(&[input], &[0.25]).unwrap();
            i.exit_initialization_mode().unwrap();
            i.do_step(0.0, 0.01, true).unwrap();
            i.reset().unwrap();
            i.setup_experiment(None, 0.0, None).unwrap();
            i.enter_initialization_mode().unwrap();
            i.set_real(&[input], &[0.25]).unwrap();
            i.exit_initialization_mode().unwrap();
        }
    }
}

#[test]
fn fixed_parameters_cannot_be_set_after_initialization() {
    for id in MODELS {
        let fmu = open(id);
        let (p, kind) = first_fixed_parameter(&fmu);
        let mut i = ready(&fmu, |_| {});
        let r = if kind.starts_with("Real") {
            i.set_real(&[p], &[1.0])
        } else if kind.starts_with("Integer") {
            i.set_integer(&[p], &[1])
        } else {
            i.set_boolean(&[p], &[true])
        };
        assert_refused(r, "fixed parameter");
    }
}

#[test]
fn bad_step_sizes_and_communication_points_are_refused() {
    for id in MODELS {
        let fmu = open(id);
        for h in [0.0, -0.01, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut i = ready(&fmu, |_| {});
            assert_refused(i.do_step(0.0, h, true), "communicationStepSize");
        }
        let mut i = ready(&fmu, |_| {});
        assert_refused(i.do_step(0.0, 1e300, true), "");
        let mut i = ready(&fmu, |_| {});
        i.do_step(0.0, 0.01, true).unwrap();
        assert_refused(i.do_step(0.5, 0.01, true), "is not the instance time");
        let mut i = ready(&fmu, |_| {});
        assert_refused(i.do_step(f64::NAN, 0.01, true), "not finite");
        // Round-off of accumulated times is not a mismatch.
        let mut i = ready(&fmu, |_| {});
        let mut t = 0.0;
        for _ in 0..1000 {
            i.do_step(t, 0.01, true).unwrap();
            t += 0.01;
        }
        i.do_step(10.0 + 1e-13, 0.01, true).unwrap();
    }
}

#[test]
fn calls_out_of_order_are_refused() {
    for id in MODELS {
        let fmu = open(id);
        let mut i = fmu.instantiate("order", false).unwrap();
        assert_refused(i.do_step(0.0, 0.01, true), "fmi2DoStep is not allowed in state 'instantiated'");
        let mut i = fmu.instantiate("order", false).unwrap();
        assert_refused(i.exit_initialization_mode(), "not allowed");
        let mut i = ready(&fmu, |_| {});
        assert_refused(i.setup_experiment(None, 0.0, None), "not allowed");
        let mut i = ready(&fmu, |_| {});
        i.terminate().unwrap();
        assert_refused(i.do_step(0.0, 0.01, true), "not allowed in state 'terminated'");
        let mut i = ready(&fmu, |_| {});
        assert_refused(i.cancel_step(), "never has an asynchronous step");
    }
}

#[test]
fn instantiate_refuses_a_wrong_guid_model_exchange_and_null_arguments() {
    for id in MODELS {
        let fmu = open(id);
        let ok = probe::instantiate(&fmu, Some("x"), 1, None, true);
        assert!(ok.created, "{id}: a correct instantiate failed: {:?}", ok.messages);
        let guid = probe::instantiate(&fmu, Some("x"), 1, Some("{00000000-0000-0000-0000-000000000000}"), true);
        assert!(!guid.created && guid.messages.join(" ").contains("does not match"), "{id}: {:?}", guid.messages);
        let me = probe::instantiate(&fmu, Some("x"), 0, None, true);
        assert!(!me.created && me.messages.join(" ").contains("Model Exchange"), "{id}: {:?}", me.messages);
        let odd = probe::instantiate(&fmu, Some("x"), 7, None, true);
        assert!(!odd.created, "{id}: fmuType 7 was accepted");
        let no_name = probe::instantiate(&fmu, None, 1, None, true);
        assert!(!no_name.created && no_name.messages.join(" ").contains("instanceName is NULL"), "{id}");
        assert!(!probe::instantiate(&fmu, Some("x"), 1, None, false).created, "{id}: NULL callbacks accepted");
    }
}

#[test]
fn null_pointers_are_refused() {
    for id in MODELS {
        let fmu = open(id);
        for (function, status) in probe::null_component(&fmu) {
            assert_eq!(status, 3, "{id}: {function}(NULL component) returned {status}");
        }
        let input = first_input(&fmu);
        let calls = [ArrayCall::GetReal, ArrayCall::SetReal];
        for call in calls {
            for (null_refs, null_values) in [(true, false), (false, true), (true, true)] {
                let mut i = ready(&fmu, |_| {});
                assert_eq!(probe::null_arrays(&mut i, call, 2, input, null_refs, null_values), 3, "{id} {call:?}");
                assert!(i.messages().iter().any(|m| m.message.contains("is NULL")), "{id} {call:?}: no message");
            }
            // n = 0 with NULL arrays is allowed.
            let mut i = ready(&fmu, |_| {});
            assert_eq!(probe::null_arrays(&mut i, call, 0, input, true, true), 0, "{id} {call:?} n = 0");
        }
        for call in [ArrayCall::GetInteger, ArrayCall::SetInteger, ArrayCall::GetBoolean, ArrayCall::SetBoolean] {
            let mut i = ready(&fmu, |_| {});
            assert_eq!(probe::null_arrays(&mut i, call, 0, 0, true, true), 0, "{id} {call:?} n = 0");
        }
        let mut i = ready(&fmu, |_| {});
        let state = i.get_fmu_state().unwrap();
        assert_eq!(probe::null_state_pointers(&mut i, &state), [3, 3, 3, 3], "{id}");
    }
}

#[test]
fn corrupt_and_foreign_serialized_states_are_refused() {
    let ship = open("NomotoShip");
    let ctl = open("CourseController");
    let mut a = ready(&ship, |_| {});
    a.do_step(0.0, 0.01, true).unwrap();
    let s = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&s).unwrap();
    let mut c = ready(&ctl, |_| {});
    let cs = c.get_fmu_state().unwrap();
    let foreign = c.serialize_fmu_state(&cs).unwrap();

    let mut cases: Vec<(String, Vec<u8>, &str)> = vec![
        ("empty".into(), vec![], "truncated"),
        ("truncated".into(), bytes[..bytes.len() / 2].to_vec(), "truncated"),
        ("one byte short".into(), bytes[..bytes.len() - 1].to_vec(), ""),
        ("not a state".into(), b"hello, world, this is not a state".to_vec(), "magic"),
        ("another FMU's state".into(), foreign, "belongs to FMU"),
    ];
    for pos in [0, 9, 11, 20, bytes.len() / 2, bytes.len() - 5, bytes.len() - 1] {
        let mut flipped = bytes.clone();
        flipped[pos] ^= 0x10;
        cases.push((format!("bit flipped at byte {pos}"), flipped, ""));
    }
    for (what, blob, needle) in cases {
        let mut i = ready(&ship, |_| {});
        assert_refused(i.deserialize_fmu_state(&blob).map(|_| ()), needle);
        println!("refused {what}");
    }
    // A state pointer of another instance (same FMU or another FMU) is refused.
    let mut b = ready(&ship, |_| {});
    assert_eq!(probe::set_foreign_state(&mut b, &s), 3);
    let mut b = ready(&ship, |_| {});
    assert_eq!(probe::set_foreign_state(&mut b, &cs), 3);
    // The intact blob still works.
    let mut b = ready(&ship, |_| {});
    let ok = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&ok).unwrap();
    b.do_step(0.01, 0.01, true).unwrap();
}

#[test]
fn model_specific_domains_are_refused_with_the_variable_named() {
    let ctl = open("CourseController");
    for (name, value, start) in
        [("sigma", 0.0, 0.4356), ("sigma", -1.0, 0.4356), ("T_E", 0.0, 0.72), ("k1", f64::NAN, 5.0)]
    {
        let mut i = ready(&ctl, |_| {});
        assert_refused(i.set_real_by_name(name, value), name);
        assert_eq!(i.get_real_by_name(name).unwrap(), start, "a refused {name} changed the value");
    }
    let mut i = ctl.instantiate("c", false).unwrap();
    assert_refused(i.set_integer_by_name("law", 7), "law");
    assert_eq!(i.get_integer_by_name("law").unwrap(), 1, "a refused law changed the value");
    let ship = open("NomotoShip");
    let mut i = ship.instantiate("s", false).unwrap();
    assert_refused(i.set_real_by_name("T", 0.0), "'T'");
    let mut i = ship.instantiate("s", false).unwrap();
    assert_refused(i.set_real_by_name("internal_step", 5.0), "range");
    let reference = open("HeadingReference");
    let mut i = reference.instantiate("r", false).unwrap();
    assert_refused(i.set_integer_by_name("mode", 6), "mode");
    let mariner = open("MarinerShip");
    let mut i = mariner.instantiate("m", false).unwrap();
    assert_refused(i.set_real_by_name("U0", 0.0), "'U0'");
    let mut i = mariner.instantiate("m", false).unwrap();
    assert_refused(i.set_real_by_name("rudder_limit", 2.0), "range");
    // A start rudder beyond the steering gear's limit is refused at initialization.
    let mut i = mariner.instantiate("m", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_real_by_name("rudder_angle_start", 45.0 * DEG).unwrap();
    assert_refused(i.exit_initialization_mode(), "rudder_limit");
}
