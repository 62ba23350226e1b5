//! What a model provides to be exported as an FMU: a static variable table and a
//! handful of plain safe methods. The export layer ([`crate::export`]) owns
//! everything the standard demands around them (state machine, checks, logging).

use serde::Serialize;
use serde::de::DeserializeOwned;

/// `causality` of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the environment before initialization (and, if tunable, between steps).
    Parameter,
    /// Computed from parameters during initialization.
    CalculatedParameter,
    /// Set by the master at communication points.
    Input,
    /// Read by the master at communication points.
    Output,
    /// Internal value, readable for monitoring.
    Local,
    /// The independent variable (time).
    Independent,
}

/// `variability` of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// May change at communication points (tunable parameter).
    Tunable,
    /// Changes only at communication points.
    Discrete,
    /// Changes continuously in time.
    Continuous,
}

/// `initial` attribute of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// The start value is used as it is.
    Exact,
    /// The start value is a guess the FMU may change during initialization.
    Approx,
    /// Computed by the FMU during initialization; no start value.
    Calculated,
}

/// A unit, its SI base-unit exponents and one display unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// Unit name used in the `unit` attribute, e.g. `rad/s`.
    pub name: &'static str,
    /// Exponent of second.
    pub s: i32,
    /// Exponent of radian.
    pub rad: i32,
    /// Display unit (name, factor): value_display = factor * value.
    pub display: Option<(&'static str, f64)>,
}

/// Units shared by the models; degrees are display units only.
pub mod units {
    use super::Unit;
    const DEG: f64 = 180.0 / std::f64::consts::PI;
    /// Angle.
    pub const RAD: Unit = Unit { name: "rad", s: 0, rad: 1, display: Some(("deg", DEG)) };
    /// Angular rate.
    pub const RAD_PER_S: Unit = Unit { name: "rad/s", s: -1, rad: 1, display: Some(("deg/s", DEG)) };
    /// Angular acceleration.
    pub const RAD_PER_S2: Unit = Unit { name: "rad/s2", s: -2, rad: 1, display: Some(("deg/s2", DEG)) };
    /// Time.
    pub const S: Unit = Unit { name: "s", s: 1, rad: 0, display: None };
    /// Inverse time (gain K of the Nomoto model).
    pub const PER_S: Unit = Unit { name: "1/s", s: -1, rad: 0, display: None };
    /// Coefficient of a cubic yaw-rate term.
    pub const S2_PER_RAD2: Unit = Unit { name: "s2/rad2", s: 2, rad: -2, display: None };
    /// Metre (positions of larger vessel models).
    pub const M: Unit = Unit { name: "m", s: 0, rad: 0, display: None };
    /// Speed (surge and sway speeds of larger vessel models), shown in knots.
    pub const M_PER_S: Unit = Unit { name: "m/s", s: -1, rad: 0, display: Some(("kn", 3600.0 / 1852.0)) };
}

impl Unit {
    /// Exponent of metre, derived from the name (no unit of ours has others).
    pub fn m(&self) -> i32 {
        match self.name {
            "m" | "m/s" | "m/s2" => 1,
            _ => 0,
        }
    }
}

/// Type, start value and bounds of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// `<Real>`.
    Real {
        /// Start value, if the variable has one.
        start: Option<f64>,
        /// Unit.
        unit: Option<Unit>,
        /// Lower bound, checked on set.
        min: Option<f64>,
        /// Upper bound, checked on set.
        max: Option<f64>,
    },
    /// `<Integer>`.
    Integer {
        /// Start value.
        start: Option<i32>,
        /// Lower bound, checked on set.
        min: Option<i32>,
        /// Upper bound, checked on set.
        max: Option<i32>,
    },
    /// `<Boolean>`.
    Boolean {
        /// Start value.
        start: Option<bool>,
    },
}

/// The FMI base type of a variable, for type checks on get/set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
}

