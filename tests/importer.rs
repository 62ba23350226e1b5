//! `fmi2::import` against the project's FMUs and against broken ones made here:
//! each problem is an error naming the file and the problem, never a panic.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use fmi2::import::Fmu;

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("helmsman-importer-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The entries of NomotoShip.fmu.
fn entries() -> Vec<(String, Vec<u8>)> {
    let f = std::fs::File::open(helmsman::fmus::path("NomotoShip").unwrap()).unwrap();
    let mut z = zip::ZipArchive::new(f).unwrap();
    (0..z.len())
        .map(|i| {
            let mut e = z.by_index(i).unwrap();
            let mut data = Vec::new();
            e.read_to_end(&mut data).unwrap();
            (e.name().to_string(), data)
        })
        .collect()
}

fn write_fmu(path: &Path, files: &[(String, Vec<u8>)]) {
    let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, data) in files {
        z.start_file(name.as_str(), zip::write::SimpleFileOptions::default()).unwrap();
        z.write_all(data).unwrap();
    }
    z.finish().unwrap();
}

/// NomotoShip.fmu with `edit` applied to its entries, opened.
fn open_modified(name: &str, edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>)) -> String {
    let mut files = entries();
    edit(&mut files);
    let path = dir().join(name);
    write_fmu(&path, &files);
    match Fmu::open(&path) {
        Ok(f) => match f.instantiate("x", false) {
            Ok(_) => panic!("{name}: a broken FMU loaded and instantiated"),
            Err(e) => e.to_string(),
        },
        Err(e) => e.to_string(),
    }
}

fn replace_xml(files: &mut [(String, Vec<u8>)], f: impl Fn(String) -> String) {
    let md = files.iter_mut().find(|(n, _)| n == "modelDescription.xml").unwrap();
    md.1 = f(String::from_utf8(md.1.clone()).unwrap()).into_bytes();
}

#[test]
fn the_projects_fmus_load_and_share_one_library() {
    for (id, path) in helmsman::fmus::ALL {
        let fmu = Fmu::open(path).unwrap();
        assert_eq!(fmu.model_description().co_simulation.as_ref().unwrap().model_identifier, id);
        let a = fmu.instantiate("a", false).unwrap();
        let b = fmu.instantiate("b", false).unwrap();
        assert_eq!(fmu.live_instances(), 2);
        drop((a, b));
        assert_eq!(fmu.live_instances(), 0);
        let err = fmu.model_description().variable("no_such_variable").unwrap_err().to_string();
        assert!(err.contains("unknown variable 'no_such_variable'") && err.contains(id), "{err}");
    }
}

#[test]
fn broken_archives_are_refused_with_the_file_named() {
    let d = dir();
    let not_zip = d.join("not-a-zip.fmu");
    std::fs::write(&not_zip, b"this is not a zip archive").unwrap();
    let e = Fmu::open(&not_zip).err().unwrap().to_string();
    assert!(e.contains("not-a-zip.fmu"), "{e}");

    let bytes = std::fs::read(helmsman::fmus::path("NomotoShip").unwrap()).unwrap();
    let truncated = d.join("truncated.fmu");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let e = Fmu::open(&truncated).err().unwrap().to_string();
    assert!(e.contains("truncated.fmu"), "{e}");

    let e = Fmu::open(d.join("missing.fmu")).err().unwrap().to_string();
    assert!(e.contains("missing.fmu"), "{e}");
}

