//! Fuzzing entry points: safe functions that interpret arbitrary bytes as FMI
//! calls on the export layer of a [`Model`], in-process through the same
//! generic functions the `extern "C"` symbols of
//! [`export_fmu!`](fmi2::export_fmu) call. The cargo-fuzz targets in `fuzz/`
//! are one line each, e.g. `fmi2_testkit::fuzzing::calls::<NomotoShipFmu>(data)`.
//!
//! Arguments are whatever the bytes say, within what the C contract lets a
//! caller pass: values, value references, sizes, step sizes, communication
//! points, GUIDs and names are arbitrary; pointers are NULL, live, or stale
//! FMU-state pointers and a fake component (which the layer must refuse
//! without dereferencing beyond its tag). Around every call the harness checks
//! the layer's promises and panics (a fuzzer crash) when one is broken:
//!
//! - no call returns `fmi2Fatal` (that is a caught panic: a bug);
//! - a call returning `fmi2Error` logged a message and changed nothing but the
//!   phase, which is now `error`;
//! - a successful `fmi2DoStep` advanced the time by exactly the step size;
//! - a state the FMU serialized deserializes again, and re-serializes to the
//!   same bytes;
//! - a deserialized state that was accepted can be restored, read and stepped.

use std::ffi::{CStr, CString, c_int};
use std::marker::PhantomData;
use std::ptr;

use fmi2::export::{self as x, Inspection, Phase};
use fmi2::import::CallbackEnv;
use fmi2::model::{BaseType, Model};
use fmi2::types::*;

/// Most calls one input makes (keeps every input fast).
const MAX_CALLS: usize = 256;
/// Most values one get/set call passes.
const MAX_VALUES: usize = 8;
/// FMU-state pointers remembered (live or stale).
const MAX_STATES: usize = 12;
/// Serialized states remembered.
const MAX_BLOBS: usize = 4;

/// Values that find edge cases more often than random bits.
const SPECIAL_REALS: [f64; 28] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.01,
    0.1,
    0.5,
    2.0,
    10.0,
    100.0,
    3600.0,
    1e4,
    1e6,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    f64::EPSILON,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -0.01,
    0.0174533,
    -0.6,
    1e-9,
    150.0,
];
const SPECIAL_INTS: [i32; 8] = [0, 1, 2, 3, -1, 4, i32::MIN, i32::MAX];
/// Step sizes a master would use, so that inputs reach deep states quickly.
const STEPS: [f64; 8] = [0.01, 0.1, 0.001, 0.05, 1.0, 0.25, 0.0071, 0.5];
/// Steps of this size or more may be accepted and then take up to 10⁶ internal
/// steps; one input makes at most one such call, so inputs stay fast. (Steps
/// of 10⁷ s and more are refused by every model, cheaply.)
const LONG_STEP: f64 = 50.0;

const CATEGORIES: [&CStr; 8] = [
    c"logStatusWarning",
    c"logStatusDiscard",
    c"logStatusError",
    c"logStatusFatal",
    c"logCalls",
    c"logAll",
    c"logNothing",
    c"",
];
const STRINGS: [&CStr; 3] = [c"", c"text", c"\xc3\xa9"];

/// The fuzzer's bytes, read front to back; reads past the end give zeros.
struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }
    fn array<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0; N];
        for b in &mut out {
            *b = self.u8();
        }
        out
    }
    fn take(&mut self, n: usize) -> &'a [u8] {
        let n = n.min(self.data.len());
        let (head, rest) = self.data.split_at(n);
        self.data = rest;
        head
    }
    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.array())
    }
    fn real(&mut self) -> f64 {
        let b = self.u8() as usize;
        if b < SPECIAL_REALS.len() * 6 {
            SPECIAL_REALS[b % SPECIAL_REALS.len()]
        } else {
            f64::from_le_bytes(self.array())
        }
    }
    fn int(&mut self) -> i32 {
        let b = self.u8() as usize;
        if b < 200 { SPECIAL_INTS[b % SPECIAL_INTS.len()] } else { i32::from_le_bytes(self.array()) }
    }
    /// A C boolean: usually 0 or 1, sometimes another int (also true).
    fn c_bool(&mut self) -> fmi2Boolean {
        match self.u8() {
            0..=127 => FMI2_FALSE,
            128..=250 => FMI2_TRUE,
            b => b as fmi2Boolean - 256,
        }
    }
    /// A value reference: usually one of the model's, sometimes any number.
    fn vr<M: Model>(&mut self) -> u32 {
        let b = self.u8();
        let vars = M::INFO.variables;
        if b < 0xF0 && !vars.is_empty() { vars[b as usize % vars.len()].value_reference } else { self.u32() }
    }
    /// A count of values: 0 ..= MAX_VALUES.
    fn count(&mut self) -> usize {
        self.u8() as usize % (MAX_VALUES + 1)
    }
}

