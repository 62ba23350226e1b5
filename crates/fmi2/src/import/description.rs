//! `modelDescription.xml` of FMI 2.0 or 3.0, read with quick-xml into [`ModelDescription`].
//!
//! The reader is strict about what the importer needs (required attributes, the
//! form of numbers, indices of ModelStructure) and ignores what it does not use
//! (unit and type definitions, vendor annotations, Model Exchange details).
//!
//! An FMI 3.0 description maps onto the same types: `Float64` is
//! [`VarKind::Real`], `Int32` [`VarKind::Integer`], `Boolean`, `String` and
//! `Enumeration` keep their names, `instantiationToken` is
//! [`ModelDescription::guid`], and the value references of `<Output>` are
//! resolved to variable positions. What the importer cannot drive (arrays,
//! clocks, Binary, the other sized numeric types, structural parameters) is
//! refused with [`ImportError::Unsupported`].

use std::collections::HashSet;
use std::fmt;
use std::path::{Path, PathBuf};

use quick_xml::Reader;
use quick_xml::encoding::Decoder;
use quick_xml::events::{BytesStart, Event};

use super::error::ImportError;
use super::limits::Limits;

/// The parts of an FMI 2.0 `modelDescription.xml` an importer needs.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion` ("2.0" or "3.0"; see [`ModelDescription::is_fmi3`]).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, passed to `fmi2Instantiate` (FMI 3.0: `instantiationToken`).
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`.
    pub generation_date_and_time: Option<String>,
    /// The `<CoSimulation>` element, if the FMU supports Co-Simulation.
    pub co_simulation: Option<CoSimulationInfo>,
    /// Whether a `<ModelExchange>` element is present.
    pub model_exchange: bool,
    /// `<DefaultExperiment>`.
    pub default_experiment: Option<DefaultExperiment>,
    /// Names of `<LogCategories>/<Category>`, in document order.
    pub log_categories: Vec<String>,
    /// `<ModelVariables>`, in document order (variable index i+1 in the XML).
    pub variables: Vec<ScalarVariable>,
    /// `<ModelStructure>/<Outputs>`, resolved to variables.
    pub outputs: Vec<Output>,
}

/// Attributes of `<CoSimulation>`; absent flags are false.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CoSimulationInfo {
    /// `modelIdentifier`: the file stem of the shared library.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder` (0 when absent).
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (sic, as spelled by the standard).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate` (FMI 3.0: `canGetAndSetFMUState`).
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate` (FMI 3.0: `canSerializeFMUState`).
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative` (FMI 3.0: `providesDirectionalDerivatives`).
    pub provides_directional_derivative: bool,
}

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime`.
    pub start_time: Option<f64>,
    /// `stopTime`.
    pub stop_time: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `stepSize`.
    pub step_size: Option<f64>,
}

/// One `<ScalarVariable>`.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default `local`).
    pub causality: Causality,
    /// `variability` (default `continuous`).
    pub variability: Variability,
    /// `initial`, if given.
    pub initial: Option<Initial>,
    /// The type element and its attributes.
    pub kind: VarKind,
}

/// The type element of a variable. Attributes inherited from a `declaredType`
/// are not resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum VarKind {
    /// `<Real>`.
    Real {
        /// `start`.
        start: Option<f64>,
        /// `unit`.
        unit: Option<String>,
        /// `displayUnit`.
        display_unit: Option<String>,
        /// `min`.
        min: Option<f64>,
        /// `max`.
        max: Option<f64>,
    },
    /// `<Integer>`.
    Integer {
        /// `start`.
        start: Option<i32>,
        /// `min`.
        min: Option<i32>,
        /// `max`.
        max: Option<i32>,
    },
    /// `<Boolean>`.
    Boolean {
        /// `start`.
        start: Option<bool>,
    },
    /// `<String>`.
    String {
        /// `start`.
        start: Option<String>,
    },
    /// `<Enumeration>` (set and get with the Integer functions).
    Enumeration {
        /// `declaredType`.
        declared_type: Option<String>,
        /// `start`.
        start: Option<i32>,
    },
}

impl VarKind {
    /// The element name: "Real", "Integer", "Boolean", "String" or "Enumeration".
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::Real { .. } => "Real",
            Self::Integer { .. } => "Integer",
            Self::Boolean { .. } => "Boolean",
            Self::String { .. } => "String",
            Self::Enumeration { .. } => "Enumeration",
        }
    }
}

