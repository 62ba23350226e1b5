//! The 34 functions of the FMI 2.0 common and Co-Simulation interface, defined
//! once: their function-pointer types, their C prototypes, and the table of
//! one library's functions.
//!
//! # How both sides are held to the standard
//!
//! One declaration per function, in the `abi_table!` table below, generates
//!
//! 1. the Rust function-pointer type (e.g. [`DoStep`]);
//! 2. the C prototype ([`SIGNATURES`]), spelled from the *same tokens* by a
//!    fixed per-type mapping (`*const fmi2ValueReference` →
//!    `const fmi2ValueReference*`, `usize` → `size_t`, `fmi2StatusC` →
//!    `fmi2Status`, …), so the prototype cannot drift from the type;
//! 3. the field of [`Functions`] and its resolution from a symbol address.
//!
//! The compiler then checks each side against the types:
//!
//! - the exporter: [`export_fmu!`](crate::export_fmu) assigns every exported
//!   function to its type (`const _: abi::DoStep = fmi2DoStep;`), so an
//!   exported signature that differs from the declaration does not compile;
//! - the importer: [`Functions`] holds each symbol as its type, and the
//!   importer's test FMU (a table of Rust functions) must fit it;
//! - the standard: `tests/header_check.rs` writes [`SIGNATURES`] as C
//!   declarations next to `#include "fmi2Functions.h"` (the official header,
//!   as fmpy ships it) and compiles them with `-Werror`: the header declares
//!   every function itself, so any difference is a "conflicting types" error,
//!   and each prototype is also assigned to the header's `fmi2XxxTYPE*`.
//!
//! Enumerations cross as C ints ([`fmi2StatusC`], [`fmi2TypeC`],
//! [`fmi2StatusKindC`]): a foreign library may return, and a misbehaving
//! master may pass, a value outside the enumeration, which a Rust enum must
//! never hold. The header check also asserts that the enums are int-sized.
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::c_void;

use crate::types::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real, fmi2StatusC,
    fmi2StatusKindC, fmi2String, fmi2TypeC, fmi2ValueReference,
};

/// One function's C prototype, as the standard's header spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Signature {
    /// The function's name, e.g. `fmi2DoStep`.
    pub name: &'static str,
    /// The C return type.
    pub c_return: &'static str,
    /// The C parameter types, in order (empty for `(void)`).
    pub c_params: &'static [&'static str],
}

impl Signature {
    /// The C declaration, e.g. `fmi2Status fmi2DoStep(fmi2Component, ...);`.
    pub fn c_declaration(&self) -> String {
        let params = if self.c_params.is_empty() { "void".to_string() } else { self.c_params.join(", ") };
        format!("{} {}({params});", self.c_return, self.name)
    }
}

/// The C spelling of a parameter or return type of the declarations below.
macro_rules! c_type {
    (*const $t:ident) => {
        concat!("const ", c_type!($t), "*")
    };
    (*mut $t:ident) => {
        concat!(c_type!($t), "*")
    };
    (usize) => {
        "size_t"
    };
    (fmi2StatusC) => {
        "fmi2Status"
    };
    (fmi2TypeC) => {
        "fmi2Type"
    };
    (fmi2StatusKindC) => {
        "fmi2StatusKind"
    };
    (fmi3StatusC) => {
        "fmi3Status"
    };
    (fmi3DependencyKindC) => {
        "fmi3DependencyKind"
    };
    (fmi3IntervalQualifierC) => {
        "fmi3IntervalQualifier"
    };
    ($t:ident) => {
        stringify!($t)
    };
}