/// The GUID the harness computed once, as a string.
fn guid_str(guid: &CStr) -> String {
    guid.to_string_lossy().into_owned()
}

/// What to pass as `fmuGUID`.
enum Guid {
    Own,
    Other(CString),
    Null,
}

/// One instance of `M` under test, its logger environment, and the pointers
/// the harness may pass back.
struct Harness<M: Model> {
    env: CallbackEnv,
    c: fmi2Component,
    guid: CString,
    states: Vec<fmi2FMUstate>,
    blobs: Vec<Vec<u8>>,
    /// A fake component: zeros, so its "tag" is never a model's.
    fake: Box<[u64; 1024]>,
    /// Whether this input made its one long step.
    long_step_done: bool,
    _m: PhantomData<M>,
}

impl<M: Model> Harness<M> {
    fn new(logging_on: bool) -> Self {
        let guid = CString::new(M::INFO.guid()).unwrap_or_default();
        let mut h = Harness {
            env: CallbackEnv::new("fuzz"),
            c: ptr::null_mut(),
            guid,
            states: Vec::new(),
            blobs: Vec::new(),
            fake: Box::new([0; 1024]),
            long_step_done: false,
            _m: PhantomData,
        };
        h.c = h.instantiate(
            Some(c"fuzz"),
            fmi2Type::fmi2CoSimulation as c_int,
            Guid::Own,
            Some(c"file:///tmp"),
            1,
            logging_on,
        );
        assert!(!h.c.is_null(), "a correct fmi2Instantiate failed");
        h
    }

    fn env(&self) -> &CallbackEnv {
        &self.env
    }

