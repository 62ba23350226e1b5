//! The value-reference index of a model: which variable a value reference of a
//! given base type names, and in which phases it may be set. Built once per
//! instance from the model's table, so the hot path finds a variable without
//! scanning the table (the table stays the only source of truth).

use super::phase::Phase;
use crate::model::{BaseType, Causality, Initial, Kind, Model, Variability, Variable};

/// What the get/set hot path needs to know of one variable, found with one
/// indexed load: whether it exists, when it may be set, and its range.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Slot {
    /// The variable (for messages and the cold paths).
    pub(crate) var: Option<&'static Variable>,
    /// The phases (bits) in which the variable may be set.
    pub(crate) settable_in: u8,
    /// The independent variable: its value is the instance time.
    pub(crate) independent: bool,
    /// A variable the get fast path reads from the model: known, not the
    /// independent one (one test per value).
    pub(crate) model_read: bool,
    /// A parameter: setting it may change what `Model::check_step` answers.
    pub(crate) parameter: bool,
    /// A set while stepping stores a value at once iff `lo <= v <= hi`. For
    /// a variable settable while stepping with no check of the model's own
    /// and no parameter (whose set drops the step check) these are the
    /// declared range, with finite bounds (±f64::MAX when open, so ±inf and
    /// NaN fail) and an exclusive minimum moved up to the next f64; for any
    /// other the range is empty (`lo > hi`), so the fast path tests one
    /// range per value and nothing else.
    pub(crate) lo: f64,
    pub(crate) hi: f64,
}

impl Slot {
    const NONE: Slot =
        Slot { var: None, settable_in: 0, independent: false, model_read: false, parameter: false, lo: 0.0, hi: -1.0 };

    fn of<M: Model>(var: &'static Variable) -> Slot {
        let phases = [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete];
        let (lo, hi) = match var.kind {
            Kind::Real { min, max, .. } => {
                let lo = min.map_or(-f64::MAX, |lo| if var.min_exclusive { lo.next_up() } else { lo });
                (lo.max(-f64::MAX), max.unwrap_or(f64::MAX).min(f64::MAX))
            }
            Kind::Integer { min, max, .. } => (min.unwrap_or(i32::MIN) as f64, max.unwrap_or(i32::MAX) as f64),
            Kind::Boolean { .. } => (0.0, 1.0),
        };
        let settable_in = phases.iter().filter(|p| settable(var, **p).is_ok()).fold(0, |m, p| m | p.bit());
        let model_check = M::has_check(var.base_type(), var.value_reference);
        let fast =
            settable_in & Phase::StepComplete.bit() != 0 && !model_check && var.causality != Causality::Parameter;
        let (lo, hi) = if fast { (lo, hi) } else { (1.0, 0.0) };
        Slot {
            var: Some(var),
            settable_in,
            independent: var.causality == Causality::Independent,
            model_read: var.causality != Causality::Independent,
            parameter: var.causality == Causality::Parameter,
            lo,
            hi,
        }
    }
}

/// The variables of a model by base type and value reference.
pub(crate) struct VarIndex {
    /// Per base type (Real, Integer, Boolean): the slot of each value
    /// reference below [`INDEXED_VRS`].
    slots: [Vec<Slot>; 3],
}

/// Value references above this are looked up by scanning (none of ours are).
const INDEXED_VRS: u32 = 4096;

impl VarIndex {
    pub(crate) fn new<M: Model>() -> Self {
        let mut slots: [Vec<Slot>; 3] = Default::default();
        for v in M::INFO.variables {
            let Some(table) = slots.get_mut(v.base_type() as usize) else { continue };
            let vr = v.value_reference as usize;
            if v.value_reference < INDEXED_VRS {
                if table.len() <= vr {
                    table.resize(vr + 1, Slot::NONE);
                }
                table[vr] = Slot::of::<M>(v);
            }
        }
        VarIndex { slots }
    }

    /// The slot of a value reference of type `base` from the dense index
    /// (`None`: unknown, of another type, or beyond the index: see [`VarIndex::slot_slow`]).
    #[inline(always)]
    pub(crate) fn slot(&self, base: BaseType, vr: u32) -> Option<&Slot> {
        let s = self.slots.get(base as usize)?.get(vr as usize)?;
        if s.var.is_some() { Some(s) } else { None }
    }

    /// The slot of a value reference the dense index does not hold (made on
    /// the fly for one far beyond it), or the message naming why there is no
    /// such variable.
    /// The slots of one base type, by value reference (unknown ones are
    /// `Slot::NONE`: no variable, settable in no phase, out of range).
    #[inline(always)]
    pub(crate) fn table(&self, base: BaseType) -> &[Slot] {
        match self.slots.get(base as usize) {
            Some(t) => t,
            None => &[],
        }
    }

    #[cold]
    #[inline(never)]
    pub(crate) fn slot_slow<M: Model>(&self, base: BaseType, vr: u32) -> Result<Slot, String> {
        match self.get::<M>(base, vr) {
            Some(v) => Ok(Slot::of::<M>(v)),
            None => Err(lookup_error::<M>(base, vr)),
        }
    }