impl BaseType {
    /// The name used in messages, e.g. `Real`.
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

/// One row of a model's variable table. Built with the `const fn` helpers so a
/// table reads as a list of declarations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Name, unique in the model.
    pub name: &'static str,
    /// Value reference, unique per base type.
    pub value_reference: u32,
    /// Human description.
    pub description: &'static str,
    /// causality.
    pub causality: Causality,
    /// variability.
    pub variability: Variability,
    /// initial (None = the standard's default for the combination).
    pub initial: Option<Initial>,
    /// Type, start and bounds.
    pub kind: Kind,
    /// Outputs: the inputs this variable depends on directly (direct feedthrough).
    pub output_dependencies: &'static [u32],
    /// Initial unknowns: the inputs and exact parameters it depends on at initialization.
    /// `None` means "all of them" (no attribute written).
    pub initial_dependencies: Option<&'static [u32]>,
    /// The Real lower bound `min` itself is refused (a domain `> min`, e.g.
    /// a time constant); the modelDescription can only say `min`, so the
    /// description should say "> min".
    pub min_exclusive: bool,
}

impl Variable {
    const fn new(name: &'static str, vr: u32, description: &'static str, kind: Kind) -> Self {
        Variable {
            name,
            value_reference: vr,
            description,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            kind,
            output_dependencies: &[],
            initial_dependencies: None,
            min_exclusive: false,
        }
    }
    /// A Real variable (local, continuous until told otherwise).
    pub const fn real(name: &'static str, vr: u32, description: &'static str) -> Self {
        Self::new(name, vr, description, Kind::Real { start: None, unit: None, min: None, max: None })
    }
    /// An Integer variable.
    pub const fn integer(name: &'static str, vr: u32, description: &'static str) -> Self {
        Self::new(name, vr, description, Kind::Integer { start: None, min: None, max: None })
    }
    /// A Boolean variable.
    pub const fn boolean(name: &'static str, vr: u32, description: &'static str) -> Self {
        Self::new(name, vr, description, Kind::Boolean { start: None })
    }
    /// The independent variable `time`.
    pub const fn time(vr: u32) -> Self {
        let mut v = Self::real("time", vr, "Simulation time");
        v.causality = Causality::Independent;
        v.kind = Kind::Real { start: None, unit: Some(units::S), min: None, max: None };
        v
    }
    /// A fixed parameter with an exact start value.
    pub const fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self
    }
    /// A tunable parameter (may be changed between steps).
    pub const fn tunable(mut self) -> Self {
        self = self.parameter();
        self.variability = Variability::Tunable;
        self
    }
    /// A parameter the FMU computes from the others during initialization.
    pub const fn calculated_parameter(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Calculated);
        self
    }
    /// A continuous input (start value required by the standard).
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self.variability = Variability::Continuous;
        self.initial = None;
        self
    }
    /// An output computed by the model (initial = calculated).
    pub const fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self.initial = Some(Initial::Calculated);
        self
    }
    /// Discrete variability (sampled signals).
    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }
    /// Outputs: direct feedthrough from these inputs.
    pub const fn depends_on(mut self, inputs: &'static [u32]) -> Self {
        self.output_dependencies = inputs;
        self
    }
    /// Initial unknowns: these knowns determine the initial value.
    pub const fn initially_depends_on(mut self, knowns: &'static [u32]) -> Self {
        self.initial_dependencies = Some(knowns);
        self
    }
    /// Unit of a Real variable.
    pub const fn unit(mut self, u: Unit) -> Self {
        if let Kind::Real { start, min, max, .. } = self.kind {
            self.kind = Kind::Real { start, unit: Some(u), min, max };
        }
        self
    }
    /// Start value of a Real variable.
    pub const fn start(mut self, value: f64) -> Self {
        if let Kind::Real { unit, min, max, .. } = self.kind {
            self.kind = Kind::Real { start: Some(value), unit, min, max };
        }
        self
    }
    /// Bounds of a Real variable (checked on set).
    pub const fn range(mut self, lo: f64, hi: f64) -> Self {
        if let Kind::Real { start, unit, .. } = self.kind {
            self.kind = Kind::Real { start, unit, min: Some(lo), max: Some(hi) };
        }
        self
    }
    /// Lower bound of a Real variable (checked on set).
    pub const fn min(mut self, lo: f64) -> Self {
        if let Kind::Real { start, unit, max, .. } = self.kind {
            self.kind = Kind::Real { start, unit, min: Some(lo), max };
        }
        self
    }
    /// A Real parameter that must be > 0: declares `min="0"` and refuses 0 itself.
    pub const fn positive(mut self) -> Self {
        self = self.min(0.0);
        self.min_exclusive = true;
        self
    }
    /// Whether a Real value lies within the declared bounds, the exclusive
    /// minimum included; the message names the range as an interval.
    pub fn check_range(&self, v: f64) -> Result<(), String> {
        if let Kind::Real { min, max, .. } = self.kind {
            let below = min.is_some_and(|lo| if self.min_exclusive { v <= lo } else { v < lo });
            if below || max.is_some_and(|hi| v > hi) {
                let lo = min.map_or("-inf".into(), |x| x.to_string());
                let hi = max.map_or("inf".into(), |x| x.to_string());
                return Err(if self.min_exclusive {
                    format!("'{}' = {v} is outside its range ({lo}, {hi}]: it must be > {lo}", self.name)
                } else {
                    format!("'{}' = {v} is outside its range [{lo}, {hi}]", self.name)
                });
            }
        }
        Ok(())
    }
    /// Start value and bounds of an Integer variable.
    pub const fn int_start(mut self, value: i32, lo: i32, hi: i32) -> Self {
        self.kind = Kind::Integer { start: Some(value), min: Some(lo), max: Some(hi) };
        self
    }
    /// Start value of a Boolean variable.
    pub const fn bool_start(mut self, value: bool) -> Self {
        self.kind = Kind::Boolean { start: Some(value) };
        self
    }

    /// The FMI base type.
    pub fn base_type(&self) -> BaseType {
        match self.kind {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer { .. } => BaseType::Integer,
            Kind::Boolean { .. } => BaseType::Boolean,
        }
    }

    /// The `initial` in force: the declared one or the standard's default.
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (Causality::Parameter, _) | (Causality::Input, _) => None,
            (Causality::Independent, _) => None,
            (_, Variability::Constant) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            _ => Some(Initial::Calculated),
        }
    }

    /// Whether the variable carries a start value the master may set before initialization.
    pub fn has_start(&self) -> bool {
        match self.kind {
            Kind::Real { start, .. } => start.is_some(),
            Kind::Integer { start, .. } => start.is_some(),
            Kind::Boolean { start } => start.is_some(),
        }
    }
}