    /// `fmi2Instantiate` with the given arguments (`callbacks`: 0 = NULL, 1 =
    /// the logger, 2 = no logger). The environment stays the harness's.
    fn instantiate(
        &mut self,
        name: Option<&CStr>,
        kind: c_int,
        guid: Guid,
        resources: Option<&CStr>,
        callbacks: u8,
        logging_on: bool,
    ) -> fmi2Component {
        let mut cb = self.env().callbacks();
        if callbacks == 2 {
            cb.logger = None;
        }
        let guid_ptr = match &guid {
            Guid::Own => self.guid.as_ptr(),
            Guid::Other(g) => g.as_ptr(),
            Guid::Null => ptr::null(),
        };
        // SAFETY: every pointer is NULL or a live NUL-terminated string or
        // callbacks struct for the duration of the call (the struct is copied
        // by the layer; `componentEnvironment` is the harness's live Env).
        unsafe {
            x::instantiate::<M>(
                name.map_or(ptr::null(), CStr::as_ptr),
                kind,
                guid_ptr,
                resources.map_or(ptr::null(), CStr::as_ptr),
                if callbacks == 0 { ptr::null() } else { &cb },
                FMI2_FALSE,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        }
    }

    fn peek(&self) -> Inspection {
        // SAFETY: `c` is the live component made by `instantiate::<M>`.
        unsafe { x::inspect::<M>(self.c) }
    }

    /// Runs one call on the instance and checks the layer's promises.
    fn checked(&mut self, what: &str, call: impl FnOnce(&mut Self, fmi2Component) -> fmi2Status) -> fmi2Status {
        let c = self.c;
        let before = self.peek();
        let mark = self.env().mark();
        let status = call(self, c);
        assert_ne!(status, fmi2Status::fmi2Fatal, "{what} returned fmi2Fatal: {:?}", self.env().texts_since(mark));
        if status == fmi2Status::fmi2Error {
            let after = self.peek();
            if before.logs_errors {
                assert!(self.env().mark() > mark, "{what} returned fmi2Error without logging a message");
            }
            assert_eq!(after.phase, Phase::Error, "{what} returned fmi2Error, the instance is not in the error state");
            assert!(after.state == before.state, "{what} returned fmi2Error but changed the instance");
            assert_eq!(after.time.to_bits(), before.time.to_bits(), "{what} returned fmi2Error but changed the time");
        }
        status
    }

    fn remember_state(&mut self, s: fmi2FMUstate) {
        if s.is_null() || self.states.contains(&s) {
            return;
        }
        if self.states.len() >= MAX_STATES {
            self.states.remove(0);
        }
        self.states.push(s);
    }

    /// A state pointer to pass: live, stale, NULL or not a state at all.
    fn pick_state(&mut self, b: &mut Bytes) -> fmi2FMUstate {
        let k = b.u8() as usize;
        match k {
            0..=199 if !self.states.is_empty() => self.states[k % self.states.len()],
            250 => self.fake.as_mut_ptr().cast(),
            251 => self.c,
            _ => ptr::null_mut(),
        }
    }

    fn remember_blob(&mut self, blob: Vec<u8>) {
        if self.blobs.len() >= MAX_BLOBS {
            self.blobs.remove(0);
        }
        self.blobs.push(blob);
    }

    /// Calls `fmi2DeSerializeFMUstate` on `bytes`; a new state is remembered.
    fn deserialize(&mut self, bytes: &[u8], into: fmi2FMUstate) -> (fmi2Status, fmi2FMUstate) {
        let mut s = into;
        let status = self.checked("fmi2DeSerializeFMUstate", |_, c| {
            // SAFETY: live component; `bytes` holds bytes.len() bytes; `s` is a
            // valid out-variable holding NULL or a (possibly stale) state pointer.
            unsafe { x::deserialize_fmu_state::<M>(c, bytes.as_ptr().cast(), bytes.len(), &mut s) }
        });
        if status == fmi2Status::fmi2OK {
            assert!(!s.is_null(), "fmi2DeSerializeFMUstate returned OK and a NULL state");
            self.remember_state(s);
        }
        (status, s)
    }

    /// Serializes `s` (`slack` bytes more or less than asked for); on success
    /// checks the round trip and returns the bytes.
    fn serialize(&mut self, s: fmi2FMUstate, slack: i8, null_size: bool) -> Option<Vec<u8>> {
        let mut size = 0usize;
        let st = self.checked("fmi2SerializedFMUstateSize", |_, c| {
            let size_ptr: *mut usize = if null_size { ptr::null_mut() } else { &mut size };
            // SAFETY: live component; `size_ptr` is NULL or a valid out-variable.
            unsafe { x::serialized_fmu_state_size::<M>(c, s, size_ptr) }
        });
        if st != fmi2Status::fmi2OK {
            return None;
        }
        assert!(size > 16 && size < 1 << 20, "fmi2SerializedFMUstateSize gave {size} bytes");
        let len = size.saturating_add_signed(slack as isize);
        let mut buf = vec![0u8; len];
        let st = self.checked("fmi2SerializeFMUstate", |_, c| {
            // SAFETY: live component; `buf` holds `len` writable bytes.
            unsafe { x::serialize_fmu_state::<M>(c, s, buf.as_mut_ptr().cast(), len) }
        });
        if len < size {
            assert_ne!(st, fmi2Status::fmi2OK, "fmi2SerializeFMUstate wrote {size} bytes into {len}");
            return None;
        }
        if st != fmi2Status::fmi2OK {
            return None;
        }
        buf.truncate(size);
        // Every state the FMU serializes it must read back, to the same bytes.
        let (st, back) = self.deserialize(&buf, ptr::null_mut());
        assert_eq!(
            st,
            fmi2Status::fmi2OK,
            "a state this FMU serialized was refused: {:?}",
            x::check_serialized::<M>(&buf)
        );
        let mut again = 0usize;
        // SAFETY: live component; `back` is a live state of it; `again` is valid.
        let st = unsafe { x::serialized_fmu_state_size::<M>(self.c, back, &mut again) };
        assert_eq!((st, again), (fmi2Status::fmi2OK, size), "a deserialized state re-serializes to another size");
        let mut copy = vec![0u8; again];
        // SAFETY: live component; `copy` holds `again` writable bytes.
        let st = unsafe { x::serialize_fmu_state::<M>(self.c, back, copy.as_mut_ptr().cast(), again) };
        assert!(st == fmi2Status::fmi2OK && copy == buf, "a deserialized state re-serializes to other bytes");
        Some(buf)
    }

    /// Reads every variable of the model with its own type (when readable).
    fn read_all(&mut self) {
        for v in M::INFO.variables {
            let vr = [v.value_reference];
            // SAFETY: live component; arrays of one element.
            let st = unsafe {
                match v.base_type() {
                    BaseType::Real => x::get_real::<M>(self.c, vr.as_ptr(), 1, &mut 0.0),
                    BaseType::Integer => x::get_integer::<M>(self.c, vr.as_ptr(), 1, &mut 0),
                    BaseType::Boolean => x::get_boolean::<M>(self.c, vr.as_ptr(), 1, &mut 0),
                    BaseType::String => fmi2Status::fmi2OK,
                }
            };
            assert_eq!(st, fmi2Status::fmi2OK, "fmi2Get of '{}' failed in a readable state", v.name);
        }
    }

    /// One get/set call with fuzzed arguments (`kind`: 0 Real, 1 Integer, 2 Boolean, 3 String).
    fn values(&mut self, b: &mut Bytes, kind: u8, set: bool) {
        let flags = b.u8();
        let (null_vr, null_values) = (flags & 0x11 == 0x11, flags & 0x22 == 0x22);
        let mut n = b.count();
        if flags & 0xC0 == 0xC0 && (null_vr || null_values) {
            n = usize::MAX >> (flags & 7);
        }
        let m = n.min(MAX_VALUES);
        let vrs: Vec<u32> = (0..m).map(|_| b.vr::<M>()).collect();
        let mut reals: Vec<f64> = (0..m).map(|_| if set { b.real() } else { 0.0 }).collect();
        let mut ints: Vec<i32> =
            (0..m).map(|_| if set { if kind == 2 { b.c_bool() } else { b.int() } } else { 0 }).collect();
        let mut strs: Vec<fmi2String> = (0..m).map(|_| STRINGS[b.u8() as usize % STRINGS.len()].as_ptr()).collect();
        if n != m && !(null_vr && null_values) {
            // A huge count needs NULL arrays: real ones would be too short.
            return;
        }
        let vp = if null_vr { ptr::null() } else { vrs.as_ptr() };
        let name = ["fmi2Real", "fmi2Integer", "fmi2Boolean", "fmi2String"][kind as usize % 4];
        self.checked(name, |_, c| {
            // SAFETY: live component; every non-NULL array holds `n` elements
            // (n == m unless both arrays are NULL); string entries are static.
            unsafe {
                match (kind % 4, set) {
                    (0, false) => {
                        x::get_real::<M>(c, vp, n, if null_values { ptr::null_mut() } else { reals.as_mut_ptr() })
                    }
                    (0, true) => x::set_real::<M>(c, vp, n, if null_values { ptr::null() } else { reals.as_ptr() }),
                    (1, false) => {
                        x::get_integer::<M>(c, vp, n, if null_values { ptr::null_mut() } else { ints.as_mut_ptr() })
                    }
                    (1, true) => x::set_integer::<M>(c, vp, n, if null_values { ptr::null() } else { ints.as_ptr() }),
                    (2, false) => {
                        x::get_boolean::<M>(c, vp, n, if null_values { ptr::null_mut() } else { ints.as_mut_ptr() })
                    }
                    (2, true) => x::set_boolean::<M>(c, vp, n, if null_values { ptr::null() } else { ints.as_ptr() }),
                    (_, false) => {
                        x::get_string::<M>(c, vp, n, if null_values { ptr::null_mut() } else { strs.as_mut_ptr() })
                    }
                    (_, true) => x::set_string::<M>(c, vp, n, if null_values { ptr::null() } else { strs.as_ptr() }),
                }
            }
        });
    }

    /// A communication point: usually the instance time, else near or far off it.
    fn point(&mut self, b: &mut Bytes) -> f64 {
        let t = self.peek().time;
        match b.u8() {
            0..=191 => t,
            192..=199 => t + 1e-13,
            200..=207 => t - 1e-13,
            208..=215 => t + 2e-9 * t.abs().max(1.0),
            216..=223 => t + 0.01,
            _ => b.real(),
        }
    }

    fn step_size(&mut self, b: &mut Bytes) -> f64 {
        match b.u8() {
            k @ 0..=199 => STEPS[k as usize % STEPS.len()],
            _ => b.real(),
        }
    }

    fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        if (LONG_STEP..1e7).contains(&h) {
            if self.long_step_done {
                return fmi2Status::fmi2Discard;
            }
            self.long_step_done = true;
        }
        let before = self.peek();
        // SAFETY: live component; plain values.
        let st = self.checked("fmi2DoStep", |_, c| unsafe { x::do_step::<M>(c, t, h, FMI2_TRUE) });
        if st == fmi2Status::fmi2OK {
            let after = self.peek();
            assert_eq!(
                after.time.to_bits(),
                (t + h).to_bits(),
                "fmi2DoStep({t}, {h}) from {} gave time {}",
                before.time,
                after.time
            );
        }
        st
    }

