//! Errors of the importer: [`ImportError`] for opening, parsing, loading and
//! instantiating an FMU, [`CallError`] for a failed call into an instance.

use std::fmt;
use std::io;
use std::path::PathBuf;

use crate::types::fmi2Status;

/// Why an FMU could not be opened, parsed, loaded or instantiated, or a name not
/// resolved. Every variant names the file (or FMU) and the problem.
#[derive(Debug)]
#[non_exhaustive]
pub enum ImportError {
    /// A file system operation failed.
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// What was being done ("read", "create", ...).
        action: &'static str,
        /// The operating system's error.
        source: io::Error,
    },
    /// The file is not a zip archive (an `.fmu` must be one).
    NotAZip {
        /// The file given to [`Fmu::open`](super::Fmu::open).
        path: PathBuf,
    },
    /// The file starts like a zip archive but is truncated or damaged.
    BadZip {
        /// The archive.
        path: PathBuf,
        /// What the zip reader reported.
        reason: String,
    },
    /// An archive entry would be written outside the extraction directory
    /// (zip-slip) or is a symbolic link; the archive is refused.
    UnsafeEntry {
        /// The archive.
        path: PathBuf,
        /// The entry name as stored in the archive.
        entry: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// The archive or its modelDescription exceeds one of the importer's
    /// [`Limits`](super::Limits); nothing of it was run.
    LimitExceeded {
        /// The archive or modelDescription file.
        path: PathBuf,
        /// What was measured, e.g. "the unpacked size".
        what: String,
        /// The limit, with the field of `Limits` that sets it.
        limit: String,
    },
    /// The archive or directory has no `modelDescription.xml` at its top level.
    NoModelDescription {
        /// The FMU.
        path: PathBuf,
    },
    /// `modelDescription.xml` is not well-formed XML.
    Xml {
        /// The modelDescription file.
        file: PathBuf,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column (in characters) of the problem.
        column: usize,
        /// What the XML reader reported.
        message: String,
    },
    /// An element lacks a required attribute.
    MissingAttribute {
        /// The modelDescription file.
        file: PathBuf,
        /// 1-based line of the element.
        line: usize,
        /// The element, e.g. `<ScalarVariable name="x">`.
        element: String,
        /// The missing attribute.
        attribute: &'static str,
    },
    /// An attribute has a value of the wrong form.
    InvalidAttribute {
        /// The modelDescription file.
        file: PathBuf,
        /// 1-based line of the element.
        line: usize,
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
        /// Its value.
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// The modelDescription is well-formed but breaks a rule of FMI 2.0
    /// (no type element, an index out of range, a duplicate name, ...).
    InvalidModelDescription {
        /// The modelDescription file.
        file: PathBuf,
        /// 1-based line, where one applies.
        line: Option<usize>,
        /// The problem.
        message: String,
    },
    /// `fmiVersion` is neither 2.0 nor 3.0.
    NotFmi2 {
        /// The modelDescription file.
        file: PathBuf,
        /// The version found.
        version: String,
    },
    /// The modelDescription declares something this importer cannot drive
    /// (an FMI 3.0 array, clock, Binary or Float32 variable, a structural
    /// parameter, ...); the FMU is refused before its code is loaded.
    Unsupported {
        /// The modelDescription file.
        file: PathBuf,
        /// 1-based line, where one applies.
        line: Option<usize>,
        /// What is not supported.
        message: String,
    },
    /// The FMU does not support Co-Simulation (no `<CoSimulation>` element).
    NoCoSimulation {
        /// The modelDescription file.
        file: PathBuf,
        /// `modelName` of the FMU.
        model: String,
    },
    /// The shared library for this platform is not in the FMU.
    MissingBinary {
        /// The path where it was expected.
        path: PathBuf,
        /// `modelIdentifier` of the FMU (the expected file stem).
        model_identifier: String,
        /// The files that are in the platform's binaries folder.
        found: Vec<String>,
    },
    /// The shared library could not be loaded.
    Load {
        /// The library.
        path: PathBuf,
        /// The dynamic loader's error.
        source: libloading::Error,
    },
    /// The shared library lacks one of the FMI 2.0 functions.
    MissingSymbol {
        /// The library.
        path: PathBuf,
        /// The function not found.
        symbol: &'static str,
        /// The dynamic loader's error.
        source: libloading::Error,
    },
    /// The shared library misbehaves before any instance exists (for example
    /// `fmi2GetVersion` does not return "2.0").
    BadBinary {
        /// The library.
        path: PathBuf,
        /// The problem.
        message: String,
    },
    /// No variable of that name.
    UnknownVariable {
        /// The FMU (modelIdentifier, or modelName).
        model: String,
        /// The name asked for.
        name: String,
        /// Close names that do exist, best first.
        suggestions: Vec<String>,
    },
    /// An argument cannot be passed to C (for example it contains a NUL byte).
    InvalidArgument {
        /// The problem.
        message: String,
    },
    /// `fmi2Instantiate` (or `fmi3InstantiateCoSimulation`) returned NULL.
    Instantiate {
        /// The FMU.
        model: String,
        /// The instance name asked for.
        instance: String,
        /// Messages the FMU logged during the call.
        messages: Vec<String>,
    },
    /// The FMU declares `canBeInstantiatedOnlyOncePerProcess` and an instance
    /// of this loaded library is still alive.
    InstantiatedOnlyOnce {
        /// The FMU.
        model: String,
    },
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, action, source } => write!(f, "cannot {action} '{}': {source}", path.display()),
            Self::NotAZip { path } => write!(f, "'{}' is not a zip archive (an .fmu file must be one)", path.display()),
            Self::BadZip { path, reason } => {
                write!(f, "'{}' is a truncated or damaged zip archive: {reason}", path.display())
            }
            Self::UnsafeEntry { path, entry, reason } => {
                write!(f, "'{}': refusing archive entry '{entry}': {reason}", path.display())
            }
            Self::LimitExceeded { path, what, limit } => {
                write!(f, "'{}': refused: {what} exceeds the importer's limit of {limit}", path.display())
            }
            Self::NoModelDescription { path } => {
                write!(f, "'{}' has no modelDescription.xml at its top level", path.display())
            }
            Self::Xml { file, line, column, message } => {
                write!(f, "{}:{line}:{column}: XML syntax error: {message}", file.display())
            }
            Self::MissingAttribute { file, line, element, attribute } => {
                write!(f, "{}:{line}: {element} lacks the required attribute '{attribute}'", file.display())
            }
            Self::InvalidAttribute { file, line, element, attribute, value, expected } => {
                write!(f, "{}:{line}: {element}: attribute {attribute}=\"{value}\" is not {expected}", file.display())
            }
            Self::InvalidModelDescription { file, line: Some(line), message } => {
                write!(f, "{}:{line}: {message}", file.display())
            }
            Self::InvalidModelDescription { file, line: None, message } => write!(f, "{}: {message}", file.display()),
            Self::NotFmi2 { file, version } => {
                write!(f, "{}: fmiVersion is \"{version}\", this importer reads FMI 2.0 and 3.0", file.display())
            }
            Self::Unsupported { file, line: Some(line), message } => {
                write!(f, "{}:{line}: not supported by this importer: {message}", file.display())
            }
            Self::Unsupported { file, line: None, message } => {
                write!(f, "{}: not supported by this importer: {message}", file.display())
            }
            Self::NoCoSimulation { file, model } => write!(
                f,
                "{}: FMU '{model}' has no <CoSimulation> element (Co-Simulation is not supported by it)",
                file.display()
            ),
            Self::MissingBinary { path, model_identifier, found } => {
                write!(f, "binary '{}' for modelIdentifier '{model_identifier}' is missing", path.display())?;
                if found.is_empty() {
                    write!(f, " (its folder holds no files)")
                } else {
                    write!(f, " (its folder holds: {})", found.join(", "))
                }
            }
            Self::Load { path, source } => {
                write!(f, "cannot load '{}': {source}", path.display())
            }
            Self::MissingSymbol { path, symbol, source } => {
                write!(f, "'{}' does not export the FMI function {symbol}: {source}", path.display())
            }
            Self::BadBinary { path, message } => write!(f, "'{}': {message}", path.display()),
            Self::UnknownVariable { model, name, suggestions } => {
                write!(f, "unknown variable '{name}' in FMU '{model}'")?;
                match suggestions.as_slice() {
                    [] => Ok(()),
                    [one] => write!(f, "; did you mean '{one}'?"),
                    many => write!(f, "; did you mean one of '{}'?", many.join("', '")),
                }
            }
            Self::InvalidArgument { message } => write!(f, "invalid argument: {message}"),
            Self::Instantiate { model, instance, messages } => {
                write!(f, "instantiating FMU '{model}' as '{instance}' returned NULL")?;
                match messages.last() {
                    Some(m) => write!(f, ": {m}"),
                    None => write!(f, " (no message logged)"),
                }
            }
            Self::InstantiatedOnlyOnce { model } => {
                write!(f, "FMU '{model}' can be instantiated only once per process and an instance is alive")
            }
        }
    }
}