/// The DefaultExperiment of the modelDescription.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// Start time.
    pub start_time: f64,
    /// Stop time.
    pub stop_time: f64,
    /// Communication step size.
    pub step_size: f64,
}

/// Static facts of an FMU that the modelDescription states.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// modelName and modelIdentifier (the library file stem).
    pub model_identifier: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Version of the model (usually the crate version).
    pub version: &'static str,
    /// Author or project.
    pub author: &'static str,
    /// The variable table; value references unique per base type.
    pub variables: &'static [Variable],
    /// DefaultExperiment.
    pub default_experiment: DefaultExperiment,
    /// HTML fragment describing the model, equations and references; the
    /// documentation page adds the variable table to it.
    pub documentation: &'static str,
}

impl ModelInfo {
    /// The variable with this base type and value reference.
    pub fn variable(&self, base: BaseType, vr: u32) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.value_reference == vr && v.base_type() == base)
    }

    /// The name of the variable with this value reference, for messages that
    /// must name it without repeating its declaration (`"?"` if unknown).
    pub fn name_of(&self, vr: u32) -> &'static str {
        self.any_variable(vr).map_or("?", |v| v.name)
    }

    /// A variable with this value reference of any type (for error messages).
    pub fn any_variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The deterministic GUID derived from the interface: a hash of the
    /// modelDescription this table generates ([`crate::describe::guid`]).
    pub fn guid(&self) -> String {
        crate::describe::guid(self)
    }

    /// The FMI 3.0 `instantiationToken`, derived like the GUID from the FMI
    /// 3.0 modelDescription ([`crate::describe::instantiation_token`]).
    pub fn instantiation_token(&self) -> String {
        crate::describe::instantiation_token(self)
    }

    /// Checks the table for the mistakes the standard forbids; used by tests and
    /// by the writer so that a bad table never becomes an FMU.
    pub fn check(&self) -> Result<(), String> {
        for (i, a) in self.variables.iter().enumerate() {
            for b in &self.variables[i + 1..] {
                if a.name == b.name {
                    return Err(format!("variable name '{}' is used twice", a.name));
                }
                if a.value_reference == b.value_reference && a.base_type() == b.base_type() {
                    return Err(format!(
                        "value reference {} is used by '{}' and '{}'",
                        a.value_reference, a.name, b.name
                    ));
                }
            }
            if matches!(a.causality, Causality::Parameter | Causality::Input) && !a.has_start() {
                return Err(format!("'{}' is a parameter or input and needs a start value", a.name));
            }
            for d in a.output_dependencies.iter().chain(a.initial_dependencies.unwrap_or(&[])) {
                if self.any_variable(*d).is_none() {
                    return Err(format!("'{}' depends on unknown value reference {d}", a.name));
                }
            }
        }
        Ok(())
    }
}