    /// Re-instantiates with fuzzed arguments; falls back to correct ones so the
    /// sequence goes on.
    fn reinstantiate(&mut self, b: &mut Bytes) {
        // SAFETY: the component is live and freed once; every state it handed
        // out is freed with it (the pointers kept here are stale from now on).
        unsafe { x::free_instance::<M>(self.c) };
        let old = self.c;
        self.c = ptr::null_mut();
        let len = b.u8() as usize % 8;
        let raw_name: Vec<u8> = b.take(len).iter().copied().filter(|&c| c != 0).collect();
        let name = CString::new(raw_name).unwrap_or_default();
        let flags = b.u8();
        let kind = match b.u8() {
            0..=199 => fmi2Type::fmi2CoSimulation as c_int,
            200..=239 => fmi2Type::fmi2ModelExchange as c_int,
            _ => b.u32() as c_int,
        };
        let guid = match b.u8() % 8 {
            0..=4 => Guid::Own,
            5 => Guid::Null,
            6 => Guid::Other(c"{00000000-0000-0000-0000-000000000000}".into()),
            _ => {
                let mut g = self.guid.as_bytes().to_vec();
                let at = b.u8() as usize % g.len().max(1);
                if let Some(c) = g.get_mut(at) {
                    *c = if *c == b'0' { b'1' } else { b'0' };
                }
                Guid::Other(CString::new(g).unwrap_or_default())
            }
        };
        let resources: [Option<&CStr>; 6] = [
            Some(c"file:///tmp/res%20x"),
            None,
            Some(c"http://host/r"),
            Some(c"file://far/x"),
            Some(c"file:/%zz"),
            Some(c"relative"),
        ];
        let res = resources[b.u8() as usize % resources.len()];
        let callbacks = [1, 1, 1, 0, 2][flags as usize % 5];
        let c = self.instantiate(
            if flags & 0x20 != 0 { None } else { Some(&name) },
            kind,
            guid,
            res,
            callbacks,
            flags & 0x40 != 0,
        );
        self.c = if c.is_null() {
            let c = self.instantiate(Some(c"again"), fmi2Type::fmi2CoSimulation as c_int, Guid::Own, None, 1, false);
            assert!(!c.is_null(), "a correct fmi2Instantiate failed after a refused one");
            c
        } else {
            c
        };
        if flags & 0x80 != 0 {
            // A master's stale pointer: the old component freed again once a
            // new instance exists. It must be refused and leave the new one be.
            let before = self.peek();
            // SAFETY: undefined behaviour in FMI 2.0 in general; this layer
            // recognises the just-freed instance (it is quarantined) without
            // reading freed memory, which is what is checked.
            unsafe { x::free_instance::<M>(old) };
            assert_ne!(old, self.c, "a new instance got the address of a just-freed one");
            assert!(self.peek() == before, "a second free of an old component changed the new instance");
        }
    }

