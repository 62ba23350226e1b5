//! Test tools for FMUs made with the `fmi2` crate, kept out of the crates that
//! ship (the master and the FMUs never depend on this one):
//!
//! - [`fuzzing`]: safe entry points that drive the export layer of a
//!   [`Model`](fmi2::Model) in-process with arbitrary bytes and check its
//!   promises after every call (the cargo-fuzz targets in `fuzz/` are one line
//!   each), plus the seed corpora they start from; [`fuzzing3`] the same for
//!   the FMI 3.0 functions;
//! - [`probe`]: deliberate misuse of a loaded FMU's C ABI (NULL pointers,
//!   foreign components and states, a wrong GUID, Model Exchange), reporting
//!   raw statuses and what the FMU logged, for the robustness tests;
//! - [`fmi3`]: a small dlopen harness of the FMI 3.0 C API of an FMI 3.0
//!   archive (the tests of the FMI 3.0 export layer; it is no importer).
//!
//! Both call FMI functions through raw pointers, so this crate has `unsafe`
//! code, each block with the reason it is sound; it reaches `fmi2`'s internals
//! only through `fmi2`'s public API ([`fmi2::export::inspect`],
//! [`fmi2::export::framing`], [`fmi2::export::check_serialized`],
//! [`fmi2::import::CallbackEnv`]).

pub mod fmi3;
pub mod fuzzing;
pub mod fuzzing3;
pub mod probe;
