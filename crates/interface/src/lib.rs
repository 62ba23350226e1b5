//! The FMI face of each model: its variable table (names, value references,
//! units, start values from the paper scenario) and the mapping of FMI get/set
//! onto the plain types of the `models` crate. One module per FMU; the
//! `fmus/*` cdylibs export these types, and the build script generates each
//! modelDescription.xml from the same tables.

#![forbid(unsafe_code)]

mod course_controller;
mod heading_reference;
mod mariner_ship;
mod nomoto_ship;

pub use course_controller::CourseControllerFmu;
pub use heading_reference::HeadingReferenceFmu;
pub use mariner_ship::MarinerShipFmu;
pub use nomoto_ship::NomotoShipFmu;

use fmi2::{Model, ModelInfo};

/// Check of a parameter that must not be zero (a gain the laws divide by).
fn nonzero(v: f64) -> Result<(), String> {
    if v == 0.0 { Err("must not be zero".into()) } else { Ok(()) }
}

/// Version written into every modelDescription (and folded into the GUID).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Author attribute of every modelDescription.
pub const AUTHOR: &str = "helmsman project";

/// The tables of every FMU of the project.
pub fn all() -> [&'static ModelInfo; 4] {
    [&NomotoShipFmu::INFO, &CourseControllerFmu::INFO, &HeadingReferenceFmu::INFO, &MarinerShipFmu::INFO]
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2::Kind;

    /// A fresh instance reads back every start value of its table, so the table
    /// and the models' defaults (the paper scenario) cannot drift apart.
    fn starts_match<M: Model>() {
        let mut m = M::instantiate();
        for v in M::INFO.variables {
            match v.kind {
                Kind::Real { start: Some(s), .. } => {
                    assert_eq!(m.get_real(v.value_reference), s, "{}.{}", M::INFO.model_identifier, v.name)
                }
                Kind::Integer { start: Some(s), .. } => {
                    assert_eq!(m.get_integer(v.value_reference), s, "{}.{}", M::INFO.model_identifier, v.name)
                }
                Kind::Boolean { start: Some(s) } => {
                    assert_eq!(m.get_boolean(v.value_reference), s, "{}.{}", M::INFO.model_identifier, v.name)
                }
                _ => {}
            }
        }
    }

    #[test]
    fn start_values_are_the_models_defaults() {
        starts_match::<NomotoShipFmu>();
        starts_match::<CourseControllerFmu>();
        starts_match::<HeadingReferenceFmu>();
        starts_match::<MarinerShipFmu>();
    }

    #[test]
    fn tables_are_well_formed() {
        for info in all() {
            info.check().unwrap_or_else(|e| panic!("{}: {e}", info.model_identifier));
        }
    }
}
