//! The 34 functions of the FMI 2.0 common and Co-Simulation interface as typed
//! function pointers, resolved once from the loaded library. The types and the
//! table are [`crate::abi`]'s, the one declaration the exporter is checked
//! against too; this module only finds the symbols.
//!
//! Where the C type is an enumeration, the Rust type is an `int` of the same
//! ABI ([`RawStatus`], [`fmi2TypeC`](crate::types::fmi2TypeC),
//! [`fmi2StatusKindC`](crate::types::fmi2StatusKindC)): a foreign library may
//! return, and a test may pass, a value outside the enumeration, and a Rust
//! enum holding such a value would be undefined behaviour. Convert with
//! [`fmi2Status::from_raw`](crate::types::fmi2Status::from_raw) and `as c_int`.

use std::ffi::c_void;
use std::path::Path;

use libloading::Library;

use super::error::ImportError;
pub use crate::abi::Functions;

/// `fmi2Status` as it crosses the ABI (see the module documentation).
pub type RawStatus = crate::types::fmi2StatusC;

/// Resolves every function from `library` (loaded from `path`).
///
/// # Safety
/// `library` must be an FMI 2.0 Co-Simulation library, so that each symbol has
/// the type declared in [`crate::abi`].
pub(crate) unsafe fn load(library: &Library, path: &Path) -> Result<Functions, ImportError> {
    let missing =
        |name: &'static str, source| ImportError::MissingSymbol { path: path.to_path_buf(), symbol: name, source };
    let lookup = |name: &'static str| {
        let mut nul = Vec::with_capacity(name.len() + 1);
        nul.extend_from_slice(name.as_bytes());
        nul.push(0);
        // SAFETY: the symbol's address is copied out as a plain pointer while
        // the library stays loaded (the caller keeps it); it is only turned
        // into a function pointer of its declared type by `resolve`.
        match unsafe { library.get::<*const c_void>(&nul) } {
            Ok(sym) => Ok(*sym),
            Err(source) => Err(missing(name, source)),
        }
    };
    let null = |name: &'static str| ImportError::MissingSymbol {
        path: path.to_path_buf(),
        symbol: name,
        source: libloading::Error::DlSymUnknown,
    };
    // SAFETY: the caller guarantees that every symbol of this library has the
    // signature of fmi2FunctionTypes.h, which `crate::abi` declares.
    unsafe { Functions::resolve(lookup, null) }
}
