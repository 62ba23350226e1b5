//! `HeadingReference`: ψ_d with consistent r_d and a_d (SPEC §3), harmonic
//! (the paper scenario) or a setpoint through a rate- and acceleration-limited
//! third-order reference filter, or a turn at a preset rate of turn or
//! turning radius.

use fmi2::{DefaultExperiment, Model, ModelInfo, units};
use models::{HeadingReference, ReferenceMode, ReferenceParams};
use serde::{Deserialize, Serialize};

const P: ReferenceParams = ReferenceParams::PAPER;
const ALL_PARAMETERS: &[u32] = &[
    MODE,
    MAX_YAW_RATE,
    MAX_YAW_ACCEL,
    SHIP_K,
    SHIP_T,
    SHIP_ALPHA,
    RUDDER_LIMIT,
    RUDDER_RATE_LIMIT,
    RUDDER_MARGIN,
    RATE_OF_TURN,
];
const START_KNOWNS: &[u32] = &[MODE, AMPLITUDE, PERIOD, OFFSET, HEADING_START];

fmi2::fmu_variables! {
    static VARIABLES for HeadingReferenceFmu, |m, v|,
        validate(m.reference.params.validate()), on_set(m.fresh = false),
        // Parameters are fixed, so this runs before initialization only: rebuild
        // the generator so outputs read in initialization mode match them.
        on_parameter_set(m.reference = HeadingReference::new(m.reference.params.clone()));
    TIME = 0: time;
    HEADING_SETPOINT = 1: real("heading_setpoint", "Commanded course (mode 2), filtered into ψ_d")
        .input().unit(units::RAD).start(0.0)
        => field(m.setpoint);
    HEADING_DESIRED = 2: real("heading_desired", "Desired heading ψ_d").output().unit(units::RAD)
        .initially_depends_on(START_KNOWNS)
        => get(m.output(0));
    YAW_RATE_DESIRED = 3: real("yaw_rate_desired", "Desired yaw rate r_d = ψ_d'").output().unit(units::RAD_PER_S)
        .initially_depends_on(START_KNOWNS)
        => get(m.output(1));
    YAW_ACCEL_DESIRED = 4: real("yaw_accel_desired", "Desired yaw acceleration a_d = ψ_d''").output()
        .unit(units::RAD_PER_S2).initially_depends_on(START_KNOWNS)
        => get(m.output(2));
    AMPLITUDE = 11: real("amplitude", "Mode 1: amplitude A of ψ_d = offset + A·sin(2πt/P)").parameter()
        .unit(units::RAD).start(P.amplitude)
        => field(m.reference.params.amplitude);
    PERIOD = 12: real("period", "Mode 1: period P, > 0").parameter().unit(units::S).start(P.period).positive()
        => field(m.reference.params.period);
    OFFSET = 13: real("offset", "Mode 1: mean heading ψ_0").parameter().unit(units::RAD).start(P.offset)
        => field(m.reference.params.offset);
    OMEGA_N = 14: real("omega_n", "Mode 2: natural frequency of the reference filter, > 0").parameter()
        .unit(units::PER_S).start(P.omega_n).positive()
        => field(m.reference.params.omega_n);
    ZETA_N = 15: real("zeta_n", "Mode 2: relative damping of the reference filter, > 0").parameter()
        .start(P.zeta_n).positive()
        => field(m.reference.params.zeta_n);
    MAX_YAW_RATE = 16: real("max_yaw_rate", "Mode 2: limit of |r_d|, > 0").parameter().unit(units::RAD_PER_S)
        .start(P.max_yaw_rate).positive()
        => field(m.reference.params.max_yaw_rate);
    MAX_YAW_ACCEL = 17: real("max_yaw_accel", "Mode 2: limit of |a_d|, > 0").parameter().unit(units::RAD_PER_S2)
        .start(P.max_yaw_accel).positive()
        => field(m.reference.params.max_yaw_accel);
    HEADING_START = 18: real("heading_start", "Mode 2: initial ψ_d").parameter().unit(units::RAD)
        .start(P.heading_start)
        => field(m.reference.params.heading_start);
    MODE = 10: integer("mode", "1 = harmonic (paper scenario), 2 = setpoint through the reference filter, 3 = as 2 with limits from the ship and steering gear, 4 = turn to the setpoint at the preset rate_of_turn, 5 = turn at the preset turn_radius (rate = speed/turn_radius)")
        .parameter().int_start(P.mode.as_i32(), 1, 5)
        => get(m.reference.params.mode.as_i32()),
           set(if let Some(mode) = ReferenceMode::from_i32(v) { m.reference.params.mode = mode }),
           check(match ReferenceMode::from_i32(v) {
               Some(_) => Ok(()),
               None => Err("mode must be 1 (harmonic), 2 (setpoint through the reference filter), 3 (setpoint, limits from the ship), 4 (turn at the preset rate of turn) or 5 (turn at the preset radius)".into()),
           });
    SHIP_K = 20: real("ship_K", "Mode 3: the ship's rudder gain K (only |K| matters), ≠ 0").parameter()
        .unit(units::PER_S).start(P.ship_k)
        => field(m.reference.params.ship_k), check(crate::nonzero(v));
    SHIP_T = 21: real("ship_T", "Mode 3: the ship's time constant T, > 0").parameter().unit(units::S)
        .start(P.ship_t).positive()
        => field(m.reference.params.ship_t);
    SHIP_ALPHA = 22: real("ship_alpha", "Mode 3: the ship's cubic coefficient α, ≥ 0").parameter()
        .unit(units::S2_PER_RAD2).start(P.ship_alpha).min(0.0)
        => field(m.reference.params.ship_alpha);
    RUDDER_LIMIT = 23: real("rudder_limit", "Mode 3: rudder angle limit δ_max of the steering gear, > 0").parameter()
        .unit(units::RAD).start(P.rudder_limit).positive()
        => field(m.reference.params.rudder_limit);
    RUDDER_RATE_LIMIT = 24: real("rudder_rate_limit", "Mode 3: rudder rate limit of the steering gear, > 0")
        .parameter().unit(units::RAD_PER_S).start(P.rudder_rate_limit).positive()
        => field(m.reference.params.rudder_rate_limit);
    RUDDER_MARGIN = 25: real("rudder_margin", "Mode 3: share ρ ∈ (0, 1] of the rudder limits the reference may use")
        .parameter().start(P.rudder_margin).range(0.0, 1.0).positive()
        => field(m.reference.params.rudder_margin);
    LIMIT_YAW_RATE = 30: real("limit_yaw_rate", "Rate limit r_max in force (mode 3: eq. R1)").calculated_parameter()
        .unit(units::RAD_PER_S).initially_depends_on(ALL_PARAMETERS)
        => get(m.reference.limits.max_yaw_rate);
    LIMIT_YAW_ACCEL = 31: real("limit_yaw_accel", "Acceleration limit a_max in force (mode 3: eq. R2)")
        .calculated_parameter().unit(units::RAD_PER_S2).initially_depends_on(ALL_PARAMETERS)
        => get(m.reference.limits.max_yaw_accel);
    // A finite stand-in for "no limit": FMI Reals may not be infinite.
    LIMIT_YAW_JERK = 32: real("limit_yaw_jerk", "Jerk limit j_max in force (mode 3: eq. R3; else 1e300, none)")
        .calculated_parameter().initially_depends_on(ALL_PARAMETERS)
        => get(m.reference.limits.max_yaw_jerk.min(1e300));
    SPEED = 40: real("speed", "Mode 5: the ship's speed U over ground, e.g. MarinerShip's speed output (rate of turn U/turn_radius)")
        .input().unit(units::M_PER_S).start(0.0).min(0.0)
        => field(m.speed);
    RATE_OF_TURN = 41: real("rate_of_turn", "Mode 4: preset rate of turn of a course change, > 0").parameter()
        .unit(units::RAD_PER_S).start(P.rate_of_turn).positive()
        => field(m.reference.params.rate_of_turn);
    TURN_RADIUS = 42: real("turn_radius", "Mode 5: preset turning radius R of a course change, > 0").parameter()
        .unit(units::M).start(P.turn_radius).positive()
        => field(m.reference.params.turn_radius);
    PRESET_RATE_OF_TURN = 43: real("preset_rate_of_turn", "Rate of turn in force: mode 4 rate_of_turn, mode 5 speed/turn_radius, else 0")
        .output().unit(units::RAD_PER_S).depends_on(&[SPEED]).initially_depends_on(&[MODE, RATE_OF_TURN, TURN_RADIUS, SPEED])
        => get(m.reference.params.preset_rate_of_turn(m.speed));
}