#[test]
fn broken_model_descriptions_are_refused_with_the_problem_named() {
    let e = open_modified("no-md.fmu", |f| f.retain(|(n, _)| n != "modelDescription.xml"));
    assert!(e.contains("modelDescription.xml"), "{e}");
    let e =
        open_modified("not-xml.fmu", |f| replace_xml(f, |x| x.replacen("</ModelVariables>", "</ModelVariablez>", 1)));
    assert!(e.contains("no-md.fmu") || e.contains("not-xml.fmu"), "{e}");
    let line: usize = e
        .split("modelDescription.xml:")
        .nth(1)
        .and_then(|r| r.split(':').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    assert!(line > 100, "the line of the bad end tag should be named: {e}");
    let e = open_modified("no-guid.fmu", |f| replace_xml(f, |x| x.replacen(" guid=\"", " guix=\"", 1)));
    assert!(e.contains("guid"), "{e}");
    let e = open_modified("no-vr.fmu", |f| replace_xml(f, |x| x.replacen("valueReference=\"3\"", "", 1)));
    assert!(e.contains("valueReference"), "{e}");
    let e =
        open_modified("fmi1.fmu", |f| replace_xml(f, |x| x.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"", 1)));
    assert!(e.contains("1.0"), "{e}");
    let e = open_modified("other-guid.fmu", |f| {
        replace_xml(f, |x| {
            let start = x.find(" guid=\"{").unwrap() + 8;
            format!("{}00000000{}", &x[..start], &x[start + 8..])
        })
    });
    assert!(e.contains("does not match"), "{e}");
}

#[test]
fn a_missing_binary_or_symbol_is_refused() {
    let e = open_modified("no-binary.fmu", |f| f.retain(|(n, _)| !n.starts_with("binaries/")));
    assert!(e.contains("NomotoShip.so"), "{e}");
    // A real shared library that is not an FMU: the first missing function is named.
    let libm = ["/lib/x86_64-linux-gnu/libm.so.6", "/usr/lib/x86_64-linux-gnu/libm.so.6"]
        .iter()
        .find(|p| Path::new(p).exists())
        .expect("libm is on every Debian machine");
    let data = std::fs::read(libm).unwrap();
    let e = open_modified("wrong-library.fmu", |f| {
        for (n, d) in f.iter_mut() {
            if n.starts_with("binaries/") {
                *d = data.clone();
            }
        }
    });
    assert!(e.contains("fmi2"), "the missing symbol should be named: {e}");
}

#[test]
fn model_descriptions_that_are_not_xml_or_lack_required_attributes_are_refused() {
    type Edit = Box<dyn Fn(String) -> String>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        ("md-empty.fmu", Box::new(|_| String::new()), "modelDescription.xml"),
        ("md-text.fmu", Box::new(|_| "this is not XML at all\n".into()), "modelDescription.xml"),
        ("md-binary.fmu", Box::new(|_| "\u{1}\u{2}PK\u{3}\u{4}<<<>>>".into()), "modelDescription.xml"),
        ("md-cut.fmu", Box::new(|x| x[..x.len() / 2].to_string()), "modelDescription.xml"),
        (
            "md-other-root.fmu",
            Box::new(|_| "<?xml version=\"1.0\"?><html><body/></html>".into()),
            "fmiModelDescription",
        ),
        ("md-no-fmiversion.fmu", Box::new(|x| x.replacen("fmiVersion=\"2.0\"", "", 1)), "fmiVersion"),
        ("md-no-model-name.fmu", Box::new(|x| x.replacen(" modelName=\"", " modelNam=\"", 1)), "modelName"),
        (
            "md-no-model-identifier.fmu",
            Box::new(|x| x.replacen(" modelIdentifier=\"", " modelIdentifiex=\"", 1)),
            "modelIdentifier",
        ),
        (
            "md-no-variable-name.fmu",
            Box::new(|x| x.replacen("<ScalarVariable name=\"", "<ScalarVariable nam=\"", 1)),
            "name",
        ),
        (
            "md-bad-causality.fmu",
            Box::new(|x| x.replacen("causality=\"input\"", "causality=\"sideways\"", 1)),
            "sideways",
        ),
        ("md-bad-number.fmu", Box::new(|x| x.replacen("valueReference=\"1\"", "valueReference=\"one\"", 1)), "one"),
        (
            "md-no-cosimulation.fmu",
            Box::new(|x| {
                let a = x.find("<CoSimulation").unwrap();
                let b = a + x[a..].find("/>").unwrap() + 2;
                format!("{}{}", &x[..a], &x[b..])
            }),
            "Co-Simulation",
        ),
    ];
    for (file, edit, needle) in cases {
        let e = open_modified(file, |f| replace_xml(f, &edit));
        assert!(e.contains(file), "{file}: the error should name the file: {e}");
        assert!(e.contains(needle), "{file}: the error should name the problem ({needle:?}): {e}");
        assert!(!e.contains("panicked"), "{file}: {e}");
        println!("{file}: {e}");
    }
}

