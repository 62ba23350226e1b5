//! A small dlopen harness of the FMI 3.0 C API, for the tests of the FMI 3.0
//! export layer (the battery, the fuzz target, the leak check): it loads the
//! library of an FMI 3.0 archive, resolves the 75 functions as their types in
//! [`fmi2::abi3`], and wraps one instance with a log callback that records
//! every message. It is no importer: no modelDescription semantics beyond the
//! instantiation token and the list of variables.

use std::ffi::{CStr, CString, c_void};
use std::io::Read;
use std::path::Path;
use std::ptr;
use std::sync::Mutex;

use fmi2::abi3::Functions;
use fmi2::types3::*;

/// A variable of the modelDescription: name, value reference, FMI 3.0 type
/// element (`Float64`, `Int32`, `Boolean`) and causality.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Var3 {
    /// name.
    pub name: String,
    /// valueReference.
    pub vr: u32,
    /// The element: Float64, Int32 or Boolean.
    pub ty: String,
    /// causality (default local).
    pub causality: String,
    /// variability (default continuous).
    pub variability: String,
}

/// The library of an FMI 3.0 archive, loaded.
pub struct Fmu3 {
    /// The 75 functions.
    pub f: Functions,
    /// The FMI 2.0 functions of the same library (for version-mixing tests).
    pub f2: fmi2::abi::Functions,
    /// The `instantiationToken` of its modelDescription.
    pub token: String,
    /// The modelIdentifier.
    pub id: String,
    /// The variables, in modelDescription order.
    pub vars: Vec<Var3>,
    /// The modelDescription text.
    pub xml: String,
    _lib: libloading::Library,
    _dir: tempfile::TempDir,
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let end = tag[start..].find('"')? + start;
    Some(tag[start..end].replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\""))
}

impl Fmu3 {
    /// Extracts the linux library of the FMI 3.0 archive at `path` and loads it.
    pub fn open(path: &Path) -> Result<Fmu3, String> {
        let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .map_err(|e| format!("modelDescription.xml: {e}"))?
            .read_to_string(&mut xml)
            .map_err(|e| e.to_string())?;
        if !xml.contains("fmiVersion=\"3.0\"") {
            return Err(format!("{} is not an FMI 3.0 archive", path.display()));
        }
        let id = attr(&xml, "modelIdentifier").ok_or("no modelIdentifier")?;
        let token = attr(&xml, "instantiationToken").ok_or("no instantiationToken")?;
        let mut vars = Vec::new();
        let body = xml.split("<ModelVariables>").nth(1).and_then(|s| s.split("</ModelVariables>").next()).unwrap_or("");
        for line in body.lines().map(str::trim) {
            for ty in ["Float64", "Int32", "Boolean"] {
                if let Some(tag) = line.strip_prefix(&format!("<{ty} ")) {
                    let tag = format!(" {tag}");
                    vars.push(Var3 {
                        name: attr(&tag, "name").unwrap_or_default(),
                        vr: attr(&tag, "valueReference").and_then(|v| v.parse().ok()).ok_or("a valueReference")?,
                        ty: ty.into(),
                        causality: attr(&tag, "causality").unwrap_or_else(|| "local".into()),
                        variability: attr(&tag, "variability").unwrap_or_else(|| "continuous".into()),
                    });
                }
            }
        }
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let so = dir.path().join(format!("{id}.so"));
        let mut bytes = Vec::new();
        zip.by_name(&format!("binaries/x86_64-linux/{id}.so"))
            .map_err(|e| format!("binaries/x86_64-linux/{id}.so: {e}"))?
            .read_to_end(&mut bytes)
            .map_err(|e| e.to_string())?;
        std::fs::write(&so, bytes).map_err(|e| e.to_string())?;
        // SAFETY: loading a library runs its initialisers; ours have none but
        // the ELF fini entry of the export layer.
        let lib = unsafe { libloading::Library::new(&so) }.map_err(|e| format!("{}: {e}", so.display()))?;
        // SAFETY: each symbol of these names is the FMI 3.0 function of that
        // name with the standard's signature (the export macro is checked
        // against the same declarations), valid while `lib` is loaded.
        let f = unsafe {
            Functions::resolve(
                |name| {
                    let sym = CString::new(name).map_err(|e| e.to_string())?;
                    lib.get::<*const c_void>(sym.as_bytes_with_nul()).map(|s| *s).map_err(|e| format!("{name}: {e}"))
                },
                |name| format!("{name} is NULL"),
            )
        }?;
        // SAFETY: as above, for the FMI 2.0 functions the same library exports.
        let f2 = unsafe {
            fmi2::abi::Functions::resolve(
                |name| {
                    let sym = CString::new(name).map_err(|e| e.to_string())?;
                    lib.get::<*const c_void>(sym.as_bytes_with_nul()).map(|s| *s).map_err(|e| format!("{name}: {e}"))
                },
                |name| format!("{name} is NULL"),
            )
        }?;
        Ok(Fmu3 { f, f2, token, id, vars, xml, _lib: lib, _dir: dir })
    }

