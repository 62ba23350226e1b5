//! A tiny Co-Simulation FMU written in Rust (`x' = u`), called through the same
//! function pointers a loaded library would give, to test [`Instance`].

use std::ffi::{CStr, CString, c_char, c_int};
use std::ptr;

use crate::import::functions::RawStatus;
use crate::import::*;
use crate::types::*;

const OK: RawStatus = 0;
const WARNING: RawStatus = 1;
const ERROR: RawStatus = 3;
const GUID: &CStr = c"{mock-guid}";

const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Mock" guid="{mock-guid}">
  <CoSimulation modelIdentifier="Mock" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="parameter" variability="tunable"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="flag" valueReference="3" causality="parameter" variability="tunable"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="4" causality="parameter" variability="tunable"><String start=""/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

struct Mock {
    callbacks: fmi2CallbackFunctions,
    resource: String,
    x: f64,
    u: f64,
    n: i32,
    flag: bool,
    label: CString,
    time: f64,
}

/// The component as a mock.
unsafe fn mock<'a>(c: fmi2Component) -> &'a mut Mock {
    // SAFETY: every component handed out is a leaked Box<Mock>, used by one
    // thread at a time.
    unsafe { &mut *c.cast::<Mock>() }
}

fn log_to(callbacks: &fmi2CallbackFunctions, status: fmi2Status, msg: &str) {
    let msg = CString::new(msg).unwrap();
    // SAFETY: the importer's logger, with "%s" and one string argument.
    unsafe {
        (callbacks.logger.unwrap())(
            callbacks.componentEnvironment,
            c"mock".as_ptr(),
            status,
            c"logStatusError".as_ptr(),
            c"%s".as_ptr(),
            msg.as_ptr(),
        )
    };
}

fn log(m: &Mock, msg: &str) -> RawStatus {
    log_to(&m.callbacks, fmi2Status::fmi2Error, msg);
    ERROR
}

unsafe extern "C" fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

unsafe extern "C" fn version() -> *const c_char {
    c"2.0".as_ptr()
}

unsafe extern "C" fn set_debug_logging(
    _: fmi2Component,
    _: fmi2Boolean,
    n: usize,
    cats: *const fmi2String,
) -> RawStatus {
    // SAFETY: the importer passes `n` valid strings.
    let first = if n > 0 { unsafe { CStr::from_ptr(*cats) }.to_str().unwrap() } else { "" };
    if first == "bad" { ERROR } else { OK }
}

unsafe extern "C" fn instantiate(
    _name: fmi2String,
    kind: c_int,
    guid: fmi2String,
    resource: fmi2String,
    callbacks: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    _logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: the importer passes valid pointers.
    let (callbacks, guid, resource) =
        unsafe { (*callbacks, CStr::from_ptr(guid), CStr::from_ptr(resource).to_str().unwrap().to_owned()) };
    if guid != GUID || kind != fmi2Type::fmi2CoSimulation as c_int {
        log_to(&callbacks, fmi2Status::fmi2Error, &format!("wrong fmuGUID {guid:?}"));
        return ptr::null_mut();
    }
    let m = Mock { callbacks, resource, x: 0.0, u: 0.0, n: 0, flag: false, label: CString::default(), time: 0.0 };
    Box::into_raw(Box::new(m)).cast()
}

unsafe extern "C" fn free_instance(c: fmi2Component) {
    // SAFETY: made by `instantiate`, freed once.
    drop(unsafe { Box::from_raw(c.cast::<Mock>()) });
}

unsafe extern "C" fn setup_experiment(
    c: fmi2Component,
    _: fmi2Boolean,
    _: f64,
    start: f64,
    _: fmi2Boolean,
    _: f64,
) -> RawStatus {
    // SAFETY: a live mock.
    unsafe { mock(c) }.time = start;
    OK
}

unsafe extern "C" fn ok(_: fmi2Component) -> RawStatus {
    OK
}

unsafe extern "C" fn reset(c: fmi2Component) -> RawStatus {
    // SAFETY: a live mock.
    let m = unsafe { mock(c) };
    m.x = 0.0;
    m.time = 0.0;
    OK
}

unsafe extern "C" fn cancel(c: fmi2Component) -> RawStatus {
    // SAFETY: a live mock.
    log(unsafe { mock(c) }, "fmi2CancelStep: no asynchronous step to cancel")
}

