//! One communication step of a co-simulation over several instances, resolved
//! once: each transfer of Real values between the instances and a value
//! array, and the step of every instance, becomes a plain call of the FMU's
//! function with everything but the values looked up in advance.
//!
//! A master that steps the same connections many thousand times pays, per
//! call through [`Instance`], for the choice of version, the slices' length
//! check and the result's conversion, and for its own bookkeeping around
//! them. An [`Exchange`] makes those choices when it is built: a call is the
//! FMU's function pointer, its component, a value-reference array and a run
//! of the value array, and a failing status is turned into the same
//! [`CallError`] as [`Instance`] gives (with the messages the FMU logged
//! during the call).
//!
//! ```no_run
//! use fmi2::import::{Exchange, Fmu};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let ship = Fmu::open("target/fmu/NomotoShip.fmu")?;
//! let heading = ship.model_description().value_reference("heading")?;
//! let command = ship.model_description().value_reference("rudder_command")?;
//! let mut a = ship.instantiate("a", false)?;
//! let mut b = ship.instantiate("b", false)?;
//! for i in [&mut a, &mut b] {
//!     i.setup_experiment(None, 0.0, Some(10.0))?;
//!     i.enter_initialization_mode()?;
//!     i.exit_initialization_mode()?;
//! }
//! // b steers with a's heading (slot 0 of the value array).
//! let mut ex = Exchange::new(vec![&mut a, &mut b], 1);
//! let get = ex.push_get(0, &[heading], &[0])?;
//! let set = ex.push_set(1, &[command], &[0])?;
//! for k in 0..1000 {
//!     ex.run(get..set + 1).map_err(|e| e.error)?;
//!     ex.step(k as f64 * 0.01, 0.01).map_err(|e| e.error)?;
//! }
//! # Ok(()) }
//! ```

use std::ops::Range;
use std::ptr::NonNull;
use std::sync::atomic::AtomicU64;

use super::instance::Instance;
use super::{Api, CallError};
use crate::abi;
use crate::abi3;
use crate::types::{FMI2_TRUE, fmi2Component};

/// Runs `$f(i)?` for i in 0..$n with the first eight calls written out,
/// each with a call instruction of its own: a loop's single call
/// instruction that goes to another FMU function on every iteration was
/// mispredicted often enough to cost 6 % of a paper run through the FMUs,
/// while an unrolled call always goes to the same function.
macro_rules! unrolled {
    ($n:expr, |$i:ident| $f:expr) => {{
        let n = $n;
        macro_rules! one {
            ($k:literal) => {
                if $k < n {
                    let $i = $k;
                    $f?;
                }
            };
        }
        one!(0);
        one!(1);
        one!(2);
        one!(3);
        one!(4);
        one!(5);
        one!(6);
        one!(7);
        for $i in 8..n {
            $f?;
        }
    }};
}

/// A failed call of an [`Exchange`]: which instance (its index in the
/// exchange) and what the call returned.
#[derive(Debug)]
pub struct ExchangeError {
    /// The index of the instance in [`Exchange::new`]'s list.
    pub member: usize,
    /// The failed call, as [`Instance`] reports it.
    pub error: CallError,
}

impl std::fmt::Display for ExchangeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "instance {}: {}", self.member, self.error)
    }
}

impl std::error::Error for ExchangeError {}

/// The function of one transfer, of the instance's version: a get, or a
/// set held as one. The types of a version's get and set differ only in the
/// value array's `*mut` for `*const`, which are ABI-compatible, so a transfer
/// is one call with no choice of function.
#[derive(Clone, Copy)]
enum Call {
    Fmi2(abi::GetReal),
    Fmi3(abi3::GetFloat64),
}

/// How a transfer runs: its version's call on a run of the value array
/// passed in place (the common case: one test says both), or on scattered
/// slots through its buffer.
#[derive(Clone, Copy)]
enum Route {
    Run2(abi::GetReal),
    Run3(abi3::GetFloat64),
    Scattered,
}

