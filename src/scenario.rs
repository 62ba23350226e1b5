//! Scenario files: which FMUs, how they are connected, start values, timing and
//! which variables play the roles the metrics need. TOML, e.g.
//!
//! ```toml
//! [simulation]
//! start = 0.0
//! stop = 150.0
//! step = 0.01
//! coupling = "gauss-seidel"      # or "jacobi"
//!
//! [[fmu]]
//! name = "ship"
//! fmu = "NomotoShip"             # a built FMU by model identifier, "fmi3/NomotoShip" for
//!                                # its FMI 3.0 archive, or a path to a .fmu (either version)
//!
//! [[connection]]
//! from = "controller.rudder_command"
//! to = "ship.rudder_command"
//!
//! [parameters]
//! "ship.heading_start" = 0.5235987755982988
//! "controller.law" = 2
//! ```
//!
//! The paper scenario is built in ([`Scenario::paper`]) and also shipped as
//! `examples/paper.toml`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use serde::{Deserialize, Serialize};

/// How outputs reach inputs at a communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Coupling {
    /// Outputs are passed on in dependency order at t_k, so a direct-feedthrough
    /// output (the controller's δ_c) reaches its consumer in the same step
    /// (SPEC §8).
    #[default]
    GaussSeidel,
    /// All outputs are read first, then all inputs set (libcosim's way): one
    /// step of lag through direct feedthrough. At t0 the connections are first
    /// settled to a fixed point (one sweep per FMU), as libcosim does.
    Jacobi,
}

impl std::fmt::Display for Coupling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Coupling::GaussSeidel => "gauss-seidel",
            Coupling::Jacobi => "jacobi",
        })
    }
}

/// Timing and coupling.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Simulation {
    /// Start time [s].
    pub start: f64,
    /// Stop time [s]; a multiple of `step` after `start`.
    pub stop: f64,
    /// Fixed communication step [s], also the controller's sample time.
    pub step: f64,
    /// Coupling of the FMUs at communication points.
    pub coupling: Coupling,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation { start: 0.0, stop: 150.0, step: 0.01, coupling: Coupling::GaussSeidel }
    }
}

impl Simulation {
    /// Number of steps from start to stop ([`models::step_count`], the rule
    /// of the in-process loop too); refuses bad timing with a reason.
    pub fn steps(&self) -> Result<usize> {
        let n = models::step_count(self.start, self.stop, self.step).map_err(anyhow::Error::msg)?;
        Ok(n as usize)
    }
}

/// One FMU instance of the system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuEntry {
    /// Instance name used in `instance.variable` references.
    pub name: String,
    /// A model identifier of the project's FMUs (`NomotoShip`), the FMI 3.0
    /// archive of one (`fmi3/NomotoShip`), or a path to a `.fmu` of FMI 2.0 or
    /// 3.0 (relative to the scenario file).
    pub fmu: String,
}

/// One connection of an output to an input.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Connection {
    /// `instance.output`.
    pub from: String,
    /// `instance.input`.
    pub to: String,
}

/// The variables that play the roles of the paper's metrics and of the CSV
/// columns (`instance.variable`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Signals {
    /// ψ.
    pub heading: String,
    /// r.
    pub yaw_rate: String,
    /// δ.
    pub rudder_angle: String,
    /// δ_c.
    pub rudder_command: String,
    /// ψ_d.
    pub heading_desired: String,
    /// r_d.
    pub yaw_rate_desired: String,
}

impl Default for Signals {
    fn default() -> Self {
        Signals {
            heading: "ship.heading".into(),
            yaw_rate: "ship.yaw_rate".into(),
            rudder_angle: "ship.rudder_angle".into(),
            rudder_command: "controller.rudder_command".into(),
            heading_desired: "reference.heading_desired".into(),
            yaw_rate_desired: "reference.yaw_rate_desired".into(),
        }
    }
}

impl Signals {
    /// (CSV column, variable) in the CSV's column order.
    pub fn columns(&self) -> [(&'static str, &str); 6] {
        [
            ("heading", &self.heading),
            ("yaw_rate", &self.yaw_rate),
            ("rudder_angle", &self.rudder_angle),
            ("rudder_command", &self.rudder_command),
            ("heading_desired", &self.heading_desired),
            ("yaw_rate_desired", &self.yaw_rate_desired),
        ]
    }
}

/// A start value or parameter from a scenario file or `--set`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// true / false.
    Bool(bool),
    /// An integer (also accepted for Real variables).
    Int(i64),
    /// A real number (accepted for Integer variables only when integral).
    Real(f64),
}

