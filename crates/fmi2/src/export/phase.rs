//! The lifecycle states of an instance (FMI 2.0 §4.2.4) and the sets of states
//! in which each function may be called, as bit masks so that the check on
//! every call is one AND.

use serde::{Deserialize, Serialize};

/// Lifecycle states of an instance (FMI 2.0 §4.2.4). Steps are synchronous, so
/// `stepInProgress`, `stepFailed` and `stepCanceled` never occur. Each state's
/// discriminant is its bit in the masks below, so the check on every call is
/// one AND.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = INSTANTIATED,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = INIT,
    /// Ready for fmi2DoStep (`stepComplete`).
    StepComplete = STEP,
    /// After fmi2Terminate.
    Terminated = TERMINATED,
    /// After a call returned fmi2Error.
    Error = ERROR,
    /// After a panic: only fmi2FreeInstance is allowed.
    Fatal = FATAL,
}

impl Phase {
    /// The bit of this phase in the masks below.
    #[inline(always)]
    pub(crate) fn bit(self) -> u8 {
        self as u8
    }

    /// The name used in messages, as the chart of FMI 2.0 or (`fmi3`) 3.0 spells it.
    pub(crate) fn name_in(self, fmi3: bool) -> &'static str {
        match self {
            Phase::StepComplete if fmi3 => "step mode",
            p => p.name(),
        }
    }

    /// The name used in messages, as the standard's state chart spells it.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "instantiated",
            Phase::InitializationMode => "initialization mode",
            Phase::StepComplete => "step complete",
            Phase::Terminated => "terminated",
            Phase::Error => "error",
            Phase::Fatal => "fatal",
        }
    }
}

pub(crate) const INSTANTIATED: u8 = 1;
pub(crate) const INIT: u8 = 2;
pub(crate) const STEP: u8 = 4;
pub(crate) const TERMINATED: u8 = 8;
pub(crate) const ERROR: u8 = 16;
pub(crate) const FATAL: u8 = 32;
pub(crate) const ANY_BUT_FATAL: u8 = INSTANTIATED | INIT | STEP | TERMINATED | ERROR;
pub(crate) const READABLE: u8 = INIT | STEP | TERMINATED | ERROR;
pub(crate) const WRITABLE: u8 = INSTANTIATED | INIT | STEP;

/// The names of the phases in `mask`, for "allowed in: …" messages (as FMI
/// 3.0 names them if `fmi3`).
pub(crate) fn phase_names(mask: u8, fmi3: bool) -> String {
    let all = [
        (INSTANTIATED, "instantiated"),
        (INIT, "initialization mode"),
        (STEP, if fmi3 { "step mode" } else { "step complete" }),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_phase_has_its_own_bit() {
        let all = [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::Terminated,
            Phase::Error,
            Phase::Fatal,
        ];
        let bits: u8 = all.iter().fold(0, |m, p| {
            assert_eq!(m & p.bit(), 0, "{p:?} shares a bit");
            m | p.bit()
        });
        assert_eq!(bits, 63);
        assert_eq!(ANY_BUT_FATAL & FATAL, 0);
    }

    #[test]
    fn names_of_masks() {
        assert_eq!(phase_names(STEP | TERMINATED, false), "step complete, terminated");
        assert_eq!(phase_names(STEP | TERMINATED, true), "step mode, terminated");
        assert!(phase_names(0, false).starts_with("none"));
        assert_eq!(Phase::StepComplete.name_in(true), "step mode");
        assert_eq!(Phase::InitializationMode.name(), "initialization mode");
    }
}
