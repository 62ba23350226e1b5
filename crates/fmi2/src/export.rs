//! The export layer: every FMI 2.0 common and Co-Simulation function for any
//! [`Model`], with the standard's state machine (§4.2.4), checks of every pointer
//! and value, logging through the importer's callback, FMU state handling and no
//! unwinding across the C boundary. [`export_fmu!`](crate::export_fmu) emits the
//! `extern "C"` symbols that call into it.
//!
//! Policy: a refused call returns `fmi2Error`, logs a message naming the problem,
//! changes no value, and moves the instance to the error state, as the standard
//! prescribes; from there `fmi2Reset`, `fmi2SetFMUstate` or `fmi2FreeInstance`
//! continue. A panic (a bug) moves it to the fatal state.

use std::ffi::{CStr, CString, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};

use serde::{Deserialize, Serialize};

use crate::model::{BaseType, Causality, Initial, Kind, Model, Variability, Variable};
use crate::types::*;

/// Lifecycle states of an instance (FMI 2.0 §4.2.4). Steps are synchronous, so
/// `stepInProgress`, `stepFailed` and `stepCanceled` never occur.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Ready for fmi2DoStep (`stepComplete`).
    StepComplete,
    /// After fmi2Terminate.
    Terminated,
    /// After a call returned fmi2Error.
    Error,
    /// After a panic: only fmi2FreeInstance is allowed.
    Fatal,
}

impl Phase {
    fn bit(self) -> u8 {
        match self {
            Phase::Instantiated => INSTANTIATED,
            Phase::InitializationMode => INIT,
            Phase::StepComplete => STEP,
            Phase::Terminated => TERMINATED,
            Phase::Error => ERROR,
            Phase::Fatal => FATAL,
        }
    }
}

const INSTANTIATED: u8 = 1;
const INIT: u8 = 2;
const STEP: u8 = 4;
const TERMINATED: u8 = 8;
const ERROR: u8 = 16;
const FATAL: u8 = 32;
const ANY_BUT_FATAL: u8 = INSTANTIATED | INIT | STEP | TERMINATED | ERROR;
const READABLE: u8 = INIT | STEP | TERMINATED | ERROR;
const WRITABLE: u8 = INSTANTIATED | INIT | STEP;

/// The log categories every FMU declares, with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    ("logStatusWarning", "Messages of calls that return fmi2Warning"),
    ("logStatusDiscard", "Messages of calls that return fmi2Discard"),
    ("logStatusError", "Messages of calls that return fmi2Error (on by default)"),
    ("logStatusFatal", "Messages of calls that return fmi2Fatal (on by default)"),
    ("logCalls", "Every FMI call with its arguments (debug trace)"),
    ("logAll", "All of the above"),
];

#[derive(Clone, Copy)]
enum Category {
    Warning = 0,
    Discard = 1,
    Error = 2,
    Fatal = 3,
    Calls = 4,
}

const N_CATEGORIES: usize = LOG_CATEGORIES.len() - 1;

/// Tolerance for comparing a communication point with the instance time: masters
/// pass k·h or running sums, whose round-off is far below this.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// An exported FMU instance; `fmi2Component` points to one.
#[repr(C)]
pub struct Instance<M: Model> {
    /// First field, so a component of another model type is recognised.
    tag: u64,
    model: M,
    phase: Phase,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    name: CString,
    guid: String,
    logger: Option<fmi2CallbackLogger>,
    env: fmi2ComponentEnvironment,
    enabled: [bool; N_CATEGORIES],
    /// FMU states this instance handed out and has not freed: a pointer that is
    /// not in here is refused without being dereferenced.
    states: Vec<*mut Snapshot<M>>,
    index: VarIndex,
}

/// What an FMU state holds: everything that decides the future of the instance.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "")]
struct Snapshot<M: Model> {
    model: M,
    phase: Phase,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
}

const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    h
}

fn tag_of<M: Model>() -> u64 {
    const { fnv1a(M::INFO.model_identifier.as_bytes()) }
}

fn phase_names(mask: u8) -> String {
    let all = [
        (INSTANTIATED, "instantiated"),
        (INIT, "initialization mode"),
        (STEP, "step complete"),
        (TERMINATED, "terminated"),
        (ERROR, "error"),
    ];
    let names: Vec<&str> = all.iter().filter(|(b, _)| mask & b != 0).map(|(_, n)| *n).collect();
    if names.is_empty() {
        "none (this FMU never has an asynchronous step in progress)".into()
    } else {
        names.join(", ")
    }
}

fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::Instantiated => "instantiated",
        Phase::InitializationMode => "initialization mode",
        Phase::StepComplete => "step complete",
        Phase::Terminated => "terminated",
        Phase::Error => "error",
        Phase::Fatal => "fatal",
    }
}

impl<M: Model> Instance<M> {
    /// Logs `message()` if the category is on; the check is inlined so a
    /// disabled category costs a load and a branch on the hot path.
    #[inline(always)]
    fn log(&self, status: fmi2Status, category: Category, message: impl FnOnce() -> String) {
        if self.logger.is_some() && self.enabled[category as usize] {
            self.emit(status, category, message());
        }
    }

    #[cold]
    #[inline(never)]
    fn emit(&self, status: fmi2Status, category: Category, text: String) {
        let Some(logger) = self.logger else { return };
        let text = text.replace('\0', " ");
        let Ok(text) = CString::new(text) else { return };
        let cat = LOG_CATEGORIES[category as usize].0;
        let Ok(cat) = CString::new(cat) else { return };
        // SAFETY: the logger was supplied by the importer for this instance; every
        // argument is a valid NUL-terminated string that outlives the call, and the
        // format "%s" consumes exactly the one string argument passed.
        unsafe { logger(self.env, self.name.as_ptr(), status, cat.as_ptr(), c"%s".as_ptr(), text.as_ptr()) };
    }

