//! Loading FMI 2.0 and FMI 3.0 Co-Simulation FMUs through their C ABI.
//!
//! [`Fmu::open`] unpacks an `.fmu` (or takes an unpacked directory), reads its
//! [`ModelDescription`], loads `binaries/<platform>/<modelIdentifier>.<ext>`
//! and resolves all 34 functions once into [`Functions`] (FMI 3.0: the
//! platform folder is `x86_64-linux` etc. and the functions are
//! [`Functions3`]). [`Fmu::instantiate`] makes an [`Instance`] with safe,
//! typed wrappers that speak either version, so a master drives both alike;
//! any number of instances may share one loaded library (each is used by one
//! thread at a time).
//!
//! On an FMI 3.0 instance the 2.0 names map onto the 3.0 calls:
//! `setup_experiment` records what `enter_initialization_mode` passes to
//! `fmi3EnterInitializationMode`, `get_real`/`set_real` are `fmi3GetFloat64`/
//! `fmi3SetFloat64`, `get_integer`/`set_integer` are `fmi3GetInt32`/
//! `fmi3SetInt32` (`fmi3GetInt64`/`fmi3SetInt64` for Enumeration variables),
//! and `do_step` is `fmi3DoStep` (see [`Instance::do_step`]). Calls FMI 3.0
//! does not have (`cancel_step`, the status queries, input derivatives) are
//! refused with an error naming the call.
//!
//! ```no_run
//! use fmi2::import::Fmu;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let fmu = Fmu::open("target/fmu/NomotoShip.fmu")?;
//! let heading = fmu.model_description().value_reference("heading")?;
//! let mut ship = fmu.instantiate("ship", false)?;
//! ship.setup_experiment(None, 0.0, Some(150.0))?;
//! ship.enter_initialization_mode()?;
//! ship.exit_initialization_mode()?;
//! let mut psi = [0.0];
//! for k in 0..15000 {
//!     ship.do_step(k as f64 * 0.01, 0.01, true)?;
//!     ship.get_real(&[heading], &mut psi)?;
//! }
//! ship.terminate()?;
//! # Ok(()) }
//! ```

mod archive;
mod description;
mod error;
mod exchange;
pub mod functions;
pub mod functions3;
mod instance;
mod limits;
pub(crate) mod logger;

use std::ffi::{CStr, CString};
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use libloading::Library;

pub use description::{
    Causality, CoSimulationInfo, DefaultExperiment, Dependency, DependencyKind, Initial, ModelDescription, Output,
    ScalarVariable, VarKind, Variability,
};
pub use error::{CallError, Fmi2Ok, ImportError};
pub use exchange::{Exchange, ExchangeError};
pub use functions::Functions;
pub use functions3::Functions3;
pub use instance::{FmuState, Instance};
pub use limits::Limits;
pub use logger::{CallbackEnv, LOG_TARGET, LogMessage, MESSAGE_CAPACITY};

/// The folder of `binaries/` for this platform, as named by FMI 2.0.
pub const PLATFORM: &str = if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
    "linux64"
} else if cfg!(target_os = "linux") {
    "linux32"
} else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
    "win64"
} else if cfg!(target_os = "windows") {
    "win32"
} else if cfg!(target_os = "macos") {
    "darwin64"
} else {
    "unknown"
};

/// The folder of `binaries/` for this platform, as named by FMI 3.0.
pub const PLATFORM3: &str = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    "x86_64-linux"
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    "aarch64-linux"
} else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
    "x86_64-windows"
} else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
    "x86_64-darwin"
} else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
    "aarch64-darwin"
} else {
    "unknown"
};

/// File extension of a shared library on this platform.
const LIBRARY_EXTENSION: &str = std::env::consts::DLL_EXTENSION;

/// A loaded FMU: its description, library and (for an archive) the extracted
/// files. Cloning is cheap and shares the library.
#[derive(Clone)]
pub struct Fmu {
    inner: Arc<Inner>,
}