    /// The value reference of the variable named `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.vars.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{}: no variable {name}", self.id)).vr
    }
}

/// One logged message: status, category, text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Message {
    /// The fmi3Status value.
    pub status: i32,
    /// The category.
    pub category: String,
    /// The text.
    pub text: String,
}

/// What the log callback records into (the instance environment points to it).
#[derive(Default)]
pub struct Log(Mutex<Vec<Message>>);

impl Log {
    /// Takes the messages logged so far.
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.0.lock().unwrap_or_else(|e| e.into_inner()))
    }
}

/// The `fmi3LogMessageCallback` of the harness: `env` is a `*const Log`.
///
/// # Safety
/// `env` must be NULL or point to a live [`Log`]; the strings NULL or NUL-terminated.
pub unsafe extern "C" fn log_message(env: *mut c_void, status: fmi3StatusC, category: fmi3String, message: fmi3String) {
    let text = |p: fmi3String| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: non-NULL and NUL-terminated by the FMU's contract.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if env.is_null() {
        return;
    }
    // SAFETY: the environment the harness passed is its live Log.
    let log = unsafe { &*(env as *const Log) };
    let m = Message { status, category: text(category), text: text(message) };
    log.0.lock().unwrap_or_else(|e| e.into_inner()).push(m);
}

/// One FMI 3.0 Co-Simulation instance of an [`Fmu3`], freed on drop.
pub struct Inst3<'a> {
    /// The FMU.
    pub fmu: &'a Fmu3,
    /// The instance (NULL after [`Inst3::free`]).
    pub c: fmi3Instance,
    /// Its log.
    pub log: Box<Log>,
}

/// The out-arguments of `fmi3DoStep`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOut {
    /// eventHandlingNeeded.
    pub event: bool,
    /// terminateSimulation.
    pub terminate: bool,
    /// earlyReturn.
    pub early: bool,
    /// lastSuccessfulTime.
    pub last: f64,
}

