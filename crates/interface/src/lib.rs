//! The FMI face of each model: its variable table (names, value references,
//! units, start values from the paper scenario) and the mapping of FMI get/set
//! onto the plain types of the `models` crate. One module per FMU; the
//! `fmus/*` cdylibs export these types, and the build script generates each
//! modelDescription.xml from the same tables.

#![forbid(unsafe_code)]

mod course_controller;
mod heading_reference;
mod mariner_ship;
mod nomoto2_ship;
mod nomoto_ship;

pub use course_controller::CourseControllerFmu;
pub use heading_reference::HeadingReferenceFmu;
pub use mariner_ship::MarinerShipFmu;
pub use nomoto_ship::NomotoShipFmu;
pub use nomoto2_ship::Nomoto2ShipFmu;

use fmi2::{Model, ModelInfo};

/// Check of a parameter that must not be zero (a gain the laws divide by).
fn nonzero(v: f64) -> Result<(), String> {
    if v == 0.0 { Err("must not be zero".into()) } else { Ok(()) }
}

/// Version written into every modelDescription (and folded into the GUID).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Author attribute of every modelDescription.
pub const AUTHOR: &str = "helmsman project";

/// Something to do with one model type, for code that must be generic over
/// every FMU of the project (fuzz targets, seed generators, tests).
pub trait ModelVisitor {
    /// What the visit returns.
    type Output;
    /// Called with the model type chosen by [`visit`].
    fn visit<M: Model>(self) -> Self::Output;
}

/// The one list of the project's FMUs: each model type, in a fixed order.
/// The build script packages exactly these (the cdylib of model `FooBar`
/// is the workspace package `fmus/foo-bar`), the master finds them by it,
/// and the test tools iterate it.
macro_rules! registry {
    ($($model:ty),+ $(,)?) => {
        /// The tables of every FMU of the project, in registry order.
        pub fn all() -> [&'static ModelInfo; [$(stringify!($model)),+].len()] {
            [$(&<$model as Model>::INFO),+]
        }

        /// Calls `visitor` with the model type at `index` of [`all`]
        /// (`None` past the end).
        pub fn visit<V: ModelVisitor>(index: usize, visitor: V) -> Option<V::Output> {
            let mut i = 0;
            $(
                if index == i {
                    return Some(visitor.visit::<$model>());
                }
                i += 1;
            )+
            let _ = i;
            None
        }
    };
}

registry!(NomotoShipFmu, CourseControllerFmu, HeadingReferenceFmu, MarinerShipFmu, Nomoto2ShipFmu);

/// The cargo package of the cdylib of a model: `NomotoShip` → `nomoto-ship`.
pub fn package_name(model_identifier: &str) -> String {
    let mut out = String::new();
    for (i, c) in model_identifier.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                out.push('-');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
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

    struct StartsMatch;
    impl ModelVisitor for StartsMatch {
        type Output = ();
        fn visit<M: Model>(self) {
            starts_match::<M>()
        }
    }

    #[test]
    fn start_values_are_the_models_defaults() {
        for i in 0..all().len() {
            visit(i, StartsMatch).unwrap();
        }
        assert!(visit(all().len(), StartsMatch).is_none());
    }

    /// Every settable variable reads back what was set (its start value
    /// perturbed), so no declaration lacks a working setter.
    struct SetGetRoundTrip;
    impl ModelVisitor for SetGetRoundTrip {
        type Output = ();
        fn visit<M: Model>(self) {
            use fmi2::Causality::{Input, Parameter};
            for v in M::INFO.variables.iter().filter(|v| matches!(v.causality, Input | Parameter)) {
                let mut m = M::instantiate();
                let id = M::INFO.model_identifier;
                match v.kind {
                    Kind::Real { start: Some(s), max, .. } => {
                        let x = if max.is_some_and(|hi| s * 0.5 + 0.01 > hi) { s * 0.5 } else { s * 0.5 + 0.01 };
                        m.set_real(v.value_reference, x);
                        assert_eq!(m.get_real(v.value_reference), x, "{id}.{}", v.name);
                    }
                    Kind::Integer { start: Some(s), min, max } => {
                        let x = if max.is_some_and(|hi| s >= hi) { min.unwrap_or(s) } else { s + 1 };
                        m.set_integer(v.value_reference, x);
                        assert_eq!(m.get_integer(v.value_reference), x, "{id}.{}", v.name);
                    }
                    Kind::Boolean { start: Some(s) } => {
                        m.set_boolean(v.value_reference, !s);
                        assert_eq!(m.get_boolean(v.value_reference), !s, "{id}.{}", v.name);
                    }
                    _ => panic!("{id}.{} has no start value", v.name),
                }
            }
        }
    }

    #[test]
    fn every_settable_variable_reads_back_what_was_set() {
        for i in 0..all().len() {
            visit(i, SetGetRoundTrip).unwrap();
        }
    }

    #[test]
    fn package_names_follow_the_model_identifiers() {
        assert_eq!(package_name("NomotoShip"), "nomoto-ship");
        assert_eq!(package_name("Nomoto2Ship"), "nomoto2-ship");
        assert_eq!(package_name("CourseController"), "course-controller");
    }

    /// Every `fmus/*` package is in the registry and the other way round.
    #[test]
    fn the_fmus_folder_matches_the_registry() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fmus");
        let mut dirs: Vec<String> =
            std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        dirs.sort();
        let mut listed: Vec<String> = all().iter().map(|i| package_name(i.model_identifier)).collect();
        listed.sort();
        assert_eq!(dirs, listed);
    }

    #[test]
    fn tables_are_well_formed() {
        for info in all() {
            info.check().unwrap_or_else(|e| panic!("{}: {e}", info.model_identifier));
        }
    }
}
