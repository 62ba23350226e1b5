//! Unit tests of the importer: the modelDescription reader, the archive
//! handling, and the instance wrappers against a mock FMU written in Rust.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::Limits;
use super::archive::{enclosed_path, extract, file_uri, unpack};
use super::*;

const GOOD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="NomotoShip" guid="{abc-123}"
    description="Nomoto &amp; rudder" generationTool="helmsman" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="NomotoShip" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="1" canNotUseMemoryManagementFunctions="true"
      maxOutputDerivativeOrder="0"/>
  <UnitDefinitions><Unit name="rad"/></UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors"/>
    <Category name="logEvents"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="150" stepSize="0.01"/>
  <VendorAnnotations><Tool name="x"><Real start="oops"/></Tool></VendorAnnotations>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="rudder_command" valueReference="0" causality="input" description="commanded rudder">
      <Real start="0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="heading" valueReference="1" causality="output" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="K" valueReference="2" causality="parameter" variability="fixed">
      <Real start="-0.95" min="-10" max="10"/>
      <Annotations><Tool name="t"/></Annotations>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="law" valueReference="3" causality="parameter" variability="tunable">
      <Integer start="1" min="1" max="3"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="rudder_limit_enabled" valueReference="4" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="label" valueReference="5" causality="parameter" variability="fixed">
      <String start="a &lt;b&gt;"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="mode" valueReference="6">
      <Enumeration declaredType="Mode" start="2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1 3" dependenciesKind="dependent fixed"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn parses_a_good_document() {
    let md = ModelDescription::parse(GOOD).unwrap();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "NomotoShip");
    assert_eq!(md.guid, "{abc-123}");
    assert_eq!(md.description.as_deref(), Some("Nomoto & rudder"));
    assert_eq!(md.generation_tool.as_deref(), Some("helmsman"));
    assert!(!md.model_exchange);
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "NomotoShip");
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_get_and_set_fmu_state);
    assert!(cs.can_serialize_fmu_state);
    assert!(!cs.can_be_instantiated_only_once_per_process);
    assert!(!cs.needs_execution_tool);
    let de = md.default_experiment.unwrap();
    assert_eq!((de.start_time, de.stop_time, de.step_size, de.tolerance), (Some(0.0), Some(150.0), Some(0.01), None));
    assert_eq!(md.log_categories, ["logStatusError", "logEvents"]);

    assert_eq!(md.variables.len(), 7);
    let rc = &md.variables[0];
    assert_eq!(rc.name, "rudder_command");
    assert_eq!(rc.causality, Causality::Input);
    assert_eq!(rc.variability, Variability::Continuous);
    assert_eq!(rc.description.as_deref(), Some("commanded rudder"));
    assert_eq!(
        rc.kind,
        VarKind::Real {
            start: Some(0.0),
            unit: Some("rad".into()),
            display_unit: Some("deg".into()),
            min: None,
            max: None
        }
    );
    assert_eq!(md.variables[1].initial, Some(Initial::Calculated));
    assert!(matches!(md.variables[2].kind, VarKind::Real { start: Some(s), min: Some(lo), max: Some(hi), .. }
        if s == -0.95 && lo == -10.0 && hi == 10.0));
    assert_eq!(md.variables[2].variability, Variability::Fixed);
    assert_eq!(md.variables[3].kind, VarKind::Integer { start: Some(1), min: Some(1), max: Some(3) });
    assert_eq!(md.variables[4].kind, VarKind::Boolean { start: Some(false) });
    assert_eq!(md.variables[5].kind, VarKind::String { start: Some("a <b>".into()) });
    assert_eq!(md.variables[6].kind, VarKind::Enumeration { declared_type: Some("Mode".into()), start: Some(2) });
    assert_eq!(md.variables[6].causality, Causality::Local);

    assert_eq!(
        md.outputs,
        [Output {
            variable: 1,
            value_reference: 1,
            dependencies: Some(vec![
                Dependency { variable: 0, value_reference: 0, kind: Some(DependencyKind::Dependent) },
                Dependency { variable: 2, value_reference: 2, kind: Some(DependencyKind::Fixed) },
            ]),
        }]
    );
    assert_eq!(md.value_reference("K").unwrap(), 2);
    assert_eq!(md.variable("heading").unwrap().causality, Causality::Output);
}

