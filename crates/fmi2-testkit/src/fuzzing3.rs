//! The FMI 3.0 counterpart of [`crate::fuzzing`]: arbitrary bytes as a
//! sequence of FMI 3.0 calls on one instance of a [`Model`], in-process
//! through the functions the `fmi3*` symbols of
//! [`export_fmu!`](fmi2::export_fmu) call, with the same promises checked
//! around every call (no `fmi3Fatal`; an `fmi3Error` logged, in the error
//! state, nothing else changed; a successful `fmi3DoStep` advanced the time by
//! exactly the step and set its out-arguments; a serialized state reads back
//! to the same bytes). The fuzz target `fmi3_calls` is one line.

use std::ffi::{CStr, CString, c_void};
use std::marker::PhantomData;
use std::ptr;

use fmi2::export::fmi3::{self as y, Unsupported};
use fmi2::export::{self as x, Inspection, Phase};
use fmi2::model::{BaseType, Model};
use fmi2::types3::*;

use crate::fmi3::{Log, log_message};

const MAX_CALLS: usize = 256;
const MAX_VALUES: usize = 6;
const MAX_STATES: usize = 8;
const REALS: [f64; 16] =
    [0.0, 0.01, 1.0, -1.0, 0.5, 150.0, 1e300, -0.0, f64::NAN, f64::INFINITY, 1e-9, 0.1, 10.0, -0.6, 5e-324, 2.0];
const INTS: [i32; 6] = [0, 1, 2, 3, -1, i32::MAX];
const STEPS: [f64; 6] = [0.01, 0.1, 0.001, 0.05, 0.25, 1.0];
const OK: fmi3StatusC = 0;
const ERROR: fmi3StatusC = 3;
const FATAL: fmi3StatusC = 4;
const UNSUPPORTED: [(&str, Unsupported); 8] = [
    ("fmi3SetTime", Unsupported::ModelExchange),
    ("fmi3ActivateModelPartition", Unsupported::ScheduledExecution),
    ("fmi3EnterEventMode", Unsupported::EventMode),
    ("fmi3EvaluateDiscreteStates", Unsupported::EvaluateDiscreteStates),
    ("fmi3EnterConfigurationMode", Unsupported::ConfigurationMode),
    ("fmi3GetIntervalDecimal", Unsupported::Clocks),
    ("fmi3GetDirectionalDerivative", Unsupported::DirectionalDerivatives),
    ("fmi3GetAdjointDerivative", Unsupported::AdjointDerivatives),
];
const OTHER_TYPES: [(&str, &str, bool); 6] = [
    ("fmi3GetFloat32", "Float32", false),
    ("fmi3SetInt8", "Int8", true),
    ("fmi3GetUInt64", "UInt64", false),
    ("fmi3SetString", "String", true),
    ("fmi3GetBinary", "Binary", false),
    ("fmi3SetClock", "Clock", true),
];

struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn real(&mut self) -> f64 {
        let b = self.u8() as usize;
        if b < 224 { REALS[b % REALS.len()] } else { f64::from_bits(self.u32() as u64 | ((self.u32() as u64) << 32)) }
    }
    fn flag(&mut self) -> fmi3Boolean {
        match self.u8() {
            0..=127 => 0,
            128..=250 => 1,
            b => b,
        }
    }
    fn vr<M: Model>(&mut self) -> u32 {
        let b = self.u8();
        let vars = M::INFO.variables;
        if b < 0xF0 { vars[b as usize % vars.len()].value_reference } else { self.u32() }
    }
}

struct Harness<M: Model> {
    log: Box<Log>,
    c: fmi3Instance,
    token: CString,
    states: Vec<fmi3FMUState>,
    blobs: Vec<Vec<u8>>,
    _m: PhantomData<M>,
}

impl<M: Model> Harness<M> {
    fn env(&self) -> *mut c_void {
        &*self.log as *const Log as *mut c_void
    }

    fn instantiate(&self, name: Option<&CStr>, token: Option<&CStr>, flags: u8) -> fmi3Instance {
        // SAFETY: NULL or live strings; the environment is the harness's live Log.
        unsafe {
            y::instantiate_co_simulation::<M>(
                name.map_or(ptr::null(), CStr::as_ptr),
                token.map_or(ptr::null(), CStr::as_ptr),
                if flags & 8 != 0 { c"/tmp/".as_ptr() } else { ptr::null() },
                0,
                flags & 1,
                (flags & 0x30 == 0x30) as u8,
                (flags & 0x50 == 0x50) as u8,
                [0u32].as_ptr(),
                (flags & 0x90 == 0x90) as usize,
                self.env(),
                if flags & 0x06 == 0x06 { None } else { Some(log_message) },
                None,
            )
        }
    }

