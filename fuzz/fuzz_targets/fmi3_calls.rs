//! Bytes as a sequence of FMI 3.0 calls with arguments against one instance;
//! the first byte chooses the model of the registry. See
//! `fmi2_testkit::fuzzing3::calls` for the checks.
#![no_main]

use fmu_interface::ModelVisitor;
use libfuzzer_sys::fuzz_target;

struct Calls<'a>(&'a [u8]);

impl ModelVisitor for Calls<'_> {
    type Output = ();
    fn visit<M: fmi2::Model>(self) {
        fmi2_testkit::fuzzing3::calls::<M>(self.0)
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&model, rest)) = data.split_first() else { return };
    fmu_interface::visit(model as usize % fmu_interface::all().len(), Calls(rest));
});
