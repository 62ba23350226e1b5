//! The callbacks given to `fmi2Instantiate`, and the per-instance record of the
//! messages an FMU logs.
//!
//! `fmi2CallbackLogger` is variadic; `logger.c` formats the message and calls
//! [`log_sink`], found through the first field of the instance's [`Env`] (the
//! `componentEnvironment`). The sink forwards each message to the `log` facade
//! (target `fmi2::fmu`) and keeps the last [`MESSAGE_CAPACITY`] of them.

use std::collections::VecDeque;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::types::{fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2String};

/// How many messages an instance keeps (older ones are dropped).
pub const MESSAGE_CAPACITY: usize = 64;

/// The `log` target of FMU messages.
pub const LOG_TARGET: &str = "fmi2::fmu";

/// One message an FMU logged.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogMessage {
    /// Its status (a value outside the enumeration is recorded as `fmi2Error`).
    pub status: fmi2Status,
    /// Its category (empty if the FMU passed NULL).
    pub category: String,
    /// The formatted text.
    pub message: String,
}

unsafe extern "C" {
    /// The variadic logger of `logger.c`; `status` is an int on the C side,
    /// which is the ABI of the enum.
    fn fmi2_rs_import_logger(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    /// `calloc`, through `logger.c`.
    fn fmi2_rs_import_calloc(count: usize, size: usize) -> *mut c_void;
    /// `free`, through `logger.c`.
    fn fmi2_rs_import_free(pointer: *mut c_void);
}

/// The signature `logger.c` calls the sink with.
type SinkFn = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// What the FMU's `componentEnvironment` points to: one per instance, at a
/// stable heap address from before `fmi2Instantiate` until after
/// `fmi2FreeInstance`.
#[repr(C)]
pub(crate) struct Env {
    /// Must stay the first field: `logger.c` reads it through the pointer.
    sink: SinkFn,
    /// The callbacks struct passed to `fmi2Instantiate` (an FMU may keep the
    /// pointer, so it lives as long as the instance).
    pub(crate) callbacks: fmi2CallbackFunctions,
    /// The instance name, as passed to `fmi2Instantiate`.
    pub(crate) instance_name: CString,
    name: String,
    /// Number of messages ever logged; the sequence number of the next one.
    logged: AtomicU64,
    /// The last messages with their sequence numbers.
    messages: Mutex<VecDeque<(u64, LogMessage)>>,
}

impl Env {
    /// A new environment on the heap, its `callbacks.componentEnvironment`
    /// pointing to itself. Free it with [`Env::free`].
    pub(crate) fn new_raw(instance_name: CString) -> ptr::NonNull<Env> {
        let logger: fmi2CallbackLogger = fmi2_rs_import_logger;
        let env = Box::new(Env {
            sink: log_sink,
            callbacks: fmi2CallbackFunctions {
                logger: Some(logger),
                allocateMemory: Some(fmi2_rs_import_calloc),
                freeMemory: Some(fmi2_rs_import_free),
                stepFinished: None,
                componentEnvironment: ptr::null_mut(),
            },
            name: instance_name.to_string_lossy().into_owned(),
            instance_name,
            logged: AtomicU64::new(0),
            messages: Mutex::new(VecDeque::with_capacity(MESSAGE_CAPACITY)),
        });
        let raw = ptr::NonNull::from(Box::leak(env));
        // SAFETY: `raw` comes from a live Box that nothing else references yet.
        unsafe { (*raw.as_ptr()).callbacks.componentEnvironment = raw.as_ptr().cast() };
        raw
    }

    /// Frees an environment made by [`Env::new_raw`].
    ///
    /// # Safety
    /// `env` must come from `new_raw`, not be freed yet, and no FMU may use it
    /// any more (the instance is freed, or was never created).
    pub(crate) unsafe fn free(env: ptr::NonNull<Env>) {
        // SAFETY: per the contract, `env` is the unique owner of a leaked Box.
        drop(unsafe { Box::from_raw(env.as_ptr()) });
    }

    fn queue(&self) -> MutexGuard<'_, VecDeque<(u64, LogMessage)>> {
        // A panic while holding the lock cannot leave the queue inconsistent.
        self.messages.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Sequence number the next message will get: take it before a call to
    /// find the messages logged during it.
    #[inline]
    pub(crate) fn mark(&self) -> u64 {
        self.logged.load(Ordering::Acquire)
    }

    /// The counter [`mark`](Self::mark) reads, for a caller that keeps a
    /// pointer to it.
    pub(crate) fn logged(&self) -> &AtomicU64 {
        &self.logged
    }

    /// Texts of the messages logged since `mark`, oldest first.
    pub(crate) fn texts_since(&self, mark: u64) -> Vec<String> {
        self.queue().iter().filter(|(seq, _)| *seq >= mark).map(|(_, m)| m.message.clone()).collect()
    }

    /// Copies of the messages kept.
    pub(crate) fn messages(&self) -> Vec<LogMessage> {
        self.queue().iter().map(|(_, m)| m.clone()).collect()
    }

    /// The messages kept, removing them.
    pub(crate) fn take_messages(&self) -> Vec<LogMessage> {
        self.queue().drain(..).map(|(_, m)| m).collect()
    }

    fn record(&self, raw_status: c_int, category: String, message: String) {
        let status = fmi2Status::from_raw(raw_status).unwrap_or(fmi2Status::fmi2Error);
        let level = match status {
            fmi2Status::fmi2OK => log::Level::Debug,
            fmi2Status::fmi2Pending => log::Level::Info,
            fmi2Status::fmi2Warning | fmi2Status::fmi2Discard => log::Level::Warn,
            fmi2Status::fmi2Error | fmi2Status::fmi2Fatal => log::Level::Error,
        };
        log::log!(target: LOG_TARGET, level, "[{}] {category}: {message}", self.name);
        let mut queue = self.queue();
        // Numbered under the lock, so the numbers follow the queue order.
        let seq = self.logged.fetch_add(1, Ordering::AcqRel);
        if queue.len() >= MESSAGE_CAPACITY {
            queue.pop_front();
        }
        queue.push_back((seq, LogMessage { status, category, message }));
    }
}

/// The callbacks the importer gives an FMU (its C logger, which records every
/// message, and the memory functions), owned on their own: for code that calls
/// an FMU's functions directly through [`Functions`](super::Functions), e.g.
/// test harnesses passing deliberately odd arguments to `fmi2Instantiate`.
///
/// The environment lives at a stable heap address until this value is
/// dropped; every component made with [`CallbackEnv::callbacks`] must be freed
/// before that (the standard requires the callbacks to stay valid for the
/// instance's lifetime).
pub struct CallbackEnv {
    env: ptr::NonNull<Env>,
}

impl CallbackEnv {
    /// A new environment; a NUL in `instance_name` becomes a space.
    pub fn new(instance_name: &str) -> Self {
        let name = CString::new(instance_name.replace('\0', " ")).unwrap_or_default();
        CallbackEnv { env: Env::new_raw(name) }
    }

    fn env(&self) -> &Env {
        // SAFETY: `env` comes from `Env::new_raw` and is freed only in `drop`;
        // only shared references to it exist.
        unsafe { self.env.as_ref() }
    }

    /// The `fmi2CallbackFunctions` to pass to `fmi2Instantiate` (its
    /// `componentEnvironment` is this environment).
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        self.env().callbacks
    }

    /// The instance name this environment was made with, as a C string.
    pub fn instance_name(&self) -> &CStr {
        &self.env().instance_name
    }

    /// Sequence number the next message will get: take it before a call to
    /// find the messages logged during it with [`CallbackEnv::texts_since`].
    pub fn mark(&self) -> u64 {
        self.env().mark()
    }

    /// Texts of the kept messages logged since `mark`, oldest first.
    pub fn texts_since(&self, mark: u64) -> Vec<String> {
        self.env().texts_since(mark)
    }

    /// Copies of the messages kept (the last [`MESSAGE_CAPACITY`]).
    pub fn messages(&self) -> Vec<LogMessage> {
        self.env().messages()
    }
}

