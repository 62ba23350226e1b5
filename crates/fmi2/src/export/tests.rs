//! In-process tests of the export layer through its generic functions (the
//! ones `export_fmu!` forwards to), on the tiny model of `test_model.rs`. With
//! the `import` feature the importer's C logger records what is logged, so the
//! messages are checked too.

use std::ptr;

use super::test_model::{self, Tiny};
use super::*;
use crate::model::Model;
use crate::types::*;

#[cfg(feature = "import")]
use crate::import::logger::Env;

/// One instance of the test model and (with `import`) its logger.
struct Fixture {
    c: fmi2Component,
    #[cfg(feature = "import")]
    env: std::ptr::NonNull<Env>,
}

impl Fixture {
    fn new() -> Self {
        #[cfg(feature = "import")]
        let env = Env::new_raw(c"tiny".into());
        #[cfg(feature = "import")]
        // SAFETY: `env` lives until the fixture is dropped, after the instance.
        let cb = unsafe { env.as_ref() }.callbacks;
        #[cfg(not(feature = "import"))]
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        let guid = std::ffi::CString::new(Tiny::INFO.guid()).unwrap();
        // SAFETY: every pointer is a live NUL-terminated string or the callbacks struct.
        let c = unsafe { instantiate::<Tiny>(c"tiny".as_ptr(), 1, guid.as_ptr(), c"file:///tmp".as_ptr(), &cb, 0, 0) };
        assert!(!c.is_null());
        Fixture {
            c,
            #[cfg(feature = "import")]
            env,
        }
    }

    /// An instance in `phase`, reached through the FMI calls.
    fn in_phase(phase: Phase) -> Self {
        let f = Fixture::new();
        // SAFETY (this block): live component; plain values.
        unsafe {
            match phase {
                Phase::Instantiated => {}
                Phase::InitializationMode => assert_eq!(enter_initialization_mode::<Tiny>(f.c), OK),
                Phase::StepComplete | Phase::Terminated => {
                    assert_eq!(enter_initialization_mode::<Tiny>(f.c), OK);
                    assert_eq!(exit_initialization_mode::<Tiny>(f.c), OK);
                    if phase == Phase::Terminated {
                        assert_eq!(terminate::<Tiny>(f.c), OK);
                    }
                }
                Phase::Error => assert_eq!(terminate::<Tiny>(f.c), ERR),
                Phase::Fatal => {
                    assert_eq!(enter_initialization_mode::<Tiny>(f.c), OK);
                    assert_eq!(exit_initialization_mode::<Tiny>(f.c), OK);
                    assert_eq!(do_step::<Tiny>(f.c, 0.0, test_model::PANIC_STEP, 1), fmi2Status::fmi2Fatal);
                }
            }
        }
        assert_eq!(f.look().phase, phase);
        f
    }

    fn look(&self) -> Inspection {
        // SAFETY: the component is live.
        unsafe { inspect::<Tiny>(self.c) }
    }

    /// The messages logged so far (None without the importer's logger).
    fn messages(&self) -> Option<Vec<String>> {
        #[cfg(feature = "import")]
        {
            // SAFETY: `env` is live.
            Some(unsafe { self.env.as_ref() }.texts_since(0))
        }
        #[cfg(not(feature = "import"))]
        None
    }

    fn last_message_contains(&self, needle: &str) {
        if let Some(m) = self.messages() {
            let last = m.last().cloned().unwrap_or_default();
            assert!(last.contains(needle), "expected a message with '{needle}', got {m:?}");
        }
    }