impl Value {
    /// The value as a real number.
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Bool(b) => f64::from(u8::from(b)),
            Value::Int(i) => i as f64,
            Value::Real(x) => x,
        }
    }

    /// Parses `--set` text: true/false, an integer or a real.
    pub fn parse(text: &str) -> Result<Value> {
        let t = text.trim();
        match t {
            "true" => return Ok(Value::Bool(true)),
            "false" => return Ok(Value::Bool(false)),
            _ => {}
        }
        if let Ok(i) = t.parse::<i64>() {
            return Ok(Value::Int(i));
        }
        t.parse::<f64>().map(Value::Real).map_err(|_| anyhow!("'{text}' is not a number or true/false"))
    }
}

/// A whole co-simulation scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Timing and coupling.
    #[serde(default)]
    pub simulation: Simulation,
    /// The FMU instances, in the order they are stepped.
    #[serde(rename = "fmu")]
    pub fmus: Vec<FmuEntry>,
    /// Output → input connections.
    #[serde(rename = "connection", default)]
    pub connections: Vec<Connection>,
    /// Start values and parameters by `instance.variable`, applied in
    /// initialization mode.
    #[serde(default)]
    pub parameters: BTreeMap<String, Value>,
    /// The variables behind the metrics and CSV columns.
    #[serde(default)]
    pub signals: Signals,
    /// Where relative FMU paths are resolved (the scenario file's folder).
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
    /// The file it was read from, for error messages.
    #[serde(skip)]
    pub source: Option<PathBuf>,
}

impl Scenario {
    /// The paper scenario of SPEC §4: NomotoShip, CourseController and
    /// HeadingReference with their default values, connected as in SPEC §8.
    pub fn paper() -> Scenario {
        let fmu = |name: &str, id: &str| FmuEntry { name: name.into(), fmu: id.into() };
        let c = |from: &str, to: &str| Connection { from: from.into(), to: to.into() };
        Scenario {
            simulation: Simulation::default(),
            fmus: vec![
                fmu("ship", "NomotoShip"),
                fmu("controller", "CourseController"),
                fmu("reference", "HeadingReference"),
            ],
            connections: vec![
                c("reference.heading_desired", "controller.heading_desired"),
                c("reference.yaw_rate_desired", "controller.yaw_rate_desired"),
                c("reference.yaw_accel_desired", "controller.yaw_accel_desired"),
                c("ship.heading", "controller.heading"),
                c("ship.yaw_rate", "controller.yaw_rate"),
                c("ship.rudder_angle", "controller.rudder_angle"),
                c("controller.rudder_command", "ship.rudder_command"),
            ],
            parameters: BTreeMap::new(),
            signals: Signals::default(),
            base_dir: None,
            source: None,
        }
    }

