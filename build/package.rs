//! Building the FMU libraries for every platform and zipping them into `.fmu`
//! archives. Used by build.rs and, through `#[path]`, by tests/reproducible.rs,
//! so both build exactly the same way.
//!
//! One nested `cargo build --release --lib` builds the FMU crates for every
//! platform at once (one `--target` each, into its own target dir), with flags
//! that make the binaries depend only on the sources: every absolute path the
//! compiler could embed (workspace, nested target dir, cargo home, toolchain)
//! is remapped, and the Windows linker writes no time stamp. The archives are
//! deterministic too: fixed entry order, fixed time stamps and permissions.

use std::ffi::OsString;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Rust target of the win64 binaries (mingw-w64, no Visual Studio needed).
pub const WIN64_TRIPLE: &str = "x86_64-pc-windows-gnu";

/// The linker rustc uses for [`WIN64_TRIPLE`] unless configured otherwise.
pub const WIN64_LINKER: &str = "x86_64-w64-mingw32-gcc";

/// What to install for the win64 binaries (Debian and rustup).
pub const WIN64_INSTALL: &str = "`rustup target add x86_64-pc-windows-gnu` and Debian's `gcc-mingw-w64-x86-64` \
                                 (or run scripts/setup.sh)";

/// A platform the FMU binaries are built for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The Rust target triple.
    pub triple: String,
    /// The FMI 2.0 folder under `binaries/`.
    pub folder: &'static str,
    /// The FMI 3.0 folder under `binaries/` (`<arch>-<sys>`).
    pub folder3: &'static str,
    windows: bool,
}

impl Platform {
    /// The platform of a Rust target triple, if FMI 2.0 names one for it.
    pub fn of(triple: &str) -> Option<Platform> {
        let (folder, folder3, windows) = match triple {
            t if t.starts_with("x86_64-") && t.contains("-linux-") => ("linux64", "x86_64-linux", false),
            t if t.starts_with("i686-") && t.contains("-linux-") => ("linux32", "x86-linux", false),
            t if t.starts_with("x86_64-") && t.contains("-windows-") => ("win64", "x86_64-windows", true),
            t if t.starts_with("i686-") && t.contains("-windows-") => ("win32", "x86-windows", true),
            _ => return None,
        };
        Some(Platform { triple: triple.to_string(), folder, folder3, windows })
    }

    /// The file cargo writes for the cdylib named `id` (mingw: no `lib` prefix).
    pub fn library_file(&self, id: &str) -> String {
        if self.windows { format!("{id}.dll") } else { format!("lib{id}.so") }
    }

    /// The archive entry of that library: `binaries/<folder>/<id>.<so|dll>`.
    pub fn archive_entry(&self, id: &str) -> String {
        format!("binaries/{}/{id}.{}", self.folder, if self.windows { "dll" } else { "so" })
    }

    /// The FMI 3.0 archive entry of that library: `binaries/<arch>-<sys>/<id>.<so|dll>`.
    pub fn archive_entry3(&self, id: &str) -> String {
        format!("binaries/{}/{id}.{}", self.folder3, if self.windows { "dll" } else { "so" })
    }

    /// Where the nested build leaves the libraries of this platform.
    pub fn library_dir(&self, build_dir: &Path) -> PathBuf {
        build_dir.join(&self.triple).join("release")
    }
}

/// Why the win64 binaries cannot be built here (the missing pieces), or None.
pub fn win64_missing(rustc: &str) -> Option<String> {
    let mut missing = Vec::new();
    let sysroot = Command::new(rustc)
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    let has_std = sysroot.is_some_and(|s| s.join("lib/rustlib").join(WIN64_TRIPLE).join("lib").is_dir());
    if !has_std {
        missing.push(format!("the Rust target {WIN64_TRIPLE}"));
    }
    let linker = win64_linker();
    let has_linker = Command::new(&linker).arg("--version").output().is_ok_and(|o| o.status.success());
    if !has_linker {
        missing.push(format!("the linker {}", linker.to_string_lossy()));
    }
    if missing.is_empty() { None } else { Some(missing.join(" and ")) }
}

/// The win64 linker: cargo's `CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER` if set.
fn win64_linker() -> OsString {
    std::env::var_os("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER").unwrap_or_else(|| WIN64_LINKER.into())
}

/// Absolute paths of the build machine that must not end up in a binary.
#[derive(Clone, Debug)]
pub struct BuildPaths {
    /// The workspace root.
    pub workspace: PathBuf,
    /// The nested build's target dir.
    pub build_dir: PathBuf,
    /// Cargo's home (registry and git sources).
    pub cargo_home: Option<PathBuf>,
    /// The toolchain's sysroot.
    pub sysroot: Option<PathBuf>,
}

