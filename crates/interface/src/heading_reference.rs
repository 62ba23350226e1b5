//! `HeadingReference`: ψ_d with consistent r_d and a_d (SPEC §3), harmonic
//! (the paper scenario) or a setpoint through a rate- and acceleration-limited
//! third-order reference filter.

use fmi2::{DefaultExperiment, Model, ModelInfo, Variable as V, units};
use models::{HeadingReference, ReferenceMode, ReferenceParams};
use serde::{Deserialize, Serialize};

const HEADING_SETPOINT: u32 = 1;
const HEADING_DESIRED: u32 = 2;
const YAW_RATE_DESIRED: u32 = 3;
const YAW_ACCEL_DESIRED: u32 = 4;
const AMPLITUDE: u32 = 11;
const PERIOD: u32 = 12;
const OFFSET: u32 = 13;
const OMEGA_N: u32 = 14;
const ZETA_N: u32 = 15;
const MAX_YAW_RATE: u32 = 16;
const MAX_YAW_ACCEL: u32 = 17;
const HEADING_START: u32 = 18;
const MODE: u32 = 10;
const SHIP_K: u32 = 20;
const SHIP_T: u32 = 21;
const SHIP_ALPHA: u32 = 22;
const RUDDER_LIMIT: u32 = 23;
const RUDDER_RATE_LIMIT: u32 = 24;
const RUDDER_MARGIN: u32 = 25;
const LIMIT_YAW_RATE: u32 = 30;
const LIMIT_YAW_ACCEL: u32 = 31;
const LIMIT_YAW_JERK: u32 = 32;
const ALL_PARAMETERS: &[u32] =
    &[MODE, MAX_YAW_RATE, MAX_YAW_ACCEL, SHIP_K, SHIP_T, SHIP_ALPHA, RUDDER_LIMIT, RUDDER_RATE_LIMIT, RUDDER_MARGIN];

const DEG: f64 = std::f64::consts::PI / 180.0;
const START_KNOWNS: &[u32] = &[MODE, AMPLITUDE, PERIOD, OFFSET, HEADING_START];