    fn set_reals(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: live component; arrays of the stated length.
        unsafe { set_real::<Tiny>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    fn get(&self, vr: u32) -> f64 {
        let mut v = [f64::NAN];
        // SAFETY: live component; arrays of one element.
        assert_eq!(unsafe { get_real::<Tiny>(self.c, &vr, 1, v.as_mut_ptr()) }, OK);
        v[0]
    }

    fn state(&self) -> fmi2FMUstate {
        let mut s = ptr::null_mut();
        // SAFETY: live component; `s` is a valid out-variable.
        assert_eq!(unsafe { get_fmu_state::<Tiny>(self.c, &mut s) }, OK);
        s
    }

    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0;
        // SAFETY: live component, live state, valid out-variable.
        assert_eq!(unsafe { serialized_fmu_state_size::<Tiny>(self.c, s, &mut n) }, OK);
        let mut buf = vec![0u8; n];
        // SAFETY: `buf` holds `n` writable bytes.
        assert_eq!(unsafe { serialize_fmu_state::<Tiny>(self.c, s, buf.as_mut_ptr().cast(), n) }, OK);
        buf
    }

    fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s = ptr::null_mut();
        // SAFETY: live component; `bytes` holds its length; `s` is a valid out-variable.
        let st = unsafe { deserialize_fmu_state::<Tiny>(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s) };
        (st, s)
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        // SAFETY: the component is live (or freed already, which is refused).
        unsafe { free_instance::<Tiny>(self.c) };
        #[cfg(feature = "import")]
        // SAFETY: the instance is freed; the quarantine may still hold it, but a
        // quarantined instance logs only on a second free, which no test makes
        // after this point.
        unsafe {
            Env::free(self.env)
        };
    }
}

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERR: fmi2Status = fmi2Status::fmi2Error;

const ALL_PHASES: [Phase; 6] = [
    Phase::Instantiated,
    Phase::InitializationMode,
    Phase::StepComplete,
    Phase::Terminated,
    Phase::Error,
    Phase::Fatal,
];

/// Every function against the standard's table (§4.2.4): allowed in a phase
/// means not refused for being in that phase.
#[test]
fn the_state_machine() {
    use Phase::*;
    type Call = unsafe fn(fmi2Component) -> fmi2Status;
    // SAFETY (these wrappers): called only with a live component.
    let table: [(&str, Call, &[Phase]); 10] = [
        ("setup", |c| unsafe { setup_experiment::<Tiny>(c, 0, 0.0, 0.0, 0, 0.0) }, &[Instantiated]),
        ("enter", |c| unsafe { enter_initialization_mode::<Tiny>(c) }, &[Instantiated]),
        ("exit", |c| unsafe { exit_initialization_mode::<Tiny>(c) }, &[InitializationMode]),
        ("terminate", |c| unsafe { terminate::<Tiny>(c) }, &[StepComplete]),
        ("step", |c| unsafe { do_step::<Tiny>(c, 0.0, 0.1, 1) }, &[StepComplete]),
        ("cancel", |c| unsafe { cancel_step::<Tiny>(c) }, &[]),
        (
            "get",
            |c| unsafe { get_real::<Tiny>(c, ptr::null(), 0, ptr::null_mut()) },
            &[InitializationMode, StepComplete, Terminated, Error],
        ),
        (
            "set",
            |c| unsafe { set_real::<Tiny>(c, ptr::null(), 0, ptr::null()) },
            &[Instantiated, InitializationMode, StepComplete],
        ),
        (
            "reset",
            |c| unsafe { reset::<Tiny>(c) },
            &[Instantiated, InitializationMode, StepComplete, Terminated, Error],
        ),
        (
            "debug logging",
            |c| unsafe { set_debug_logging::<Tiny>(c, 0, 0, ptr::null()) },
            &[Instantiated, InitializationMode, StepComplete, Terminated, Error],
        ),
    ];
    for (name, f, allowed) in table {
        for phase in ALL_PHASES {
            let fx = Fixture::in_phase(phase);
            // SAFETY: live component.
            let st = unsafe { f(fx.c) };
            if allowed.contains(&phase) {
                assert_eq!(st, OK, "{name} in {phase:?}");
            } else {
                assert_eq!(st, ERR, "{name} in {phase:?}");
                let after = if phase == Fatal { Fatal } else { Error };
                assert_eq!(fx.look().phase, after, "{name} refused in {phase:?}");
                if phase != Fatal && phase != Error {
                    fx.last_message_contains("is not allowed in state");
                }
            }
        }
    }
}

