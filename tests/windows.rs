//! The win64 binaries: every archive holds linux64 and win64; each DLL exports
//! exactly the FMI 2.0 functions and imports only Windows system DLLs; and,
//! under Wine (a throwaway prefix in `target/wine`, `WINEDEBUG=-all`), the
//! DLLs driven by the project's master cross-compiled as `helmsman.exe` and by
//! this test compiled for Windows give the linux64 results bit for bit: the
//! paper scenario for laws 1–4, FMU states serialized on one platform and
//! restored on the other, the ABI part of the bad-input battery
//! (tests/battery.rs compiled for Windows), and Windows paths (`C:\...`, UNC,
//! backslashes in scenario files, `file:///C:/...` resource URIs).
//!
//! Without Wine or the mingw-w64 toolchain the Wine tests are skipped with a
//! message, except under `CI=true`, where they fail.

use std::path::{Path, PathBuf};

use fmi2::import::{Causality, Fmu, VarKind};

/// The paper scenario's communication step and length (SPEC §4).
const STEP: f64 = 0.01;
const STEPS: usize = 15_000;
/// Where the FMU-state test serializes and restores.
const SPLIT: usize = 5_000;

/// The paper scenario's instances: (name, modelIdentifier).
const INSTANCES: [(&str, &str); 3] =
    [("ship", "NomotoShip"), ("controller", "CourseController"), ("reference", "HeadingReference")];

/// The Real outputs and locals of a model: what the comparisons read.
fn observed(md: &fmi2::import::ModelDescription) -> Vec<(String, u32)> {
    md.variables
        .iter()
        .filter(|v| matches!(v.causality, Causality::Output | Causality::Local))
        .filter(|v| matches!(v.kind, VarKind::Real { .. }))
        .map(|v| (v.name.clone(), v.value_reference))
        .collect()
}

/// The paper scenario (Gauss-Seidel, SPEC §8) through the FMUs `paths` with
/// `law`, from step `from` (restoring `states`, serialized FMU states of the
/// three instances, when given) to the end. Returns every observed variable
/// of every instance at every step (as bits) and the serialized states at
/// step `save_at`.
fn paper_run(
    paths: &[PathBuf; 3],
    law: i32,
    states: Option<&[Vec<u8>]>,
    from: usize,
    save_at: Option<usize>,
) -> (Vec<u64>, Vec<Vec<u8>>) {
    let fmus: Vec<Fmu> =
        paths.iter().map(|p| Fmu::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))).collect();
    let mut inst: Vec<_> = fmus.iter().map(|f| f.instantiate("paper", false).unwrap()).collect();
    let vr = |k: usize, name: &str| fmus[k].model_description().value_reference(name).unwrap();
    inst[1].set_integer(&[vr(1, "law")], &[law]).unwrap();
    for i in inst.iter_mut() {
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
    }
    if let Some(states) = states {
        for (i, bytes) in inst.iter_mut().zip(states) {
            let s = i.deserialize_fmu_state(bytes).expect("a serialized state of the other platform is accepted");
            i.set_fmu_state(&s).unwrap();
            i.free_fmu_state(s).unwrap();
        }
    }
    let observe: Vec<Vec<u32>> =
        fmus.iter().map(|f| observed(f.model_description()).into_iter().map(|(_, r)| r).collect()).collect();
    let ship_out = [vr(0, "heading"), vr(0, "yaw_rate"), vr(0, "rudder_angle")];
    let ref_out = [vr(2, "heading_desired"), vr(2, "yaw_rate_desired"), vr(2, "yaw_accel_desired")];
    let ctl_in: Vec<u32> =
        ["heading_desired", "yaw_rate_desired", "yaw_accel_desired", "heading", "yaw_rate", "rudder_angle"]
            .iter()
            .map(|n| vr(1, n))
            .collect();
    let (delta_c, ship_in) = (vr(1, "rudder_command"), vr(0, "rudder_command"));
    let mut samples = Vec::new();
    let mut saved = Vec::new();
    let mut buf = vec![0.0; 64];
    for k in from..=STEPS {
        // Outputs at t_k, then the controller's direct feedthrough.
        let mut u = [0.0; 6];
        inst[2].get_real(&ref_out, &mut u[..3]).unwrap();
        inst[0].get_real(&ship_out, &mut u[3..]).unwrap();
        inst[1].set_real(&ctl_in, &u).unwrap();
        let mut d = [0.0];
        inst[1].get_real(&[delta_c], &mut d).unwrap();
        inst[0].set_real(&[ship_in], &d).unwrap();
        for (i, vrs) in inst.iter_mut().zip(&observe) {
            buf.resize(vrs.len(), 0.0);
            i.get_real(vrs, &mut buf).unwrap();
            samples.extend(buf.iter().map(|x| x.to_bits()));
        }
        if save_at == Some(k) {
            for i in inst.iter_mut() {
                let s = i.get_fmu_state().unwrap();
                saved.push(i.serialize_fmu_state(&s).unwrap());
                i.free_fmu_state(s).unwrap();
            }
        }
        if k < STEPS {
            let t = k as f64 * STEP;
            for i in inst.iter_mut() {
                i.do_step(t, STEP, true).unwrap();
            }
        }
    }
    (samples, saved)
}

