//! Deliberate misuse of an FMU's C ABI, for robustness tests: each function makes
//! calls a well-behaved importer never makes (NULL pointers, foreign states, a
//! wrong GUID, Model Exchange) and reports the raw status and what the FMU
//! logged. For tests only.

use std::ffi::{CString, c_int};
use std::ptr;

use fmi2::import::functions::RawStatus;
use fmi2::import::{CallbackEnv, Fmu, FmuState, Instance};
use fmi2::types::*;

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
    instantiate_with(
        fmu,
        &InstantiateArgs {
            name,
            fmu_type,
            guid: guid.map_or(Guid::Own, Guid::Given),
            callbacks: if callbacks { Callbacks::Full } else { Callbacks::Null },
            ..InstantiateArgs::default()
        },
    )
}

/// The `fmuGUID` argument of [`instantiate_with`].
#[derive(Clone, Copy, Debug)]
pub enum Guid<'a> {
    /// The FMU's own GUID (from its modelDescription).
    Own,
    /// This string.
    Given(&'a str),
    /// A NULL pointer.
    Null,
}

/// The `functions` argument of [`instantiate_with`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Callbacks {
    /// The importer's logger and memory functions.
    Full,
    /// A NULL callbacks pointer.
    Null,
    /// A struct whose logger is NULL (memory functions set).
    NoLogger,
}

/// Arguments of [`instantiate_with`]; `Default` is a correct call.
#[derive(Clone, Copy, Debug)]
pub struct InstantiateArgs<'a> {
    /// `instanceName` (None = NULL).
    pub name: Option<&'a str>,
    /// `fmuType` (1 = Co-Simulation).
    pub fmu_type: c_int,
    /// `fmuGUID`.
    pub guid: Guid<'a>,
    /// `fmuResourceLocation` (None = the FMU's own; Some("") is passed as "").
    pub resources: Option<&'a str>,
    /// Whether `fmuResourceLocation` is NULL (overrides `resources`).
    pub null_resources: bool,
    /// `functions`.
    pub callbacks: Callbacks,
    /// `loggingOn`.
    pub logging_on: bool,
}

impl Default for InstantiateArgs<'_> {
    fn default() -> Self {
        InstantiateArgs {
            name: Some("probe"),
            fmu_type: 1,
            guid: Guid::Own,
            resources: None,
            null_resources: false,
            callbacks: Callbacks::Full,
            logging_on: false,
        }
    }
}

/// Calls `fmi2Instantiate` with the given arguments; if a component was
/// returned, checks that it works (`fmi2SetupExperiment`, `fmi2SetReal` of
/// nothing) and frees it.
pub fn instantiate_with(fmu: &Fmu, args: &InstantiateArgs) -> InstantiateOutcome {
    let env = CallbackEnv::new(args.name.unwrap_or("probe"));
    let mut callbacks = env.callbacks();
    if args.callbacks == Callbacks::NoLogger {
        callbacks.logger = None;
    }
    let guid_c = match args.guid {
        Guid::Given(g) => Some(CString::new(g).unwrap_or_default()),
        _ => None,
    };
    let own_guid = CString::new(fmu.model_description().guid.as_str()).unwrap_or_default();
    let guid_ptr = match args.guid {
        Guid::Own => own_guid.as_ptr(),
        Guid::Given(_) => guid_c.as_ref().map_or(ptr::null(), |g| g.as_ptr()),
        Guid::Null => ptr::null(),
    };
    let res_c = CString::new(args.resources.unwrap_or(fmu.resource_uri())).unwrap_or_default();
    let res_ptr = if args.null_resources { ptr::null() } else { res_c.as_ptr() };
    let name_ptr = if args.name.is_some() { env.instance_name().as_ptr() } else { ptr::null() };
    let cb: *const fmi2CallbackFunctions = if args.callbacks == Callbacks::Null { ptr::null() } else { &callbacks };
    // SAFETY: every pointer is NULL (deliberately) or a live NUL-terminated string
    // or callbacks struct; the FMU under test must cope with the NULLs. The
    // callbacks struct may be copied but is not needed after the call by a CS FMU
    // that does not use memory callbacks; it outlives the component anyway.
    let c = unsafe {
        (fmu.functions().fmi2Instantiate)(
            name_ptr,
            args.fmu_type,
            guid_ptr,
            res_ptr,
            cb,
            FMI2_FALSE,
            if args.logging_on { FMI2_TRUE } else { FMI2_FALSE },
        )
    };
    let mut messages = env.texts_since(0);
    if !c.is_null() {
        let f = fmu.functions();
        // SAFETY: `c` was just returned by fmi2Instantiate; the calls take plain
        // values and an empty array; it is freed once.
        unsafe {
            let s1 = (f.fmi2SetupExperiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0);
            let s2 = (f.fmi2SetReal)(c, ptr::null(), 0, ptr::null());
            if s1 != 0 || s2 != 0 {
                messages.push(format!("the new instance does not work: statuses {s1}, {s2}"));
            }
            (f.fmi2FreeInstance)(c);
        }
    }
    // The component (if any) is freed, so the FMU no longer uses `env`.
    drop(env);
    InstantiateOutcome { created: !c.is_null(), messages }
}

