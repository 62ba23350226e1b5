//! helmsman: ship course-keeping control as FMI 2.0 co-simulation units.
//!
//! The build script packages the FMUs into `target/fmu/`. This library holds
//! the co-simulation master that loads them through the FMI C ABI
//! ([`master`]), scenario files ([`scenario`]), PSO tuning ([`pso`]) and plots
//! ([`plot`]); the `helmsman` binary is its command line.

pub mod bench;
pub mod campaign;
pub mod experiment;
pub mod identify;
pub mod isolate;
pub mod master;
pub mod plot;
pub mod pso;
pub mod scenario;
pub mod tune;

/// Where the build script put the packaged FMUs.
pub mod fmus {
    use std::path::PathBuf;

    include!(concat!(env!("OUT_DIR"), "/fmus.rs"));

    /// The `.fmu` of a model identifier, e.g. `NomotoShip`.
    pub fn path(model_identifier: &str) -> Option<PathBuf> {
        ALL.iter().find(|(id, _)| *id == model_identifier).map(|(_, p)| PathBuf::from(p))
    }

    /// The FMI 3.0 `.fmu` of a model identifier: `target/fmu/fmi3/<Model>.fmu`.
    pub fn path3(model_identifier: &str) -> Option<PathBuf> {
        path(model_identifier).map(|_| dir().join("fmi3").join(format!("{model_identifier}.fmu")))
    }

    /// The folder holding them (`target/fmu`).
    pub fn dir() -> PathBuf {
        PathBuf::from(ALL[0].1).parent().map(PathBuf::from).unwrap_or_default()
    }
}
