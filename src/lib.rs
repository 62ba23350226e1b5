//! helmsman: ship course-keeping control as FMI 2.0 co-simulation units.
//!
//! The build script packages the FMUs into `target/fmu/`; this library will
//! hold the co-simulation master, scenarios, metrics and PSO.

/// Where the build script put the packaged FMUs.
pub mod fmus {
    use std::path::PathBuf;

    /// Paths by model identifier, as packaged by build.rs.
    pub const ALL: [(&str, &str); 3] = [
        ("NomotoShip", env!("HELMSMAN_FMU_NOMOTOSHIP")),
        ("CourseController", env!("HELMSMAN_FMU_COURSECONTROLLER")),
        ("HeadingReference", env!("HELMSMAN_FMU_HEADINGREFERENCE")),
    ];

    /// The `.fmu` of a model identifier, e.g. `NomotoShip`.
    pub fn path(model_identifier: &str) -> Option<PathBuf> {
        ALL.iter().find(|(id, _)| *id == model_identifier).map(|(_, p)| PathBuf::from(p))
    }
}
