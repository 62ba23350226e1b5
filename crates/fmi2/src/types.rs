//! The C types of FMI 2.0 (fmi2TypesPlatform.h, fmi2FunctionTypes.h), written by
//! hand so that the build needs no libclang. `tests/header_check.rs` compiles the
//! official declarations against these layouts.
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// Opaque pointer to an FMU instance.
pub type fmi2Component = *mut c_void;
/// Opaque pointer the importer passes through to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Opaque pointer to a saved FMU state.
pub type fmi2FMUstate = *mut c_void;
/// Handle of a variable.
pub type fmi2ValueReference = c_uint;
/// Real values.
pub type fmi2Real = f64;
/// Integer values.
pub type fmi2Integer = c_int;
/// Boolean values: 0 is false, anything else true.
pub type fmi2Boolean = c_int;
/// One character of a string.
pub type fmi2Char = c_char;
/// A NUL-terminated string.
pub type fmi2String = *const fmi2Char;
/// One byte of a serialized FMU state.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// `fmi2TypesPlatform` as returned by `fmi2GetTypesPlatform`.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2Version` as returned by `fmi2GetVersion`.
pub const VERSION: &std::ffi::CStr = c"2.0";

/// Status returned by every FMI function.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    /// All well.
    fmi2OK = 0,
    /// Things are not quite right, but the computation can continue.
    fmi2Warning = 1,
    /// The step was only partly computed (co-simulation).
    fmi2Discard = 2,
    /// The call failed; the instance can only be reset, restored or freed.
    fmi2Error = 3,
    /// The model computations are irreparably corrupted.
    fmi2Fatal = 4,
    /// An asynchronous step is still running.
    fmi2Pending = 5,
}

impl fmi2Status {
    /// The status from its C value; `None` for a value outside the enumeration.
    pub fn from_raw(v: c_int) -> Option<Self> {
        Some(match v {
            0 => Self::fmi2OK,
            1 => Self::fmi2Warning,
            2 => Self::fmi2Discard,
            3 => Self::fmi2Error,
            4 => Self::fmi2Fatal,
            5 => Self::fmi2Pending,
            _ => return None,
        })
    }
}

/// Kind of FMU requested in `fmi2Instantiate`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum fmi2Type {
    /// Model Exchange.
    fmi2ModelExchange = 0,
    /// Co-Simulation.
    fmi2CoSimulation = 1,
}

/// `fmi2Type` as it crosses the C ABI: an `int`, since a caller may pass any value
/// and an out-of-range Rust enum would be undefined behaviour.
pub type fmi2TypeC = c_int;
/// `fmi2StatusKind` as it crosses the C ABI (see [`fmi2TypeC`]).
pub type fmi2StatusKindC = c_int;
/// `fmi2Status` as it crosses the C ABI (results and the out-parameter of
/// `fmi2GetStatus`): a library may return any int, and an importer must not
/// hold it as a Rust enum before checking it ([`fmi2Status::from_raw`]).
pub type fmi2StatusC = c_int;

/// Which status `fmi2Get*Status` asks for.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum fmi2StatusKind {
    /// Status of an asynchronous `fmi2DoStep`.
    fmi2DoStepStatus = 0,
    /// Description of a pending step.
    fmi2PendingStatus = 1,
    /// Last time up to which a discarded step was computed.
    fmi2LastSuccessfulTime = 2,
    /// Whether the slave wants the simulation to stop.
    fmi2Terminated = 3,
}

/// `fmi2CallbackLogger`: a C variadic function; call it with `"%s"` and the message.
pub type fmi2CallbackLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
/// `fmi2CallbackAllocateMemory`.
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// `fmi2StepFinished`.
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

/// `fmi2CallbackFunctions`; a NULL function pointer is `None`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    /// Message sink of the importer.
    pub logger: Option<fmi2CallbackLogger>,
    /// Memory allocation (not used: canNotUseMemoryManagementFunctions).
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    /// Memory release (not used).
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    /// Completion of an asynchronous step (not used).
    pub stepFinished: Option<fmi2StepFinished>,
    /// Passed back as the first argument of `logger`.
    pub componentEnvironment: fmi2ComponentEnvironment,
}
