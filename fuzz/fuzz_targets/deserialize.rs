//! Bytes fed to fmi2DeSerializeFMUstate; the first byte chooses the model of
//! the registry (`fmu_interface::all()`, every FMU of the project), the
//! second the instance's phase and whether the bytes get a correct frame. See
//! `fmi2_testkit::fuzzing::deserialize` for the checks.
#![no_main]

use fmu_interface::ModelVisitor;
use libfuzzer_sys::fuzz_target;

struct Deserialize<'a>(&'a [u8]);

impl ModelVisitor for Deserialize<'_> {
    type Output = ();
    fn visit<M: fmi2::Model>(self) {
        fmi2_testkit::fuzzing::deserialize::<M>(self.0)
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&model, rest)) = data.split_first() else { return };
    fmu_interface::visit(model as usize % fmu_interface::all().len(), Deserialize(rest));
});