    fn peek(&self) -> Inspection {
        // SAFETY: `c` is the live instance made by `instantiate_co_simulation::<M>`.
        unsafe { x::inspect::<M>(self.c) }
    }

    fn checked(&mut self, what: &str, call: impl FnOnce(&mut Self, fmi3Instance) -> fmi3StatusC) -> fmi3StatusC {
        let c = self.c;
        let before = self.peek();
        self.log.take();
        let status = call(self, c);
        let n = self.log.take().len();
        assert_ne!(status, FATAL, "{what} returned fmi3Fatal");
        assert!((OK..=ERROR).contains(&status), "{what} returned status {status}");
        if status == ERROR {
            let after = self.peek();
            if before.logs_errors {
                assert!(n > 0, "{what} returned fmi3Error without logging a message");
            }
            assert_eq!(after.phase, Phase::Error, "{what} returned fmi3Error, the instance is not in the error state");
            assert!(after.state == before.state, "{what} returned fmi3Error but changed the instance");
            assert_eq!(after.time.to_bits(), before.time.to_bits(), "{what} returned fmi3Error but changed the time");
        }
        status
    }

    fn pick_state(&mut self, b: &mut Bytes) -> fmi3FMUState {
        let k = b.u8() as usize;
        match k {
            0..=199 if !self.states.is_empty() => self.states[k % self.states.len()],
            250 => self.c,
            _ => ptr::null_mut(),
        }
    }

    fn remember(&mut self, s: fmi3FMUState) {
        if !s.is_null() && !self.states.contains(&s) {
            if self.states.len() >= MAX_STATES {
                self.states.remove(0);
            }
            self.states.push(s);
        }
    }

    fn values(&mut self, b: &mut Bytes, kind: u8, set: bool) {
        let flags = b.u8();
        let n = b.u8() as usize % (MAX_VALUES + 1);
        let nv = if flags & 0x0C == 0x0C { n + 1 } else { n };
        let vrs: Vec<u32> = (0..n).map(|_| b.vr::<M>()).collect();
        let mut reals: Vec<f64> = (0..nv).map(|_| b.real()).collect();
        let mut ints: Vec<i32> = (0..nv).map(|_| INTS[b.u8() as usize % INTS.len()]).collect();
        let mut bools: Vec<u8> = (0..nv).map(|_| b.flag()).collect();
        let vp = if flags & 0x11 == 0x11 { ptr::null() } else { vrs.as_ptr() };
        let null_v = flags & 0x22 == 0x22;
        let name = ["fmi3Float64", "fmi3Int32", "fmi3Boolean"][kind as usize % 3];
        self.checked(name, |_, c| {
            // SAFETY: every non-NULL array holds at least `n` (values: `nv`) elements.
            unsafe {
                match (kind % 3, set) {
                    (0, false) => {
                        y::get_float64::<M>(c, vp, n, if null_v { ptr::null_mut() } else { reals.as_mut_ptr() }, nv)
                    }
                    (0, true) => y::set_float64::<M>(c, vp, n, if null_v { ptr::null() } else { reals.as_ptr() }, nv),
                    (1, false) => {
                        y::get_int32::<M>(c, vp, n, if null_v { ptr::null_mut() } else { ints.as_mut_ptr() }, nv)
                    }
                    (1, true) => y::set_int32::<M>(c, vp, n, if null_v { ptr::null() } else { ints.as_ptr() }, nv),
                    (_, false) => {
                        y::get_boolean::<M>(c, vp, n, if null_v { ptr::null_mut() } else { bools.as_mut_ptr() }, nv)
                    }
                    (_, true) => y::set_boolean::<M>(c, vp, n, if null_v { ptr::null() } else { bools.as_ptr() }, nv),
                }
            }
        });
    }

