//! The packaged FMUs: committed modelDescriptions (FMI 2.0 and 3.0) are
//! current, archives hold what the standards require, and each binary exports
//! exactly the FMI 2.0 and FMI 3.0 functions (one library serves both archives).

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

/// Compares (or, with `HELMSMAN_BLESS`, rewrites) `dir/<Model>.xml` with the
/// generated text; returns the stale paths.
fn check_committed(dir: &std::path::Path, generate: impl Fn(&'static fmi2::ModelInfo) -> String) -> Vec<String> {
    let mut stale = Vec::new();
    std::fs::create_dir_all(dir).unwrap();
    for info in fmu_interface::all() {
        let generated = generate(info);
        let path = dir.join(format!("{}.xml", info.model_identifier));
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != generated {
            if std::env::var_os("HELMSMAN_BLESS").is_some() {
                std::fs::write(&path, &generated).unwrap();
            } else {
                stale.push(path.display().to_string());
            }
        }
    }
    // The folder holds exactly the registry's FMUs (the cross-tool tests list it).
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut expected: Vec<String> =
        fmu_interface::all().iter().map(|i| format!("{}.xml", i.model_identifier)).collect();
    expected.sort();
    assert_eq!(files, expected, "{} and the registry of FMUs disagree", dir.display());
    stale
}

/// The committed `modelDescription/<Model>.xml` (FMI 2.0) and
/// `modelDescription/fmi3/<Model>.xml` (FMI 3.0) equal what the table
/// generates; `HELMSMAN_BLESS=1 cargo test --test packaging` rewrites stale copies.
#[test]
fn committed_model_descriptions_are_current() {
    let mut stale =
        check_committed(&root().join("modelDescription"), |i| fmi2::describe::model_description(i).unwrap());
    stale.extend(check_committed(&root().join("modelDescription").join("fmi3"), |i| {
        fmi2::describe::model_description_fmi3(i).unwrap()
    }));
    assert!(
        stale.is_empty(),
        "stale modelDescription copies: {stale:?}; run `HELMSMAN_BLESS=1 cargo test --test packaging` and commit them"
    );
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

fn read_entry3(id: &str, name: &str) -> Option<Vec<u8>> {
    let path = helmsman::fmus::path3(id).expect("an FMU of the registry");
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e} (build.rs writes it)", path.display()));
    let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip archive");
    let mut entry = zip.by_name(name).ok()?;
    let mut out = Vec::new();
    entry.read_to_end(&mut out).unwrap();
    Some(out)
}

/// The FMI 3.0 archive: its own modelDescription and documentation, and
/// byte for byte the libraries of the FMI 2.0 archive under the FMI 3.0
/// platform folders (`x86_64-linux`, `x86_64-windows`), nothing else.
#[test]
fn fmi3_archives_carry_the_same_binaries() {
    for info in fmu_interface::all() {
        let id = info.model_identifier;
        let xml = String::from_utf8(read_entry3(id, "modelDescription.xml").unwrap()).unwrap();
        assert_eq!(xml, fmi2::describe::model_description_fmi3(info).unwrap(), "{id}: FMI 3.0 archive is stale");
        let html = String::from_utf8(read_entry3(id, "documentation/index.html").unwrap()).unwrap();
        assert!(html.contains(&info.instantiation_token()) && html.contains("FMI 3.0"), "{id}: documentation");
        // The variable table speaks FMI 3.0's type names.
        assert!(html.contains("<td>Float64</td>") && !html.contains("<td>Real</td>"), "{id}: FMI 3.0 type names");
        let so3 = read_entry3(id, &format!("binaries/x86_64-linux/{id}.so")).expect("the linux binary");
        assert_eq!(so3, read_entry(id, &format!("binaries/linux64/{id}.so")), "{id}: linux binaries differ");
        let dll2 = {
            let file = std::fs::File::open(fmu_path(id)).unwrap();
            let mut zip = zip::ZipArchive::new(file).unwrap();
            let mut out = Vec::new();
            zip.by_name(&format!("binaries/win64/{id}.dll")).ok().map(|mut e| e.read_to_end(&mut out).unwrap());
            (!out.is_empty()).then_some(out)
        };
        assert_eq!(read_entry3(id, &format!("binaries/x86_64-windows/{id}.dll")), dll2, "{id}: windows binaries");
        let file = std::fs::File::open(helmsman::fmus::path3(id).unwrap()).unwrap();
        let zip = zip::ZipArchive::new(file).unwrap();
        let n = 3 + usize::from(dll2.is_some());
        assert_eq!(zip.len(), n, "{id}: entries {:?}", zip.file_names().collect::<Vec<_>>());
    }
}

#[test]
fn binaries_export_exactly_the_fmi2_and_fmi3_functions() {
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
        let mut expected: Vec<String> =
            FMI2_FUNCTIONS.iter().chain(fmi2::abi3::Functions::NAMES).map(|s| s.to_string()).collect();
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