#[test]
fn transitions_of_a_whole_run() {
    let f = Fixture::new();
    assert_eq!(f.set_reals(&[test_model::GAIN, test_model::U], &[2.0, 0.5]), OK);
    // SAFETY (this block): live component; plain values.
    unsafe {
        assert_eq!(setup_experiment::<Tiny>(f.c, 0, 0.0, 1.0, 1, 10.0), OK);
        assert_eq!(enter_initialization_mode::<Tiny>(f.c), OK);
        assert_eq!(f.look().time, 1.0);
        assert_eq!(exit_initialization_mode::<Tiny>(f.c), OK);
        assert_eq!(do_step::<Tiny>(f.c, 1.0, 0.5, 1), OK);
        // Round-off of a master's running sum is tolerated, a real mismatch is not.
        assert_eq!(do_step::<Tiny>(f.c, 1.5 + 1e-13, 0.5, 1), OK);
    }
    assert_eq!(f.get(test_model::X), 2.0 * 0.5 * 1.0);
    assert_eq!(f.get(test_model::TIME), 1.5 + 1e-13 + 0.5);
    // SAFETY (this block): live component; plain values.
    unsafe {
        assert_eq!(do_step::<Tiny>(f.c, 2.5, 0.5, 1), ERR);
        f.last_message_contains("is not the instance time 2.0000000000001");
        assert_eq!(reset::<Tiny>(f.c), OK);
    }
    assert_eq!(f.look().phase, Phase::Instantiated);
    assert_eq!(f.get_after_reset(), (1.0, 0.0));
}

impl Fixture {
    fn get_after_reset(&self) -> (f64, f64) {
        // SAFETY: live component.
        unsafe { enter_initialization_mode::<Tiny>(self.c) };
        (self.get(test_model::GAIN), self.get(test_model::TIME))
    }
}

/// Each refused call changes nothing but the phase, and is logged.
#[test]
fn a_refusal_changes_nothing() {
    let cases: [(&str, &[u32], &[f64], &str); 6] = [
        ("out of range", &[test_model::U, test_model::GAIN], &[3.0, 11.0], "outside its range [-10, 10]"),
        ("NaN", &[test_model::U, test_model::U], &[1.0, f64::NAN], "values must be finite"),
        ("infinite", &[test_model::GAIN], &[f64::INFINITY], "values must be finite"),
        ("model domain", &[test_model::U, test_model::GAIN], &[1.0, 0.0], "the gain must not be zero"),
        ("unknown", &[test_model::U, 99], &[1.0, 1.0], "unknown Real value reference 99"),
        ("an output", &[test_model::U, test_model::X], &[1.0, 1.0], "'x' (output) cannot be set"),
    ];
    for (what, vrs, values, needle) in cases {
        let f = Fixture::in_phase(Phase::InitializationMode);
        let before = f.look();
        assert_eq!(f.set_reals(vrs, values), ERR, "{what}");
        let after = f.look();
        assert_eq!(after.phase, Phase::Error, "{what}");
        assert_eq!(after.state, before.state, "{what}: the instance changed");
        f.last_message_contains(needle);
    }
    // Fixed parameters after initialization; a NULL array; a mistyped
    // variable; a bad step: each on a fresh stepping instance.
    let v = [1];
    type Refused<'a> = (&'a str, &'a dyn Fn(&Fixture) -> fmi2Status);
    let stepping: [Refused; 4] = [
        ("fixed parameter", &|f| f.set_reals(&[test_model::GAIN], &[3.0])),
        // SAFETY: live component; NULL arrays with a count are what is refused.
        ("is NULL but 2 values were announced", &|f| unsafe { set_real::<Tiny>(f.c, ptr::null(), 2, ptr::null()) }),
        // SAFETY: arrays of one element.
        ("not a Integer variable", &|f| unsafe { set_integer::<Tiny>(f.c, &test_model::GAIN, 1, v.as_ptr()) }),
        // SAFETY: live component; plain values.
        ("must be finite and > 0", &|f| unsafe { do_step::<Tiny>(f.c, 0.0, -1.0, 1) }),
    ];
    for (needle, call) in stepping {
        let f = Fixture::in_phase(Phase::StepComplete);
        let before = f.look();
        assert_eq!(call(&f), ERR, "{needle}");
        assert_eq!(f.look().state, before.state, "{needle}: the instance changed");
        f.last_message_contains(needle);
    }
}

