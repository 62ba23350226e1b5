//! Unit tests of the FMI 3.0 side of the importer: the modelDescription
//! reader and what it refuses, the archive layout of 3.0 binaries.

use std::fs;

use super::*;

const GOOD3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CourseController" instantiationToken="{tok-3}"
    description="a &amp; b" generationTool="helmsman">
  <CoSimulation modelIdentifier="CourseController" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false"
      hasEventMode="false" providesIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions><Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29"/></Unit></UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Law"><Item name="svm" value="1"/><Item name="pd" value="2"/></EnumerationType>
  </TypeDefinitions>
  <LogCategories><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="150" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="heading" valueReference="4" causality="input" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="rudder_command" valueReference="10" causality="output" initial="calculated" unit="rad">
      <Alias name="delta_c"/>
    </Float64>
    <Float64 name="sigma" valueReference="23" causality="parameter" variability="tunable" start="0.4356" min="0.01"/>
    <Int32 name="law" valueReference="30" causality="parameter" variability="tunable" start="1" min="1" max="4"/>
    <Boolean name="svm_enabled" valueReference="31" causality="parameter" variability="tunable" start="true"/>
    <String name="label" valueReference="32" causality="parameter" variability="fixed"><Start value="a &lt;b&gt;"/></String>
    <Enumeration name="law_item" valueReference="33" declaredType="Law" causality="parameter" variability="tunable" start="2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="4 23" dependenciesKind="dependent tunable"/>
    <InitialUnknown valueReference="10" dependencies="4 23 30"/>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn parses_a_3_0_document_onto_the_2_0_types() {
    let md = ModelDescription::parse(GOOD3).unwrap();
    assert!(md.is_fmi3());
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.guid, "{tok-3}");
    assert_eq!(md.description.as_deref(), Some("a & b"));
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "CourseController");
    assert!(cs.can_handle_variable_communication_step_size && cs.can_get_and_set_fmu_state);
    assert!(cs.can_serialize_fmu_state && !cs.provides_directional_derivative);
    assert_eq!(md.log_categories, ["logStatusError"]);
    assert_eq!(md.default_experiment.unwrap().step_size, Some(0.01));
    let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["time", "heading", "rudder_command", "sigma", "law", "svm_enabled", "label", "law_item"]);
    assert_eq!(md.variables[0].causality, Causality::Independent);
    assert_eq!(
        md.variables[1].kind,
        VarKind::Real {
            start: Some(0.0),
            unit: Some("rad".into()),
            display_unit: Some("deg".into()),
            min: None,
            max: None
        }
    );
    // FMI 3.0 defaults: continuous for Float64, discrete for the others.
    assert_eq!(md.variables[1].variability, Variability::Continuous);
    assert_eq!(md.variables[2].initial, Some(Initial::Calculated));
    assert_eq!(md.variables[4].kind, VarKind::Integer { start: Some(1), min: Some(1), max: Some(4) });
    assert_eq!(md.variables[5].kind, VarKind::Boolean { start: Some(true) });
    assert_eq!(md.variables[6].kind, VarKind::String { start: Some("a <b>".into()) });
    assert_eq!(md.variables[7].kind, VarKind::Enumeration { declared_type: Some("Law".into()), start: Some(2) });
    assert_eq!(md.value_reference("law").unwrap(), 30);
    // Outputs and their dependencies are value references in 3.0, positions here.
    assert_eq!(
        md.outputs,
        vec![Output {
            variable: 2,
            value_reference: 10,
            dependencies: Some(vec![
                Dependency { variable: 1, value_reference: 4, kind: Some(DependencyKind::Dependent) },
                Dependency { variable: 3, value_reference: 23, kind: Some(DependencyKind::Tunable) },
            ]),
        }]
    );
}

