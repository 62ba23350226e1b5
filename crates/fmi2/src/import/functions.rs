//! The 34 functions of the FMI 2.0 common and Co-Simulation interface, as typed
//! function pointers resolved once from the loaded library.
//!
//! The pointer types follow `fmi2FunctionTypes.h` argument for argument. Where
//! the C type is an enumeration, the Rust type is an `int` of the same ABI:
//! [`RawStatus`] for `fmi2Status` results and out-parameters,
//! [`fmi2TypeC`] and
//! [`fmi2StatusKindC`] for the arguments. A
//! foreign library may return, and a test may pass, a value outside the
//! enumeration, and a Rust enum holding such a value would be undefined
//! behaviour. Convert with [`fmi2Status::from_raw`](crate::types::fmi2Status::from_raw)
//! and `as c_int`.
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int};
use std::path::Path;

use libloading::Library;

use super::error::ImportError;
use crate::types::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real, fmi2StatusKindC,
    fmi2String, fmi2TypeC, fmi2ValueReference,
};

/// `fmi2Status` as it crosses the ABI (see the module documentation).
pub type RawStatus = c_int;

macro_rules! fmi2_functions {
    ($(
        $(#[$doc:meta])*
        $name:ident: $alias:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;
    )*) => {
        $(
            $(#[$doc])*
            pub type $alias = unsafe extern "C" fn($($arg),*) $(-> $ret)?;
        )*

        /// Every FMI 2.0 common and Co-Simulation function of one loaded library.
        /// The pointers are valid while the library is loaded, which the
        /// [`Fmu`](super::Fmu) (and every instance of it) guarantees.
        #[derive(Clone, Copy, Debug)]
        pub struct Functions {
            $(
                $(#[$doc])*
                pub $name: $alias,
            )*
        }

        impl Functions {
            /// The names of the functions, in the order of the standard.
            pub const NAMES: &'static [&'static str] = &[$(stringify!($name)),*];

            /// Resolves every function from `library` (loaded from `path`).
            ///
            /// # Safety
            /// `library` must be an FMI 2.0 Co-Simulation library, so that each
            /// symbol has the type declared here.
            pub(crate) unsafe fn load(library: &Library, path: &Path) -> Result<Self, ImportError> {
                Ok(Self {
                    $(
                        // SAFETY: the caller guarantees that the library's symbol of
                        // this name has the signature of fmi2FunctionTypes.h.
                        $name: unsafe {
                            symbol::<$alias>(library, concat!(stringify!($name), "\0"), stringify!($name), path)?
                        },
                    )*
                })
            }
        }
    };
}

/// Looks up one symbol and copies the function pointer out.
///
/// # Safety
/// `T` must be the function pointer type of the symbol.
unsafe fn symbol<T: Copy>(
    library: &Library,
    name_nul: &'static str,
    name: &'static str,
    path: &Path,
) -> Result<T, ImportError> {
    // SAFETY: the caller guarantees the symbol has type T; T is a function
    // pointer, copied out while the library stays loaded (the caller keeps it).
    match unsafe { library.get::<T>(name_nul.as_bytes()) } {
        Ok(sym) => Ok(*sym),
        Err(source) => Err(ImportError::MissingSymbol { path: path.to_path_buf(), symbol: name, source }),
    }
}

fmi2_functions! {
    /// `const char* fmi2GetTypesPlatform(void)`.
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE = fn() -> *const c_char;
    /// `const char* fmi2GetVersion(void)`.
    fmi2GetVersion: fmi2GetVersionTYPE = fn() -> *const c_char;
    /// `fmi2SetDebugLogging(c, loggingOn, nCategories, categories[])`.
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE =
        fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> RawStatus;
    /// `fmi2Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, visible, loggingOn)`.
    fmi2Instantiate: fmi2InstantiateTYPE = fn(
        fmi2String,
        fmi2TypeC,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    /// `void fmi2FreeInstance(c)`.
    fmi2FreeInstance: fmi2FreeInstanceTYPE = fn(fmi2Component);
    /// `fmi2SetupExperiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`.
    fmi2SetupExperiment: fmi2SetupExperimentTYPE =
        fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> RawStatus;
    /// `fmi2EnterInitializationMode(c)`.
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE = fn(fmi2Component) -> RawStatus;
    /// `fmi2ExitInitializationMode(c)`.
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE = fn(fmi2Component) -> RawStatus;
    /// `fmi2Terminate(c)`.
    fmi2Terminate: fmi2TerminateTYPE = fn(fmi2Component) -> RawStatus;
    /// `fmi2Reset(c)`.
    fmi2Reset: fmi2ResetTYPE = fn(fmi2Component) -> RawStatus;
    /// `fmi2GetReal(c, vr[], nvr, value[])`.
    fmi2GetReal: fmi2GetRealTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> RawStatus;
    /// `fmi2GetInteger(c, vr[], nvr, value[])`.
    fmi2GetInteger: fmi2GetIntegerTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> RawStatus;
    /// `fmi2GetBoolean(c, vr[], nvr, value[])`.
    fmi2GetBoolean: fmi2GetBooleanTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> RawStatus;
    /// `fmi2GetString(c, vr[], nvr, value[])`.
    fmi2GetString: fmi2GetStringTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> RawStatus;
    /// `fmi2SetReal(c, vr[], nvr, value[])`.
    fmi2SetReal: fmi2SetRealTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> RawStatus;
    /// `fmi2SetInteger(c, vr[], nvr, value[])`.
    fmi2SetInteger: fmi2SetIntegerTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> RawStatus;
    /// `fmi2SetBoolean(c, vr[], nvr, value[])`.
    fmi2SetBoolean: fmi2SetBooleanTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> RawStatus;
    /// `fmi2SetString(c, vr[], nvr, value[])`.
    fmi2SetString: fmi2SetStringTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> RawStatus;
    /// `fmi2GetFMUstate(c, &FMUstate)`.
    fmi2GetFMUstate: fmi2GetFMUstateTYPE = fn(fmi2Component, *mut fmi2FMUstate) -> RawStatus;
    /// `fmi2SetFMUstate(c, FMUstate)`.
    fmi2SetFMUstate: fmi2SetFMUstateTYPE = fn(fmi2Component, fmi2FMUstate) -> RawStatus;
    /// `fmi2FreeFMUstate(c, &FMUstate)`.
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE = fn(fmi2Component, *mut fmi2FMUstate) -> RawStatus;
    /// `fmi2SerializedFMUstateSize(c, FMUstate, &size)`.
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE =
        fn(fmi2Component, fmi2FMUstate, *mut usize) -> RawStatus;
    /// `fmi2SerializeFMUstate(c, FMUstate, serializedState[], size)`.
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE =
        fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> RawStatus;
    /// `fmi2DeSerializeFMUstate(c, serializedState[], size, &FMUstate)`.
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE =
        fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> RawStatus;
    /// `fmi2GetDirectionalDerivative(c, vUnknown_ref[], nUnknown, vKnown_ref[], nKnown, dvKnown[], dvUnknown[])`.
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE = fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> RawStatus;
    /// `fmi2SetRealInputDerivatives(c, vr[], nvr, order[], value[])`.
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE = fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> RawStatus;
    /// `fmi2GetRealOutputDerivatives(c, vr[], nvr, order[], value[])`.
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE = fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> RawStatus;
    /// `fmi2DoStep(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)`.
    fmi2DoStep: fmi2DoStepTYPE = fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> RawStatus;
    /// `fmi2CancelStep(c)`.
    fmi2CancelStep: fmi2CancelStepTYPE = fn(fmi2Component) -> RawStatus;
    /// `fmi2GetStatus(c, fmi2StatusKind, fmi2Status*)`.
    fmi2GetStatus: fmi2GetStatusTYPE = fn(fmi2Component, fmi2StatusKindC, *mut RawStatus) -> RawStatus;
    /// `fmi2GetRealStatus(c, fmi2StatusKind, fmi2Real*)`.
    fmi2GetRealStatus: fmi2GetRealStatusTYPE = fn(fmi2Component, fmi2StatusKindC, *mut fmi2Real) -> RawStatus;
    /// `fmi2GetIntegerStatus(c, fmi2StatusKind, fmi2Integer*)`.
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE =
        fn(fmi2Component, fmi2StatusKindC, *mut fmi2Integer) -> RawStatus;
    /// `fmi2GetBooleanStatus(c, fmi2StatusKind, fmi2Boolean*)`.
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE =
        fn(fmi2Component, fmi2StatusKindC, *mut fmi2Boolean) -> RawStatus;
    /// `fmi2GetStringStatus(c, fmi2StatusKind, fmi2String*)`.
    fmi2GetStringStatus: fmi2GetStringStatusTYPE =
        fn(fmi2Component, fmi2StatusKindC, *mut fmi2String) -> RawStatus;
}

#[cfg(test)]
mod tests {
    use super::Functions;

    #[test]
    fn all_34_functions() {
        assert_eq!(Functions::NAMES.len(), 34);
        assert_eq!(Functions::NAMES[27], "fmi2DoStep");
    }
}