fn lines_of(e: &ImportError) -> Option<usize> {
    match e {
        ImportError::Xml { line, .. }
        | ImportError::MissingAttribute { line, .. }
        | ImportError::InvalidAttribute { line, .. } => Some(*line),
        ImportError::InvalidModelDescription { line, .. } => *line,
        _ => None,
    }
}

#[test]
fn xml_syntax_error_names_the_line() {
    let xml = "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n  <ModelVariables>\n  </ModelVariable>\n</fmiModelDescription>\n";
    let e = ModelDescription::parse(xml).unwrap_err();
    assert!(matches!(e, ImportError::Xml { line: 4, .. }), "{e:?}");
    let text = e.to_string();
    assert!(text.starts_with("modelDescription.xml:4:"), "{text}");
    assert!(text.contains("XML syntax error"), "{text}");

    // A broken attribute (no quotes) on line 3.
    let xml = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n<ModelVariables>\n<ScalarVariable name=x valueReference=\"1\"><Real/></ScalarVariable>\n</ModelVariables></fmiModelDescription>";
    let e = ModelDescription::parse(xml).unwrap_err();
    assert_eq!(lines_of(&e), Some(3), "{e}");

    // Truncated document: the open element is named.
    let e = ModelDescription::parse(&GOOD[..GOOD.len() / 2]).unwrap_err();
    assert!(matches!(e, ImportError::Xml { .. }), "{e:?}");
    assert!(e.to_string().contains("not closed") || e.to_string().contains("XML syntax error"), "{e}");

    let e = ModelDescription::parse("").unwrap_err();
    assert!(matches!(e, ImportError::InvalidModelDescription { .. }), "{e:?}");
    let e = ModelDescription::parse("<other/>").unwrap_err();
    assert!(e.to_string().contains("<other>"), "{e}");
}

#[test]
fn error_names_the_file() {
    let e = ModelDescription::parse_named("<a></b>", Path::new("x/Ship.fmu/modelDescription.xml")).unwrap_err();
    assert!(e.to_string().starts_with("x/Ship.fmu/modelDescription.xml:1:"), "{e}");
}

