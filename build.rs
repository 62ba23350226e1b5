//! Builds the FMU cdylibs with a nested `cargo build --release` and packages each
//! as `target/fmu/<Model>.fmu` (modelDescription.xml generated from the model's
//! variable table, the release binary, documentation/index.html).
//!
//! A build script runs before its own crate compiles, so the cdylibs are built by
//! a second cargo with its own target dir (sharing the outer one deadlocks on its
//! lock). Set `HELMSMAN_SKIP_FMU_BUILD=1` to skip this (e.g. for rust-analyzer).

use std::env;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "build/ssp.rs"]
mod ssp;

/// (cargo package, modelIdentifier) of every FMU, from the one list in
/// `fmu_interface` (the package of model `FooBar` is `fmus/foo-bar`).
fn fmus() -> Vec<(String, &'static str)> {
    fmu_interface::all().iter().map(|i| (fmu_interface::package_name(i.model_identifier), i.model_identifier)).collect()
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let manifest_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?);
    for p in ["build.rs", "Cargo.toml", "Cargo.lock", "crates/fmi2/src", "crates/fmi2/Cargo.toml", "crates/models/src"]
    {
        println!("cargo:rerun-if-changed={p}");
    }
    for p in ["crates/models/Cargo.toml", "crates/interface/src", "crates/interface/doc", "crates/interface/Cargo.toml"]
    {
        println!("cargo:rerun-if-changed={p}");
    }
    println!("cargo:rerun-if-env-changed=HELMSMAN_SKIP_FMU_BUILD");
    println!("cargo:rerun-if-env-changed=CARGO_TARGET_DIR");

    let target_dir = match env::var_os("CARGO_TARGET_DIR") {
        Some(d) => manifest_dir.join(d),
        None => manifest_dir.join("target"),
    };
    let fmu_dir = target_dir.join("fmu");
    println!("cargo:rerun-if-changed=fmus");
    // `helmsman::fmus::ALL`, generated from the same list.
    let mut list = String::from("/// Paths by model identifier, as packaged by build.rs.\n");
    list.push_str(&format!("pub const ALL: [(&str, &str); {}] = [\n", fmus().len()));
    for (package, id) in fmus() {
        println!("cargo:rerun-if-changed=fmus/{package}");
        let path = fmu_dir.join(format!("{id}.fmu"));
        list.push_str(&format!("    ({id:?}, {:?}),\n", path.display().to_string()));
    }
    list.push_str("];\n");
    let out_dir = PathBuf::from(env::var("OUT_DIR").map_err(|e| e.to_string())?);
    fs::write(out_dir.join("fmus.rs"), list).map_err(|e| format!("cannot write fmus.rs: {e}"))?;
    if env::var_os("HELMSMAN_SKIP_FMU_BUILD").is_some_and(|v| !v.is_empty() && v != "0") {
        println!("cargo:warning=HELMSMAN_SKIP_FMU_BUILD is set: the FMUs in {} were not rebuilt", fmu_dir.display());
        return Ok(());
    }

    let target = env::var("TARGET").map_err(|e| e.to_string())?;
    let host = env::var("HOST").map_err(|e| e.to_string())?;
    let platform = fmi_platform(&target)?;
    let build_dir = target_dir.join("fmu-build");
    let cargo = env::var("CARGO").unwrap_or_else(|_| "cargo".into());

    let mut cmd = Command::new(cargo);
    cmd.current_dir(&manifest_dir)
        .args(["build", "--release", "--lib", "--locked"])
        .arg("--target-dir")
        .arg(&build_dir)
        .env("CARGO_BUILD_BUILD_DIR", &build_dir)
        // Flags and wrappers meant for the outer build (clippy, coverage) must not
        // leak into the FMU binaries.
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_PRIMARY_PACKAGE");
    if env::var("CARGO_NET_OFFLINE").is_ok_and(|v| v == "true" || v == "1") {
        cmd.arg("--offline");
    }
    if target != host {
        cmd.args(["--target", &target]);
    }
    for (package, _) in fmus() {
        cmd.args(["-p", &package]);
    }
    let out = cmd.output().map_err(|e| format!("cannot run the nested cargo build: {e}"))?;
    if !out.status.success() {
        return Err(format!("the nested build of the FMU libraries failed:\n{}", String::from_utf8_lossy(&out.stderr)));
    }
    let lib_dir = if target != host { build_dir.join(&target).join("release") } else { build_dir.join("release") };

    fs::create_dir_all(&fmu_dir).map_err(|e| format!("cannot create {}: {e}", fmu_dir.display()))?;
    for (_, id) in fmus() {
        let info = fmu_interface::all()
            .into_iter()
            .find(|i| i.model_identifier == id)
            .ok_or_else(|| format!("no model table for {id}"))?;
        let lib = lib_dir.join(format!("lib{id}.so"));
        let binary = fs::read(&lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
        let xml = fmi2::describe::model_description(info)?;
        let html = fmi2::describe::documentation(info);
        let files: Vec<(String, &[u8])> = vec![
            ("modelDescription.xml".into(), xml.as_bytes()),
            (format!("binaries/{platform}/{id}.so"), &binary),
            ("documentation/index.html".into(), html.as_bytes()),
        ];
        let archive = zip_files(&files)?;
        write_if_changed(&fmu_dir.join(format!("{id}.fmu")), &archive)?;
        // OSP-IS: libcosim looks for <modelName>_OspModelDescription.xml beside the .fmu.
        let osp = format!("{id}_OspModelDescription.xml");
        let src = manifest_dir.join("examples/osp").join(&osp);
        if src.is_file() {
            println!("cargo:rerun-if-changed=examples/osp/{osp}");
            let xml = fs::read(&src).map_err(|e| format!("cannot read {}: {e}", src.display()))?;
            write_if_changed(&fmu_dir.join(&osp), &xml)?;
        }
    }
    ssp::write_course_keeping(&fmu_dir)?;
    Ok(())
}

/// The FMI 2.0 platform folder name of a Rust target triple.
fn fmi_platform(target: &str) -> Result<&'static str, String> {
    match target {
        t if t.starts_with("x86_64-") && t.contains("-linux-") => Ok("linux64"),
        t if t.starts_with("i686-") && t.contains("-linux-") => Ok("linux32"),
        t => Err(format!("FMI 2.0 defines no binaries folder for target {t}; only Linux is packaged")),
    }
}

/// A deterministic zip (fixed timestamps) of the given files.
fn zip_files(files: &[(String, &[u8])]) -> Result<Vec<u8>, String> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (name, data) in files {
        zip.start_file(name.as_str(), options).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(data).map_err(|e| format!("zip {name}: {e}"))?;
    }
    let cursor = zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(cursor.into_inner())
}

/// Writes through a temporary file and a rename, and not at all when nothing
/// changed, so readers never see half a file and mtimes stay put.
fn write_if_changed(path: &Path, data: &[u8]) -> Result<(), String> {
    if fs::read(path).is_ok_and(|old| old == data) {
        return Ok(());
    }
    let tmp = path.with_extension("fmu.tmp");
    fs::write(&tmp, data).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    fs::rename(&tmp, path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
