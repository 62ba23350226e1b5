//! The FMI 3.0 functions the importer calls on a Co-Simulation FMU, resolved
//! once from the loaded library. Their types are [`crate::abi3`]'s, the one
//! declaration the exporter and the header check use too; this module only
//! picks the 27 a Co-Simulation master needs, so an FMU need not export the
//! Model Exchange, Scheduled Execution or clock functions to be loaded.
//!
//! As in [`crate::abi3`], C enumerations and booleans are plain integers
//! (`fmi3StatusC`, `fmi3Boolean` = `u8`): a foreign library may write any
//! byte, which a Rust `bool` or enum could not hold without undefined behaviour.

use std::ffi::c_void;
use std::path::Path;

use libloading::Library;

use super::error::ImportError;
use crate::abi3;
pub use crate::types3::{fmi3Boolean, fmi3FMUState, fmi3Instance, fmi3StatusC, fmi3String};

macro_rules! functions3 {
    ($($name:ident: $alias:ident,)*) => {
        /// The FMI 3.0 Co-Simulation functions of one loaded library, each as
        /// its type in [`crate::abi3`].
        #[allow(non_snake_case, missing_docs)]
        #[derive(Clone, Copy, Debug)]
        pub struct Functions3 {
            $(pub $name: abi3::$alias,)*
        }

        impl Functions3 {
            /// The names of the functions resolved, in the order of the standard.
            pub const NAMES: &'static [&'static str] = &[$(stringify!($name)),*];
        }

        /// Resolves every function from `library` (loaded from `path`).
        ///
        /// # Safety
        /// `library` must be an FMI 3.0 library, so that each symbol has the
        /// signature of fmi3FunctionTypes.h that [`crate::abi3`] declares.
        pub(crate) unsafe fn load(library: &Library, path: &Path) -> Result<Functions3, ImportError> {
            Ok(Functions3 {
                $($name: {
                    let symbol = concat!(stringify!($name), "\0");
                    // SAFETY: the address is copied out as a plain pointer while
                    // the library stays loaded (the `Fmu` keeps it).
                    let p = match unsafe { library.get::<*const c_void>(symbol.as_bytes()) } {
                        Ok(f) => *f,
                        Err(source) => {
                            return Err(ImportError::MissingSymbol {
                                path: path.to_path_buf(),
                                symbol: stringify!($name),
                                source,
                            })
                        }
                    };
                    if p.is_null() {
                        return Err(ImportError::MissingSymbol {
                            path: path.to_path_buf(),
                            symbol: stringify!($name),
                            source: libloading::Error::DlSymUnknown,
                        });
                    }
                    // SAFETY: a non-NULL code address of the function of this
                    // name, which per the caller's contract has this signature.
                    unsafe { std::mem::transmute::<*const c_void, abi3::$alias>(p) }
                },)*
            })
        }
    };
}

functions3! {
    fmi3GetVersion: GetVersion,
    fmi3SetDebugLogging: SetDebugLogging,
    fmi3InstantiateCoSimulation: InstantiateCoSimulation,
    fmi3FreeInstance: FreeInstance,
    fmi3EnterInitializationMode: EnterInitializationMode,
    fmi3ExitInitializationMode: ExitInitializationMode,
    fmi3Terminate: Terminate,
    fmi3Reset: Reset,
    fmi3GetFloat64: GetFloat64,
    fmi3GetInt32: GetInt32,
    fmi3GetInt64: GetInt64,
    fmi3GetBoolean: GetBoolean,
    fmi3GetString: GetString,
    fmi3SetFloat64: SetFloat64,
    fmi3SetInt32: SetInt32,
    fmi3SetInt64: SetInt64,
    fmi3SetBoolean: SetBoolean,
    fmi3SetString: SetString,
    fmi3GetFMUState: GetFMUState,
    fmi3SetFMUState: SetFMUState,
    fmi3FreeFMUState: FreeFMUState,
    fmi3SerializedFMUStateSize: SerializedFMUStateSize,
    fmi3SerializeFMUState: SerializeFMUState,
    fmi3DeserializeFMUState: DeserializeFMUState,
    fmi3GetDirectionalDerivative: GetDirectionalDerivative,
    fmi3GetOutputDerivatives: GetOutputDerivatives,
    fmi3DoStep: DoStep,
}
