//! Bytes fed to fmi2DeSerializeFMUstate; the first byte chooses the model, the
//! second the instance's phase and whether the bytes get a correct frame. See
//! `fmi2_testkit::fuzzing::deserialize` for the checks.
#![no_main]

use fmu_interface::{CourseControllerFmu, HeadingReferenceFmu, MarinerShipFmu, NomotoShipFmu};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&model, rest)) = data.split_first() else { return };
    match model % 4 {
        0 => fmi2_testkit::fuzzing::deserialize::<NomotoShipFmu>(rest),
        1 => fmi2_testkit::fuzzing::deserialize::<CourseControllerFmu>(rest),
        2 => fmi2_testkit::fuzzing::deserialize::<HeadingReferenceFmu>(rest),
        _ => fmi2_testkit::fuzzing::deserialize::<MarinerShipFmu>(rest),
    }
});
