//! Logging through the importer's `fmi2CallbackLogger`: the declared log
//! categories, which of them are on for an instance, and `fmi2SetDebugLogging`.
//!
//! The logger is a C variadic function, so it is always called with the format
//! `"%s"` and the message as its one argument: a message containing `%` can
//! never be read as a format. A disabled category costs one load and one branch
//! on the hot path; formatting happens only for categories that are on.

use std::ffi::CString;

use super::args::{c_str, slice};
use super::instance::{Instance, call};
use super::phase::ANY_BUT_FATAL;
use crate::model::Model;
use crate::types::*;
use crate::types3::fmi3StatusC;

/// The log categories every FMU declares, with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    ("logStatusWarning", "Messages of calls that return fmi2Warning"),
    ("logStatusDiscard", "Messages of calls that return fmi2Discard"),
    ("logStatusError", "Messages of calls that return fmi2Error (on by default)"),
    ("logStatusFatal", "Messages of calls that return fmi2Fatal (on by default)"),
    ("logCalls", "Every FMI call with its arguments (debug trace)"),
    ("logAll", "All of the above"),
];

/// The categories an instance switches one by one (`logAll` is all of them).
#[derive(Clone, Copy)]
pub(crate) enum Category {
    Warning = 0,
    Discard = 1,
    Error = 2,
    Fatal = 3,
    Calls = 4,
}

/// Number of switchable categories.
pub(crate) const N_CATEGORIES: usize = LOG_CATEGORIES.len() - 1;

/// Which categories are on: `loggingOn` for all, but errors and fatal errors
/// always (a refusal must be explained even to a master that asked for quiet).
pub(crate) fn initial_categories(logging_on: bool) -> [bool; N_CATEGORIES] {
    let mut enabled = [logging_on; N_CATEGORIES];
    enabled[Category::Error as usize] = true;
    enabled[Category::Fatal as usize] = true;
    enabled
}

/// The categories after `fmi2SetDebugLogging(loggingOn = on, names)`: no names
/// switch every category, `logAll` too; an unknown name refuses the whole call.
pub(crate) fn switch_categories(
    current: [bool; N_CATEGORIES],
    on: bool,
    names: &[&str],
) -> Result<[bool; N_CATEGORIES], String> {
    let mut next = current;
    if names.is_empty() {
        next = [on; N_CATEGORIES];
    }
    for name in names {
        match LOG_CATEGORIES.iter().position(|(n, _)| n == name) {
            Some(i) if i == N_CATEGORIES => next = [on; N_CATEGORIES],
            Some(i) => next[i] = on,
            None => {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                return Err(format!("unknown log category '{name}' (known: {})", known.join(", ")));
            }
        }
    }
    Ok(next)
}

impl<M: Model> Instance<M> {
    /// Logs `message()` if the category is on; the check is inlined so a
    /// disabled category costs a load and a branch on the hot path.
    #[inline(always)]
    pub(crate) fn log(&self, status: fmi2Status, category: Category, message: impl FnOnce() -> String) {
        // The category first: off in the common case, one byte decides.
        if self.enabled[category as usize] && (self.logger.is_some() || self.logger3.is_some()) {
            self.emit(status, category, message());
        }
    }

    #[cold]
    #[inline(never)]
    fn emit(&self, status: fmi2Status, category: Category, text: String) {
        let text = text.replace('\0', " ");
        let Ok(text) = CString::new(text) else { return };
        let cat = LOG_CATEGORIES[category as usize].0;
        let Ok(cat) = CString::new(cat) else { return };
        if let Some(logger3) = self.logger3 {
            // SAFETY: the FMI 3.0 logger was supplied by the importer for this
            // instance; both strings are NUL-terminated and outlive the call; the
            // status values 0-4 are the same in FMI 2.0 and 3.0.
            unsafe { logger3(self.env, status as fmi3StatusC, cat.as_ptr(), text.as_ptr()) };
            return;
        }
        let Some(logger) = self.logger else { return };
        // SAFETY: the logger was supplied by the importer for this instance; every
        // argument is a valid NUL-terminated string that outlives the call, and the
        // format "%s" consumes exactly the one string argument passed.
        unsafe { logger(self.env, self.name.as_ptr(), status, cat.as_ptr(), c"%s".as_ptr(), text.as_ptr()) };
    }

    /// Switches the log categories (and with them whether calls are traced).
    pub(crate) fn set_categories(&mut self, enabled: [bool; N_CATEGORIES]) {
        self.enabled = enabled;
        self.tracing = enabled[Category::Calls as usize] && (self.logger.is_some() || self.logger3.is_some());
        self.refresh_gate();
    }

    /// Logs a call with its arguments (category `logCalls`) when calls are traced.
    #[inline(always)]
    pub(crate) fn trace(&self, message: impl FnOnce() -> String) {
        if self.tracing {
            self.log(fmi2Status::fmi2OK, Category::Calls, message);
        }
    }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `c` must be NULL or a live component of this model (the standard's precondition); `categories` must hold `n` strings when non-NULL.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_debug_logging_as::<M>(c, "fmi2SetDebugLogging", logging_on != FMI2_FALSE, n, categories) }
}

/// `fmi2SetDebugLogging` or `fmi3SetDebugLogging` (by `function`).
///
/// # Safety
/// As for [`set_debug_logging`].
pub unsafe fn set_debug_logging_as<M: Model>(
    c: fmi2Component,
    function: &'static str,
    on: bool,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let body = |this: &mut Instance<M>| {
        // SAFETY: the master passes n category strings.
        let cats = unsafe { slice(categories, n, "the categories array")? };
        let mut names = Vec::with_capacity(cats.len());
        for &p in cats {
            // SAFETY: each entry is a NUL-terminated string by contract.
            names.push(unsafe { c_str(p, "a category")? });
        }
        this.set_categories(switch_categories(this.enabled, on, &names)?);
        this.trace(|| format!("{function}(loggingOn={on}, {n} categories)"));
        Ok(fmi2Status::fmi2OK)
    };
    // SAFETY: `c` is forwarded under this function's own contract.
    unsafe { call::<M>(c, function, ANY_BUT_FATAL, body) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_are_always_on() {
        let quiet = initial_categories(false);
        assert_eq!(quiet, [false, false, true, true, false]);
        assert_eq!(initial_categories(true), [true; N_CATEGORIES]);
    }

    #[test]
    fn switching_categories() {
        let quiet = initial_categories(false);
        assert_eq!(switch_categories(quiet, true, &[]).unwrap(), [true; N_CATEGORIES]);
        assert_eq!(switch_categories(quiet, true, &["logCalls"]).unwrap(), [false, false, true, true, true]);
        assert_eq!(switch_categories(quiet, false, &["logAll"]).unwrap(), [false; N_CATEGORIES]);
        assert_eq!(
            switch_categories(quiet, false, &["logStatusError", "logStatusFatal"]).unwrap(),
            [false; N_CATEGORIES]
        );
        let e = switch_categories(quiet, true, &["logCalls", "logNothing"]).unwrap_err();
        assert!(e.contains("unknown log category 'logNothing'") && e.contains("logAll"), "{e}");
    }
}
