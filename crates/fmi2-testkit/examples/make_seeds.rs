//! Writes the committed seed corpora of the fuzz targets:
//! `fuzz/seeds/deserialize/` (real serialized states of every model in several
//! phases), `fuzz/seeds/fmi_calls/` and `fuzz/seeds/fmi3_calls/` (typical FMI
//! 2.0 and 3.0 call sequences for every model). A plain program, never built with fuzzing instrumentation;
//! `scripts/fuzz.sh` runs it when the folders are missing:
//!
//!     cargo run --release -p fmi2-testkit --example make_seeds

use std::path::Path;

use fmi2_testkit::fuzzing;
use fmu_interface::ModelVisitor;

fn write(dir: &Path, name: &str, data: &[u8]) {
    std::fs::write(dir.join(name), data).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()));
}

/// The sample states of one model type.
struct SampleStates;
impl ModelVisitor for SampleStates {
    type Output = Vec<Vec<u8>>;
    fn visit<M: fmi2::Model>(self) -> Vec<Vec<u8>> {
        fuzzing::sample_states::<M>()
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds");
    let (states, calls, calls3) = (root.join("deserialize"), root.join("fmi_calls"), root.join("fmi3_calls"));
    for d in [&states, &calls, &calls3] {
        std::fs::create_dir_all(d).unwrap();
    }
    // The order is the fuzz targets' model byte: the registry's.
    let per_model: Vec<(String, Vec<Vec<u8>>)> = fmu_interface::all()
        .iter()
        .enumerate()
        .map(|(i, info)| {
            let states = fmu_interface::visit(i, SampleStates).expect("an index of the registry");
            (fmu_interface::package_name(info.model_identifier), states)
        })
        .collect();
    for (m, (name, blobs)) in per_model.iter().enumerate() {
        for (i, blob) in blobs.iter().enumerate() {
            // As they are, into an instance that is stepping (flags 2).
            let mut raw = vec![m as u8, 2];
            raw.extend_from_slice(blob);
            write(&states, &format!("{name}-{i}"), &raw);
        }
    }
    for (i, seq) in fuzzing::sample_call_sequences().iter().enumerate() {
        for (m, (name, _)) in per_model.iter().enumerate() {
            let mut data = vec![m as u8];
            data.extend_from_slice(seq);
            write(&calls, &format!("{name}-{i}"), &data);
        }
    }
    for (i, seq) in fmi2_testkit::fuzzing3::sample_call_sequences().iter().enumerate() {
        for (m, (name, _)) in per_model.iter().enumerate() {
            let mut data = vec![m as u8];
            data.extend_from_slice(seq);
            write(&calls3, &format!("{name}-{i}"), &data);
        }
    }
    println!("seeds written to {}", root.display());
}