#[test]
fn an_accepted_step_size_is_checked_again_after_a_parameter_or_state_change() {
    let set_mode = |f: &Fixture, m: i32| {
        // SAFETY: live component; arrays of one element.
        unsafe { set_integer::<Tiny>(f.c, &test_model::MODE, 1, &m) }
    };
    // SAFETY (this block): live components; plain values.
    unsafe {
        // A tunable parameter that lowers the limit after a step size was accepted.
        let f = Fixture::in_phase(Phase::StepComplete);
        assert_eq!(set_mode(&f, 2), OK);
        assert_eq!(do_step::<Tiny>(f.c, 0.0, 150.0, 1), OK, "150 s is within mode 2's limit");
        assert_eq!(set_mode(&f, 1), OK);
        assert_eq!(do_step::<Tiny>(f.c, 150.0, 150.0, 1), ERR, "the cached acceptance outlived the parameter");
        f.last_message_contains("too long (limit 100 s)");

        // A restored state with the lower limit.
        let f = Fixture::in_phase(Phase::StepComplete);
        let saved = f.state();
        assert_eq!(set_mode(&f, 2), OK);
        assert_eq!(do_step::<Tiny>(f.c, 0.0, 150.0, 1), OK);
        assert_eq!(set_fmu_state::<Tiny>(f.c, saved), OK);
        assert_eq!(do_step::<Tiny>(f.c, 0.0, 150.0, 1), ERR, "the cached acceptance outlived the state");
        f.last_message_contains("too long (limit 100 s)");
    }
}

#[test]
fn a_panic_is_fatal_and_only_free_remains() {
    let f = Fixture::in_phase(Phase::Fatal);
    f.last_message_contains("internal error (panic: deliberate test panic)");
    // SAFETY: live component.
    assert_eq!(unsafe { reset::<Tiny>(f.c) }, ERR);
    assert_eq!(f.look().phase, Phase::Fatal);
}

#[test]
fn fmu_states_round_trip_and_corruption_is_refused() {
    let f = Fixture::in_phase(Phase::InitializationMode);
    assert_eq!(f.set_reals(&[test_model::U], &[0.25]), OK);
    // SAFETY (this block): live component; plain values.
    unsafe {
        assert_eq!(exit_initialization_mode::<Tiny>(f.c), OK);
        assert_eq!(do_step::<Tiny>(f.c, 0.0, 1.0, 1), OK);
    }
    let s = f.state();
    let blob = f.serialize(s);
    assert!(check_serialized::<Tiny>(&blob).is_none());
    let (st, back) = f.deserialize(&blob);
    assert_eq!(st, OK);
    assert_eq!(f.serialize(back), blob, "a state re-serializes to other bytes");
    // SAFETY (this block): live component; plain values; `s` is a live state.
    unsafe {
        assert_eq!(do_step::<Tiny>(f.c, 1.0, 1.0, 1), OK);
        assert_eq!(f.get(test_model::X), 0.5);
        assert_eq!(set_fmu_state::<Tiny>(f.c, back), OK);
    }
    assert_eq!((f.get(test_model::X), f.look().time), (0.25, 1.0));

    let before = f.look();
    for i in 0..blob.len() {
        let mut bad = blob.clone();
        bad[i] ^= 0x10;
        let (st, out) = f.deserialize(&bad);
        assert_eq!((st, out), (ERR, ptr::null_mut()), "byte {i} altered was accepted");
        assert_eq!(f.look().state, before.state);
        // SAFETY: `s` is a live state of this instance.
        assert_eq!(unsafe { set_fmu_state::<Tiny>(f.c, s) }, OK);
    }
    for n in [0, 7, 20, blob.len() - 1] {
        assert_eq!(f.deserialize(&blob[..n]).0, ERR, "truncated to {n}");
    }
    // A forged payload with a correct frame: a non-finite x after initialization.
    let mut snap = Tiny::instantiate();
    snap.x = f64::NAN;
    let forged = framing::frame(&Tiny::INFO.guid(), &forge(snap));
    assert!(check_serialized::<Tiny>(&forged).unwrap().contains("x is not finite"));
    // Another FMU's GUID.
    let foreign = framing::frame("{other}", framing::payload(&blob).unwrap());
    assert!(check_serialized::<Tiny>(&foreign).unwrap().contains("belongs to FMU {other}"));
}

