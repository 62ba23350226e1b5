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
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3EnterEventMode", y::Unsupported::EventMode) }
            }
            const _: $crate::abi3::EnterEventMode = fmi3EnterEventMode;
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
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *const fmi3ValueReference,
                _a4: usize,
                _a5: *const fmi3Float64,
                _a6: usize,
                _a7: *mut fmi3Float64,
                _a8: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe {
                    y::unsupported::<M>(c, "fmi3GetDirectionalDerivative", y::Unsupported::DirectionalDerivatives)
                }
            }
            const _: $crate::abi3::GetDirectionalDerivative = fmi3GetDirectionalDerivative;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *const fmi3ValueReference,
                _a4: usize,
                _a5: *const fmi3Float64,
                _a6: usize,
                _a7: *mut fmi3Float64,
                _a8: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetAdjointDerivative", y::Unsupported::AdjointDerivatives) }
            }
            const _: $crate::abi3::GetAdjointDerivative = fmi3GetAdjointDerivative;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3EnterConfigurationMode", y::Unsupported::ConfigurationMode) }
            }
            const _: $crate::abi3::EnterConfigurationMode = fmi3EnterConfigurationMode;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3ExitConfigurationMode", y::Unsupported::ConfigurationMode) }
            }
            const _: $crate::abi3::ExitConfigurationMode = fmi3ExitConfigurationMode;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *mut fmi3Float64,
                _a4: *mut fmi3IntervalQualifierC,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetIntervalDecimal", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::GetIntervalDecimal = fmi3GetIntervalDecimal;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *mut fmi3UInt64,
                _a4: *mut fmi3UInt64,
                _a5: *mut fmi3IntervalQualifierC,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetIntervalFraction", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::GetIntervalFraction = fmi3GetIntervalFraction;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *mut fmi3Float64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetShiftDecimal", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::GetShiftDecimal = fmi3GetShiftDecimal;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *mut fmi3UInt64,
                _a4: *mut fmi3UInt64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetShiftFraction", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::GetShiftFraction = fmi3GetShiftFraction;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *const fmi3Float64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3SetIntervalDecimal", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::SetIntervalDecimal = fmi3SetIntervalDecimal;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *const fmi3UInt64,
                _a4: *const fmi3UInt64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3SetIntervalFraction", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::SetIntervalFraction = fmi3SetIntervalFraction;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *const fmi3Float64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3SetShiftDecimal", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::SetShiftDecimal = fmi3SetShiftDecimal;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                c: fmi3Instance,
                _a1: *const fmi3ValueReference,
                _a2: usize,
                _a3: *const fmi3UInt64,
                _a4: *const fmi3UInt64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3SetShiftFraction", y::Unsupported::Clocks) }
            }
            const _: $crate::abi3::SetShiftFraction = fmi3SetShiftFraction;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3EvaluateDiscreteStates", y::Unsupported::EvaluateDiscreteStates) }
            }
            const _: $crate::abi3::EvaluateDiscreteStates = fmi3EvaluateDiscreteStates;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance,
                _a1: *mut fmi3Boolean,
                _a2: *mut fmi3Boolean,
                _a3: *mut fmi3Boolean,
                _a4: *mut fmi3Boolean,
                _a5: *mut fmi3Boolean,
                _a6: *mut fmi3Float64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3UpdateDiscreteStates", y::Unsupported::EventMode) }
            }
            const _: $crate::abi3::UpdateDiscreteStates = fmi3UpdateDiscreteStates;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3EnterContinuousTimeMode", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::EnterContinuousTimeMode = fmi3EnterContinuousTimeMode;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: fmi3Instance,
                _a1: fmi3Boolean,
                _a2: *mut fmi3Boolean,
                _a3: *mut fmi3Boolean,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3CompletedIntegratorStep", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::CompletedIntegratorStep = fmi3CompletedIntegratorStep;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetTime(c: fmi3Instance, _a1: fmi3Float64) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3SetTime", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::SetTime = fmi3SetTime;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: fmi3Instance,
                _a1: *const fmi3Float64,
                _a2: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3SetContinuousStates", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::SetContinuousStates = fmi3SetContinuousStates;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: fmi3Instance,
                _a1: *mut fmi3Float64,
                _a2: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetContinuousStateDerivatives", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::GetContinuousStateDerivatives = fmi3GetContinuousStateDerivatives;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                c: fmi3Instance,
                _a1: *mut fmi3Float64,
                _a2: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetEventIndicators", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::GetEventIndicators = fmi3GetEventIndicators;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                c: fmi3Instance,
                _a1: *mut fmi3Float64,
                _a2: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetContinuousStates", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::GetContinuousStates = fmi3GetContinuousStates;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: fmi3Instance,
                _a1: *mut fmi3Float64,
                _a2: usize,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetNominalsOfContinuousStates", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::GetNominalsOfContinuousStates = fmi3GetNominalsOfContinuousStates;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: fmi3Instance, _a1: *mut usize) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetNumberOfEventIndicators", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::GetNumberOfEventIndicators = fmi3GetNumberOfEventIndicators;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: fmi3Instance, _a1: *mut usize) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3GetNumberOfContinuousStates", y::Unsupported::ModelExchange) }
            }
            const _: $crate::abi3::GetNumberOfContinuousStates = fmi3GetNumberOfContinuousStates;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3EnterStepMode", y::Unsupported::EventMode) }
            }
            const _: $crate::abi3::EnterStepMode = fmi3EnterStepMode;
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
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: fmi3Instance,
                _a1: fmi3ValueReference,
                _a2: fmi3Float64,
            ) -> fmi3StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { y::unsupported::<M>(c, "fmi3ActivateModelPartition", y::Unsupported::ScheduledExecution) }
            }
            const _: $crate::abi3::ActivateModelPartition = fmi3ActivateModelPartition;
        }
    };
}