macro_rules! xml_enum {
    ($(#[$doc:meta])* $name:ident { $($(#[$vdoc:meta])* $variant:ident = $text:literal,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vdoc])* $variant,)*
        }

        impl $name {
            /// The attribute value of the standard.
            pub fn as_str(self) -> &'static str {
                match self { $(Self::$variant => $text,)* }
            }

            fn from_xml(s: &str) -> Option<Self> {
                match s { $($text => Some(Self::$variant),)* _ => None }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

xml_enum! {
    /// `causality` of a variable.
    Causality {
        /// `parameter`.
        Parameter = "parameter",
        /// `calculatedParameter`.
        CalculatedParameter = "calculatedParameter",
        /// `input`.
        Input = "input",
        /// `output`.
        Output = "output",
        /// `local` (the default).
        Local = "local",
        /// `independent`.
        Independent = "independent",
    }
}

xml_enum! {
    /// `variability` of a variable.
    Variability {
        /// `constant`.
        Constant = "constant",
        /// `fixed`.
        Fixed = "fixed",
        /// `tunable`.
        Tunable = "tunable",
        /// `discrete`.
        Discrete = "discrete",
        /// `continuous` (the default).
        Continuous = "continuous",
    }
}

xml_enum! {
    /// `initial` of a variable.
    Initial {
        /// `exact`.
        Exact = "exact",
        /// `approx`.
        Approx = "approx",
        /// `calculated`.
        Calculated = "calculated",
    }
}

xml_enum! {
    /// An entry of `dependenciesKind`.
    DependencyKind {
        /// `dependent`.
        Dependent = "dependent",
        /// `constant`.
        Constant = "constant",
        /// `fixed`.
        Fixed = "fixed",
        /// `tunable`.
        Tunable = "tunable",
        /// `discrete`.
        Discrete = "discrete",
    }
}

/// One `<ModelStructure>/<Outputs>/<Unknown>`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Output {
    /// Position of the output in [`ModelDescription::variables`] (the XML index − 1).
    pub variable: usize,
    /// Its value reference.
    pub value_reference: u32,
    /// `dependencies`: `None` when the attribute is absent (the output may
    /// depend on every input and state), else the variables it depends on.
    pub dependencies: Option<Vec<Dependency>>,
}

/// One entry of an output's `dependencies`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Dependency {
    /// Position in [`ModelDescription::variables`].
    pub variable: usize,
    /// Its value reference.
    pub value_reference: u32,
    /// The matching `dependenciesKind` entry, if the attribute is given.
    pub kind: Option<DependencyKind>,
}

impl ModelDescription {
    /// Parses the text of a `modelDescription.xml`; errors name the file
    /// "modelDescription.xml".
    pub fn parse(xml: &str) -> Result<Self, ImportError> {
        Self::parse_named(xml, Path::new("modelDescription.xml"))
    }

    /// Parses the text of a `modelDescription.xml`; errors name `file`.
    pub fn parse_named(xml: &str, file: &Path) -> Result<Self, ImportError> {
        Self::parse_limited(xml, file, &Limits::default())
    }

    /// [`ModelDescription::parse_named`] with bounds on the element nesting
    /// depth and the attributes of one element.
    pub fn parse_limited(xml: &str, file: &Path, limits: &Limits) -> Result<Self, ImportError> {
        let xml = xml.strip_prefix('\u{feff}').unwrap_or(xml);
        let mut reader = Reader::from_str(xml);
        let decoder = reader.decoder();
        let mut builder = Builder::new(Ctx { xml, file, decoder });
        loop {
            // Text is not trimmed, so every markup event starts right here: this
            // is the position of its '<'.
            let start = pos(reader.buffer_position());
            match reader.read_event() {
                Err(e) => {
                    return Err(builder.ctx.xml_error(pos(reader.error_position()), e.to_string()));
                }
                Ok(Event::Start(e)) => {
                    bounded(&builder, &e, limits, start)?;
                    builder.open(&e, start, false)?
                }
                Ok(Event::Empty(e)) => {
                    bounded(&builder, &e, limits, start)?;
                    builder.open(&e, start, true)?
                }
                Ok(Event::End(_)) => builder.close(start)?,
                Ok(Event::Text(t)) => {
                    if builder.stack.is_empty() && !t.iter().all(u8::is_ascii_whitespace) {
                        return Err(builder.ctx.xml_error(start, "text outside the root element".into()));
                    }
                }
                Ok(Event::CData(_)) | Ok(Event::GeneralRef(_)) if builder.stack.is_empty() => {
                    return Err(builder.ctx.xml_error(start, "text outside the root element".into()));
                }
                Ok(Event::Eof) => break,
                Ok(_) => {}
            }
        }
        builder.finish(pos(reader.buffer_position()))
    }

    /// The variable called `name`, or an error naming the FMU and close names.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable, ImportError> {
        self.find(name).ok_or_else(|| ImportError::UnknownVariable {
            model: self.display_name().to_owned(),
            name: name.to_owned(),
            suggestions: suggest(name, self.variables.iter().map(|v| v.name.as_str())),
        })
    }

    /// The variable called `name`, if any.
    pub fn find(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The value reference of the variable called `name`.
    pub fn value_reference(&self, name: &str) -> Result<u32, ImportError> {
        self.variable(name).map(|v| v.value_reference)
    }

    /// `modelIdentifier` of the Co-Simulation interface, if present.
    pub fn model_identifier(&self) -> Option<&str> {
        self.co_simulation.as_ref().map(|cs| cs.model_identifier.as_str())
    }

    /// Whether this is an FMI 3.0 description (`fmiVersion` 3.x).
    pub fn is_fmi3(&self) -> bool {
        self.fmi_version.starts_with('3')
    }

    /// The name used in messages: the modelIdentifier, else the modelName.
    pub fn display_name(&self) -> &str {
        self.model_identifier().unwrap_or(&self.model_name)
    }
}

/// Up to three names close to `wanted`, best first.
fn suggest<'a>(wanted: &str, names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let lower = wanted.to_lowercase();
    let limit = (wanted.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, &str)> = names
        .filter_map(|n| {
            let nl = n.to_lowercase();
            let d = levenshtein(&lower, &nl);
            if d <= limit {
                Some((d, n))
            } else if lower.len() >= 3 && (nl.contains(&lower) || lower.contains(&nl)) {
                Some((limit + 1, n))
            } else {
                None
            }
        })
        .collect();
    scored.sort();
    scored.into_iter().take(3).map(|(_, n)| n.to_owned()).collect()
}

