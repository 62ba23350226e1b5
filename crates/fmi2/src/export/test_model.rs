//! A tiny model for the export layer's own unit tests, so they depend on no
//! real FMU: `x' = gain · u`, with a fixed parameter, a tunable Integer, a
//! Boolean, an output and a local far beyond the dense value-reference index.

use serde::{Deserialize, Serialize};

use crate::model::{DefaultExperiment, Model, ModelInfo, Variable, Variables};

pub(crate) const TIME: u32 = 0;
pub(crate) const GAIN: u32 = 1;
pub(crate) const U: u32 = 2;
pub(crate) const X: u32 = 3;
pub(crate) const MODE: u32 = 5;
pub(crate) const FLAG: u32 = 6;
pub(crate) const FAR: u32 = 5000;
/// A step of this size panics (to test that a panic becomes fmi2Fatal).
pub(crate) const PANIC_STEP: f64 = 77.0;

static VARIABLES: [Variable; 7] = [
    Variable::time(TIME),
    Variable::real("gain", GAIN, "Gain").parameter().start(1.0).range(-10.0, 10.0),
    Variable::real("u", U, "Input").input().start(0.0),
    Variable::real("x", X, "State").output(),
    Variable::integer("mode", MODE, "Mode").tunable().int_start(1, 1, 3),
    Variable::boolean("flag", FLAG, "Flag").tunable().bool_start(false),
    Variable::real("far", FAR, "A local with a large value reference"),
];

/// The test model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Tiny {
    pub(crate) gain: f64,
    pub(crate) u: f64,
    pub(crate) x: f64,
    pub(crate) mode: i32,
    pub(crate) flag: bool,
}

/// Written by hand rather than with `fmu_variables!`, so the layer's tests
/// do not depend on the macro.
impl Variables for Tiny {
    fn check_real(&self, vr: u32, value: f64) -> Result<(), String> {
        if vr == GAIN && value == 0.0 { Err("the gain must not be zero".into()) } else { Ok(()) }
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        match vr {
            GAIN => self.gain = value,
            U => self.u = value,
            _ => {}
        }
    }

    fn set_integer(&mut self, _vr: u32, value: i32) {
        self.mode = value;
    }

    fn set_boolean(&mut self, _vr: u32, value: bool) {
        self.flag = value;
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        match vr {
            GAIN => self.gain,
            U => self.u,
            X => self.x,
            _ => 0.0,
        }
    }

    fn get_integer(&mut self, _vr: u32) -> i32 {
        self.mode
    }

    fn get_boolean(&mut self, _vr: u32) -> bool {
        self.flag
    }
}

impl Model for Tiny {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Tiny",
        description: "export-layer test model",
        version: "1",
        author: "tests",
        variables: &VARIABLES,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 },
        documentation: "",
    };

    fn instantiate() -> Self {
        Tiny { gain: 1.0, u: 0.0, x: 0.0, mode: 1, flag: false }
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), String> {
        if self.gain < 0.0 && self.mode == 3 {
            return Err("a negative gain needs mode 1 or 2".into());
        }
        self.x = 0.0;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        // The limit depends on a tunable parameter, so the layer's cache of
        // accepted step sizes must be dropped when it is set.
        let limit = 100.0 * self.mode as f64;
        if h > limit { Err(format!("a step of {h} s is too long (limit {limit} s)")) } else { Ok(()) }
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        if h == PANIC_STEP {
            panic!("deliberate test panic");
        }
        self.x += self.gain * self.u * h;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        if self.x.is_finite() { Ok(()) } else { Err("x is not finite".into()) }
    }
}