/// HeadingReference as an FMU: the reference generator, its input and the time.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HeadingReferenceFmu {
    reference: HeadingReference,
    setpoint: f64,
    /// Input `speed`, handed to the reference at each step.
    speed: f64,
    time: f64,
    /// ψ_d, r_d, a_d at `time`, valid while `fresh` (a step or set clears it).
    #[serde(skip)]
    cache: [f64; 3],
    #[serde(skip)]
    fresh: bool,
}

impl HeadingReferenceFmu {
    /// Output `i` of (ψ_d, r_d, a_d), computed once per communication point.
    #[inline]
    fn output(&mut self, i: usize) -> f64 {
        if !self.fresh {
            let (psi, r, a) = self.reference.outputs(self.time);
            self.cache = [psi, r, a];
            self.fresh = true;
        }
        self.cache[i]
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
            speed: 0.0,
            time: 0.0,
            cache: [0.0; 3],
            fresh: false,
        }
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        self.reference.params.validate()?;
        self.reference = HeadingReference::new(self.reference.params.clone());
        self.time = start_time;
        self.fresh = false;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        self.reference.check_step(h)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.reference.speed = self.speed;
        self.reference.step(t, h, self.setpoint)?;
        self.time = t + h;
        self.fresh = false;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        self.reference.validate_state()?;
        if !(self.setpoint.is_finite() && self.time.is_finite() && self.speed.is_finite() && self.speed >= 0.0) {
            return Err("the setpoint, the speed or the time is not finite (or the speed is negative)".into());
        }
        Ok(())
    }
}
