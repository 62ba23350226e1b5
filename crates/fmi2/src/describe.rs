//! Writes `modelDescription.xml` and the documentation page from a model's
//! [`ModelInfo`], so the interface is declared exactly once. The output is
//! deterministic (no date), so a committed copy can be checked for staleness,
//! and the GUID is a hash of this XML itself (without its `guid` attribute):
//! it changes exactly when what the modelDescription says changes. The writer
//! has no dependencies because every FMU runs it once per instantiation to
//! know its own GUID.

use crate::export::LOG_CATEGORIES;
use crate::model::{Causality, Initial, Kind, ModelInfo, Unit, Variability, Variable};

/// `&`, `<`, `>`, `"` and `'` as XML entities.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

/// An indenting XML writer (two spaces a level), enough for a modelDescription.
struct Xml {
    text: String,
    depth: usize,
}

impl Xml {
    fn new() -> Self {
        Xml { text: String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"), depth: 0 }
    }
    fn line(&mut self) {
        self.text.push('\n');
        for _ in 0..self.depth {
            self.text.push_str("  ");
        }
    }
    fn open_tag(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.line();
        self.text.push('<');
        self.text.push_str(name);
        for (k, v) in attrs {
            self.text.push(' ');
            self.text.push_str(k);
            self.text.push_str("=\"");
            self.text.push_str(&escape(v));
            self.text.push('"');
        }
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.open_tag(name, attrs);
        self.text.push_str("/>");
    }
    fn start(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.open_tag(name, attrs);
        self.text.push('>');
        self.depth += 1;
    }
    fn end(&mut self, name: &str) {
        self.depth -= 1;
        self.line();
        self.text.push_str("</");
        self.text.push_str(name);
        self.text.push('>');
    }
    fn comment(&mut self, text: &str) {
        self.line();
        self.text.push_str("<!--");
        self.text.push_str(text);
        self.text.push_str("-->");
    }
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

/// 1-based indices of the variables with these value references (the
/// ModelStructure's `index` and `dependencies` refer to positions in
/// ModelVariables); [`ModelInfo::check`] has made sure every one exists.
fn dependency_list(info: &ModelInfo, deps: &[u32]) -> String {
    let mut idx: Vec<usize> = deps
        .iter()
        .filter_map(|d| info.variables.iter().position(|v| v.value_reference == *d))
        .map(|i| i + 1)
        .collect();
    idx.sort_unstable();
    idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
}

fn is_initial_unknown(v: &Variable) -> bool {
    v.causality == Causality::Output && matches!(v.effective_initial(), Some(Initial::Approx | Initial::Calculated))
        || v.causality == Causality::CalculatedParameter
}

/// `<UnitDefinitions>`: the same in FMI 2.0 and 3.0.
fn unit_definitions(w: &mut Xml, info: &ModelInfo) {
    let used = units(info);
    if !used.is_empty() {
        w.start("UnitDefinitions", &[]);
        for u in &used {
            w.start("Unit", &[("name", u.name.into())]);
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
            w.empty("BaseUnit", &base);
            if let Some((name, factor)) = u.display {
                w.empty("DisplayUnit", &[("name", name.into()), ("factor", factor.to_string())]);
            }
            w.end("Unit");
        }
        w.end("UnitDefinitions");
    }
}

/// The attributes every variable element carries, in FMI 2.0 and 3.0 alike.
fn common_attributes(v: &Variable) -> Vec<(&'static str, String)> {
    let mut a = vec![
        ("name", v.name.to_string()),
        ("valueReference", v.value_reference.to_string()),
        ("description", v.description.to_string()),
        ("causality", causality(v.causality).into()),
        ("variability", variability(v.variability).into()),
    ];
    if let Some(init) = v.initial {
        a.push(("initial", initial(init).into()));
    }
    a
}

/// The type's attributes (unit, display unit, bounds, start) in the order both
/// standards' schemas list them, and the FMI 2.0 element name.
fn type_attributes(v: &Variable) -> (&'static str, Vec<(&'static str, String)>) {
    let mut a = Vec::new();
    let name = match v.kind {
        Kind::Real { start, unit, min, max } => {
            if let Some(u) = unit {
                a.push(("unit", u.name.to_string()));
                if let Some((d, _)) = u.display {
                    a.push(("displayUnit", d.to_string()));
                }
            }
            a.extend(min.map(|x| ("min", x.to_string())));
            a.extend(max.map(|x| ("max", x.to_string())));
            a.extend(start.map(|x| ("start", x.to_string())));
            "Real"
        }
        Kind::Integer { start, min, max } => {
            a.extend(min.map(|x| ("min", x.to_string())));
            a.extend(max.map(|x| ("max", x.to_string())));
            a.extend(start.map(|x| ("start", x.to_string())));
            "Integer"
        }
        Kind::Boolean { start } => {
            a.extend(start.map(|b| ("start", b.to_string())));
            "Boolean"
        }
    };
    (name, a)
}

/// `<LogCategories>` and `<DefaultExperiment>`: the same in FMI 2.0 and 3.0
/// but for the status names in the descriptions.
fn categories_and_experiment(w: &mut Xml, info: &ModelInfo, fmi3: bool) {
    w.start("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        let description = if fmi3 { description.replace("fmi2", "fmi3") } else { description.into() };
        w.empty("Category", &[("name", name.into()), ("description", description)]);
    }
    w.end("LogCategories");
    let de = info.default_experiment;
    w.empty(
        "DefaultExperiment",
        &[
            ("startTime", de.start_time.to_string()),
            ("stopTime", de.stop_time.to_string()),
            ("stepSize", de.step_size.to_string()),
        ],
    );
}

/// The complete `modelDescription.xml` of a Co-Simulation FMU.
pub fn model_description(info: &ModelInfo) -> Result<String, String> {
    info.check()?;
    Ok(write(info, Some(&guid(info))))
}

/// The GUID of the interface: an RFC 4122 name-based (version 5 layout)
/// identifier over the modelDescription written without its `guid` attribute.
pub fn guid(info: &ModelInfo) -> String {
    // A fixed namespace of this project, so the GUID depends on the interface only.
    const NAMESPACE: uuid::Uuid = uuid::Uuid::from_u128(0x6d1c_53a4_0b6e_4f0e_9a8e_2f3c_7b5d_1e90);
    format!("{{{}}}", uuid::Uuid::new_v5(&NAMESPACE, write(info, None).as_bytes()))
}

/// The attributes of `<fmiModelDescription>` both versions share; the
/// identity attribute (`guid`, `instantiationToken`) is left out when `None`,
/// for hashing.
fn root_attributes(
    info: &ModelInfo,
    version: &str,
    (id_name, id): (&'static str, Option<&str>),
) -> Vec<(&'static str, String)> {
    let mut root: Vec<(&str, String)> =
        vec![("fmiVersion", version.into()), ("modelName", info.model_identifier.into())];
    if let Some(id) = id {
        root.push((id_name, id.into()));
    }
    root.extend([
        ("description", info.description.into()),
        ("author", info.author.into()),
        ("version", info.version.into()),
        ("generationTool", format!("helmsman fmi2 {}", env!("CARGO_PKG_VERSION"))),
        ("variableNamingConvention", "flat".into()),
    ]);
    root
}

fn write(info: &ModelInfo, guid: Option<&str>) -> String {
    let mut w = Xml::new();
    let mut root = root_attributes(info, "2.0", ("guid", guid));
    root.push(("numberOfEventIndicators", "0".into()));
    w.start("fmiModelDescription", &root);
    w.empty(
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
    );
    unit_definitions(&mut w, info);
    categories_and_experiment(&mut w, info, false);
    w.start("ModelVariables", &[]);
    for (i, v) in info.variables.iter().enumerate() {
        w.comment(&format!(" index {} ", i + 1));
        w.start("ScalarVariable", &common_attributes(v));
        let (element, attrs) = type_attributes(v);
        w.empty(element, &attrs);
        w.end("ScalarVariable");
    }
    w.end("ModelVariables");
    w.start("ModelStructure", &[]);
    let outputs: Vec<(usize, &Variable)> =
        info.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).collect();
    if !outputs.is_empty() {
        w.start("Outputs", &[]);
        for (i, v) in &outputs {
            let deps = dependency_list(info, v.output_dependencies);
            w.empty("Unknown", &[("index", (i + 1).to_string()), ("dependencies", deps)]);
        }
        w.end("Outputs");
    }
    let initial_unknowns: Vec<(usize, &Variable)> =
        info.variables.iter().enumerate().filter(|(_, v)| is_initial_unknown(v)).collect();
    if !initial_unknowns.is_empty() {
        w.start("InitialUnknowns", &[]);
        for (i, v) in &initial_unknowns {
            let mut a = vec![("index", (i + 1).to_string())];
            if let Some(d) = v.initial_dependencies {
                a.push(("dependencies", dependency_list(info, d)));
            }
            w.empty("Unknown", &a);
        }
        w.end("InitialUnknowns");
    }
    w.end("ModelStructure");
    w.end("fmiModelDescription");
    let mut text = w.text;
    text.push('\n');
    text
}

/// The FMI 3.0 Co-Simulation `modelDescription.xml` of the same declarations
/// (issue: FMI 3.0 twins): Float64 / Int32 / Boolean variables with the same
/// names, value references, units, start values, ranges and descriptions;
/// ModelStructure dependencies by value reference, as FMI 3.0 has them.
/// FMI 3.0 wants value references unique across all types; refused otherwise.
pub fn model_description_fmi3(info: &ModelInfo) -> Result<String, String> {
    info.check()?;
    for (i, a) in info.variables.iter().enumerate() {
        if let Some(b) = info.variables[i + 1..].iter().find(|b| b.value_reference == a.value_reference) {
            return Err(format!(
                "FMI 3.0 needs value references unique across types: '{}' and '{}' share {}",
                a.name, b.name, a.value_reference
            ));
        }
    }
    Ok(write_fmi3(info, Some(&instantiation_token(info))))
}

/// The FMI 3.0 `instantiationToken`: like [`guid`], a hash of the FMI 3.0
/// modelDescription written without it.
pub fn instantiation_token(info: &ModelInfo) -> String {
    const NAMESPACE: uuid::Uuid = uuid::Uuid::from_u128(0x6d1c_53a4_0b6e_4f0e_9a8e_2f3c_7b5d_1e93);
    format!("{{{}}}", uuid::Uuid::new_v5(&NAMESPACE, write_fmi3(info, None).as_bytes()))
}

fn vr_list(deps: &[u32]) -> String {
    let mut d = deps.to_vec();
    d.sort_unstable();
    d.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(" ")
}

fn write_fmi3(info: &ModelInfo, token: Option<&str>) -> String {
    let mut w = Xml::new();
    let root = root_attributes(info, "3.0", ("instantiationToken", token));
    w.start("fmiModelDescription", &root);
    let t = || "true".to_string();
    let f = || "false".to_string();
    w.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", f()),
            ("canBeInstantiatedOnlyOncePerProcess", f()),
            ("canGetAndSetFMUState", t()),
            ("canSerializeFMUState", t()),
            ("providesDirectionalDerivatives", f()),
            ("providesAdjointDerivatives", f()),
            ("providesPerElementDependencies", f()),
            ("canHandleVariableCommunicationStepSize", t()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("providesIntermediateUpdate", f()),
            ("canReturnEarlyAfterIntermediateUpdate", f()),
            ("hasEventMode", f()),
            ("providesEvaluateDiscreteStates", f()),
        ],
    );
    unit_definitions(&mut w, info);
    categories_and_experiment(&mut w, info, true);
    w.start("ModelVariables", &[]);
    for v in info.variables {
        let (fmi2_element, attrs) = type_attributes(v);
        let element = match fmi2_element {
            "Real" => "Float64",
            "Integer" => "Int32",
            _ => "Boolean",
        };
        let mut all = common_attributes(v);
        all.extend(attrs);
        w.empty(element, &all);
    }
    w.end("ModelVariables");
    w.start("ModelStructure", &[]);
    for v in info.variables.iter().filter(|v| v.causality == Causality::Output) {
        w.empty(
            "Output",
            &[("valueReference", v.value_reference.to_string()), ("dependencies", vr_list(v.output_dependencies))],
        );
    }
    for v in info.variables.iter().filter(|v| is_initial_unknown(v)) {
        let mut a = vec![("valueReference", v.value_reference.to_string())];
        if let Some(d) = v.initial_dependencies {
            a.push(("dependencies", vr_list(d)));
        }
        w.empty("InitialUnknown", &a);
    }
    w.end("ModelStructure");
    w.end("fmiModelDescription");
    let mut text = w.text;
    text.push('\n');
    text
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
    page(info, "FMI 2.0 Co-Simulation, GUID", &guid(info), ["Real", "Integer", "Boolean"])
}