/// The table of one standard's functions: each function-pointer type, the
/// C prototypes ([`SIGNATURES`]) and [`Functions`]; `abi3.rs` uses it for FMI 3.0.
macro_rules! abi_table {
    ($what:literal; $(
        $(#[$doc:meta])*
        $name:ident: $alias:ident = fn($($(* $q:tt)? $arg:ident),* $(,)?) $(-> $ret:ident)?;
    )*) => {
        $(
            $(#[$doc])*
            pub type $alias = unsafe extern "C" fn($($(* $q)? $arg),*) $(-> $ret)?;
        )*

        #[doc = concat!("The C prototypes of the ", $what, ", in the order of the standard.")]
        pub const SIGNATURES: &[Signature] = &[$(
            Signature {
                name: stringify!($name),
                c_return: abi_table!(@ret $($ret)?),
                c_params: &[$(c_type!($(* $q)? $arg)),*],
            },
        )*];

        #[doc = concat!("The ", $what, " of one library, each as its type above.")]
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

            /// The table from the addresses `lookup` finds for each name
            /// (`Err` stops at the first function it cannot find; a NULL
            /// address is reported as `missing(name)`).
            ///
            /// # Safety
            /// Each address must be the function of that name with the
            /// signature declared here, valid for as long as the table is used.
            pub unsafe fn resolve<E>(
                mut lookup: impl FnMut(&'static str) -> Result<*const c_void, E>,
                missing: impl Fn(&'static str) -> E,
            ) -> Result<Self, E> {
                Ok(Self {
                    $(
                        $name: {
                            let p = lookup(stringify!($name))?;
                            if p.is_null() {
                                return Err(missing(stringify!($name)));
                            }
                            // SAFETY: a non-NULL code address of a function with
                            // exactly this signature (the caller's contract); data
                            // and function pointers have one size on every FMI platform.
                            unsafe { std::mem::transmute::<*const c_void, $alias>(p) }
                        },
                    )*
                })
            }
        }
    };
    (@ret $ret:ident) => { c_type!($ret) };
    (@ret) => { "void" };
}

abi_table! {
    "34 FMI 2.0 common and Co-Simulation functions";
    /// `const char* fmi2GetTypesPlatform(void)`.
    fmi2GetTypesPlatform: GetTypesPlatform = fn() -> fmi2String;
    /// `const char* fmi2GetVersion(void)`.
    fmi2GetVersion: GetVersion = fn() -> fmi2String;
    /// `fmi2SetDebugLogging(c, loggingOn, nCategories, categories[])`.
    fmi2SetDebugLogging: SetDebugLogging = fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2StatusC;
    /// `fmi2Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, visible, loggingOn)`.
    fmi2Instantiate: Instantiate = fn(
        fmi2String,
        fmi2TypeC,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    /// `void fmi2FreeInstance(c)`.
    fmi2FreeInstance: FreeInstance = fn(fmi2Component);
    /// `fmi2SetupExperiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`.
    fmi2SetupExperiment: SetupExperiment =
        fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2StatusC;
    /// `fmi2EnterInitializationMode(c)`.
    fmi2EnterInitializationMode: EnterInitializationMode = fn(fmi2Component) -> fmi2StatusC;
    /// `fmi2ExitInitializationMode(c)`.
    fmi2ExitInitializationMode: ExitInitializationMode = fn(fmi2Component) -> fmi2StatusC;
    /// `fmi2Terminate(c)`.
    fmi2Terminate: Terminate = fn(fmi2Component) -> fmi2StatusC;
    /// `fmi2Reset(c)`.
    fmi2Reset: Reset = fn(fmi2Component) -> fmi2StatusC;
    /// `fmi2GetReal(c, vr[], nvr, value[])`.
    fmi2GetReal: GetReal = fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2StatusC;
    /// `fmi2GetInteger(c, vr[], nvr, value[])`.
    fmi2GetInteger: GetInteger = fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2StatusC;
    /// `fmi2GetBoolean(c, vr[], nvr, value[])`.
    fmi2GetBoolean: GetBoolean = fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2StatusC;
    /// `fmi2GetString(c, vr[], nvr, value[])`.
    fmi2GetString: GetString = fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2StatusC;
    /// `fmi2SetReal(c, vr[], nvr, value[])`.
    fmi2SetReal: SetReal = fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2StatusC;
    /// `fmi2SetInteger(c, vr[], nvr, value[])`.
    fmi2SetInteger: SetInteger =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2StatusC;
    /// `fmi2SetBoolean(c, vr[], nvr, value[])`.
    fmi2SetBoolean: SetBoolean =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2StatusC;
    /// `fmi2SetString(c, vr[], nvr, value[])`.
    fmi2SetString: SetString = fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2StatusC;
    /// `fmi2GetFMUstate(c, &FMUstate)`.
    fmi2GetFMUstate: GetFMUstate = fn(fmi2Component, *mut fmi2FMUstate) -> fmi2StatusC;
    /// `fmi2SetFMUstate(c, FMUstate)`.
    fmi2SetFMUstate: SetFMUstate = fn(fmi2Component, fmi2FMUstate) -> fmi2StatusC;
    /// `fmi2FreeFMUstate(c, &FMUstate)`.
    fmi2FreeFMUstate: FreeFMUstate = fn(fmi2Component, *mut fmi2FMUstate) -> fmi2StatusC;
    /// `fmi2SerializedFMUstateSize(c, FMUstate, &size)`.
    fmi2SerializedFMUstateSize: SerializedFMUstateSize = fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2StatusC;
    /// `fmi2SerializeFMUstate(c, FMUstate, serializedState[], size)`.
    fmi2SerializeFMUstate: SerializeFMUstate = fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2StatusC;
    /// `fmi2DeSerializeFMUstate(c, serializedState[], size, &FMUstate)`.
    fmi2DeSerializeFMUstate: DeSerializeFMUstate =
        fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2StatusC;
    /// `fmi2GetDirectionalDerivative(c, vUnknown_ref[], nUnknown, vKnown_ref[], nKnown, dvKnown[], dvUnknown[])`.
    fmi2GetDirectionalDerivative: GetDirectionalDerivative = fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2StatusC;
    /// `fmi2SetRealInputDerivatives(c, vr[], nvr, order[], value[])`.
    fmi2SetRealInputDerivatives: SetRealInputDerivatives =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *const fmi2Real) -> fmi2StatusC;
    /// `fmi2GetRealOutputDerivatives(c, vr[], nvr, order[], value[])`.
    fmi2GetRealOutputDerivatives: GetRealOutputDerivatives =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *mut fmi2Real) -> fmi2StatusC;
    /// `fmi2DoStep(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)`.
    fmi2DoStep: DoStep = fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2StatusC;
    /// `fmi2CancelStep(c)`.
    fmi2CancelStep: CancelStep = fn(fmi2Component) -> fmi2StatusC;
    /// `fmi2GetStatus(c, fmi2StatusKind, fmi2Status*)`.
    fmi2GetStatus: GetStatus = fn(fmi2Component, fmi2StatusKindC, *mut fmi2StatusC) -> fmi2StatusC;
    /// `fmi2GetRealStatus(c, fmi2StatusKind, fmi2Real*)`.
    fmi2GetRealStatus: GetRealStatus = fn(fmi2Component, fmi2StatusKindC, *mut fmi2Real) -> fmi2StatusC;
    /// `fmi2GetIntegerStatus(c, fmi2StatusKind, fmi2Integer*)`.
    fmi2GetIntegerStatus: GetIntegerStatus = fn(fmi2Component, fmi2StatusKindC, *mut fmi2Integer) -> fmi2StatusC;
    /// `fmi2GetBooleanStatus(c, fmi2StatusKind, fmi2Boolean*)`.
    fmi2GetBooleanStatus: GetBooleanStatus = fn(fmi2Component, fmi2StatusKindC, *mut fmi2Boolean) -> fmi2StatusC;
    /// `fmi2GetStringStatus(c, fmi2StatusKind, fmi2String*)`.
    fmi2GetStringStatus: GetStringStatus = fn(fmi2Component, fmi2StatusKindC, *mut fmi2String) -> fmi2StatusC;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirty_four_functions_in_the_standards_order() {
        assert_eq!(SIGNATURES.len(), 34);
        assert_eq!(Functions::NAMES.len(), 34);
        for (s, n) in SIGNATURES.iter().zip(Functions::NAMES) {
            assert_eq!(s.name, *n);
        }
        let mut names = Functions::NAMES.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 34, "a function is declared twice");
        assert_eq!(Functions::NAMES[27], "fmi2DoStep");
    }

    #[test]
    fn c_spellings() {
        let find = |n: &str| SIGNATURES.iter().find(|s| s.name == n).unwrap();
        assert_eq!(find("fmi2GetVersion").c_declaration(), "fmi2String fmi2GetVersion(void);");
        assert_eq!(find("fmi2FreeInstance").c_declaration(), "void fmi2FreeInstance(fmi2Component);");
        assert_eq!(
            find("fmi2GetReal").c_declaration(),
            "fmi2Status fmi2GetReal(fmi2Component, const fmi2ValueReference*, size_t, fmi2Real*);"
        );
        assert_eq!(find("fmi2Instantiate").c_params[1], "fmi2Type");
        assert_eq!(find("fmi2GetStatus").c_params[1..], ["fmi2StatusKind", "fmi2Status*"]);
    }

    #[test]
    fn resolving_reports_the_missing_function() {
        // SAFETY: the lookup never returns an address, so nothing is transmuted.
        let r = unsafe { Functions::resolve(|_| Ok::<_, String>(std::ptr::null()), |n| format!("{n} missing")) };
        assert_eq!(r.unwrap_err(), "fmi2GetTypesPlatform missing");
    }
}