/// Typed access to a model's variables by value reference: what the export
/// layer calls for fmi2Get*/fmi2Set*. Generated by [`crate::fmu_variables!`]
/// from the model's one declaration per variable; value references reaching
/// these methods have already been checked against the table (known, of the
/// right type, allowed in the current state, finite, within the declared
/// bounds), so the model only does what only it knows.
pub trait Variables {
    /// Whether `check_real` / `check_integer` may refuse a value of this
    /// variable; the layer skips the call for the others. `true` unless known
    /// otherwise (the default is always correct, only slower).
    fn has_check(_base: BaseType, _vr: u32) -> bool
    where
        Self: Sized,
    {
        true
    }
    /// Model-specific check of a Real value about to be set (e.g. σ > 0).
    fn check_real(&self, _vr: u32, _value: f64) -> Result<(), String> {
        Ok(())
    }
    /// Model-specific check of an Integer value about to be set.
    fn check_integer(&self, _vr: u32, _value: i32) -> Result<(), String> {
        Ok(())
    }
    /// Stores a Real value (already checked).
    fn set_real(&mut self, vr: u32, value: f64);
    /// Stores an Integer value (already checked).
    fn set_integer(&mut self, _vr: u32, _value: i32) {}
    /// Stores a Boolean value (already checked).
    fn set_boolean(&mut self, _vr: u32, _value: bool) {}

    /// Reads a Real value; `&mut` so a model may evaluate outputs lazily.
    fn get_real(&mut self, vr: u32) -> f64;
    /// Reads an Integer value.
    fn get_integer(&mut self, _vr: u32) -> i32 {
        0
    }
    /// Reads a Boolean value.
    fn get_boolean(&mut self, _vr: u32) -> bool {
        false
    }
}

/// A plain Rust model the export layer can wrap: its static facts, its
/// variables ([`Variables`], usually from [`crate::fmu_variables!`]) and the
/// life cycle of the standard as a handful of plain safe methods.
pub trait Model: Variables + Clone + Serialize + DeserializeOwned + 'static {
    /// The static facts of the FMU.
    const INFO: ModelInfo;

    /// A new instance holding every start value of the table.
    fn instantiate() -> Self;

    /// Leaves initialization mode at `start_time`: checks the parameters together
    /// and sets the initial state. On `Err` the instance must be unchanged.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String>;

    /// Checks that a step of size `h` can be taken (e.g. not too many internal
    /// steps). It must depend only on `h` and the parameters: the layer skips
    /// it for a step size it has accepted until a parameter or the state changes.
    fn check_step(&self, _h: f64) -> Result<(), String> {
        Ok(())
    }

    /// Advances from `t` to `t + h`. On `Err` the instance must be unchanged.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;

    /// Checks a state restored from a serialized blob (finite values, valid
    /// enumerations), since a blob is untrusted input. The layer calls it for
    /// states of an initialized instance (step complete, terminated); every
    /// blob's parameters and inputs are also checked one by one as the setters
    /// check them, which is all a state before initialization must satisfy.
    fn validate_state(&self) -> Result<(), String> {
        Ok(())
    }
}