    /// Whether the variable with this value reference may be set in `phase`.
    #[inline]
    #[cfg(test)]
    pub(crate) fn may_set(&self, base: BaseType, vr: u32, var: &'static Variable, phase: Phase) -> Result<(), String> {
        match self.slots.get(base as usize).and_then(|t| t.get(vr as usize)) {
            Some(s) if s.var.is_some() && s.settable_in & phase.bit() != 0 => Ok(()),
            _ => settable(var, phase),
        }
    }

    #[inline]
    fn get<M: Model>(&self, base: BaseType, vr: u32) -> Option<&'static Variable> {
        if base == BaseType::String {
            return None;
        }
        if vr >= INDEXED_VRS {
            return M::INFO.variable(base, vr);
        }
        self.slots[base as usize].get(vr as usize).and_then(|s| s.var)
    }
}

/// The variable of model `M` with this base type and value reference, or the
/// message naming why there is none (unknown, or of another type).
#[inline(always)]
pub(crate) fn lookup<M: Model>(index: &VarIndex, base: BaseType, vr: u32) -> Result<&'static Variable, String> {
    match index.get::<M>(base, vr) {
        Some(v) => Ok(v),
        None => Err(lookup_error::<M>(base, vr)),
    }
}

#[cold]
#[inline(never)]
fn lookup_error<M: Model>(base: BaseType, vr: u32) -> String {
    match M::INFO.any_variable(vr) {
        Some(other) => format!(
            "value reference {vr} is '{}' of type {}, not a {} variable",
            other.name,
            other.base_type().name(),
            base.name()
        ),
        None => format!("unknown {} value reference {vr}", base.name()),
    }
}

/// Whether `var` may be set in `phase` (FMI 2.0 §4.2.4 and the variable's
/// causality, variability and initial).
pub(crate) fn settable(var: &Variable, phase: Phase) -> Result<(), String> {
    let before_init = matches!(phase, Phase::Instantiated | Phase::InitializationMode);
    let ok = match var.causality {
        Causality::Independent => false,
        Causality::Input => true,
        Causality::Parameter => var.variability == Variability::Tunable || before_init,
        _ => before_init && matches!(var.effective_initial(), Some(Initial::Exact | Initial::Approx)),
    } && var.variability != Variability::Constant;
    if ok {
        return Ok(());
    }
    Err(match (var.causality, var.variability) {
        (Causality::Parameter, Variability::Fixed) => {
            format!("'{}' is a fixed parameter and cannot be set after initialization", var.name)
        }
        (Causality::Independent, _) => format!("'{}' is the independent variable and cannot be set", var.name),
        (c, _) => format!("'{}' ({c:?}) cannot be set in state '{}'", var.name, phase.name()).to_lowercase(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_model::{self, Tiny};
    use crate::model::Model;

    #[test]
    fn finds_every_variable_by_type_and_value_reference() {
        let index = VarIndex::new::<Tiny>();
        for v in Tiny::INFO.variables {
            let found = lookup::<Tiny>(&index, v.base_type(), v.value_reference).unwrap();
            assert_eq!(found.name, v.name);
        }
        // A value reference beyond the dense index is found by scanning.
        assert_eq!(lookup::<Tiny>(&index, BaseType::Real, test_model::FAR).unwrap().name, "far");
    }

    #[test]
    fn unknown_and_mistyped_references_are_named() {
        let index = VarIndex::new::<Tiny>();
        assert_eq!(lookup::<Tiny>(&index, BaseType::Real, 77).unwrap_err(), "unknown Real value reference 77");
        let e = lookup::<Tiny>(&index, BaseType::Integer, test_model::GAIN).unwrap_err();
        assert_eq!(e, "value reference 1 is 'gain' of type Real, not a Integer variable");
        assert!(lookup::<Tiny>(&index, BaseType::String, 0).is_err());
        assert_eq!(lookup::<Tiny>(&index, BaseType::Integer, test_model::MODE).unwrap().name, "mode");
    }

    #[test]
    fn who_may_be_set_when() {
        let index = VarIndex::new::<Tiny>();
        let var = |vr| lookup::<Tiny>(&index, BaseType::Real, vr).unwrap();
        let (gain, input, out, time) =
            (var(test_model::GAIN), var(test_model::U), var(test_model::X), var(test_model::TIME));
        for p in [Phase::Instantiated, Phase::InitializationMode] {
            assert!(index.may_set(BaseType::Real, test_model::GAIN, gain, p).is_ok());
        }
        let e = index.may_set(BaseType::Real, test_model::GAIN, gain, Phase::StepComplete).unwrap_err();
        assert_eq!(e, "'gain' is a fixed parameter and cannot be set after initialization");
        assert!(index.may_set(BaseType::Real, test_model::U, input, Phase::StepComplete).is_ok());
        let e = index.may_set(BaseType::Real, test_model::X, out, Phase::Instantiated).unwrap_err();
        assert_eq!(e, "'x' (output) cannot be set in state 'instantiated'");
        let e = index.may_set(BaseType::Real, test_model::TIME, time, Phase::Instantiated).unwrap_err();
        assert_eq!(e, "'time' is the independent variable and cannot be set");
    }
}