unsafe extern "C" fn get_real(c: fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` elements.
    let (m, vr, v) = unsafe { (mock(c), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, n)) };
    for (r, out) in vr.iter().zip(v) {
        *out = match r {
            0 => m.x,
            1 => m.u,
            _ => return log(m, &format!("fmi2GetReal: unknown value reference {r}")),
        };
    }
    OK
}

unsafe extern "C" fn set_real(c: fmi2Component, vr: *const u32, n: usize, v: *const f64) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` elements.
    let (m, vr, v) = unsafe { (mock(c), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, n)) };
    for (r, val) in vr.iter().zip(v) {
        match r {
            1 if val.is_finite() => m.u = *val,
            1 => return log(m, &format!("fmi2SetReal: u = {val} is not finite")),
            _ => return log(m, &format!("fmi2SetReal: value reference {r} cannot be set")),
        }
    }
    OK
}

unsafe extern "C" fn get_integer(c: fmi2Component, vr: *const u32, n: usize, v: *mut i32) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` elements.
    let (m, vr, v) = unsafe { (mock(c), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, n)) };
    for (r, out) in vr.iter().zip(v) {
        if *r != 2 {
            return log(m, &format!("fmi2GetInteger: unknown value reference {r}"));
        }
        *out = m.n;
    }
    OK
}

unsafe extern "C" fn set_integer(c: fmi2Component, vr: *const u32, n: usize, v: *const i32) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` elements.
    let (m, vr, v) = unsafe { (mock(c), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, n)) };
    for (r, val) in vr.iter().zip(v) {
        if *r != 2 {
            return log(m, &format!("fmi2SetInteger: unknown value reference {r}"));
        }
        m.n = *val;
    }
    OK
}

unsafe extern "C" fn get_boolean(c: fmi2Component, vr: *const u32, n: usize, v: *mut fmi2Boolean) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` elements.
    let (m, v) = unsafe { (mock(c), std::slice::from_raw_parts_mut(v, n)) };
    let _ = vr;
    v.fill(if m.flag { 7 } else { FMI2_FALSE }); // any non-zero is true
    OK
}

unsafe extern "C" fn set_boolean(c: fmi2Component, vr: *const u32, n: usize, v: *const fmi2Boolean) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` elements.
    let (m, v) = unsafe { (mock(c), std::slice::from_raw_parts(v, n)) };
    let _ = vr;
    if let Some(b) = v.last() {
        m.flag = *b != FMI2_FALSE;
    }
    OK
}