#[test]
fn a_binary_lacking_one_function_names_it() {
    // The FMU's own library, with one exported name garbled in its dynamic
    // symbol table (same length, so the file stays a valid ELF library).
    let e = open_modified("one-symbol-missing.fmu", |f| {
        for (n, d) in f.iter_mut() {
            if n.starts_with("binaries/") {
                let at = d.windows(11).position(|w| w == b"fmi2DoStep\0").expect("fmi2DoStep in the library");
                d[at..at + 10].copy_from_slice(b"fmi2DoStup");
            }
        }
    });
    assert!(e.contains("fmi2DoStep") && e.contains("one-symbol-missing.fmu"), "{e}");
}

/// Two initialized NomotoShip instances of one FMI version (2 or 3).
fn two_ships(version: u8) -> (Fmu, fmi2::import::Instance, fmi2::import::Instance) {
    let path = match version {
        2 => helmsman::fmus::path("NomotoShip").unwrap(),
        _ => helmsman::fmus::path3("NomotoShip").unwrap(),
    };
    let fmu = Fmu::open(path).unwrap();
    let mut a = fmu.instantiate("a", false).unwrap();
    let mut b = fmu.instantiate("b", false).unwrap();
    for i in [&mut a, &mut b] {
        i.setup_experiment(None, 0.0, Some(10.0)).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
    }
    (fmu, a, b)
}

/// An `Exchange` makes the same calls as the `Instance` wrappers: ship b
/// steered by ship a's heading and yaw rate (read into scattered slots,
/// written from others after the "master" scales them), for both FMI
/// versions, to the same bits.
#[test]
fn an_exchange_computes_what_the_instance_calls_compute() {
    for version in [2, 3] {
        let (fmu, mut a, mut b) = two_ships(version);
        let vr = |n: &str| fmu.model_description().value_reference(n).unwrap();
        let (heading, yaw_rate, command, disturbance) =
            (vr("heading"), vr("yaw_rate"), vr("rudder_command"), vr("yaw_disturbance"));
        let mut by_hand = Vec::new();
        for k in 0..300 {
            let mut v = [0.0; 2];
            a.get_real(&[heading, yaw_rate], &mut v).unwrap();
            b.set_real(&[command, disturbance], &[-0.5 * v[0], 0.01 * v[1]]).unwrap();
            let mut out = [0.0];
            b.get_real(&[heading], &mut out).unwrap();
            by_hand.push(out[0]);
            a.do_step(k as f64 * 0.01, 0.01, true).unwrap();
            b.do_step(k as f64 * 0.01, 0.01, true).unwrap();
        }
        let (_, mut a2, mut b2) = two_ships(version);
        let mut ex = fmi2::import::Exchange::new(vec![&mut a2, &mut b2], 5);
        let read = ex.push_get(0, &[heading, yaw_rate], &[3, 0]).unwrap();
        let write = ex.push_set(1, &[command, disturbance], &[4, 1]).unwrap();
        let out = ex.push_get(1, &[heading], &[2]).unwrap();
        assert_eq!((read, write, out, ex.len()), (0, 1, 2, 3));
        // The steps are independent: another order, the same bits.
        ex.set_step_order(&[1, 0]).unwrap();
        let mut exchanged = Vec::new();
        for k in 0..300 {
            ex.run(read..write).unwrap();
            let v = ex.values_mut();
            (v[4], v[1]) = (-0.5 * v[3], 0.01 * v[0]);
            ex.run(write..out + 1).unwrap();
            exchanged.push(ex.values()[2]);
            ex.step(k as f64 * 0.01, 0.01).unwrap();
        }
        let bits = |xs: &[f64]| xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&exchanged), bits(&by_hand), "FMI {version}");
        assert!(by_hand[299] != by_hand[0], "the ship turned");
    }
}

