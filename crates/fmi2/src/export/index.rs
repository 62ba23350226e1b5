//! The value-reference index of a model: which variable a value reference of a
//! given base type names, and in which phases it may be set. Built once per
//! instance from the model's table, so the hot path finds a variable without
//! scanning the table (the table stays the only source of truth).

use super::phase::Phase;
use crate::model::{BaseType, Causality, Initial, Model, Variability, Variable};

/// The variables of a model by base type and value reference.
pub(crate) struct VarIndex {
    /// Per base type (Real, Integer, Boolean): table position + 1 by value
    /// reference (0 = none).
    by_vr: [Vec<u16>; 3],
    /// Per table position: the phases (bits) in which the variable may be set.
    settable_in: Vec<u8>,
}

/// Value references above this are looked up by scanning (none of ours are).
const INDEXED_VRS: u32 = 4096;

impl VarIndex {
    pub(crate) fn new(vars: &[Variable]) -> Self {
        let mut by_vr: [Vec<u16>; 3] = Default::default();
        for (i, v) in vars.iter().enumerate() {
            let Some(slot) = by_vr.get_mut(v.base_type() as usize) else { continue };
            let vr = v.value_reference as usize;
            if v.value_reference < INDEXED_VRS && i < u16::MAX as usize {
                if slot.len() <= vr {
                    slot.resize(vr + 1, 0);
                }
                slot[vr] = i as u16 + 1;
            }
        }
        let phases = [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete];
        let settable_in = vars
            .iter()
            .map(|v| phases.iter().filter(|p| settable(v, **p).is_ok()).fold(0, |m, p| m | p.bit()))
            .collect();
        VarIndex { by_vr, settable_in }
    }

    /// Whether the variable with this value reference may be set in `phase`.
    #[inline]
    pub(crate) fn may_set(&self, base: BaseType, vr: u32, var: &'static Variable, phase: Phase) -> Result<(), String> {
        let pos = self.by_vr.get(base as usize).and_then(|t| t.get(vr as usize)).copied().unwrap_or(0);
        match self.settable_in.get((pos as usize).wrapping_sub(1)) {
            Some(mask) if mask & phase.bit() != 0 => Ok(()),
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
        match self.by_vr[base as usize].get(vr as usize) {
            Some(&i) if i > 0 => M::INFO.variables.get(i as usize - 1),
            _ => None,
        }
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
        let index = VarIndex::new(Tiny::INFO.variables);
        for v in Tiny::INFO.variables {
            let found = lookup::<Tiny>(&index, v.base_type(), v.value_reference).unwrap();
            assert_eq!(found.name, v.name);
        }
        // A value reference beyond the dense index is found by scanning.
        assert_eq!(lookup::<Tiny>(&index, BaseType::Real, test_model::FAR).unwrap().name, "far");
    }

    #[test]
    fn unknown_and_mistyped_references_are_named() {
        let index = VarIndex::new(Tiny::INFO.variables);
        assert_eq!(lookup::<Tiny>(&index, BaseType::Real, 77).unwrap_err(), "unknown Real value reference 77");
        let e = lookup::<Tiny>(&index, BaseType::Integer, test_model::GAIN).unwrap_err();
        assert_eq!(e, "value reference 1 is 'gain' of type Real, not a Integer variable");
        assert!(lookup::<Tiny>(&index, BaseType::String, 0).is_err());
        assert_eq!(lookup::<Tiny>(&index, BaseType::Integer, test_model::MODE).unwrap().name, "mode");
    }

    #[test]
    fn who_may_be_set_when() {
        let index = VarIndex::new(Tiny::INFO.variables);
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