impl BuildPaths {
    /// The paths of a build of `workspace` into `build_dir` with `rustc`.
    pub fn new(workspace: &Path, build_dir: &Path, rustc: &str) -> BuildPaths {
        let cargo_home = std::env::var_os("CARGO_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")));
        let sysroot = Command::new(rustc)
            .args(["--print", "sysroot"])
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
        BuildPaths { workspace: workspace.to_path_buf(), build_dir: build_dir.to_path_buf(), cargo_home, sysroot }
    }

    /// Every path above with each alias it is known by (symlinks resolved).
    pub fn all(&self) -> Vec<PathBuf> {
        let mut out = Vec::new();
        for p in [Some(&self.workspace), Some(&self.build_dir), self.cargo_home.as_ref(), self.sysroot.as_ref()]
            .into_iter()
            .flatten()
        {
            out.push(p.clone());
            if let Ok(c) = fs::canonicalize(p)
                && c != *p
            {
                out.push(c);
            }
        }
        out
    }

    /// `--remap-path-prefix` flags for all of them. rustc applies the last
    /// matching one, so the longer paths inside the workspace (the nested target
    /// dir) come after it.
    fn remap_flags(&self) -> Vec<String> {
        let mut pairs: Vec<(PathBuf, &str)> = Vec::new();
        let mut add = |p: &Path, to: &'static str| {
            pairs.push((p.to_path_buf(), to));
            if let Ok(c) = fs::canonicalize(p)
                && c != p
            {
                pairs.push((c, to));
            }
        };
        if let Some(s) = &self.sysroot {
            add(s, "/rust-toolchain");
        }
        if let Some(h) = &self.cargo_home {
            add(h, "/cargo");
        }
        add(&self.workspace, "/helmsman");
        add(&self.build_dir, "/helmsman-build");
        pairs.into_iter().map(|(from, to)| format!("--remap-path-prefix={}={to}", from.display())).collect()
    }
}

/// The rustflags of the FMU libraries for `platform`.
pub fn rustflags(platform: &Platform, paths: &BuildPaths) -> Vec<String> {
    let mut flags = paths.remap_flags();
    if platform.windows {
        // GNU ld orders the import tables by input file name (SORT in its PE
        // linker script), comparing mingw's import libraries with rustc's
        // temporary archives in the target dir: so that order would depend on
        // where the target dir is. Links to the import libraries inside the
        // target dir make it the same everywhere.
        flags.push("-L".into());
        flags.push(format!("native={}", mingw_lib_dir(&paths.build_dir).display()));
        // No time stamp in the PE header and export table, and the C runtime
        // parts mingw would otherwise take from libgcc_s/libwinpthread DLLs
        // linked statically: the DLL needs only system DLLs.
        flags
            .extend(["-C", "link-arg=-Wl,--no-insert-timestamp", "-C", "target-feature=+crt-static"].map(String::from));
    }
    flags
}

/// Where the nested build links mingw's import libraries from.
fn mingw_lib_dir(build_dir: &Path) -> PathBuf {
    build_dir.join("mingw-lib")
}

/// Fills [`mingw_lib_dir`] with links to (or, without symlinks, copies of)
/// every import library of the mingw-w64 toolchain.
fn link_mingw_libs(build_dir: &Path) -> Result<(), String> {
    let out = Command::new(win64_linker())
        .arg("-print-file-name=libkernel32.a")
        .output()
        .map_err(|e| format!("cannot run the win64 linker: {e}"))?;
    let kernel32 = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let src = kernel32.parent().filter(|_| kernel32.is_file()).ok_or("mingw-w64 has no libkernel32.a")?;
    let dir = mingw_lib_dir(build_dir);
    fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for e in fs::read_dir(src).map_err(|e| format!("{}: {e}", src.display()))? {
        let from = e.map_err(|e| e.to_string())?.path();
        if from.extension().is_none_or(|x| x != "a") {
            continue;
        }
        let to = dir.join(from.file_name().unwrap_or_default());
        if to.symlink_metadata().is_ok() {
            continue;
        }
        #[cfg(unix)]
        let made = std::os::unix::fs::symlink(&from, &to);
        #[cfg(not(unix))]
        let made = fs::copy(&from, &to).map(|_| ());
        made.map_err(|e| format!("cannot link {}: {e}", to.display()))?;
    }
    Ok(())
}

