//! Bytes as a sequence of FMI calls with arguments against one instance; the
//! first byte chooses the model (NomotoShip, CourseController,
//! HeadingReference, MarinerShip). See `fmi2_testkit::fuzzing::calls` for the checks.
#![no_main]

use fmu_interface::{CourseControllerFmu, HeadingReferenceFmu, MarinerShipFmu, NomotoShipFmu};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&model, rest)) = data.split_first() else { return };
    match model % 4 {
        0 => fmi2_testkit::fuzzing::calls::<NomotoShipFmu>(rest),
        1 => fmi2_testkit::fuzzing::calls::<CourseControllerFmu>(rest),
        2 => fmi2_testkit::fuzzing::calls::<HeadingReferenceFmu>(rest),
        _ => fmi2_testkit::fuzzing::calls::<MarinerShipFmu>(rest),
    }
});
