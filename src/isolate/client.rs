//! The master's side of an isolated instance: a `helmsman serve-fmu` child,
//! its pipes, and a watchdog that kills it when a call outlives its limit.
//!
//! Calls whose answer the master does not need at once (sets, steps, the
//! initialization calls) are queued and sent with the next call that needs
//! an answer (`fmi2GetReal`, `fmi2Terminate`, `fmi2Reset`): one round trip
//! per communication step for a plant, instead of one per call. Their
//! results are checked, in order, when that answer comes; the first failure
//! is reported, naming its own function.

use std::collections::VecDeque;
use std::io::{BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use fmi2::import::{CallError, Fmi2Ok, Fmu, ModelDescription};
use fmi2::types::fmi2Status;

use super::protocol::{self, KIND_ERROR, KIND_OK, KIND_STARTUP, KIND_WARNING, MAGIC, Op, Reader};
use super::{Failure, IsolateError, UnitError};

/// The subcommand of `helmsman` that serves one FMU instance.
pub const SERVE_COMMAND: &str = "serve-fmu";

static SERVER: OnceLock<PathBuf> = OnceLock::new();

/// Sets the executable that serves isolated instances (a `helmsman` binary);
/// by default the running executable, which is right for `helmsman` itself.
/// A program that uses the library (a test) names the binary here once.
pub fn set_server_executable(path: impl Into<PathBuf>) {
    let _ = SERVER.set(path.into());
}

fn server_executable() -> std::io::Result<PathBuf> {
    match SERVER.get() {
        Some(p) => Ok(p.clone()),
        None => std::env::current_exe(),
    }
}

/// Tells a watchdog thread which call is in flight, and since when.
pub(crate) struct Watch {
    origin: Instant,
    /// 0 when idle, else nanoseconds since `origin` + 1.
    since: AtomicU64,
    op: AtomicU8,
    fired: AtomicBool,
    quit: AtomicBool,
}

impl Watch {
    #[inline]
    pub(crate) fn arm(&self, op: Op) {
        self.op.store(op as u8, Ordering::Relaxed);
        self.since.store(self.origin.elapsed().as_nanos() as u64 + 1, Ordering::Release);
    }

    #[inline]
    pub(crate) fn disarm(&self) {
        self.since.store(0, Ordering::Release);
    }
}

/// A watchdog: a thread that runs `on_expiry(call)` once per call that is
/// still in flight `limit` after it started.
pub(crate) struct Watchdog {
    pub(crate) watch: Arc<Watch>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Watchdog {
    pub(crate) fn start(limit: Duration, on_expiry: impl Fn(Op) + Send + 'static) -> Watchdog {
        let watch = Arc::new(Watch {
            origin: Instant::now(),
            since: AtomicU64::new(0),
            op: AtomicU8::new(0),
            fired: AtomicBool::new(false),
            quit: AtomicBool::new(false),
        });
        let w = Arc::clone(&watch);
        let poll = (limit / 20).clamp(Duration::from_millis(1), Duration::from_millis(50));
        let thread = std::thread::Builder::new().name("fmu-watchdog".into()).spawn(move || {
            let mut reported = 0;
            while !w.quit.load(Ordering::Acquire) {
                std::thread::park_timeout(poll);
                let since = w.since.load(Ordering::Acquire);
                if since == 0 || since == reported {
                    continue;
                }
                let started = w.origin + Duration::from_nanos(since - 1);
                if started.elapsed() >= limit {
                    reported = since;
                    w.fired.store(true, Ordering::Release);
                    on_expiry(Op::from_byte(w.op.load(Ordering::Relaxed)).unwrap_or(Op::DoStep));
                }
            }
        });
        Watchdog { watch, thread: thread.ok() }
    }

    pub(crate) fn fired(&self) -> bool {
        self.watch.fired.load(Ordering::Acquire)
    }

    /// Whether the limit passed since the last call of this, clearing it.
    pub(crate) fn take_fired(&self) -> bool {
        self.watch.fired.swap(false, Ordering::AcqRel)
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.watch.quit.store(true, Ordering::Release);
        if let Some(t) = self.thread.take() {
            t.thread().unpark();
            let _ = t.join();
        }
    }
}

/// One running child process.
struct Proc {
    child: Arc<Mutex<Child>>,
    pid: u32,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
    watchdog: Option<Watchdog>,
}

impl Proc {
    /// Waits (briefly) for the child to end, killing it if it does not.
    fn finish(&mut self, grace: Duration) -> Option<ExitStatus> {
        self.stdin = None;
        let Ok(mut child) = self.child.lock() else { return None };
        let until = Instant::now() + grace;
        loop {
            match child.try_wait() {
                Ok(Some(s)) => return Some(s),
                Ok(None) if Instant::now() < until => std::thread::sleep(Duration::from_millis(1)),
                _ => break,
            }
        }
        let _ = child.kill();
        child.wait().ok()
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        self.watchdog = None;
        self.finish(Duration::from_millis(200));
    }
}

/// An FMU instance served by a child process.
pub struct Remote {
    name: String,
    fmu: Fmu,
    timeout: Option<Duration>,
    proc: Option<Proc>,
    /// Why the last process ended, while no new one runs.
    gone: Option<String>,
    requests: Vec<u8>,
    pending: VecDeque<Op>,
    head: [u8; 2],
    payload: Vec<u8>,
}

impl Remote {
    /// Starts a child serving instance `name` of `fmu` (the master's copy:
    /// the child loads its unpacked folder, so nothing is unzipped twice and
    /// a killed child leaves no files behind).
    pub fn spawn(fmu: &Fmu, name: &str, timeout: Option<Duration>) -> Result<Remote, UnitError> {
        let mut r = Remote {
            name: name.to_string(),
            fmu: fmu.clone(),
            timeout,
            proc: None,
            gone: None,
            requests: Vec::with_capacity(1 << 12),
            pending: VecDeque::with_capacity(64),
            head: [0; 2],
            payload: Vec::with_capacity(1 << 12),
        };
        r.start()?;
        Ok(r)
    }

    /// The description (read by the master, not the child).
    pub fn model_description(&self) -> &ModelDescription {
        self.fmu.model_description()
    }

    /// The child's process id, while one runs.
    pub fn pid(&self) -> Option<u32> {
        self.proc.as_ref().map(|p| p.pid)
    }

    fn error(&self, function: &'static str, failure: Failure, pid: Option<u32>) -> UnitError {
        UnitError::Isolated(IsolateError { instance: self.name.clone(), function, pid, failure })
    }

    fn start(&mut self) -> Result<(), UnitError> {
        const F: &str = "fmi2Instantiate";
        let exe = server_executable().map_err(|e| self.error(F, Failure::Startup(e.to_string()), None))?;
        let mut child = Command::new(&exe)
            .arg(SERVE_COMMAND)
            .arg(self.fmu.unpacked_dir())
            .arg(&self.name)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| self.error(F, Failure::Startup(format!("cannot start {}: {e}", exe.display())), None))?;
        let pid = child.id();
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            let _ = child.kill();
            let _ = child.wait();
            return Err(self.error(F, Failure::Startup("no pipes to the child".into()), Some(pid)));
        };
        let child = Arc::new(Mutex::new(child));
        let watchdog = self.timeout.map(|limit| {
            let c = Arc::clone(&child);
            Watchdog::start(limit, move |_| {
                if let Ok(mut c) = c.lock() {
                    let _ = c.kill();
                }
            })
        });
        self.proc =
            Some(Proc { child, pid, stdin: Some(stdin), stdout: BufReader::with_capacity(1 << 16, stdout), watchdog });
        self.gone = None;
        self.pending.clear();
        self.requests.clear();
        // The greeting: the instance exists, or why not.
        let kind = self.receive(Op::SetupExperiment, F)?;
        match kind {
            KIND_OK => Ok(()),
            KIND_STARTUP => {
                let msg = Reader::new(&self.payload).string().unwrap_or_default();
                self.proc = None;
                Err(self.error(F, Failure::Startup(msg), Some(pid)))
            }
            k => {
                self.proc = None;
                Err(self.error(F, Failure::Protocol(format!("greeting of kind {k}")), Some(pid)))
            }
        }
    }

    /// Reads one response into `head`/`payload`, the watchdog armed for
    /// `op`; a dead or garbled child becomes the error of `function`.
    fn receive(&mut self, op: Op, function: &'static str) -> Result<u8, UnitError> {
        let Some(p) = self.proc.as_mut() else {
            let why = self.gone.clone().unwrap_or_else(|| "no process".into());
            return Err(self.error(function, Failure::Gone(why), None));
        };
        if let Some(w) = &p.watchdog {
            w.watch.arm(op);
        }
        let got = protocol::read_frame(&mut p.stdout, &mut self.head, &mut self.payload);
        if let Some(w) = &p.watchdog {
            w.watch.disarm();
        }
        match got {
            Ok(true) if self.head[0] == MAGIC => Ok(self.head[1]),
            Ok(true) => Err(self.die(function, Some("wrote something that is not a response to its stdout".into()))),
            Ok(false) => Err(self.die(function, None)),
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => Err(self.die(function, None)),
            Err(e) => Err(self.die(function, Some(e.to_string()))),
        }
    }

    /// Ends the child after a failure in `function` and says what happened:
    /// the time limit, a signal, an exit, or a protocol error.
    fn die(&mut self, function: &'static str, protocol_error: Option<String>) -> UnitError {
        let Some(mut p) = self.proc.take() else {
            return self.error(function, Failure::Gone("no process".into()), None);
        };
        let fired = p.watchdog.as_ref().is_some_and(Watchdog::fired);
        p.watchdog = None;
        let grace = if protocol_error.is_some() { Duration::ZERO } else { Duration::from_secs(2) };
        let status = p.finish(grace);
        let pid = Some(p.pid);
        drop(p);
        self.pending.clear();
        self.requests.clear();
        let failure = match (fired, self.timeout, protocol_error) {
            (true, Some(limit), _) => Failure::TimedOut { limit },
            (_, _, Some(e)) => Failure::Protocol(e),
            _ => Failure::Died(status.map(describe_status).unwrap_or_else(|| "ended".into())),
        };
        let e = self.error(function, failure, pid);
        self.gone = Some(e.to_string());
        e
    }

    fn queue(&mut self, op: Op, body: impl FnOnce(&mut Vec<u8>)) -> Result<(), UnitError> {
        if self.proc.is_none() {
            let why = self.gone.clone().unwrap_or_else(|| "no process".into());
            return Err(self.error(op.function(), Failure::Gone(why), None));
        }
        protocol::frame(&mut self.requests, &[op as u8], body);
        self.pending.push_back(op);
        if op == Op::DoStep {
            // Sent at once, so the child steps while the master steps the others.
            self.send()?;
        }
        Ok(())
    }

    /// Writes the queued requests to the child. A broken pipe is not an error
    /// here: the child died during one of the calls already sent, whose
    /// answers (read next) tell which one.
    fn send(&mut self) -> Result<(), UnitError> {
        if let Some(p) = self.proc.as_mut()
            && let Some(w) = p.stdin.as_mut()
            && w.write_all(&self.requests).and_then(|_| w.flush()).is_err()
        {
            p.stdin = None;
        }
        self.requests.clear();
        Ok(())
    }

    /// Sends what is queued and checks every answer in order; the last
    /// answer's payload stays in `payload`. A fatal status ends the child
    /// (its instance cannot be used again).
    fn flush(&mut self) -> Result<Fmi2Ok, UnitError> {
        if self.proc.is_none() {
            return Err(self.error("fmi2?", Failure::Gone("no process".into()), None));
        }
        self.send()?;
        let mut first_error = None;
        let mut last = Fmi2Ok::Ok;
        while let Some(op) = self.pending.pop_front() {
            let kind = match self.receive(op, op.function()) {
                Ok(k) => k,
                Err(e) => return Err(first_error.unwrap_or(e)),
            };
            match kind {
                KIND_OK => last = Fmi2Ok::Ok,
                KIND_WARNING => last = Fmi2Ok::Warning,
                KIND_ERROR => {
                    let e = decode_call_error(op.function(), &self.payload).unwrap_or_else(|m| CallError {
                        function: op.function(),
                        status: fmi2Status::fmi2Error,
                        messages: vec![m],
                        refused: true,
                    });
                    let fatal = e.status == fmi2Status::fmi2Fatal;
                    first_error.get_or_insert(UnitError::Call(e));
                    if fatal {
                        self.proc = None;
                        self.pending.clear();
                        self.gone = Some(format!("instance '{}' returned fmi2Fatal", self.name));
                        break;
                    }
                }
                k => {
                    let e = self.die(op.function(), Some(format!("answer of unknown kind {k}")));
                    return Err(first_error.unwrap_or(e));
                }
            }
        }
        match first_error {
            Some(e) => Err(e),
            None => Ok(last),
        }
    }

    /// Queues `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Result<Fmi2Ok, UnitError> {
        self.queue(Op::SetupExperiment, |o| {
            o.push(u8::from(tol.is_some()));
            o.extend_from_slice(&tol.unwrap_or(0.0).to_bits().to_le_bytes());
            o.extend_from_slice(&start.to_bits().to_le_bytes());
            o.push(u8::from(stop.is_some()));
            o.extend_from_slice(&stop.unwrap_or(0.0).to_bits().to_le_bytes());
        })?;
        Ok(Fmi2Ok::Ok)
    }

    /// Queues a call without arguments.
    pub fn simple(&mut self, op: Op) -> Result<Fmi2Ok, UnitError> {
        self.queue(op, |_| {})?;
        Ok(Fmi2Ok::Ok)
    }

    /// `fmi2Terminate`, waiting for every queued answer.
    pub fn terminate(&mut self) -> Result<Fmi2Ok, UnitError> {
        self.queue(Op::Terminate, |_| {})?;
        self.flush()
    }

    /// `fmi2Reset`; a child that died (or returned fmi2Fatal) is replaced by
    /// a fresh one, whose new instance is in the state a reset gives.
    pub fn reset(&mut self) -> Result<Fmi2Ok, UnitError> {
        if self.proc.is_none() {
            self.start()?;
            return Ok(Fmi2Ok::Ok);
        }
        self.queue(Op::Reset, |_| {})?;
        self.flush()
    }

    /// Queues `fmi2DoStep`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64, no_prior: bool) -> Result<Fmi2Ok, UnitError> {
        self.queue(Op::DoStep, |o| {
            o.extend_from_slice(&t.to_bits().to_le_bytes());
            o.extend_from_slice(&h.to_bits().to_le_bytes());
            o.push(u8::from(no_prior));
        })?;
        Ok(Fmi2Ok::Ok)
    }

    /// `fmi2GetReal`, after every queued call.
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<Fmi2Ok, UnitError> {
        if vr.len() != values.len() {
            return Err(UnitError::Call(CallError {
                function: "fmi2GetReal",
                status: fmi2Status::fmi2Error,
                messages: vec![format!("{} value references but {} values", vr.len(), values.len())],
                refused: true,
            }));
        }
        self.queue(Op::GetReal, |o| protocol::put_vrs(o, vr))?;
        let s = self.flush()?;
        let mut r = Reader::new(&self.payload);
        for v in values.iter_mut() {
            match r.f64() {
                Ok(x) => *v = x,
                Err(e) => return Err(self.die("fmi2GetReal", Some(e.to_string()))),
            }
        }
        Ok(s)
    }

    /// Queues `fmi2SetReal`.
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<Fmi2Ok, UnitError> {
        self.queue(Op::SetReal, |o| {
            protocol::put_vrs(o, vr);
            for v in values.iter().take(vr.len()) {
                o.extend_from_slice(&v.to_bits().to_le_bytes());
            }
        })?;
        Ok(Fmi2Ok::Ok)
    }

    /// Queues `fmi2SetInteger`.
    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<Fmi2Ok, UnitError> {
        self.queue(Op::SetInteger, |o| {
            protocol::put_vrs(o, vr);
            for v in values.iter().take(vr.len()) {
                o.extend_from_slice(&v.to_le_bytes());
            }
        })?;
        Ok(Fmi2Ok::Ok)
    }

    /// Queues `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<Fmi2Ok, UnitError> {
        self.queue(Op::SetBoolean, |o| {
            protocol::put_vrs(o, vr);
            o.extend(values.iter().take(vr.len()).map(|b| u8::from(*b)));
        })?;
        Ok(Fmi2Ok::Ok)
    }
}