/// Shared by the [`Fmu`] and all its instances. Fields drop in order: the
/// library is unloaded before the extracted files are removed.
pub(crate) struct Inner {
    pub(crate) api: Api,
    _library: Library,
    pub(crate) description: ModelDescription,
    source: PathBuf,
    dir: PathBuf,
    binary: PathBuf,
    resource_uri: String,
    pub(crate) guid_c: CString,
    /// What instantiation passes as the resources: the URI for FMI 2.0, the
    /// directory path with a trailing separator for FMI 3.0.
    pub(crate) resource_location_c: CString,
    pub(crate) live_instances: AtomicUsize,
    _temp: Option<tempfile::TempDir>,
}

/// The function table of the version the FMU speaks.
pub(crate) enum Api {
    /// FMI 2.0.
    Fmi2(Functions),
    /// FMI 3.0.
    Fmi3(Functions3),
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("source", &self.inner.source)
            .field("model", &self.inner.description.display_name())
            .field("dir", &self.inner.dir)
            .finish_non_exhaustive()
    }
}

impl Fmu {
    /// Opens an `.fmu` archive (extracted into a fresh temporary directory,
    /// removed when the last user drops) or an unpacked FMU directory, reads
    /// its modelDescription and loads its Co-Simulation library.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, ImportError> {
        Self::open_with(path, &Limits::default())
    }

    /// [`Fmu::open`] with explicit bounds on what the archive may make the
    /// importer do before any of its code runs (unpacked size, entries,
    /// compression ratio, modelDescription size, XML depth and attributes).
    pub fn open_with(path: impl AsRef<Path>, limits: &Limits) -> Result<Self, ImportError> {
        let source = path.as_ref().to_path_buf();
        let unpacked = archive::unpack(&source, limits)?;
        let dir = unpacked.dir;

        let md_path = dir.join("modelDescription.xml");
        if !md_path.is_file() {
            return Err(ImportError::NoModelDescription { path: source });
        }
        // Errors name the file as seen from the user's path, not the temp dir.
        let md_name = source.join("modelDescription.xml");
        let md_size = fs::metadata(&md_path)
            .map_err(|e| ImportError::Io { path: md_name.clone(), action: "read", source: e })?
            .len();
        if md_size > limits.max_model_description_bytes {
            return Err(ImportError::LimitExceeded {
                path: md_name,
                what: format!("its size ({md_size} bytes)"),
                limit: format!("{} bytes (Limits::max_model_description_bytes)", limits.max_model_description_bytes),
            });
        }
        let bytes =
            fs::read(&md_path).map_err(|e| ImportError::Io { path: md_name.clone(), action: "read", source: e })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            ImportError::Xml {
                file: md_name.clone(),
                line: valid.iter().filter(|&&b| b == b'\n').count() + 1,
                column: 1 + valid.iter().rev().take_while(|&&b| b != b'\n').filter(|&&b| b & 0xC0 != 0x80).count(),
                message: "the file is not valid UTF-8".into(),
            }
        })?;
        let description = ModelDescription::parse_limited(&text, &md_name, limits)?;
        let Some(cs) = &description.co_simulation else {
            return Err(ImportError::NoCoSimulation { file: md_name, model: description.model_name.clone() });
        };

        let fmi3 = description.is_fmi3();
        let platform = if fmi3 { PLATFORM3 } else { PLATFORM };
        let platform_dir = dir.join("binaries").join(platform);
        let file_name = format!("{}.{LIBRARY_EXTENSION}", cs.model_identifier);
        let binary = platform_dir.join(&file_name);
        // Errors name the binary as seen from the user's path.
        let shown = source.join("binaries").join(platform).join(&file_name);
        if !binary.is_file() {
            let mut found: Vec<String> = fs::read_dir(&platform_dir)
                .map(|rd| rd.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
                .unwrap_or_default();
            found.sort();
            return Err(ImportError::MissingBinary {
                path: shown,
                model_identifier: cs.model_identifier.clone(),
                found,
            });
        }

        let library = load_library(&binary, &shown)?;
        let (api, version, get_version, wanted) = if fmi3 {
            // SAFETY: the library declares itself an FMI 3.0 FMU, whose exported
            // functions have the signatures of fmi3FunctionTypes.h.
            let f = unsafe { functions3::load(&library, &shown)? };
            // SAFETY: fmi3GetVersion takes no argument and returns a static string.
            (Api::Fmi3(f), unsafe { (f.fmi3GetVersion)() }, "fmi3GetVersion", "3.0")
        } else {
            // SAFETY: the library declares itself an FMI 2.0 Co-Simulation FMU, whose
            // exported functions have the signatures of fmi2FunctionTypes.h.
            let f = unsafe { functions::load(&library, &shown)? };
            // SAFETY: fmi2GetVersion takes no argument and returns a static string.
            (Api::Fmi2(f), unsafe { (f.fmi2GetVersion)() }, "fmi2GetVersion", "2.0")
        };
        let version = if version.is_null() {
            None
        } else {
            // SAFETY: a non-NULL result is a NUL-terminated static string.
            Some(unsafe { CStr::from_ptr(version) }.to_string_lossy().into_owned())
        };
        // FMI 3.0 versions are "3.0", "3.0.1", ...: the major.minor must match.
        let matches = version.as_deref().is_some_and(|v| v == wanted || fmi3 && v.starts_with("3.0."));
        if !matches {
            return Err(ImportError::BadBinary {
                path: shown,
                message: format!(
                    "{get_version} returned {}, not \"{wanted}\"",
                    version.map_or("NULL".into(), |v| format!("\"{v}\""))
                ),
            });
        }

        let resource_uri = archive::file_uri(&dir.join("resources"));
        // FMI 3.0 passes a native path ending in a separator, not a URI.
        let resource_location = if fmi3 {
            let mut p =
                dir.join("resources").into_os_string().into_string().map_err(|_| ImportError::InvalidArgument {
                    message: format!("the unpacked path of '{}' is not valid Unicode", source.display()),
                })?;
            p.push(std::path::MAIN_SEPARATOR);
            p
        } else {
            resource_uri.clone()
        };
        let invalid = |what: &str| ImportError::InvalidArgument {
            message: format!("the {what} of '{}' contains a NUL byte", source.display()),
        };
        let guid_c = CString::new(description.guid.clone()).map_err(|_| invalid("guid"))?;
        let resource_location_c = CString::new(resource_location).map_err(|_| invalid("resource location"))?;
        Ok(Self {
            inner: Arc::new(Inner {
                api,
                _library: library,
                description,
                source,
                dir,
                binary,
                resource_uri,
                guid_c,
                resource_location_c,
                live_instances: AtomicUsize::new(0),
                _temp: unpacked.temp,
            }),
        })
    }

    /// An FMU whose functions are given directly (a mock written in Rust).
    #[cfg(all(test, unix))]
    pub(crate) fn from_functions(description: ModelDescription, functions: Functions, dir: PathBuf) -> Self {
        let resource_uri = archive::file_uri(&dir.join("resources"));
        Self {
            inner: Arc::new(Inner {
                api: Api::Fmi2(functions),
                _library: libloading::os::unix::Library::this().into(),
                guid_c: CString::new(description.guid.clone()).unwrap(),
                resource_location_c: CString::new(resource_uri.clone()).unwrap(),
                description,
                source: dir.clone(),
                binary: dir.clone(),
                dir,
                resource_uri,
                live_instances: AtomicUsize::new(0),
                _temp: None,
            }),
        }
    }

    /// An FMI 3.0 FMU whose functions are given directly (a mock written in Rust).
    #[cfg(all(test, unix))]
    pub(crate) fn from_functions3(description: ModelDescription, functions: Functions3, dir: PathBuf) -> Self {
        Self {
            inner: Arc::new(Inner {
                api: Api::Fmi3(functions),
                _library: libloading::os::unix::Library::this().into(),
                guid_c: CString::new(description.guid.clone()).unwrap(),
                resource_location_c: CString::new(format!("{}/resources/", dir.display())).unwrap(),
                resource_uri: archive::file_uri(&dir.join("resources")),
                description,
                source: dir.clone(),
                binary: dir.clone(),
                dir,
                live_instances: AtomicUsize::new(0),
                _temp: None,
            }),
        }
    }

    /// The parsed `modelDescription.xml`.
    pub fn model_description(&self) -> &ModelDescription {
        &self.inner.description
    }

    /// The resolved FMI 2.0 functions (for calling them directly, e.g. in tests).
    ///
    /// # Panics
    /// If the FMU is FMI 3.0 (see [`Fmu::fmi_version`], [`Fmu::functions3`]).
    pub fn functions(&self) -> &Functions {
        self.inner.functions2().expect("Fmu::functions called on an FMI 3.0 FMU; use Fmu::functions3")
    }

    /// The resolved FMI 3.0 functions, if the FMU is FMI 3.0.
    pub fn functions3(&self) -> Option<&Functions3> {
        match &self.inner.api {
            Api::Fmi3(f) => Some(f),
            Api::Fmi2(_) => None,
        }
    }

    /// The major version of FMI the FMU speaks: 2 or 3.
    pub fn fmi_version(&self) -> u8 {
        self.inner.fmi_version()
    }

    /// The path given to [`Fmu::open`].
    pub fn path(&self) -> &Path {
        &self.inner.source
    }

    /// The directory holding the FMU's files (a temporary one for an archive).
    pub fn unpacked_dir(&self) -> &Path {
        &self.inner.dir
    }

    /// The loaded shared library.
    pub fn binary_path(&self) -> &Path {
        &self.inner.binary
    }

    /// The `fmuResourceLocation` passed to `fmi2Instantiate`
    /// (`file:///…/resources`, percent-escaped).
    pub fn resource_uri(&self) -> &str {
        &self.inner.resource_uri
    }

    /// What `fmi2GetTypesPlatform` returns ("default" for a standard FMU);
    /// FMI 3.0 has no such function, and gives "default".
    pub fn types_platform(&self) -> String {
        let Some(f) = self.inner.functions2() else {
            return "default".into();
        };
        // SAFETY: takes no argument and returns a static string or NULL.
        let p = unsafe { (f.fmi2GetTypesPlatform)() };
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: a non-NULL result is a NUL-terminated static string.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    }

    /// Number of instances of this loaded library alive now.
    pub fn live_instances(&self) -> usize {
        self.inner.live_instances.load(Ordering::Acquire)
    }

    /// Creates a Co-Simulation instance (`fmi2Instantiate` with the GUID and
    /// resource location of this FMU, `visible = false`; for FMI 3.0
    /// `fmi3InstantiateCoSimulation` with the instantiationToken, no event
    /// mode, no early return and no intermediate update).
    pub fn instantiate(&self, instance_name: &str, logging_on: bool) -> Result<Instance, ImportError> {
        Instance::new(Arc::clone(&self.inner), instance_name, logging_on)
    }
}