impl Drop for CallbackEnv {
    fn drop(&mut self) {
        // SAFETY: made by `Env::new_raw`, freed once here; by the type's
        // contract no live component uses it any more.
        unsafe { Env::free(self.env) };
    }
}

impl std::fmt::Debug for CallbackEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CallbackEnv").field("instance_name", &self.env().name).finish_non_exhaustive()
    }
}

/// A C string as an owned Rust string; NULL is empty, invalid UTF-8 replaced.
///
/// # Safety
/// `s` is NULL or points to a NUL-terminated string.
unsafe fn lossy(s: *const c_char) -> String {
    if s.is_null() {
        String::new()
    } else {
        // SAFETY: non-NULL and NUL-terminated per the contract.
        unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
    }
}

/// Receives every formatted message from `logger.c`.
///
/// # Safety
/// `env` is NULL or the `componentEnvironment` of a live instance; the strings
/// are NULL or NUL-terminated.
unsafe extern "C" fn log_sink(
    env: *mut c_void,
    _instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // No panic may unwind into C; a message lost to a panic is acceptable.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `env` is the Env this instance passed as componentEnvironment;
        // it lives until after fmi2FreeInstance, and is only read through `&`.
        let env = unsafe { &*env.cast::<Env>() };
        // SAFETY: the FMU passes NULL or NUL-terminated strings.
        let (category, message) = unsafe { (lossy(category), lossy(message)) };
        env.record(status, category, message);
    }));
}