fn decode_call_error(function: &'static str, payload: &[u8]) -> Result<CallError, String> {
    let mut r = Reader::new(payload);
    let bad = |e: std::io::Error| format!("garbled error answer: {e}");
    let status = match r.i32().map_err(bad)? {
        0 => fmi2Status::fmi2OK,
        1 => fmi2Status::fmi2Warning,
        2 => fmi2Status::fmi2Discard,
        4 => fmi2Status::fmi2Fatal,
        5 => fmi2Status::fmi2Pending,
        _ => fmi2Status::fmi2Error,
    };
    let refused = r.u8().map_err(bad)? != 0;
    let n = r.count(4).map_err(bad)?;
    let messages = (0..n).map(|_| r.string()).collect::<Result<Vec<_>, _>>().map_err(bad)?;
    Ok(CallError { function, status, messages, refused })
}

/// "signal 11 (SIGSEGV)", "exit code 3", ...
fn describe_status(s: ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = s.signal() {
            return format!("died of signal {sig} ({})", signal_name(sig));
        }
    }
    match s.code() {
        // Windows reports a crash as an NTSTATUS exit code (0xC0000005 ...).
        Some(c) if c < 0 => format!("exited with code {:#010X}", c as u32),
        Some(c) => format!("exited with code {c}"),
        None => "ended".into(),
    }
}

#[cfg(unix)]
fn signal_name(sig: i32) -> &'static str {
    match sig {
        1 => "SIGHUP",
        2 => "SIGINT",
        3 => "SIGQUIT",
        4 => "SIGILL",
        5 => "SIGTRAP",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        13 => "SIGPIPE",
        14 => "SIGALRM",
        15 => "SIGTERM",
        24 => "SIGXCPU",
        31 => "SIGSYS",
        _ => "?",
    }
}