    fn trace(&self, message: impl FnOnce() -> String) {
        self.log(fmi2Status::fmi2OK, Category::Calls, message);
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            phase: self.phase,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
        }
    }

    fn restore(&mut self, s: &Snapshot<M>) {
        self.model = s.model.clone();
        self.phase = s.phase;
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
    }

    fn owns(&self, state: fmi2FMUstate) -> bool {
        !state.is_null() && self.states.contains(&(state as *mut Snapshot<M>))
    }

    /// Stores `snap` in `*slot`, reusing the state already there if it is ours.
    fn store_state(&mut self, slot: *mut fmi2FMUstate, snap: Snapshot<M>) {
        // SAFETY: `slot` was checked to be non-NULL by the caller and points to the
        // master's fmi2FMUstate variable for the duration of the call.
        let current = unsafe { *slot };
        if self.owns(current) {
            // SAFETY: pointers in `states` come from Box::into_raw and are live.
            unsafe { *(current as *mut Snapshot<M>) = snap };
        } else {
            let p = Box::into_raw(Box::new(snap));
            self.states.push(p);
            // SAFETY: as above, `slot` is a valid pointer to write the new state to.
            unsafe { *slot = p as fmi2FMUstate };
        }
    }
}

type CallResult = Result<fmi2Status, String>;

/// Runs `body` on the instance behind `c` if the call is allowed in its current
/// phase, turning refusals into fmi2Error with a logged message and panics into
/// fmi2Fatal.
///
/// # Safety
/// `c` must be NULL or a component returned by this FMU's `fmi2Instantiate` and
/// not yet freed (the standard's precondition on every call).
unsafe fn call<M: Model>(
    c: fmi2Component,
    function: &'static str,
    allowed: u8,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::fmi2Error;
    }
    let inst = c as *mut Instance<M>;
    // SAFETY: by the precondition `c` points to a live Instance of some model of
    // ours; `tag` is its first field (repr(C)), so reading it is sound for all.
    if unsafe { (*inst).tag } != tag_of::<M>() {
        return fmi2Status::fmi2Error;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the tag matched, so this is a live Instance<M> used by one
        // thread at a time (the standard forbids concurrent calls on one instance).
        let this = unsafe { &mut *inst };
        if this.phase.bit() & allowed == 0 {
            let msg = format!(
                "{function} is not allowed in state '{}' (allowed in: {})",
                phase_name(this.phase),
                phase_names(allowed)
            );
            this.log(fmi2Status::fmi2Error, Category::Error, || msg);
            if this.phase != Phase::Fatal {
                this.phase = Phase::Error;
            }
            return fmi2Status::fmi2Error;
        }
        match body(this) {
            Ok(status) => status,
            Err(msg) => {
                this.log(fmi2Status::fmi2Error, Category::Error, || format!("{function}: {msg}"));
                this.phase = Phase::Error;
                fmi2Status::fmi2Error
            }
        }
    }));
    outcome.unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        // SAFETY: the borrow inside the closure ended with the unwind; the instance
        // memory itself is still live.
        let this = unsafe { &mut *inst };
        this.phase = Phase::Fatal;
        let _ = catch_unwind(AssertUnwindSafe(|| {
            this.log(fmi2Status::fmi2Fatal, Category::Fatal, || {
                format!("{function}: internal error (panic: {what}); the instance can only be freed")
            })
        }));
        fmi2Status::fmi2Fatal
    })
}

/// Turns a possibly-NULL C array into a slice; `n == 0` is always an empty slice.
///
/// # Safety
/// When non-NULL, `p` must point to `n` valid elements for the duration of the call.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL but {n} values were announced"));
    }
    // SAFETY: non-NULL and, by the caller's contract, valid for n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable counterpart of [`slice`].
///
/// # Safety
/// When non-NULL, `p` must point to `n` writable elements for the duration of the call.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL but {n} values were announced"));
    }
    // SAFETY: non-NULL and, by the caller's contract, valid and writable for n elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The three scalar types of the get/set functions, so one code path serves all.
trait Scalar: Copy {
    const BASE: BaseType;
    type Value: Copy + std::fmt::Display;
    fn to_value(self) -> Self::Value;
    fn from_value(v: Self::Value) -> Self;
    fn check<M: Model>(m: &M, var: &Variable, v: Self::Value) -> Result<(), String>;
    fn set<M: Model>(m: &mut M, vr: u32, v: Self::Value);
    fn get<M: Model>(m: &mut M, vr: u32) -> Self::Value;
    /// The value of the independent variable (only Real variables can be one).
    fn independent(t: f64) -> Self::Value;
}

impl Scalar for fmi2Real {
    const BASE: BaseType = BaseType::Real;
    type Value = f64;
    fn to_value(self) -> f64 {
        self
    }
    fn from_value(v: f64) -> Self {
        v
    }
    fn check<M: Model>(m: &M, var: &Variable, v: f64) -> Result<(), String> {
        if !v.is_finite() {
            return Err(format!("'{}' cannot be set to {v}: values must be finite", var.name));
        }
        if let Kind::Real { min, max, .. } = var.kind
            && (min.is_some_and(|lo| v < lo) || max.is_some_and(|hi| v > hi))
        {
            return Err(format!(
                "'{}' = {v} is outside its range [{}, {}]",
                var.name,
                min.map_or("-inf".into(), |x| x.to_string()),
                max.map_or("inf".into(), |x| x.to_string())
            ));
        }
        m.check_real(var.value_reference, v).map_err(|e| format!("'{}' = {v} refused: {e}", var.name))
    }
    fn set<M: Model>(m: &mut M, vr: u32, v: f64) {
        m.set_real(vr, v)
    }
    fn get<M: Model>(m: &mut M, vr: u32) -> f64 {
        m.get_real(vr)
    }
    fn independent(t: f64) -> f64 {
        t
    }
}