    /// Calls with a NULL or fake component: refused, nothing touched.
    fn foreign_component(&mut self, b: &mut Bytes) {
        let fake_bits: *mut u64 = self.fake.as_mut_ptr();
        let c: fmi2Component = if b.bool() { ptr::null_mut() } else { fake_bits.cast() };
        let vr = [0u32];
        let mut v = [0.0f64];
        let mut s: fmi2FMUstate = ptr::null_mut();
        let which = b.u8() % 8;
        // SAFETY: `c` is NULL or points to 8 KiB of zeros whose first u64 is not
        // any model's tag, so the layer refuses it after reading the tag only;
        // all other pointers are valid for their stated lengths.
        let st = unsafe {
            match which {
                0 => x::do_step::<M>(c, 0.0, 0.01, FMI2_TRUE),
                1 => x::get_real::<M>(c, vr.as_ptr(), 1, v.as_mut_ptr()),
                2 => x::set_real::<M>(c, vr.as_ptr(), 1, v.as_ptr()),
                3 => x::get_fmu_state::<M>(c, &mut s),
                4 => x::reset::<M>(c),
                5 => x::terminate::<M>(c),
                6 => {
                    x::free_instance::<M>(c);
                    fmi2Status::fmi2Error
                }
                _ => x::set_debug_logging::<M>(c, FMI2_TRUE, 0, ptr::null()),
            }
        };
        assert_eq!(st, fmi2Status::fmi2Error, "a NULL or foreign component was not refused");
        assert!(s.is_null() && self.fake.iter().all(|&w| w == 0), "a foreign component was written to");
    }

