//! Writes `target/fmu/CourseKeeping.ssp`: the paper scenario (SPEC §4) as an SSP
//! 1.0 archive, `SystemStructure.ssd` plus `resources/<Model>.fmu` of the three
//! FMUs, for any SSP importer (fmpy's `simulate_ssp`, libcosim's
//! `CosimExecution.from_ssp_file`).
//!
//! Everything but the wiring comes from the variable tables the FMUs are built
//! from: one connector per input and output (type and unit), one SSV parameter
//! set per component holding every parameter's start value (which is the paper
//! scenario), the units, and the DefaultExperiment (0–150 s; the 0.01 s step as
//! libcosim's fixed-step annotation, since SSP 1.0 has no step size). The
//! connections are those of `Scenario::paper()` (src/scenario.rs); the
//! cross-tool test checks the two against each other.
//!
//! libcosim reads the SSD with boost::property_tree, which sees namespace
//! prefixes literally and namespace declarations as attributes: hence the fixed
//! prefixes `ssd:`, `ssc:`, `ssv:`, `osp:`, `oms:`, all declared on the root element, and
//! no attribute on the elements whose children it iterates.

use std::collections::BTreeSet;
use std::io::Cursor;
use std::path::Path;

use fmi2::{Causality, Kind, ModelInfo, Unit, Variable};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

/// File name of the archive in the FMU folder.
pub const ARCHIVE: &str = "CourseKeeping.ssp";

/// The components: (instance name, modelIdentifier), as in `Scenario::paper()`.
const COMPONENTS: [(&str, &str); 3] =
    [("ship", "NomotoShip"), ("controller", "CourseController"), ("reference", "HeadingReference")];

/// The connections of `Scenario::paper()`: (element, output) → (element, input).
const CONNECTIONS: [(&str, &str, &str, &str); 7] = [
    ("reference", "heading_desired", "controller", "heading_desired"),
    ("reference", "yaw_rate_desired", "controller", "yaw_rate_desired"),
    ("reference", "yaw_accel_desired", "controller", "yaw_accel_desired"),
    ("ship", "heading", "controller", "heading"),
    ("ship", "yaw_rate", "controller", "yaw_rate"),
    ("ship", "rudder_angle", "controller", "rudder_angle"),
    ("controller", "rudder_command", "ship", "rudder_command"),
];

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// OMSimulator's annotations (the schema URL is its namespace name).
const NS_OMS: &str = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// Name of the parameter set of every component.
const PARAMETER_SET: &str = "paper-scenario";

/// Builds the archive from the packaged FMUs in `fmu_dir` and writes it there
/// (only when its bytes changed).
pub fn write_course_keeping(fmu_dir: &Path) -> Result<(), String> {
    println!("cargo:rerun-if-changed=build/ssp.rs");
    let all = fmu_interface::all();
    let mut infos = Vec::new();
    for (_, id) in COMPONENTS {
        let info =
            all.iter().find(|i| i.model_identifier == id).ok_or_else(|| format!("SSP: no model table for {id}"))?;
        infos.push(*info);
    }
    let ssd = system_structure(&infos)?;
    let mut fmus = Vec::new();
    for (_, id) in COMPONENTS {
        let path = fmu_dir.join(format!("{id}.fmu"));
        fmus.push((
            format!("resources/{id}.fmu"),
            std::fs::read(&path).map_err(|e| format!("SSP: {}: {e}", path.display()))?,
        ));
    }
    let mut files: Vec<(String, &[u8])> = vec![("SystemStructure.ssd".into(), ssd.as_bytes())];
    files.extend(fmus.iter().map(|(name, data)| (name.clone(), data.as_slice())));
    let archive = crate::package::zip_files(&files)?;
    crate::package::write_if_changed(&fmu_dir.join(ARCHIVE), &archive)
}

type Xml = Writer<Cursor<Vec<u8>>>;

fn io(e: impl std::fmt::Display) -> String {
    format!("cannot write SystemStructure.ssd: {e}")
}

fn tag(name: &str, attrs: &[(&str, String)]) -> BytesStart<'static> {
    let mut e = BytesStart::new(name.to_string());
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    e
}

fn empty(w: &mut Xml, name: &str, attrs: &[(&str, String)]) -> Result<(), String> {
    w.write_event(Event::Empty(tag(name, attrs))).map_err(io)
}

fn start(w: &mut Xml, name: &str, attrs: &[(&str, String)]) -> Result<(), String> {
    w.write_event(Event::Start(tag(name, attrs))).map_err(io)
}

fn end(w: &mut Xml, name: &str) -> Result<(), String> {
    w.write_event(Event::End(BytesEnd::new(name.to_string()))).map_err(io)
}

/// The connector kind of a variable, if it is part of the component's interface.
fn kind(causality: Causality) -> Option<&'static str> {
    match causality {
        Causality::Input => Some("input"),
        Causality::Output => Some("output"),
        _ => None,
    }
}