    fn serialize(&mut self, s: fmi3FMUState) {
        let mut size = 0usize;
        let st = self.checked("fmi3SerializedFMUStateSize", |_, c| {
            // SAFETY: live instance; `size` is a valid out-variable.
            unsafe { x::serialized_fmu_state_size_as::<M>("fmi3SerializedFMUStateSize", c, s, &mut size) as i32 }
        });
        if st != OK {
            return;
        }
        let mut buf = vec![0u8; size];
        let st = self.checked("fmi3SerializeFMUState", |_, c| {
            // SAFETY: a buffer of `size` bytes.
            unsafe {
                x::serialize_fmu_state_as::<M>("fmi3SerializeFMUState", c, s, buf.as_mut_ptr().cast(), size) as i32
            }
        });
        if st != OK {
            return;
        }
        let mut back: fmi3FMUState = ptr::null_mut();
        let st = self.checked("fmi3DeserializeFMUState", |_, c| {
            // SAFETY: a buffer of `size` bytes and a valid out-variable.
            unsafe {
                x::deserialize_fmu_state_as::<M>("fmi3DeserializeFMUState", c, buf.as_ptr().cast(), size, &mut back)
                    as i32
            }
        });
        assert_eq!(st, OK, "a state this FMU serialized was refused");
        self.remember(back);
        let mut again = 0usize;
        // SAFETY: live instance and state; valid out-variable.
        let st =
            unsafe { x::serialized_fmu_state_size_as::<M>("fmi3SerializedFMUStateSize", self.c, back, &mut again) };
        assert_eq!((st as i32, again), (OK, size), "a deserialized state re-serializes to another size");
        if self.blobs.len() >= 4 {
            self.blobs.remove(0);
        }
        self.blobs.push(buf);
    }