    /// One fuzzed call.
    fn op(&mut self, b: &mut Bytes) {
        let code = b.u8();
        match code % 32 {
            0 => {
                let on = b.c_bool();
                let k = b.u8();
                let cats: Vec<fmi2String> =
                    (0..k % 4).map(|_| CATEGORIES[b.u8() as usize % CATEGORIES.len()].as_ptr()).collect();
                let mut with_null = cats.clone();
                with_null.push(ptr::null());
                let (p, n) = match k >> 6 {
                    0 | 1 => (cats.as_ptr(), cats.len()),
                    2 => (with_null.as_ptr(), with_null.len()),
                    _ => (ptr::null(), cats.len() + 1),
                };
                // SAFETY: live component; `p` is NULL or holds `n` entries, each a
                // static string or NULL.
                self.checked("fmi2SetDebugLogging", |_, c| unsafe { x::set_debug_logging::<M>(c, on, n, p) });
            }
            1 => {
                let (td, tol, start, sd, stop) = (b.c_bool(), b.real(), b.real(), b.c_bool(), b.real());
                // SAFETY: live component; plain values.
                self.checked("fmi2SetupExperiment", |_, c| unsafe {
                    x::setup_experiment::<M>(c, td, tol, start, sd, stop)
                });
            }
            2 => {
                // SAFETY: live component, no other argument.
                self.checked("fmi2EnterInitializationMode", |_, c| unsafe { x::enter_initialization_mode::<M>(c) });
            }
            3 => {
                // SAFETY: live component, no other argument.
                self.checked("fmi2ExitInitializationMode", |_, c| unsafe { x::exit_initialization_mode::<M>(c) });
            }
            4 => {
                // SAFETY: live component, no other argument.
                self.checked("fmi2Terminate", |_, c| unsafe { x::terminate::<M>(c) });
            }
            5 => {
                // SAFETY: live component, no other argument.
                self.checked("fmi2Reset", |_, c| unsafe { x::reset::<M>(c) });
            }
            6..=13 => self.values(b, (code % 32 - 6) / 2, code % 2 == 1),
            14 => {
                let mut s = if b.bool() { ptr::null_mut() } else { self.pick_state(b) };
                let null = b.u8() == 255;
                let st = self.checked("fmi2GetFMUstate", |_, c| {
                    let out: *mut fmi2FMUstate = if null { ptr::null_mut() } else { &mut s };
                    // SAFETY: live component; `out` is NULL or a valid variable.
                    unsafe { x::get_fmu_state::<M>(c, out) }
                });
                if st == fmi2Status::fmi2OK {
                    self.remember_state(s);
                }
            }
            15 => {
                let s = self.pick_state(b);
                // SAFETY: live component; `s` is passed by value and must be
                // checked by the layer before any use.
                let st = self.checked("fmi2SetFMUstate", |_, c| unsafe { x::set_fmu_state::<M>(c, s) });
                if st == fmi2Status::fmi2OK && self.peek().phase != Phase::Instantiated {
                    self.read_all();
                }
            }
            16 => {
                let mut s = self.pick_state(b);
                let null = b.u8() == 255;
                self.checked("fmi2FreeFMUstate", |_, c| {
                    let out: *mut fmi2FMUstate = if null { ptr::null_mut() } else { &mut s };
                    // SAFETY: live component; `out` is NULL or a valid variable.
                    unsafe { x::free_fmu_state::<M>(c, out) }
                });
            }
            17 => {
                let s = self.pick_state(b);
                let slack = b.u8() as i8 / 32;
                let null_size = b.u8() == 255;
                if let Some(blob) = self.serialize(s, slack, null_size) {
                    self.remember_blob(blob);
                }
            }
            18 => {
                let how = b.u8();
                let mut bytes = match self.blobs.len() {
                    0 => Vec::new(),
                    n => self.blobs[how as usize % n].clone(),
                };
                match how >> 5 {
                    0 => {}
                    1 | 2 => {
                        let at = b.u32() as usize;
                        if !bytes.is_empty() {
                            let len = bytes.len();
                            bytes[at % len] ^= 1 << (b.u8() % 8);
                        }
                    }
                    3 => bytes.truncate(b.u32() as usize % (bytes.len() + 1)),
                    4 => {
                        // A payload edit with a correct frame, to reach the decoder.
                        let mut payload = x::framing::payload(&bytes).map(<[u8]>::to_vec).unwrap_or_default();
                        let at = b.u32() as usize;
                        if !payload.is_empty() {
                            let len = payload.len();
                            payload[at % len] = b.u8();
                        }
                        bytes = x::framing::frame(&guid_str(&self.guid), &payload);
                    }
                    5 => {
                        let len = b.u8() as usize;
                        bytes = x::framing::frame(&guid_str(&self.guid), b.take(len));
                    }
                    _ => {
                        let len = b.u8() as usize;
                        bytes = b.take(len).to_vec();
                    }
                }
                let into = if b.bool() { ptr::null_mut() } else { self.pick_state(b) };
                let (st, s) = self.deserialize(&bytes, into);
                if st == fmi2Status::fmi2OK {
                    self.accepted(s);
                }
            }
            19 => {
                // SAFETY: live component; the arrays are not part of the layer's
                // signature (directional derivatives are not provided).
                self.checked("fmi2GetDirectionalDerivative", |_, c| unsafe { x::get_directional_derivative::<M>(c) });
            }
            20 => {
                let n = b.count();
                // SAFETY: live component; only the count is passed.
                self.checked("fmi2SetRealInputDerivatives", |_, c| unsafe { x::set_real_input_derivatives::<M>(c, n) });
            }
            21 => {
                let n = b.count();
                // SAFETY: live component; only the count is passed.
                self.checked("fmi2GetRealOutputDerivatives", |_, c| unsafe {
                    x::get_real_output_derivatives::<M>(c, n)
                });
            }
            22 | 28 | 29 => {
                let t = self.point(b);
                let h = self.step_size(b);
                self.do_step(t, h);
            }
            23 => {
                // SAFETY: live component, no other argument.
                self.checked("fmi2CancelStep", |_, c| unsafe { x::cancel_step::<M>(c) });
            }
            24 => {
                let which = b.u8();
                let kind = if which & 0x80 != 0 { b.u32() as c_int } else { (which & 3) as c_int };
                let null = which & 0x40 != 0;
                self.checked("fmi2Get*Status", |_, c| {
                    let (mut st, mut r, mut i, mut s): (fmi2StatusC, f64, i32, fmi2String) = (0, 0.0, 0, ptr::null());
                    // SAFETY: live component; each out-pointer is NULL or valid.
                    unsafe {
                        match (which >> 3) % 5 {
                            0 => x::get_status::<M, _>(
                                c,
                                "fmi2GetStatus",
                                kind,
                                if null { ptr::null_mut() } else { &mut st },
                                x::status::status,
                            ),
                            1 => x::get_status::<M, _>(
                                c,
                                "fmi2GetRealStatus",
                                kind,
                                if null { ptr::null_mut() } else { &mut r },
                                x::status::real,
                            ),
                            2 => x::get_status::<M, _>(
                                c,
                                "fmi2GetIntegerStatus",
                                kind,
                                if null { ptr::null_mut() } else { &mut i },
                                x::status::integer,
                            ),
                            3 => x::get_status::<M, _>(
                                c,
                                "fmi2GetBooleanStatus",
                                kind,
                                if null { ptr::null_mut() } else { &mut i },
                                x::status::boolean,
                            ),
                            _ => x::get_status::<M, _>(
                                c,
                                "fmi2GetStringStatus",
                                kind,
                                if null { ptr::null_mut() } else { &mut s },
                                x::status::string,
                            ),
                        }
                    }
                });
            }
            25 => self.reinstantiate(b),
            26 => self.foreign_component(b),
            _ => {
                // Several steps at once, to reach late times and states.
                let n = b.u8() % 32;
                let h = self.step_size(b);
                for _ in 0..n {
                    let t = self.peek().time;
                    if self.do_step(t, h) != fmi2Status::fmi2OK {
                        break;
                    }
                }
            }
        }
    }

