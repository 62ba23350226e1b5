//! Writes `modelDescription.xml` and the documentation page from a model's
//! [`ModelInfo`], so the interface is declared exactly once. The output is
//! deterministic (no date), so a committed copy can be checked for staleness.

use std::io::Cursor;

use quick_xml::Writer;
use quick_xml::escape::escape;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};

use crate::export::LOG_CATEGORIES;
use crate::model::{Causality, Initial, Kind, ModelInfo, Unit, Variability, Variable};

type Xml = Writer<Cursor<Vec<u8>>>;

fn io(e: impl std::fmt::Display) -> String {
    format!("cannot write the modelDescription: {e}")
}

fn empty(w: &mut Xml, name: &str, attrs: &[(&str, String)]) -> Result<(), String> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Empty(e)).map_err(io)
}

fn start(w: &mut Xml, name: &str, attrs: &[(&str, String)]) -> Result<(), String> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Start(e)).map_err(io)
}

fn end(w: &mut Xml, name: &str) -> Result<(), String> {
    w.write_event(Event::End(BytesEnd::new(name))).map_err(io)
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The distinct units of the table, in order of first use.
fn units(info: &ModelInfo) -> Vec<Unit> {
    let mut out: Vec<Unit> = Vec::new();
    for v in info.variables {
        if let Kind::Real { unit: Some(u), .. } = v.kind
            && !out.iter().any(|x| x.name == u.name)
        {
            out.push(u);
        }
    }
    out
}

/// 1-based index of the variable with this value reference (the ModelStructure's
/// `index` and `dependencies` refer to positions in ModelVariables).
fn index_of(info: &ModelInfo, vr: u32) -> Result<usize, String> {
    info.variables
        .iter()
        .position(|v| v.value_reference == vr)
        .map(|i| i + 1)
        .ok_or_else(|| format!("dependency on unknown value reference {vr}"))
}

fn dependency_list(info: &ModelInfo, deps: &[u32]) -> Result<String, String> {
    let mut idx = deps.iter().map(|d| index_of(info, *d)).collect::<Result<Vec<_>, _>>()?;
    idx.sort_unstable();
    Ok(idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" "))
}

fn is_initial_unknown(v: &Variable) -> bool {
    v.causality == Causality::Output && matches!(v.effective_initial(), Some(Initial::Approx | Initial::Calculated))
        || v.causality == Causality::CalculatedParameter
}

