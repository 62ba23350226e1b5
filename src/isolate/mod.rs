//! FMU instances in a child process (`isolate = true`), and per-call time
//! limits (`timeout_s`).
//!
//! A [`Unit`] is what the master steps: an in-process [`Instance`] or a
//! [`Remote`] served by `helmsman serve-fmu` over pipes ([`protocol`]). A
//! crash, abort, `fmi2Fatal` or hang of a remote instance ends its child and
//! fails that co-simulation only, with an error naming the instance, the call
//! and the signal or limit; the next run (`fmi2Reset`) starts a new child. An
//! in-process call over its limit can only be reported: a watchdog warns on
//! stderr while it runs, and it fails when (if) it returns.
//!
//! Isolation contains accidents, not malice: the child runs with the user's
//! rights, and the master itself still loads the library once to read it.

mod client;
pub mod protocol;
pub mod server;

use std::fmt;
use std::time::Duration;

use fmi2::import::{CallError, Fmi2Ok, Fmu, Instance, ModelDescription};
use fmi2::types::fmi2Status;

use client::Watchdog;
pub use client::{Remote, SERVE_COMMAND, set_server_executable};
use protocol::Op;

/// What went wrong with an isolated (or time-limited) instance.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// The child process ended: "died of signal 11 (SIGSEGV)", "exited with code 3".
    Died(String),
    /// The call outlived `limit`; the child was killed.
    TimedOut {
        /// The per-call limit.
        limit: Duration,
    },
    /// An in-process call outlived `limit`: reported, not stopped.
    TimedOutInProcess {
        /// The per-call limit.
        limit: Duration,
    },
    /// The child answered something that is not the protocol; it was killed.
    Protocol(String),
    /// The child could not be started, or could not load or instantiate the FMU.
    Startup(String),
    /// No child runs (it failed before, and no reset has replaced it yet).
    Gone(String),
}

/// A failure of an isolated or time-limited instance in one call.
#[derive(Clone, Debug, PartialEq)]
pub struct IsolateError {
    /// The instance's scenario name.
    pub instance: String,
    /// The FMI function in flight, e.g. `"fmi2DoStep"`.
    pub function: &'static str,
    /// The child's process id, if one ran.
    pub pid: Option<u32>,
    /// What happened.
    pub failure: Failure,
}

fn seconds(d: &Duration) -> String {
    format!("{} s", d.as_secs_f64())
}

impl fmt::Display for IsolateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pid = self.pid.map(|p| format!(" (pid {p})")).unwrap_or_default();
        let next = "a new process serves the next run";
        match &self.failure {
            Failure::Died(how) => write!(f, "{}: the isolated FMU process{pid} {how}; {next}", self.function),
            Failure::TimedOut { limit } => write!(
                f,
                "{} did not return within the time limit of {}: the isolated FMU process{pid} was killed; {next}",
                self.function,
                seconds(limit)
            ),
            Failure::TimedOutInProcess { limit } => write!(
                f,
                "{} took longer than the time limit of {}; an in-process FMU can only be reported, not stopped \
                 (isolate it to have the limit kill it)",
                self.function,
                seconds(limit)
            ),
            Failure::Protocol(e) => {
                write!(
                    f,
                    "{}: the isolated FMU process{pid} broke the protocol ({e}) and was killed; {next}",
                    self.function
                )
            }
            Failure::Startup(e) => write!(f, "cannot start the isolated FMU process{pid}: {e}"),
            Failure::Gone(why) => write!(f, "{} not called: no FMU process ({why})", self.function),
        }
    }
}

impl std::error::Error for IsolateError {}

/// The error of a [`Unit`] call.
#[derive(Clone, Debug, PartialEq)]
pub enum UnitError {
    /// The FMU returned a failing status (or the importer refused the call).
    Call(CallError),
    /// The isolated process failed, or a time limit passed.
    Isolated(IsolateError),
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::Call(e) => e.fmt(f),
            UnitError::Isolated(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for UnitError {}

impl From<CallError> for UnitError {
    fn from(e: CallError) -> Self {
        UnitError::Call(e)
    }
}

/// How a co-simulation failed, as `tune` counts it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FailureKind {
    /// The FMU refused a value or a call (`fmi2Error`, `fmi2Discard`), or the
    /// master refused the run.
    Refused,
    /// The FMU returned `fmi2Fatal`.
    Fatal,
    /// The isolated process died (signal, abort, exit) or broke the protocol.
    Crash,
    /// A call passed its time limit.
    Timeout,
}

impl FailureKind {
    /// Every kind, in report order.
    pub const ALL: [FailureKind; 4] =
        [FailureKind::Refused, FailureKind::Fatal, FailureKind::Crash, FailureKind::Timeout];

    /// `refused`, `fatal`, `crash`, `timeout`.
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::Refused => "refused",
            FailureKind::Fatal => "fatal",
            FailureKind::Crash => "crash",
            FailureKind::Timeout => "timeout",
        }
    }

    /// The kind of a failed run's error: found in its chain, else refused.
    pub fn of(e: &anyhow::Error) -> FailureKind {
        e.chain().find_map(|c| c.downcast_ref::<MemberFailure>()).map_or(FailureKind::Refused, |m| m.error.kind())
    }
}

impl UnitError {
    /// How this failure is counted.
    pub fn kind(&self) -> FailureKind {
        match self {
            UnitError::Call(e) if e.status == fmi2Status::fmi2Fatal => FailureKind::Fatal,
            UnitError::Call(_) => FailureKind::Refused,
            UnitError::Isolated(e) => match e.failure {
                Failure::TimedOut { .. } | Failure::TimedOutInProcess { .. } => FailureKind::Timeout,
                _ => FailureKind::Crash,
            },
        }
    }
}

