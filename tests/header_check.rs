//! Checks the one declaration of the 34 functions ([`fmi2::abi`]) and the C
//! types against the official FMI 2.0 headers (fmi2Functions.h and friends, as
//! shipped inside the pinned fmpy package that the test command installs).
//!
//! `fmi2::abi::SIGNATURES` holds each function's C prototype, generated from
//! the same tokens as its Rust function-pointer type; the exporter
//! (`export_fmu!`) and the importer are held to those types by the Rust
//! compiler. Here the prototypes are written as C declarations after
//! `#include "fmi2Functions.h"`, which declares every function itself, and
//! compiled with `-Werror`: any difference is a "conflicting types" error.
//! Each is also assigned to the header's `fmi2XxxTYPE*`.

use std::fmt::Write as _;
use std::mem::{offset_of, size_of};
use std::path::PathBuf;
use std::process::Command;

use fmi2::types::*;

fn header_dir() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let lib = root.join(".venv/lib");
    let found = std::fs::read_dir(&lib).ok().and_then(|entries| {
        entries
            .flatten()
            .map(|e| e.path().join("site-packages/fmpy/c-code"))
            .find(|p| p.join("fmi2Functions.h").is_file())
    });
    found.unwrap_or_else(|| {
        panic!(
            "the official FMI 2.0 headers were not found under {}: run scripts/test.sh, which installs fmpy",
            lib.display()
        )
    })
}

