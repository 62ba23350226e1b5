//! [`export_fmu!`](crate::export_fmu): the 34 `extern "C"` symbols of an FMU,
//! each a one-line call into the generic layer and each checked by the
//! compiler against its type in [`crate::abi`].

/// Emits the 34 FMI 2.0 common and Co-Simulation functions for a [`Model`](crate::Model) type,
/// and through [`export_fmu3!`](crate::export_fmu3) the 75 of FMI 3.0: one
/// library serves both the FMI 2.0 and the FMI 3.0 archive.
/// Use it once in a cdylib whose library name is the model identifier:
///
/// ```ignore
/// fmi2::export_fmu!(fmu_interface::NomotoShipFmu);
/// ```
///
/// Every function is assigned to its type in [`crate::abi`]
/// (`const _: abi::DoStep = fmi2DoStep;`), so a signature that differs from
/// the one declaration of the standard's prototypes does not compile. On
/// Linux the library also registers [`release_quarantine`](crate::export::release_quarantine)
/// to run when it is unloaded (ELF `.fini_array`), so `dlclose` leaks nothing.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod __fmi2_exports {
            use super::*;
            use $crate::export as x;
            use $crate::types::*;
            type M = $model;

            /// Runs when the library is unloaded (or the process exits).
            #[cfg(target_os = "linux")]
            extern "C" fn fmi2_release_quarantine() {
                // No panic may unwind out of a destructor called by the loader.
                let _ = ::std::panic::catch_unwind(x::release_quarantine);
            }
            #[cfg(target_os = "linux")]
            #[used]
            #[unsafe(link_section = ".fini_array")]
            static FMI2_FINI: extern "C" fn() = fmi2_release_quarantine;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                x::get_types_platform()
            }
            const _: $crate::abi::GetTypesPlatform = fmi2GetTypesPlatform;
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                x::get_version()
            }
            const _: $crate::abi::GetVersion = fmi2GetVersion;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_debug_logging::<M>(c, on, n, cats) as fmi2StatusC }
            }
            const _: $crate::abi::SetDebugLogging = fmi2SetDebugLogging;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: fmi2TypeC,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::instantiate::<M>(name, kind, guid, resources, functions, visible, logging_on) }
            }
            const _: $crate::abi::Instantiate = fmi2Instantiate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::free_instance::<M>(c) }
            }
            const _: $crate::abi::FreeInstance = fmi2FreeInstance;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop) as fmi2StatusC }
            }
            const _: $crate::abi::SetupExperiment = fmi2SetupExperiment;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::enter_initialization_mode::<M>(c) as fmi2StatusC }
            }
            const _: $crate::abi::EnterInitializationMode = fmi2EnterInitializationMode;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::exit_initialization_mode::<M>(c) as fmi2StatusC }
            }
            const _: $crate::abi::ExitInitializationMode = fmi2ExitInitializationMode;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::terminate::<M>(c) as fmi2StatusC }
            }
            const _: $crate::abi::Terminate = fmi2Terminate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::reset::<M>(c) as fmi2StatusC }
            }
            const _: $crate::abi::Reset = fmi2Reset;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_real::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::GetReal = fmi2GetReal;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_integer::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::GetInteger = fmi2GetInteger;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_boolean::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::GetBoolean = fmi2GetBoolean;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_string::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::GetString = fmi2GetString;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_real::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::SetReal = fmi2SetReal;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_integer::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::SetInteger = fmi2SetInteger;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_boolean::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::SetBoolean = fmi2SetBoolean;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_string::<M>(c, vr, n, v) as fmi2StatusC }
            }
            const _: $crate::abi::SetString = fmi2SetString;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_fmu_state::<M>(c, s) as fmi2StatusC }
            }
            const _: $crate::abi::GetFMUstate = fmi2GetFMUstate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_fmu_state::<M>(c, s) as fmi2StatusC }
            }
            const _: $crate::abi::SetFMUstate = fmi2SetFMUstate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::free_fmu_state::<M>(c, s) as fmi2StatusC }
            }
            const _: $crate::abi::FreeFMUstate = fmi2FreeFMUstate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::serialized_fmu_state_size::<M>(c, s, size) as fmi2StatusC }
            }
            const _: $crate::abi::SerializedFMUstateSize = fmi2SerializedFMUstateSize;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                out: *mut fmi2Byte,
                size: usize,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::serialize_fmu_state::<M>(c, s, out, size) as fmi2StatusC }
            }
            const _: $crate::abi::SerializeFMUstate = fmi2SerializeFMUstate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                data: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::deserialize_fmu_state::<M>(c, data, size, s) as fmi2StatusC }
            }
            const _: $crate::abi::DeSerializeFMUstate = fmi2DeSerializeFMUstate;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknowns: *const fmi2ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi2ValueReference,
                _n_knowns: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_directional_derivative::<M>(c) as fmi2StatusC }
            }
            const _: $crate::abi::GetDirectionalDerivative = fmi2GetDirectionalDerivative;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_real_input_derivatives::<M>(c, n) as fmi2StatusC }
            }
            const _: $crate::abi::SetRealInputDerivatives = fmi2SetRealInputDerivatives;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_real_output_derivatives::<M>(c, n) as fmi2StatusC }
            }
            const _: $crate::abi::GetRealOutputDerivatives = fmi2GetRealOutputDerivatives;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::do_step::<M>(c, t, h, no_prior) as fmi2StatusC }
            }
            const _: $crate::abi::DoStep = fmi2DoStep;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::cancel_step::<M>(c) as fmi2StatusC }
            }
            const _: $crate::abi::CancelStep = fmi2CancelStep;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2StatusC,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetStatus", k, v, x::status::status) as fmi2StatusC }
            }
            const _: $crate::abi::GetStatus = fmi2GetStatus;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2Real,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetRealStatus", k, v, x::status::real) as fmi2StatusC }
            }
            const _: $crate::abi::GetRealStatus = fmi2GetRealStatus;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2Integer,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetIntegerStatus", k, v, x::status::integer) as fmi2StatusC }
            }
            const _: $crate::abi::GetIntegerStatus = fmi2GetIntegerStatus;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2Boolean,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetBooleanStatus", k, v, x::status::boolean) as fmi2StatusC }
            }
            const _: $crate::abi::GetBooleanStatus = fmi2GetBooleanStatus;
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2String,
            ) -> fmi2StatusC {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetStringStatus", k, v, x::status::string) as fmi2StatusC }
            }
            const _: $crate::abi::GetStringStatus = fmi2GetStringStatus;
        }
        $crate::export_fmu3!($model);
    };
}