fn unit_of(kind: &Kind) -> Option<Unit> {
    match kind {
        Kind::Real { unit, .. } => *unit,
        _ => None,
    }
}

/// Adds the units of `vars` to `out` in order of first use.
fn collect_units<'a>(vars: impl Iterator<Item = &'a Variable>, out: &mut Vec<Unit>) {
    for v in vars {
        if let Some(u) = unit_of(&v.kind)
            && !out.iter().any(|x| x.name == u.name)
        {
            out.push(u);
        }
    }
}

/// `<ssc:Unit>` elements (in the ssd:Units or ssv:Units given by `parent`).
fn write_units(w: &mut Xml, parent: &str, units: &[Unit]) -> Result<(), String> {
    if units.is_empty() {
        return Ok(());
    }
    start(w, parent, &[])?;
    for u in units {
        start(w, "ssc:Unit", &[("name", u.name.into())])?;
        let mut base = Vec::new();
        if u.m() != 0 {
            base.push(("m", u.m().to_string()));
        }
        if u.s != 0 {
            base.push(("s", u.s.to_string()));
        }
        if u.rad != 0 {
            base.push(("rad", u.rad.to_string()));
        }
        empty(w, "ssc:BaseUnit", &base)?;
        end(w, "ssc:Unit")?;
    }
    end(w, parent)
}

