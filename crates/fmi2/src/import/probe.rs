//! Deliberate misuse of an FMU's C ABI, for robustness tests: each function makes
//! calls a well-behaved importer never makes (NULL pointers, foreign states, a
//! wrong GUID, Model Exchange) and reports the raw status and what the FMU
//! logged. Keeping them here keeps every `unsafe` of the project in this crate.
//! Not for normal use.

use std::ffi::{CString, c_int};
use std::ptr;

use super::functions::RawStatus;
use super::logger::Env;
use super::{Fmu, FmuState, Instance};
use crate::types::*;

/// The result of `fmi2Instantiate` with overridden arguments.
#[derive(Clone, Debug)]
pub struct InstantiateOutcome {
    /// Whether a component was returned (it has been freed again).
    pub created: bool,
    /// What the FMU logged during the call.
    pub messages: Vec<String>,
}

/// Calls `fmi2Instantiate` with the given instance name (None = NULL), fmuType,
/// GUID (None = the FMU's own) and callbacks (false = a NULL callbacks pointer),
/// then frees any component it got.
pub fn instantiate(
    fmu: &Fmu,
    name: Option<&str>,
    fmu_type: c_int,
    guid: Option<&str>,
    callbacks: bool,
) -> InstantiateOutcome {
    let env = Env::new_raw(CString::new(name.unwrap_or("probe")).unwrap_or_default());
    // SAFETY: `env` is live until freed below; only shared references exist.
    let env_ref = unsafe { env.as_ref() };
    let guid_c = guid.map(|g| CString::new(g).unwrap_or_default());
    let guid_ptr = guid_c.as_ref().map_or(fmu.inner.guid_c.as_ptr(), |g| g.as_ptr());
    let name_ptr = if name.is_some() { env_ref.instance_name.as_ptr() } else { ptr::null() };
    let cb: *const fmi2CallbackFunctions = if callbacks { &env_ref.callbacks } else { ptr::null() };
    // SAFETY: every pointer is NULL (deliberately) or a live NUL-terminated string
    // or callbacks struct; the FMU under test must cope with the NULLs.
    let c = unsafe {
        (fmu.inner.functions.fmi2Instantiate)(
            name_ptr,
            fmu_type,
            guid_ptr,
            fmu.inner.resource_uri_c.as_ptr(),
            cb,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    let messages = env_ref.texts_since(0);
    if !c.is_null() {
        // SAFETY: `c` was just returned by fmi2Instantiate and is freed once.
        unsafe { (fmu.inner.functions.fmi2FreeInstance)(c) };
    }
    // SAFETY: the component (if any) is freed, so the FMU no longer uses `env`.
    unsafe { Env::free(env) };
    InstantiateOutcome { created: !c.is_null(), messages }
}

/// Calls every function that takes a component with a NULL component and
/// otherwise valid-looking arguments; returns each function's raw status
/// (`fmi2FreeInstance` returns nothing and is reported as 0).
pub fn null_component(fmu: &Fmu) -> Vec<(&'static str, RawStatus)> {
    let f = &fmu.inner.functions;
    let c: fmi2Component = ptr::null_mut();
    let vr = [0u32];
    let mut real = [0.0f64];
    let mut int = [0 as fmi2Integer];
    let mut s: fmi2String = ptr::null();
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    let mut byte = [0 as fmi2Byte; 4];
    let mut status: RawStatus = 0;
    let order = [1 as fmi2Integer];
    let cats: [fmi2String; 0] = [];
    // SAFETY: every pointer but the component is valid for the stated length; a
    // NULL component must be refused by the FMU before any use.
    unsafe {
        (f.fmi2FreeInstance)(c);
        vec![
            ("fmi2SetDebugLogging", (f.fmi2SetDebugLogging)(c, FMI2_TRUE, 0, cats.as_ptr())),
            ("fmi2SetupExperiment", (f.fmi2SetupExperiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 1.0)),
            ("fmi2EnterInitializationMode", (f.fmi2EnterInitializationMode)(c)),
            ("fmi2ExitInitializationMode", (f.fmi2ExitInitializationMode)(c)),
            ("fmi2Terminate", (f.fmi2Terminate)(c)),
            ("fmi2Reset", (f.fmi2Reset)(c)),
            ("fmi2GetReal", (f.fmi2GetReal)(c, vr.as_ptr(), 1, real.as_mut_ptr())),
            ("fmi2GetInteger", (f.fmi2GetInteger)(c, vr.as_ptr(), 1, int.as_mut_ptr())),
            ("fmi2GetBoolean", (f.fmi2GetBoolean)(c, vr.as_ptr(), 1, int.as_mut_ptr())),
            ("fmi2GetString", (f.fmi2GetString)(c, vr.as_ptr(), 1, &mut s)),
            ("fmi2SetReal", (f.fmi2SetReal)(c, vr.as_ptr(), 1, real.as_ptr())),
            ("fmi2SetInteger", (f.fmi2SetInteger)(c, vr.as_ptr(), 1, int.as_ptr())),
            ("fmi2SetBoolean", (f.fmi2SetBoolean)(c, vr.as_ptr(), 1, int.as_ptr())),
            ("fmi2SetString", (f.fmi2SetString)(c, vr.as_ptr(), 1, &s)),
            ("fmi2GetFMUstate", (f.fmi2GetFMUstate)(c, &mut state)),
            ("fmi2SetFMUstate", (f.fmi2SetFMUstate)(c, state)),
            ("fmi2FreeFMUstate", (f.fmi2FreeFMUstate)(c, &mut state)),
            ("fmi2SerializedFMUstateSize", (f.fmi2SerializedFMUstateSize)(c, state, &mut size)),
            ("fmi2SerializeFMUstate", (f.fmi2SerializeFMUstate)(c, state, byte.as_mut_ptr(), byte.len())),
            ("fmi2DeSerializeFMUstate", (f.fmi2DeSerializeFMUstate)(c, byte.as_ptr(), byte.len(), &mut state)),
            (
                "fmi2GetDirectionalDerivative",
                (f.fmi2GetDirectionalDerivative)(c, vr.as_ptr(), 1, vr.as_ptr(), 1, real.as_ptr(), real.as_mut_ptr()),
            ),
            (
                "fmi2SetRealInputDerivatives",
                (f.fmi2SetRealInputDerivatives)(c, vr.as_ptr(), 1, order.as_ptr(), real.as_ptr()),
            ),
            (
                "fmi2GetRealOutputDerivatives",
                (f.fmi2GetRealOutputDerivatives)(c, vr.as_ptr(), 1, order.as_ptr(), real.as_mut_ptr()),
            ),
            ("fmi2DoStep", (f.fmi2DoStep)(c, 0.0, 0.01, FMI2_TRUE)),
            ("fmi2CancelStep", (f.fmi2CancelStep)(c)),
            ("fmi2GetStatus", (f.fmi2GetStatus)(c, fmi2StatusKind::fmi2DoStepStatus as c_int, &mut status)),
            (
                "fmi2GetRealStatus",
                (f.fmi2GetRealStatus)(c, fmi2StatusKind::fmi2LastSuccessfulTime as c_int, real.as_mut_ptr()),
            ),
            (
                "fmi2GetIntegerStatus",
                (f.fmi2GetIntegerStatus)(c, fmi2StatusKind::fmi2DoStepStatus as c_int, int.as_mut_ptr()),
            ),
            (
                "fmi2GetBooleanStatus",
                (f.fmi2GetBooleanStatus)(c, fmi2StatusKind::fmi2Terminated as c_int, int.as_mut_ptr()),
            ),
            ("fmi2GetStringStatus", (f.fmi2GetStringStatus)(c, fmi2StatusKind::fmi2PendingStatus as c_int, &mut s)),
        ]
    }
}

/// Which array function [`null_arrays`] calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrayCall {
    /// fmi2GetReal.
    GetReal,
    /// fmi2SetReal.
    SetReal,
    /// fmi2GetInteger.
    GetInteger,
    /// fmi2SetInteger.
    SetInteger,
    /// fmi2GetBoolean.
    GetBoolean,
    /// fmi2SetBoolean.
    SetBoolean,
}

/// Calls an array get/set function announcing `n` values with a NULL value
/// reference array and/or a NULL value array (valid arrays of `n` elements
/// otherwise, all value references `vr`). Returns the raw status.
pub fn null_arrays(
    inst: &mut Instance,
    call: ArrayCall,
    n: usize,
    vr: u32,
    null_refs: bool,
    null_values: bool,
) -> RawStatus {
    let refs = vec![vr; n];
    let mut reals = vec![0.0f64; n];
    let mut ints = vec![0 as fmi2Integer; n];
    let r = if null_refs { ptr::null() } else { refs.as_ptr() };
    let f = inst.functions();
    let c = inst.component();
    let rp = if null_values { ptr::null_mut() } else { reals.as_mut_ptr() };
    let ip = if null_values { ptr::null_mut() } else { ints.as_mut_ptr() };
    // SAFETY: non-NULL arrays hold n elements; NULL ones must be refused by the
    // FMU when n > 0 (and never touched when n == 0). The component is live.
    unsafe {
        match call {
            ArrayCall::GetReal => (f.fmi2GetReal)(c, r, n, rp),
            ArrayCall::SetReal => (f.fmi2SetReal)(c, r, n, rp),
            ArrayCall::GetInteger => (f.fmi2GetInteger)(c, r, n, ip),
            ArrayCall::SetInteger => (f.fmi2SetInteger)(c, r, n, ip),
            ArrayCall::GetBoolean => (f.fmi2GetBoolean)(c, r, n, ip),
            ArrayCall::SetBoolean => (f.fmi2SetBoolean)(c, r, n, ip),
        }
    }
}

/// `fmi2SetFMUstate` on `inst` with a state made by another instance (of the same
/// or another FMU), bypassing the importer's ownership check.
pub fn set_foreign_state(inst: &mut Instance, state: &FmuState) -> RawStatus {
    // SAFETY: the component is live; the state pointer is live (its owner is) but
    // belongs to another instance, which the FMU must detect without using it.
    unsafe { (inst.functions().fmi2SetFMUstate)(inst.component(), state.as_ptr()) }
}

/// The FMU-state functions with NULL out-pointers or data: `fmi2GetFMUstate`
/// with a NULL state pointer, `fmi2FreeFMUstate` with NULL, a NULL size pointer
/// for `fmi2SerializedFMUstateSize` (of `state`), and `fmi2DeSerializeFMUstate`
/// with NULL data of 16 bytes. Returns the four raw statuses.
pub fn null_state_pointers(inst: &mut Instance, state: &FmuState) -> [RawStatus; 4] {
    let f = inst.functions();
    let c = inst.component();
    let mut out: fmi2FMUstate = ptr::null_mut();
    // SAFETY: the component and `state` are live; each NULL is deliberate and must
    // be refused by the FMU.
    unsafe {
        [
            (f.fmi2GetFMUstate)(c, ptr::null_mut()),
            (f.fmi2FreeFMUstate)(c, ptr::null_mut()),
            (f.fmi2SerializedFMUstateSize)(c, state.as_ptr(), ptr::null_mut()),
            (f.fmi2DeSerializeFMUstate)(c, ptr::null(), 16, &mut out),
        ]
    }
}