/// Edit distance in characters.
fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

fn pos(p: u64) -> usize {
    usize::try_from(p).unwrap_or(usize::MAX)
}

/// The document and its name, for positions in errors.
struct Ctx<'a> {
    xml: &'a str,
    file: &'a Path,
    decoder: Decoder,
}

impl Ctx<'_> {
    /// 1-based line and column (in characters) of a byte position.
    fn line_col(&self, pos: usize) -> (usize, usize) {
        let bytes = &self.xml.as_bytes()[..pos.min(self.xml.len())];
        let line = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        // Count characters, not bytes: skip UTF-8 continuation bytes.
        let column = bytes[line_start..].iter().filter(|&&b| b & 0xC0 != 0x80).count() + 1;
        (line, column)
    }

    fn line(&self, pos: usize) -> usize {
        self.line_col(pos).0
    }

    fn file(&self) -> PathBuf {
        self.file.to_path_buf()
    }

    fn xml_error(&self, pos: usize, message: String) -> ImportError {
        let (line, column) = self.line_col(pos);
        ImportError::Xml { file: self.file(), line, column, message }
    }

    fn invalid(&self, pos: Option<usize>, message: String) -> ImportError {
        ImportError::InvalidModelDescription { file: self.file(), line: pos.map(|p| self.line(p)), message }
    }
}

/// The attributes of one element, with typed getters that produce errors
/// naming the element and its line.
struct Attrs<'c, 'x> {
    ctx: &'c Ctx<'x>,
    list: Vec<(String, String)>,
    element: String,
    pos: usize,
}

impl<'c, 'x> Attrs<'c, 'x> {
    fn read(ctx: &'c Ctx<'x>, e: &BytesStart<'_>, element: String, pos: usize) -> Result<Self, ImportError> {
        let mut list = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| {
                use quick_xml::events::attributes::AttrError;
                // Offsets count from the element name, just after '<'.
                let (offset, problem) = match &err {
                    AttrError::ExpectedEq(p) => (*p, "'=' expected after the attribute name".to_owned()),
                    AttrError::ExpectedValue(p) => (*p, "attribute value expected".to_owned()),
                    AttrError::UnquotedValue(p) => (*p, "attribute value must be quoted".to_owned()),
                    AttrError::ExpectedQuote(p, _) => (*p, "closing quote of the attribute value missing".to_owned()),
                    AttrError::Duplicated(p, _) => (*p, "attribute given twice".to_owned()),
                    #[allow(unreachable_patterns)]
                    _ => (0, err.to_string()),
                };
                ctx.xml_error(pos + 1 + offset, format!("in {element}: {problem}"))
            })?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = a
                .decode_and_unescape_value(ctx.decoder)
                .map_err(|err| ctx.xml_error(pos, format!("in {element}, attribute {key}: {err}")))?;
            list.push((key, value.into_owned()));
        }
        Ok(Self { ctx, list, element, pos })
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.list.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    fn string(&self, key: &str) -> Option<String> {
        self.get(key).map(str::to_owned)
    }

    fn required(&self, key: &'static str) -> Result<&str, ImportError> {
        self.get(key).ok_or_else(|| ImportError::MissingAttribute {
            file: self.ctx.file(),
            line: self.ctx.line(self.pos),
            element: self.element.clone(),
            attribute: key,
        })
    }

    fn invalid(&self, key: &str, value: &str, expected: &'static str) -> ImportError {
        ImportError::InvalidAttribute {
            file: self.ctx.file(),
            line: self.ctx.line(self.pos),
            element: self.element.clone(),
            attribute: key.to_owned(),
            value: value.to_owned(),
            expected,
        }
    }

    fn parsed<T: std::str::FromStr>(&self, key: &str, expected: &'static str) -> Result<Option<T>, ImportError> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => v.trim().parse().map(Some).map_err(|_| self.invalid(key, v, expected)),
        }
    }

    fn real(&self, key: &str) -> Result<Option<f64>, ImportError> {
        self.parsed(key, "a real number")
    }

    fn integer(&self, key: &str) -> Result<Option<i32>, ImportError> {
        self.parsed(key, "a 32-bit integer")
    }

    fn boolean(&self, key: &str) -> Result<Option<bool>, ImportError> {
        match self.get(key).map(str::trim) {
            None => Ok(None),
            Some("true" | "1") => Ok(Some(true)),
            Some("false" | "0") => Ok(Some(false)),
            Some(v) => Err(self.invalid(key, v, "a boolean (true or false)")),
        }
    }

    fn flag(&self, key: &str) -> Result<bool, ImportError> {
        Ok(self.boolean(key)?.unwrap_or(false))
    }

    fn enumerated<T>(
        &self,
        key: &str,
        from: fn(&str) -> Option<T>,
        expected: &'static str,
    ) -> Result<Option<T>, ImportError> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => from(v.trim()).map(Some).ok_or_else(|| self.invalid(key, v, expected)),
        }
    }
}