static VARIABLES: [V; 23] = [
    V::time(0),
    V::real("heading_setpoint", HEADING_SETPOINT, "Commanded course (mode 2), filtered into ψ_d")
        .input()
        .unit(units::RAD)
        .start(0.0),
    V::real("heading_desired", HEADING_DESIRED, "Desired heading ψ_d")
        .output()
        .unit(units::RAD)
        .initially_depends_on(START_KNOWNS),
    V::real("yaw_rate_desired", YAW_RATE_DESIRED, "Desired yaw rate r_d = ψ_d'")
        .output()
        .unit(units::RAD_PER_S)
        .initially_depends_on(START_KNOWNS),
    V::real("yaw_accel_desired", YAW_ACCEL_DESIRED, "Desired yaw acceleration a_d = ψ_d''")
        .output()
        .unit(units::RAD_PER_S2)
        .initially_depends_on(START_KNOWNS),
    V::real("amplitude", AMPLITUDE, "Mode 1: amplitude A of ψ_d = offset + A·sin(2πt/P)")
        .parameter()
        .unit(units::RAD)
        .start(10.0 * DEG),
    V::real("period", PERIOD, "Mode 1: period P, > 0").parameter().unit(units::S).start(100.0).min(0.0),
    V::real("offset", OFFSET, "Mode 1: mean heading ψ_0").parameter().unit(units::RAD).start(0.0),
    V::real("omega_n", OMEGA_N, "Mode 2: natural frequency of the reference filter, > 0")
        .parameter()
        .unit(units::PER_S)
        .start(0.1)
        .min(0.0),
    V::real("zeta_n", ZETA_N, "Mode 2: relative damping of the reference filter, > 0").parameter().start(1.0).min(0.0),
    V::real("max_yaw_rate", MAX_YAW_RATE, "Mode 2: limit of |r_d|, > 0")
        .parameter()
        .unit(units::RAD_PER_S)
        .start(1.0 * DEG)
        .min(0.0),
    V::real("max_yaw_accel", MAX_YAW_ACCEL, "Mode 2: limit of |a_d|, > 0")
        .parameter()
        .unit(units::RAD_PER_S2)
        .start(0.2 * DEG)
        .min(0.0),
    V::real("heading_start", HEADING_START, "Mode 2: initial ψ_d").parameter().unit(units::RAD).start(0.0),
    V::integer(
        "mode",
        MODE,
        "1 = harmonic (paper scenario), 2 = setpoint through the reference filter, 3 = as 2 with limits from the ship and steering gear",
    )
    .parameter()
    .int_start(1, 1, 3),
    V::real("ship_K", SHIP_K, "Mode 3: the ship's rudder gain K (only |K| matters), ≠ 0")
        .parameter()
        .unit(units::PER_S)
        .start(-0.95),
    V::real("ship_T", SHIP_T, "Mode 3: the ship's time constant T, > 0").parameter().unit(units::S).start(10.31).min(0.0),
    V::real("ship_alpha", SHIP_ALPHA, "Mode 3: the ship's cubic coefficient α, ≥ 0")
        .parameter()
        .unit(units::S2_PER_RAD2)
        .start(81.75)
        .min(0.0),
    V::real("rudder_limit", RUDDER_LIMIT, "Mode 3: rudder angle limit δ_max of the steering gear, > 0")
        .parameter()
        .unit(units::RAD)
        .start(35.0 * DEG)
        .min(0.0),
    V::real("rudder_rate_limit", RUDDER_RATE_LIMIT, "Mode 3: rudder rate limit of the steering gear, > 0")
        .parameter()
        .unit(units::RAD_PER_S)
        .start(2.3 * DEG)
        .min(0.0),
    V::real("rudder_margin", RUDDER_MARGIN, "Mode 3: share ρ ∈ (0, 1] of the rudder limits the reference may use")
        .parameter()
        .start(0.5)
        .range(0.0, 1.0),
    V::real("limit_yaw_rate", LIMIT_YAW_RATE, "Rate limit r_max in force (mode 3: eq. R1)")
        .calculated_parameter()
        .unit(units::RAD_PER_S)
        .initially_depends_on(ALL_PARAMETERS),
    V::real("limit_yaw_accel", LIMIT_YAW_ACCEL, "Acceleration limit a_max in force (mode 3: eq. R2)")
        .calculated_parameter()
        .unit(units::RAD_PER_S2)
        .initially_depends_on(ALL_PARAMETERS),
    V::real("limit_yaw_jerk", LIMIT_YAW_JERK, "Jerk limit j_max in force (mode 3: eq. R3; else 1e300, none)")
        .calculated_parameter()
        .initially_depends_on(ALL_PARAMETERS),
];

/// HeadingReference as an FMU: the reference generator, its input and the time.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HeadingReferenceFmu {
    reference: HeadingReference,
    setpoint: f64,
    time: f64,
    /// ψ_d, r_d, a_d at `time` (recomputed after a step or set).
    #[serde(skip)]
    cache: Option<(f64, f64, f64)>,
}

impl HeadingReferenceFmu {
    fn outputs(&mut self) -> (f64, f64, f64) {
        *self.cache.get_or_insert_with(|| self.reference.outputs(self.time))
    }
}

fn set_param(p: &mut ReferenceParams, vr: u32, v: f64) {
    match vr {
        AMPLITUDE => p.amplitude = v,
        PERIOD => p.period = v,
        OFFSET => p.offset = v,
        OMEGA_N => p.omega_n = v,
        ZETA_N => p.zeta_n = v,
        MAX_YAW_RATE => p.max_yaw_rate = v,
        MAX_YAW_ACCEL => p.max_yaw_accel = v,
        HEADING_START => p.heading_start = v,
        SHIP_K => p.ship_k = v,
        SHIP_T => p.ship_t = v,
        SHIP_ALPHA => p.ship_alpha = v,
        RUDDER_LIMIT => p.rudder_limit = v,
        RUDDER_RATE_LIMIT => p.rudder_rate_limit = v,
        RUDDER_MARGIN => p.rudder_margin = v,
        _ => {}
    }
}