/// A [`UnitError`] with where the master met it ("instance 'ship' at t = 3 s"),
/// kept as a type so campaigns can count failures by kind.
#[derive(Debug)]
pub struct MemberFailure {
    /// Where: instance, time, or the value being set.
    pub context: String,
    /// What.
    pub error: UnitError,
}

impl fmt::Display for MemberFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.context, self.error)
    }
}

impl std::error::Error for MemberFailure {}

/// An in-process instance, with a watchdog when it has a time limit.
pub struct Local {
    inst: Instance,
    name: String,
    limit: Option<(Duration, Watchdog)>,
}

impl Local {
    #[inline]
    fn call(
        &mut self,
        op: Op,
        f: impl FnOnce(&mut Instance) -> Result<Fmi2Ok, CallError>,
    ) -> Result<Fmi2Ok, UnitError> {
        let Some((limit, w)) = &self.limit else {
            return Ok(f(&mut self.inst)?);
        };
        w.watch.arm(op);
        let r = f(&mut self.inst);
        w.watch.disarm();
        if w.take_fired() {
            return Err(UnitError::Isolated(IsolateError {
                instance: self.name.clone(),
                function: op.function(),
                pid: None,
                failure: Failure::TimedOutInProcess { limit: *limit },
            }));
        }
        Ok(r?)
    }
}

/// One FMU instance of a system: in this process, or isolated in a child.
pub enum Unit {
    /// Loaded into the master's process.
    Local(Box<Local>),
    /// Served by a `helmsman serve-fmu` child.
    Remote(Box<Remote>),
}

impl Unit {
    /// Instance `name` of `fmu`, in a child process when `isolate`, with a
    /// per-call wall-clock `timeout` (enforced when isolated, reported when not).
    pub fn new(fmu: &Fmu, name: &str, isolate: bool, timeout: Option<Duration>) -> anyhow::Result<Unit> {
        if isolate {
            return Ok(Unit::Remote(Box::new(Remote::spawn(fmu, name, timeout)?)));
        }
        let inst = fmu.instantiate(name, false)?;
        let limit = timeout.map(|limit| {
            let who = name.to_string();
            let w = Watchdog::start(limit, move |op| {
                eprintln!(
                    "warning: instance '{who}' has been in {} for more than {}; it runs in-process and cannot be \
                     stopped: isolate it (isolate = true, --isolate {who}) to have the limit kill it",
                    op.function(),
                    seconds(&limit)
                );
            });
            (limit, w)
        });
        Ok(Unit::Local(Box::new(Local { inst, name: name.to_string(), limit })))
    }

    /// Whether calls may go straight to the in-process instance (no child
    /// process, no watchdog): the master's stepping loop then uses
    /// [`instance_mut`](Self::instance_mut).
    pub fn is_direct(&self) -> bool {
        matches!(self, Unit::Local(l) if l.limit.is_none())
    }

    /// The in-process instance (None when isolated). Calls made on it bypass
    /// the time limit: only for a unit that [`is_direct`](Self::is_direct).
    #[inline(always)]
    pub fn instance_mut(&mut self) -> Option<&mut Instance> {
        match self {
            Unit::Local(l) => Some(&mut l.inst),
            Unit::Remote(_) => None,
        }
    }

    /// Whether this instance runs in a child process.
    pub fn is_isolated(&self) -> bool {
        matches!(self, Unit::Remote(_))
    }

    /// The instance's model description.
    pub fn model_description(&self) -> &ModelDescription {
        match self {
            Unit::Local(l) => l.inst.model_description(),
            Unit::Remote(r) => r.model_description(),
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::SetupExperiment, |i| i.setup_experiment(tol, start, stop)),
            Unit::Remote(r) => r.setup_experiment(tol, start, stop),
        }
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::EnterInitializationMode, Instance::enter_initialization_mode),
            Unit::Remote(r) => r.simple(Op::EnterInitializationMode),
        }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::ExitInitializationMode, Instance::exit_initialization_mode),
            Unit::Remote(r) => r.simple(Op::ExitInitializationMode),
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::Terminate, Instance::terminate),
            Unit::Remote(r) => r.terminate(),
        }
    }

    /// `fmi2Reset` (an isolated instance whose process failed gets a new one).
    pub fn reset(&mut self) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::Reset, Instance::reset),
            Unit::Remote(r) => r.reset(),
        }
    }

    /// `fmi2DoStep`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64, no_prior: bool) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::DoStep, |i| i.do_step(t, h, no_prior)),
            Unit::Remote(r) => r.do_step(t, h, no_prior),
        }
    }

    /// `fmi2GetReal`.
    #[inline]
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::GetReal, |i| i.get_real(vr, values)),
            Unit::Remote(r) => r.get_real(vr, values),
        }
    }

    /// `fmi2SetReal`.
    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::SetReal, |i| i.set_real(vr, values)),
            Unit::Remote(r) => r.set_real(vr, values),
        }
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::SetInteger, |i| i.set_integer(vr, values)),
            Unit::Remote(r) => r.set_integer(vr, values),
        }
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<Fmi2Ok, UnitError> {
        match self {
            Unit::Local(l) => l.call(Op::SetBoolean, |i| i.set_boolean(vr, values)),
            Unit::Remote(r) => r.set_boolean(vr, values),
        }
    }
}