/// The `fmi3LogMessageCallback` given to `fmi3InstantiateCoSimulation`: FMI
/// 3.0's logger takes the finished message, so no C shim is needed.
///
/// # Safety
/// `env` is NULL or the `instanceEnvironment` of a live instance (an [`Env`]);
/// the strings are NULL or NUL-terminated.
pub(crate) unsafe extern "C" fn log_message3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the same contract as the sink's; the instance name is unused.
    unsafe { log_sink(env, ptr::null(), status, category, message) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Calls the C logger the way an FMU does, with a format and arguments.
    #[test]
    fn c_logger_formats_and_records() {
        let env = Env::new_raw(CString::new("inst").unwrap());
        // SAFETY: `env` is live until freed below.
        let e = unsafe { env.as_ref() };
        let logger = e.callbacks.logger.unwrap();
        let long = "x".repeat(5000);
        let long_c = CString::new(long.clone()).unwrap();
        // SAFETY: format strings match their arguments; env is the instance's.
        unsafe {
            logger(
                e.callbacks.componentEnvironment,
                c"inst".as_ptr(),
                fmi2Status::fmi2Error,
                c"logStatusError".as_ptr(),
                c"bad value %d for '%s'".as_ptr(),
                42 as c_int,
                c"heading".as_ptr(),
            );
            logger(
                e.callbacks.componentEnvironment,
                c"inst".as_ptr(),
                fmi2Status::fmi2OK,
                ptr::null(),
                c"%s".as_ptr(),
                long_c.as_ptr(),
            );
        }
        let m = e.messages();
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].status, fmi2Status::fmi2Error);
        assert_eq!(m[0].category, "logStatusError");
        assert_eq!(m[0].message, "bad value 42 for 'heading'");
        assert_eq!(m[1].message, long);
        assert_eq!(e.texts_since(1), vec![long]);
        assert_eq!(e.take_messages().len(), 2);
        assert!(e.messages().is_empty());
        // SAFETY: no FMU holds `env`.
        unsafe { Env::free(env) };
    }

    #[test]
    fn keeps_the_last_messages() {
        let env = Env::new_raw(CString::new("inst").unwrap());
        // SAFETY: `env` is live until freed below.
        let e = unsafe { env.as_ref() };
        for i in 0..(MESSAGE_CAPACITY + 10) {
            e.record(1, "c".into(), format!("m{i}"));
        }
        let m = e.messages();
        assert_eq!(m.len(), MESSAGE_CAPACITY);
        assert_eq!(m[0].message, "m10");
        assert_eq!(m[0].status, fmi2Status::fmi2Warning);
        e.record(99, "c".into(), "odd".into());
        assert_eq!(e.messages().last().unwrap().status, fmi2Status::fmi2Error);
        // SAFETY: no FMU holds `env`.
        unsafe { Env::free(env) };
    }
}
