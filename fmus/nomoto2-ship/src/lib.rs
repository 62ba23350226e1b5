//! The Nomoto2Ship FMU: the library file is named after its modelIdentifier.
// The library file must be named after the modelIdentifier (FMI 2.0 §2.1).
#![allow(non_snake_case)]
fmi2::export_fmu!(fmu_interface::Nomoto2ShipFmu);
