//! Reproducible builds: a second clean build of the same sources, in another
//! folder with another target dir, gives byte-identical `.fmu` archives, and
//! no binary holds an absolute path of the machine that built it.
//!
//! The second build is the nested FMU build of build.rs (build/package.rs,
//! included here) run on a copy of the workspace in a temporary folder: one
//! release build of the FMU crates for every platform the archives hold.

#[allow(dead_code)]
#[path = "../build/package.rs"]
mod package;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::Instant;

use package::{BuildPaths, NestedBuild, Platform};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Copies the sources of the workspace (no target dirs, no VCS, no venv).
fn copy_sources(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let name = e.file_name();
        let ty = e.file_type().unwrap();
        if ty.is_dir() {
            if [".git", ".venv", "target", "node_modules", "__pycache__", ".pytest_cache"]
                .contains(&name.to_string_lossy().as_ref())
            {
                continue;
            }
            copy_sources(&e.path(), &to.join(&name));
        } else if ty.is_file() {
            std::fs::copy(e.path(), to.join(&name)).unwrap();
        }
    }
}

/// (cargo package, library name = modelIdentifier) of every crate in fmus/.
fn fmu_crates() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(root().join("fmus")).unwrap() {
        let toml = std::fs::read_to_string(e.unwrap().path().join("Cargo.toml")).unwrap();
        let (mut section, mut package, mut lib) = (String::new(), None, None);
        for line in toml.lines().map(str::trim) {
            if line.starts_with('[') {
                section = line.to_string();
            } else if let Some(v) = line.strip_prefix("name").map(str::trim).and_then(|l| l.strip_prefix('=')) {
                let v = v.trim().trim_matches('"').to_string();
                match section.as_str() {
                    "[package]" => package = Some(v),
                    "[lib]" => lib = Some(v),
                    _ => {}
                }
            }
        }
        out.push((package.expect("package name"), lib.expect("lib name")));
    }
    out.sort();
    out
}

fn entries(archive: &Path) -> Vec<(String, Vec<u8>)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(archive).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut e = zip.by_index(i).unwrap();
            let mut data = Vec::new();
            e.read_to_end(&mut data).unwrap();
            (e.name().to_string(), data)
        })
        .collect()
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    !needle.is_empty() && haystack.windows(needle.len()).any(|w| w == needle)
}

#[test]
fn a_second_clean_build_elsewhere_gives_byte_identical_archives() {
    let fmu_dir = helmsman::fmus::dir();
    let crates: Vec<(String, String)> =
        fmu_crates().into_iter().filter(|(_, id)| fmu_dir.join(format!("{id}.fmu")).is_file()).collect();
    assert!(!crates.is_empty(), "no FMU in {}", fmu_dir.display());

    // The platforms the build put into the archives.
    let first = entries(&fmu_dir.join(format!("{}.fmu", crates[0].1)));
    let platforms: Vec<Platform> = ["x86_64-unknown-linux-gnu", package::WIN64_TRIPLE]
        .into_iter()
        .filter_map(Platform::of)
        .filter(|p| first.iter().any(|(n, _)| n.starts_with(&format!("binaries/{}/", p.folder))))
        .collect();
    let folders: Vec<&str> = platforms.iter().map(|p| p.folder).collect();
    println!("platforms in the archives: {folders:?}");
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        assert!(folders.contains(&"win64"), "CI builds win64 too");
    }

    let tmp = std::env::temp_dir().join(format!("helmsman-reproducible-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let src = tmp.join("src");
    copy_sources(&root(), &src);
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let paths = BuildPaths::new(&src, &tmp.join("build"), &rustc);
    let packages: Vec<&str> = crates.iter().map(|(p, _)| p.as_str()).collect();
    let t = Instant::now();
    NestedBuild { cargo: &cargo, paths: &paths, platforms: &platforms, packages: &packages, offline: false }
        .run()
        .unwrap();
    println!("second build ({folders:?}): {:.0} s", t.elapsed().as_secs_f64());

    let original = BuildPaths::new(&root(), &root().join("target/fmu-build"), &rustc);
    let mut forbidden: Vec<PathBuf> = paths.all();
    forbidden.extend(original.all());
    let mut failures = Vec::new();
    for (_, id) in &crates {
        let info = fmu_interface::all().into_iter().find(|i| i.model_identifier == id.as_str()).unwrap();
        let binaries = package::read_binaries(id, &platforms, &paths.build_dir).unwrap();
        let second = package::fmu_archive(info, &binaries).unwrap();
        let path = fmu_dir.join(format!("{id}.fmu"));
        let built = std::fs::read(&path).unwrap();
        if second == built {
            println!("{id}.fmu: {} bytes, byte-identical", built.len());
        } else {
            let a = entries(&path);
            let b = entries_of(&second, &tmp.join(format!("{id}.fmu")));
            let differ: Vec<&str> = a.iter().zip(&b).filter(|(x, y)| x != y).map(|(x, _)| x.0.as_str()).collect();
            failures.push(format!("{id}.fmu differs between the two builds (entries {differ:?})"));
        }
        // The FMI 3.0 twin from the same second build.
        let second3 = package::fmu_archive3(info, &platforms, &binaries).unwrap();
        let path3 = fmu_dir.join("fmi3").join(format!("{id}.fmu"));
        if std::fs::read(&path3).is_ok_and(|b| b == second3) {
            println!("fmi3/{id}.fmu: {} bytes, byte-identical", second3.len());
        } else {
            failures.push(format!("fmi3/{id}.fmu differs between the two builds (or is missing)"));
        }
        // No absolute path of either build in any binary.
        for (name, data) in entries(&path).iter().filter(|(n, _)| n.starts_with("binaries/")) {
            for p in &forbidden {
                if contains(data, p.to_string_lossy().as_bytes()) {
                    failures.push(format!("{id}.fmu: {name} holds the build path {}", p.display()));
                }
            }
        }
    }
    std::fs::remove_dir_all(&tmp).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn entries_of(bytes: &[u8], scratch: &Path) -> Vec<(String, Vec<u8>)> {
    std::fs::write(scratch, bytes).unwrap();
    entries(scratch)
}