unsafe extern "C" fn get_string(c: fmi2Component, _: *const u32, n: usize, v: *mut fmi2String) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` elements.
    let (m, v) = unsafe { (mock(c), std::slice::from_raw_parts_mut(v, n)) };
    v.fill(m.label.as_ptr());
    OK
}

unsafe extern "C" fn set_string(c: fmi2Component, _: *const u32, n: usize, v: *const fmi2String) -> RawStatus {
    // SAFETY: a live mock; arrays of `n` valid strings.
    let (m, v) = unsafe { (mock(c), std::slice::from_raw_parts(v, n)) };
    if let Some(s) = v.last() {
        // SAFETY: a valid string, copied.
        m.label = unsafe { CStr::from_ptr(*s) }.to_owned();
    }
    OK
}

type State = [f64; 3];

unsafe extern "C" fn get_state(c: fmi2Component, s: *mut fmi2FMUstate) -> RawStatus {
    // SAFETY: a live mock; `s` is a valid out-parameter holding NULL or a state of ours.
    unsafe {
        let m = mock(c);
        let value = [m.x, m.u, m.time];
        if (*s).is_null() {
            *s = Box::into_raw(Box::new(value)).cast();
        } else {
            *(*s).cast::<State>() = value;
        }
    }
    OK
}

unsafe extern "C" fn set_state(c: fmi2Component, s: fmi2FMUstate) -> RawStatus {
    // SAFETY: a live mock and a state of ours.
    unsafe {
        let m = mock(c);
        [m.x, m.u, m.time] = *s.cast::<State>();
    }
    OK
}

unsafe extern "C" fn free_state(_: fmi2Component, s: *mut fmi2FMUstate) -> RawStatus {
    // SAFETY: a state of ours, freed once.
    unsafe {
        drop(Box::from_raw((*s).cast::<State>()));
        *s = ptr::null_mut();
    }
    FREED.with(|f| f.set(f.get() + 1));
    OK
}

thread_local! {
    static FREED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

unsafe extern "C" fn state_size(_: fmi2Component, _: fmi2FMUstate, size: *mut usize) -> RawStatus {
    // SAFETY: a valid out-parameter.
    unsafe { *size = size_of::<State>() };
    OK
}

unsafe extern "C" fn serialize(_: fmi2Component, s: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> RawStatus {
    assert_eq!(size, size_of::<State>());
    // SAFETY: a state of ours and a buffer of `size` bytes.
    unsafe { ptr::copy_nonoverlapping(s.cast::<u8>(), bytes.cast::<u8>(), size) };
    OK
}

unsafe extern "C" fn deserialize(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> RawStatus {
    if size != size_of::<State>() {
        // SAFETY: a live mock.
        return log(unsafe { mock(c) }, &format!("corrupt FMU state: {size} bytes instead of 24"));
    }
    let mut value: State = [0.0; 3];
    // SAFETY: `bytes` holds `size` bytes; `s` is a valid out-parameter.
    unsafe {
        ptr::copy_nonoverlapping(bytes.cast::<u8>(), value.as_mut_ptr().cast::<u8>(), size);
        *s = Box::into_raw(Box::new(value)).cast();
    }
    OK
}

unsafe extern "C" fn directional(
    _: fmi2Component,
    _: *const u32,
    nu: usize,
    _: *const u32,
    nk: usize,
    dk: *const f64,
    du: *mut f64,
) -> RawStatus {
    // SAFETY: arrays of the given lengths.
    let (dk, du) = unsafe { (std::slice::from_raw_parts(dk, nk), std::slice::from_raw_parts_mut(du, nu)) };
    du.fill(dk.iter().sum());
    OK
}

unsafe extern "C" fn input_derivatives(
    c: fmi2Component,
    _: *const u32,
    _: usize,
    _: *const i32,
    _: *const f64,
) -> RawStatus {
    // SAFETY: a live mock.
    log(unsafe { mock(c) }, "fmi2SetRealInputDerivatives: not supported")
}

unsafe extern "C" fn output_derivatives(
    c: fmi2Component,
    _: *const u32,
    _: usize,
    _: *const i32,
    _: *mut f64,
) -> RawStatus {
    // SAFETY: a live mock.
    log(unsafe { mock(c) }, "fmi2GetRealOutputDerivatives: not supported")
}

unsafe extern "C" fn do_step(c: fmi2Component, t: f64, h: f64, _: fmi2Boolean) -> RawStatus {
    // SAFETY: a live mock.
    let m = unsafe { mock(c) };
    if h.is_nan() || h <= 0.0 {
        return log(m, &format!("fmi2DoStep: communicationStepSize = {h} must be > 0"));
    }
    if (t - m.time).abs() > 1e-9 {
        return log(m, &format!("fmi2DoStep: currentCommunicationPoint = {t} is not the time {}", m.time));
    }
    m.x += m.u * h;
    m.time += h;
    if h > 100.0 {
        log_to(&m.callbacks, fmi2Status::fmi2Warning, "a very long step");
        return WARNING;
    }
    OK
}

unsafe extern "C" fn get_status(_: fmi2Component, _: c_int, v: *mut RawStatus) -> RawStatus {
    // SAFETY: a valid out-parameter.
    unsafe { *v = 42 }; // not an fmi2Status
    OK
}

unsafe extern "C" fn real_status(c: fmi2Component, _: c_int, v: *mut f64) -> RawStatus {
    // SAFETY: a live mock and a valid out-parameter.
    unsafe { *v = mock(c).time };
    OK
}

unsafe extern "C" fn integer_status(_: fmi2Component, _: c_int, _: *mut i32) -> RawStatus {
    9 // not an fmi2Status
}

unsafe extern "C" fn boolean_status(_: fmi2Component, _: c_int, v: *mut fmi2Boolean) -> RawStatus {
    // SAFETY: a valid out-parameter.
    unsafe { *v = FMI2_TRUE };
    OK
}

unsafe extern "C" fn string_status(_: fmi2Component, _: c_int, v: *mut fmi2String) -> RawStatus {
    // SAFETY: a valid out-parameter.
    unsafe { *v = c"idle".as_ptr() };
    OK
}

fn functions() -> Functions {
    Functions {
        fmi2GetTypesPlatform: types_platform,
        fmi2GetVersion: version,
        fmi2SetDebugLogging: set_debug_logging,
        fmi2Instantiate: instantiate,
        fmi2FreeInstance: free_instance,
        fmi2SetupExperiment: setup_experiment,
        fmi2EnterInitializationMode: ok,
        fmi2ExitInitializationMode: ok,
        fmi2Terminate: ok,
        fmi2Reset: reset,
        fmi2GetReal: get_real,
        fmi2GetInteger: get_integer,
        fmi2GetBoolean: get_boolean,
        fmi2GetString: get_string,
        fmi2SetReal: set_real,
        fmi2SetInteger: set_integer,
        fmi2SetBoolean: set_boolean,
        fmi2SetString: set_string,
        fmi2GetFMUstate: get_state,
        fmi2SetFMUstate: set_state,
        fmi2FreeFMUstate: free_state,
        fmi2SerializedFMUstateSize: state_size,
        fmi2SerializeFMUstate: serialize,
        fmi2DeSerializeFMUstate: deserialize,
        fmi2GetDirectionalDerivative: directional,
        fmi2SetRealInputDerivatives: input_derivatives,
        fmi2GetRealOutputDerivatives: output_derivatives,
        fmi2DoStep: do_step,
        fmi2CancelStep: cancel,
        fmi2GetStatus: get_status,
        fmi2GetRealStatus: real_status,
        fmi2GetIntegerStatus: integer_status,
        fmi2GetBooleanStatus: boolean_status,
        fmi2GetStringStatus: string_status,
    }
}

fn mock_fmu(xml: &str) -> Fmu {
    let md = ModelDescription::parse(xml).unwrap();
    Fmu::from_functions(md, functions(), std::path::PathBuf::from("/tmp/mock dir"))
}

#[test]
fn instance_lifecycle_and_values() {
    let fmu = mock_fmu(XML);
    assert_eq!(fmu.types_platform(), "default");
    assert_eq!(fmu.resource_uri(), "file:///tmp/mock%20dir/resources");
    let mut inst = fmu.instantiate("m1", true).unwrap();
    assert_eq!(inst.name(), "m1");
    assert_eq!(fmu.live_instances(), 1);
    // SAFETY: the component is the mock's.
    assert_eq!(unsafe { mock(inst.component()) }.resource, "file:///tmp/mock%20dir/resources");

    assert_eq!(inst.set_debug_logging(true, &[]), Ok(Fmi2Ok::Ok));
    assert!(inst.set_debug_logging(true, &["bad"]).is_err());
    inst.setup_experiment(None, 1.0, Some(10.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[1], &[2.0]).unwrap();
    inst.exit_initialization_mode().unwrap();
    for k in 0..10 {
        assert_eq!(inst.do_step(1.0 + f64::from(k) * 0.1, 0.1, true), Ok(Fmi2Ok::Ok));
    }
    let mut v = [0.0; 2];
    inst.get_real(&[0, 1], &mut v).unwrap();
    assert!((v[0] - 2.0).abs() < 1e-12 && v[1] == 2.0, "{v:?}");
    assert!((inst.get_real_status(fmi2StatusKind::fmi2LastSuccessfulTime).unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(inst.get_real_by_name("u"), Ok(2.0));
    inst.set_real_by_name("u", 0.5).unwrap();

    inst.set_integer_by_name("n", 7).unwrap();
    assert_eq!(inst.get_integer_by_name("n"), Ok(7));
    inst.set_boolean_by_name("flag", true).unwrap();
    assert_eq!(inst.get_boolean_by_name("flag"), Ok(true));
    let mut many = vec![false; 40];
    inst.get_boolean(&[3; 40], &mut many).unwrap();
    assert!(many.iter().all(|b| *b));
    inst.set_string_by_name("label", "héllo").unwrap();
    assert_eq!(inst.get_string_by_name("label").as_deref(), Ok("héllo"));
    assert_eq!(inst.get_string(&[4, 4]).unwrap(), ["héllo", "héllo"]);

    let mut dv = [0.0; 2];
    inst.get_directional_derivative(&[0, 0], &[1], &[3.0], &mut dv).unwrap();
    assert_eq!(dv, [3.0, 3.0]);
    assert!(inst.get_boolean_status(fmi2StatusKind::fmi2Terminated).unwrap());
    assert_eq!(inst.get_string_status(fmi2StatusKind::fmi2PendingStatus).unwrap(), "idle");

    // A warning is success, with the message kept.
    let t = inst.get_real_status(fmi2StatusKind::fmi2LastSuccessfulTime).unwrap();
    assert_eq!(inst.do_step(t, 200.0, true), Ok(Fmi2Ok::Warning));
    let last = inst.messages().pop().unwrap();
    assert_eq!((last.status, last.message.as_str()), (fmi2Status::fmi2Warning, "a very long step"));

    inst.terminate().unwrap();
    inst.reset().unwrap();
    drop(inst);
    assert_eq!(fmu.live_instances(), 0);
}

#[test]
fn failures_carry_the_logged_messages() {
    let fmu = mock_fmu(XML);
    let mut inst = fmu.instantiate("m2", true).unwrap();

    let e = inst.do_step(0.0, -1.0, true).unwrap_err();
    assert_eq!(e.function, "fmi2DoStep");
    assert_eq!(e.status, fmi2Status::fmi2Error);
    assert!(!e.refused);
    assert_eq!(e.messages, ["fmi2DoStep: communicationStepSize = -1 must be > 0"]);
    assert_eq!(e.to_string(), "fmi2DoStep returned fmi2Error: fmi2DoStep: communicationStepSize = -1 must be > 0");

    // Only the messages of this call.
    let e = inst.get_real(&[9], &mut [0.0]).unwrap_err();
    assert_eq!(e.messages, ["fmi2GetReal: unknown value reference 9"]);
    let e = inst.set_real(&[1], &[f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
    let e = inst.cancel_step().unwrap_err();
    assert!(e.to_string().contains("no asynchronous step"), "{e}");
    assert!(inst.set_real_input_derivatives(&[1], &[1], &[0.0]).is_err());
    assert!(inst.get_real_output_derivatives(&[0], &[1], &mut [0.0]).is_err());

    let all = inst.take_messages();
    assert_eq!(all.len(), 6);
    assert_eq!(all[0].category, "logStatusError");
    assert!(inst.messages().is_empty());

    // Refused before calling: lengths, names, types.
    let e = inst.get_real(&[0, 1], &mut [0.0]).unwrap_err();
    assert!(e.refused);
    assert_eq!(e.to_string(), "fmi2GetReal not called: 2 value references but 1 values");
    assert!(inst.set_integer(&[2], &[]).unwrap_err().refused);
    assert!(inst.set_boolean(&[], &[true]).unwrap_err().refused);
    assert!(inst.set_string(&[4], &["a", "b"]).unwrap_err().refused);
    assert!(inst.set_string(&[4], &["a\0b"]).unwrap_err().refused);
    assert!(inst.get_directional_derivative(&[0], &[1], &[], &mut [0.0]).unwrap_err().refused);
    let e = inst.get_real_by_name("xx").unwrap_err();
    assert!(e.refused);
    assert!(e.to_string().contains("unknown variable 'xx' in FMU 'Mock'; did you mean"), "{e}");
    let e = inst.set_real_by_name("n", 1.0).unwrap_err();
    assert!(e.to_string().contains("variable 'n' is Integer, not Real"), "{e}");

    // Values outside the fmi2Status enumeration.
    let e = inst.get_integer_status(fmi2StatusKind::fmi2DoStepStatus).unwrap_err();
    assert_eq!(e.status, fmi2Status::fmi2Error);
    assert!(e.to_string().contains("returned 9, which is not an fmi2Status"), "{e}");
    let e = inst.get_status(fmi2StatusKind::fmi2DoStepStatus).unwrap_err();
    assert!(e.to_string().contains("gave 42, which is not an fmi2Status"), "{e}");
}

#[test]
fn wrong_guid_fails_instantiation_with_the_message() {
    let fmu = mock_fmu(&XML.replace("{mock-guid}", "{other}"));
    let e = fmu.instantiate("m3", true).unwrap_err();
    assert!(matches!(&e, ImportError::Instantiate { instance, .. } if instance == "m3"), "{e:?}");
    assert_eq!(e.to_string(), "instantiating FMU 'Mock' as 'm3' returned NULL: wrong fmuGUID \"{other}\"");
    assert_eq!(fmu.live_instances(), 0);
    assert!(matches!(fmu.instantiate("a\0b", false), Err(ImportError::InvalidArgument { .. })));
}

#[test]
fn only_once_per_process_is_enforced() {
    let fmu = mock_fmu(&XML.replace("canGetAndSetFMUstate", "canBeInstantiatedOnlyOncePerProcess=\"true\" x"));
    let a = fmu.instantiate("a", false).unwrap();
    assert!(matches!(fmu.instantiate("b", false), Err(ImportError::InstantiatedOnlyOnce { .. })));
    drop(a);
    fmu.instantiate("c", false).unwrap();
}

#[test]
fn fmu_states() {
    FREED.with(|f| f.set(0));
    let fmu = mock_fmu(XML);
    let mut inst = fmu.instantiate("s", false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set_real(&[1], &[1.0]).unwrap();
    inst.do_step(0.0, 1.0, false).unwrap();
    let mut s1 = inst.get_fmu_state().unwrap();
    inst.do_step(1.0, 1.0, false).unwrap();
    assert_eq!(inst.get_real_by_name("x"), Ok(2.0));
    inst.set_fmu_state(&s1).unwrap();
    assert_eq!(inst.get_real_by_name("x"), Ok(1.0));

    let bytes = inst.serialize_fmu_state(&s1).unwrap();
    assert_eq!(bytes.len(), 24);
    let s2 = inst.deserialize_fmu_state(&bytes).unwrap();
    let e = inst.deserialize_fmu_state(&bytes[..5]).unwrap_err();
    assert!(e.to_string().contains("corrupt FMU state: 5 bytes"), "{e}");

    inst.do_step(1.0, 1.0, false).unwrap();
    inst.update_fmu_state(&mut s1).unwrap();
    inst.set_fmu_state(&s2).unwrap();
    assert_eq!(inst.get_real_by_name("x"), Ok(1.0));
    inst.set_fmu_state(&s1).unwrap();
    assert_eq!(inst.get_real_by_name("x"), Ok(2.0));

    // A state is accepted only by its own instance.
    let mut other = fmu.instantiate("o", false).unwrap();
    let e = other.set_fmu_state(&s1).unwrap_err();
    assert!(e.refused && e.to_string().contains("another instance"), "{e}");
    assert!(other.free_fmu_state(s2).unwrap_err().refused);

    inst.free_fmu_state(s1).unwrap();
    assert_eq!(FREED.with(|f| f.get()), 1);
    let _leaked = inst.get_fmu_state().unwrap();
    // The dropped s2 and the leaked state are freed with the instance.
    drop(inst);
    assert_eq!(FREED.with(|f| f.get()), 3);
}

#[test]
fn instance_moves_to_another_thread() {
    let fmu = mock_fmu(XML);
    let mut inst = fmu.instantiate("t", false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    let handle = std::thread::spawn(move || {
        inst.set_real(&[1], &[3.0]).unwrap();
        inst.do_step(0.0, 1.0, true).unwrap();
        inst
    });
    let mut inst = handle.join().unwrap();
    assert_eq!(inst.get_real_by_name("x"), Ok(3.0));
    let fmu2 = fmu.clone();
    std::thread::spawn(move || fmu2.instantiate("u", false).map(drop)).join().unwrap().unwrap();
}

/// Counts the allocations of each thread, to check the hot path.
struct Counting;

thread_local! {
    pub(crate) static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

// SAFETY: forwards to the system allocator, only counting.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's layout contract is passed on.
        unsafe { std::alloc::System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: `ptr` came from `alloc` with this layout.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

#[test]
fn hot_path_does_not_allocate() {
    let fmu = mock_fmu(XML);
    let mut inst = fmu.instantiate("h", false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let vr = [0, 1];
    let mut y = [0.0; 2];
    let before = ALLOCATIONS.with(std::cell::Cell::get);
    for k in 0..1000 {
        inst.set_real(&[1], &[1.0]).unwrap();
        inst.do_step(f64::from(k) * 0.01, 0.01, true).unwrap();
        inst.get_real(&vr, &mut y).unwrap();
        inst.set_integer(&[2], &[k]).unwrap();
        inst.get_integer(&[2], &mut [0]).unwrap();
        inst.set_boolean(&[3], &[true]).unwrap();
        inst.get_boolean(&[3], &mut [false]).unwrap();
    }
    assert_eq!(ALLOCATIONS.with(std::cell::Cell::get) - before, 0);
    assert!((y[0] - 10.0).abs() < 1e-9, "{y:?}");
    // The counter does count.
    drop(std::hint::black_box(vec![0u8; 8]));
    assert!(ALLOCATIONS.with(std::cell::Cell::get) > before);
}