/// Calls every function that takes a component with a NULL component and
/// otherwise valid-looking arguments; returns each function's raw status
/// (`fmi2FreeInstance` returns nothing and is reported as 0).
pub fn null_component(fmu: &Fmu) -> Vec<(&'static str, RawStatus)> {
    // SAFETY: a NULL component is the case under test.
    unsafe { with_component(fmu, ptr::null_mut()) }
}

/// Calls every function of `fmu` that takes a component with the component of
/// `other`, an instance of another FMU (a different model type), and otherwise
/// valid-looking arguments; returns each function's raw status. `other` must
/// not change (the FMU must refuse it without using it); `fmi2FreeInstance`
/// must not free it.
pub fn foreign_component(fmu: &Fmu, other: &Instance) -> Vec<(&'static str, RawStatus)> {
    // SAFETY: `other`'s component is live for the whole call (borrowed); it
    // belongs to another library, which the FMU must detect.
    unsafe { with_component(fmu, other.component()) }
}

/// # Safety
/// `c` is NULL or a live component of some FMU.
unsafe fn with_component(fmu: &Fmu, c: fmi2Component) -> Vec<(&'static str, RawStatus)> {
    let f = fmu.functions();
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
    // NULL or foreign component must be refused by the FMU before any use.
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

/// A call with one deliberately NULL pointer argument, for [`null_pointer`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NullCall {
    /// fmi2SetDebugLogging with nCategories = 1 and a NULL categories array.
    DebugLoggingArray,
    /// fmi2SetDebugLogging with one category that is a NULL string.
    DebugLoggingEntry,
    /// fmi2GetString with n = 1 and NULL arrays.
    GetString,
    /// fmi2SetString with n = 1 and NULL arrays.
    SetString,
    /// fmi2SetString with n = 1, a valid reference array and a NULL string in the values.
    SetStringEntry,
    /// fmi2GetStatus with a NULL value pointer.
    GetStatus,
    /// fmi2GetRealStatus with a NULL value pointer.
    GetRealStatus,
    /// fmi2GetIntegerStatus with a NULL value pointer.
    GetIntegerStatus,
    /// fmi2GetBooleanStatus with a NULL value pointer.
    GetBooleanStatus,
    /// fmi2GetStringStatus with a NULL value pointer.
    GetStringStatus,
    /// fmi2GetFMUstate with a NULL state pointer.
    GetFmuState,
    /// fmi2FreeFMUstate with a NULL state pointer.
    FreeFmuState,
    /// fmi2SetFMUstate with a NULL state.
    SetFmuState,
    /// fmi2SerializedFMUstateSize with a NULL size pointer.
    StateSize,
    /// fmi2SerializedFMUstateSize of a NULL state.
    StateSizeOfNull,
    /// fmi2SerializeFMUstate into a NULL buffer announced as 1000 bytes.
    SerializeBuffer,
    /// fmi2DeSerializeFMUstate of NULL data announced as 16 bytes.
    DeserializeData,
    /// fmi2DeSerializeFMUstate with a NULL state out-pointer.
    DeserializeOut,
}