/// Scattered slots of a transfer, gathered through a buffer of its own.
struct Scatter {
    call: Call,
    slots: Box<[usize]>,
    buf: Box<[f64]>,
}

/// One resolved transfer.
struct Transfer {
    route: Route,
    component: fmi2Component,
    vrs: Box<[u32]>,
    /// The byte offset in the value array of the run of slots passed in
    /// place (`scatter` is None).
    offset: usize,
    scatter: Option<Box<Scatter>>,
    /// The instance's count of logged messages (the logger's mark), read
    /// before each call without going through the logger.
    logged: NonNull<AtomicU64>,
    member: usize,
    set: bool,
}

/// One resolved step.
struct Stepper {
    member: usize,
    step: Step,
    component: fmi2Component,
    logged: NonNull<AtomicU64>,
}

#[derive(Clone, Copy)]
enum Step {
    Fmi2(abi::DoStep),
    Fmi3(abi3::DoStep),
}

/// The transfers and steps of a co-simulation's communication points over
/// the instances it borrows, with the value array the transfers read and
/// write (see the module documentation).
pub struct Exchange<'a> {
    instances: Vec<&'a mut Instance>,
    transfers: Vec<Transfer>,
    steppers: Vec<Stepper>,
    values: Vec<f64>,
}

// SAFETY: the raw pointers are the borrowed instances' components and
// loggers, used only through `&mut self` (so by one thread at a time), and
// `Instance` itself is `Send`.
unsafe impl Send for Exchange<'_> {}

/// The refusal of a transfer that cannot be built.
#[cold]
fn bad_transfer(function: &'static str, message: String) -> CallError {
    CallError::refused(function, message)
}

impl<'a> Exchange<'a> {
    /// An exchange over `instances` (index = member) with a value array of
    /// `n_values` zeros, and no transfers yet.
    pub fn new(instances: Vec<&'a mut Instance>, n_values: usize) -> Self {
        let steppers = instances
            .iter()
            .enumerate()
            .map(|(member, i)| Stepper {
                member,
                step: match i.api() {
                    Api::Fmi2(f) => Step::Fmi2(f.fmi2DoStep),
                    Api::Fmi3(f) => Step::Fmi3(f.fmi3DoStep),
                },
                component: i.component(),
                logged: i.logged_ptr(),
            })
            .collect();
        Exchange { instances, transfers: Vec::new(), steppers, values: vec![0.0; n_values] }
    }

    fn push(&mut self, get: bool, member: usize, vrs: &[u32], slots: &[usize]) -> Result<usize, CallError> {
        let function = if get { "fmi2GetReal" } else { "fmi2SetReal" };
        let Some(inst) = self.instances.get(member) else {
            return Err(bad_transfer(function, format!("there is no instance {member}")));
        };
        if vrs.len() != slots.len() {
            return Err(bad_transfer(function, format!("{} value references but {} slots", vrs.len(), slots.len())));
        }
        if let Some(s) = slots.iter().find(|&&s| s >= self.values.len()) {
            return Err(bad_transfer(function, format!("slot {s} is beyond the {} values", self.values.len())));
        }
        if get && (1..slots.len()).any(|i| slots[..i].contains(&slots[i])) {
            return Err(bad_transfer(function, "two values are read into one slot".into()));
        }
        let call = match (inst.api(), get) {
            (Api::Fmi2(f), true) => Call::Fmi2(f.fmi2GetReal),
            (Api::Fmi2(f), false) => {
                let set: abi::SetReal = f.fmi2SetReal;
                // SAFETY: the two function types differ only in `*const f64`
                // for `*mut f64`, which are ABI-compatible; it is called with
                // the values of the transfer, which it only reads.
                Call::Fmi2(unsafe { std::mem::transmute::<abi::SetReal, abi::GetReal>(set) })
            }
            (Api::Fmi3(f), true) => Call::Fmi3(f.fmi3GetFloat64),
            (Api::Fmi3(f), false) => {
                let set: abi3::SetFloat64 = f.fmi3SetFloat64;
                // SAFETY: as for FMI 2.0 above.
                Call::Fmi3(unsafe { std::mem::transmute::<abi3::SetFloat64, abi3::GetFloat64>(set) })
            }
        };
        let contiguous = slots.iter().enumerate().all(|(i, &s)| s == slots[0] + i);
        let (route, start, scatter) = match (slots.first(), call) {
            (Some(&first), Call::Fmi2(f)) if contiguous => (Route::Run2(f), first, None),
            (Some(&first), Call::Fmi3(f)) if contiguous => (Route::Run3(f), first, None),
            _ => {
                let scatter = Scatter { call, slots: slots.into(), buf: vec![0.0; slots.len()].into() };
                (Route::Scattered, 0, Some(Box::new(scatter)))
            }
        };
        self.transfers.push(Transfer {
            route,
            component: inst.component(),
            vrs: vrs.into(),
            offset: start * size_of::<f64>(),
            scatter,
            logged: inst.logged_ptr(),
            member,
            set: !get,
        });
        Ok(self.transfers.len() - 1)
    }

