//! Writes the committed seed corpora: `fuzz/seeds/deserialize/` (real
//! serialized states of every model in several phases, as they are and as
//! framed payloads) and `fuzz/seeds/fmi_calls/` (typical call sequences for
//! every model). Run by scripts/fuzz.sh when the folders are missing:
//! `cargo run --release --bin make_seeds` in fuzz/.

use std::path::Path;

use fmu_interface::{CourseControllerFmu, HeadingReferenceFmu, MarinerShipFmu, NomotoShipFmu};

fn write(dir: &Path, name: &str, data: &[u8]) {
    std::fs::write(dir.join(name), data).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()));
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds");
    let (states, calls) = (root.join("deserialize"), root.join("fmi_calls"));
    for d in [&states, &calls] {
        std::fs::create_dir_all(d).unwrap();
    }
    let per_model = [
        ("ship", fmi2::fuzzing::sample_states::<NomotoShipFmu>()),
        ("controller", fmi2::fuzzing::sample_states::<CourseControllerFmu>()),
        ("reference", fmi2::fuzzing::sample_states::<HeadingReferenceFmu>()),
        ("mariner", fmi2::fuzzing::sample_states::<MarinerShipFmu>()),
    ];
    for (m, (name, blobs)) in per_model.iter().enumerate() {
        for (i, blob) in blobs.iter().enumerate() {
            // As they are, into an instance that is stepping (flags 2).
            let mut raw = vec![m as u8, 2];
            raw.extend_from_slice(blob);
            write(&states, &format!("{name}-{i}"), &raw);
        }
    }
    for (i, seq) in fmi2::fuzzing::sample_call_sequences().iter().enumerate() {
        for (m, name) in ["ship", "controller", "reference", "mariner"].iter().enumerate() {
            let mut data = vec![m as u8];
            data.extend_from_slice(seq);
            write(&calls, &format!("{name}-{i}"), &data);
        }
    }
    println!("seeds written to {}", root.display());
}