// ------------------------------------------------------------ the Windows side

/// The entry point of this test compiled for Windows and run under Wine by the
/// host side; does nothing unless `HELMSMAN_WINE_CASE` is set.
#[cfg(windows)]
#[test]
fn wine_child() {
    let Ok(case) = std::env::var("HELMSMAN_WINE_CASE") else { return };
    let dir = PathBuf::from(std::env::var("HELMSMAN_WINE_DIR").expect("HELMSMAN_WINE_DIR"));
    let paths = INSTANCES.map(|(_, id)| dir.join(format!("{id}.fmu")));
    match case.as_str() {
        // Restore the states the linux64 binaries wrote at SPLIT and continue;
        // then a run of its own, serializing at SPLIT for the reverse check.
        "states" => {
            for law in 1..=4 {
                let states: Vec<Vec<u8>> = INSTANCES
                    .iter()
                    .map(|(name, _)| std::fs::read(dir.join(format!("law{law}-{name}.linux64.state"))).unwrap())
                    .collect();
                let (cont, _) = paper_run(&paths, law, Some(&states), SPLIT, None);
                std::fs::write(dir.join(format!("law{law}.win64-continued.bits")), bits_bytes(&cont)).unwrap();
                let (full, saved) = paper_run(&paths, law, None, 0, Some(SPLIT));
                std::fs::write(dir.join(format!("law{law}.win64-full.bits")), bits_bytes(&full)).unwrap();
                for ((name, _), s) in INSTANCES.iter().zip(&saved) {
                    std::fs::write(dir.join(format!("law{law}-{name}.win64.state")), s).unwrap();
                }
            }
        }
        // Resource URIs of FMUs unpacked on a Windows drive: file:///C:/...,
        // accepted by the FMU without a warning.
        "resources" => {
            for p in &paths {
                let fmu = Fmu::open(p).unwrap();
                let uri = fmu.resource_uri().to_string();
                assert!(uri.starts_with("file:///") && uri.as_bytes().get(9) == Some(&b':'), "{uri}");
                let i = fmu.instantiate("uri", true).unwrap();
                let warnings: Vec<_> =
                    i.take_messages().into_iter().filter(|m| m.message.contains("resource")).collect();
                assert!(warnings.iter().all(|m| m.status == fmi2::types::fmi2Status::fmi2OK), "{uri}: {warnings:?}");
                println!("{}: {uri}", p.display());
            }
        }
        other => panic!("unknown case {other}"),
    }
    println!("WINE-CHILD-OK {case}");
}

#[cfg(windows)]
fn bits_bytes(bits: &[u64]) -> Vec<u8> {
    bits.iter().flat_map(|b| b.to_le_bytes()).collect()
}

#[cfg(not(windows))]
mod host {
    use super::*;
    use std::collections::BTreeMap;
    use std::io::Read;
    use std::process::{Command, Output, Stdio};
    use std::sync::OnceLock;
    use std::time::{Duration, Instant};

    const WIN64_TRIPLE: &str = "x86_64-pc-windows-gnu";
    const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

    /// The 25 common and 9 Co-Simulation functions of FMI 2.0.
    const FMI2_FUNCTIONS: [&str; 34] = [
        "fmi2CancelStep",
        "fmi2DeSerializeFMUstate",
        "fmi2DoStep",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2FreeFMUstate",
        "fmi2FreeInstance",
        "fmi2GetBoolean",
        "fmi2GetBooleanStatus",
        "fmi2GetDirectionalDerivative",
        "fmi2GetFMUstate",
        "fmi2GetInteger",
        "fmi2GetIntegerStatus",
        "fmi2GetReal",
        "fmi2GetRealOutputDerivatives",
        "fmi2GetRealStatus",
        "fmi2GetStatus",
        "fmi2GetString",
        "fmi2GetStringStatus",
        "fmi2GetTypesPlatform",
        "fmi2GetVersion",
        "fmi2Instantiate",
        "fmi2Reset",
        "fmi2SerializeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SetBoolean",
        "fmi2SetDebugLogging",
        "fmi2SetFMUstate",
        "fmi2SetInteger",
        "fmi2SetReal",
        "fmi2SetRealInputDerivatives",
        "fmi2SetString",
        "fmi2SetupExperiment",
        "fmi2Terminate",
    ];

    fn root() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    /// The target dir this test was built in (…/target/release/deps/windows-…).
    fn target_dir() -> PathBuf {
        let exe = std::env::current_exe().unwrap();
        exe.ancestors().nth(3).map(Path::to_path_buf).unwrap_or_else(|| root().join("target"))
    }

    fn in_ci() -> bool {
        std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
    }

