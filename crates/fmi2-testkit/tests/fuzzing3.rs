//! The FMI 3.0 fuzzing driver on its seed sequences and on pseudo-random
//! bytes, for every model, in the normal test run (a smoke test of the
//! harness; scripts/fuzz.sh fuzzes for real).

use fmu_interface::ModelVisitor;

struct Calls<'a>(&'a [u8]);

impl ModelVisitor for Calls<'_> {
    type Output = ();
    fn visit<M: fmi2::Model>(self) {
        fmi2_testkit::fuzzing3::calls::<M>(self.0)
    }
}

#[test]
fn seeds_and_random_inputs_keep_every_promise() {
    let n = fmu_interface::all().len();
    for m in 0..n {
        for seq in fmi2_testkit::fuzzing3::sample_call_sequences() {
            fmu_interface::visit(m, Calls(&seq));
        }
    }
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    for i in 0..2000 {
        let len = 16 + (i % 300);
        let data: Vec<u8> = (0..len)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 24) as u8
            })
            .collect();
        fmu_interface::visit(i % n, Calls(&data));
    }
}