/// The complete `modelDescription.xml` of a Co-Simulation FMU.
pub fn model_description(info: &ModelInfo) -> Result<String, String> {
    info.check()?;
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).map_err(io)?;
    start(
        &mut w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", info.model_identifier.into()),
            ("guid", info.guid()),
            ("description", info.description.into()),
            ("author", info.author.into()),
            ("version", info.version.into()),
            ("generationTool", format!("helmsman fmi2 {}", env!("CARGO_PKG_VERSION"))),
            ("variableNamingConvention", "flat".into()),
            ("numberOfEventIndicators", "0".into()),
        ],
    )?;
    empty(
        &mut w,
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "false".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "false".into()),
        ],
    )?;
    let used = units(info);
    if !used.is_empty() {
        start(&mut w, "UnitDefinitions", &[])?;
        for u in &used {
            start(&mut w, "Unit", &[("name", u.name.into())])?;
            let mut base = Vec::new();
            if u.s != 0 {
                base.push(("s", u.s.to_string()));
            }
            if u.rad != 0 {
                base.push(("rad", u.rad.to_string()));
            }
            if u.m() != 0 {
                base.push(("m", u.m().to_string()));
            }
            empty(&mut w, "BaseUnit", &base)?;
            if let Some((name, factor)) = u.display {
                empty(&mut w, "DisplayUnit", &[("name", name.into()), ("factor", factor.to_string())])?;
            }
            end(&mut w, "Unit")?;
        }
        end(&mut w, "UnitDefinitions")?;
    }
    start(&mut w, "LogCategories", &[])?;
    for (name, description) in LOG_CATEGORIES {
        empty(&mut w, "Category", &[("name", name.into()), ("description", description.into())])?;
    }
    end(&mut w, "LogCategories")?;
    let de = info.default_experiment;
    empty(
        &mut w,
        "DefaultExperiment",
        &[
            ("startTime", de.start_time.to_string()),
            ("stopTime", de.stop_time.to_string()),
            ("stepSize", de.step_size.to_string()),
        ],
    )?;
    start(&mut w, "ModelVariables", &[])?;
    for (i, v) in info.variables.iter().enumerate() {
        w.write_event(Event::Comment(BytesText::new(&format!(" index {} ", i + 1)))).map_err(io)?;
        let mut attrs = vec![
            ("name", v.name.to_string()),
            ("valueReference", v.value_reference.to_string()),
            ("description", v.description.to_string()),
            ("causality", causality(v.causality).into()),
            ("variability", variability(v.variability).into()),
        ];
        if let Some(init) = v.initial {
            attrs.push(("initial", initial(init).into()));
        }
        start(&mut w, "ScalarVariable", &attrs)?;
        match v.kind {
            Kind::Real { start, unit, min, max } => {
                let mut a = Vec::new();
                if let Some(u) = unit {
                    a.push(("unit", u.name.to_string()));
                    if let Some((d, _)) = u.display {
                        a.push(("displayUnit", d.to_string()));
                    }
                }
                if let Some(x) = min {
                    a.push(("min", x.to_string()));
                }
                if let Some(x) = max {
                    a.push(("max", x.to_string()));
                }
                if let Some(x) = start {
                    a.push(("start", x.to_string()));
                }
                empty(&mut w, "Real", &a)?;
            }
            Kind::Integer { start, min, max } => {
                let mut a = Vec::new();
                if let Some(x) = min {
                    a.push(("min", x.to_string()));
                }
                if let Some(x) = max {
                    a.push(("max", x.to_string()));
                }
                if let Some(x) = start {
                    a.push(("start", x.to_string()));
                }
                empty(&mut w, "Integer", &a)?;
            }
            Kind::Boolean { start } => {
                let a: Vec<(&str, String)> = start.map(|b| ("start", b.to_string())).into_iter().collect();
                empty(&mut w, "Boolean", &a)?;
            }
        }
        end(&mut w, "ScalarVariable")?;
    }
    end(&mut w, "ModelVariables")?;
    start(&mut w, "ModelStructure", &[])?;
    let outputs: Vec<(usize, &Variable)> =
        info.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).collect();
    if !outputs.is_empty() {
        start(&mut w, "Outputs", &[])?;
        for (i, v) in &outputs {
            let deps = dependency_list(info, v.output_dependencies)?;
            empty(&mut w, "Unknown", &[("index", (i + 1).to_string()), ("dependencies", deps)])?;
        }
        end(&mut w, "Outputs")?;
    }
    let initial_unknowns: Vec<(usize, &Variable)> =
        info.variables.iter().enumerate().filter(|(_, v)| is_initial_unknown(v)).collect();
    if !initial_unknowns.is_empty() {
        start(&mut w, "InitialUnknowns", &[])?;
        for (i, v) in &initial_unknowns {
            let mut a = vec![("index", (i + 1).to_string())];
            if let Some(d) = v.initial_dependencies {
                a.push(("dependencies", dependency_list(info, d)?));
            }
            empty(&mut w, "Unknown", &a)?;
        }
        end(&mut w, "InitialUnknowns")?;
    }
    end(&mut w, "ModelStructure")?;
    end(&mut w, "fmiModelDescription")?;
    let mut text = String::from_utf8(w.into_inner().into_inner()).map_err(io)?;
    text.push('\n');
    Ok(text)
}

fn fmt_start(v: &Variable) -> String {
    match v.kind {
        Kind::Real { start: Some(x), unit, .. } => match unit.and_then(|u| u.display) {
            Some((d, f)) => format!("{x} ({:.4} {d})", x * f),
            None => x.to_string(),
        },
        Kind::Integer { start: Some(x), .. } => x.to_string(),
        Kind::Boolean { start: Some(x) } => x.to_string(),
        _ => String::new(),
    }
}

/// `documentation/index.html`: the model's own text followed by the variable table.
pub fn documentation(info: &ModelInfo) -> String {
    let mut rows = String::new();
    for v in info.variables {
        let unit = match v.kind {
            Kind::Real { unit: Some(u), .. } => u.name,
            _ => "",
        };
        let ty = match v.kind {
            Kind::Real { .. } => "Real",
            Kind::Integer { .. } => "Integer",
            Kind::Boolean { .. } => "Boolean",
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.value_reference,
            causality(v.causality),
            variability(v.variability),
            ty,
            escape(unit),
            escape(fmt_start(v)),
            escape(v.description)
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{id}</title>
<style>
body {{ font-family: sans-serif; max-width: 60em; margin: 2em auto; line-height: 1.45; }}
table {{ border-collapse: collapse; }} td, th {{ border: 1px solid #bbb; padding: 0.2em 0.5em; vertical-align: top; }}
code, pre {{ background: #f4f4f4; }}
</style>
</head>
<body>
<h1>{id}</h1>
<p>{desc}</p>
{doc}
<h2>Variables</h2>
<p>All angles are in radians (display unit degrees); the FMU is FMI 2.0 Co-Simulation, GUID <code>{guid}</code>.</p>
<table>
<tr><th>name</th><th>vr</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
<h2>Default experiment</h2>
<p>{start} s to {stop} s, communication step {step} s.</p>
<p>Generated by helmsman fmi2 {version}.</p>
</body>
</html>
"#,
        id = escape(info.model_identifier),
        desc = escape(info.description),
        doc = info.documentation,
        guid = info.guid(),
        rows = rows,
        start = info.default_experiment.start_time,
        stop = info.default_experiment.stop_time,
        step = info.default_experiment.step_size,
        version = env!("CARGO_PKG_VERSION"),
    )
}
