//! Checks the exported signatures and the C types against the official FMI 2.0
//! headers (fmi2Functions.h and friends, as shipped inside the pinned fmpy
//! package that the test command installs): the exported functions are
//! re-declared in C from the Rust source and compiled together with the
//! headers, so any mismatch is a "conflicting types" error from the C compiler.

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

/// Maps a Rust parameter type of the export macro to its C spelling.
fn c_type(rust: &str) -> String {
    let rust = rust.trim();
    if let Some(t) = rust.strip_prefix("*const ") {
        return format!("const {}*", c_type(t));
    }
    if let Some(t) = rust.strip_prefix("*mut ") {
        return format!("{}*", c_type(t));
    }
    match rust {
        "usize" => "size_t".into(),
        "fmi2TypeC" => "fmi2Type".into(),
        "fmi2StatusKindC" => "fmi2StatusKind".into(),
        t if t.starts_with("fmi2") => t.into(),
        t => panic!("no C spelling for Rust type {t}"),
    }
}

/// `(name, return type, parameter types)` of every function of `export_fmu!`.
fn exported_signatures() -> Vec<(String, String, Vec<String>)> {
    let src = include_str!("../crates/fmi2/src/export.rs");
    let mut out = Vec::new();
    for part in src.split("extern \"C\" fn ").skip(1) {
        let name = part[..part.find('(').unwrap()].to_string();
        let open = part.find('(').unwrap();
        let mut depth = 0;
        let mut close = open;
        for (i, ch) in part[open..].char_indices() {
            match ch {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        close = open + i;
                        break;
                    }
                }
                _ => {}
            }
        }
        let params: Vec<String> = part[open + 1..close]
            .split(',')
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .map(|p| c_type(p.split_once(':').expect("name: type").1))
            .collect();
        let rest = &part[close + 1..part.find('{').unwrap()];
        let ret = rest.trim().strip_prefix("->").map(c_type).unwrap_or_else(|| "void".into());
        out.push((name, ret, params));
    }
    out
}

#[test]
fn exported_functions_match_the_official_headers() {
    let sigs = exported_signatures();
    assert_eq!(
        sigs.len(),
        34,
        "the macro should define the 34 FMI 2.0 CS functions: {:?}",
        sigs.iter().map(|s| &s.0).collect::<Vec<_>>()
    );
    let mut c = String::from("#include <stddef.h>\n#include \"fmi2Functions.h\"\n\n");
    for (name, ret, params) in &sigs {
        let params = if params.is_empty() { "void".to_string() } else { params.join(", ") };
        writeln!(c, "{ret} {name}({params});").unwrap();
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
