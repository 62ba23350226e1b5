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
