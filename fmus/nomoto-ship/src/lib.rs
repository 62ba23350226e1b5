//! The NomotoShip FMU: the library file is named after its modelIdentifier.
fmi2::export_fmu!(fmu_interface::NomotoShipFmu);