/// A TOML basic string.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// One nested cargo build of the FMU libraries.
pub struct NestedBuild<'a> {
    /// The cargo to run (`$CARGO`).
    pub cargo: &'a str,
    /// The paths (workspace, target dir, ...) of this build.
    pub paths: &'a BuildPaths,
    /// The platforms to build for.
    pub platforms: &'a [Platform],
    /// The cargo packages to build.
    pub packages: &'a [&'a str],
    /// Pass `--offline`.
    pub offline: bool,
}

impl NestedBuild<'_> {
    /// Runs the build; the libraries are then in each platform's [`Platform::library_dir`].
    pub fn run(&self) -> Result<(), String> {
        let mut cmd = Command::new(self.cargo);
        cmd.current_dir(&self.paths.workspace)
            .args(["build", "--release", "--lib", "--locked"])
            .arg("--target-dir")
            .arg(&self.paths.build_dir)
            .env("CARGO_BUILD_BUILD_DIR", &self.paths.build_dir)
            // Flags, wrappers and settings meant for the outer build (clippy,
            // coverage, a user's RUSTFLAGS) must not leak into the FMU binaries:
            // they get exactly the flags below.
            .env_remove("CARGO_ENCODED_RUSTFLAGS")
            .env_remove("RUSTFLAGS")
            .env_remove("CARGO_BUILD_RUSTFLAGS")
            .env_remove("CARGO_BUILD_TARGET")
            .env_remove("RUSTC_WORKSPACE_WRAPPER")
            .env_remove("CARGO_TARGET_DIR")
            .env_remove("CARGO_PRIMARY_PACKAGE")
            .env_remove("OUT_DIR");
        if self.offline {
            cmd.arg("--offline");
        }
        if self.platforms.iter().any(|p| p.windows) {
            link_mingw_libs(&self.paths.build_dir)?;
        }
        for p in self.platforms {
            let flags: Vec<String> = rustflags(p, self.paths).iter().map(|f| toml_string(f)).collect();
            cmd.args(["--target", &p.triple]);
            cmd.arg("--config").arg(format!("target.{}.rustflags=[{}]", p.triple, flags.join(", ")));
        }
        for p in self.packages {
            cmd.args(["-p", p]);
        }
        let out = cmd.output().map_err(|e| format!("cannot run the nested cargo build: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "the nested build of the FMU libraries failed:\n{}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        Ok(())
    }
}

/// The `.fmu` archive of a model: modelDescription.xml, one binary per platform
/// (in the order given), documentation/index.html.
pub fn fmu_archive(info: &'static fmi2::ModelInfo, binaries: &[(String, Vec<u8>)]) -> Result<Vec<u8>, String> {
    let xml = fmi2::describe::model_description(info)?;
    let html = fmi2::describe::documentation(info);
    let mut files: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    files.extend(binaries.iter().map(|(name, data)| (name.clone(), data.as_slice())));
    files.push(("documentation/index.html".into(), html.as_bytes()));
    zip_files(&files)
}

/// The FMI 3.0 `.fmu` archive of a model: its FMI 3.0 modelDescription.xml,
/// the very same libraries as the FMI 2.0 archive (they export both
/// versions' functions) under the FMI 3.0 platform folders, and the
/// documentation. `binaries` are as [`read_binaries`] returns them.
pub fn fmu_archive3(
    info: &'static fmi2::ModelInfo,
    platforms: &[Platform],
    binaries: &[(String, Vec<u8>)],
) -> Result<Vec<u8>, String> {
    let xml = fmi2::describe::model_description_fmi3(info)?;
    let html = fmi2::describe::documentation_fmi3(info);
    let mut files: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    for (p, (_, data)) in platforms.iter().zip(binaries) {
        files.push((p.archive_entry3(info.model_identifier), data.as_slice()));
    }
    files.push(("documentation/index.html".into(), html.as_bytes()));
    zip_files(&files)
}

/// Reads the libraries of model `id` for every platform from `build_dir`:
/// (archive entry, bytes).
pub fn read_binaries(id: &str, platforms: &[Platform], build_dir: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    platforms
        .iter()
        .map(|p| {
            let lib = p.library_dir(build_dir).join(p.library_file(id));
            let data = fs::read(&lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
            Ok((p.archive_entry(id), data))
        })
        .collect()
}

/// A deterministic zip of the given files, in the given order: fixed time
/// stamps (1980-01-01, the zip epoch) and permissions.
pub fn zip_files(files: &[(String, &[u8])]) -> Result<Vec<u8>, String> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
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
pub fn write_if_changed(path: &Path, data: &[u8]) -> Result<(), String> {
    if fs::read(path).is_ok_and(|old| old == data) {
        return Ok(());
    }
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, data).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    fs::rename(&tmp, path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