/// The payload of a stepping state holding `model`.
fn forge(model: Tiny) -> Vec<u8> {
    let snap = state::Snapshot { model, phase: Phase::StepComplete, time: 0.0, start_time: 0.0, stop_time: None };
    postcard::to_stdvec(&snap).unwrap()
}

#[test]
fn states_of_other_instances_and_freed_ones_are_refused() {
    let a = Fixture::in_phase(Phase::StepComplete);
    let b = Fixture::in_phase(Phase::StepComplete);
    let theirs = b.state();
    let before = a.look();
    // SAFETY: live components; `theirs` is live but not `a`'s, which `a` must
    // see without using it.
    assert_eq!(unsafe { set_fmu_state::<Tiny>(a.c, theirs) }, ERR);
    a.last_message_contains("was not created by this instance");
    assert_eq!(a.look().state, before.state);
    let mut mine = a.state();
    let stale = mine;
    // SAFETY (this block): live component; `mine` is its state, then stale.
    unsafe {
        assert_eq!(free_fmu_state::<Tiny>(a.c, &mut mine), OK);
        assert!(mine.is_null());
        assert_eq!(set_fmu_state::<Tiny>(a.c, stale), ERR);
        let mut again = stale;
        assert_eq!(free_fmu_state::<Tiny>(a.c, &mut again), ERR);
    }
}

#[test]
fn a_second_free_is_refused_without_reading_the_memory_and_logged() {
    let f = Fixture::new();
    let addr = f.c as usize;
    let tag = instance::tag_of::<Tiny>();
    assert!(registry::is_live(addr, tag));
    // SAFETY: the live component, freed once here; the second free is what is tested.
    unsafe { free_instance::<Tiny>(f.c) };
    assert!(!registry::is_live(addr, tag) && registry::is_held(addr), "freed, kept in quarantine");
    // SAFETY: a stale pointer, which the layer must refuse (the fixture's drop
    // frees it a third time, refused too).
    unsafe { free_instance::<Tiny>(f.c) };
    if let Some(m) = f.messages() {
        assert_eq!(m.last().map(String::as_str), Some(instance::DOUBLE_FREE));
    }
    // Any other function on the freed component reads the cleared tag: refused.
    // SAFETY: the memory is quarantined, so reading its tag is sound.
    assert_eq!(unsafe { do_step::<Tiny>(f.c, 0.0, 0.1, 1) }, ERR);
    // A pointer that was never an instance is refused without being read: a
    // dangling, well-aligned address.
    let never = ptr::NonNull::<u64>::dangling().as_ptr().cast();
    // SAFETY: refused by the registry before any use.
    unsafe { free_instance::<Tiny>(never) };
    // The quarantine keeps the last QUARANTINE freed instances allocated, so
    // their addresses are not handed to new ones.
    let newer: Vec<Fixture> = (0..QUARANTINE).map(|_| Fixture::new()).collect();
    assert!(newer.iter().all(|n| n.c as usize != addr));
}

#[test]
fn a_step_size_taken_before_lets_no_bad_communication_point_through() {
    // The model's check of a step size is kept for the next steps
    // (`step_checked`); the communication point is tested every time.
    for (t, needle) in [
        (f64::NAN, "currentCommunicationPoint NaN is not finite"),
        (f64::INFINITY, "currentCommunicationPoint inf is not finite"),
        (f64::NEG_INFINITY, "currentCommunicationPoint -inf is not finite"),
        (0.05, "is not the instance time 0.1"),
    ] {
        let f = Fixture::in_phase(Phase::StepComplete);
        // SAFETY (this block): live component; plain values.
        unsafe {
            assert_eq!(do_step::<Tiny>(f.c, 0.0, 0.1, 1), OK);
            assert_eq!(do_step::<Tiny>(f.c, t, 0.1, 1), ERR, "t = {t}");
        }
        f.last_message_contains(needle);
        assert_eq!(f.look().time, 0.1, "a refused step changes nothing");
    }
    // Another step size after one taken is tested in full.
    for h in [f64::NAN, f64::INFINITY, 0.0, -0.1] {
        let f = Fixture::in_phase(Phase::StepComplete);
        // SAFETY (this block): live component; plain values.
        unsafe {
            assert_eq!(do_step::<Tiny>(f.c, 0.0, 0.1, 1), OK);
            assert_eq!(do_step::<Tiny>(f.c, 0.1, h, 1), ERR, "h = {h}");
        }
        f.last_message_contains(&format!("communicationStepSize {h} must be finite and > 0"));
        assert_eq!(f.look().time, 0.1, "a refused step changes nothing");
    }
}