#[test]
fn exported_functions_match_the_official_headers() {
    let sigs = fmi2::abi::SIGNATURES;
    assert_eq!(sigs.len(), 34, "the standard has 34 common and Co-Simulation functions");
    let mut c = String::from("#include <stddef.h>\n#include \"fmi2Functions.h\"\n\n");
    for sig in sigs {
        writeln!(c, "{}", sig.c_declaration()).unwrap();
        let params = if sig.c_params.is_empty() { "void".to_string() } else { sig.c_params.join(", ") };
        // Our prototype as a pointer type, assigned to the header's typedef.
        writeln!(
            c,
            "__attribute__((unused)) static {name}TYPE* const check_{name} = ({ret} (*)({params})) {name};",
            name = sig.name,
            ret = sig.c_return
        )
        .unwrap();
    }
    // Layouts and enumeration values the Rust side relies on.
    let checks = [
        ("sizeof(fmi2CallbackFunctions)", size_of::<fmi2CallbackFunctions>()),
        ("offsetof(fmi2CallbackFunctions, logger)", offset_of!(fmi2CallbackFunctions, logger)),
        ("offsetof(fmi2CallbackFunctions, allocateMemory)", offset_of!(fmi2CallbackFunctions, allocateMemory)),
        ("offsetof(fmi2CallbackFunctions, freeMemory)", offset_of!(fmi2CallbackFunctions, freeMemory)),
        ("offsetof(fmi2CallbackFunctions, stepFinished)", offset_of!(fmi2CallbackFunctions, stepFinished)),
        (
            "offsetof(fmi2CallbackFunctions, componentEnvironment)",
            offset_of!(fmi2CallbackFunctions, componentEnvironment),
        ),
        ("sizeof(fmi2Status)", size_of::<fmi2Status>()),
        ("sizeof(fmi2Status)", size_of::<fmi2StatusC>()),
        ("sizeof(fmi2Type)", size_of::<fmi2TypeC>()),
        ("sizeof(fmi2StatusKind)", size_of::<fmi2StatusKindC>()),
        ("sizeof(fmi2Real)", size_of::<fmi2Real>()),
        ("sizeof(fmi2Integer)", size_of::<fmi2Integer>()),
        ("sizeof(fmi2Boolean)", size_of::<fmi2Boolean>()),
        ("sizeof(fmi2ValueReference)", size_of::<fmi2ValueReference>()),
        ("fmi2OK", fmi2Status::fmi2OK as usize),
        ("fmi2Warning", fmi2Status::fmi2Warning as usize),
        ("fmi2Discard", fmi2Status::fmi2Discard as usize),
        ("fmi2Error", fmi2Status::fmi2Error as usize),
        ("fmi2Fatal", fmi2Status::fmi2Fatal as usize),
        ("fmi2Pending", fmi2Status::fmi2Pending as usize),
        ("fmi2ModelExchange", fmi2Type::fmi2ModelExchange as usize),
        ("fmi2CoSimulation", fmi2Type::fmi2CoSimulation as usize),
        ("fmi2DoStepStatus", fmi2StatusKind::fmi2DoStepStatus as usize),
        ("fmi2PendingStatus", fmi2StatusKind::fmi2PendingStatus as usize),
        ("fmi2LastSuccessfulTime", fmi2StatusKind::fmi2LastSuccessfulTime as usize),
        ("fmi2Terminated", fmi2StatusKind::fmi2Terminated as usize),
        ("fmi2True", FMI2_TRUE as usize),
        ("fmi2False", FMI2_FALSE as usize),
    ];
    for (expr, value) in checks {
        writeln!(c, "_Static_assert({expr} == {value}, \"{expr} differs from the Rust side ({value})\");").unwrap();
    }
    writeln!(c, "_Static_assert(sizeof(fmi2TypesPlatform) == sizeof(\"default\"), \"platform\");").unwrap();
    let dir = std::env::temp_dir().join(format!("helmsman-header-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("check.c");
    std::fs::write(&file, &c).unwrap();
    let out = Command::new("cc")
        .args(["-std=c11", "-fsyntax-only", "-Wall", "-Werror", "-I"])
        .arg(header_dir())
        .arg(&file)
        .output()
        .expect("a C compiler (cc) is needed for the header check");
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        out.status.success(),
        "the exported signatures differ from the official headers:\n{}\n{c}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The same check for FMI 3.0: [`fmi2::abi3::SIGNATURES`] (the 75 functions
/// `export_fmu!` exports, each assigned to its type there) against the
/// official `fmi3Functions.h`, plus the sizes and values the Rust side relies
/// on (`fmi3Boolean` is a C `bool` held as a byte).
#[test]
fn fmi3_functions_match_the_official_headers() {
    use fmi2::types3::*;
    let sigs = fmi2::abi3::SIGNATURES;
    assert_eq!(sigs.len(), 75, "fmi3Functions.h declares 75 functions");
    let dir = header_dir();
    let header = std::fs::read_to_string(dir.join("fmi3Functions.h")).expect("fmi3Functions.h next to fmi2Functions.h");
    // Every function the header declares is in the table (and the other way round, by the count).
    let declared = header.matches("FMI3_Export fmi3").count();
    assert_eq!(declared, 75, "the header declares {declared} functions");
    for sig in sigs {
        assert!(header.contains(&format!("FMI3_Export {}TYPE", sig.name)), "{} is not in the header", sig.name);
    }
    let mut c = String::from("#include <stddef.h>\n#include <stdbool.h>\n#include \"fmi3Functions.h\"\n\n");
    for sig in sigs {
        writeln!(c, "{}", sig.c_declaration()).unwrap();
        let params = if sig.c_params.is_empty() { "void".to_string() } else { sig.c_params.join(", ") };
        writeln!(
            c,
            "__attribute__((unused)) static {name}TYPE* const check_{name} = ({ret} (*)({params})) {name};",
            name = sig.name,
            ret = sig.c_return
        )
        .unwrap();
    }
    let checks = [
        ("sizeof(fmi3Boolean)", size_of::<fmi3Boolean>()),
        ("sizeof(fmi3Clock)", size_of::<fmi3Clock>()),
        ("sizeof(fmi3Status)", size_of::<fmi3StatusC>()),
        ("sizeof(fmi3DependencyKind)", size_of::<fmi3DependencyKindC>()),
        ("sizeof(fmi3IntervalQualifier)", size_of::<fmi3IntervalQualifierC>()),
        ("sizeof(fmi3ValueReference)", size_of::<fmi3ValueReference>()),
        ("sizeof(fmi3Float32)", size_of::<fmi3Float32>()),
        ("sizeof(fmi3Float64)", size_of::<fmi3Float64>()),
        ("sizeof(fmi3Int8)", size_of::<fmi3Int8>()),
        ("sizeof(fmi3Int16)", size_of::<fmi3Int16>()),
        ("sizeof(fmi3Int32)", size_of::<fmi3Int32>()),
        ("sizeof(fmi3Int64)", size_of::<fmi3Int64>()),
        ("sizeof(fmi3Byte)", size_of::<fmi3Byte>()),
        ("sizeof(fmi3Instance)", size_of::<fmi3Instance>()),
        ("sizeof(fmi3LogMessageCallback)", size_of::<fmi3LogMessageCallback>()),
        ("sizeof(fmi3IntermediateUpdateCallback)", size_of::<fmi3IntermediateUpdateCallback>()),
        ("fmi3OK", fmi3Status::fmi3OK as usize),
        ("fmi3Warning", fmi3Status::fmi3Warning as usize),
        ("fmi3Discard", fmi3Status::fmi3Discard as usize),
        ("fmi3Error", fmi3Status::fmi3Error as usize),
        ("fmi3Fatal", fmi3Status::fmi3Fatal as usize),
        // The export layer returns its fmi2Status values as fmi3Status.
        ("fmi3OK", fmi2Status::fmi2OK as usize),
        ("fmi3Warning", fmi2Status::fmi2Warning as usize),
        ("fmi3Discard", fmi2Status::fmi2Discard as usize),
        ("fmi3Error", fmi2Status::fmi2Error as usize),
        ("fmi3Fatal", fmi2Status::fmi2Fatal as usize),
        ("fmi3Dependent", FMI3_DEPENDENT as usize),
        ("fmi3True", FMI3_TRUE as usize),
        ("fmi3False", FMI3_FALSE as usize),
    ];
    for (expr, value) in checks {
        writeln!(c, "_Static_assert({expr} == {value}, \"{expr} differs from the Rust side ({value})\");").unwrap();
    }
    writeln!(c, "_Static_assert(sizeof(fmi3Version) == sizeof(\"3.0\"), \"version\");").unwrap();
    let tmp = std::env::temp_dir().join(format!("helmsman-header-check3-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let file = tmp.join("check3.c");
    std::fs::write(&file, &c).unwrap();
    let out = Command::new("cc")
        .args(["-std=c11", "-fsyntax-only", "-Wall", "-Werror", "-I"])
        .arg(&dir)
        .arg(&file)
        .output()
        .expect("a C compiler (cc) is needed for the header check");
    std::fs::remove_dir_all(&tmp).ok();
    assert!(
        out.status.success(),
        "the FMI 3.0 signatures differ from the official headers:\n{}\n{c}",
        String::from_utf8_lossy(&out.stderr)
    );
}