impl Inner {
    pub(crate) fn functions2(&self) -> Option<&Functions> {
        match &self.api {
            Api::Fmi2(f) => Some(f),
            Api::Fmi3(_) => None,
        }
    }

    pub(crate) fn fmi_version(&self) -> u8 {
        match self.api {
            Api::Fmi2(_) => 2,
            Api::Fmi3(_) => 3,
        }
    }
}

/// Loads a shared library, resolving all its symbols now so that a missing
/// dependency shows here rather than in the middle of a simulation. Errors
/// name `shown`.
fn load_library(path: &Path, shown: &Path) -> Result<Library, ImportError> {
    #[cfg(unix)]
    {
        use libloading::os::unix::{Library as UnixLibrary, RTLD_LOCAL, RTLD_NOW};
        // SAFETY: loading runs the library's initialisers; an FMU's library is
        // trusted to be a well-behaved shared object, which is all any FMI
        // importer can rely on.
        unsafe { UnixLibrary::open(Some(path), RTLD_NOW | RTLD_LOCAL) }
            .map(Library::from)
            .map_err(|source| ImportError::Load { path: shown.to_path_buf(), source })
    }
    #[cfg(not(unix))]
    {
        // SAFETY: as above, the FMU's library is trusted to initialise soundly.
        unsafe { Library::new(path) }.map_err(|source| ImportError::Load { path: shown.to_path_buf(), source })
    }
}

// `Fmu` is shared between threads: everything in `Inner` is immutable after
// `open` (or atomic), and the functions an `Fmu` calls itself (fmi2GetVersion,
// fmi2GetTypesPlatform, fmi2Instantiate) are thread-safe for an FMU that may be
// instantiated more than once per process.
const _: () = {
    const fn send_sync<T: Send + Sync>() {}
    send_sync::<Fmu>();
};

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests3;