    /// Adds a read of the Real variables `vrs` of instance `member` into the
    /// value slots `slots` (`fmi2GetReal`, `fmi3GetFloat64`); returns its index.
    pub fn push_get(&mut self, member: usize, vrs: &[u32], slots: &[usize]) -> Result<usize, CallError> {
        self.push(true, member, vrs, slots)
    }

    /// Adds a write of the value slots `slots` to the Real variables `vrs` of
    /// instance `member` (`fmi2SetReal`, `fmi3SetFloat64`); returns its index.
    pub fn push_set(&mut self, member: usize, vrs: &[u32], slots: &[usize]) -> Result<usize, CallError> {
        self.push(false, member, vrs, slots)
    }

    /// The order in which [`step`](Self::step) steps the instances (a
    /// permutation of their indices; by default their order in
    /// [`new`](Self::new)). The instances step independently, so the order
    /// changes no result, only how well their computations overlap.
    pub fn set_step_order(&mut self, order: &[usize]) -> Result<(), CallError> {
        let n = self.instances.len();
        let mut seen = vec![false; n];
        for &m in order {
            match seen.get_mut(m) {
                Some(s) if !*s => *s = true,
                _ => break,
            }
        }
        if order.len() != n || seen.contains(&false) {
            return Err(bad_transfer("fmi2DoStep", format!("{order:?} is not an order of the {n} instances")));
        }
        let mut by_member: Vec<Option<Stepper>> = self.steppers.drain(..).map(Some).collect();
        by_member.sort_by_key(|s| s.as_ref().map(|s| s.member));
        self.steppers = order.iter().filter_map(|&m| by_member[m].take()).collect();
        Ok(())
    }

    /// The value array.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The value array, for a master that sets values of its own (external
    /// inputs, gains) between transfers.
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// The number of transfers pushed.
    pub fn len(&self) -> usize {
        self.transfers.len()
    }

    /// Whether no transfer has been pushed.
    pub fn is_empty(&self) -> bool {
        self.transfers.is_empty()
    }

    /// Runs the transfers `range` (indices as returned by the pushes) in
    /// order; stops at the first failing call (status above fmi2Warning).
    #[inline(always)]
    pub fn run(&mut self, range: Range<usize>) -> Result<(), ExchangeError> {
        if range.start > range.end || range.end > self.transfers.len() {
            return Err(no_such_transfers(self.transfers.len()));
        }
        let start = range.start;
        match range.end - start {
            0 => Ok(()),
            1 => self.run_n::<1>(start),
            2 => self.run_n::<2>(start),
            3 => self.run_n::<3>(start),
            4 => self.run_n::<4>(start),
            5 => self.run_n::<5>(start),
            6 => self.run_n::<6>(start),
            7 => self.run_n::<7>(start),
            8 => self.run_n::<8>(start),
            n => {
                let Exchange { instances, transfers, values, .. } = self;
                unrolled!(n, |i| run_one(instances, &mut transfers[start + i], values));
                Ok(())
            }
        }
    }