/// A `<ScalarVariable>` whose type element is still to come.
struct PendingVariable {
    name: String,
    value_reference: u32,
    description: Option<String>,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    kind: Option<VarKind>,
    pos: usize,
}

/// An `<Unknown>` of `<Outputs>`, resolved once every variable is known.
struct PendingOutput {
    index: usize,
    dependencies: Option<Vec<usize>>,
    kinds: Option<Vec<DependencyKind>>,
    pos: usize,
}

struct Header {
    fmi_version: String,
    model_name: String,
    guid: String,
    description: Option<String>,
    generation_tool: Option<String>,
    generation_date_and_time: Option<String>,
}

struct Builder<'x> {
    ctx: Ctx<'x>,
    /// Read from the root element: which version's elements follow.
    fmi3: bool,
    stack: Vec<String>,
    root_done: bool,
    header: Option<Header>,
    co_simulation: Option<CoSimulationInfo>,
    model_exchange: bool,
    default_experiment: Option<DefaultExperiment>,
    log_categories: Vec<String>,
    variables: Vec<ScalarVariable>,
    names: HashSet<String>,
    pending: Option<PendingVariable>,
    outputs: Vec<PendingOutput>,
}

/// Refuses an element nested deeper, or with more attributes, than `limits` allow.
fn bounded(builder: &Builder<'_>, e: &BytesStart<'_>, limits: &Limits, pos: usize) -> Result<(), ImportError> {
    let exceeded = |what: String, limit: String| {
        let (line, _) = builder.ctx.line_col(pos);
        ImportError::LimitExceeded { path: builder.ctx.file.to_path_buf(), what: format!("line {line}: {what}"), limit }
    };
    if builder.stack.len() + 1 > limits.max_xml_depth {
        return Err(exceeded(
            format!("the element nesting depth ({})", builder.stack.len() + 1),
            format!("{} (Limits::max_xml_depth)", limits.max_xml_depth),
        ));
    }
    let n = e.attributes().with_checks(false).count();
    if n > limits.max_xml_attributes {
        return Err(exceeded(
            format!("the number of attributes of <{}> ({n})", String::from_utf8_lossy(e.name().as_ref())),
            format!("{} (Limits::max_xml_attributes)", limits.max_xml_attributes),
        ));
    }
    Ok(())
}

/// The variable elements of FMI 3.0's `<ModelVariables>`.
const TYPES3: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Enumeration",
    "Clock",
];

/// Whether `name` may prefix C function names, as a modelIdentifier must (and
/// so can never climb out of the binaries folder when used as a file name).
fn is_c_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn parse_index_list(s: &str) -> Option<Vec<usize>> {
    s.split_ascii_whitespace().map(|t| t.parse().ok()).collect()
}

impl<'x> Builder<'x> {
    fn new(ctx: Ctx<'x>) -> Self {
        Self {
            ctx,
            fmi3: false,
            stack: Vec::new(),
            root_done: false,
            header: None,
            co_simulation: None,
            model_exchange: false,
            default_experiment: None,
            log_categories: Vec::new(),
            variables: Vec::new(),
            names: HashSet::new(),
            pending: None,
            outputs: Vec::new(),
        }
    }

    fn parent(&self, up: usize) -> Option<&str> {
        self.stack.len().checked_sub(up).map(|i| self.stack[i].as_str())
    }

