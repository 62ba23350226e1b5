//! The typed get/set functions (`fmi2GetReal` … `fmi2SetString`): one generic
//! code path for the three scalar types through [`Scalar`], with every check
//! of a value (finite, within the declared range, the model's own domain) done
//! for the whole call before anything is stored, so a refused call changes
//! nothing.

use super::args::{slice, slice_mut};
use super::index::{Slot, lookup, settable};
use super::instance::{CallResult, Instance, call, call_gated};
use super::phase::{Phase, READABLE, WRITABLE};
use crate::model::{BaseType, Causality, Kind, Model, Variable};
use crate::types::*;

/// The three scalar types of the get/set functions, so one code path serves all.
pub(crate) trait Scalar: Copy {
    const BASE: BaseType;
    type Value: Copy + std::fmt::Display;
    fn to_value(self) -> Self::Value;
    fn from_value(v: Self::Value) -> Self;
    fn check<M: Model>(m: &M, var: &Variable, v: Self::Value) -> Result<(), String>;
    /// `check` with a shortcut: a value the fast path would store (see
    /// [`Slot::lo`]) passes at once; any other takes `check`.
    #[inline(always)]
    fn check_slot<M: Model>(m: &M, slot: &Slot, v: Self::Value) -> Result<(), String> {
        if Self::in_range(slot, v) {
            return Ok(());
        }
        match slot.var {
            Some(var) => Self::check(m, var, v),
            None => Err("no such variable".into()),
        }
    }
    /// Whether a set while stepping stores `v` at once: in the slot's fast
    /// range (see [`Slot::lo`]; for Real, finite too).
    fn in_range(slot: &Slot, v: Self::Value) -> bool;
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
        var.check_range(v)?;
        m.check_real(var.value_reference, v).map_err(|e| format!("'{}' = {v} refused: {e}", var.name))
    }
    #[inline(always)]
    fn in_range(slot: &Slot, v: f64) -> bool {
        slot.lo <= v && v <= slot.hi
    }
    #[inline(always)]
    fn set<M: Model>(m: &mut M, vr: u32, v: f64) {
        m.set_real(vr, v)
    }
    #[inline(always)]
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
    #[inline(always)]
    fn in_range(slot: &Slot, v: i32) -> bool {
        slot.lo <= v as f64 && v as f64 <= slot.hi
    }
    #[inline(always)]
    fn set<M: Model>(m: &mut M, vr: u32, v: i32) {
        m.set_integer(vr, v)
    }
    #[inline(always)]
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
    #[inline(always)]
    fn in_range(slot: &Slot, _: bool) -> bool {
        slot.lo <= slot.hi
    }
    #[inline(always)]
    fn set<M: Model>(m: &mut M, vr: u32, v: bool) {
        m.set_boolean(vr, v)
    }
    #[inline(always)]
    fn get<M: Model>(m: &mut M, vr: u32) -> bool {
        m.get_boolean(vr)
    }
    fn independent(_: f64) -> bool {
        false
    }
}

/// fmi3Boolean is a C bool (one byte); a byte other than 0 is true.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub(crate) struct CBool3(pub(crate) u8);

impl Scalar for CBool3 {
    const BASE: BaseType = BaseType::Boolean;
    type Value = bool;
    fn to_value(self) -> bool {
        self.0 != 0
    }
    fn from_value(v: bool) -> Self {
        CBool3(v as u8)
    }
    fn check<M: Model>(_: &M, _: &Variable, _: bool) -> Result<(), String> {
        Ok(())
    }
    #[inline(always)]
    fn in_range(slot: &Slot, _: bool) -> bool {
        slot.lo <= slot.hi
    }
    #[inline(always)]
    fn set<M: Model>(m: &mut M, vr: u32, v: bool) {
        m.set_boolean(vr, v)
    }
    #[inline(always)]
    fn get<M: Model>(m: &mut M, vr: u32) -> bool {
        m.get_boolean(vr)
    }
    fn independent(_: f64) -> bool {
        false
    }
}

/// A lookup refusal in the type names of the calling function's version
/// (the index speaks FMI 2.0: Real, Integer); cold, only on refusals.
#[cold]
fn in_version(function: &str, e: String) -> String {
    if !super::instance::is_fmi3(function) {
        return e;
    }
    e.replace("a Real", "a Float64")
        .replace("a Integer", "an Int32")
        .replace("unknown Real", "unknown Float64")
        .replace("unknown Integer", "unknown Int32")
        .replace("type Real", "type Float64")
        .replace("type Integer", "type Int32")
}