    fn entry(archive: &Path, name: &str) -> Option<Vec<u8>> {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(archive).ok()?).ok()?;
        let mut e = zip.by_name(name).ok()?;
        let mut out = Vec::new();
        e.read_to_end(&mut out).ok()?;
        Some(out)
    }

    fn dll(id: &str) -> Vec<u8> {
        let p = helmsman::fmus::path(id).unwrap();
        entry(&p, &format!("binaries/win64/{id}.dll"))
            .unwrap_or_else(|| panic!("{} has no binaries/win64/{id}.dll", p.display()))
    }

    // -------------------------------------------------------- archives and PE

    #[test]
    fn every_archive_holds_linux64_and_win64() {
        let ssp = helmsman::fmus::dir().join("CourseKeeping.ssp");
        for (id, path) in helmsman::fmus::ALL {
            for (platform, ext, magic) in [("linux64", "so", &b"\x7fELF"[..]), ("win64", "dll", &b"MZ"[..])] {
                let name = format!("binaries/{platform}/{id}.{ext}");
                let bin = entry(Path::new(path), &name).unwrap_or_else(|| {
                    panic!(
                        "{path} lacks {name}: install the missing platform's toolchain (scripts/setup.sh) and rebuild"
                    )
                });
                assert!(bin.starts_with(magic), "{id}: {name} is not a {platform} binary");
                assert!(bin.len() < 4_000_000, "{id}: {name} has {} bytes, is it a debug build?", bin.len());
            }
        }
        // The SSP carries the same archives.
        for (_, id) in INSTANCES {
            let inner = entry(&ssp, &format!("resources/{id}.fmu")).expect("the SSP holds the FMU");
            let outer = std::fs::read(helmsman::fmus::path(id).unwrap()).unwrap();
            assert!(inner == outer, "CourseKeeping.ssp holds another {id}.fmu than target/fmu");
        }
    }

    /// What a test needs of a PE image: time stamp, exported names, imported DLLs.
    struct Pe {
        timestamp: u32,
        exports: Vec<String>,
        functions: u32,
        imports: Vec<String>,
        delay_imports: Vec<String>,
    }

    fn u16_at(b: &[u8], o: usize) -> u16 {
        u16::from_le_bytes(b[o..o + 2].try_into().unwrap())
    }
    fn u32_at(b: &[u8], o: usize) -> u32 {
        u32::from_le_bytes(b[o..o + 4].try_into().unwrap())
    }

    /// A minimal PE32+ reader (headers, section table, export and import directories).
    fn parse_pe(b: &[u8]) -> Pe {
        assert_eq!(&b[..2], b"MZ");
        let pe = u32_at(b, 0x3c) as usize;
        assert_eq!(&b[pe..pe + 4], b"PE\0\0", "no PE signature");
        let coff = pe + 4;
        assert_eq!(u16_at(b, coff), 0x8664, "not an x86-64 image");
        let sections = u16_at(b, coff + 2) as usize;
        let timestamp = u32_at(b, coff + 4);
        let opt = coff + 20;
        let opt_size = u16_at(b, coff + 16) as usize;
        assert_eq!(u16_at(b, opt), 0x20b, "not PE32+");
        let dir = |i: usize| (u32_at(b, opt + 112 + 8 * i) as usize, u32_at(b, opt + 112 + 8 * i + 4) as usize);
        let table = opt + opt_size;
        let rva = |r: usize| -> usize {
            for s in 0..sections {
                let h = table + 40 * s;
                let (va, vsize, raw) =
                    (u32_at(b, h + 12) as usize, u32_at(b, h + 8) as usize, u32_at(b, h + 20) as usize);
                let rsize = u32_at(b, h + 16) as usize;
                if r >= va && r < va + vsize.max(rsize) {
                    return raw + (r - va);
                }
            }
            panic!("RVA {r:#x} in no section");
        };
        let cstr = |o: usize| -> String {
            let end = b[o..].iter().position(|&c| c == 0).unwrap();
            String::from_utf8_lossy(&b[o..o + end]).into_owned()
        };
        let (mut exports, mut functions) = (Vec::new(), 0);
        let (erva, esize) = dir(0);
        if esize > 0 {
            let e = rva(erva);
            functions = u32_at(b, e + 20);
            let names = u32_at(b, e + 24) as usize;
            let table = rva(u32_at(b, e + 32) as usize);
            for k in 0..names {
                exports.push(cstr(rva(u32_at(b, table + 4 * k) as usize)));
            }
        }
        let mut imports = Vec::new();
        let (irva, isize) = dir(1);
        if isize > 0 {
            let mut d = rva(irva);
            while u32_at(b, d + 12) != 0 {
                imports.push(cstr(rva(u32_at(b, d + 12) as usize)));
                d += 20;
            }
        }
        let mut delay_imports = Vec::new();
        let (drva, dsize) = dir(13);
        if dsize > 0 {
            let mut d = rva(drva);
            while u32_at(b, d + 4) != 0 {
                delay_imports.push(cstr(rva(u32_at(b, d + 4) as usize)));
                d += 32;
            }
        }
        Pe { timestamp, exports, functions, imports, delay_imports }
    }

    /// The DLLs every Windows has (the Win32 API sets and the C runtimes).
    fn is_system_dll(name: &str) -> bool {
        let n = name.to_ascii_lowercase();
        n.starts_with("api-ms-win-")
            || [
                "kernel32.dll",
                "ntdll.dll",
                "msvcrt.dll",
                "ucrtbase.dll",
                "bcryptprimitives.dll",
                "advapi32.dll",
                "userenv.dll",
                "ws2_32.dll",
            ]
            .contains(&n.as_str())
    }

    #[test]
    fn dlls_export_exactly_fmi2_and_fmi3_and_import_only_system_dlls() {
        for (id, _) in helmsman::fmus::ALL {
            let pe = parse_pe(&dll(id));
            let mut exports = pe.exports.clone();
            exports.sort();
            // The one library serves both archives: the 34 FMI 2.0 and the 75 FMI 3.0 functions.
            let mut expected: Vec<&str> =
                FMI2_FUNCTIONS.iter().copied().chain(fmi2::abi3::Functions::NAMES.iter().copied()).collect();
            expected.sort();
            assert_eq!(exports, expected, "{id}.dll: exported names");
            assert_eq!(pe.functions, expected.len() as u32, "{id}.dll: exported functions (ordinals)");
            let foreign: Vec<_> = pe.imports.iter().chain(&pe.delay_imports).filter(|d| !is_system_dll(d)).collect();
            assert!(foreign.is_empty(), "{id}.dll imports non-system DLLs {foreign:?} (all: {:?})", pe.imports);
            assert_eq!(pe.timestamp, 0, "{id}.dll: the PE header has a time stamp (not reproducible)");
            println!("{id}.dll: 34 FMI 2.0 + 75 FMI 3.0 exports; imports {:?}", pe.imports);
        }
    }

    // ------------------------------------------------------------------ Wine

    /// The Wine set-up shared by the tests: the Wine loader, a throwaway prefix,
    /// and the Windows executables.
    struct Wine {
        wine: PathBuf,
        prefix: PathBuf,
        helmsman: PathBuf,
        battery: PathBuf,
        child: PathBuf,
        /// A scratch folder (unix path), also reachable as `Z:\...`.
        work: PathBuf,
    }

    fn find_wine() -> Option<PathBuf> {
        if let Some(w) = std::env::var_os("HELMSMAN_WINE") {
            return Some(PathBuf::from(w));
        }
        let on_path = |name: &str| {
            std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
                .map(|d| d.join(name))
                .find(|p| p.is_file())
        };
        // Debian's wine64 puts its loader outside PATH.
        on_path("wine64")
            .or_else(|| Some(PathBuf::from("/usr/lib/wine/wine64")).filter(|p| p.is_file()))
            .or_else(|| on_path("wine"))
    }

    fn tool_works(cmd: &str, arg: &str) -> bool {
        Command::new(cmd).arg(arg).output().is_ok_and(|o| o.status.success())
    }

    /// Runs a command with a time-out, stdin closed, both pipes drained.
    fn run_with_timeout(cmd: &mut Command, timeout: Duration) -> Output {
        let mut child = cmd.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("spawn");
        let drain = |mut r: Box<dyn Read + Send>| {
            std::thread::spawn(move || {
                let mut v = Vec::new();
                let _ = r.read_to_end(&mut v);
                v
            })
        };
        let out = drain(Box::new(child.stdout.take().unwrap()));
        let err = drain(Box::new(child.stderr.take().unwrap()));
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if start.elapsed() > timeout {
                let _ = child.kill();
                let s = child.wait().unwrap();
                let text = String::from_utf8_lossy(&err.join().unwrap_or_default()).into_owned();
                panic!("{cmd:?} did not finish within {timeout:?} (killed, {s}):\n{text}");
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        Output { status, stdout: out.join().unwrap_or_default(), stderr: err.join().unwrap_or_default() }
    }

    fn text(o: &Output) -> String {
        format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
    }

    /// `Z:\...`: a unix path as Wine's default drive Z: (the root) shows it.
    fn win_path(p: &Path) -> String {
        format!("Z:{}", p.display()).replace('/', "\\")
    }

    impl Wine {
        fn command(&self, exe: &Path) -> Command {
            let mut c = Command::new(&self.wine);
            c.arg(exe)
                .env("WINEPREFIX", &self.prefix)
                .env("WINEDEBUG", "-all")
                .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
                .env_remove("DISPLAY")
                .env_remove("WAYLAND_DISPLAY");
            c
        }

        fn run(&self, exe: &Path, args: &[&str], envs: &[(&str, String)]) -> Output {
            let attempt = || {
                let mut c = self.command(exe);
                c.args(args);
                for (k, v) in envs {
                    c.env(k, v);
                }
                run_with_timeout(&mut c, Duration::from_secs(300))
            };
            let out = attempt();
            // Wine's own client–server transport failing (seen once under load:
            // "wine client error:0: recvmsg: Connection reset by peer") says
            // nothing about the DLLs: run that program once more.
            if !out.status.success() && text(&out).contains("wine client error") {
                eprintln!("retrying {}: {}", exe.display(), text(&out).trim());
                return attempt();
            }
            out
        }

        /// `C:\` of the prefix, as a unix path.
        fn drive_c(&self) -> PathBuf {
            self.prefix.join("drive_c")
        }
    }

    /// The shared set-up, made once per test process; None (skip) when Wine
    /// or mingw-w64 is missing outside CI.
    fn wine() -> Option<&'static Wine> {
        static WINE: OnceLock<Result<Wine, String>> = OnceLock::new();
        match WINE.get_or_init(set_up) {
            Ok(w) => Some(w),
            Err(missing) if !in_ci() => {
                eprintln!("SKIPPED: {missing} (install with scripts/setup.sh; under CI=true this fails)");
                None
            }
            Err(missing) => panic!("{missing}: the Wine tests cannot run (scripts/setup.sh installs them)"),
        }
    }

    fn set_up() -> Result<Wine, String> {
        let wine = find_wine().ok_or("Wine is not installed (Debian's wine64)")?;
        if !tool_works(MINGW_GCC, "--version") {
            return Err(format!(
                "the mingw-w64 toolchain ({MINGW_GCC}, Debian's gcc-mingw-w64-x86-64) is not installed"
            ));
        }
        let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
        let sysroot = Command::new(&rustc).args(["--print", "sysroot"]).output().map_err(|e| e.to_string())?;
        let sysroot = PathBuf::from(String::from_utf8_lossy(&sysroot.stdout).trim());
        if !sysroot.join("lib/rustlib").join(WIN64_TRIPLE).is_dir() {
            return Err(format!("the Rust target {WIN64_TRIPLE} is not installed (rustup target add {WIN64_TRIPLE})"));
        }
        let target = target_dir();
        let base = target.join("wine");
        std::fs::create_dir_all(&base).unwrap();

        // The Windows programs: helmsman.exe, this test and tests/battery.rs.
        let t = Instant::now();
        let (helmsman, battery, child) = build_windows_programs(&target.join("windows"));
        eprintln!("built the Windows programs in {:.0} s", t.elapsed().as_secs_f64());

        // The stub of bcryptprimitives.dll (Rust's std imports ProcessPrng from
        // it; Windows 10 and later have it, Wine 8 does not).
        let stub = base.join("bcryptprimitives.dll");
        let out = Command::new(MINGW_GCC)
            .args(["-shared", "-O2", "-s", "-Wl,--no-insert-timestamp", "-o"])
            .arg(&stub)
            .arg(root().join("tests/wine/bcryptprimitives.c"))
            .arg("-lbcrypt")
            .output()
            .unwrap();
        assert!(out.status.success(), "cannot build the bcryptprimitives stub: {}", text(&out));

        // A throwaway prefix, made once per target dir (wineboot takes a while).
        let prefix = base.join("prefix");
        let ready = base.join("prefix.ready");
        if !ready.exists() {
            let t = Instant::now();
            let _ = std::fs::remove_dir_all(&prefix);
            std::fs::create_dir_all(&prefix).unwrap();
            let mut boot = Command::new(&wine);
            boot.args(["wineboot", "--init"])
                .env("WINEPREFIX", &prefix)
                .env("WINEDEBUG", "-all")
                .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
                .env_remove("DISPLAY");
            let out = run_with_timeout(&mut boot, Duration::from_secs(300));
            assert!(out.status.success(), "wineboot failed: {}", text(&out));
            std::fs::write(&ready, "").unwrap();
            eprintln!("made the Wine prefix in {:.0} s", t.elapsed().as_secs_f64());
        }
        let system32 = prefix.join("drive_c/windows/system32");
        assert!(system32.is_dir(), "the Wine prefix has no system32");
        std::fs::copy(&stub, system32.join("bcryptprimitives.dll")).unwrap();

        let work = base.join(format!("work-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&work);
        std::fs::create_dir_all(&work).unwrap();
        Ok(Wine { wine, prefix, helmsman, battery, child, work })
    }

    /// Cross-compiles helmsman.exe, this test and tests/battery.rs for win64
    /// (release, its own target dir, the FMUs not rebuilt: they are this
    /// build's). Returns (helmsman, battery, this test).
    fn build_windows_programs(dir: &Path) -> (PathBuf, PathBuf, PathBuf) {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let out = Command::new(cargo)
            .current_dir(root())
            .args(["test", "--release", "--locked", "--no-run", "--message-format=json-render-diagnostics"])
            .args(["--target", WIN64_TRIPLE, "--test", "windows", "--test", "battery", "--target-dir"])
            .arg(dir)
            .arg("--config")
            // Static C runtime parts: the programs need no mingw DLL.
            .arg(format!("target.{WIN64_TRIPLE}.rustflags=[\"-C\", \"target-feature=+crt-static\"]"))
            // The programs only drive the DLLs (the FMUs' own math is in the
            // DLLs, built by build.rs): a quicker optimisation than release's
            // keeps this cross build short.
            .args(["--config", "profile.release.lto=false", "--config", "profile.release.opt-level=1"])
            .args(["--config", "profile.release.codegen-units=16"])
            .env("HELMSMAN_SKIP_FMU_BUILD", "1")
            .env_remove("CARGO_TARGET_DIR")
            .env_remove("RUSTFLAGS")
            .env_remove("CARGO_ENCODED_RUSTFLAGS")
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "cannot cross-compile the Windows programs:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut exes = BTreeMap::new();
        for line in String::from_utf8_lossy(&out.stdout).lines() {
            let Ok(v) = serde_json::from_str::<serde_json::Value>(line) else { continue };
            if v["reason"] == "compiler-artifact"
                && let Some(exe) = v["executable"].as_str()
            {
                exes.insert(v["target"]["name"].as_str().unwrap_or_default().to_string(), PathBuf::from(exe));
            }
        }
        let get = |n: &str| exes.get(n).cloned().unwrap_or_else(|| panic!("no Windows executable {n} in {exes:?}"));
        (get("helmsman"), get("battery"), get("windows"))
    }

    // ---------------------------------------------------- comparisons

    /// Largest absolute difference and number of differing values of two runs.
    fn compare_bits(a: &[u64], b: &[u64]) -> (f64, usize) {
        assert_eq!(a.len(), b.len(), "the two runs have different lengths");
        let mut max = 0.0f64;
        let mut n = 0;
        for (x, y) in a.iter().zip(b) {
            if x != y {
                n += 1;
                let d = (f64::from_bits(*x) - f64::from_bits(*y)).abs();
                max = if d.is_nan() { f64::INFINITY } else { max.max(d) };
            }
        }
        (max, n)
    }

    fn read_bits(p: &Path) -> Vec<u64> {
        std::fs::read(p)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    /// `--record` arguments for every observed variable of the paper scenario.
    fn record_args() -> Vec<String> {
        let mut args = Vec::new();
        for (name, id) in INSTANCES {
            let fmu = Fmu::open(helmsman::fmus::path(id).unwrap()).unwrap();
            for (var, _) in observed(fmu.model_description()) {
                args.push("--record".into());
                args.push(format!("{name}.{var}"));
            }
        }
        args
    }

    /// A CSV of `helmsman simulate` as (header, rows of bits).
    fn read_csv(p: &Path) -> (String, Vec<Vec<u64>>) {
        let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let mut lines = text.lines();
        let header = lines.next().unwrap_or_default().to_string();
        let rows = lines
            .map(|l| {
                l.split(',').map(|c| c.trim().parse::<f64>().unwrap_or_else(|_| panic!("{c}")).to_bits()).collect()
            })
            .collect();
        (header, rows)
    }

    const LAWS: [(i32, &str); 4] = [(1, "svm"), (2, "pd"), (3, "idc"), (4, "filtered")];

    /// The paper scenario for laws 1–4 through helmsman (linux64 .so) and
    /// helmsman.exe under Wine (win64 .dll), every recorded variable at every
    /// sample compared bit for bit.
    #[test]
    fn wine_paper_scenario_laws_1_to_4_bit_identical_to_linux64() {
        let Some(w) = wine() else { return };
        let record = record_args();
        let record: Vec<&str> = record.iter().map(String::as_str).collect();
        let fmu_dir = helmsman::fmus::dir();
        let mut report = Vec::new();
        for (law, name) in LAWS {
            let lin = w.work.join(format!("paper-law{law}-linux64.csv"));
            let win = w.work.join(format!("paper-law{law}-win64.csv"));
            let out = Command::new(env!("CARGO_BIN_EXE_helmsman"))
                .arg("--fmu-dir")
                .arg(&fmu_dir)
                .args(["simulate", "--law", name, "--out"])
                .arg(&lin)
                .args(&record)
                .output()
                .unwrap();
            assert!(out.status.success(), "linux64 law {law}: {}", text(&out));
            let mut args = vec!["--fmu-dir".to_string(), win_path(&fmu_dir), "simulate".into(), "--law".into()];
            args.extend([name.to_string(), "--out".into(), win_path(&win)]);
            args.extend(record.iter().map(|s| s.to_string()));
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let out = w.run(&w.helmsman, &args, &[]);
            assert!(out.status.success(), "win64 law {law} under Wine: {}", text(&out));
            let (hl, rl) = read_csv(&lin);
            let (hw, rw) = read_csv(&win);
            assert_eq!(hl, hw, "law {law}: the CSV columns differ");
            assert_eq!(rl.len(), STEPS + 1, "law {law}: samples");
            let (a, b): (Vec<u64>, Vec<u64>) = rl.iter().flatten().copied().zip(rw.iter().flatten().copied()).unzip();
            assert_eq!(a.len(), rw.iter().map(Vec::len).sum::<usize>(), "law {law}: the CSVs differ in size");
            let (max, n) = compare_bits(&a, &b);
            let line = format!(
                "law {law}: {} samples x {} columns, {n} values differ, largest difference {max:e}",
                rl.len(),
                hl.split(',').count()
            );
            println!("{line}");
            report.push((line, n));
        }
        let lines: Vec<&str> = report.iter().map(|(l, _)| l.as_str()).collect();
        assert!(report.iter().all(|(_, n)| *n == 0), "linux64 and win64 are not bit-identical:\n{}", lines.join("\n"));
    }

    /// FMU states across platforms: serialized by linux64 at t = 50 s and
    /// restored by win64, which continues bit-identically to linux64's own run,
    /// and the reverse.
    #[test]
    fn wine_fmu_states_cross_platforms_bit_identically() {
        let Some(w) = wine() else { return };
        let dir = w.work.join("states");
        std::fs::create_dir_all(&dir).unwrap();
        let paths = INSTANCES.map(|(_, id)| {
            let p = dir.join(format!("{id}.fmu"));
            std::fs::copy(helmsman::fmus::path(id).unwrap(), &p).unwrap();
            p
        });
        let mut full = Vec::new();
        for law in 1..=4 {
            let (samples, saved) = paper_run(&paths, law, None, 0, Some(SPLIT));
            for ((name, _), s) in INSTANCES.iter().zip(&saved) {
                std::fs::write(dir.join(format!("law{law}-{name}.linux64.state")), s).unwrap();
            }
            full.push((samples, saved));
        }
        let out = w.run(
            &w.child,
            &["--exact", "wine_child", "--nocapture", "--test-threads=1"],
            &[("HELMSMAN_WINE_CASE", "states".into()), ("HELMSMAN_WINE_DIR", win_path(&dir))],
        );
        assert!(out.status.success() && text(&out).contains("WINE-CHILD-OK states"), "{}", text(&out));
        let mut failures = Vec::new();
        for law in 1..=4 {
            let (lin_full, lin_states) = &full[law as usize - 1];
            let per_sample = lin_full.len() / (STEPS + 1);
            let lin_tail = &lin_full[SPLIT * per_sample..];
            let win_cont = read_bits(&dir.join(format!("law{law}.win64-continued.bits")));
            let win_full = read_bits(&dir.join(format!("law{law}.win64-full.bits")));
            let win_states: Vec<Vec<u8>> = INSTANCES
                .iter()
                .map(|(name, _)| std::fs::read(dir.join(format!("law{law}-{name}.win64.state"))).unwrap())
                .collect();
            // The reverse: linux64 restores win64's states.
            let (lin_cont, _) = paper_run(&paths, law, Some(&win_states), SPLIT, None);
            let checks = [
                ("win64 continuing linux64's state vs linux64", compare_bits(&win_cont, lin_tail)),
                ("linux64 continuing win64's state vs win64", compare_bits(&lin_cont, &win_full[SPLIT * per_sample..])),
                ("win64 run vs linux64 run", compare_bits(&win_full, lin_full)),
            ];
            for (what, (max, n)) in checks {
                let line = format!("law {law}: {what}: {n} values differ, largest difference {max:e}");
                println!("{line}");
                if n > 0 {
                    failures.push(line);
                }
            }
            let same_states = win_states == *lin_states;
            println!(
                "law {law}: the states serialized at t = {} s are byte-identical: {same_states}",
                SPLIT as f64 * STEP
            );
            if !same_states {
                failures.push(format!("law {law}: the serialized states differ between the platforms"));
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// The ABI part of the bad-input battery (tests/battery.rs compiled for
    /// Windows) against the DLLs, each case and FMU in its own Wine process.
    #[test]
    fn wine_bad_input_battery_against_the_dlls() {
        let Some(w) = wine() else { return };
        let cases = [
            "null_component",
            "foreign_component",
            "null_arrays",
            "null_pointers",
            "unknown_value_references",
            "wrong_types",
            "non_finite_values",
            "out_of_order_calls",
            "step_sizes",
            "instantiate_arguments",
            "serialized_states",
            "bit_flips",
            "forged_states",
            "foreign_states",
        ];
        let mut failures = Vec::new();
        for case in cases {
            for (id, _) in helmsman::fmus::ALL {
                let t = Instant::now();
                let out = w.run(
                    &w.battery,
                    &["--exact", "child", "--nocapture", "--test-threads=1"],
                    &[("HELMSMAN_BATTERY_CASE", format!("{case}:{id}"))],
                );
                let txt = text(&out);
                let ok = out.status.success() && txt.contains(&format!("BATTERY-OK {case} {id}"));
                let calls = txt.lines().filter(|l| l.starts_with("  ")).count();
                println!(
                    "{case} {id}: {}, {calls} calls checked, {:.1} s",
                    if ok { "passed" } else { "FAILED" },
                    t.elapsed().as_secs_f64()
                );
                if !ok {
                    failures.push(format!("{case} {id} ({}):\n{txt}", out.status));
                }
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// helmsman.exe with Windows paths: a scenario and FMUs on C:, given as
    /// `C:\...`, as a UNC-style `\\?\C:\...` path and with backslashes (absolute
    /// and relative) inside the scenario file.
    #[test]
    fn wine_helmsman_exe_takes_windows_paths() {
        let Some(w) = wine() else { return };
        let c = w.drive_c().join(format!("helmsman-{}", std::process::id()));
        let fmus = c.join("fmu");
        std::fs::create_dir_all(&fmus).unwrap();
        for (id, p) in helmsman::fmus::ALL {
            std::fs::copy(p, fmus.join(format!("{id}.fmu"))).unwrap();
        }
        let cdir = format!("C:\\helmsman-{}", std::process::id());
        std::fs::copy(root().join("examples/paper.toml"), c.join("paper.toml")).unwrap();
        // The same scenario naming its FMUs by Windows paths: absolute with
        // backslashes, relative with backslashes, and UNC-style.
        let paper = std::fs::read_to_string(root().join("examples/paper.toml")).unwrap();
        let paths = paper
            .replace("fmu = \"NomotoShip\"", &format!("fmu = '{cdir}\\fmu\\NomotoShip.fmu'"))
            .replace("fmu = \"CourseController\"", "fmu = 'fmu\\CourseController.fmu'")
            .replace("fmu = \"HeadingReference\"", &format!("fmu = '\\\\?\\{cdir}\\fmu\\HeadingReference.fmu'"));
        assert_ne!(paths, paper);
        std::fs::write(c.join("paths.toml"), paths).unwrap();

        // The linux64 reference.
        let lin = w.work.join("paper-windows-paths-linux64.csv");
        let out = Command::new(env!("CARGO_BIN_EXE_helmsman"))
            .args(["simulate", "--scenario"])
            .arg(root().join("examples/paper.toml"))
            .arg("--out")
            .arg(&lin)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", text(&out));
        let (header, rows) = read_csv(&lin);

        let runs: [(&str, Vec<String>); 3] = [
            (
                "C:\\ paths",
                vec![
                    "--fmu-dir".into(),
                    format!("{cdir}\\fmu"),
                    "simulate".into(),
                    "--scenario".into(),
                    format!("{cdir}\\paper.toml"),
                    "--out".into(),
                    format!("{cdir}\\out1.csv"),
                ],
            ),
            (
                "\\\\?\\C:\\ paths",
                vec![
                    "--fmu-dir".into(),
                    format!("\\\\?\\{cdir}\\fmu"),
                    "simulate".into(),
                    "--scenario".into(),
                    format!("\\\\?\\{cdir}\\paper.toml"),
                    "--out".into(),
                    format!("\\\\?\\{cdir}\\out2.csv"),
                ],
            ),
            (
                "FMU paths with backslashes in the scenario",
                vec![
                    "simulate".into(),
                    "--scenario".into(),
                    format!("{cdir}\\paths.toml"),
                    "--out".into(),
                    format!("{cdir}\\out3.csv"),
                ],
            ),
        ];
        let mut first = Vec::new();
        for (k, (what, args)) in runs.iter().enumerate() {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let out = w.run(&w.helmsman, &args, &[]);
            assert!(out.status.success(), "helmsman.exe with {what}: {}", text(&out));
            let (h, r) = read_csv(&c.join(format!("out{}.csv", k + 1)));
            assert_eq!(h, header, "helmsman.exe with {what}: columns");
            assert_eq!(r.len(), rows.len(), "helmsman.exe with {what}: samples");
            // The path does not change a bit (linux64 vs win64 is the paper test's business).
            println!("helmsman.exe with {what}: {} samples, the same as with C:\\ paths", r.len());
            if k == 0 {
                first = r;
            } else {
                assert!(r == first, "helmsman.exe with {what}: another result than with C:\\ paths");
            }
        }
        // An error names the Windows path it could not read.
        let out = w.run(&w.helmsman, &["simulate", "--scenario", "C:\\no\\such\\scenario.toml"], &[]);
        assert!(!out.status.success() && text(&out).contains("C:\\no\\such\\scenario.toml"), "{}", text(&out));

        let _ = std::fs::remove_dir_all(&c);
    }

    /// FMUs unpacked on a Windows drive get `file:///C:/...` resource URIs from
    /// the importer, and the DLLs accept them without a warning.
    #[test]
    fn wine_resource_uris_are_file_uris_of_the_drive() {
        let Some(w) = wine() else { return };
        let dir = w.work.join("resources");
        std::fs::create_dir_all(&dir).unwrap();
        for (_, id) in INSTANCES {
            std::fs::copy(helmsman::fmus::path(id).unwrap(), dir.join(format!("{id}.fmu"))).unwrap();
        }
        let out = w.run(
            &w.child,
            &["--exact", "wine_child", "--nocapture", "--test-threads=1"],
            &[("HELMSMAN_WINE_CASE", "resources".into()), ("HELMSMAN_WINE_DIR", win_path(&dir))],
        );
        assert!(out.status.success() && text(&out).contains("WINE-CHILD-OK resources"), "{}", text(&out));
        print!("{}", String::from_utf8_lossy(&out.stdout));
    }
}
