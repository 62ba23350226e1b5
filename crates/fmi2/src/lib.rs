//! FMI 2.0 Co-Simulation for Rust: the C types, the function-pointer types of
//! the standard's 34 functions (defined once, [`abi`]), an export layer that
//! turns a plain [`Model`] into those functions, the modelDescription writer
//! and an importer; and FMI 3.0 Co-Simulation from the same model: the 75
//! functions of the FMI 3.0 C API ([`abi3`], [`types3`]), exported by the
//! same layer ([`export::fmi3`]) and described by [`describe::model_description_fmi3`]. Every `unsafe` of the project's shipped code lives in this
//! crate.

#[macro_use]
pub mod abi;
pub mod abi3;
pub mod types;
pub mod types3;

pub mod declare;
pub mod export;
#[cfg(feature = "import")]
pub mod import;
pub mod model;

pub mod describe;

pub use model::{
    Causality, DefaultExperiment, Initial, Kind, Model, ModelInfo, Unit, Variability, Variable, Variables, units,
};