impl Scalar for fmi2Integer {
    const BASE: BaseType = BaseType::Integer;
    type Value = i32;
    fn to_value(self) -> i32 {
        self
    }
    fn from_value(v: i32) -> Self {
        v
    }
    fn check<M: Model>(m: &M, var: &Variable, v: i32) -> Result<(), String> {
        if let Kind::Integer { min, max, .. } = var.kind
            && (min.is_some_and(|lo| v < lo) || max.is_some_and(|hi| v > hi))
        {
            return Err(format!(
                "'{}' = {v} is outside its range [{}, {}]",
                var.name,
                min.unwrap_or(i32::MIN),
                max.unwrap_or(i32::MAX)
            ));
        }
        m.check_integer(var.value_reference, v).map_err(|e| format!("'{}' = {v} refused: {e}", var.name))
    }
    fn set<M: Model>(m: &mut M, vr: u32, v: i32) {
        m.set_integer(vr, v)
    }
    fn get<M: Model>(m: &mut M, vr: u32) -> i32 {
        m.get_integer(vr)
    }
    fn independent(_: f64) -> i32 {
        0
    }
}

/// fmi2Boolean is a C int; it is its own Scalar through this wrapper.
#[derive(Clone, Copy)]
#[repr(transparent)]
struct CBool(fmi2Boolean);

impl Scalar for CBool {
    const BASE: BaseType = BaseType::Boolean;
    type Value = bool;
    fn to_value(self) -> bool {
        self.0 != FMI2_FALSE
    }
    fn from_value(v: bool) -> Self {
        CBool(if v { FMI2_TRUE } else { FMI2_FALSE })
    }
    fn check<M: Model>(_: &M, _: &Variable, _: bool) -> Result<(), String> {
        Ok(())
    }
    fn set<M: Model>(m: &mut M, vr: u32, v: bool) {
        m.set_boolean(vr, v)
    }
    fn get<M: Model>(m: &mut M, vr: u32) -> bool {
        m.get_boolean(vr)
    }
    fn independent(_: f64) -> bool {
        false
    }
}

/// The variables of a model by base type and value reference, so that the hot
/// path finds a variable without scanning the table.
struct VarIndex {
    /// Per base type (Real, Integer, Boolean): table position + 1 by value
    /// reference (0 = none).
    by_vr: [Vec<u16>; 3],
    /// Per table position: the phases (bits) in which the variable may be set.
    settable_in: Vec<u8>,
}

/// Value references above this are looked up by scanning (none of ours are).
const INDEXED_VRS: u32 = 4096;

impl VarIndex {
    fn new(vars: &[Variable]) -> Self {
        let mut by_vr: [Vec<u16>; 3] = Default::default();
        for (i, v) in vars.iter().enumerate() {
            let slot = &mut by_vr[v.base_type() as usize];
            let vr = v.value_reference as usize;
            if v.value_reference < INDEXED_VRS && i < u16::MAX as usize {
                if slot.len() <= vr {
                    slot.resize(vr + 1, 0);
                }
                slot[vr] = i as u16 + 1;
            }
        }
        let phases = [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete];
        let settable_in = vars
            .iter()
            .map(|v| phases.iter().filter(|p| settable(v, **p).is_ok()).fold(0, |m, p| m | p.bit()))
            .collect();
        VarIndex { by_vr, settable_in }
    }

    /// Whether the variable with this value reference may be set in `phase`.
    #[inline]
    fn may_set(&self, base: BaseType, vr: u32, var: &'static Variable, phase: Phase) -> Result<(), String> {
        let pos = self.by_vr.get(base as usize).and_then(|t| t.get(vr as usize)).copied().unwrap_or(0);
        match self.settable_in.get((pos as usize).wrapping_sub(1)) {
            Some(mask) if mask & phase.bit() != 0 => Ok(()),
            _ => settable(var, phase),
        }
    }

    #[inline]
    fn get<M: Model>(&self, base: BaseType, vr: u32) -> Option<&'static Variable> {
        if base == BaseType::String {
            return None;
        }
        if vr >= INDEXED_VRS {
            return M::INFO.variable(base, vr);
        }
        match self.by_vr[base as usize].get(vr as usize) {
            Some(&i) if i > 0 => Some(&M::INFO.variables[i as usize - 1]),
            _ => None,
        }
    }
}

#[inline(always)]
fn lookup<M: Model>(index: &VarIndex, base: BaseType, vr: u32) -> Result<&'static Variable, String> {
    match index.get::<M>(base, vr) {
        Some(v) => Ok(v),
        None => Err(lookup_error::<M>(base, vr)),
    }
}

#[cold]
#[inline(never)]
fn lookup_error<M: Model>(base: BaseType, vr: u32) -> String {
    match M::INFO.any_variable(vr) {
        Some(other) => format!(
            "value reference {vr} is '{}' of type {}, not a {} variable",
            other.name,
            other.base_type().name(),
            base.name()
        ),
        None => format!("unknown {} value reference {vr}", base.name()),
    }
}