fn refused(xml: &str) -> String {
    match ModelDescription::parse(xml) {
        Ok(_) => panic!("accepted:\n{xml}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn refuses_what_the_master_cannot_drive() {
    let array = GOOD3
        .replace(r#"start="0.4356" min="0.01"/>"#, r#"start="0.4356" min="0.01"><Dimension start="2"/></Float64>"#);
    let e = refused(&array);
    assert!(e.contains("not supported") && e.contains("\"sigma\" is an array"), "{e}");
    let e = refused(&GOOD3.replace(r#"start="0.4356""#, r#"start="0.4356 1""#));
    assert!(e.contains("\"sigma\" is an array (several start values)"), "{e}");
    let clock = GOOD3.replace(
        r#"<Boolean name="svm_enabled""#,
        r#"<Clock name="tick" valueReference="90" causality="input" intervalVariability="constant"/><Boolean name="svm_enabled""#,
    );
    let e = refused(&clock);
    assert!(e.contains("\"tick\" is a Clock"), "{e}");
    let e = refused(&GOOD3.replace(r#"<Int32 name="law""#, r#"<UInt8 name="law""#).replace("</Int32>", "</UInt8>"));
    assert!(e.contains("\"law\" is UInt8") && e.contains("Float64, Int32"), "{e}");
    let e = refused(&GOOD3.replace(r#"<Float64 name="sigma""#, r#"<Float32 name="sigma""#));
    assert!(e.contains("\"sigma\" is Float32"), "{e}");
    let e = refused(&GOOD3.replace(
        r#"name="law" valueReference="30" causality="parameter""#,
        r#"name="law" valueReference="30" causality="structuralParameter""#,
    ));
    assert!(e.contains("structural parameter"), "{e}");
    let e = refused(
        &GOOD3
            .replace(
                r#"<Enumeration name="law_item" valueReference="33""#,
                r#"<Enumeration name="law_item" valueReference="33" start="4294967296""#,
            )
            .replace(r#"variability="tunable" start="2"/>"#, r#"variability="tunable"/>"#),
    );
    assert!(e.contains("does not fit 32 bits"), "{e}");
}

#[test]
fn semantic_errors_of_3_0() {
    let e = refused(&GOOD3.replace(r#"instantiationToken="{tok-3}""#, ""));
    assert!(e.contains("lacks the required attribute 'instantiationToken'"), "{e}");
    let e = refused(&GOOD3.replace(r#"<Output valueReference="10""#, r#"<Output valueReference="11""#));
    assert!(e.contains("output 11 is not the value reference of a variable"), "{e}");
    let e = refused(&GOOD3.replace(r#"dependencies="4 23" "#, r#"dependencies="4 99" "#));
    assert!(e.contains("dependency 99 is not the value reference"), "{e}");
    let e = refused(&GOOD3.replace(r#"valueReference="23""#, r#"valueReference="4""#));
    assert!(e.contains("share the value reference 4"), "{e}");
    let e = refused(&GOOD3.replace(r#"name="sigma""#, r#"name="heading""#));
    assert!(e.contains("a second ScalarVariable named \"heading\""), "{e}");
    let e = refused(&GOOD3.replace(r#"start="1" min="1""#, r#"start="x" min="1""#));
    assert!(e.contains("<Int32 name=\"law\">") && e.contains("start=\"x\""), "{e}");
    let e = refused(&GOOD3.replace(r#"fmiVersion="3.0""#, r#"fmiVersion="4.0""#));
    assert!(e.contains("reads FMI 2.0 and 3.0"), "{e}");
}

#[test]
fn the_limits_apply_to_3_0_documents() {
    let limits = Limits { max_xml_depth: 2, ..Limits::default() };
    let e = ModelDescription::parse_limited(GOOD3, Path::new("md.xml"), &limits).unwrap_err();
    assert!(matches!(e, ImportError::LimitExceeded { .. }), "{e:?}");
    let limits = Limits { max_xml_attributes: 5, ..Limits::default() };
    let e = ModelDescription::parse_limited(GOOD3, Path::new("md.xml"), &limits).unwrap_err();
    assert!(e.to_string().contains("Limits::max_xml_attributes"), "{e}");
}

#[test]
fn model_exchange_only_is_refused_and_binaries_are_looked_up_by_the_3_0_platform_name() {
    let dir = tempfile::tempdir().unwrap();
    let me_only = GOOD3.replace(
        r#"<CoSimulation modelIdentifier="CourseController""#,
        r#"<ModelExchange modelIdentifier="CourseController""#,
    );
    fs::write(dir.path().join("modelDescription.xml"), me_only).unwrap();
    let e = Fmu::open(dir.path()).unwrap_err();
    assert!(matches!(e, ImportError::NoCoSimulation { .. }), "{e:?}");

    fs::write(dir.path().join("modelDescription.xml"), GOOD3).unwrap();
    // A 2.0-style folder does not count for a 3.0 FMU.
    fs::create_dir_all(dir.path().join("binaries").join(PLATFORM)).unwrap();
    fs::write(dir.path().join("binaries").join(PLATFORM).join("CourseController.so"), b"").unwrap();
    let e = Fmu::open(dir.path()).unwrap_err();
    match &e {
        ImportError::MissingBinary { path, .. } => {
            assert!(path.to_string_lossy().contains(PLATFORM3), "{e}")
        }
        other => panic!("{other:?}"),
    }
    // Not a shared library: refused by the loader, with the path.
    fs::create_dir_all(dir.path().join("binaries").join(PLATFORM3)).unwrap();
    let lib = format!("CourseController.{}", std::env::consts::DLL_EXTENSION);
    fs::write(dir.path().join("binaries").join(PLATFORM3).join(&lib), b"not a library").unwrap();
    let e = Fmu::open(dir.path()).unwrap_err();
    assert!(matches!(e, ImportError::Load { .. }), "{e:?}");
}

/// A mock FMI 3.0 Co-Simulation library in Rust, for what the project's FMUs
/// never do: return early or ask to terminate from `fmi3DoStep`, keep
/// Enumeration variables behind the Int64 functions.
#[cfg(unix)]
mod mock3 {
    use std::collections::HashMap;
    use std::ffi::{CStr, c_char, c_void};
    use std::path::PathBuf;

    use super::super::functions3::*;
    use super::super::*;
    use super::GOOD3;
    use crate::types3::{fmi3IntermediateUpdateCallback, fmi3LogMessageCallback};

    struct Mock {
        env: *mut c_void,
        log: fmi3LogMessageCallback,
        reals: HashMap<u32, f64>,
        ints: HashMap<u32, i64>,
        bools: HashMap<u32, bool>,
        start: f64,
        time: f64,
    }

    const ENUM_VR: u32 = 33;
    const INT_VR: u32 = 30;

    /// # Safety
    /// `i` is an instance made by `instantiate`.
    unsafe fn m<'a>(i: fmi3Instance) -> &'a mut Mock {
        // SAFETY: per the contract, a live Box<Mock> used by one thread.
        unsafe { &mut *i.cast::<Mock>() }
    }

    fn log(mock: &Mock, status: fmi3StatusC, text: &str) {
        let c = std::ffi::CString::new(text).unwrap();
        if let Some(f) = mock.log {
            // SAFETY: the importer's callback with its own environment.
            unsafe { f(mock.env, status, c"logStatusError".as_ptr(), c.as_ptr()) }
        }
    }

    unsafe extern "C" fn version() -> *const c_char {
        c"3.0".as_ptr()
    }
    unsafe extern "C" fn debug(_: fmi3Instance, _: fmi3Boolean, _: usize, _: *const fmi3String) -> fmi3StatusC {
        0
    }
    #[allow(clippy::too_many_arguments)]
    unsafe extern "C" fn instantiate(
        _name: fmi3String,
        token: fmi3String,
        resources: fmi3String,
        _visible: fmi3Boolean,
        _logging: fmi3Boolean,
        event_mode: fmi3Boolean,
        early_return: fmi3Boolean,
        _required: *const u32,
        n_required: usize,
        env: *mut c_void,
        logger: fmi3LogMessageCallback,
        _update: fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance {
        let mock = Mock {
            env,
            log: logger,
            reals: HashMap::new(),
            ints: HashMap::from([(INT_VR, 1), (ENUM_VR, 2)]),
            bools: HashMap::new(),
            start: f64::NAN,
            time: 0.0,
        };
        // SAFETY: the importer passes NUL-terminated strings.
        let (token, resources) = unsafe { (CStr::from_ptr(token), CStr::from_ptr(resources)) };
        let (event_mode, early_return) = (event_mode != 0, early_return != 0);
        if token != c"{tok-3}" || event_mode || early_return || n_required != 0 {
            log(&mock, 3, &format!("refused: token {token:?}, event mode {event_mode}, early return {early_return}"));
            return std::ptr::null_mut();
        }
        if !resources.to_bytes().ends_with(b"/") {
            log(&mock, 3, "resourcePath lacks its trailing separator");
            return std::ptr::null_mut();
        }
        Box::into_raw(Box::new(mock)).cast()
    }
    unsafe extern "C" fn free(i: fmi3Instance) {
        // SAFETY: made by `instantiate`, freed once.
        drop(unsafe { Box::from_raw(i.cast::<Mock>()) });
    }
    unsafe extern "C" fn enter(
        i: fmi3Instance,
        _: fmi3Boolean,
        _: f64,
        start: f64,
        _: fmi3Boolean,
        _: f64,
    ) -> fmi3StatusC {
        // SAFETY: a live instance.
        let mock = unsafe { m(i) };
        mock.start = start;
        mock.time = start;
        0
    }
    unsafe extern "C" fn simple(_: fmi3Instance) -> fmi3StatusC {
        0
    }
    unsafe extern "C" fn get_f64(i: fmi3Instance, vr: *const u32, n: usize, v: *mut f64, nv: usize) -> fmi3StatusC {
        // SAFETY: the importer passes `n` value references and `nv` values.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, nv)) };
        for (r, x) in vr.iter().zip(v) {
            *x = if *r == 0 { mock.time } else { mock.reals.get(r).copied().unwrap_or(0.0) };
        }
        0
    }
    unsafe extern "C" fn set_f64(i: fmi3Instance, vr: *const u32, n: usize, v: *const f64, nv: usize) -> fmi3StatusC {
        // SAFETY: as above.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, nv)) };
        for (r, x) in vr.iter().zip(v) {
            mock.reals.insert(*r, *x);
        }
        0
    }
    /// Int32 and Int64 on the right kind only, as the standard requires.
    fn ints(mock: &mut Mock, vr: &[u32], wide: bool) -> Result<(), fmi3StatusC> {
        for r in vr {
            if (*r == ENUM_VR) != wide {
                log(mock, 3, &format!("value reference {r} is not of this type"));
                return Err(3);
            }
        }
        Ok(())
    }
    unsafe extern "C" fn get_i32(i: fmi3Instance, vr: *const u32, n: usize, v: *mut i32, nv: usize) -> fmi3StatusC {
        // SAFETY: as above.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, nv)) };
        if let Err(s) = ints(mock, vr, false) {
            return s;
        }
        for (r, x) in vr.iter().zip(v) {
            *x = mock.ints[r] as i32;
        }
        0
    }
    unsafe extern "C" fn set_i32(i: fmi3Instance, vr: *const u32, n: usize, v: *const i32, nv: usize) -> fmi3StatusC {
        // SAFETY: as above.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, nv)) };
        if let Err(s) = ints(mock, vr, false) {
            return s;
        }
        for (r, x) in vr.iter().zip(v) {
            mock.ints.insert(*r, i64::from(*x));
        }
        0
    }
    unsafe extern "C" fn get_i64(i: fmi3Instance, vr: *const u32, n: usize, v: *mut i64, nv: usize) -> fmi3StatusC {
        // SAFETY: as above.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, nv)) };
        if let Err(s) = ints(mock, vr, true) {
            return s;
        }
        for (r, x) in vr.iter().zip(v) {
            *x = mock.ints[r];
        }
        0
    }
    unsafe extern "C" fn set_i64(i: fmi3Instance, vr: *const u32, n: usize, v: *const i64, nv: usize) -> fmi3StatusC {
        // SAFETY: as above.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, nv)) };
        if let Err(s) = ints(mock, vr, true) {
            return s;
        }
        for (r, x) in vr.iter().zip(v) {
            mock.ints.insert(*r, *x);
        }
        0
    }
    unsafe extern "C" fn get_bool(i: fmi3Instance, vr: *const u32, n: usize, v: *mut u8, nv: usize) -> fmi3StatusC {
        // SAFETY: as above.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, nv)) };
        for (r, x) in vr.iter().zip(v) {
            // Any non-zero byte is true; the importer must not assume 1.
            *x = if mock.bools.get(r).copied().unwrap_or(false) { 0x7f } else { 0 };
        }
        0
    }
    unsafe extern "C" fn set_bool(i: fmi3Instance, vr: *const u32, n: usize, v: *const u8, nv: usize) -> fmi3StatusC {
        // SAFETY: as above.
        let (mock, vr, v) = unsafe { (m(i), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, nv)) };
        for (r, x) in vr.iter().zip(v) {
            assert!(*x <= 1, "fmi3True is 1");
            mock.bools.insert(*r, *x != 0);
        }
        0
    }
    unsafe extern "C" fn get_str(
        _: fmi3Instance,
        _: *const u32,
        n: usize,
        v: *mut fmi3String,
        nv: usize,
    ) -> fmi3StatusC {
        // SAFETY: as above.
        let v = unsafe { std::slice::from_raw_parts_mut(v, nv.min(n)) };
        v.fill(c"mock".as_ptr());
        0
    }
    unsafe extern "C" fn set_str(
        _: fmi3Instance,
        _: *const u32,
        _: usize,
        _: *const fmi3String,
        _: usize,
    ) -> fmi3StatusC {
        0
    }
    unsafe extern "C" fn get_state(_: fmi3Instance, s: *mut fmi3FMUState) -> fmi3StatusC {
        // SAFETY: a valid out-parameter; `*s` is NULL (new) or one of ours.
        unsafe {
            if (*s).is_null() {
                *s = Box::into_raw(Box::new(0u64)).cast();
            }
        }
        0
    }
    unsafe extern "C" fn free_state(_: fmi3Instance, s: *mut fmi3FMUState) -> fmi3StatusC {
        // SAFETY: a state made by `get_state`, freed once.
        unsafe {
            drop(Box::from_raw((*s).cast::<u64>()));
            *s = std::ptr::null_mut();
        }
        0
    }
    unsafe extern "C" fn set_state(_: fmi3Instance, _: fmi3FMUState) -> fmi3StatusC {
        0
    }
    unsafe extern "C" fn state_size(_: fmi3Instance, _: fmi3FMUState, size: *mut usize) -> fmi3StatusC {
        // SAFETY: a valid out-parameter.
        unsafe { *size = 8 };
        0
    }
    unsafe extern "C" fn serialize(_: fmi3Instance, _: fmi3FMUState, b: *mut u8, n: usize) -> fmi3StatusC {
        // SAFETY: `n` bytes.
        unsafe { std::slice::from_raw_parts_mut(b, n) }.fill(7);
        0
    }
    unsafe extern "C" fn deserialize(i: fmi3Instance, _: *const u8, n: usize, s: *mut fmi3FMUState) -> fmi3StatusC {
        if n != 8 {
            // SAFETY: a live instance.
            log(unsafe { m(i) }, 3, &format!("a serialized state has 8 bytes, not {n}"));
            return 3;
        }
        // SAFETY: a valid out-parameter.
        unsafe { get_state(i, s) }
    }
    #[allow(clippy::too_many_arguments)]
    unsafe extern "C" fn dd(
        _: fmi3Instance,
        _: *const u32,
        _: usize,
        _: *const u32,
        _: usize,
        _: *const f64,
        _: usize,
        _: *mut f64,
        _: usize,
    ) -> fmi3StatusC {
        3
    }
    unsafe extern "C" fn od(
        _: fmi3Instance,
        _: *const u32,
        _: usize,
        _: *const i32,
        _: *mut f64,
        _: usize,
    ) -> fmi3StatusC {
        3
    }
    /// From t = 1 it asks to terminate; from t = 2 it returns early half-way;
    /// otherwise it takes the step and (wrongly, without event mode) flags an event.
    #[allow(clippy::too_many_arguments)]
    unsafe extern "C" fn do_step(
        i: fmi3Instance,
        t: f64,
        h: f64,
        _: fmi3Boolean,
        event: *mut u8,
        terminate: *mut u8,
        early: *mut u8,
        last: *mut f64,
    ) -> fmi3StatusC {
        // SAFETY: a live instance and four valid out-parameters.
        unsafe {
            let mock = m(i);
            let (term, end) = if t == 1.0 {
                (1, t)
            } else if t == 2.0 {
                (0, t + h / 2.0)
            } else {
                (0, t + h)
            };
            *event = 1;
            *terminate = term;
            *early = u8::from(end < t + h && term == 0);
            *last = end;
            mock.time = end;
        }
        0
    }

    fn functions() -> Functions3 {
        Functions3 {
            fmi3GetVersion: version,
            fmi3SetDebugLogging: debug,
            fmi3InstantiateCoSimulation: instantiate,
            fmi3FreeInstance: free,
            fmi3EnterInitializationMode: enter,
            fmi3ExitInitializationMode: simple,
            fmi3Terminate: simple,
            fmi3Reset: simple,
            fmi3GetFloat64: get_f64,
            fmi3SetFloat64: set_f64,
            fmi3GetInt32: get_i32,
            fmi3SetInt32: set_i32,
            fmi3GetInt64: get_i64,
            fmi3SetInt64: set_i64,
            fmi3GetBoolean: get_bool,
            fmi3SetBoolean: set_bool,
            fmi3GetString: get_str,
            fmi3SetString: set_str,
            fmi3GetFMUState: get_state,
            fmi3SetFMUState: set_state,
            fmi3FreeFMUState: free_state,
            fmi3SerializedFMUStateSize: state_size,
            fmi3SerializeFMUState: serialize,
            fmi3DeserializeFMUState: deserialize,
            fmi3GetDirectionalDerivative: dd,
            fmi3GetOutputDerivatives: od,
            fmi3DoStep: do_step,
        }
    }

    fn mock_fmu(md: &str) -> Fmu {
        Fmu::from_functions3(ModelDescription::parse(md).unwrap(), functions(), PathBuf::from("/tmp/mock3"))
    }

    #[test]
    fn do_step_reports_termination_and_early_return_and_ignores_events() {
        let fmu = mock_fmu(GOOD3);
        assert_eq!(fmu.fmi_version(), 3);
        let mut i = fmu.instantiate("m", false).unwrap();
        i.setup_experiment(None, 0.5, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        assert_eq!(i.get_real_by_name("time").unwrap(), 0.5, "start time passed on entering initialization");
        // eventHandlingNeeded without event mode: nothing to do, the step counts.
        assert_eq!(i.do_step(0.5, 0.5, true).unwrap(), Fmi2Ok::Ok);
        let e = i.do_step(1.0, 0.5, true).unwrap_err();
        assert_eq!((e.function, e.status, e.refused), ("fmi3DoStep", crate::types::fmi2Status::fmi2Discard, false));
        assert!(e.to_string().contains("terminateSimulation") && e.to_string().contains("lastSuccessfulTime 1"), "{e}");
        let e = i.do_step(2.0, 0.5, true).unwrap_err();
        assert!(e.to_string().contains("returned early at 2.25 instead of 2.5"), "{e}");
    }

    #[test]
    fn enumerations_go_through_int64_and_batches_split() {
        let fmu = mock_fmu(GOOD3);
        let mut i = fmu.instantiate("m", false).unwrap();
        assert_eq!(i.get_integer_by_name("law_item").unwrap(), 2);
        i.set_integer_by_name("law_item", 1).unwrap();
        // A batch mixing an Int32 and an Enumeration variable.
        let mut v = [0, 0];
        i.get_integer(&[INT_VR, ENUM_VR], &mut v).unwrap();
        assert_eq!(v, [1, 1]);
        i.set_integer(&[ENUM_VR, INT_VR], &[3, 4]).unwrap();
        i.get_integer(&[ENUM_VR, INT_VR], &mut v).unwrap();
        assert_eq!(v, [3, 4]);
        // Booleans: any non-zero byte is true.
        i.set_boolean(&[31], &[true]).unwrap();
        let mut b = [false];
        i.get_boolean(&[31], &mut b).unwrap();
        assert!(b[0]);
        assert_eq!(i.get_string(&[32]).unwrap(), ["mock"]);
    }

    #[test]
    fn logger_states_and_refusals_of_a_3_0_instance() {
        // The instantiation token is checked by the FMU; its message comes
        // back through the FMI 3.0 log callback into the error.
        let fmu = mock_fmu(&GOOD3.replace("{tok-3}", "{other}"));
        let e = fmu.instantiate("m", false).unwrap_err();
        assert!(e.to_string().contains("refused: token \"{other}\", event mode false, early return false"), "{e}");
        assert_eq!(fmu.live_instances(), 0);

        let fmu = mock_fmu(GOOD3);
        let mut i = fmu.instantiate("m", false).unwrap();
        let s = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&s).unwrap();
        assert_eq!(bytes, [7; 8]);
        let e = i.deserialize_fmu_state(&bytes[..3]).unwrap_err();
        assert_eq!(e.function, "fmi3DeserializeFMUState");
        assert!(e.to_string().contains("8 bytes, not 3"), "{e}");
        let t = i.deserialize_fmu_state(&bytes).unwrap();
        i.set_fmu_state(&t).unwrap();
        i.free_fmu_state(t).unwrap();
        // Int32 on an Enumeration is the FMU's error, with its message.
        let e = int32_on_the_enumeration(&mut i);
        assert!(e.contains("not of this type"), "{e}");
        assert!(i.cancel_step().unwrap_err().to_string().contains("FMI 2.0 call"));
        assert!(i.set_real_input_derivatives(&[4], &[1], &[0.0]).unwrap_err().refused);
        let e = i.get_directional_derivative(&[10], &[4], &[1.0], &mut [0.0]).unwrap_err();
        assert_eq!(e.function, "fmi3GetDirectionalDerivative");
        // `s` is left outstanding: dropping the instance frees it.
        drop(i);
        assert_eq!(fmu.live_instances(), 0);
    }

    #[test]
    fn the_fmi3_hot_path_does_not_allocate() {
        use super::super::tests::mock::ALLOCATIONS;
        let fmu = mock_fmu(GOOD3);
        let mut i = fmu.instantiate("h", false).unwrap();
        i.setup_experiment(None, 3.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        let mut y = [0.0; 2];
        let mut b = [false];
        let mut n = [0];
        let mut round = |k: i32, i: &mut Instance| {
            i.set_real(&[4, 23], &[1.0, f64::from(k)]).unwrap();
            i.do_step(3.0 + f64::from(k) * 0.01, 0.01, true).unwrap();
            i.get_real(&[4, 23], &mut y).unwrap();
            i.set_integer(&[INT_VR], &[k]).unwrap();
            i.get_integer(&[INT_VR], &mut n).unwrap();
            i.set_boolean(&[31], &[k % 2 == 0]).unwrap();
            i.get_boolean(&[31], &mut b).unwrap();
        };
        round(0, &mut i); // the mock's maps take their keys
        let before = ALLOCATIONS.with(std::cell::Cell::get);
        for k in 1..1000 {
            round(k, &mut i);
        }
        assert_eq!(ALLOCATIONS.with(std::cell::Cell::get) - before, 0);
        assert_eq!((y, n, b), ([1.0, 999.0], [999], [false]));
    }

    /// fmi3GetInt32 on the Enumeration's value reference, bypassing the split:
    /// what the FMU logged.
    fn int32_on_the_enumeration(i: &mut Instance) -> String {
        let f = *i.functions3().unwrap();
        let mut v = 0i32;
        i.take_messages();
        // SAFETY: a live instance; one value reference, one value.
        let s = unsafe { (f.fmi3GetInt32)(i.component(), &ENUM_VR, 1, &mut v, 1) };
        assert_eq!(s, 3);
        i.messages().iter().map(|m| m.message.clone()).collect::<Vec<_>>().join("; ")
    }
}
