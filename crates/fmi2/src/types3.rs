//! The C types of FMI 3.0 (fmi3PlatformTypes.h, fmi3FunctionTypes.h), written by
//! hand like [`crate::types`]; `tests/header_check.rs` compiles the official
//! declarations against them.
//!
//! Two spellings differ from the header on purpose, at the same size and ABI:
//! `fmi3Boolean` and `fmi3Clock` are C `bool`, held here as `u8` because a
//! caller may pass any byte and a Rust `bool` other than 0 or 1 is undefined
//! behaviour; the enumerations cross as C ints ([`fmi3StatusC`], …) for the
//! same reason. Callback pointers are `Option<fn>`: the standard allows NULL.
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_void};

/// Opaque pointer to an FMU instance.
pub type fmi3Instance = *mut c_void;
/// Opaque pointer the importer passes through to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// Opaque pointer to a saved FMU state.
pub type fmi3FMUState = *mut c_void;
/// Handle of a variable.
pub type fmi3ValueReference = u32;
/// Single precision floating point.
pub type fmi3Float32 = f32;
/// Double precision floating point.
pub type fmi3Float64 = f64;
/// 8-bit signed integer.
pub type fmi3Int8 = i8;
/// 8-bit unsigned integer.
pub type fmi3UInt8 = u8;
/// 16-bit signed integer.
pub type fmi3Int16 = i16;
/// 16-bit unsigned integer.
pub type fmi3UInt16 = u16;
/// 32-bit signed integer.
pub type fmi3Int32 = i32;
/// 32-bit unsigned integer.
pub type fmi3UInt32 = u32;
/// 64-bit signed integer.
pub type fmi3Int64 = i64;
/// 64-bit unsigned integer.
pub type fmi3UInt64 = u64;
/// C `bool` as a byte: 0 is false, anything else true.
pub type fmi3Boolean = u8;
/// One character of a string.
pub type fmi3Char = c_char;
/// A NUL-terminated string.
pub type fmi3String = *const fmi3Char;
/// One byte of binary data or of a serialized FMU state.
pub type fmi3Byte = u8;
/// Binary data.
pub type fmi3Binary = *const fmi3Byte;
/// C `bool` of a clock, as a byte.
pub type fmi3Clock = u8;

/// `fmi3True`.
pub const FMI3_TRUE: fmi3Boolean = 1;
/// `fmi3False`.
pub const FMI3_FALSE: fmi3Boolean = 0;

/// `fmi3Version` as returned by `fmi3GetVersion`.
pub const VERSION3: &std::ffi::CStr = c"3.0";

/// `fmi3Status` as it crosses the C ABI. Its values are those of
/// [`crate::types::fmi2Status`] without `fmi2Pending` (0 OK … 4 Fatal), so
/// the export layer's statuses cross unchanged.
pub type fmi3StatusC = c_int;
/// `fmi3DependencyKind` as it crosses the C ABI.
pub type fmi3DependencyKindC = c_int;
/// `fmi3IntervalQualifier` as it crosses the C ABI.
pub type fmi3IntervalQualifierC = c_int;

/// The values of `fmi3Status`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi3Status {
    /// All well.
    fmi3OK = 0,
    /// Things are not quite right, but the computation can continue.
    fmi3Warning = 1,
    /// The step was only partly computed.
    fmi3Discard = 2,
    /// The call failed.
    fmi3Error = 3,
    /// The model computations are irreparably corrupted.
    fmi3Fatal = 4,
}

impl fmi3Status {
    /// The status from its C value; `None` for a value outside the enumeration.
    pub fn from_raw(v: c_int) -> Option<Self> {
        Some(match v {
            0 => Self::fmi3OK,
            1 => Self::fmi3Warning,
            2 => Self::fmi3Discard,
            3 => Self::fmi3Error,
            4 => Self::fmi3Fatal,
            _ => return None,
        })
    }
}

/// `fmi3Dependent`, the only dependency kind these FMUs report (no structure
/// is promised beyond "depends on").
pub const FMI3_DEPENDENT: fmi3DependencyKindC = 5;

/// `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3StatusC, fmi3String, fmi3String)>;
/// `fmi3ClockUpdateCallback(instanceEnvironment)`.
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `fmi3IntermediateUpdateCallback` (never called: providesIntermediateUpdate = false).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
/// `fmi3LockPreemptionCallback`.
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback`.
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