/// The count check of FMI 3.0's get/set: `nValues` is the number of values
/// of all the variables named, which is `nValueReferences` for scalars.
fn check_count(nvr: usize, n_values: Option<usize>) -> Result<(), String> {
    match n_values {
        Some(n) if n != nvr => {
            Err(format!("nValues = {n} but {nvr} value references were given (every variable of this FMU is a scalar)"))
        }
        _ => Ok(()),
    }
}

/// The get functions of both versions; `n_values` is FMI 3.0's count (None in 2.0).
///
/// # Safety
/// As for [`get_real`].
#[inline(always)]
pub(crate) unsafe fn get_values<M: Model, S: Scalar>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut S,
    n_values: Option<usize>,
) -> fmi2Status {
    let body = |this: &mut Instance<M>, stepping: bool| {
        // SAFETY: forwarded contract (arrays of nvr elements when non-NULL).
        if stepping && unsafe { get_fast(this, vr, nvr, value, n_values) } {
            return Ok(fmi2Status::fmi2OK);
        }
        // SAFETY: forwarded contract.
        unsafe { get_checked(this, function, vr, nvr, value, n_values) }
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call_gated::<M>(c, function, READABLE, body) }
}

/// The set functions of both versions; `n_values` is FMI 3.0's count (None in 2.0).
///
/// # Safety
/// As for [`get_real`].
#[inline(always)]
pub(crate) unsafe fn set_values<M: Model, S: Scalar>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const S,
    n_values: Option<usize>,
) -> fmi2Status {
    let body = |this: &mut Instance<M>, stepping: bool| {
        // SAFETY: forwarded contract (arrays of nvr elements when non-NULL).
        if stepping && unsafe { set_fast(this, vr, nvr, value, n_values) } {
            return Ok(fmi2Status::fmi2OK);
        }
        // SAFETY: forwarded contract.
        unsafe { set_checked(this, function, vr, nvr, value, n_values) }
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call_gated::<M>(c, function, WRITABLE, body) }
}

/// A get with every check and message (see [`get_values`]).
///
/// # Safety
/// As for [`get_real`].
#[inline(never)]
unsafe fn get_checked<M: Model, S: Scalar>(
    this: &mut Instance<M>,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut S,
    n_values: Option<usize>,
) -> CallResult {
    this.trace(|| format!("{function}(nvr={nvr})"));
    check_count(nvr, n_values)?;
    // SAFETY: the master passes arrays of nvr elements (or NULL, refused).
    let vrs = unsafe { slice(vr, nvr, "the value reference array")? };
    // SAFETY: as above, for the output array.
    let out = unsafe { slice_mut(value, nvr, "the value array")? };
    for (r, o) in vrs.iter().zip(out.iter_mut()) {
        let independent = match this.index.slot(S::BASE, *r) {
            Some(slot) => slot.independent,
            None => this.index.slot_slow::<M>(S::BASE, *r).map_err(|e| in_version(function, e))?.independent,
        };
        *o = if independent {
            S::from_value(S::independent(this.time))
        } else {
            S::from_value(S::get(&mut this.model, *r))
        };
    }
    Ok(fmi2Status::fmi2OK)
}

/// Whether a get or set that came through the gate (stepping, nothing
/// traced) may take its fast path: arrays given, counts that agree.
#[inline(always)]
fn fast_call(vr: *const fmi2ValueReference, nvr: usize, values_null: bool, n_values: Option<usize>) -> bool {
    nvr != 0 && !vr.is_null() && !values_null && n_values.is_none_or(|n| n == nvr)
}

/// The common case of a get, taken only through the gate (stepping, nothing
/// to log), with nothing to refuse: every value reference a known variable
/// of the type. False sends the call down the general path, which writes
/// every value again or names what is wrong.
///
/// # Safety
/// As for [`get_real`].
#[inline(always)]
unsafe fn get_fast<M: Model, S: Scalar>(
    this: &mut Instance<M>,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut S,
    n_values: Option<usize>,
) -> bool {
    if !fast_call(vr, nvr, value.is_null(), n_values) {
        return false;
    }
    // SAFETY: non-NULL and, by the caller's contract, valid for nvr elements.
    let vrs = unsafe { std::slice::from_raw_parts(vr, nvr) };
    // SAFETY: as above, writable; it does not alias `vrs` (other types).
    let out = unsafe { std::slice::from_raw_parts_mut(value, nvr) };
    let table = this.index.table(S::BASE);
    for (r, o) in vrs.iter().zip(out.iter_mut()) {
        // An unknown reference (or the independent variable) sends the whole
        // call down the general path, which writes every value again (or
        // refuses the call).
        match table.get(*r as usize) {
            Some(slot) if slot.model_read => *o = S::from_value(S::get(&mut this.model, *r)),
            _ => return false,
        }
    }
    true
}