impl NullCall {
    /// Every case.
    pub const ALL: [NullCall; 18] = [
        NullCall::DebugLoggingArray,
        NullCall::DebugLoggingEntry,
        NullCall::GetString,
        NullCall::SetString,
        NullCall::SetStringEntry,
        NullCall::GetStatus,
        NullCall::GetRealStatus,
        NullCall::GetIntegerStatus,
        NullCall::GetBooleanStatus,
        NullCall::GetStringStatus,
        NullCall::GetFmuState,
        NullCall::FreeFmuState,
        NullCall::SetFmuState,
        NullCall::StateSize,
        NullCall::StateSizeOfNull,
        NullCall::SerializeBuffer,
        NullCall::DeserializeData,
        NullCall::DeserializeOut,
    ];
}

/// Makes one [`NullCall`] on `inst`; `state` is a live state of `inst` (used
/// where the call needs one besides the NULL pointer). Returns the raw status.
pub fn null_pointer(inst: &mut Instance, call: NullCall, state: &FmuState) -> RawStatus {
    let f = *inst.functions();
    let c = inst.component();
    let s = state.as_ptr();
    let vr = [0u32];
    let null_entry: [fmi2String; 1] = [ptr::null()];
    let blob = [0 as fmi2Byte; 16];
    let mut out: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    let kind = fmi2StatusKind::fmi2LastSuccessfulTime as c_int;
    // SAFETY: the component and `state` are live; every pointer is valid for
    // its stated length except the one deliberately NULL, which the FMU must
    // refuse without using.
    unsafe {
        match call {
            NullCall::DebugLoggingArray => (f.fmi2SetDebugLogging)(c, FMI2_TRUE, 1, ptr::null()),
            NullCall::DebugLoggingEntry => (f.fmi2SetDebugLogging)(c, FMI2_TRUE, 1, null_entry.as_ptr()),
            NullCall::GetString => (f.fmi2GetString)(c, ptr::null(), 1, ptr::null_mut()),
            NullCall::SetString => (f.fmi2SetString)(c, ptr::null(), 1, ptr::null()),
            NullCall::SetStringEntry => (f.fmi2SetString)(c, vr.as_ptr(), 1, null_entry.as_ptr()),
            NullCall::GetStatus => (f.fmi2GetStatus)(c, kind, ptr::null_mut()),
            NullCall::GetRealStatus => (f.fmi2GetRealStatus)(c, kind, ptr::null_mut()),
            NullCall::GetIntegerStatus => (f.fmi2GetIntegerStatus)(c, kind, ptr::null_mut()),
            NullCall::GetBooleanStatus => (f.fmi2GetBooleanStatus)(c, kind, ptr::null_mut()),
            NullCall::GetStringStatus => (f.fmi2GetStringStatus)(c, kind, ptr::null_mut()),
            NullCall::GetFmuState => (f.fmi2GetFMUstate)(c, ptr::null_mut()),
            NullCall::FreeFmuState => (f.fmi2FreeFMUstate)(c, ptr::null_mut()),
            NullCall::SetFmuState => (f.fmi2SetFMUstate)(c, ptr::null_mut()),
            NullCall::StateSize => (f.fmi2SerializedFMUstateSize)(c, s, ptr::null_mut()),
            NullCall::StateSizeOfNull => (f.fmi2SerializedFMUstateSize)(c, ptr::null_mut(), &mut size),
            NullCall::SerializeBuffer => (f.fmi2SerializeFMUstate)(c, s, ptr::null_mut(), 1000),
            NullCall::DeserializeData => (f.fmi2DeSerializeFMUstate)(c, ptr::null(), 16, &mut out),
            NullCall::DeserializeOut => (f.fmi2DeSerializeFMUstate)(c, blob.as_ptr(), blob.len(), ptr::null_mut()),
        }
    }
}