#[test]
fn missing_guid() {
    let xml = GOOD.replace(r#" guid="{abc-123}""#, "");
    let e = ModelDescription::parse(&xml).unwrap_err();
    match &e {
        ImportError::MissingAttribute { line, element, attribute, .. } => {
            assert_eq!(*attribute, "guid");
            assert_eq!(*line, 2);
            assert!(element.contains("fmiModelDescription"));
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("'guid'"), "{e}");
}

#[test]
fn missing_value_reference() {
    let xml = GOOD.replace(r#"name="heading" valueReference="1""#, r#"name="heading""#);
    let e = ModelDescription::parse(&xml).unwrap_err();
    match &e {
        ImportError::MissingAttribute { line, element, attribute, .. } => {
            assert_eq!(*attribute, "valueReference");
            assert!(element.contains("heading"), "{element}");
            assert_eq!(*line, GOOD.lines().position(|l| l.contains("\"heading\"")).unwrap() + 1);
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("<ScalarVariable name=\"heading\"> lacks the required attribute"), "{e}");
}

#[test]
fn invalid_attributes() {
    let e = ModelDescription::parse(&GOOD.replace(r#"valueReference="2""#, r#"valueReference="-2""#)).unwrap_err();
    assert!(
        matches!(&e, ImportError::InvalidAttribute { attribute, value, .. } if attribute == "valueReference" && value == "-2"),
        "{e:?}"
    );
    let e = ModelDescription::parse(&GOOD.replace(r#"start="-0.95""#, r#"start="abc""#)).unwrap_err();
    assert!(e.to_string().contains("start=\"abc\" is not a real number"), "{e}");
    let e = ModelDescription::parse(&GOOD.replace(r#"causality="input""#, r#"causality="inupt""#)).unwrap_err();
    assert!(matches!(&e, ImportError::InvalidAttribute { attribute, .. } if attribute == "causality"), "{e:?}");
    let e =
        ModelDescription::parse(&GOOD.replace(r#"<Boolean start="false"/>"#, r#"<Boolean start="yes"/>"#)).unwrap_err();
    assert!(e.to_string().contains("boolean"), "{e}");
    // A modelIdentifier must not be able to point outside binaries/.
    let e = ModelDescription::parse(&GOOD.replace(r#"modelIdentifier="NomotoShip""#, r#"modelIdentifier="../x""#))
        .unwrap_err();
    assert!(matches!(&e, ImportError::InvalidAttribute { attribute, .. } if attribute == "modelIdentifier"), "{e:?}");
}

#[test]
fn semantic_errors() {
    let e = ModelDescription::parse(&GOOD.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="1.0""#)).unwrap_err();
    assert!(matches!(&e, ImportError::NotFmi2 { version, .. } if version == "1.0"), "{e:?}");
    // A 3.0 root needs an instantiationToken, not a guid.
    let e = ModelDescription::parse(&GOOD.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#)).unwrap_err();
    assert!(e.to_string().contains("lacks the required attribute 'instantiationToken'"), "{e}");
    let e = ModelDescription::parse(&GOOD.replace(r#"<Real unit="rad"/>"#, "")).unwrap_err();
    assert!(e.to_string().contains("\"heading\" has no type element"), "{e}");
    let e = ModelDescription::parse(&GOOD.replace(r#"name="law""#, r#"name="K""#)).unwrap_err();
    assert!(e.to_string().contains("a second ScalarVariable named \"K\""), "{e}");
    let e =
        ModelDescription::parse(&GOOD.replace(r#"index="2" dependencies"#, r#"index="8" dependencies"#)).unwrap_err();
    assert!(e.to_string().contains("output index 8"), "{e}");
    let e = ModelDescription::parse(&GOOD.replace(r#"dependencies="1 3""#, r#"dependencies="1 0""#)).unwrap_err();
    assert!(e.to_string().contains("dependency 0"), "{e}");
    let e = ModelDescription::parse(&GOOD.replace("dependent fixed", "dependent")).unwrap_err();
    assert!(e.to_string().contains("dependenciesKind"), "{e}");
    // Without CoSimulation the document still parses.
    let start = GOOD.find("<CoSimulation").unwrap();
    let end = GOOD[start..].find("/>").unwrap() + start + 2;
    let me = format!("{}<ModelExchange modelIdentifier=\"M\"/>{}", &GOOD[..start], &GOOD[end..]);
    let md = ModelDescription::parse(&me).unwrap();
    assert!(md.co_simulation.is_none() && md.model_exchange);
}

#[test]
fn unknown_variable_suggests_close_names() {
    let md = ModelDescription::parse(GOOD).unwrap();
    let e = md.variable("headng").unwrap_err();
    assert!(matches!(&e, ImportError::UnknownVariable { suggestions, .. } if suggestions == &["heading"]), "{e:?}");
    assert_eq!(e.to_string(), "unknown variable 'headng' in FMU 'NomotoShip'; did you mean 'heading'?");
    let e = md.value_reference("rudder").unwrap_err();
    assert!(e.to_string().contains("did you mean one of 'rudder_command', 'rudder_limit_enabled'"), "{e}");
    let e = md.variable("zzzzzzzz").unwrap_err();
    assert_eq!(e.to_string(), "unknown variable 'zzzzzzzz' in FMU 'NomotoShip'");
}

// ---------------------------------------------------------------- archives

/// Writes a zip archive with the given entries (name, contents).
fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
    let mut w = zip::ZipWriter::new(fs::File::create(path).unwrap());
    for (name, data) in entries {
        w.start_file(*name, zip::write::SimpleFileOptions::default()).unwrap();
        w.write_all(data).unwrap();
    }
    w.finish().unwrap();
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn not_a_zip() {
    let d = tmp();
    let p = d.path().join("x.fmu");
    fs::write(&p, "this is not a zip file at all").unwrap();
    let e = Fmu::open(&p).unwrap_err();
    assert!(matches!(&e, ImportError::NotAZip { path } if path == &p), "{e:?}");
    assert!(e.to_string().contains("is not a zip archive"), "{e}");
    fs::write(&p, "").unwrap();
    assert!(matches!(Fmu::open(&p).unwrap_err(), ImportError::NotAZip { .. }));
    let e = Fmu::open(d.path().join("missing.fmu")).unwrap_err();
    assert!(matches!(&e, ImportError::Io { .. }) && e.to_string().contains("missing.fmu"), "{e}");
}

#[test]
fn truncated_zip() {
    let d = tmp();
    let p = d.path().join("t.fmu");
    let big: Vec<u8> = (0..20000u32).flat_map(|i| i.to_le_bytes()).collect();
    write_zip(&p, &[("modelDescription.xml", GOOD.as_bytes()), ("binaries/linux64/x.so", &big)]);
    let bytes = fs::read(&p).unwrap();
    fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    let e = Fmu::open(&p).unwrap_err();
    assert!(matches!(&e, ImportError::BadZip { .. }), "{e:?}");
    assert!(e.to_string().contains("truncated or damaged"), "{e}");
    // Damaged entry data (central directory intact): a CRC or inflate error.
    let mut damaged = bytes.clone();
    let at = damaged.len() / 3;
    for b in &mut damaged[at..at + 64] {
        *b ^= 0x55;
    }
    fs::write(&p, &damaged).unwrap();
    assert!(matches!(Fmu::open(&p).unwrap_err(), ImportError::BadZip { .. }));
}

#[test]
fn zip_slip_is_refused() {
    let d = tmp();
    let dest = d.path().join("out");
    fs::create_dir(&dest).unwrap();
    for evil in ["../evil.txt", "a/../../evil.txt", "/tmp/fmi2-import-evil.txt", "..\\evil.txt"] {
        let p = d.path().join("slip.fmu");
        write_zip(&p, &[("modelDescription.xml", GOOD.as_bytes()), (evil, b"gotcha")]);
        let e = extract(&p, &dest, &Limits::default()).unwrap_err();
        assert!(matches!(&e, ImportError::UnsafeEntry { entry, .. } if entry == evil), "{evil}: {e:?}");
        assert!(e.to_string().contains("leaves the extraction directory"), "{e}");
        assert!(!d.path().join("evil.txt").exists());
        let e = Fmu::open(&p).unwrap_err();
        assert!(matches!(e, ImportError::UnsafeEntry { .. }), "{e:?}");
    }
    assert!(!Path::new("/tmp/fmi2-import-evil.txt").exists());
}

#[test]
fn entry_paths() {
    assert_eq!(enclosed_path("a/b.txt"), Some(PathBuf::from("a/b.txt")));
    assert_eq!(enclosed_path("./a//b/"), Some(PathBuf::from("a/b")));
    assert_eq!(enclosed_path("a\\b"), Some(PathBuf::from("a/b")));
    assert_eq!(enclosed_path("a/../b"), None);
    assert_eq!(enclosed_path("/etc/passwd"), None);
    assert_eq!(enclosed_path("C:/x"), None);
    assert_eq!(enclosed_path("a\0b"), None);
}

#[test]
fn resource_uri_is_escaped() {
    assert_eq!(file_uri(Path::new("/tmp/a b/ü%/resources")), "file:///tmp/a%20b/%C3%BC%25/resources");
}

#[test]
fn unpacks_into_a_temporary_directory_removed_on_drop() {
    let d = tmp();
    let p = d.path().join("ok.fmu");
    write_zip(
        &p,
        &[("modelDescription.xml", GOOD.as_bytes()), ("resources/data/x.txt", b"42"), ("documentation/", b"")],
    );
    let u = unpack(&p, &Limits::default()).unwrap();
    assert!(u.dir.is_absolute());
    assert_eq!(fs::read(u.dir.join("resources/data/x.txt")).unwrap(), b"42");
    assert!(u.dir.join("documentation").is_dir());
    let dir = u.dir.clone();
    drop(u);
    assert!(!dir.exists());
}

#[test]
fn open_reports_what_is_missing() {
    let d = tmp();
    let p = d.path().join("m.fmu");

    write_zip(&p, &[("documentation/index.html", b"<html/>")]);
    let e = Fmu::open(&p).unwrap_err();
    assert!(matches!(&e, ImportError::NoModelDescription { path } if path == &p), "{e:?}");

    let e_xml = GOOD.replace("<ModelVariables>", "<ModelVariables><Bad");
    write_zip(&p, &[("modelDescription.xml", e_xml.as_bytes())]);
    let e = Fmu::open(&p).unwrap_err();
    let shown = e.to_string();
    assert!(shown.starts_with(&format!("{}:", p.join("modelDescription.xml").display())), "{shown}");

    let start = GOOD.find("<CoSimulation").unwrap();
    let end = GOOD[start..].find("/>").unwrap() + start + 2;
    let no_cs = format!("{}{}", &GOOD[..start], &GOOD[end..]);
    write_zip(&p, &[("modelDescription.xml", no_cs.as_bytes())]);
    let e = Fmu::open(&p).unwrap_err();
    assert!(matches!(e, ImportError::NoCoSimulation { .. }), "{e:?}");

    write_zip(&p, &[("modelDescription.xml", GOOD.as_bytes()), ("binaries/linux64/Other.so", b"x")]);
    let e = Fmu::open(&p).unwrap_err();
    match &e {
        ImportError::MissingBinary { path, model_identifier, found } => {
            assert_eq!(model_identifier, "NomotoShip");
            assert!(path.ends_with(format!("binaries/{PLATFORM}/NomotoShip.{LIBRARY_EXTENSION}")));
            if PLATFORM == "linux64" {
                assert_eq!(found, &["Other.so"]);
            }
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("m.fmu/binaries/"), "{e}");

    let so = format!("binaries/{PLATFORM}/NomotoShip.{LIBRARY_EXTENSION}");
    write_zip(&p, &[("modelDescription.xml", GOOD.as_bytes()), (so.as_str(), b"not a shared object")]);
    let e = Fmu::open(&p).unwrap_err();
    assert!(matches!(e, ImportError::Load { .. }), "{e:?}");
}

/// A real shared library that is not an FMU: the first FMI function is named.
#[cfg(target_os = "linux")]
#[test]
fn missing_symbol_is_named() {
    let Some(libm) = ["/lib/x86_64-linux-gnu/libm.so.6", "/usr/lib/x86_64-linux-gnu/libm.so.6", "/lib64/libm.so.6"]
        .into_iter()
        .map(Path::new)
        .find(|p| p.exists())
    else {
        eprintln!("no libm.so.6 found; skipped");
        return;
    };
    let d = tmp();
    let bin = d.path().join("binaries").join(PLATFORM);
    fs::create_dir_all(&bin).unwrap();
    fs::copy(libm, bin.join(format!("NomotoShip.{LIBRARY_EXTENSION}"))).unwrap();
    fs::write(d.path().join("modelDescription.xml"), GOOD).unwrap();
    let e = Fmu::open(d.path()).unwrap_err();
    assert!(matches!(&e, ImportError::MissingSymbol { symbol: "fmi2GetTypesPlatform", .. }), "{e:?}");
    assert!(e.to_string().contains("does not export the FMI function fmi2GetTypesPlatform"), "{e}");
}

// ------------------------------------------------------- mock FMU in Rust

#[cfg(unix)]
pub(crate) mod mock;

// ------------------------------------------------ limits on hostile archives

/// The files left in `dir` and below, with their sizes.
fn files_below(dir: &Path) -> Vec<(PathBuf, u64)> {
    let mut out = Vec::new();
    for e in fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            out.extend(files_below(&e.path()));
        } else {
            out.push((e.path(), e.metadata().unwrap().len()));
        }
    }
    out
}

fn limit_error(e: &ImportError, needle: &str) {
    assert!(matches!(e, ImportError::LimitExceeded { .. }), "{e:?}");
    assert!(e.to_string().contains(needle), "{e}");
}

#[test]
fn a_deflate_bomb_is_refused_while_inflating() {
    let d = tmp();
    let p = d.path().join("bomb.fmu");
    // 256 MiB of zeros deflate to about 250 KiB: ratio ~1000:1.
    let mut w = zip::ZipWriter::new(fs::File::create(&p).unwrap());
    w.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    w.write_all(GOOD.as_bytes()).unwrap();
    w.start_file("resources/zeros.bin", zip::write::SimpleFileOptions::default()).unwrap();
    let chunk = vec![0u8; 1 << 20];
    for _ in 0..256 {
        w.write_all(&chunk).unwrap();
    }
    w.finish().unwrap();
    let archive_size = fs::metadata(&p).unwrap().len();
    assert!(archive_size < 2 << 20, "the bomb is small: {archive_size} bytes");
    let e = Fmu::open(&p).unwrap_err();
    limit_error(&e, "compression ratio of entry 'resources/zeros.bin'");
    assert!(e.to_string().contains("Limits::max_compression_ratio"), "{e}");
    // Stopped once ratio × compressed size was inflated, not after 256 MiB:
    // what a bomb can write is bounded by the ratio times the archive size.
    let dest = d.path().join("out");
    fs::create_dir(&dest).unwrap();
    limit_error(&extract(&p, &dest, &Limits::default()).unwrap_err(), "compression ratio");
    let written: u64 = files_below(&dest).iter().map(|(_, n)| n).sum();
    let bound = Limits::default().max_compression_ratio * archive_size + (64 << 10);
    assert!(written <= bound && written < 64 << 20, "{written} bytes written (bound {bound})");
    // With a tighter total the unpacked size is what stops it.
    let small = Limits { max_unpacked_bytes: 1 << 20, ..Limits::default() };
    limit_error(&Fmu::open_with(&p, &small).unwrap_err(), "the unpacked size");
}

#[test]
fn an_archive_of_100_000_entries_is_refused_before_extracting() {
    let d = tmp();
    let p = d.path().join("many.fmu");
    let mut w = zip::ZipWriter::new(fs::File::create(&p).unwrap());
    let stored = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    w.start_file("modelDescription.xml", stored).unwrap();
    w.write_all(GOOD.as_bytes()).unwrap();
    for i in 0..100_000 {
        w.start_file(format!("resources/{i}"), stored).unwrap();
    }
    w.finish().unwrap();
    let dest = d.path().join("out");
    fs::create_dir(&dest).unwrap();
    let e = extract(&p, &dest, &Limits::default()).unwrap_err();
    limit_error(&e, "the number of entries (100001)");
    assert!(files_below(&dest).is_empty(), "nothing was extracted");
    // A caller who expects such archives can raise the limit.
    let generous = Limits { max_entries: 200_000, ..Limits::default() };
    extract(&p, &dest, &generous).unwrap();
}

#[test]
fn a_deeply_nested_or_attribute_heavy_model_description_is_refused() {
    let nested = GOOD.replace(
        "<DefaultExperiment",
        &format!(
            "<VendorAnnotations>{}{}</VendorAnnotations><DefaultExperiment",
            "<a>".repeat(100_000),
            "</a>".repeat(100_000)
        ),
    );
    let e = ModelDescription::parse(&nested).unwrap_err();
    limit_error(&e, "the element nesting depth (65)");
    assert!(e.to_string().contains("Limits::max_xml_depth"), "{e}");
    let attrs: String = (0..10_000).map(|i| format!(" a{i}=\"x\"")).collect();
    let heavy = GOOD.replace("<DefaultExperiment ", &format!("<DefaultExperiment{attrs} "));
    limit_error(
        &ModelDescription::parse(&heavy).unwrap_err(),
        "the number of attributes of <DefaultExperiment> (10003)",
    );
    // Through Fmu::open, with a small modelDescription size limit.
    let d = tmp();
    let p = d.path().join("big.fmu");
    write_zip(&p, &[("modelDescription.xml", GOOD.as_bytes())]);
    let tiny = Limits { max_model_description_bytes: 100, ..Limits::default() };
    limit_error(&Fmu::open_with(&p, &tiny).unwrap_err(), "modelDescription.xml");
    // The untouched description still parses (the limits are not too tight).
    ModelDescription::parse(GOOD).unwrap();
}

#[test]
fn windows_paths_become_file_uri_paths() {
    use super::archive::windows_uri_path;
    assert_eq!(windows_uri_path(r"C:\Users\x\res"), "/C:/Users/x/res");
    assert_eq!(windows_uri_path(r"\\?\C:\Users\x\res"), "/C:/Users/x/res");
    assert_eq!(windows_uri_path(r"\\?\UNC\server\share\res"), "server/share/res");
    assert_eq!(windows_uri_path(r"\\server\share\res"), "server/share/res");
}