    /// `N` transfers from `start`, written out: with the count known, the
    /// calls are straight-line code, with no test of the count between them
    /// (through the check-free FMUs of `bench/floor.sh` those tests cost
    /// 0.03× of the in-process run; through the shipped ones, less than
    /// the noise).
    #[inline(always)]
    fn run_n<const N: usize>(&mut self, start: usize) -> Result<(), ExchangeError> {
        let Exchange { instances, transfers, values, .. } = self;
        let Some(ts) = transfers.get_mut(start..start + N) else {
            return Err(no_such_transfers(transfers.len()));
        };
        // Slices taken once: their pointers and lengths stay in registers
        // across the calls, where the vectors' would be loaded again after each.
        let (instances, values): (&[&mut Instance], &mut [f64]) = (instances, values);
        unrolled!(N, |i| run_one(instances, &mut ts[i], values));
        Ok(())
    }

    /// `fmi2DoStep` (`fmi3DoStep`) from `t` over `h` on every instance, in
    /// the step order; stops at the first failing one. FMI 3.0 steps are checked as
    /// [`Instance::do_step`] checks them (no early return, no request to
    /// terminate).
    #[inline]
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), ExchangeError> {
        match self.steppers.len() {
            1 => self.step_n::<1>(t, h),
            2 => self.step_n::<2>(t, h),
            3 => self.step_n::<3>(t, h),
            4 => self.step_n::<4>(t, h),
            n => {
                unrolled!(n, |i| self.step_one(&self.steppers[i], t, h));
                Ok(())
            }
        }
    }

    /// The steps of `N` instances, written out (as [`Exchange::run`]'s transfers).
    #[inline(always)]
    fn step_n<const N: usize>(&self, t: f64, h: f64) -> Result<(), ExchangeError> {
        let Some(steppers) = self.steppers.get(..N) else { return Ok(()) };
        unrolled!(N, |i| self.step_one(&steppers[i], t, h));
        Ok(())
    }

    #[inline(always)]
    fn step_one(&self, s: &Stepper, t: f64, h: f64) -> Result<(), ExchangeError> {
        let mark = mark(s.logged);
        match s.step {
            Step::Fmi2(f) => {
                // SAFETY: a live component of the borrowed instance; plain values.
                let status = unsafe { f(s.component, t, h, FMI2_TRUE) };
                if failed(status) {
                    return Err(self.failed_step(s.member, mark, status, None));
                }
            }
            Step::Fmi3(f) => {
                let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, f64::NAN);
                // SAFETY: a live component; plain values and four valid out-parameters.
                let status = unsafe { f(s.component, t, h, 1, &mut event, &mut terminate, &mut early, &mut last) };
                if failed(status) || terminate != 0 || early != 0 {
                    return Err(self.failed_step(s.member, mark, status, Some((terminate != 0, t + h, last))));
                }
            }
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn failed_step(&self, member: usize, mark: u64, status: i32, fmi3: Option<(bool, f64, f64)>) -> ExchangeError {
        let inst = &self.instances[member];
        let error = match fmi3 {
            None => inst.failure("fmi2DoStep", mark, status),
            Some(_) if failed(status) => inst.failure("fmi3DoStep", mark, status),
            Some((terminate, target, last)) => inst.step_cut_short(mark, terminate, target, last),
        };
        ExchangeError { member, error }
    }
}