/// Whether `var` may be set in `phase` (FMI 2.0 §4.2.4 and the variable's
/// causality, variability and initial).
fn settable(var: &Variable, phase: Phase) -> Result<(), String> {
    let before_init = matches!(phase, Phase::Instantiated | Phase::InitializationMode);
    let ok = match var.causality {
        Causality::Independent => false,
        Causality::Input => true,
        Causality::Parameter => var.variability == Variability::Tunable || before_init,
        _ => before_init && matches!(var.effective_initial(), Some(Initial::Exact | Initial::Approx)),
    } && var.variability != Variability::Constant;
    if ok {
        return Ok(());
    }
    Err(match (var.causality, var.variability) {
        (Causality::Parameter, Variability::Fixed) => {
            format!("'{}' is a fixed parameter and cannot be set after initialization", var.name)
        }
        (Causality::Independent, _) => format!("'{}' is the independent variable and cannot be set", var.name),
        (c, _) => format!("'{}' ({c:?}) cannot be set in state '{}'", var.name, phase_name(phase)).to_lowercase(),
    })
}

unsafe fn get_values<M: Model, S: Scalar>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut S,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| format!("{function}(nvr={nvr})"));
        // SAFETY: the master passes arrays of nvr elements (or NULL, refused).
        let vrs = unsafe { slice(vr, nvr, "the value reference array")? };
        // SAFETY: as above, for the output array.
        let out = unsafe { slice_mut(value, nvr, "the value array")? };
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let var = lookup::<M>(&this.index, S::BASE, *r)?;
            *o = if var.causality == Causality::Independent {
                S::from_value(S::independent(this.time))
            } else {
                S::from_value(S::get(&mut this.model, *r))
            };
        }
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, READABLE, body) }
}

unsafe fn set_values<M: Model, S: Scalar>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const S,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        // SAFETY: the master passes arrays of nvr elements (or NULL, refused).
        let vrs = unsafe { slice(vr, nvr, "the value reference array")? };
        // SAFETY: as above, for the value array.
        let vals = unsafe { slice(value, nvr, "the value array")? };
        this.trace(|| {
            let pairs: Vec<String> = vrs.iter().zip(vals).map(|(r, v)| format!("{r}={}", v.to_value())).collect();
            format!("{function}({})", pairs.join(", "))
        });
        // Check everything before changing anything, so a refused call changes nothing.
        for (r, v) in vrs.iter().zip(vals) {
            let var = lookup::<M>(&this.index, S::BASE, *r)?;
            this.index.may_set(S::BASE, *r, var, this.phase)?;
            S::check(&this.model, var, v.to_value())?;
        }
        for (r, v) in vrs.iter().zip(vals) {
            S::set(&mut this.model, *r, v.to_value());
        }
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, WRITABLE, body) }
}

/// Parses a `resourceLocation` URI (`file:///p`, `file:/p`, `file://localhost/p`,
/// percent-escapes) into a path.
pub fn resource_path(uri: &str) -> Result<std::path::PathBuf, String> {
    let rest = uri.strip_prefix("file:").ok_or_else(|| format!("resource location '{uri}' is not a file: URI"))?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        let (host, p) = r.split_at(r.find('/').unwrap_or(r.len()));
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("resource location '{uri}' names a remote host '{host}'"));
        }
        p
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location '{uri}' is not an absolute path"));
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            let b = hex
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("resource location '{uri}' has a bad percent-escape"))?;
            out.push(b);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        Ok(std::path::PathBuf::from(std::ffi::OsString::from_vec(out)))
    }
    // Stopgap until the Windows-capable version: `file:///C:/dir` is `C:/dir`.
    #[cfg(not(unix))]
    {
        let s = String::from_utf8(out).map_err(|_| format!("resource location '{uri}' is not UTF-8"))?;
        let b = s.as_bytes();
        let drive = b.len() >= 3 && b[1].is_ascii_alphabetic() && b[2] == b':';
        Ok(std::path::PathBuf::from(if drive { &s[1..] } else { s.as_str() }))
    }
}