impl std::error::Error for ImportError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Load { source, .. } | Self::MissingSymbol { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// A successful FMI call: `fmi2OK`, or `fmi2Warning` (the messages are then in
/// [`Instance::messages`](super::Instance::messages)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fmi2Ok {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning`: the result is usable, but something is not quite right.
    Warning,
}

/// A failed call into an FMU instance: the function returned `fmi2Discard`,
/// `fmi2Error`, `fmi2Fatal` or `fmi2Pending`, or the importer refused to make
/// the call (`refused`: mismatched slice lengths, unknown variable name, ...).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CallError {
    /// The FMI function, e.g. `"fmi2DoStep"`.
    pub function: &'static str,
    /// The status returned (`fmi2Error` when `refused`, and when the FMU
    /// returned a value outside the enumeration).
    pub status: fmi2Status,
    /// The messages the FMU logged during the call, oldest first (at most the
    /// last [`MESSAGE_CAPACITY`](super::MESSAGE_CAPACITY)); for a refused call,
    /// the importer's reason.
    pub messages: Vec<String>,
    /// True when the importer did not call the FMU at all.
    pub refused: bool,
}

impl CallError {
    /// A call the importer refused to make, with the reason.
    pub(crate) fn refused(function: &'static str, reason: String) -> Self {
        Self { function, status: fmi2Status::fmi2Error, messages: vec![reason], refused: true }
    }
}

impl fmt::Display for CallError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.refused {
            write!(f, "{} not called: ", self.function)?;
        } else {
            // The enumerations of FMI 2.0 and 3.0 agree on OK..Fatal; name the caller's.
            let status = format!("{:?}", self.status);
            let status = match self.function.strip_prefix("fmi3") {
                Some(_) => status.replacen("fmi2", "fmi3", 1),
                None => status,
            };
            write!(f, "{} returned {status}: ", self.function)?;
        }
        match self.messages.last() {
            Some(m) => f.write_str(m),
            None => f.write_str("(no message logged)"),
        }
    }
}

impl std::error::Error for CallError {}
