//! Instances on many threads at once: N threads, each with its own instances
//! of the paper scenario's three FMUs, all made from ONE loaded `Fmu` per
//! model, run the scenario concurrently (each thread its own control law, and
//! twice, reusing the instances through fmi2Reset); every trajectory must be
//! bit-identical to a serial run of the same law. And the FMU libraries hold no
//! writable static data of their own but one: the export layer's registry of
//! live instances (a mutex, touched only by fmi2Instantiate and
//! fmi2FreeInstance, so that a second free is recognised without reading freed
//! memory). No model state is shared between instances.

use std::process::Command;
use std::sync::{Arc, Barrier};

use fmi2::import::Fmu;
use helmsman::master::{FmuCache, System};
use helmsman::scenario::{Scenario, Value};

const MODELS: [&str; 3] = ["NomotoShip", "CourseController", "HeadingReference"];

/// Every recorded column at every communication point and the metrics, as bits.
fn run(sys: &mut System, law: i64) -> Vec<u64> {
    let target = sys.resolve("controller.law").unwrap();
    let mut bits = Vec::with_capacity(15001 * 6);
    let m = sys.run(&[(target, Value::Int(law))], |t, row| {
        bits.push(t.to_bits());
        bits.extend(row.iter().map(|v| v.to_bits()));
    });
    let m = m.unwrap_or_else(|e| panic!("law {law}: {e:#}"));
    bits.push(m.yaw_rate_rmse.to_bits());
    bits.push(m.heading_rmse.to_bits());
    bits
}

/// A cache holding the three FMUs, loaded once.
fn loaded() -> (FmuCache, Vec<Fmu>) {
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    let fmus = MODELS.iter().map(|id| cache.get(id, None).unwrap()).collect();
    (cache, fmus)
}

fn concurrent(n: usize) {
    let scenario = Scenario::paper();
    let (cache, fmus) = loaded();
    // The serial reference: each law once, in this thread.
    let serial: Vec<Vec<u64>> = (1..=4)
        .map(|law| {
            let mut c = cache.clone();
            run(&mut System::new(&scenario, &mut c, &[]).unwrap(), law)
        })
        .collect();
    let barrier = Arc::new(Barrier::new(n + 1));
    let handles: Vec<_> = (0..n)
        .map(|k| {
            let (scenario, mut cache, barrier) = (scenario.clone(), cache.clone(), Arc::clone(&barrier));
            std::thread::spawn(move || {
                let mut sys = System::new(&scenario, &mut cache, &[]).unwrap();
                barrier.wait(); // every thread has its instances now
                barrier.wait(); // the main thread has counted them
                let law = (k % 4) as i64 + 1;
                let first = run(&mut sys, law);
                let second = run(&mut sys, law); // reused through fmi2Reset
                (law, first, second)
            })
        })
        .collect();
    barrier.wait();
    for (id, fmu) in MODELS.iter().zip(&fmus) {
        assert_eq!(fmu.live_instances(), n, "{id}: the {n} threads should share this one loaded FMU");
    }
    barrier.wait();
    for (k, h) in handles.into_iter().enumerate() {
        let (law, first, second) = h.join().expect("a thread panicked");
        let want = &serial[law as usize - 1];
        assert!(first == *want, "thread {k} of {n} (law {law}): trajectory differs from the serial run");
        assert!(second == *want, "thread {k} of {n} (law {law}): second run (after reset) differs");
    }
    for fmu in &fmus {
        assert_eq!(fmu.live_instances(), 0);
    }
    println!("{n} threads × 2 runs × 15001 samples: bit-identical to the serial runs of laws 1-3");
}

#[test]
fn four_threads_match_a_serial_run_bit_for_bit() {
    concurrent(4);
}

#[test]
fn eight_threads_match_a_serial_run_bit_for_bit() {
    concurrent(8);
}

/// Symbols of `lib` in writable data sections (.data, .bss, thread-locals),
/// demangled, with their section; and the number of symbols in all.
fn writable_symbols(lib: &std::path::Path) -> (Vec<(String, String)>, usize) {
    let out = Command::new("objdump").arg("-t").arg("-C").arg(lib).output().expect("objdump (binutils) runs");
    assert!(out.status.success(), "objdump -t {}: {}", lib.display(), String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let mut writable = Vec::new();
    let mut total = 0;
    for line in text.lines() {
        // "ADDRESS FLAGS SECTION\tSIZE NAME"
        let Some((left, right)) = line.split_once('\t') else { continue };
        let Some(section) = left.split_whitespace().last() else { continue };
        // "SIZE [.hidden] NAME": visibility is not part of the name (missing
        // this let hidden symbols of our crates slip through).
        let name = right.split_whitespace().skip(1).filter(|w| *w != ".hidden").collect::<Vec<_>>().join(" ");
        total += 1;
        let is_writable = matches!(section, ".data" | ".bss" | ".tdata" | ".tbss")
            || (section.starts_with(".data.") && !section.starts_with(".data.rel.ro"))
            || section.starts_with(".bss.");
        if is_writable && !name.is_empty() {
            writable.push((section.to_string(), name));
        }
    }
    (writable, total)
}

#[test]
fn the_fmu_libraries_have_no_writable_static_data_of_their_own() {
    let ours: Vec<String> = ["fmi2::", "models::", "fmu_interface::"]
        .iter()
        .map(|s| s.to_string())
        .chain(helmsman::fmus::ALL.iter().map(|(id, _)| format!("{id}::")))
        .collect();
    for (id, path) in helmsman::fmus::ALL {
        let fmu = Fmu::open(path).unwrap();
        let (writable, total) = writable_symbols(fmu.binary_path());
        assert!(total > 100, "{id}: the library has only {total} symbols (stripped?), the check would be empty");
        // The detector works: std's own statics (e.g. the panic hook's) are found.
        assert!(writable.iter().any(|(_, n)| n.starts_with("std::")), "{id}: no writable std symbol found");
        let mine: Vec<&(String, String)> =
            writable.iter().filter(|(_, n)| ours.iter().any(|p| n.starts_with(p.as_str()))).collect();
        // The one allowed: the instance registry (see fmi2::export::registry).
        const REGISTRY: &str = "fmi2::export::registry::REGISTRY";
        assert!(mine.iter().any(|(_, n)| n == REGISTRY), "{id}: the instance registry was not found: {mine:?}");
        let others: Vec<_> = mine.iter().filter(|(_, n)| n != REGISTRY).collect();
        assert!(others.is_empty(), "{id}: writable static data of the project's own crates: {others:?}");
        println!(
            "{id}: {total} symbols, {} in writable data, of the project's only the instance registry (std's: {})",
            writable.len(),
            writable.iter().map(|(_, n)| n.as_str()).take(8).collect::<Vec<_>>().join(", ")
        );
    }
}