/// The error of a failed transfer, with what the instance logged during it.
#[cold]
#[inline(never)]
fn failed_transfer(instances: &[&mut Instance], member: usize, set: bool, mark: u64, status: i32) -> ExchangeError {
    let inst = &instances[member];
    let fmi3 = inst.fmi_version() == 3;
    let function = match (set, fmi3) {
        (false, false) => "fmi2GetReal",
        (true, false) => "fmi2SetReal",
        (false, true) => "fmi3GetFloat64",
        (true, true) => "fmi3SetFloat64",
    };
    ExchangeError { member, error: inst.failure(function, mark, status) }
}

#[cold]
#[inline(never)]
fn no_such_transfers(n: usize) -> ExchangeError {
    ExchangeError {
        member: usize::MAX,
        error: CallError::refused("Exchange::run", format!("the range is beyond the {n} transfers")),
    }
}

/// One transfer: its call, and a failing status as an error.
#[inline(always)]
fn run_one(instances: &[&mut Instance], t: &mut Transfer, values: &mut [f64]) -> Result<(), ExchangeError> {
    let mark = mark(t.logged);
    let (c, vr, n) = (t.component, t.vrs.as_ptr(), t.vrs.len());
    // SAFETY: the value array holds `n` values from byte `offset` (checked
    // when the transfer was pushed; the array is never resized).
    let run = unsafe { values.as_mut_ptr().byte_add(t.offset) };
    // SAFETY (both calls): a live component of the borrowed instance; `vr`
    // and `run` hold `n` elements; the function pointer is of its version.
    let status = match t.route {
        Route::Run2(f) => unsafe { f(c, vr, n, run) },
        Route::Run3(f) => unsafe { f(c, vr, n, run, n) },
        Route::Scattered => return run_scattered(instances, t, values),
    };
    if failed(status) {
        return Err(failed_transfer(instances, t.member, t.set, mark, status));
    }
    Ok(())
}

/// A transfer of scattered slots, through its buffer (out of the hot path of
/// runs passed in place, the only ones the master makes).
#[cold]
#[inline(never)]
fn run_scattered(instances: &[&mut Instance], t: &mut Transfer, values: &mut [f64]) -> Result<(), ExchangeError> {
    let Some(sc) = t.scatter.as_mut() else { return Ok(()) };
    let (call, mark) = (sc.call, mark(t.logged));
    if t.set {
        for (b, s) in sc.buf.iter_mut().zip(sc.slots.iter()) {
            *b = values[*s];
        }
    }
    // SAFETY: as for a run, with the transfer's own buffer of `n` values.
    let status = unsafe { transfer(call, t.component, t.vrs.as_ptr(), t.vrs.len(), sc.buf.as_mut_ptr()) };
    if failed(status) {
        return Err(failed_transfer(instances, t.member, t.set, mark, status));
    }
    if !t.set {
        for (b, s) in sc.buf.iter().zip(sc.slots.iter()) {
            values[*s] = *b;
        }
    }
    Ok(())
}

/// The logged-message count of a borrowed, live instance, taken before a
/// call to find what it logged (the logger's mark).
#[inline(always)]
fn mark(logged: NonNull<AtomicU64>) -> u64 {
    // SAFETY: the counter of the logger of a borrowed, live instance (which
    // outlives the exchange); only read here, atomically.
    unsafe { logged.as_ref() }.load(std::sync::atomic::Ordering::Acquire)
}

/// One transfer's call.
///
/// # Safety
/// `component` is live and of the version of `call`; `vr` and `values` hold
/// `n` elements.
#[inline(always)]
unsafe fn transfer(call: Call, component: fmi2Component, vr: *const u32, n: usize, values: *mut f64) -> i32 {
    // SAFETY: forwarded contract (a set only reads `values`).
    unsafe {
        match call {
            Call::Fmi2(f) => f(component, vr, n, values),
            Call::Fmi3(f) => f(component, vr, n, values, n),
        }
    }
}

/// Whether a raw status is a failure: anything but fmi2OK and fmi2Warning
/// (a value outside the enumeration, negative ones too, is one).
#[inline(always)]
fn failed(status: i32) -> bool {
    status as u32 > 1
}