    /// A state the layer accepted from bytes: restoring it works, and from
    /// there the instance can be read and (when stepping) stepped.
    fn accepted(&mut self, s: fmi2FMUstate) {
        // SAFETY: live component; `s` is a live state it just handed out.
        let st = self.checked("fmi2SetFMUstate", |_, c| unsafe { x::set_fmu_state::<M>(c, s) });
        assert_eq!(st, fmi2Status::fmi2OK, "an accepted deserialized state cannot be restored");
        let phase = self.peek().phase;
        if phase != Phase::Instantiated {
            self.read_all();
        }
        if phase == Phase::StepComplete {
            for _ in 0..3 {
                let t = self.peek().time;
                if self.do_step(t, 0.01) != fmi2Status::fmi2OK {
                    break;
                }
            }
        }
    }
}

impl<M: Model> Drop for Harness<M> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: the component is live and freed once, with all its states;
            // `env` (a field) is dropped only after this.
            unsafe { x::free_instance::<M>(self.c) };
        }
    }
}

/// Interprets `data` as a sequence of FMI calls on one instance of `M`
/// (instantiated first; the first byte's low bit turns logging on).
pub fn calls<M: Model>(data: &[u8]) {
    let mut b = Bytes { data };
    let mut h = Harness::<M>::new(b.bool());
    let mut n = 0;
    while !b.is_empty() && n < MAX_CALLS {
        h.op(&mut b);
        n += 1;
    }
}

/// Feeds `data[1..]` to `fmi2DeSerializeFMUstate` of an instance of `M` that
/// `data[0]` puts into a phase (bits 0-1: instantiated, initialization mode,
/// stepping, error); bit 2 frames the bytes as a payload with a correct header
/// and checksum, so the decoder and the model's state check are reached. An
/// accepted state is restored, read, stepped and serialized again; a refused
/// one must leave the instance as it was, and restoring a saved state
/// continues from there.
pub fn deserialize<M: Model>(data: &[u8]) {
    let mut b = Bytes { data };
    let flags = b.u8();
    let rest = b.take(usize::MAX);
    let mut h = Harness::<M>::new(false);
    let c = h.c;
    // SAFETY (this block): live component; plain values.
    unsafe {
        if flags & 3 >= 1 {
            x::setup_experiment::<M>(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0);
            x::enter_initialization_mode::<M>(c);
        }
        if flags & 3 >= 2 {
            x::exit_initialization_mode::<M>(c);
            x::do_step::<M>(c, 0.0, 0.01, FMI2_TRUE);
        }
        if flags & 3 == 3 {
            x::do_step::<M>(c, 1.0, 0.01, FMI2_TRUE);
        }
    }
    let mut saved = ptr::null_mut();
    // SAFETY: live component; `saved` is a valid out-variable.
    assert_eq!(unsafe { x::get_fmu_state::<M>(c, &mut saved) }, fmi2Status::fmi2OK);
    let framed;
    let bytes = if flags & 4 != 0 {
        framed = x::framing::frame(&guid_str(&h.guid), rest);
        &framed[..]
    } else {
        rest
    };
    let (st, s) = h.deserialize(bytes, ptr::null_mut());
    if st == fmi2Status::fmi2OK {
        h.accepted(s);
        if let Some(again) = h.serialize(s, 0, false) {
            assert!(again.len() > 16);
        }
    } else {
        // Refused (checked: logged, unchanged); restoring the saved state continues.
        // SAFETY: live component; `saved` is a live state of it.
        assert_eq!(unsafe { x::set_fmu_state::<M>(c, saved) }, fmi2Status::fmi2OK);
        if h.peek().phase == Phase::StepComplete {
            let t = h.peek().time;
            assert_eq!(h.do_step(t, 0.01), fmi2Status::fmi2OK, "stepping after a restored state failed");
        }
    }
}

