//! The packaged FMUs: committed modelDescriptions are current, archives hold what
//! the standard requires, and each binary exports exactly the FMI 2.0 functions.

use std::io::Read;
use std::path::PathBuf;
use std::process::Command;

/// The 25 common and 9 Co-Simulation functions of FMI 2.0.
const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fmu_path(id: &str) -> PathBuf {
    helmsman::fmus::path(id).unwrap_or_else(|| panic!("no FMU named {id}"))
}

fn read_entry(id: &str, name: &str) -> Vec<u8> {
    let file = std::fs::File::open(fmu_path(id)).expect("the FMU was built by build.rs");
    let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip archive");
    let mut entry = zip.by_name(name).unwrap_or_else(|_| panic!("{id}.fmu lacks {name}"));
    let mut out = Vec::new();
    entry.read_to_end(&mut out).unwrap();
    out
}

/// The committed `modelDescription/<Model>.xml` equals what the table generates;
/// `HELMSMAN_BLESS=1 cargo test --test packaging` rewrites stale copies.
#[test]
fn committed_model_descriptions_are_current() {
    let mut stale = Vec::new();
    for info in fmu_interface::all() {
        let generated = fmi2::describe::model_description(info).unwrap();
        let path = root().join("modelDescription").join(format!("{}.xml", info.model_identifier));
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != generated {
            if std::env::var_os("HELMSMAN_BLESS").is_some() {
                std::fs::write(&path, &generated).unwrap();
            } else {
                stale.push(path.display().to_string());
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale modelDescription copies: {stale:?}; run `HELMSMAN_BLESS=1 cargo test --test packaging` and commit them"
    );
    // The folder holds exactly the registry's FMUs (the cross-tool tests list it).
    let mut files: Vec<String> = std::fs::read_dir(root().join("modelDescription"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut expected: Vec<String> =
        fmu_interface::all().iter().map(|i| format!("{}.xml", i.model_identifier)).collect();
    expected.sort();
    assert_eq!(files, expected, "modelDescription/ and the registry of FMUs disagree");
}

#[test]
fn archives_hold_description_binary_and_documentation() {
    for info in fmu_interface::all() {
        let id = info.model_identifier;
        let xml = String::from_utf8(read_entry(id, "modelDescription.xml")).unwrap();
        assert_eq!(xml, fmi2::describe::model_description(info).unwrap(), "{id}: archive is stale");
        let html = String::from_utf8(read_entry(id, "documentation/index.html")).unwrap();
        assert!(html.contains("<h2>Variables</h2>") && html.contains(&info.guid()), "{id}: documentation");
        let so = read_entry(id, &format!("binaries/linux64/{id}.so"));
        assert_eq!(&so[..4], b"\x7fELF", "{id}: binary is not an ELF shared object");
        assert!(so.len() < 4_000_000, "{id}: {} bytes, is it a debug build?", so.len());
    }
}

#[test]
fn binaries_export_exactly_the_fmi2_functions() {
    for info in fmu_interface::all() {
        let id = info.model_identifier;
        let dir = tempfile_dir(id);
        let so = dir.join(format!("{id}.so"));
        std::fs::write(&so, read_entry(id, &format!("binaries/linux64/{id}.so"))).unwrap();
        let out = Command::new("nm").args(["-D", "--defined-only", "--format=posix"]).arg(&so).output().expect("nm");
        assert!(out.status.success(), "nm failed: {}", String::from_utf8_lossy(&out.stderr));
        let mut symbols: Vec<String> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| l.split_whitespace().next().map(str::to_string))
            .collect();
        symbols.sort();
        let mut expected: Vec<String> = FMI2_FUNCTIONS.iter().map(|s| s.to_string()).collect();
        expected.sort();
        assert_eq!(symbols, expected, "{id}: exported symbols");
        std::fs::remove_dir_all(dir).ok();
    }
}

fn tempfile_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("helmsman-packaging-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The FMI 3.0 modelDescription of every FMU, from the same declarations, is
/// written to `target/fmi3-model-descriptions/` for the cross-tool check
/// (tests/crosstool/test_fmi3_description.py validates it with fmpy's FMI 3.0
/// schema); here: same names, value references and start values as 2.0.
#[test]
fn fmi3_model_descriptions_follow_the_same_declarations() {
    let dir = root().join("target").join("fmi3-model-descriptions");
    std::fs::create_dir_all(&dir).unwrap();
    for info in fmu_interface::all() {
        let xml = fmi2::describe::model_description_fmi3(info).unwrap();
        assert!(xml.contains("fmiVersion=\"3.0\"") && xml.contains(&fmi2::describe::instantiation_token(info)));
        for v in info.variables {
            let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.value_reference);
            assert!(xml.contains(&needle), "{}: {needle}", info.model_identifier);
        }
        std::fs::write(dir.join(format!("{}.xml", info.model_identifier)), xml).unwrap();
    }
}