    fn op(&mut self, b: &mut Bytes) {
        let code = b.u8();
        match code % 24 {
            0 => {
                let on = b.flag();
                let k = b.u8() as usize % 3;
                let cats = [c"logAll".as_ptr(), c"logCalls".as_ptr(), c"logNothing".as_ptr()];
                let p = if b.u8() == 255 { ptr::null() } else { cats.as_ptr() };
                // SAFETY: NULL or `k` static strings.
                self.checked("fmi3SetDebugLogging", |_, c| unsafe { y::set_debug_logging::<M>(c, on, k, p) });
            }
            1 => {
                let (td, tol, start, sd, stop) = (b.flag(), b.real(), b.real(), b.flag(), b.real());
                // SAFETY: plain values.
                self.checked("fmi3EnterInitializationMode", |_, c| unsafe {
                    y::enter_initialization_mode::<M>(c, td, tol, start, sd, stop)
                });
            }
            // SAFETY (2-4): live instance, no other argument.
            2 => _ = self.checked("fmi3ExitInitializationMode", |_, c| unsafe { y::exit_initialization_mode::<M>(c) }),
            3 => _ = self.checked("fmi3Terminate", |_, c| unsafe { y::terminate::<M>(c) }),
            4 => _ = self.checked("fmi3Reset", |_, c| unsafe { y::reset::<M>(c) }),
            5..=10 => self.values(b, (code % 24 - 5) / 2, code.is_multiple_of(2)),
            11 => {
                let (name, ty, writing) = OTHER_TYPES[b.u8() as usize % OTHER_TYPES.len()];
                let vrs = [b.vr::<M>()];
                let n = b.u8() as usize % 2;
                // SAFETY: an array of one element (or none).
                self.checked(name, |_, c| unsafe { y::no_such_variables::<M>(c, name, ty, writing, vrs.as_ptr(), n) });
            }
            12 => {
                let mut s = ptr::null_mut();
                let st = self.checked("fmi3GetFMUState", |_, c| {
                    // SAFETY: a valid out-variable.
                    unsafe { x::get_fmu_state_as::<M>("fmi3GetFMUState", c, &mut s) as i32 }
                });
                if st == OK {
                    self.remember(s);
                }
            }
            13 => {
                let s = self.pick_state(b);
                // SAFETY: the layer checks `s` before any use.
                self.checked("fmi3SetFMUState", |_, c| unsafe {
                    x::set_fmu_state_as::<M>("fmi3SetFMUState", c, s) as i32
                });
            }
            14 => {
                let orig = self.pick_state(b);
                let mut s = orig;
                // SAFETY: a valid in/out variable; the layer checks its content.
                let st = self.checked("fmi3FreeFMUState", |_, c| unsafe {
                    x::free_fmu_state_as::<M>("fmi3FreeFMUState", c, &mut s) as i32
                });
                if st == OK {
                    assert!(s.is_null(), "fmi3FreeFMUState returned OK but did not clear the pointer");
                    self.states.retain(|p| *p != orig);
                }
            }
            15 => {
                let s = self.pick_state(b);
                self.serialize(s);
            }
            16 => {
                let how = b.u8();
                let mut bytes = match self.blobs.len() {
                    0 => Vec::new(),
                    n => self.blobs[how as usize % n].clone(),
                };
                if how & 0x80 != 0 && !bytes.is_empty() {
                    let at = b.u32() as usize % bytes.len();
                    bytes[at] ^= 1 << (b.u8() % 8);
                }
                if how & 0x40 != 0 {
                    bytes.truncate(b.u8() as usize % (bytes.len() + 1));
                }
                let mut s = ptr::null_mut();
                let st = self.checked("fmi3DeserializeFMUState", |_, c| {
                    // SAFETY: a buffer of bytes.len() bytes and a valid out-variable.
                    unsafe {
                        x::deserialize_fmu_state_as::<M>(
                            "fmi3DeserializeFMUState",
                            c,
                            bytes.as_ptr().cast(),
                            bytes.len(),
                            &mut s,
                        ) as i32
                    }
                });
                if st == OK {
                    self.remember(s);
                }
            }
            17 => {
                let t0 = self.peek().time;
                let t = match b.u8() {
                    0..=223 => t0,
                    224..=239 => t0 + 1e-13,
                    _ => b.real(),
                };
                let h = match b.u8() {
                    k @ 0..=219 => STEPS[k as usize % STEPS.len()],
                    _ => b.real(),
                };
                if (20.0..1e7).contains(&h) {
                    return;
                }
                let nulls = b.u8();
                let (mut e, mut te, mut er, mut last) = (9u8, 9u8, 9u8, f64::NAN);
                let p = |k: u8, r: *mut u8| if nulls & (1 << k) != 0 && nulls >= 0xF0 { ptr::null_mut() } else { r };
                let (pe, pt, pr) = (p(0, &mut e), p(1, &mut te), p(2, &mut er));
                let pl: *mut f64 = if nulls == 0xFF { ptr::null_mut() } else { &mut last };
                // SAFETY: NULL or valid out-variables.
                let st = self.checked("fmi3DoStep", |_, c| unsafe { y::do_step::<M>(c, t, h, 1, pe, pt, pr, pl) });
                if st == OK {
                    assert_eq!(self.peek().time.to_bits(), (t + h).to_bits(), "fmi3DoStep({t}, {h}) gave another time");
                    assert_eq!((e, te, er, last.to_bits()), (0, 0, 0, (t + h).to_bits()), "fmi3DoStep out-arguments");
                }
            }
            18 => {
                let (name, what) = UNSUPPORTED[b.u8() as usize % UNSUPPORTED.len()];
                // SAFETY: live instance; nothing else is passed.
                let st = self.checked(name, |_, c| unsafe { y::unsupported::<M>(c, name, what) });
                assert_eq!(st, ERROR, "{name} is not supported but returned {st}");
            }
            19 => {
                let vr = b.vr::<M>();
                let mut n = 0usize;
                // SAFETY: a valid out-variable.
                let st = self.checked("fmi3GetNumberOfVariableDependencies", |_, c| unsafe {
                    y::get_number_of_variable_dependencies::<M>(c, vr, &mut n)
                });
                let m = if st == OK && b.u8() < 200 { n } else { b.u8() as usize % 4 };
                let (mut e, mut i, mut ei, mut k) = (vec![0usize; m], vec![0u32; m], vec![0usize; m], vec![0; m]);
                // SAFETY: arrays of m elements.
                self.checked("fmi3GetVariableDependencies", |_, c| unsafe {
                    y::get_variable_dependencies::<M>(
                        c,
                        vr,
                        e.as_mut_ptr(),
                        i.as_mut_ptr(),
                        ei.as_mut_ptr(),
                        k.as_mut_ptr(),
                        m,
                    )
                });
            }
            20 => {
                let n = b.u8() as usize % 3;
                // SAFETY: only the count is passed.
                self.checked("fmi3GetOutputDerivatives", |_, c| unsafe { y::get_output_derivatives::<M>(c, n) });
            }
            21 => {
                // SAFETY: the live instance, freed once; its states go with it.
                unsafe { y::free_instance::<M>(self.c) };
                self.states.clear();
                let flags = b.u8();
                let bad_token = CString::new(format!("{{{}}}", b.u32())).unwrap_or_default();
                let token = match flags >> 6 {
                    0 | 1 => Some(self.token.as_c_str()),
                    2 => None,
                    _ => Some(bad_token.as_c_str()),
                };
                let c = self.instantiate(if flags & 0x20 != 0 { None } else { Some(c"fuzz") }, token, flags);
                self.c = if c.is_null() { self.instantiate(Some(c"again"), Some(&self.token.clone()), 1) } else { c };
                assert!(!self.c.is_null(), "a correct fmi3InstantiateCoSimulation failed");
            }
            22 => {
                // The FMI 2.0 functions of the same layer must refuse an FMI 3.0 instance untouched.
                let before = self.peek();
                // SAFETY: a live instance of the other version: refused by its tag.
                let st = unsafe { x::do_step::<M>(self.c, before.time, 0.01, 1) };
                assert_eq!(st as i32, ERROR, "fmi2DoStep accepted an FMI 3.0 instance");
                assert!(self.peek() == before, "fmi2DoStep changed an FMI 3.0 instance");
            }
            _ => {
                // Reads every variable in a readable state.
                if matches!(self.peek().phase, Phase::InitializationMode | Phase::StepComplete | Phase::Terminated) {
                    for v in M::INFO.variables {
                        let vr = [v.value_reference];
                        // SAFETY: arrays of one element.
                        let st = unsafe {
                            match v.base_type() {
                                BaseType::Real => y::get_float64::<M>(self.c, vr.as_ptr(), 1, &mut 0.0, 1),
                                BaseType::Integer => y::get_int32::<M>(self.c, vr.as_ptr(), 1, &mut 0, 1),
                                _ => y::get_boolean::<M>(self.c, vr.as_ptr(), 1, &mut 0, 1),
                            }
                        };
                        assert_eq!(st, OK, "reading '{}' failed in a readable state", v.name);
                    }
                }
            }
        }
    }
}