/// The common case of a set, taken only through the gate (stepping, nothing
/// to log): every value a variable of the type settable while stepping, in
/// its range, with no check of the model's own. False (nothing changed)
/// sends the call down the general path.
///
/// # Safety
/// As for [`get_real`].
#[inline(always)]
unsafe fn set_fast<M: Model, S: Scalar>(
    this: &mut Instance<M>,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const S,
    n_values: Option<usize>,
) -> bool {
    if !fast_call(vr, nvr, value.is_null(), n_values) {
        return false;
    }
    // SAFETY: non-NULL and, by the caller's contract, valid for nvr elements.
    let (vrs, vals) = unsafe { (std::slice::from_raw_parts(vr, nvr), std::slice::from_raw_parts(value, nvr)) };
    let table = this.index.table(S::BASE);
    for (r, v) in vrs.iter().zip(vals) {
        match table.get(*r as usize) {
            Some(s) if S::in_range(s, v.to_value()) => {}
            _ => return false,
        }
    }
    for (r, v) in vrs.iter().zip(vals) {
        S::set(&mut this.model, *r, v.to_value());
    }
    true
}

/// A set with every check and message (see [`set_values`]).
///
/// # Safety
/// As for [`get_real`].
#[inline(never)]
unsafe fn set_checked<M: Model, S: Scalar>(
    this: &mut Instance<M>,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const S,
    n_values: Option<usize>,
) -> CallResult {
    {
        check_count(nvr, n_values)?;
        // SAFETY: the master passes arrays of nvr elements (or NULL, refused).
        let vrs = unsafe { slice(vr, nvr, "the value reference array")? };
        // SAFETY: as above, for the value array.
        let vals = unsafe { slice(value, nvr, "the value array")? };
        this.trace(|| {
            let pairs: Vec<String> = vrs.iter().zip(vals).map(|(r, v)| format!("{r}={}", v.to_value())).collect();
            format!("{function}({})", pairs.join(", "))
        });
        // Check everything before changing anything, so a refused call changes nothing.
        let phase = this.phase.bit();
        let mut parameters = false;
        for (r, v) in vrs.iter().zip(vals) {
            let far;
            let slot = match this.index.slot(S::BASE, *r) {
                Some(slot) => slot,
                None => {
                    far = this.index.slot_slow::<M>(S::BASE, *r).map_err(|e| in_version(function, e))?;
                    &far
                }
            };
            if slot.settable_in & phase == 0 {
                return Err(not_settable(slot, this.phase));
            }
            S::check_slot(&this.model, slot, v.to_value())?;
            parameters |= slot.parameter;
        }
        for (r, v) in vrs.iter().zip(vals) {
            S::set(&mut this.model, *r, v.to_value());
        }
        if parameters {
            this.step_checked = None;
        }
        Ok(fmi2Status::fmi2OK)
    }
}

#[cold]
#[inline(never)]
fn not_settable(slot: &Slot, phase: Phase) -> String {
    match slot.var {
        Some(var) => settable(var, phase).err().unwrap_or_default(),
        None => "no such variable".into(),
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); arrays must hold `nvr` elements when non-NULL.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_values::<M, fmi2Real>(c, "fmi2GetReal", vr, nvr, value, None) }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// As for `get_real`.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_values::<M, fmi2Integer>(c, "fmi2GetInteger", vr, nvr, value, None) }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// As for `get_real`.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract; CBool is repr(transparent) over fmi2Boolean.
    unsafe { get_values::<M, CBool>(c, "fmi2GetBoolean", vr, nvr, value as *mut CBool, None) }
}

/// `fmi2GetString`: these models have no String variables.
///
/// # Safety
/// As for `get_real`.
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
/// As for `get_real`.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_values::<M, fmi2Real>(c, "fmi2SetReal", vr, nvr, value, None) }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// As for `get_real`.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_values::<M, fmi2Integer>(c, "fmi2SetInteger", vr, nvr, value, None) }
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// As for `get_real`.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract; CBool is repr(transparent) over fmi2Boolean.
    unsafe { set_values::<M, CBool>(c, "fmi2SetBoolean", vr, nvr, value as *const CBool, None) }
}

/// `fmi2SetString`: these models have no String variables.
///
/// # Safety
/// As for `get_real`.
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

/// Checks every parameter and input of `model` as fmi2Set* would check it.
pub(crate) fn settable_values<M: Model>(model: &M) -> Result<(), String> {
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
