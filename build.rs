//! Builds the FMU cdylibs with a nested `cargo build --release` and packages each
//! as `target/fmu/<Model>.fmu` (modelDescription.xml generated from the model's
//! variable table, one binary per platform — `binaries/linux64/<id>.so` and,
//! when the mingw-w64 cross toolchain is installed, `binaries/win64/<id>.dll` —
//! and documentation/index.html), and as its FMI 3.0 twin
//! `target/fmu/fmi3/<Model>.fmu` (the FMI 3.0 modelDescription, the same
//! libraries under `binaries/x86_64-linux/` and `binaries/x86_64-windows/`).
//!
//! A build script runs before its own crate compiles, so the cdylibs are built by
//! a second cargo with its own target dir (sharing the outer one deadlocks on its
//! lock). Set `HELMSMAN_SKIP_FMU_BUILD=1` to skip this (e.g. for rust-analyzer),
//! `HELMSMAN_SKIP_WIN64=1` to build linux64 only. How the binaries are built and
//! zipped (reproducibly) is in build/package.rs.

use std::env;
use std::fs;
use std::path::PathBuf;

#[allow(dead_code)] // parts only tests/reproducible.rs uses
#[path = "build/package.rs"]
mod package;
#[path = "build/ssp.rs"]
mod ssp;

use package::{NestedBuild, Platform};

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

fn flag(name: &str) -> bool {
    println!("cargo:rerun-if-env-changed={name}");
    env::var_os(name).is_some_and(|v| !v.is_empty() && v != "0")
}

fn run() -> Result<(), String> {
    let manifest_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?);
    for p in ["build.rs", "build/package.rs", "Cargo.toml", "Cargo.lock", "crates/fmi2/src", "crates/fmi2/Cargo.toml"] {
        println!("cargo:rerun-if-changed={p}");
    }
    for p in [
        "crates/models/src",
        "crates/models/Cargo.toml",
        "crates/interface/src",
        "crates/interface/doc",
        "crates/interface/Cargo.toml",
    ] {
        println!("cargo:rerun-if-changed={p}");
    }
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
    if flag("HELMSMAN_SKIP_FMU_BUILD") {
        println!("cargo:warning=HELMSMAN_SKIP_FMU_BUILD is set: the FMUs in {} were not rebuilt", fmu_dir.display());
        return Ok(());
    }

    // The platforms: the target's (or, when cross-compiling the master to a
    // platform of its own, the host's), and win64 when its toolchain is there.
    let target = env::var("TARGET").map_err(|e| e.to_string())?;
    let host = env::var("HOST").map_err(|e| e.to_string())?;
    let rustc = env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let primary = Platform::of(&target)
        .filter(|p| p.folder.starts_with("linux"))
        .or_else(|| Platform::of(&host))
        .ok_or_else(|| format!("FMI 2.0 defines no binaries folder for target {target}"))?;
    let mut platforms = vec![primary];
    let win64 = Platform::of(package::WIN64_TRIPLE).expect("win64 is an FMI platform");
    if !platforms.contains(&win64) && !flag("HELMSMAN_SKIP_WIN64") {
        match package::win64_missing(&rustc) {
            None => platforms.push(win64),
            Some(missing) => {
                println!(
                    "cargo:warning=the FMUs hold linux64 binaries only: {missing} not installed; for win64 install {}",
                    package::WIN64_INSTALL
                );
                // Look again once something is installed.
                println!("cargo:rerun-if-env-changed=PATH");
                println!("cargo:rerun-if-env-changed=CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER");
                if let Some(s) = package::BuildPaths::new(&manifest_dir, &target_dir, &rustc).sysroot {
                    println!("cargo:rerun-if-changed={}", s.join("lib/rustlib").display());
                }
                for dir in env::split_paths(&env::var_os("PATH").unwrap_or_default()).filter(|d| d.is_dir()) {
                    println!("cargo:rerun-if-changed={}", dir.display());
                }
            }
        }
    }

    let build_dir = target_dir.join("fmu-build");
    let cargo = env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let paths = package::BuildPaths::new(&manifest_dir, &build_dir, &rustc);
    let fmu_list = fmus();
    let packages: Vec<&str> = fmu_list.iter().map(|(p, _)| p.as_str()).collect();
    NestedBuild {
        cargo: &cargo,
        paths: &paths,
        platforms: &platforms,
        packages: &packages,
        offline: env::var("CARGO_NET_OFFLINE").is_ok_and(|v| v == "true" || v == "1"),
    }
    .run()?;

    fs::create_dir_all(&fmu_dir).map_err(|e| format!("cannot create {}: {e}", fmu_dir.display()))?;
    let fmu3_dir = fmu_dir.join("fmi3");
    fs::create_dir_all(&fmu3_dir).map_err(|e| format!("cannot create {}: {e}", fmu3_dir.display()))?;
    for (_, id) in fmus() {
        let info = fmu_interface::all()
            .into_iter()
            .find(|i| i.model_identifier == id)
            .ok_or_else(|| format!("no model table for {id}"))?;
        let binaries = package::read_binaries(id, &platforms, &build_dir)?;
        package::write_if_changed(&fmu_dir.join(format!("{id}.fmu")), &package::fmu_archive(info, &binaries)?)?;
        // The FMI 3.0 twin: the same libraries (they export both versions).
        let fmu3 = package::fmu_archive3(info, &platforms, &binaries)?;
        package::write_if_changed(&fmu3_dir.join(format!("{id}.fmu")), &fmu3)?;
        // OSP-IS: libcosim looks for <modelName>_OspModelDescription.xml beside the .fmu.
        let osp = format!("{id}_OspModelDescription.xml");
        let src = manifest_dir.join("examples/osp").join(&osp);
        if src.is_file() {
            println!("cargo:rerun-if-changed=examples/osp/{osp}");
            let xml = fs::read(&src).map_err(|e| format!("cannot read {}: {e}", src.display()))?;
            package::write_if_changed(&fmu_dir.join(&osp), &xml)?;
        }
    }
    ssp::write_course_keeping(&fmu_dir)?;
    Ok(())
}