/// The documentation page of the FMI 3.0 archive: the same table in FMI 3.0
/// type names (Real is Float64, Integer is Int32).
pub fn documentation_fmi3(info: &ModelInfo) -> String {
    page(info, "FMI 3.0 Co-Simulation, instantiationToken", &instantiation_token(info), ["Float64", "Int32", "Boolean"])
}

/// The page, with `types` the version's names of Real, Integer and Boolean.
fn page(info: &ModelInfo, identity: &str, id: &str, types: [&str; 3]) -> String {
    let mut rows = String::new();
    for v in info.variables {
        let unit = match v.kind {
            Kind::Real { unit: Some(u), .. } => u.name,
            _ => "",
        };
        let ty = match v.kind {
            Kind::Real { .. } => types[0],
            Kind::Integer { .. } => types[1],
            Kind::Boolean { .. } => types[2],
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.value_reference,
            causality(v.causality),
            variability(v.variability),
            ty,
            escape(unit),
            escape(&fmt_start(v)),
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
<p>All angles are in radians (display unit degrees); the FMU is {identity} <code>{guid}</code>.</p>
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
        guid = id,
        identity = identity,
        rows = rows,
        start = info.default_experiment.start_time,
        stop = info.default_experiment.stop_time,
        step = info.default_experiment.step_size,
        version = env!("CARGO_PKG_VERSION"),
    )
}