impl Model for HeadingReferenceFmu {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "HeadingReference",
        description: "Desired heading with consistent yaw rate and acceleration: harmonic or a filtered course change",
        version: crate::VERSION,
        author: crate::AUTHOR,
        variables: &VARIABLES,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 150.0, step_size: 0.01 },
        documentation: include_str!("../doc/HeadingReference.html"),
    };

    fn instantiate() -> Self {
        HeadingReferenceFmu {
            reference: HeadingReference::new(ReferenceParams::default()),
            setpoint: 0.0,
            time: 0.0,
            cache: None,
        }
    }

    fn check_real(&self, vr: u32, v: f64) -> Result<(), String> {
        if vr == HEADING_SETPOINT {
            return Ok(()); // the input: the layer has checked it is finite
        }
        let mut p = self.reference.params.clone();
        set_param(&mut p, vr, v);
        p.validate()
    }

    fn check_integer(&self, vr: u32, v: i32) -> Result<(), String> {
        match (vr, ReferenceMode::from_i32(v)) {
            (MODE, None) => Err("mode must be 1 (harmonic), 2 (setpoint through the reference filter) or 3 (setpoint, limits from the ship)".into()),
            _ => Ok(()),
        }
    }

    fn set_real(&mut self, vr: u32, v: f64) {
        self.cache = None;
        if vr == HEADING_SETPOINT {
            self.setpoint = v;
            return;
        }
        // Parameters are fixed, so this runs before initialization only: rebuild
        // the generator so outputs read in initialization mode match them.
        let mut p = self.reference.params.clone();
        set_param(&mut p, vr, v);
        self.reference = HeadingReference::new(p);
    }

    fn set_integer(&mut self, vr: u32, v: i32) {
        self.cache = None;
        if let (MODE, Some(mode)) = (vr, ReferenceMode::from_i32(v)) {
            let mut p = self.reference.params.clone();
            p.mode = mode;
            self.reference = HeadingReference::new(p);
        }
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        match vr {
            HEADING_DESIRED => return self.outputs().0,
            YAW_RATE_DESIRED => return self.outputs().1,
            YAW_ACCEL_DESIRED => return self.outputs().2,
            _ => {}
        }
        let p = &self.reference.params;
        match vr {
            HEADING_SETPOINT => self.setpoint,
            AMPLITUDE => p.amplitude,
            PERIOD => p.period,
            OFFSET => p.offset,
            OMEGA_N => p.omega_n,
            ZETA_N => p.zeta_n,
            MAX_YAW_RATE => p.max_yaw_rate,
            MAX_YAW_ACCEL => p.max_yaw_accel,
            HEADING_START => p.heading_start,
            SHIP_K => p.ship_k,
            SHIP_T => p.ship_t,
            SHIP_ALPHA => p.ship_alpha,
            RUDDER_LIMIT => p.rudder_limit,
            RUDDER_RATE_LIMIT => p.rudder_rate_limit,
            RUDDER_MARGIN => p.rudder_margin,
            LIMIT_YAW_RATE => self.reference.limits.max_yaw_rate,
            LIMIT_YAW_ACCEL => self.reference.limits.max_yaw_accel,
            // A finite stand-in for "no limit": FMI Reals may not be infinite.
            LIMIT_YAW_JERK => self.reference.limits.max_yaw_jerk.min(1e300),
            _ => f64::NAN,
        }
    }

    fn get_integer(&mut self, vr: u32) -> i32 {
        match vr {
            MODE => self.reference.params.mode.as_i32(),
            _ => 0,
        }
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        self.reference.params.validate()?;
        self.reference = HeadingReference::new(self.reference.params.clone());
        self.time = start_time;
        self.cache = None;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        self.reference.check_step(h)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.reference.step(t, h, self.setpoint)?;
        self.time = t + h;
        self.cache = None;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        self.reference.validate_state()?;
        if !(self.setpoint.is_finite() && self.time.is_finite()) {
            return Err("the setpoint or the time is not finite".into());
        }
        Ok(())
    }
}