/// The FMU-state functions of `inst` given `state`, a live state of another
/// instance (of the same or another FMU): fmi2SetFMUstate, fmi2FreeFMUstate,
/// fmi2SerializedFMUstateSize, fmi2SerializeFMUstate and fmi2GetFMUstate
/// (asked to overwrite it). Returns the five raw statuses; the FMU must refuse
/// each without using the state, which stays valid for its owner.
pub fn foreign_state_calls(inst: &mut Instance, state: &FmuState) -> [RawStatus; 5] {
    let f = *inst.functions();
    let c = inst.component();
    let mut p = state.as_ptr();
    let mut size = 0usize;
    let mut buf = [0 as fmi2Byte; 4096];
    // SAFETY: the component is live and `state` is a live state of another
    // instance, which the FMU must detect without using it; `p` is a copy, so
    // the owner's handle is unaffected by what the FMU writes into it.
    unsafe {
        let set = (f.fmi2SetFMUstate)(c, p);
        let free = (f.fmi2FreeFMUstate)(c, &mut p);
        p = state.as_ptr();
        let size_status = (f.fmi2SerializedFMUstateSize)(c, p, &mut size);
        let ser = (f.fmi2SerializeFMUstate)(c, p, buf.as_mut_ptr(), buf.len());
        let mut q = state.as_ptr();
        let get = (f.fmi2GetFMUstate)(c, &mut q);
        // A refusing FMU leaves `q` alone; one that accepted would have replaced it
        // by a state of its own, freed with `inst`.
        [set, free, size_status, ser, get]
    }
}

/// `fmi2FreeFMUstate` then `fmi2SetFMUstate` with a state pointer of `inst`
/// that was already freed (use after free by the master): both must be
/// refused without dereferencing it. The state is consumed.
pub fn stale_state(inst: &mut Instance, state: FmuState) -> [RawStatus; 3] {
    let stale = state.as_ptr();
    let freed = inst.free_fmu_state(state).map_or(3, |_| 0);
    let f = *inst.functions();
    let c = inst.component();
    let mut p = stale;
    // SAFETY: the component is live; `stale` was freed by the FMU, which must
    // recognise it as no longer its own without dereferencing it.
    unsafe { [freed, (f.fmi2SetFMUstate)(c, stale), (f.fmi2FreeFMUstate)(c, &mut p)] }
}

/// What [`free_twice`] saw.
#[derive(Clone, Debug)]
pub struct FreeTwice {
    /// What the FMU logged during the second `fmi2FreeInstance`.
    pub messages: Vec<String>,
    /// Whether the instance made between the two frees (which a plain
    /// allocator would place at the freed address) still works afterwards.
    pub survivor_works: bool,
}

/// The double free of FMI 2.0 §2.1.5's undefined behaviour, as a master with a
/// stale pointer makes it: instantiate A, free A, instantiate B, free A again,
/// then use and free B. Only for FMUs whose `fmi2FreeInstance` recognises a
/// stale pointer without reading it (those of this project's export layer);
/// any other FMU may crash, which is what the battery's child processes are for.
pub fn free_twice(fmu: &Fmu) -> FreeTwice {
    let env = CallbackEnv::new("free-twice");
    let callbacks = env.callbacks();
    let guid = CString::new(fmu.model_description().guid.as_str()).unwrap_or_default();
    let resources = CString::new(fmu.resource_uri()).unwrap_or_default();
    let f = fmu.functions();
    // SAFETY: every pointer is a live NUL-terminated string or the callbacks
    // struct, which `env` keeps alive beyond both instances.
    let make = || unsafe {
        (f.fmi2Instantiate)(
            env.instance_name().as_ptr(),
            fmi2Type::fmi2CoSimulation as c_int,
            guid.as_ptr(),
            resources.as_ptr(),
            &callbacks,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    let a = make();
    if a.is_null() {
        return FreeTwice { messages: vec!["fmi2Instantiate failed".into()], survivor_works: false };
    }
    // SAFETY: `a` is live and freed once here.
    unsafe { (f.fmi2FreeInstance)(a) };
    let b = make();
    let mark = env.mark();
    // SAFETY: the deliberate misuse under test: `a` is stale; the FMU must
    // recognise it without reading its memory (see the function's contract).
    unsafe { (f.fmi2FreeInstance)(a) };
    let messages = env.texts_since(mark);
    let survivor_works = !b.is_null() && {
        // SAFETY: `b` is live (if the FMU did not free it in place of `a`, which
        // is what is checked); plain values; freed once.
        unsafe {
            let ok = (f.fmi2SetupExperiment)(b, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0) == 0
                && (f.fmi2EnterInitializationMode)(b) == 0
                && (f.fmi2ExitInitializationMode)(b) == 0
                && (f.fmi2DoStep)(b, 0.0, 0.01, FMI2_TRUE) == 0;
            (f.fmi2FreeInstance)(b);
            ok
        }
    };
    // Both instances are freed; `env` may go.
    drop(env);
    FreeTwice { messages, survivor_works }
}