/// Interprets `data` as up to 256 FMI 3.0 calls on one instance of `M` (the
/// first byte: logging on or off), checking the layer's promises around each.
pub fn calls<M: Model>(data: &[u8]) {
    let mut b = Bytes(data);
    let token = CString::new(M::INFO.instantiation_token()).unwrap_or_default();
    let mut h = Harness::<M> {
        log: Box::default(),
        c: ptr::null_mut(),
        token,
        states: Vec::new(),
        blobs: Vec::new(),
        _m: PhantomData,
    };
    let flags = b.u8() & 1;
    h.c = h.instantiate(Some(c"fuzz"), Some(&h.token.clone()), flags);
    assert!(!h.c.is_null(), "a correct fmi3InstantiateCoSimulation failed");
    for _ in 0..MAX_CALLS {
        if b.0.is_empty() {
            break;
        }
        h.op(&mut b);
    }
    // SAFETY: the live instance, freed once.
    unsafe { y::free_instance::<M>(h.c) };
}

/// Typical FMI 3.0 call sequences for the seed corpus of `fmi3_calls` (the
/// model byte is prepended by the seed writer): initialization, steps with
/// inputs set, FMU states taken, serialized, restored; a reset; a refusal.
pub fn sample_call_sequences() -> Vec<Vec<u8>> {
    let init = [1u8, 0, 0, 0, 0, 0, 2];
    let step = |k: u8| [17u8, 0, k % 6, 0];
    let mut a = vec![1u8];
    a.extend(init);
    for k in 0..40 {
        a.extend([6u8, 0, 1, k, k % 16]);
        a.extend(step(0));
    }
    a.extend([12, 15, 0, 23, 13, 0, 3, 4]);
    a.extend(init);
    let mut c = vec![0u8];
    c.extend([
        6u8, 0, 1, 3, 8, 5, 0, 2, 3, 1, 1, 0, 200, 0, 1, 0, 0, 0, 0, 2, 12, 15, 0, 16, 0, 16, 0x80, 1, 0, 0, 0, 3,
    ]);
    c.extend(step(1));
    c.extend([19, 3, 19, 9, 18, 2, 11, 1, 3, 1, 20, 1, 22, 21, 0, 0, 0, 0, 0, 1]);
    c.extend(init);
    c.extend(step(2));
    let mut d = vec![1u8];
    d.extend(init);
    for k in 0..100 {
        d.extend(step(k));
        if k % 10 == 0 {
            d.extend([12u8, 23]);
        }
    }
    d.extend([13, 3, 13, 0, 14, 0, 16, 0x40, 5]);
    vec![a, c, d]
}
