//! FMI 2.0 Co-Simulation for Rust: the C types, an export layer that turns a plain
//! [`Model`] into the 34 functions of the standard, the modelDescription writer and
//! an importer. Every `unsafe` of the project lives in this crate.

pub mod types;

pub mod declare;
pub mod export;
#[cfg(feature = "fuzzing")]
pub mod fuzzing;
#[cfg(feature = "import")]
pub mod import;
pub mod model;

pub mod describe;

pub use model::{
    Causality, DefaultExperiment, Initial, Kind, Model, ModelInfo, Unit, Variability, Variable, Variables, units,
};