impl<'a> Inst3<'a> {
    /// `fmi3InstantiateCoSimulation` with the FMU's token and logging on.
    pub fn new(fmu: &'a Fmu3, name: &str) -> Option<Inst3<'a>> {
        let log = Box::<Log>::default();
        let name = CString::new(name).ok()?;
        let token = CString::new(fmu.token.as_str()).ok()?;
        // SAFETY: valid strings and callback; the environment is the boxed Log,
        // which outlives the instance (dropped after fmi3FreeInstance).
        let c = unsafe {
            (fmu.f.fmi3InstantiateCoSimulation)(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                0,
                1,
                0,
                0,
                ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(log_message),
                None,
            )
        };
        (!c.is_null()).then_some(Inst3 { fmu, c, log })
    }

    /// The messages logged since the last call.
    pub fn take_messages(&self) -> Vec<Message> {
        self.log.take()
    }

    /// `fmi3EnterInitializationMode` (no tolerance).
    pub fn enter_init(&mut self, start: f64, stop: Option<f64>) -> i32 {
        // SAFETY: a live instance of this library.
        unsafe {
            (self.fmu.f.fmi3EnterInitializationMode)(self.c, 0, 0.0, start, stop.is_some() as u8, stop.unwrap_or(0.0))
        }
    }

    /// `fmi3ExitInitializationMode`.
    pub fn exit_init(&mut self) -> i32 {
        // SAFETY: a live instance of this library.
        unsafe { (self.fmu.f.fmi3ExitInitializationMode)(self.c) }
    }

    /// `fmi3DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> (i32, StepOut) {
        let (mut e, mut te, mut er, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        // SAFETY: a live instance; the four out-pointers are valid locals.
        let s = unsafe { (self.fmu.f.fmi3DoStep)(self.c, t, h, 1, &mut e, &mut te, &mut er, &mut last) };
        (s, StepOut { event: e != 0, terminate: te != 0, early: er != 0, last })
    }

    /// `fmi3GetFloat64` of `vrs`.
    pub fn get_f64(&mut self, vrs: &[u32]) -> (i32, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of the given lengths.
        let s = unsafe { (self.fmu.f.fmi3GetFloat64)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    /// `fmi3SetFloat64`.
    pub fn set_f64(&mut self, vrs: &[u32], v: &[f64]) -> i32 {
        // SAFETY: arrays of the given lengths.
        unsafe { (self.fmu.f.fmi3SetFloat64)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }

    /// `fmi3GetInt32`.
    pub fn get_i32(&mut self, vrs: &[u32]) -> (i32, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        // SAFETY: arrays of the given lengths.
        let s = unsafe { (self.fmu.f.fmi3GetInt32)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    /// `fmi3SetInt32`.
    pub fn set_i32(&mut self, vrs: &[u32], v: &[i32]) -> i32 {
        // SAFETY: arrays of the given lengths.
        unsafe { (self.fmu.f.fmi3SetInt32)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }

    /// `fmi3GetBoolean`.
    pub fn get_bool(&mut self, vrs: &[u32]) -> (i32, Vec<bool>) {
        let mut v = vec![0u8; vrs.len()];
        // SAFETY: arrays of the given lengths.
        let s = unsafe { (self.fmu.f.fmi3GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v.iter().map(|b| *b != 0).collect())
    }

    /// `fmi3SetBoolean`.
    pub fn set_bool(&mut self, vrs: &[u32], v: &[bool]) -> i32 {
        let b: Vec<u8> = v.iter().map(|x| *x as u8).collect();
        // SAFETY: arrays of the given lengths.
        unsafe { (self.fmu.f.fmi3SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), b.as_ptr(), b.len()) }
    }

    /// Every variable read with its own type, as bits (for "unchanged" checks);
    /// Err with the status if a read is refused.
    pub fn read_all(&mut self) -> Result<Vec<u64>, i32> {
        let vars = self.fmu.vars.clone();
        let mut out = Vec::with_capacity(vars.len());
        for v in &vars {
            let (status, bits) = match v.ty.as_str() {
                "Float64" => {
                    let (s, x) = self.get_f64(&[v.vr]);
                    (s, x[0].to_bits())
                }
                "Int32" => {
                    let (s, x) = self.get_i32(&[v.vr]);
                    (s, x[0] as u64)
                }
                _ => {
                    let (s, x) = self.get_bool(&[v.vr]);
                    (s, x[0] as u64)
                }
            };
            if status != 0 {
                return Err(status);
            }
            out.push(bits);
        }
        Ok(out)
    }

    /// `fmi3GetFMUState` into a new state.
    pub fn get_state(&mut self) -> (i32, fmi3FMUState) {
        let mut s: fmi3FMUState = ptr::null_mut();
        // SAFETY: a live instance; `s` is a valid out-variable.
        let st = unsafe { (self.fmu.f.fmi3GetFMUState)(self.c, &mut s) };
        (st, s)
    }

    /// `fmi3SetFMUState`.
    // Any pointer may be passed: the FMU must refuse one it did not hand out
    // without dereferencing it (what the tests check), so this is not `unsafe`.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&mut self, s: fmi3FMUState) -> i32 {
        // SAFETY: a live instance; the FMU checks the state pointer.
        unsafe { (self.fmu.f.fmi3SetFMUState)(self.c, s) }
    }

    /// `fmi3FreeFMUState`.
    pub fn free_state(&mut self, mut s: fmi3FMUState) -> i32 {
        // SAFETY: a live instance; `s` is a valid in/out variable.
        unsafe { (self.fmu.f.fmi3FreeFMUState)(self.c, &mut s) }
    }

    /// `fmi3SerializedFMUStateSize` and `fmi3SerializeFMUState`.
    // Any pointer may be passed: the FMU must refuse one it did not hand out
    // without dereferencing it (what the tests check), so this is not `unsafe`.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&mut self, s: fmi3FMUState) -> (i32, Vec<u8>) {
        let mut n = 0usize;
        // SAFETY: a live instance; `n` is a valid out-variable.
        let st = unsafe { (self.fmu.f.fmi3SerializedFMUStateSize)(self.c, s, &mut n) };
        if st != 0 {
            return (st, Vec::new());
        }
        let mut buf = vec![0u8; n];
        // SAFETY: a buffer of n bytes.
        let st = unsafe { (self.fmu.f.fmi3SerializeFMUState)(self.c, s, buf.as_mut_ptr(), n) };
        (st, buf)
    }

    /// `fmi3DeserializeFMUState` into a new state.
    pub fn deserialize(&mut self, bytes: &[u8]) -> (i32, fmi3FMUState) {
        let mut s: fmi3FMUState = ptr::null_mut();
        // SAFETY: a buffer of bytes.len() bytes and a valid out-variable.
        let st = unsafe { (self.fmu.f.fmi3DeserializeFMUState)(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        (st, s)
    }

    /// `fmi3Reset`.
    pub fn reset(&mut self) -> i32 {
        // SAFETY: a live instance of this library.
        unsafe { (self.fmu.f.fmi3Reset)(self.c) }
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> i32 {
        // SAFETY: a live instance of this library.
        unsafe { (self.fmu.f.fmi3Terminate)(self.c) }
    }

    /// `fmi3FreeInstance` now (the drop does nothing afterwards).
    pub fn free(&mut self) {
        if !self.c.is_null() {
            // SAFETY: a live instance, freed once.
            unsafe { (self.fmu.f.fmi3FreeInstance)(self.c) };
            self.c = ptr::null_mut();
        }
    }
}

impl Drop for Inst3<'_> {
    fn drop(&mut self) {
        self.free();
    }
}

/// Calls the function `name` (any of the 70 that take an instance and return
/// a status) on `c` with every pointer NULL, every count 1, every flag false
/// and value reference 0: what a careless master might pass. `None` for the
/// five others (fmi3GetVersion, fmi3FreeInstance, the three instantiations).
///
/// # Safety
/// `c` must be NULL or an instance of the library `f` was resolved from.
pub unsafe fn call_with_null_arguments(f: &Functions, name: &str, c: fmi3Instance) -> Option<i32> {
    // SAFETY: the functions take NULL pointers with a count of 1 as bad input
    // they must refuse (the standard's precondition is on `c` alone).
    Some(unsafe {
        match name {
            "fmi3SetDebugLogging" => (f.fmi3SetDebugLogging)(c, 0, 1, ptr::null()),
            "fmi3EnterInitializationMode" => (f.fmi3EnterInitializationMode)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi3ExitInitializationMode" => (f.fmi3ExitInitializationMode)(c),
            "fmi3EnterEventMode" => (f.fmi3EnterEventMode)(c),
            "fmi3Terminate" => (f.fmi3Terminate)(c),
            "fmi3Reset" => (f.fmi3Reset)(c),
            "fmi3GetFloat32" => (f.fmi3GetFloat32)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetFloat64" => (f.fmi3GetFloat64)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetInt8" => (f.fmi3GetInt8)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetUInt8" => (f.fmi3GetUInt8)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetInt16" => (f.fmi3GetInt16)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetUInt16" => (f.fmi3GetUInt16)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetInt32" => (f.fmi3GetInt32)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetUInt32" => (f.fmi3GetUInt32)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetInt64" => (f.fmi3GetInt64)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetUInt64" => (f.fmi3GetUInt64)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetBoolean" => (f.fmi3GetBoolean)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetString" => (f.fmi3GetString)(c, ptr::null(), 1, ptr::null_mut(), 1),
            "fmi3GetBinary" => (f.fmi3GetBinary)(c, ptr::null(), 1, ptr::null_mut(), ptr::null_mut(), 1),
            "fmi3GetClock" => (f.fmi3GetClock)(c, ptr::null(), 1, ptr::null_mut()),
            "fmi3SetFloat32" => (f.fmi3SetFloat32)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetFloat64" => (f.fmi3SetFloat64)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetInt8" => (f.fmi3SetInt8)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetUInt8" => (f.fmi3SetUInt8)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetInt16" => (f.fmi3SetInt16)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetUInt16" => (f.fmi3SetUInt16)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetInt32" => (f.fmi3SetInt32)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetUInt32" => (f.fmi3SetUInt32)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetInt64" => (f.fmi3SetInt64)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetUInt64" => (f.fmi3SetUInt64)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetBoolean" => (f.fmi3SetBoolean)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetString" => (f.fmi3SetString)(c, ptr::null(), 1, ptr::null(), 1),
            "fmi3SetBinary" => (f.fmi3SetBinary)(c, ptr::null(), 1, ptr::null(), ptr::null(), 1),
            "fmi3SetClock" => (f.fmi3SetClock)(c, ptr::null(), 1, ptr::null()),
            "fmi3GetNumberOfVariableDependencies" => (f.fmi3GetNumberOfVariableDependencies)(c, 0, ptr::null_mut()),
            "fmi3GetVariableDependencies" => (f.fmi3GetVariableDependencies)(
                c,
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                1,
            ),
            "fmi3GetFMUState" => (f.fmi3GetFMUState)(c, ptr::null_mut()),
            "fmi3SetFMUState" => (f.fmi3SetFMUState)(c, ptr::null_mut()),
            "fmi3FreeFMUState" => (f.fmi3FreeFMUState)(c, ptr::null_mut()),
            "fmi3SerializedFMUStateSize" => (f.fmi3SerializedFMUStateSize)(c, ptr::null_mut(), ptr::null_mut()),
            "fmi3SerializeFMUState" => (f.fmi3SerializeFMUState)(c, ptr::null_mut(), ptr::null_mut(), 1),
            "fmi3DeserializeFMUState" => (f.fmi3DeserializeFMUState)(c, ptr::null(), 1, ptr::null_mut()),
            "fmi3GetDirectionalDerivative" => {
                (f.fmi3GetDirectionalDerivative)(c, ptr::null(), 1, ptr::null(), 1, ptr::null(), 1, ptr::null_mut(), 1)
            }
            "fmi3GetAdjointDerivative" => {
                (f.fmi3GetAdjointDerivative)(c, ptr::null(), 1, ptr::null(), 1, ptr::null(), 1, ptr::null_mut(), 1)
            }
            "fmi3EnterConfigurationMode" => (f.fmi3EnterConfigurationMode)(c),
            "fmi3ExitConfigurationMode" => (f.fmi3ExitConfigurationMode)(c),
            "fmi3GetIntervalDecimal" => (f.fmi3GetIntervalDecimal)(c, ptr::null(), 1, ptr::null_mut(), ptr::null_mut()),
            "fmi3GetIntervalFraction" => {
                (f.fmi3GetIntervalFraction)(c, ptr::null(), 1, ptr::null_mut(), ptr::null_mut(), ptr::null_mut())
            }
            "fmi3GetShiftDecimal" => (f.fmi3GetShiftDecimal)(c, ptr::null(), 1, ptr::null_mut()),
            "fmi3GetShiftFraction" => (f.fmi3GetShiftFraction)(c, ptr::null(), 1, ptr::null_mut(), ptr::null_mut()),
            "fmi3SetIntervalDecimal" => (f.fmi3SetIntervalDecimal)(c, ptr::null(), 1, ptr::null()),
            "fmi3SetIntervalFraction" => (f.fmi3SetIntervalFraction)(c, ptr::null(), 1, ptr::null(), ptr::null()),
            "fmi3SetShiftDecimal" => (f.fmi3SetShiftDecimal)(c, ptr::null(), 1, ptr::null()),
            "fmi3SetShiftFraction" => (f.fmi3SetShiftFraction)(c, ptr::null(), 1, ptr::null(), ptr::null()),
            "fmi3EvaluateDiscreteStates" => (f.fmi3EvaluateDiscreteStates)(c),
            "fmi3UpdateDiscreteStates" => (f.fmi3UpdateDiscreteStates)(
                c,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            "fmi3EnterContinuousTimeMode" => (f.fmi3EnterContinuousTimeMode)(c),
            "fmi3CompletedIntegratorStep" => (f.fmi3CompletedIntegratorStep)(c, 0, ptr::null_mut(), ptr::null_mut()),
            "fmi3SetTime" => (f.fmi3SetTime)(c, 0.0),
            "fmi3SetContinuousStates" => (f.fmi3SetContinuousStates)(c, ptr::null(), 1),
            "fmi3GetContinuousStateDerivatives" => (f.fmi3GetContinuousStateDerivatives)(c, ptr::null_mut(), 1),
            "fmi3GetEventIndicators" => (f.fmi3GetEventIndicators)(c, ptr::null_mut(), 1),
            "fmi3GetContinuousStates" => (f.fmi3GetContinuousStates)(c, ptr::null_mut(), 1),
            "fmi3GetNominalsOfContinuousStates" => (f.fmi3GetNominalsOfContinuousStates)(c, ptr::null_mut(), 1),
            "fmi3GetNumberOfEventIndicators" => (f.fmi3GetNumberOfEventIndicators)(c, ptr::null_mut()),
            "fmi3GetNumberOfContinuousStates" => (f.fmi3GetNumberOfContinuousStates)(c, ptr::null_mut()),
            "fmi3EnterStepMode" => (f.fmi3EnterStepMode)(c),
            "fmi3GetOutputDerivatives" => {
                (f.fmi3GetOutputDerivatives)(c, ptr::null(), 1, ptr::null(), ptr::null_mut(), 1)
            }
            "fmi3DoStep" => {
                (f.fmi3DoStep)(c, 0.0, 0.0, 0, ptr::null_mut(), ptr::null_mut(), ptr::null_mut(), ptr::null_mut())
            }
            "fmi3ActivateModelPartition" => (f.fmi3ActivateModelPartition)(c, 0, 0.0),
            _ => return None,
        }
    })
}
