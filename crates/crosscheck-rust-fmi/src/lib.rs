//! Cross-tool test crate: see `tests/rust_fmi.rs`. The project's FMUs are
//! loaded with rust-fmi's `fmi` crate (an importer written independently of
//! ours), the paper scenario is stepped with the Gauss-Seidel order of SPEC §8,
//! and the trajectories and modelDescription are compared with the helmsman
//! master and the interface tables. Nothing here is meant to be used as a
//! library.