/// Reads a C string argument that must not be NULL.
///
/// # Safety
/// When non-NULL, `s` must point to a NUL-terminated string.
unsafe fn c_str<'a>(s: fmi2String, what: &str) -> Result<&'a str, String> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(s) }.to_str().map_err(|_| format!("{what} is not valid UTF-8"))
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> fmi2String {
    TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> fmi2String {
    VERSION.as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointer arguments must be NULL or valid for the duration of the call.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, and the standard requires it to point to the struct;
        // it is copied so the importer's struct need not outlive this call.
        let cb = unsafe { *functions };
        let mut enabled = [logging_on != FMI2_FALSE; N_CATEGORIES];
        enabled[Category::Error as usize] = true;
        enabled[Category::Fatal as usize] = true;
        // A provisional instance, so refusals below can be logged the usual way.
        // SAFETY: a non-NULL name is NUL-terminated by the caller's contract.
        let name_ok = unsafe { c_str(instance_name, "instanceName") };
        let inst = Instance::<M> {
            tag: tag_of::<M>(),
            model: M::instantiate(),
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            name: CString::new(name_ok.as_deref().unwrap_or("?")).unwrap_or_default(),
            guid: M::INFO.guid(),
            logger: cb.logger,
            env: cb.componentEnvironment,
            enabled,
            states: Vec::new(),
            index: VarIndex::new(M::INFO.variables),
        };
        let refuse = |inst: &Instance<M>, msg: String| {
            inst.log(fmi2Status::fmi2Error, Category::Error, || format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        if let Err(e) = name_ok {
            return refuse(&inst, e);
        }
        if fmu_type != fmi2Type::fmi2CoSimulation as c_int {
            let kind =
                if fmu_type == fmi2Type::fmi2ModelExchange as c_int { "Model Exchange" } else { "an unknown type" };
            return refuse(
                &inst,
                format!(
                    "{kind} (fmuType = {fmu_type}) was requested, but {} is a Co-Simulation FMU only",
                    M::INFO.model_identifier
                ),
            );
        }
        // SAFETY: a non-NULL GUID is NUL-terminated by the caller's contract.
        match unsafe { c_str(fmu_guid, "fmuGUID") } {
            Err(e) => return refuse(&inst, e),
            Ok(g) if g != inst.guid => {
                let msg = format!(
                    "fmuGUID '{g}' does not match this binary's GUID '{}': the modelDescription.xml belongs to another build",
                    inst.guid
                );
                return refuse(&inst, msg);
            }
            Ok(_) => {}
        }
        if !resource_location.is_null() {
            // SAFETY: non-NULL and NUL-terminated by the caller's contract.
            let uri = unsafe { c_str(resource_location, "fmuResourceLocation") };
            match uri.and_then(resource_path) {
                Ok(p) => inst.trace(|| format!("resources at {}", p.display())),
                Err(e) => inst.log(fmi2Status::fmi2Warning, Category::Warning, || {
                    format!("fmi2Instantiate: {e}; this FMU needs no resources, continuing")
                }),
            }
        }
        inst.trace(|| format!("fmi2Instantiate: {} instantiated", M::INFO.model_identifier));
        Box::into_raw(Box::new(inst)) as fmi2Component
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` must be NULL or a live component of this FMU; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let inst = c as *mut Instance<M>;
    // SAFETY: `c` is a live instance of one of our models (tag is the first field).
    if unsafe { (*inst).tag } != tag_of::<M>() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the tag matched; ownership returns to Rust and the memory is freed once.
        let mut this = unsafe { Box::from_raw(inst) };
        this.trace(|| "fmi2FreeInstance".into());
        this.tag = 0;
        for s in this.states.drain(..) {
            // SAFETY: every pointer in `states` came from Box::into_raw and is freed once.
            drop(unsafe { Box::from_raw(s) });
        }
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// See [`call`]; `categories` must hold `n` strings when non-NULL.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        let on = logging_on != FMI2_FALSE;
        // SAFETY: the master passes n category strings.
        let cats = unsafe { slice(categories, n, "the categories array")? };
        let mut next = this.enabled;
        if cats.is_empty() {
            next = [on; N_CATEGORIES];
        }
        for &p in cats {
            // SAFETY: each entry is a NUL-terminated string by contract.
            let name = unsafe { c_str(p, "a category")? };
            match LOG_CATEGORIES.iter().position(|(n, _)| *n == name) {
                Some(i) if i == N_CATEGORIES => next = [on; N_CATEGORIES],
                Some(i) => next[i] = on,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(format!("unknown log category '{name}' (known: {})", known.join(", ")));
                }
            }
        }
        this.enabled = next;
        this.trace(|| format!("fmi2SetDebugLogging(loggingOn={on}, {n} categories)"));
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SetDebugLogging", ANY_BUT_FATAL, body) }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// See [`call`].
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| format!("fmi2SetupExperiment(startTime={start_time}, stopTime={stop_time})"));
        if !start_time.is_finite() {
            return Err(format!("startTime {start_time} is not finite"));
        }
        let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
        if let Some(s) = stop
            && (!s.is_finite() || s < start_time)
        {
            return Err(format!("stopTime {s} is not a finite time after startTime {start_time}"));
        }
        this.start_time = start_time;
        this.stop_time = stop;
        this.time = start_time;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SetupExperiment", INSTANTIATED, body) }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// See [`call`].
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2EnterInitializationMode".into());
        this.time = this.start_time;
        this.phase = Phase::InitializationMode;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2EnterInitializationMode", INSTANTIATED, body) }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// See [`call`].
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2ExitInitializationMode".into());
        this.model.exit_initialization(this.start_time)?;
        this.phase = Phase::StepComplete;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2ExitInitializationMode", INIT, body) }
}

/// `fmi2Terminate`.
///
/// # Safety
/// See [`call`].
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2Terminate".into());
        this.phase = Phase::Terminated;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2Terminate", STEP, body) }
}

/// `fmi2Reset`.
///
/// # Safety
/// See [`call`].
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2Reset".into());
        this.model = M::instantiate();
        this.phase = Phase::Instantiated;
        this.time = 0.0;
        this.start_time = 0.0;
        this.stop_time = None;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2Reset", ANY_BUT_FATAL, body) }
}

/// `fmi2GetReal`.
///
/// # Safety
/// See [`call`]; arrays must hold `nvr` elements when non-NULL.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_values::<M, fmi2Real>(c, "fmi2GetReal", vr, nvr, value) }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// See [`get_real`].
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_values::<M, fmi2Integer>(c, "fmi2GetInteger", vr, nvr, value) }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// See [`get_real`].
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract; CBool is repr(transparent) over fmi2Boolean.
    unsafe { get_values::<M, CBool>(c, "fmi2GetBoolean", vr, nvr, value as *mut CBool) }
}

/// `fmi2GetString`: these models have no String variables.
///
/// # Safety
/// See [`get_real`].
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        // SAFETY: arrays of nvr elements by contract.
        let vrs = unsafe { slice(vr, nvr, "the value reference array")? };
        // SAFETY: as above.
        unsafe { slice_mut(value, nvr, "the value array")? };
        match vrs.first() {
            Some(r) => Err(lookup::<M>(&this.index, BaseType::String, *r).err().unwrap_or_default()),
            None => Ok(fmi2Status::fmi2OK),
        }
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2GetString", READABLE, body) }
}

/// `fmi2SetReal`.
///
/// # Safety
/// See [`get_real`].
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_values::<M, fmi2Real>(c, "fmi2SetReal", vr, nvr, value) }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// See [`get_real`].
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_values::<M, fmi2Integer>(c, "fmi2SetInteger", vr, nvr, value) }
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// See [`get_real`].
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract; CBool is repr(transparent) over fmi2Boolean.
    unsafe { set_values::<M, CBool>(c, "fmi2SetBoolean", vr, nvr, value as *const CBool) }
}

/// `fmi2SetString`: these models have no String variables.
///
/// # Safety
/// See [`get_real`].
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        // SAFETY: arrays of nvr elements by contract.
        let vrs = unsafe { slice(vr, nvr, "the value reference array")? };
        // SAFETY: as above.
        unsafe { slice(value, nvr, "the value array")? };
        match vrs.first() {
            Some(r) => Err(lookup::<M>(&this.index, BaseType::String, *r).err().unwrap_or_default()),
            None => Ok(fmi2Status::fmi2OK),
        }
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SetString", WRITABLE, body) }
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// See [`call`]; `state` must be NULL or point to an fmi2FMUstate variable.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2GetFMUstate".into());
        if state.is_null() {
            return Err("the FMUstate pointer is NULL".into());
        }
        let snap = this.snapshot();
        this.store_state(state, snap);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2GetFMUstate", ANY_BUT_FATAL, body) }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// See [`call`].
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2SetFMUstate".into());
        if !this.owns(state) {
            return Err("the FMU state was not created by this instance (or was freed)".into());
        }
        // SAFETY: `owns` confirmed a live pointer from Box::into_raw.
        let snap = unsafe { &*(state as *const Snapshot<M>) }.clone();
        this.restore(&snap);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SetFMUstate", ANY_BUT_FATAL, body) }
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// See [`call`]; `state` must be NULL or point to an fmi2FMUstate variable.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| "fmi2FreeFMUstate".into());
        if state.is_null() {
            return Err("the FMUstate pointer is NULL".into());
        }
        // SAFETY: non-NULL pointer to the master's variable.
        let s = unsafe { *state };
        if s.is_null() {
            return Ok(fmi2Status::fmi2OK);
        }
        if !this.owns(s) {
            return Err("the FMU state was not created by this instance (or was freed already)".into());
        }
        this.states.retain(|p| *p != s as *mut Snapshot<M>);
        // SAFETY: owned pointer from Box::into_raw, removed from the registry, freed once.
        drop(unsafe { Box::from_raw(s as *mut Snapshot<M>) });
        // SAFETY: non-NULL pointer to the master's variable.
        unsafe { *state = std::ptr::null_mut() };
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2FreeFMUstate", ANY_BUT_FATAL, body) }
}

const MAGIC: &[u8; 8] = b"HLMSFMU2";
const FORMAT_VERSION: u16 = 1;

fn serialize_state<M: Model>(guid: &str, snap: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let payload = postcard::to_stdvec(snap).map_err(|e| format!("cannot serialize the state: {e}"))?;
    Ok(frame(guid, &payload))
}

/// The serialized format: magic, format version, GUID length and GUID, payload
/// length and payload (postcard), CRC-32 of all that precedes it.
fn frame(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 24);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

fn deserialize_state<M: Model>(guid: &str, bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let take = |at: usize, n: usize| -> Result<&[u8], String> {
        bytes.get(at..at + n).ok_or_else(|| format!("the serialized state is truncated ({} bytes)", bytes.len()))
    };
    if take(0, 8)? != MAGIC {
        return Err("the data is not a serialized state of this FMU family (bad magic)".into());
    }
    let version = u16::from_le_bytes(take(8, 2)?.try_into().unwrap_or_default());
    if version != FORMAT_VERSION {
        return Err(format!("serialized state format {version} is not supported (this FMU reads {FORMAT_VERSION})"));
    }
    let glen = u16::from_le_bytes(take(10, 2)?.try_into().unwrap_or_default()) as usize;
    let their_guid = String::from_utf8_lossy(take(12, glen)?).into_owned();
    let plen = u32::from_le_bytes(take(12 + glen, 4)?.try_into().unwrap_or_default()) as usize;
    let body_end = 16 + glen + plen;
    let crc = u32::from_le_bytes(take(body_end, 4)?.try_into().unwrap_or_default());
    if bytes.len() != body_end + 4 {
        return Err(format!("the serialized state has {} bytes, its header announces {}", bytes.len(), body_end + 4));
    }
    if crc32fast::hash(&bytes[..body_end]) != crc {
        return Err("the serialized state is corrupt (checksum mismatch)".into());
    }
    if their_guid != guid {
        return Err(format!("the serialized state belongs to FMU {their_guid}, not to this one ({guid})"));
    }
    let (snap, rest): (Snapshot<M>, _) = postcard::take_from_bytes(&bytes[16 + glen..body_end])
        .map_err(|e| format!("the serialized state cannot be decoded: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("the serialized state cannot be decoded: {} bytes follow its end", rest.len()));
    }
    if !(snap.time.is_finite() && snap.start_time.is_finite() && snap.stop_time.is_none_or(f64::is_finite)) {
        return Err("the serialized state holds a non-finite time".into());
    }
    if snap.phase == Phase::Fatal {
        return Err("the serialized state is of a fatally failed instance".into());
    }
    // Every state an instance can reach holds parameters and inputs that passed
    // the checks of fmi2Set*, so a blob is held to those; only after
    // initialization (fmi2ExitInitializationMode checks the parameters
    // together) must the whole model be valid. An error state may come from
    // either side of initialization.
    let invalid = |e: String| format!("the serialized state is invalid: {e}");
    settable_values(&snap.model).map_err(invalid)?;
    if matches!(snap.phase, Phase::StepComplete | Phase::Terminated) {
        snap.model.validate_state().map_err(invalid)?;
    }
    Ok(snap)
}

/// Checks every parameter and input of `model` as fmi2Set* would check it.
fn settable_values<M: Model>(model: &M) -> Result<(), String> {
    let mut m = model.clone();
    for var in M::INFO.variables {
        if !matches!(var.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let vr = var.value_reference;
        match var.base_type() {
            BaseType::Real => {
                let v = m.get_real(vr);
                fmi2Real::check(&m, var, v)?
            }
            BaseType::Integer => {
                let v = m.get_integer(vr);
                fmi2Integer::check(&m, var, v)?
            }
            BaseType::Boolean | BaseType::String => {}
        }
    }
    Ok(())
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See [`call`]; `size` must be NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if size.is_null() {
            return Err("the size pointer is NULL".into());
        }
        if !this.owns(state) {
            return Err("the FMU state was not created by this instance (or was freed)".into());
        }
        // SAFETY: `owns` confirmed a live pointer from Box::into_raw.
        let bytes = serialize_state(&this.guid, unsafe { &*(state as *const Snapshot<M>) })?;
        // SAFETY: non-NULL, writable by contract.
        unsafe { *size = bytes.len() };
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SerializedFMUstateSize", ANY_BUT_FATAL, body) }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// See [`call`]; `out` must hold `size` writable bytes when non-NULL.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if !this.owns(state) {
            return Err("the FMU state was not created by this instance (or was freed)".into());
        }
        // SAFETY: `owns` confirmed a live pointer from Box::into_raw.
        let bytes = serialize_state(&this.guid, unsafe { &*(state as *const Snapshot<M>) })?;
        if size < bytes.len() {
            return Err(format!("the buffer has {size} bytes, the state needs {}", bytes.len()));
        }
        // SAFETY: `size` writable bytes by contract (NULL refused by `slice_mut`).
        let dst = unsafe { slice_mut(out as *mut u8, size, "the serializedState buffer")? };
        dst[..bytes.len()].copy_from_slice(&bytes);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SerializeFMUstate", ANY_BUT_FATAL, body) }
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// See [`call`]; `data` must hold `size` bytes when non-NULL and `state` must be
/// NULL or point to an fmi2FMUstate variable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    data: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if state.is_null() {
            return Err("the FMUstate pointer is NULL".into());
        }
        // SAFETY: `size` readable bytes by contract (NULL refused by `slice`).
        let bytes = unsafe { slice(data as *const u8, size, "the serializedState buffer")? };
        let snap = deserialize_state::<M>(&this.guid, bytes)?;
        this.store_state(state, snap);
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2DeSerializeFMUstate", ANY_BUT_FATAL, body) }
}

/// `fmi2GetDirectionalDerivative`: not provided (providesDirectionalDerivative = false).
///
/// # Safety
/// See [`call`].
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        Err("directional derivatives are not provided (providesDirectionalDerivative = false)".into())
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2GetDirectionalDerivative", READABLE, body) }
}

/// `fmi2SetRealInputDerivatives`: inputs are held constant (canInterpolateInputs = false).
///
/// # Safety
/// See [`call`].
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component, nvr: usize) -> fmi2Status {
    let body = |_: &mut Instance<M>| match nvr {
        0 => Ok(fmi2Status::fmi2OK),
        _ => Err("input derivatives are not supported (canInterpolateInputs = false)".into()),
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2SetRealInputDerivatives", WRITABLE, body) }
}

/// `fmi2GetRealOutputDerivatives`: none (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// See [`call`].
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component, nvr: usize) -> fmi2Status {
    let body = |_: &mut Instance<M>| match nvr {
        0 => Ok(fmi2Status::fmi2OK),
        _ => Err("output derivatives are not provided (maxOutputDerivativeOrder = 0)".into()),
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2GetRealOutputDerivatives", STEP | TERMINATED | ERROR, body) }
}

/// `fmi2DoStep`.
///
/// # Safety
/// See [`call`].
pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        this.trace(|| format!("fmi2DoStep(currentCommunicationPoint={t}, communicationStepSize={h})"));
        if !t.is_finite() {
            return Err(format!("currentCommunicationPoint {t} is not finite"));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communicationStepSize {h} must be finite and > 0"));
        }
        if (t - this.time).abs() > time_tolerance(this.time) {
            return Err(format!(
                "currentCommunicationPoint {t} is not the instance time {} (difference {:e} s)",
                this.time,
                t - this.time
            ));
        }
        if !(t + h).is_finite() {
            return Err(format!("the step to {t} + {h} leaves the range of time"));
        }
        this.model.check_step(h)?;
        this.model.do_step(t, h)?;
        this.time = t + h;
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, "fmi2DoStep", STEP, body) }
}

/// `fmi2CancelStep`: steps are synchronous, so there is never one to cancel.
///
/// # Safety
/// See [`call`].
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { call::<M>(c, "fmi2CancelStep", 0, |_| Ok(fmi2Status::fmi2OK)) }
}

/// The fmi2Get*Status functions: only `fmi2LastSuccessfulTime` (Real) and
/// `fmi2Terminated` (Boolean) have an answer; other kinds return fmi2Discard.
///
/// # Safety
/// See [`call`]; `write` is called only with a checked non-NULL `value`.
pub unsafe fn get_status<M: Model, T>(
    c: fmi2Component,
    function: &'static str,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(c_int, f64) -> Option<T>,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        if value.is_null() {
            return Err("the value pointer is NULL".into());
        }
        match answer(kind, this.time) {
            Some(v) => {
                // SAFETY: non-NULL and writable by contract.
                unsafe { *value = v };
                Ok(fmi2Status::fmi2OK)
            }
            None => {
                this.log(fmi2Status::fmi2Discard, Category::Discard, || {
                    format!("{function}: status kind {kind} is not available (steps are synchronous)")
                });
                Ok(fmi2Status::fmi2Discard)
            }
        }
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, STEP | TERMINATED, body) }
}

/// Answers of the status functions, shared by the macro.
pub mod status {
    use super::*;
    /// fmi2GetStatus: nothing is ever pending.
    pub fn status(_: c_int, _: f64) -> Option<fmi2Status> {
        None
    }
    /// fmi2GetRealStatus: the last successful time is the instance time.
    pub fn real(kind: c_int, t: f64) -> Option<fmi2Real> {
        (kind == fmi2StatusKind::fmi2LastSuccessfulTime as c_int).then_some(t)
    }
    /// fmi2GetIntegerStatus: no integer status exists.
    pub fn integer(_: c_int, _: f64) -> Option<fmi2Integer> {
        None
    }
    /// fmi2GetBooleanStatus: the slave never asks to terminate.
    pub fn boolean(kind: c_int, _: f64) -> Option<fmi2Boolean> {
        (kind == fmi2StatusKind::fmi2Terminated as c_int).then_some(FMI2_FALSE)
    }
    /// fmi2GetStringStatus: nothing is ever pending.
    pub fn string(_: c_int, _: f64) -> Option<fmi2String> {
        None
    }
}

/// What the fuzzing harness ([`crate::fuzzing`]) compares around a call.
#[cfg(feature = "fuzzing")]
pub(crate) struct Peek {
    /// The lifecycle state.
    pub(crate) phase: Phase,
    /// The instance time.
    pub(crate) time: f64,
    /// Whether a refusal is logged (a logger is set and logStatusError is on).
    pub(crate) logs_errors: bool,
    /// Everything but the phase that a refused call must leave alone: the
    /// model, times, log categories and the number of FMU states handed out.
    pub(crate) state: Vec<u8>,
}

/// Looks inside a live instance for the fuzzing harness.
///
/// # Safety
/// `c` must be a live component made by `instantiate::<M>`.
#[cfg(feature = "fuzzing")]
pub(crate) unsafe fn peek<M: Model>(c: fmi2Component) -> Peek {
    // SAFETY: per the contract `c` is a live Instance<M>, only read here.
    let this = unsafe { &*(c as *const Instance<M>) };
    let mut snap = this.snapshot();
    snap.phase = Phase::Instantiated;
    let mut state = postcard::to_stdvec(&snap).unwrap_or_default();
    state.extend(this.enabled.iter().map(|&on| on as u8));
    state.extend_from_slice(&this.states.len().to_le_bytes());
    Peek {
        phase: this.phase,
        time: this.time,
        logs_errors: this.logger.is_some() && this.enabled[Category::Error as usize],
        state,
    }
}

/// Frames `payload` as a serialized state of the FMU with this GUID, with a
/// correct header and checksum, so fuzzed payloads reach the decoder.
#[cfg(feature = "fuzzing")]
pub(crate) fn frame_state(guid: &str, payload: &[u8]) -> Vec<u8> {
    frame(guid, payload)
}

/// Why `fmi2DeSerializeFMUstate` refuses `bytes` (for the harness's messages,
/// since a fuzzed instance may have logStatusError switched off).
#[cfg(feature = "fuzzing")]
pub(crate) fn state_problem<M: Model>(bytes: &[u8]) -> Option<String> {
    deserialize_state::<M>(&M::INFO.guid(), bytes).err()
}

/// The payload of a well-framed serialized state (no checks beyond the lengths).
#[cfg(feature = "fuzzing")]
pub(crate) fn state_payload(bytes: &[u8]) -> Option<&[u8]> {
    let glen = u16::from_le_bytes(bytes.get(10..12)?.try_into().ok()?) as usize;
    bytes.get(16 + glen..bytes.len().checked_sub(4)?)
}

/// Emits the 34 FMI 2.0 common and Co-Simulation functions for a [`Model`] type.
/// Use it once in a cdylib whose library name is the model identifier:
///
/// ```ignore
/// fmi2::export_fmu!(fmu_interface::NomotoShipFmu);
/// ```
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod __fmi2_exports {
            use super::*;
            use ::std::ffi::c_int;
            use $crate::export as x;
            use $crate::types::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                x::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                x::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_debug_logging::<M>(c, on, n, cats) }
            }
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
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                out: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::serialize_fmu_state::<M>(c, s, out, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                data: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::deserialize_fmu_state::<M>(c, data, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknowns: *const fmi2ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi2ValueReference,
                _n_knowns: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_directional_derivative::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::set_real_input_derivatives::<M>(c, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_real_output_derivatives::<M>(c, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::do_step::<M>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetStatus", k, v, x::status::status) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetRealStatus", k, v, x::status::real) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetIntegerStatus", k, v, x::status::integer) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetBooleanStatus", k, v, x::status::boolean) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKindC,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer upholds the FMI calling contract; the layer checks pointers.
                unsafe { x::get_status::<M, _>(c, "fmi2GetStringStatus", k, v, x::status::string) }
            }
        }
    };
}