    fn open(&mut self, e: &BytesStart<'_>, pos: usize, empty: bool) -> Result<(), ImportError> {
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        if self.stack.is_empty() {
            if self.root_done {
                return Err(self.ctx.xml_error(pos, format!("a second root element <{name}>")));
            }
            if name != "fmiModelDescription" {
                return Err(self
                    .ctx
                    .invalid(Some(pos), format!("the root element is <{name}>, not <fmiModelDescription>")));
            }
            self.root(e, pos)?;
        } else if self.fmi3 {
            self.open3(e, &name, pos)?;
        } else {
            match (self.parent(1), self.parent(2), name.as_str()) {
                (Some("fmiModelDescription"), _, "CoSimulation") => self.co_simulation(e, pos)?,
                (Some("fmiModelDescription"), _, "ModelExchange") => self.model_exchange = true,
                (Some("fmiModelDescription"), _, "DefaultExperiment") => self.default_experiment(e, pos)?,
                (Some("LogCategories"), Some("fmiModelDescription"), "Category") => {
                    let a = Attrs::read(&self.ctx, e, "<Category>".into(), pos)?;
                    let category = a.required("name")?.to_owned();
                    self.log_categories.push(category);
                }
                (Some("ModelVariables"), Some("fmiModelDescription"), "ScalarVariable") => {
                    self.scalar_variable(e, pos)?
                }
                (Some("ScalarVariable"), Some("ModelVariables"), _) => self.type_element(e, &name, pos)?,
                (Some("Outputs"), Some("ModelStructure"), "Unknown") => self.unknown(e, pos)?,
                _ => {}
            }
        }
        if empty {
            self.end(&name)
        } else {
            self.stack.push(name);
            Ok(())
        }
    }

    fn close(&mut self, pos: usize) -> Result<(), ImportError> {
        // quick-xml has checked that the end tag matches the open one.
        match self.stack.pop() {
            Some(name) => self.end(&name),
            None => Err(self.ctx.xml_error(pos, "end tag without a start tag".into())),
        }
    }

    fn end(&mut self, name: &str) -> Result<(), ImportError> {
        if self.stack.is_empty() {
            self.root_done = true;
        } else if (!self.fmi3 && name == "ScalarVariable" || self.fmi3 && TYPES3.contains(&name))
            && self.parent(1) == Some("ModelVariables")
        {
            let Some(p) = self.pending.take() else {
                return Ok(());
            };
            let Some(kind) = p.kind else {
                return Err(self.ctx.invalid(
                    Some(p.pos),
                    format!(
                        "ScalarVariable \"{}\" has no type element (Real, Integer, Boolean, String or Enumeration)",
                        p.name
                    ),
                ));
            };
            if !self.names.insert(p.name.clone()) {
                return Err(self.ctx.invalid(Some(p.pos), format!("a second ScalarVariable named \"{}\"", p.name)));
            }
            self.variables.push(ScalarVariable {
                name: p.name,
                value_reference: p.value_reference,
                description: p.description,
                causality: p.causality,
                variability: p.variability,
                initial: p.initial,
                kind,
            });
        }
        Ok(())
    }

    fn root(&mut self, e: &BytesStart<'_>, pos: usize) -> Result<(), ImportError> {
        let a = Attrs::read(&self.ctx, e, "<fmiModelDescription>".into(), pos)?;
        // The version first: an FMI 1.0 or 3.0 file lacks other FMI 2.0 attributes.
        let version = a.required("fmiVersion")?.trim();
        let fmi3 = version.starts_with("3.");
        if version != "2.0" && !version.starts_with("2.0.") && !fmi3 {
            return Err(ImportError::NotFmi2 { file: self.ctx.file(), version: version.to_owned() });
        }
        self.fmi3 = fmi3;
        self.header = Some(Header {
            fmi_version: version.to_owned(),
            model_name: a.required("modelName")?.to_owned(),
            guid: a.required(if fmi3 { "instantiationToken" } else { "guid" })?.to_owned(),
            description: a.string("description"),
            generation_tool: a.string("generationTool"),
            generation_date_and_time: a.string("generationDateAndTime"),
        });
        Ok(())
    }