    /// Reads a scenario file; errors name the file and, for syntax and type
    /// errors, the line.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("cannot read scenario file {}", path.display()))?;
        let mut s = Scenario::from_toml(&text).map_err(|e| anyhow!("scenario file {}: {e}", path.display()))?;
        s.base_dir = path.parent().map(Path::to_path_buf);
        s.source = Some(path.to_path_buf());
        Ok(s)
    }

    /// Parses scenario TOML text.
    pub fn from_toml(text: &str) -> Result<Scenario> {
        let s: Scenario = toml::from_str(text).map_err(|e| anyhow!("{}", e.to_string().trim_end()))?;
        s.check()?;
        Ok(s)
    }

    /// The scenario as TOML text.
    pub fn to_toml(&self) -> Result<String> {
        Ok(toml::to_string_pretty(self)?)
    }

    /// Structural checks that need no FMU: names, references, timing.
    pub fn check(&self) -> Result<()> {
        self.simulation.steps()?;
        if self.fmus.is_empty() {
            bail!("the scenario has no [[fmu]]");
        }
        for (i, f) in self.fmus.iter().enumerate() {
            if f.name.is_empty() || f.name.contains('.') {
                bail!("FMU instance name '{}' must be non-empty and contain no '.'", f.name);
            }
            if self.fmus[..i].iter().any(|g| g.name == f.name) {
                bail!("FMU instance name '{}' is used twice", f.name);
            }
        }
        let refs = self.connections.iter().flat_map(|c| [&c.from, &c.to]);
        for r in refs.chain(self.parameters.keys()) {
            self.split(r)?;
        }
        for (_, r) in self.signals.columns() {
            self.split(r).context("in [signals]")?;
        }
        for (i, c) in self.connections.iter().enumerate() {
            if self.connections[..i].iter().any(|d| d.to == c.to) {
                bail!("input '{}' is connected twice", c.to);
            }
        }
        Ok(())
    }

    /// Splits `instance.variable`, checking that the instance exists.
    pub fn split<'a>(&self, reference: &'a str) -> Result<(usize, &'a str)> {
        let (inst, var) =
            reference.split_once('.').ok_or_else(|| anyhow!("'{reference}' is not of the form instance.variable"))?;
        let idx = self.fmus.iter().position(|f| f.name == inst).ok_or_else(|| {
            let names: Vec<&str> = self.fmus.iter().map(|f| f.name.as_str()).collect();
            anyhow!("'{reference}' names the unknown instance '{inst}' (instances: {})", names.join(", "))
        })?;
        if var.is_empty() {
            bail!("'{reference}' has no variable name");
        }
        Ok((idx, var))
    }

    /// The instance whose FMU has this model identifier (e.g. the controller).
    pub fn instance_of(&self, model_identifier: &str) -> Option<&str> {
        self.fmus
            .iter()
            .find(|f| {
                f.fmu == model_identifier
                    || f.fmu.strip_prefix("fmi3/") == Some(model_identifier)
                    || f.fmu.ends_with(&format!("{model_identifier}.fmu"))
            })
            .map(|f| f.name.as_str())
    }

    /// The scenario with every FMU named by model identifier taken in FMI
    /// `version` (2: `NomotoShip`, 3: `fmi3/NomotoShip`); paths stay as they are.
    pub fn with_fmi_version(mut self, version: u8) -> Result<Scenario> {
        if version != 2 && version != 3 {
            bail!("FMI version {version} is not supported (2 or 3)");
        }
        for f in &mut self.fmus {
            let id = f.fmu.strip_prefix("fmi3/").unwrap_or(&f.fmu);
            if id.is_empty() || id.ends_with(".fmu") || id.contains(['/', '\\']) {
                continue;
            }
            f.fmu = if version == 3 { format!("fmi3/{id}") } else { id.to_owned() };
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_paper_scenario_file_is_the_built_in_one() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper.toml");
        let mut file = Scenario::from_file(&path).unwrap();
        file.base_dir = None;
        file.source = None;
        assert_eq!(file, Scenario::paper());
    }

    #[test]
    fn round_trips_through_toml() {
        let s = Scenario::paper();
        assert_eq!(Scenario::from_toml(&s.to_toml().unwrap()).unwrap(), s);
    }

    #[test]
    fn errors_name_the_problem_and_line() {
        let e =
            Scenario::from_toml("[simulation]\nstop = \"x\"\n[[fmu]]\nname='a'\nfmu='b'\n").unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
        let e = Scenario::from_toml("[[fmu]]\nname='a'\nfmu='b'\n[parameters]\n'b.x' = 1\n").unwrap_err().to_string();
        assert!(e.contains("unknown instance 'b'"), "{e}");
        let e = Scenario::from_toml("[[fmu]]\nname='a'\nfmu='b'\nbogus=1\n").unwrap_err().to_string();
        assert!(e.contains("bogus"), "{e}");
        let e = Scenario::from_toml("[simulation]\nstep=0.03\nstop=1\n[[fmu]]\nname='a'\nfmu='b'\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("whole number of steps"), "{e}");
    }

    #[test]
    fn fmi_version_renames_model_identifiers_only() {
        let mut s = Scenario::paper();
        s.fmus.push(FmuEntry { name: "other".into(), fmu: "dir/Other.fmu".into() });
        let s3 = s.clone().with_fmi_version(3).unwrap();
        let specs: Vec<&str> = s3.fmus.iter().map(|f| f.fmu.as_str()).collect();
        assert_eq!(specs, ["fmi3/NomotoShip", "fmi3/CourseController", "fmi3/HeadingReference", "dir/Other.fmu"]);
        assert_eq!(s3.instance_of("CourseController"), Some("controller"));
        assert_eq!(s3.clone().with_fmi_version(2).unwrap(), s);
        assert!(s.with_fmi_version(1).unwrap_err().to_string().contains("2 or 3"));
    }

    #[test]
    fn values_parse() {
        assert_eq!(Value::parse("true").unwrap(), Value::Bool(true));
        assert_eq!(Value::parse("3").unwrap(), Value::Int(3));
        assert_eq!(Value::parse("0.5").unwrap(), Value::Real(0.5));
        assert!(Value::parse("abc").is_err());
    }
}