/// Real serialized states of `M` in several phases (instantiated,
/// initialization mode, stepping at a few times, terminated, error), for seed
/// corpora of the `deserialize` target.
pub fn sample_states<M: Model>() -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    let mut h = Harness::<M>::new(false);
    let c = h.c;
    let mut take = |h: &mut Harness<M>| {
        let mut s = ptr::null_mut();
        // SAFETY: live component; `s` is a valid out-variable.
        assert_eq!(unsafe { x::get_fmu_state::<M>(h.c, &mut s) }, fmi2Status::fmi2OK);
        if let Some(blob) = h.serialize(s, 0, false) {
            out.push(blob);
        }
    };
    take(&mut h);
    // SAFETY (this block): live component; plain values.
    unsafe {
        x::setup_experiment::<M>(c, FMI2_FALSE, 0.0, 0.0, FMI2_TRUE, 150.0);
        x::enter_initialization_mode::<M>(c);
    }
    take(&mut h);
    // SAFETY: live component.
    unsafe { x::exit_initialization_mode::<M>(c) };
    let mut t = 0.0;
    for n in [1, 99, 4900, 1000] {
        for _ in 0..n {
            // SAFETY: live component; plain values.
            unsafe { x::do_step::<M>(c, t, 0.01, FMI2_TRUE) };
            t += 0.01;
        }
        take(&mut h);
    }
    // SAFETY (this block): live component; plain values.
    unsafe { x::terminate::<M>(c) };
    take(&mut h);
    // SAFETY: live component; a refused call puts it into the error state.
    unsafe { x::do_step::<M>(c, t, 0.01, FMI2_TRUE) };
    take(&mut h);
    out
}

/// Encodings of typical call sequences for the `fmi_calls` target (without
/// the model-selecting first byte): a normal run with state save and restore,
/// misuse at every phase, and serialize / deserialize round trips.
pub fn sample_call_sequences() -> Vec<Vec<u8>> {
    // Opcodes of `Harness::op`.
    const SETUP: u8 = 1;
    const ENTER: u8 = 2;
    const EXIT: u8 = 3;
    const TERMINATE: u8 = 4;
    const RESET: u8 = 5;
    const GET_REAL: u8 = 6;
    const SET_REAL: u8 = 7;
    const GET_STATE: u8 = 14;
    const SET_STATE: u8 = 15;
    const FREE_STATE: u8 = 16;
    const SERIALIZE: u8 = 17;
    const DESERIALIZE: u8 = 18;
    const STEP: u8 = 22;
    const STEPS: u8 = 30;
    let init = [SETUP, 0, 0, 0, 0, 0, ENTER, SET_REAL, 0, 2, 1, 2, 4, 5, EXIT];
    let mut seqs = Vec::new();
    let mut run = vec![1u8];
    run.extend(init);
    run.extend([STEPS, 63, 0, GET_REAL, 0, 3, 1, 2, 3, GET_STATE, 1, SERIALIZE, 0, 0, 0, STEPS, 20, 1]);
    run.extend([SET_STATE, 0, DESERIALIZE, 0, 1, SET_STATE, 1, FREE_STATE, 0, 0, STEP, 0, 0, TERMINATE, RESET]);
    seqs.push(run);
    let mut misuse = vec![0u8, STEP, 0, 0, EXIT, RESET, ENTER, STEP, 0, 0, RESET];
    misuse.extend(init);
    misuse.extend([STEP, 255, 20, 0, RESET, SET_REAL, 0, 1, 200, 22, 0, 0, 0, 0, 0, 0, 0xf8, 0x7f, GET_STATE, 1]);
    misuse.extend([TERMINATE, STEP, 0, 0, SET_STATE, 0, RESET, 26, 1, 0, 25, 3, b'a', b'b', b'c', 0, 0, 0, 0, 0]);
    seqs.push(misuse);
    let mut states = vec![0u8];
    states.extend(init);
    states.extend([GET_STATE, 1, SERIALIZE, 0, 0, 0, DESERIALIZE, 0x20, 7, 0, 0, 0, 3, 1]);
    states.extend([DESERIALIZE, 0x80, 9, 0, 0, 0, 77, 1, DESERIALIZE, 0xA0, 4, 1, 2, 3, 4, 1, STEPS, 10, 0]);
    seqs.push(states);
    seqs
}