    fn co_simulation(&mut self, e: &BytesStart<'_>, pos: usize) -> Result<(), ImportError> {
        let a = Attrs::read(&self.ctx, e, "<CoSimulation>".into(), pos)?;
        let id = a.required("modelIdentifier")?;
        if !is_c_identifier(id) {
            return Err(a.invalid("modelIdentifier", id, "a C identifier"));
        }
        self.co_simulation = Some(CoSimulationInfo {
            model_identifier: id.to_owned(),
            needs_execution_tool: a.flag("needsExecutionTool")?,
            can_handle_variable_communication_step_size: a.flag("canHandleVariableCommunicationStepSize")?,
            can_interpolate_inputs: a.flag("canInterpolateInputs")?,
            max_output_derivative_order: a.parsed("maxOutputDerivativeOrder", "an unsigned integer")?.unwrap_or(0),
            can_run_asynchronuously: a.flag("canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: a.flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: a.flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: a.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: a.flag("canSerializeFMUstate")?,
            provides_directional_derivative: a.flag("providesDirectionalDerivative")?,
        });
        Ok(())
    }

    fn default_experiment(&mut self, e: &BytesStart<'_>, pos: usize) -> Result<(), ImportError> {
        let a = Attrs::read(&self.ctx, e, "<DefaultExperiment>".into(), pos)?;
        self.default_experiment = Some(DefaultExperiment {
            start_time: a.real("startTime")?,
            stop_time: a.real("stopTime")?,
            tolerance: a.real("tolerance")?,
            step_size: a.real("stepSize")?,
        });
        Ok(())
    }

    fn scalar_variable(&mut self, e: &BytesStart<'_>, pos: usize) -> Result<(), ImportError> {
        let mut a = Attrs::read(&self.ctx, e, "<ScalarVariable>".into(), pos)?;
        let name = a.required("name")?.to_owned();
        a.element = format!("<ScalarVariable name=\"{name}\">");
        let vr = a.required("valueReference")?;
        let value_reference =
            vr.trim().parse().map_err(|_| a.invalid("valueReference", vr, "an unsigned 32-bit integer"))?;
        let pending = PendingVariable {
            value_reference,
            description: a.string("description"),
            causality: a.enumerated("causality", Causality::from_xml, "a causality")?.unwrap_or(Causality::Local),
            variability: a
                .enumerated("variability", Variability::from_xml, "a variability")?
                .unwrap_or(Variability::Continuous),
            initial: a.enumerated("initial", Initial::from_xml, "exact, approx or calculated")?,
            kind: None,
            pos,
            name,
        };
        self.pending = Some(pending);
        Ok(())
    }

    fn type_element(&mut self, e: &BytesStart<'_>, element: &str, pos: usize) -> Result<(), ImportError> {
        let Some(var_name) = self.pending.as_ref().map(|p| p.name.clone()) else {
            return Ok(());
        };
        let label = format!("<{element}> of ScalarVariable \"{var_name}\"");
        let a = Attrs::read(&self.ctx, e, label, pos)?;
        let kind = match element {
            "Real" => VarKind::Real {
                start: a.real("start")?,
                unit: a.string("unit"),
                display_unit: a.string("displayUnit"),
                min: a.real("min")?,
                max: a.real("max")?,
            },
            "Integer" => {
                VarKind::Integer { start: a.integer("start")?, min: a.integer("min")?, max: a.integer("max")? }
            }
            "Boolean" => VarKind::Boolean { start: a.boolean("start")? },
            "String" => VarKind::String { start: a.string("start") },
            "Enumeration" => {
                VarKind::Enumeration { declared_type: a.string("declaredType"), start: a.integer("start")? }
            }
            // Annotations and unknown extensions.
            _ => return Ok(()),
        };
        let Some(p) = self.pending.as_mut() else {
            return Ok(());
        };
        if p.kind.is_some() {
            return Err(self
                .ctx
                .invalid(Some(pos), format!("ScalarVariable \"{var_name}\" has more than one type element")));
        }
        p.kind = Some(kind);
        Ok(())
    }

    fn unknown(&mut self, e: &BytesStart<'_>, pos: usize) -> Result<(), ImportError> {
        let (element, key, expected) = if self.fmi3 {
            ("<Output> of <ModelStructure>", "valueReference", "a value reference")
        } else {
            ("<Unknown> of <Outputs>", "index", "a variable index")
        };
        let a = Attrs::read(&self.ctx, e, element.into(), pos)?;
        let index = a.required(key)?;
        let index = index.trim().parse().map_err(|_| a.invalid(key, index, expected))?;
        let dependencies = match a.get("dependencies") {
            None => None,
            Some(d) => Some(parse_index_list(d).ok_or_else(|| {
                a.invalid(
                    "dependencies",
                    d,
                    if self.fmi3 { "a list of value references" } else { "a list of variable indices" },
                )
            })?),
        };
        let kinds = match a.get("dependenciesKind") {
            None => None,
            Some(k) => Some(
                k.split_ascii_whitespace()
                    .map(DependencyKind::from_xml)
                    .collect::<Option<Vec<_>>>()
                    .ok_or_else(|| a.invalid("dependenciesKind", k, "a list of dependency kinds"))?,
            ),
        };
        self.outputs.push(PendingOutput { index, dependencies, kinds, pos });
        Ok(())
    }

    /// FMI 3.0: the element of the root's children and the variables'.
    fn open3(&mut self, e: &BytesStart<'_>, name: &str, pos: usize) -> Result<(), ImportError> {
        match (self.parent(1), self.parent(2), name) {
            (Some("fmiModelDescription"), _, "CoSimulation") => self.co_simulation3(e, pos)?,
            (Some("fmiModelDescription"), _, "ModelExchange") => self.model_exchange = true,
            (Some("fmiModelDescription"), _, "DefaultExperiment") => self.default_experiment(e, pos)?,
            (Some("LogCategories"), Some("fmiModelDescription"), "Category") => {
                let a = Attrs::read(&self.ctx, e, "<Category>".into(), pos)?;
                let category = a.required("name")?.to_owned();
                self.log_categories.push(category);
            }
            (Some("ModelVariables"), Some("fmiModelDescription"), _) => self.variable3(e, name, pos)?,
            (Some(t), Some("ModelVariables"), "Dimension") if TYPES3.contains(&t) => {
                let var = self.pending.as_ref().map_or(String::new(), |p| p.name.clone());
                return Err(
                    self.unsupported(pos, format!("variable \"{var}\" is an array (<Dimension>); only scalars are"))
                );
            }
            (Some("String"), Some("ModelVariables"), "Start") => {
                let a = Attrs::read(&self.ctx, e, "<Start> of a String variable".into(), pos)?;
                let value = a.required("value")?.to_owned();
                if let Some(p) = self.pending.as_mut() {
                    p.kind = Some(VarKind::String { start: Some(value) });
                }
            }
            (Some("ModelStructure"), Some("fmiModelDescription"), "Output") => self.unknown(e, pos)?,
            _ => {}
        }
        Ok(())
    }

    fn unsupported(&self, pos: usize, message: String) -> ImportError {
        ImportError::Unsupported { file: self.ctx.file(), line: Some(self.ctx.line(pos)), message }
    }

    fn co_simulation3(&mut self, e: &BytesStart<'_>, pos: usize) -> Result<(), ImportError> {
        let a = Attrs::read(&self.ctx, e, "<CoSimulation>".into(), pos)?;
        let id = a.required("modelIdentifier")?;
        if !is_c_identifier(id) {
            return Err(a.invalid("modelIdentifier", id, "a C identifier"));
        }
        self.co_simulation = Some(CoSimulationInfo {
            model_identifier: id.to_owned(),
            needs_execution_tool: a.flag("needsExecutionTool")?,
            can_handle_variable_communication_step_size: a.flag("canHandleVariableCommunicationStepSize")?,
            can_interpolate_inputs: false,
            max_output_derivative_order: a.parsed("maxOutputDerivativeOrder", "an unsigned integer")?.unwrap_or(0),
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: a.flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: a.flag("canGetAndSetFMUState")?,
            can_serialize_fmu_state: a.flag("canSerializeFMUState")?,
            provides_directional_derivative: a.flag("providesDirectionalDerivatives")?,
        });
        Ok(())
    }

    /// One variable element of FMI 3.0 (`<Float64 name=… valueReference=…/>`).
    fn variable3(&mut self, e: &BytesStart<'_>, element: &str, pos: usize) -> Result<(), ImportError> {
        let mut a = Attrs::read(&self.ctx, e, format!("<{element}>"), pos)?;
        let name = a.required("name")?.to_owned();
        a.element = format!("<{element} name=\"{name}\">");
        let what = |why: &str| format!("variable \"{name}\" is {why}");
        if TYPES3.contains(&element) && a.get("start").is_some_and(|s| s.split_ascii_whitespace().nth(1).is_some()) {
            return Err(self.unsupported(pos, what("an array (several start values); only scalars are")));
        }
        let kind = match element {
            "Float64" => VarKind::Real {
                start: a.real("start")?,
                unit: a.string("unit"),
                display_unit: a.string("displayUnit"),
                min: a.real("min")?,
                max: a.real("max")?,
            },
            "Int32" => VarKind::Integer { start: a.integer("start")?, min: a.integer("min")?, max: a.integer("max")? },
            "Boolean" => VarKind::Boolean { start: a.boolean("start")? },
            "String" => VarKind::String { start: None },
            "Enumeration" => {
                let start =
                    match a.parsed::<i64>("start", "a 64-bit integer")? {
                        None => None,
                        Some(v) => Some(i32::try_from(v).map_err(|_| {
                            self.unsupported(pos, what("an Enumeration whose start does not fit 32 bits"))
                        })?),
                    };
                VarKind::Enumeration { declared_type: a.string("declaredType"), start }
            }
            "Clock" => return Err(self.unsupported(pos, what("a Clock (clocks need event mode)"))),
            "Float32" | "Int8" | "UInt8" | "Int16" | "UInt16" | "UInt32" | "Int64" | "UInt64" | "Binary" => {
                return Err(self.unsupported(
                    pos,
                    what(&format!("{element}; the importer drives Float64, Int32, Boolean, String and Enumeration")),
                ));
            }
            // Annotations and unknown extensions.
            _ => return Ok(()),
        };
        let vr = a.required("valueReference")?;
        let value_reference =
            vr.trim().parse().map_err(|_| a.invalid("valueReference", vr, "an unsigned 32-bit integer"))?;
        let causality = match a.get("causality").map(str::trim) {
            Some("structuralParameter") => {
                return Err(self.unsupported(pos, what("a structural parameter (configuration mode)")));
            }
            _ => a.enumerated("causality", Causality::from_xml, "a causality")?.unwrap_or(Causality::Local),
        };
        self.pending = Some(PendingVariable {
            value_reference,
            description: a.string("description"),
            causality,
            variability: a.enumerated("variability", Variability::from_xml, "a variability")?.unwrap_or(
                if matches!(kind, VarKind::Real { .. }) { Variability::Continuous } else { Variability::Discrete },
            ),
            initial: a.enumerated("initial", Initial::from_xml, "exact, approx or calculated")?,
            kind: Some(kind),
            pos,
            name,
        });
        Ok(())
    }

    /// FMI 3.0: value reference → position; a value reference is unique.
    fn value_reference_index(&self) -> Result<std::collections::HashMap<u32, usize>, ImportError> {
        let mut map = std::collections::HashMap::with_capacity(self.variables.len());
        for (i, v) in self.variables.iter().enumerate() {
            if let Some(j) = map.insert(v.value_reference, i) {
                return Err(self.ctx.invalid(
                    None,
                    format!(
                        "variables \"{}\" and \"{}\" share the value reference {}",
                        self.variables[j].name, v.name, v.value_reference
                    ),
                ));
            }
        }
        Ok(map)
    }

    fn variable_at(&self, index: usize, pos: usize, what: &str) -> Result<(usize, u32), ImportError> {
        match index.checked_sub(1).and_then(|i| self.variables.get(i).map(|v| (i, v))) {
            Some((i, v)) => Ok((i, v.value_reference)),
            None => Err(self.ctx.invalid(
                Some(pos),
                format!(
                    "{what} {index} is not a variable index (there are {} variables, counted from 1)",
                    self.variables.len()
                ),
            )),
        }
    }

    fn finish(mut self, end: usize) -> Result<ModelDescription, ImportError> {
        if let Some(open) = self.stack.last() {
            return Err(self.ctx.xml_error(end, format!("unexpected end of file: <{open}> is not closed")));
        }
        let Some(header) = self.header.take() else {
            return Err(self.ctx.invalid(None, "no <fmiModelDescription> element".into()));
        };
        let by_vr = if self.fmi3 { Some(self.value_reference_index()?) } else { None };
        let resolve = |index: usize, pos: usize, what: &str| match &by_vr {
            None => self.variable_at(index, pos, if what == "output" { "output index" } else { what }),
            Some(map) => match u32::try_from(index).ok().and_then(|vr| map.get(&vr)) {
                Some(&i) => Ok((i, self.variables[i].value_reference)),
                None => {
                    Err(self.ctx.invalid(Some(pos), format!("{what} {index} is not the value reference of a variable")))
                }
            },
        };
        let mut outputs = Vec::with_capacity(self.outputs.len());
        for o in &self.outputs {
            let (variable, value_reference) = resolve(o.index, o.pos, "output")?;
            let dependencies = match &o.dependencies {
                None => None,
                Some(deps) => {
                    if let Some(kinds) = &o.kinds
                        && kinds.len() != deps.len()
                    {
                        return Err(self.ctx.invalid(
                            Some(o.pos),
                            format!(
                                "output {}: {} dependencies but {} dependenciesKind entries",
                                o.index,
                                deps.len(),
                                kinds.len()
                            ),
                        ));
                    }
                    let mut list = Vec::with_capacity(deps.len());
                    for (k, &d) in deps.iter().enumerate() {
                        let (variable, value_reference) = resolve(d, o.pos, "dependency")?;
                        list.push(Dependency {
                            variable,
                            value_reference,
                            kind: o.kinds.as_ref().map(|kinds| kinds[k]),
                        });
                    }
                    Some(list)
                }
            };
            outputs.push(Output { variable, value_reference, dependencies });
        }
        Ok(ModelDescription {
            fmi_version: header.fmi_version,
            model_name: header.model_name,
            guid: header.guid,
            description: header.description,
            generation_tool: header.generation_tool,
            generation_date_and_time: header.generation_date_and_time,
            co_simulation: self.co_simulation,
            model_exchange: self.model_exchange,
            default_experiment: self.default_experiment,
            log_categories: self.log_categories,
            variables: self.variables,
            outputs,
        })
    }
}