#[test]
fn calls_while_stepping_are_traced_when_asked_and_untraced_calls_take_the_gate_again() {
    // The fast paths run only through the gate, which is shut while calls
    // are traced: every call then takes the general path and is logged.
    let (f, twin) = (Fixture::in_phase(Phase::StepComplete), Fixture::in_phase(Phase::StepComplete));
    let calls = |f: &Fixture| f.messages().map(|m| m.into_iter().filter(|s| s.starts_with("fmi2")).collect::<Vec<_>>());
    let cats = [c"logCalls".as_ptr()];
    // SAFETY: live component; one static category string.
    assert_eq!(unsafe { set_debug_logging::<Tiny>(f.c, 1, 1, cats.as_ptr()) }, OK);
    let mut t = 0.0;
    for (g, traced) in [(&f, true), (&twin, false)] {
        assert_eq!(g.set_reals(&[test_model::U], &[0.5]), OK);
        assert_eq!(g.get(test_model::U), 0.5);
        // SAFETY: live component; plain values.
        assert_eq!(unsafe { do_step::<Tiny>(g.c, 0.0, 0.1, 1) }, OK);
        if let Some(m) = calls(g).filter(|_| traced) {
            for call in ["fmi2SetReal(2=0.5)", "fmi2GetReal(nvr=1)", "fmi2DoStep(currentCommunicationPoint=0"] {
                assert!(m.iter().any(|s| s.starts_with(call)), "{call} not traced: {m:?}");
            }
        }
        t = g.look().time;
    }
    assert_eq!(f.get(test_model::X).to_bits(), twin.get(test_model::X).to_bits());
    // Switched off: nothing more is traced, and the results stay those of the twin.
    // SAFETY: live component; no categories.
    assert_eq!(unsafe { set_debug_logging::<Tiny>(f.c, 0, 0, ptr::null()) }, OK);
    let before = calls(&f);
    for g in [&f, &twin] {
        assert_eq!(g.set_reals(&[test_model::U], &[0.25]), OK);
        // SAFETY: live component; plain values.
        assert_eq!(unsafe { do_step::<Tiny>(g.c, t, 0.1, 1) }, OK);
    }
    assert_eq!(calls(&f), before);
    assert_eq!(f.get(test_model::X).to_bits(), twin.get(test_model::X).to_bits());
    assert_eq!(f.look().phase, Phase::StepComplete);
}

#[test]
fn setup_and_logging_arguments() {
    let f = Fixture::new();
    // SAFETY (this block): live component; plain values and static strings.
    unsafe {
        assert_eq!(setup_experiment::<Tiny>(f.c, 0, 0.0, f64::NAN, 0, 0.0), ERR);
        f.last_message_contains("startTime NaN is not finite");
        assert_eq!(reset::<Tiny>(f.c), OK);
        assert_eq!(setup_experiment::<Tiny>(f.c, 0, 0.0, 5.0, 1, 1.0), ERR);
        f.last_message_contains("stopTime 1 is not a finite time after startTime 5");
        assert_eq!(reset::<Tiny>(f.c), OK);
        let cats = [c"logCalls".as_ptr(), c"logBogus".as_ptr()];
        assert_eq!(set_debug_logging::<Tiny>(f.c, 1, 2, cats.as_ptr()), ERR);
        f.last_message_contains("unknown log category 'logBogus'");
    }
}

/// The FMI 3.0 face of the layer on the tiny model: the lifecycle, the
/// out-arguments of fmi3DoStep, counts, the Boolean byte, the instance tags
/// of the two versions, and the log callback.
mod fmi3_face {
    use std::ffi::{CStr, c_void};
    use std::sync::Mutex;

    use super::test_model::{self, Tiny};
    use crate::export::fmi3 as y;
    use crate::export::{Phase, inspect};
    use crate::model::Model;
    use crate::types3::*;

