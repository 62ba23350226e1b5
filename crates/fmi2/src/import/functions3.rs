//! The FMI 3.0 functions the importer calls on a Co-Simulation FMU, as typed
//! function pointers (the signatures of fmi3FunctionTypes.h), resolved once
//! from the loaded library.
//!
//! As in [`super::functions`], C enumerations and booleans that the FMU writes
//! are plain integers here: `fmi3Status` is a `c_int`, and an `fmi3Boolean`
//! (C `bool`) the FMU returns is read as a byte, so a foreign library storing
//! some other value cannot make a Rust `bool` undefined behaviour.

use std::ffi::{c_char, c_int, c_void};
use std::path::Path;

use libloading::Library;

use super::error::ImportError;

/// `fmi3Instance`.
pub type Fmi3Instance = *mut c_void;
/// `fmi3FMUState`.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3Status` as it crosses the ABI (0 OK … 4 Fatal).
pub type Fmi3Status = c_int;
/// `fmi3Boolean` passed to the FMU (C `bool`: 0 or 1).
pub type Fmi3Bool = bool;
/// `fmi3Boolean` written by the FMU, read as its byte.
pub type Fmi3BoolOut = u8;
/// `fmi3String`.
pub type Fmi3String = *const c_char;

/// `fmi3LogMessageCallback` (not variadic, unlike FMI 2.0's logger).
pub type Fmi3LogMessage =
    unsafe extern "C" fn(environment: *mut c_void, status: Fmi3Status, category: Fmi3String, message: Fmi3String);

/// `fmi3IntermediateUpdateCallback` (never passed: the importer does not ask for intermediate updates).
pub type Fmi3IntermediateUpdate = unsafe extern "C" fn(
    environment: *mut c_void,
    time: f64,
    set_requested: Fmi3Bool,
    get_allowed: Fmi3Bool,
    step_finished: Fmi3Bool,
    can_return_early: Fmi3Bool,
    early_return_requested: *mut Fmi3BoolOut,
    early_return_time: *mut f64,
);

macro_rules! functions3 {
    ($($name:ident : fn($($arg:ty),*) -> $ret:ty;)*) => {
        /// The FMI 3.0 Co-Simulation functions of one loaded library.
        #[allow(non_snake_case, missing_docs, clippy::unused_unit)]
        #[derive(Clone, Copy)]
        pub struct Functions3 {
            $(pub $name: unsafe extern "C" fn($($arg),*) -> $ret,)*
        }

        impl std::fmt::Debug for Functions3 {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct("Functions3").finish_non_exhaustive()
            }
        }

        /// Resolves every function from `library` (loaded from `path`).
        ///
        /// # Safety
        /// `library` must be an FMI 3.0 library, so that each symbol has the
        /// signature of fmi3FunctionTypes.h that [`Functions3`] declares.
        pub(crate) unsafe fn load(library: &Library, path: &Path) -> Result<Functions3, ImportError> {
            Ok(Functions3 {
                $($name: {
                    let symbol = concat!(stringify!($name), "\0");
                    // SAFETY: per the caller's contract the symbol has this
                    // type; the pointer is copied out and used only while the
                    // library stays loaded (the `Fmu` keeps it).
                    match unsafe { library.get::<unsafe extern "C" fn($($arg),*) -> $ret>(symbol.as_bytes()) } {
                        Ok(f) => *f,
                        Err(source) => {
                            return Err(ImportError::MissingSymbol {
                                path: path.to_path_buf(),
                                symbol: stringify!($name),
                                source,
                            })
                        }
                    }
                },)*
            })
        }
    };
}

functions3! {
    fmi3GetVersion: fn() -> *const c_char;
    fmi3SetDebugLogging: fn(Fmi3Instance, Fmi3Bool, usize, *const Fmi3String) -> Fmi3Status;
    fmi3InstantiateCoSimulation: fn(
        Fmi3String, Fmi3String, Fmi3String, Fmi3Bool, Fmi3Bool, Fmi3Bool, Fmi3Bool,
        *const u32, usize, *mut c_void, Option<Fmi3LogMessage>, Option<Fmi3IntermediateUpdate>
    ) -> Fmi3Instance;
    fmi3FreeInstance: fn(Fmi3Instance) -> ();
    fmi3EnterInitializationMode: fn(Fmi3Instance, Fmi3Bool, f64, f64, Fmi3Bool, f64) -> Fmi3Status;
    fmi3ExitInitializationMode: fn(Fmi3Instance) -> Fmi3Status;
    fmi3Terminate: fn(Fmi3Instance) -> Fmi3Status;
    fmi3Reset: fn(Fmi3Instance) -> Fmi3Status;
    fmi3GetFloat64: fn(Fmi3Instance, *const u32, usize, *mut f64, usize) -> Fmi3Status;
    fmi3SetFloat64: fn(Fmi3Instance, *const u32, usize, *const f64, usize) -> Fmi3Status;
    fmi3GetInt32: fn(Fmi3Instance, *const u32, usize, *mut i32, usize) -> Fmi3Status;
    fmi3SetInt32: fn(Fmi3Instance, *const u32, usize, *const i32, usize) -> Fmi3Status;
    fmi3GetInt64: fn(Fmi3Instance, *const u32, usize, *mut i64, usize) -> Fmi3Status;
    fmi3SetInt64: fn(Fmi3Instance, *const u32, usize, *const i64, usize) -> Fmi3Status;
    fmi3GetBoolean: fn(Fmi3Instance, *const u32, usize, *mut Fmi3BoolOut, usize) -> Fmi3Status;
    fmi3SetBoolean: fn(Fmi3Instance, *const u32, usize, *const Fmi3Bool, usize) -> Fmi3Status;
    fmi3GetString: fn(Fmi3Instance, *const u32, usize, *mut Fmi3String, usize) -> Fmi3Status;
    fmi3SetString: fn(Fmi3Instance, *const u32, usize, *const Fmi3String, usize) -> Fmi3Status;
    fmi3GetFMUState: fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
    fmi3SetFMUState: fn(Fmi3Instance, Fmi3FmuState) -> Fmi3Status;
    fmi3FreeFMUState: fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
    fmi3SerializedFMUStateSize: fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> Fmi3Status;
    fmi3SerializeFMUState: fn(Fmi3Instance, Fmi3FmuState, *mut u8, usize) -> Fmi3Status;
    fmi3DeserializeFMUState: fn(Fmi3Instance, *const u8, usize, *mut Fmi3FmuState) -> Fmi3Status;
    fmi3GetDirectionalDerivative: fn(
        Fmi3Instance, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize
    ) -> Fmi3Status;
    fmi3GetOutputDerivatives: fn(Fmi3Instance, *const u32, usize, *const i32, *mut f64, usize) -> Fmi3Status;
    fmi3DoStep: fn(
        Fmi3Instance, f64, f64, Fmi3Bool, *mut Fmi3BoolOut, *mut Fmi3BoolOut, *mut Fmi3BoolOut, *mut f64
    ) -> Fmi3Status;
}