fn parameters(info: &'static ModelInfo) -> impl Iterator<Item = &'static Variable> {
    info.variables.iter().filter(|v| v.causality == Causality::Parameter && v.has_start())
}

fn write_component(w: &mut Xml, name: &str, info: &'static ModelInfo) -> Result<(), String> {
    let id = info.model_identifier;
    start(
        w,
        "ssd:Component",
        &[
            ("name", name.into()),
            ("type", "application/x-fmu-sharedlibrary".into()),
            ("source", format!("resources/{id}.fmu")),
            ("description", info.description.into()),
        ],
    )?;
    start(w, "ssd:Connectors", &[])?;
    for v in info.variables {
        let Some(k) = kind(v.causality) else { continue };
        // An input no connection drives is left out: it keeps its start value
        // in every tool (fmpy 0.3.32's SSP runner wires such inputs to an
        // unrelated output: it fed the ship's rudder angle to `speed`).
        if v.causality == Causality::Input && !CONNECTIONS.iter().any(|c| c.2 == name && c.3 == v.name) {
            continue;
        }
        start(
            w,
            "ssd:Connector",
            &[("name", v.name.into()), ("kind", k.into()), ("description", v.description.into())],
        )?;
        match v.kind {
            Kind::Real { unit: Some(u), .. } => empty(w, "ssc:Real", &[("unit", u.name.into())])?,
            Kind::Real { unit: None, .. } => empty(w, "ssc:Real", &[])?,
            Kind::Integer { .. } => empty(w, "ssc:Integer", &[])?,
            Kind::Boolean { .. } => empty(w, "ssc:Boolean", &[])?,
        }
        end(w, "ssd:Connector")?;
    }
    end(w, "ssd:Connectors")?;

    // The start values of every parameter: the paper scenario, stated explicitly.
    start(w, "ssd:ParameterBindings", &[])?;
    start(w, "ssd:ParameterBinding", &[])?;
    start(w, "ssd:ParameterValues", &[])?;
    start(w, "ssv:ParameterSet", &[("version", "1.0".into()), ("name", PARAMETER_SET.into())])?;
    start(w, "ssv:Parameters", &[])?;
    for v in parameters(info) {
        start(w, "ssv:Parameter", &[("name", v.name.into()), ("description", v.description.into())])?;
        match v.kind {
            Kind::Real { start: Some(x), unit, .. } => {
                let mut a = vec![("value", x.to_string())];
                if let Some(u) = unit {
                    a.push(("unit", u.name.into()));
                }
                empty(w, "ssv:Real", &a)?
            }
            Kind::Integer { start: Some(x), .. } => empty(w, "ssv:Integer", &[("value", x.to_string())])?,
            Kind::Boolean { start: Some(x) } => empty(w, "ssv:Boolean", &[("value", x.to_string())])?,
            _ => return Err(format!("SSP: parameter {id}.{} has no start value", v.name)),
        }
        end(w, "ssv:Parameter")?;
    }
    end(w, "ssv:Parameters")?;
    let mut units = Vec::new();
    collect_units(parameters(info), &mut units);
    write_units(w, "ssv:Units", &units)?;
    end(w, "ssv:ParameterSet")?;
    end(w, "ssd:ParameterValues")?;
    end(w, "ssd:ParameterBinding")?;
    end(w, "ssd:ParameterBindings")?;
    end(w, "ssd:Component")
}

/// Refuses a connection whose ends are not an output and an input of the tables.
fn check_connections(infos: &[&'static ModelInfo]) -> Result<(), String> {
    let lookup = |element: &str, connector: &str| {
        let i = COMPONENTS.iter().position(|(n, _)| *n == element)?;
        infos[i].variables.iter().find(|v| v.name == connector).map(|v| v.causality)
    };
    let mut inputs = BTreeSet::new();
    for (se, sc, ee, ec) in CONNECTIONS {
        if lookup(se, sc) != Some(Causality::Output) {
            return Err(format!("SSP: connection start {se}.{sc} is not an output"));
        }
        if lookup(ee, ec) != Some(Causality::Input) {
            return Err(format!("SSP: connection end {ee}.{ec} is not an input"));
        }
        if !inputs.insert((ee, ec)) {
            return Err(format!("SSP: input {ee}.{ec} is connected twice"));
        }
    }
    Ok(())
}

/// The text of `SystemStructure.ssd`.
fn system_structure(infos: &[&'static ModelInfo]) -> Result<String, String> {
    check_connections(infos)?;
    let de = infos[0].default_experiment;
    if infos.iter().any(|i| i.default_experiment != de) {
        return Err("SSP: the FMUs disagree on the DefaultExperiment".into());
    }

    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).map_err(io)?;
    start(
        &mut w,
        "ssd:SystemStructureDescription",
        &[
            ("xmlns:ssd", NS_SSD.into()),
            ("xmlns:ssc", NS_SSC.into()),
            ("xmlns:ssv", NS_SSV.into()),
            ("xmlns:osp", NS_OSP.into()),
            ("xmlns:oms", NS_OMS.into()),
            ("version", "1.0".into()),
            ("name", "CourseKeeping".into()),
            (
                "description",
                "Ship course keeping of Luo & Cong (2016): Nomoto ship, course controller, heading reference \
                 (the paper scenario)"
                    .into(),
            ),
            ("generationTool", format!("helmsman build.rs {}", env!("CARGO_PKG_VERSION"))),
        ],
    )?;
    start(&mut w, "ssd:System", &[("name", "CourseKeeping".into())])?;
    start(&mut w, "ssd:Elements", &[])?;
    for (&(name, _), &info) in COMPONENTS.iter().zip(infos) {
        write_component(&mut w, name, info)?;
    }
    end(&mut w, "ssd:Elements")?;
    start(&mut w, "ssd:Connections", &[])?;
    for (se, sc, ee, ec) in CONNECTIONS {
        empty(
            &mut w,
            "ssd:Connection",
            &[
                ("startElement", se.into()),
                ("startConnector", sc.into()),
                ("endElement", ee.into()),
                ("endConnector", ec.into()),
            ],
        )?;
    }
    end(&mut w, "ssd:Connections")?;
    // OMSimulator picks the system's type from its own annotation (without
    // one it refuses the import): a fixed-step co-simulation master.
    start(&mut w, "ssd:Annotations", &[])?;
    start(&mut w, "ssc:Annotation", &[("type", "org.openmodelica".into())])?;
    start(&mut w, "oms:Annotations", &[])?;
    start(&mut w, "oms:SimulationInformation", &[])?;
    empty(
        &mut w,
        "oms:FixedStepMaster",
        &[
            ("description", "oms-ma".into()),
            ("stepSize", de.step_size.to_string()),
            ("absoluteTolerance", "0.0001".into()),
            ("relativeTolerance", "0.0001".into()),
        ],
    )?;
    end(&mut w, "oms:SimulationInformation")?;
    end(&mut w, "oms:Annotations")?;
    end(&mut w, "ssc:Annotation")?;
    end(&mut w, "ssd:Annotations")?;
    end(&mut w, "ssd:System")?;

    let mut units = Vec::new();
    for &info in infos {
        collect_units(info.variables.iter().filter(|v| kind(v.causality).is_some()), &mut units);
        collect_units(parameters(info), &mut units);
    }
    write_units(&mut w, "ssd:Units", &units)?;

    start(
        &mut w,
        "ssd:DefaultExperiment",
        &[("startTime", de.start_time.to_string()), ("stopTime", de.stop_time.to_string())],
    )?;
    start(&mut w, "ssd:Annotations", &[])?;
    start(&mut w, "ssc:Annotation", &[("type", "com.opensimulationplatform".into())])?;
    start(&mut w, "osp:Algorithm", &[])?;
    empty(&mut w, "osp:FixedStepAlgorithm", &[("baseStepSize", de.step_size.to_string())])?;
    end(&mut w, "osp:Algorithm")?;
    end(&mut w, "ssc:Annotation")?;
    end(&mut w, "ssd:Annotations")?;
    end(&mut w, "ssd:DefaultExperiment")?;
    end(&mut w, "ssd:SystemStructureDescription")?;
    let mut text = String::from_utf8(w.into_inner().into_inner()).map_err(io)?;
    text.push('\n');
    Ok(text)
}