    static LOG: Mutex<Vec<(i32, String)>> = Mutex::new(Vec::new());

    unsafe extern "C" fn record(_: *mut c_void, status: fmi3StatusC, _: fmi3String, message: fmi3String) {
        // SAFETY: the layer passes a NUL-terminated message.
        let m = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
        LOG.lock().unwrap().push((status, m));
    }

    fn instance() -> fmi3Instance {
        let token = std::ffi::CString::new(Tiny::INFO.instantiation_token()).unwrap();
        // SAFETY: live strings and callback.
        let c = unsafe {
            y::instantiate_co_simulation::<Tiny>(
                c"t3".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                0,
                0,
                0,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(record),
                None,
            )
        };
        assert!(!c.is_null());
        c
    }

    #[test]
    fn lifecycle_step_out_arguments_and_counts() {
        let c = instance();
        let (u, x, flag) = (test_model::U, test_model::X, test_model::FLAG);
        // SAFETY (this block): a live instance; arrays and out-variables of the stated sizes.
        unsafe {
            assert_eq!(y::enter_initialization_mode::<Tiny>(c, 1, 1e-6, 2.0, 1, 3.0), 0);
            assert_eq!(y::set_float64::<Tiny>(c, &u, 1, &0.5, 1), 0);
            assert_eq!(y::exit_initialization_mode::<Tiny>(c), 0);
            let (mut e, mut t, mut r, mut last) = (9u8, 9u8, 9u8, 0.0);
            assert_eq!(y::do_step::<Tiny>(c, 2.0, 0.25, 1, &mut e, &mut t, &mut r, &mut last), 0);
            assert_eq!((e, t, r, last), (0, 0, 0, 2.25));
            let mut v = [0.0];
            assert_eq!(y::get_float64::<Tiny>(c, &x, 1, v.as_mut_ptr(), 1), 0);
            assert_eq!(v[0], 0.125, "x' = gain·u = 0.5 over 0.25 s");
            // nValues must equal the number of value references.
            let before = inspect::<Tiny>(c).state;
            assert_eq!(y::get_float64::<Tiny>(c, &x, 1, v.as_mut_ptr(), 0), 3);
            assert!(LOG.lock().unwrap().iter().any(|(s, m)| *s == 3 && m.contains("nValues = 0")));
            assert_eq!(inspect::<Tiny>(c).phase, Phase::Error);
            assert_eq!(inspect::<Tiny>(c).state, before);
            assert_eq!(y::reset::<Tiny>(c), 0);
            // A Boolean byte other than 0 and 1 is true, never undefined behaviour.
            assert_eq!(y::set_boolean::<Tiny>(c, &flag, 1, &7u8, 1), 0);
            let mut b = [9u8];
            assert_eq!(y::enter_initialization_mode::<Tiny>(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(y::get_boolean::<Tiny>(c, &flag, 1, b.as_mut_ptr(), 1), 0);
            assert_eq!(b[0], 1);
            // A bad tolerance is refused; the instance is unchanged but for the phase.
            assert_eq!(y::reset::<Tiny>(c), 0);
            assert_eq!(y::enter_initialization_mode::<Tiny>(c, 1, f64::NAN, 0.0, 0, 0.0), 3);
            y::free_instance::<Tiny>(c);
        }
    }

    #[test]
    fn the_two_versions_refuse_each_others_instances() {
        let c = instance();
        // SAFETY (this block): a live FMI 3.0 instance given to FMI 2.0 functions, which check its tag.
        unsafe {
            assert_eq!(crate::export::enter_initialization_mode::<Tiny>(c), crate::types::fmi2Status::fmi2Error);
            crate::export::free_instance::<Tiny>(c);
            assert_eq!(inspect::<Tiny>(c).phase, Phase::Instantiated, "fmi2FreeInstance freed an FMI 3.0 instance");
            assert_eq!(y::unsupported::<Tiny>(c, "fmi3EnterEventMode", y::Unsupported::EventMode), 3);
            assert!(
                LOG.lock().unwrap().iter().any(|(_, m)| m.contains("fmi3EnterEventMode: this FMU has no Event Mode"))
            );
            y::free_instance::<Tiny>(c);
        }
    }
}