/// A refused call of an exchange names the instance and carries the FMU's
/// message; transfers that cannot be built are refused when pushed.
#[test]
fn exchange_errors_name_the_instance_and_the_problem() {
    let (fmu, mut a, mut b) = two_ships(2);
    let command = fmu.model_description().value_reference("rudder_command").unwrap();
    let mut ex = fmi2::import::Exchange::new(vec![&mut a, &mut b], 2);
    let e = ex.push_set(2, &[command], &[0]).unwrap_err();
    assert!(e.to_string().contains("there is no instance 2"), "{e}");
    let e = ex.push_set(1, &[command], &[2]).unwrap_err();
    assert!(e.to_string().contains("slot 2 is beyond the 2 values"), "{e}");
    let e = ex.push_get(1, &[command, command], &[0]).unwrap_err();
    assert!(e.to_string().contains("2 value references but 1 slots"), "{e}");
    let e = ex.push_get(1, &[command, command], &[1, 1]).unwrap_err();
    assert!(e.to_string().contains("two values are read into one slot"), "{e}");
    let set = ex.push_set(1, &[command], &[1]).unwrap();
    ex.values_mut()[1] = f64::NAN;
    let e = ex.run(set..set + 1).unwrap_err();
    assert_eq!(e.member, 1);
    assert_eq!(e.error.function, "fmi2SetReal");
    assert!(e.error.messages.iter().any(|m| m.contains("finite")), "{:?}", e.error.messages);
    let e = ex.step(0.5, 0.01).unwrap_err();
    assert_eq!((e.member, e.error.function), (0, "fmi2DoStep"));
    assert!(e.error.messages.iter().any(|m| m.contains("instance time")), "{:?}", e.error.messages);
    assert!(ex.run(0..5).is_err());
    for order in [&[0, 0][..], &[0], &[0, 2], &[0, 1, 1]] {
        let e = ex.set_step_order(order).unwrap_err();
        assert!(e.to_string().contains("is not an order of the 2 instances"), "{e}");
    }
}

/// Runs of any length (the written-out counts 1–8 and the loop beyond)
/// make exactly the transfers asked for, in order, and stop at the first
/// that fails.
#[test]
fn exchange_runs_of_every_length_make_exactly_their_transfers() {
    let (fmu, mut a, mut b) = two_ships(2);
    let vr = |n: &str| fmu.model_description().value_reference(n).unwrap();
    let (heading, command) = (vr("heading"), vr("rudder_command"));
    let mut expected = [0.0];
    a.get_real(&[heading], &mut expected).unwrap();
    let mut ex = fmi2::import::Exchange::new(vec![&mut a, &mut b], 12);
    for slot in 0..11 {
        assert_eq!(ex.push_get(0, &[heading], &[slot]).unwrap(), slot);
    }
    for n in 0..=11 {
        ex.values_mut().fill(-1.0);
        ex.run(0..n).unwrap();
        let written = ex.values().iter().take_while(|v| **v == expected[0]).count();
        assert_eq!(written, n, "run(0..{n})");
        assert!(ex.values()[n..].iter().all(|v| *v == -1.0), "run(0..{n}) wrote beyond");
    }
    // A refused set in the middle: the transfers before it ran, none after.
    let set = ex.push_set(1, &[command], &[11]).unwrap();
    for slot in 0..3 {
        ex.push_get(0, &[heading], &[slot]).unwrap();
    }
    ex.values_mut().fill(-1.0);
    ex.values_mut()[11] = f64::NAN;
    let e = ex.run(7..set + 4).unwrap_err();
    assert_eq!((e.member, e.error.function), (1, "fmi2SetReal"));
    let v = ex.values();
    assert!(v[..7].iter().all(|x| *x == -1.0) && v[7..11].iter().all(|x| *x == expected[0]), "{v:?}");
}
