//! [`export_fmu3!`](crate::export_fmu3): the 75 `extern "C"` symbols of the
//! FMI 3.0 C API, each a one-line call into the layer ([`crate::export::fmi3`]
//! or, under its fmi3 name, the FMI 2.0 code) and each checked by the
//! compiler against its type in [`crate::abi3`]. [`export_fmu!`](crate::export_fmu)
//! invokes it, so every FMU library exports both versions.

/// Emits the 75 FMI 3.0 functions for a [`Model`](crate::Model) type (called
/// by [`export_fmu!`](crate::export_fmu); use that).
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod __fmi3_exports {
            use super::*;
            use $crate::export as x;
            use $crate::export::fmi3 as y;
            use $crate::types3::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> fmi3String {
                y::get_version()
            }
            const _: $crate::abi3::GetVersion = fmi3GetVersion;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance,
                a1: fmi3Boolean,
                a2: usize,
                a3: *const fmi3String,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::set_debug_logging::<M>(c, a1, a2, a3) }
            }
            const _: $crate::abi3::SetDebugLogging = fmi3SetDebugLogging;
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3InstantiateModelExchange(
                _a0: fmi3String,
                _a1: fmi3String,
                _a2: fmi3String,
                _a3: fmi3Boolean,
                _a4: fmi3Boolean,
                a5: fmi3InstanceEnvironment,
                a6: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                y::instantiate_refused::<M>("fmi3InstantiateModelExchange", "Model Exchange", a5, a6)
            }
            const _: $crate::abi3::InstantiateModelExchange = fmi3InstantiateModelExchange;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                a0: fmi3String,
                a1: fmi3String,
                a2: fmi3String,
                a3: fmi3Boolean,
                a4: fmi3Boolean,
                a5: fmi3Boolean,
                a6: fmi3Boolean,
                a7: *const fmi3ValueReference,
                a8: usize,
                a9: fmi3InstanceEnvironment,
                a10: fmi3LogMessageCallback,
                a11: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::instantiate_co_simulation::<M>(a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11) }
            }
            const _: $crate::abi3::InstantiateCoSimulation = fmi3InstantiateCoSimulation;
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3InstantiateScheduledExecution(
                _a0: fmi3String,
                _a1: fmi3String,
                _a2: fmi3String,
                _a3: fmi3Boolean,
                _a4: fmi3Boolean,
                a5: fmi3InstanceEnvironment,
                a6: fmi3LogMessageCallback,
                _a7: fmi3ClockUpdateCallback,
                _a8: fmi3LockPreemptionCallback,
                _a9: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                y::instantiate_refused::<M>("fmi3InstantiateScheduledExecution", "Scheduled Execution", a5, a6)
            }
            const _: $crate::abi3::InstantiateScheduledExecution = fmi3InstantiateScheduledExecution;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::free_instance::<M>(c) }
            }
            const _: $crate::abi3::FreeInstance = fmi3FreeInstance;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                a1: fmi3Boolean,
                a2: fmi3Float64,
                a3: fmi3Float64,
                a4: fmi3Boolean,
                a5: fmi3Float64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::enter_initialization_mode::<M>(c, a1, a2, a3, a4, a5) }
            }
            const _: $crate::abi3::EnterInitializationMode = fmi3EnterInitializationMode;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::exit_initialization_mode::<M>(c) }
            }
            const _: $crate::abi3::ExitInitializationMode = fmi3ExitInitializationMode;
            // Refused with the reason of their kind (`fmi3::unsupported`).
            $crate::__fmi3_unsupported! {
                fmi3EnterEventMode: EnterEventMode() => EventMode;
                fmi3GetDirectionalDerivative: GetDirectionalDerivative(_a1: *const fmi3ValueReference, _a2: usize, _a3: *const fmi3ValueReference, _a4: usize, _a5: *const fmi3Float64, _a6: usize, _a7: *mut fmi3Float64, _a8: usize) => DirectionalDerivatives;
                fmi3GetAdjointDerivative: GetAdjointDerivative(_a1: *const fmi3ValueReference, _a2: usize, _a3: *const fmi3ValueReference, _a4: usize, _a5: *const fmi3Float64, _a6: usize, _a7: *mut fmi3Float64, _a8: usize) => AdjointDerivatives;
                fmi3EnterConfigurationMode: EnterConfigurationMode() => ConfigurationMode;
                fmi3ExitConfigurationMode: ExitConfigurationMode() => ConfigurationMode;
                fmi3GetIntervalDecimal: GetIntervalDecimal(_a1: *const fmi3ValueReference, _a2: usize, _a3: *mut fmi3Float64, _a4: *mut fmi3IntervalQualifierC) => Clocks;
                fmi3GetIntervalFraction: GetIntervalFraction(_a1: *const fmi3ValueReference, _a2: usize, _a3: *mut fmi3UInt64, _a4: *mut fmi3UInt64, _a5: *mut fmi3IntervalQualifierC) => Clocks;
                fmi3GetShiftDecimal: GetShiftDecimal(_a1: *const fmi3ValueReference, _a2: usize, _a3: *mut fmi3Float64) => Clocks;
                fmi3GetShiftFraction: GetShiftFraction(_a1: *const fmi3ValueReference, _a2: usize, _a3: *mut fmi3UInt64, _a4: *mut fmi3UInt64) => Clocks;
                fmi3SetIntervalDecimal: SetIntervalDecimal(_a1: *const fmi3ValueReference, _a2: usize, _a3: *const fmi3Float64) => Clocks;
                fmi3SetIntervalFraction: SetIntervalFraction(_a1: *const fmi3ValueReference, _a2: usize, _a3: *const fmi3UInt64, _a4: *const fmi3UInt64) => Clocks;
                fmi3SetShiftDecimal: SetShiftDecimal(_a1: *const fmi3ValueReference, _a2: usize, _a3: *const fmi3Float64) => Clocks;
                fmi3SetShiftFraction: SetShiftFraction(_a1: *const fmi3ValueReference, _a2: usize, _a3: *const fmi3UInt64, _a4: *const fmi3UInt64) => Clocks;
                fmi3EvaluateDiscreteStates: EvaluateDiscreteStates() => EvaluateDiscreteStates;
                fmi3UpdateDiscreteStates: UpdateDiscreteStates(_a1: *mut fmi3Boolean, _a2: *mut fmi3Boolean, _a3: *mut fmi3Boolean, _a4: *mut fmi3Boolean, _a5: *mut fmi3Boolean, _a6: *mut fmi3Float64) => EventMode;
                fmi3EnterContinuousTimeMode: EnterContinuousTimeMode() => ModelExchange;
                fmi3CompletedIntegratorStep: CompletedIntegratorStep(_a1: fmi3Boolean, _a2: *mut fmi3Boolean, _a3: *mut fmi3Boolean) => ModelExchange;
                fmi3SetTime: SetTime(_a1: fmi3Float64) => ModelExchange;
                fmi3SetContinuousStates: SetContinuousStates(_a1: *const fmi3Float64, _a2: usize) => ModelExchange;
                fmi3GetContinuousStateDerivatives: GetContinuousStateDerivatives(_a1: *mut fmi3Float64, _a2: usize) => ModelExchange;
                fmi3GetEventIndicators: GetEventIndicators(_a1: *mut fmi3Float64, _a2: usize) => ModelExchange;
                fmi3GetContinuousStates: GetContinuousStates(_a1: *mut fmi3Float64, _a2: usize) => ModelExchange;
                fmi3GetNominalsOfContinuousStates: GetNominalsOfContinuousStates(_a1: *mut fmi3Float64, _a2: usize) => ModelExchange;
                fmi3GetNumberOfEventIndicators: GetNumberOfEventIndicators(_a1: *mut usize) => ModelExchange;
                fmi3GetNumberOfContinuousStates: GetNumberOfContinuousStates(_a1: *mut usize) => ModelExchange;
                fmi3EnterStepMode: EnterStepMode() => EventMode;
                fmi3ActivateModelPartition: ActivateModelPartition(_a1: fmi3ValueReference, _a2: fmi3Float64) => ScheduledExecution;
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::terminate::<M>(c) }
            }
            const _: $crate::abi3::Terminate = fmi3Terminate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::reset::<M>(c) }
            }
            const _: $crate::abi3::Reset = fmi3Reset;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat32(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3Float32,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetFloat32", "Float32", false, a1, a2) }
            }
            const _: $crate::abi3::GetFloat32 = fmi3GetFloat32;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                a3: *mut fmi3Float64,
                a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::get_float64::<M>(c, a1, a2, a3, a4) }
            }
            const _: $crate::abi3::GetFloat64 = fmi3GetFloat64;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt8(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3Int8,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetInt8", "Int8", false, a1, a2) }
            }
            const _: $crate::abi3::GetInt8 = fmi3GetInt8;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt8(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3UInt8,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetUInt8", "UInt8", false, a1, a2) }
            }
            const _: $crate::abi3::GetUInt8 = fmi3GetUInt8;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt16(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3Int16,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetInt16", "Int16", false, a1, a2) }
            }
            const _: $crate::abi3::GetInt16 = fmi3GetInt16;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt16(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3UInt16,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetUInt16", "UInt16", false, a1, a2) }
            }
            const _: $crate::abi3::GetUInt16 = fmi3GetUInt16;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                a3: *mut fmi3Int32,
                a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::get_int32::<M>(c, a1, a2, a3, a4) }
            }
            const _: $crate::abi3::GetInt32 = fmi3GetInt32;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt32(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3UInt32,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetUInt32", "UInt32", false, a1, a2) }
            }
            const _: $crate::abi3::GetUInt32 = fmi3GetUInt32;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3Int64,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetInt64", "Int64", false, a1, a2) }
            }
            const _: $crate::abi3::GetInt64 = fmi3GetInt64;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt64(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3UInt64,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetUInt64", "UInt64", false, a1, a2) }
            }
            const _: $crate::abi3::GetUInt64 = fmi3GetUInt64;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                a3: *mut fmi3Boolean,
                a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::get_boolean::<M>(c, a1, a2, a3, a4) }
            }
            const _: $crate::abi3::GetBoolean = fmi3GetBoolean;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetString(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3String,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetString", "String", false, a1, a2) }
            }
            const _: $crate::abi3::GetString = fmi3GetString;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut usize,
                _a4: *mut fmi3Binary,
                _a5: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetBinary", "Binary", false, a1, a2) }
            }
            const _: $crate::abi3::GetBinary = fmi3GetBinary;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *mut fmi3Clock,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3GetClock", "Clock", false, a1, a2) }
            }
            const _: $crate::abi3::GetClock = fmi3GetClock;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat32(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3Float32,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetFloat32", "Float32", true, a1, a2) }
            }
            const _: $crate::abi3::SetFloat32 = fmi3SetFloat32;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                a3: *const fmi3Float64,
                a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::set_float64::<M>(c, a1, a2, a3, a4) }
            }
            const _: $crate::abi3::SetFloat64 = fmi3SetFloat64;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt8(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3Int8,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetInt8", "Int8", true, a1, a2) }
            }
            const _: $crate::abi3::SetInt8 = fmi3SetInt8;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt8(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3UInt8,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetUInt8", "UInt8", true, a1, a2) }
            }
            const _: $crate::abi3::SetUInt8 = fmi3SetUInt8;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt16(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3Int16,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetInt16", "Int16", true, a1, a2) }
            }
            const _: $crate::abi3::SetInt16 = fmi3SetInt16;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt16(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3UInt16,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetUInt16", "UInt16", true, a1, a2) }
            }
            const _: $crate::abi3::SetUInt16 = fmi3SetUInt16;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                a3: *const fmi3Int32,
                a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::set_int32::<M>(c, a1, a2, a3, a4) }
            }
            const _: $crate::abi3::SetInt32 = fmi3SetInt32;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt32(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3UInt32,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetUInt32", "UInt32", true, a1, a2) }
            }
            const _: $crate::abi3::SetUInt32 = fmi3SetUInt32;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3Int64,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetInt64", "Int64", true, a1, a2) }
            }
            const _: $crate::abi3::SetInt64 = fmi3SetInt64;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt64(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3UInt64,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetUInt64", "UInt64", true, a1, a2) }
            }
            const _: $crate::abi3::SetUInt64 = fmi3SetUInt64;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                a3: *const fmi3Boolean,
                a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::set_boolean::<M>(c, a1, a2, a3, a4) }
            }
            const _: $crate::abi3::SetBoolean = fmi3SetBoolean;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3String,
                _a4: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetString", "String", true, a1, a2) }
            }
            const _: $crate::abi3::SetString = fmi3SetString;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const usize,
                _a4: *const fmi3Binary,
                _a5: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetBinary", "Binary", true, a1, a2) }
            }
            const _: $crate::abi3::SetBinary = fmi3SetBinary;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance,
                a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3Clock,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::no_such_variables::<M>(c, "fmi3SetClock", "Clock", true, a1, a2) }
            }
            const _: $crate::abi3::SetClock = fmi3SetClock;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: fmi3Instance,
                a1: fmi3ValueReference,
                a2: *mut usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::get_number_of_variable_dependencies::<M>(c, a1, a2) }
            }
            const _: $crate::abi3::GetNumberOfVariableDependencies = fmi3GetNumberOfVariableDependencies;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance,
                a1: fmi3ValueReference,
                a2: *mut usize,
                a3: *mut fmi3ValueReference,
                a4: *mut usize,
                a5: *mut fmi3DependencyKindC,
                a6: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::get_variable_dependencies::<M>(c, a1, a2, a3, a4, a5, a6) }
            }
            const _: $crate::abi3::GetVariableDependencies = fmi3GetVariableDependencies;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, a1: *mut fmi3FMUState) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_fmu_state_as::<M>("fmi3GetFMUState", c, a1) as fmi3StatusC }
            }
            const _: $crate::abi3::GetFMUState = fmi3GetFMUState;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, a1: fmi3FMUState) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_fmu_state_as::<M>("fmi3SetFMUState", c, a1) as fmi3StatusC }
            }
            const _: $crate::abi3::SetFMUState = fmi3SetFMUState;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, a1: *mut fmi3FMUState) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::free_fmu_state_as::<M>("fmi3FreeFMUState", c, a1) as fmi3StatusC }
            }
            const _: $crate::abi3::FreeFMUState = fmi3FreeFMUState;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance,
                a1: fmi3FMUState,
                a2: *mut usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::serialized_fmu_state_size_as::<M>("fmi3SerializedFMUStateSize", c, a1, a2) as fmi3StatusC }
            }
            const _: $crate::abi3::SerializedFMUStateSize = fmi3SerializedFMUStateSize;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance,
                a1: fmi3FMUState,
                a2: *mut fmi3Byte,
                a3: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe {
                    x::serialize_fmu_state_as::<M>("fmi3SerializeFMUState", c, a1, a2 as *mut ::std::ffi::c_char, a3)
                        as fmi3StatusC
                }
            }
            const _: $crate::abi3::SerializeFMUState = fmi3SerializeFMUState;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance,
                a1: *const fmi3Byte,
                a2: usize,
                a3: *mut fmi3FMUState,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe {
                    x::deserialize_fmu_state_as::<M>(
                        "fmi3DeserializeFMUState",
                        c,
                        a1 as *const ::std::ffi::c_char,
                        a2,
                        a3,
                    ) as fmi3StatusC
                }
            }
            const _: $crate::abi3::DeserializeFMUState = fmi3DeserializeFMUState;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                a2: usize,
                _a3: *const fmi3Int32,
                _a4: *mut fmi3Float64,
                _a5: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::get_output_derivatives::<M>(c, a2) }
            }
            const _: $crate::abi3::GetOutputDerivatives = fmi3GetOutputDerivatives;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                a1: fmi3Float64,
                a2: fmi3Float64,
                a3: fmi3Boolean,
                a4: *mut fmi3Boolean,
                a5: *mut fmi3Boolean,
                a6: *mut fmi3Boolean,
                a7: *mut fmi3Float64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::do_step::<M>(c, a1, a2, a3, a4, a5, a6, a7) }
            }
            const _: $crate::abi3::DoStep = fmi3DoStep;
        }
    };
}

/// The FMI 3.0 functions these FMUs refuse, each exported with the standard's
/// signature (checked against `abi3`) and answered by `fmi3::unsupported`
/// with the reason of its kind. Used by [`export_fmu3!`] only.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($($name:ident: $abi:ident($($arg:ident: $ty:ty),*) => $kind:ident;)*) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(c: fmi3Instance, $($arg: $ty),*) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, stringify!($name), y::Unsupported::$kind) }
            }
            const _: $crate::abi3::$abi = $name;
        )*
    };
}
