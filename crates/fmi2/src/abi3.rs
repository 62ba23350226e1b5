//! The 75 functions of the FMI 3.0 C API (fmi3Functions.h), defined once like
//! the FMI 2.0 ones in [`crate::abi`] (same macro, same guarantees): their
//! function-pointer types, their C prototypes ([`SIGNATURES`]) and the table
//! of one library's functions ([`Functions`]). `export_fmu!` assigns every
//! exported `fmi3*` symbol to its type here, and `tests/header_check.rs`
//! compiles [`SIGNATURES`] against the official `fmi3Functions.h`.
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::c_void;

pub use crate::abi::Signature;
use crate::types3::*;

abi_table! {
    "75 functions of the FMI 3.0 C API";
    /// `const char* fmi3GetVersion(void)`.
    fmi3GetVersion: GetVersion = fn() -> fmi3String;
    /// `fmi3SetDebugLogging`.
    fmi3SetDebugLogging: SetDebugLogging = fn(fmi3Instance, fmi3Boolean, usize, *const fmi3String) -> fmi3StatusC;
    /// `fmi3InstantiateModelExchange`.
    fmi3InstantiateModelExchange: InstantiateModelExchange = fn(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3InstanceEnvironment, fmi3LogMessageCallback) -> fmi3Instance;
    /// `fmi3InstantiateCoSimulation`.
    fmi3InstantiateCoSimulation: InstantiateCoSimulation = fn(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3Boolean, fmi3Boolean, *const fmi3ValueReference, usize, fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3IntermediateUpdateCallback) -> fmi3Instance;
    /// `fmi3InstantiateScheduledExecution`.
    fmi3InstantiateScheduledExecution: InstantiateScheduledExecution = fn(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3ClockUpdateCallback, fmi3LockPreemptionCallback, fmi3UnlockPreemptionCallback) -> fmi3Instance;
    /// `fmi3FreeInstance`.
    fmi3FreeInstance: FreeInstance = fn(fmi3Instance);
    /// `fmi3EnterInitializationMode`.
    fmi3EnterInitializationMode: EnterInitializationMode = fn(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Float64) -> fmi3StatusC;
    /// `fmi3ExitInitializationMode`.
    fmi3ExitInitializationMode: ExitInitializationMode = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3EnterEventMode`.
    fmi3EnterEventMode: EnterEventMode = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3Terminate`.
    fmi3Terminate: Terminate = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3Reset`.
    fmi3Reset: Reset = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3GetFloat32`.
    fmi3GetFloat32: GetFloat32 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Float32, usize) -> fmi3StatusC;
    /// `fmi3GetFloat64`.
    fmi3GetFloat64: GetFloat64 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3GetInt8`.
    fmi3GetInt8: GetInt8 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Int8, usize) -> fmi3StatusC;
    /// `fmi3GetUInt8`.
    fmi3GetUInt8: GetUInt8 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3UInt8, usize) -> fmi3StatusC;
    /// `fmi3GetInt16`.
    fmi3GetInt16: GetInt16 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Int16, usize) -> fmi3StatusC;
    /// `fmi3GetUInt16`.
    fmi3GetUInt16: GetUInt16 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3UInt16, usize) -> fmi3StatusC;
    /// `fmi3GetInt32`.
    fmi3GetInt32: GetInt32 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Int32, usize) -> fmi3StatusC;
    /// `fmi3GetUInt32`.
    fmi3GetUInt32: GetUInt32 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3UInt32, usize) -> fmi3StatusC;
    /// `fmi3GetInt64`.
    fmi3GetInt64: GetInt64 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Int64, usize) -> fmi3StatusC;
    /// `fmi3GetUInt64`.
    fmi3GetUInt64: GetUInt64 = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3UInt64, usize) -> fmi3StatusC;
    /// `fmi3GetBoolean`.
    fmi3GetBoolean: GetBoolean = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Boolean, usize) -> fmi3StatusC;
    /// `fmi3GetString`.
    fmi3GetString: GetString = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3String, usize) -> fmi3StatusC;
    /// `fmi3GetBinary`.
    fmi3GetBinary: GetBinary = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut usize, *mut fmi3Binary, usize) -> fmi3StatusC;
    /// `fmi3GetClock`.
    fmi3GetClock: GetClock = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Clock) -> fmi3StatusC;
    /// `fmi3SetFloat32`.
    fmi3SetFloat32: SetFloat32 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Float32, usize) -> fmi3StatusC;
    /// `fmi3SetFloat64`.
    fmi3SetFloat64: SetFloat64 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3SetInt8`.
    fmi3SetInt8: SetInt8 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Int8, usize) -> fmi3StatusC;
    /// `fmi3SetUInt8`.
    fmi3SetUInt8: SetUInt8 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3UInt8, usize) -> fmi3StatusC;
    /// `fmi3SetInt16`.
    fmi3SetInt16: SetInt16 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Int16, usize) -> fmi3StatusC;
    /// `fmi3SetUInt16`.
    fmi3SetUInt16: SetUInt16 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3UInt16, usize) -> fmi3StatusC;
    /// `fmi3SetInt32`.
    fmi3SetInt32: SetInt32 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Int32, usize) -> fmi3StatusC;
    /// `fmi3SetUInt32`.
    fmi3SetUInt32: SetUInt32 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3UInt32, usize) -> fmi3StatusC;
    /// `fmi3SetInt64`.
    fmi3SetInt64: SetInt64 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Int64, usize) -> fmi3StatusC;
    /// `fmi3SetUInt64`.
    fmi3SetUInt64: SetUInt64 = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3UInt64, usize) -> fmi3StatusC;
    /// `fmi3SetBoolean`.
    fmi3SetBoolean: SetBoolean = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Boolean, usize) -> fmi3StatusC;
    /// `fmi3SetString`.
    fmi3SetString: SetString = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3String, usize) -> fmi3StatusC;
    /// `fmi3SetBinary`.
    fmi3SetBinary: SetBinary = fn(fmi3Instance, *const fmi3ValueReference, usize, *const usize, *const fmi3Binary, usize) -> fmi3StatusC;
    /// `fmi3SetClock`.
    fmi3SetClock: SetClock = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Clock) -> fmi3StatusC;
    /// `fmi3GetNumberOfVariableDependencies`.
    fmi3GetNumberOfVariableDependencies: GetNumberOfVariableDependencies = fn(fmi3Instance, fmi3ValueReference, *mut usize) -> fmi3StatusC;
    /// `fmi3GetVariableDependencies`.
    fmi3GetVariableDependencies: GetVariableDependencies = fn(fmi3Instance, fmi3ValueReference, *mut usize, *mut fmi3ValueReference, *mut usize, *mut fmi3DependencyKindC, usize) -> fmi3StatusC;
    /// `fmi3GetFMUState`.
    fmi3GetFMUState: GetFMUState = fn(fmi3Instance, *mut fmi3FMUState) -> fmi3StatusC;
    /// `fmi3SetFMUState`.
    fmi3SetFMUState: SetFMUState = fn(fmi3Instance, fmi3FMUState) -> fmi3StatusC;
    /// `fmi3FreeFMUState`.
    fmi3FreeFMUState: FreeFMUState = fn(fmi3Instance, *mut fmi3FMUState) -> fmi3StatusC;
    /// `fmi3SerializedFMUStateSize`.
    fmi3SerializedFMUStateSize: SerializedFMUStateSize = fn(fmi3Instance, fmi3FMUState, *mut usize) -> fmi3StatusC;
    /// `fmi3SerializeFMUState`.
    fmi3SerializeFMUState: SerializeFMUState = fn(fmi3Instance, fmi3FMUState, *mut fmi3Byte, usize) -> fmi3StatusC;
    /// `fmi3DeserializeFMUState`.
    fmi3DeserializeFMUState: DeserializeFMUState = fn(fmi3Instance, *const fmi3Byte, usize, *mut fmi3FMUState) -> fmi3StatusC;
    /// `fmi3GetDirectionalDerivative`.
    fmi3GetDirectionalDerivative: GetDirectionalDerivative = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3ValueReference, usize, *const fmi3Float64, usize, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3GetAdjointDerivative`.
    fmi3GetAdjointDerivative: GetAdjointDerivative = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3ValueReference, usize, *const fmi3Float64, usize, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3EnterConfigurationMode`.
    fmi3EnterConfigurationMode: EnterConfigurationMode = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3ExitConfigurationMode`.
    fmi3ExitConfigurationMode: ExitConfigurationMode = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3GetIntervalDecimal`.
    fmi3GetIntervalDecimal: GetIntervalDecimal = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Float64, *mut fmi3IntervalQualifierC) -> fmi3StatusC;
    /// `fmi3GetIntervalFraction`.
    fmi3GetIntervalFraction: GetIntervalFraction = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3UInt64, *mut fmi3UInt64, *mut fmi3IntervalQualifierC) -> fmi3StatusC;
    /// `fmi3GetShiftDecimal`.
    fmi3GetShiftDecimal: GetShiftDecimal = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3Float64) -> fmi3StatusC;
    /// `fmi3GetShiftFraction`.
    fmi3GetShiftFraction: GetShiftFraction = fn(fmi3Instance, *const fmi3ValueReference, usize, *mut fmi3UInt64, *mut fmi3UInt64) -> fmi3StatusC;
    /// `fmi3SetIntervalDecimal`.
    fmi3SetIntervalDecimal: SetIntervalDecimal = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Float64) -> fmi3StatusC;
    /// `fmi3SetIntervalFraction`.
    fmi3SetIntervalFraction: SetIntervalFraction = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3UInt64, *const fmi3UInt64) -> fmi3StatusC;
    /// `fmi3SetShiftDecimal`.
    fmi3SetShiftDecimal: SetShiftDecimal = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Float64) -> fmi3StatusC;
    /// `fmi3SetShiftFraction`.
    fmi3SetShiftFraction: SetShiftFraction = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3UInt64, *const fmi3UInt64) -> fmi3StatusC;
    /// `fmi3EvaluateDiscreteStates`.
    fmi3EvaluateDiscreteStates: EvaluateDiscreteStates = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3UpdateDiscreteStates`.
    fmi3UpdateDiscreteStates: UpdateDiscreteStates = fn(fmi3Instance, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Float64) -> fmi3StatusC;
    /// `fmi3EnterContinuousTimeMode`.
    fmi3EnterContinuousTimeMode: EnterContinuousTimeMode = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3CompletedIntegratorStep`.
    fmi3CompletedIntegratorStep: CompletedIntegratorStep = fn(fmi3Instance, fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean) -> fmi3StatusC;
    /// `fmi3SetTime`.
    fmi3SetTime: SetTime = fn(fmi3Instance, fmi3Float64) -> fmi3StatusC;
    /// `fmi3SetContinuousStates`.
    fmi3SetContinuousStates: SetContinuousStates = fn(fmi3Instance, *const fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3GetContinuousStateDerivatives`.
    fmi3GetContinuousStateDerivatives: GetContinuousStateDerivatives = fn(fmi3Instance, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3GetEventIndicators`.
    fmi3GetEventIndicators: GetEventIndicators = fn(fmi3Instance, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3GetContinuousStates`.
    fmi3GetContinuousStates: GetContinuousStates = fn(fmi3Instance, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3GetNominalsOfContinuousStates`.
    fmi3GetNominalsOfContinuousStates: GetNominalsOfContinuousStates = fn(fmi3Instance, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3GetNumberOfEventIndicators`.
    fmi3GetNumberOfEventIndicators: GetNumberOfEventIndicators = fn(fmi3Instance, *mut usize) -> fmi3StatusC;
    /// `fmi3GetNumberOfContinuousStates`.
    fmi3GetNumberOfContinuousStates: GetNumberOfContinuousStates = fn(fmi3Instance, *mut usize) -> fmi3StatusC;
    /// `fmi3EnterStepMode`.
    fmi3EnterStepMode: EnterStepMode = fn(fmi3Instance) -> fmi3StatusC;
    /// `fmi3GetOutputDerivatives`.
    fmi3GetOutputDerivatives: GetOutputDerivatives = fn(fmi3Instance, *const fmi3ValueReference, usize, *const fmi3Int32, *mut fmi3Float64, usize) -> fmi3StatusC;
    /// `fmi3DoStep`.
    fmi3DoStep: DoStep = fn(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Float64) -> fmi3StatusC;
    /// `fmi3ActivateModelPartition`.
    fmi3ActivateModelPartition: ActivateModelPartition = fn(fmi3Instance, fmi3ValueReference, fmi3Float64) -> fmi3StatusC;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seventy_five_functions_once_each() {
        assert_eq!(SIGNATURES.len(), 75);
        let mut names = Functions::NAMES.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 75, "a function is declared twice");
        assert!(Functions::NAMES.iter().all(|n| n.starts_with("fmi3")));
    }

    #[test]
    fn c_spellings() {
        let find = |n: &str| SIGNATURES.iter().find(|s| s.name == n).unwrap();
        assert_eq!(
            find("fmi3DoStep").c_declaration(),
            "fmi3Status fmi3DoStep(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean*, fmi3Boolean*, \
             fmi3Boolean*, fmi3Float64*);"
        );
        assert_eq!(find("fmi3GetVersion").c_declaration(), "fmi3String fmi3GetVersion(void);");
        assert_eq!(find("fmi3GetVariableDependencies").c_params[5], "fmi3DependencyKind*");
        assert_eq!(find("fmi3SetBinary").c_params[3], "const size_t*");
    }
}
