//! `NomotoShip`: the plant of SPEC §1 (Nomoto model, rudder servo, modelling
//! error, disturbance, optional steering-gear limits).

use fmi2::{DefaultExperiment, Model, ModelInfo, Variable as V, units};
use models::{NomotoParams, NomotoShip};
use serde::{Deserialize, Serialize};

const RUDDER_COMMAND: u32 = 1;
const YAW_DISTURBANCE: u32 = 2;
const HEADING: u32 = 3;
const YAW_RATE: u32 = 4;
const RUDDER_ANGLE: u32 = 5;
const YAW_ACCEL: u32 = 6;
const TOTAL_DISTURBANCE: u32 = 7;
const K: u32 = 10;
const T: u32 = 11;
const ALPHA: u32 = 12;
const T_E: u32 = 13;
const HEADING_START: u32 = 14;
const YAW_RATE_START: u32 = 15;
const RUDDER_ANGLE_START: u32 = 16;
const C_PSI: u32 = 17;
const C_R: u32 = 18;
const C_R3: u32 = 19;
const DIST_AMPLITUDE: u32 = 20;
const DIST_START: u32 = 21;
const DIST_END: u32 = 22;
const RUDDER_LIMIT: u32 = 23;
const RUDDER_RATE_LIMIT: u32 = 24;
const INTERNAL_STEP: u32 = 25;
const RUDDER_LIMIT_ENABLED: u32 = 26;
const RUDDER_RATE_LIMIT_ENABLED: u32 = 27;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The paper scenario's start values, so a master with no settings reproduces it.
const P: NomotoParams = NomotoParams::PAPER;
const HEADING_START_VALUE: f64 = 10.0 * DEG;

static VARIABLES: [V; 26] = [
    V::time(0),
    V::real("rudder_command", RUDDER_COMMAND, "Commanded rudder angle δ_c (held over a step)")
        .input()
        .unit(units::RAD)
        .start(0.0),
    V::real("yaw_disturbance", YAW_DISTURBANCE, "External yaw disturbance w, added to the built-in pulse")
        .input()
        .unit(units::RAD_PER_S)
        .start(0.0),
    V::real("heading", HEADING, "Heading ψ").output().unit(units::RAD).initially_depends_on(&[HEADING_START]),
    V::real("yaw_rate", YAW_RATE, "Yaw rate r = ψ'")
        .output()
        .unit(units::RAD_PER_S)
        .initially_depends_on(&[YAW_RATE_START]),
    V::real("rudder_angle", RUDDER_ANGLE, "Rudder angle δ")
        .output()
        .unit(units::RAD)
        .initially_depends_on(&[RUDDER_ANGLE_START]),
    V::real("K", K, "Rudder gain K of the Nomoto model").parameter().unit(units::PER_S).start(P.k),
    V::real("T", T, "Time constant T of the Nomoto model").parameter().unit(units::S).start(P.t).min(0.0),
    V::real("alpha", ALPHA, "Coefficient α of the cubic yaw-rate term")
        .parameter()
        .unit(units::S2_PER_RAD2)
        .start(P.alpha),
    V::real("T_E", T_E, "Rudder servo time constant T_E").parameter().unit(units::S).start(P.t_e).min(0.0),
    V::real("heading_start", HEADING_START, "Initial heading ψ(0)")
        .parameter()
        .unit(units::RAD)
        .start(HEADING_START_VALUE),
    V::real("yaw_rate_start", YAW_RATE_START, "Initial yaw rate r(0)").parameter().unit(units::RAD_PER_S).start(0.0),
    V::real("rudder_angle_start", RUDDER_ANGLE_START, "Initial rudder angle δ(0)")
        .parameter()
        .unit(units::RAD)
        .start(0.0),
    V::real("modeling_error_heading", C_PSI, "Modelling error coefficient c_ψ of Δ = c_ψ·ψ + c_r·r + c_r3·r³")
        .parameter()
        .unit(units::PER_S)
        .start(P.c_psi),
    V::real("modeling_error_yaw_rate", C_R, "Modelling error coefficient c_r (−2: open-loop unstable ship)")
        .parameter()
        .start(P.c_r),
    V::real("modeling_error_yaw_rate3", C_R3, "Modelling error coefficient c_r3")
        .parameter()
        .unit(units::S2_PER_RAD2)
        .start(P.c_r3),
    V::real("disturbance_amplitude", DIST_AMPLITUDE, "Amplitude of the built-in rectangular disturbance pulse")
        .parameter()
        .unit(units::RAD_PER_S)
        .start(P.disturbance_amplitude),
    V::real("disturbance_start", DIST_START, "Time the pulse switches on (inclusive)")
        .parameter()
        .unit(units::S)
        .start(P.disturbance_start),
    V::real("disturbance_end", DIST_END, "Time the pulse switches off (exclusive)")
        .parameter()
        .unit(units::S)
        .start(P.disturbance_end),
    V::real("rudder_limit", RUDDER_LIMIT, "Rudder angle limit δ_max (when enabled)")
        .parameter()
        .unit(units::RAD)
        .start(P.rudder_limit)
        .min(0.0),
    V::real("rudder_rate_limit", RUDDER_RATE_LIMIT, "Rudder rate limit δ'_max (when enabled)")
        .parameter()
        .unit(units::RAD_PER_S)
        .start(P.rudder_rate_limit)
        .min(0.0),
    V::real(
        "internal_step",
        INTERNAL_STEP,
        "Largest internal RK4 step; any communication step is cut into equal sub-steps",
    )
    .parameter()
    .unit(units::S)
    .start(P.internal_step)
    .range(0.0, 1.0),
    V::boolean("rudder_limit_enabled", RUDDER_LIMIT_ENABLED, "Limit the rudder angle to ±rudder_limit")
        .parameter()
        .bool_start(false),
    V::boolean("rudder_rate_limit_enabled", RUDDER_RATE_LIMIT_ENABLED, "Limit the rudder rate to ±rudder_rate_limit")
        .parameter()
        .bool_start(false),
    V::real("yaw_accel", YAW_ACCEL, "Yaw acceleration r' at the current time and inputs").unit(units::RAD_PER_S2),
    V::real("total_disturbance", TOTAL_DISTURBANCE, "Disturbance w acting now: input plus pulse")
        .unit(units::RAD_PER_S),
];

/// NomotoShip as an FMU: the plant plus its held inputs and start values.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct NomotoShipFmu {
    ship: NomotoShip,
    heading_start: f64,
    yaw_rate_start: f64,
    rudder_angle_start: f64,
    rudder_command: f64,
    yaw_disturbance: f64,
    time: f64,
}

impl Model for NomotoShipFmu {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "NomotoShip",
        description: "First-order nonlinear Nomoto ship with rudder servo, modelling error and disturbance (Luo & Cong 2016, eq. 3-5)",
        version: crate::VERSION,
        author: crate::AUTHOR,
        variables: &VARIABLES,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 150.0, step_size: 0.01 },
        documentation: include_str!("../doc/NomotoShip.html"),
    };

    fn instantiate() -> Self {
        NomotoShipFmu {
            ship: NomotoShip::new(P, HEADING_START_VALUE, 0.0, 0.0),
            heading_start: HEADING_START_VALUE,
            yaw_rate_start: 0.0,
            rudder_angle_start: 0.0,
            rudder_command: 0.0,
            yaw_disturbance: 0.0,
            time: 0.0,
        }
    }

    fn check_real(&self, vr: u32, v: f64) -> Result<(), String> {
        match vr {
            K if v == 0.0 => Err("the rudder gain must not be zero".into()),
            T | T_E | INTERNAL_STEP | RUDDER_LIMIT | RUDDER_RATE_LIMIT if v <= 0.0 => Err("must be > 0".into()),
            _ => Ok(()),
        }
    }

    fn set_real(&mut self, vr: u32, v: f64) {
        let p = &mut self.ship.params;
        match vr {
            RUDDER_COMMAND => self.rudder_command = v,
            YAW_DISTURBANCE => self.yaw_disturbance = v,
            K => p.k = v,
            T => p.t = v,
            ALPHA => p.alpha = v,
            T_E => p.t_e = v,
            C_PSI => p.c_psi = v,
            C_R => p.c_r = v,
            C_R3 => p.c_r3 = v,
            DIST_AMPLITUDE => p.disturbance_amplitude = v,
            DIST_START => p.disturbance_start = v,
            DIST_END => p.disturbance_end = v,
            RUDDER_LIMIT => p.rudder_limit = v,
            RUDDER_RATE_LIMIT => p.rudder_rate_limit = v,
            INTERNAL_STEP => p.internal_step = v,
            // Start values also set the state, so that outputs read during
            // initialization mode are consistent with them.
            HEADING_START => (self.heading_start, self.ship.heading) = (v, v),
            YAW_RATE_START => (self.yaw_rate_start, self.ship.yaw_rate) = (v, v),
            RUDDER_ANGLE_START => (self.rudder_angle_start, self.ship.rudder_angle) = (v, v),
            _ => {}
        }
    }

    fn set_boolean(&mut self, vr: u32, v: bool) {
        match vr {
            RUDDER_LIMIT_ENABLED => self.ship.params.rudder_limit_enabled = v,
            RUDDER_RATE_LIMIT_ENABLED => self.ship.params.rudder_rate_limit_enabled = v,
            _ => {}
        }
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        let p = &self.ship.params;
        match vr {
            RUDDER_COMMAND => self.rudder_command,
            YAW_DISTURBANCE => self.yaw_disturbance,
            HEADING => self.ship.heading,
            YAW_RATE => self.ship.yaw_rate,
            RUDDER_ANGLE => self.ship.rudder_angle,
            YAW_ACCEL => {
                self.ship.derivatives(self.time, self.ship.state(), self.rudder_command, self.yaw_disturbance)[1]
            }
            TOTAL_DISTURBANCE => self.yaw_disturbance + p.pulse(self.time),
            K => p.k,
            T => p.t,
            ALPHA => p.alpha,
            T_E => p.t_e,
            HEADING_START => self.heading_start,
            YAW_RATE_START => self.yaw_rate_start,
            RUDDER_ANGLE_START => self.rudder_angle_start,
            C_PSI => p.c_psi,
            C_R => p.c_r,
            C_R3 => p.c_r3,
            DIST_AMPLITUDE => p.disturbance_amplitude,
            DIST_START => p.disturbance_start,
            DIST_END => p.disturbance_end,
            RUDDER_LIMIT => p.rudder_limit,
            RUDDER_RATE_LIMIT => p.rudder_rate_limit,
            INTERNAL_STEP => p.internal_step,
            _ => f64::NAN,
        }
    }

    fn get_boolean(&mut self, vr: u32) -> bool {
        match vr {
            RUDDER_LIMIT_ENABLED => self.ship.params.rudder_limit_enabled,
            RUDDER_RATE_LIMIT_ENABLED => self.ship.params.rudder_rate_limit_enabled,
            _ => false,
        }
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        self.ship.params.validate()?;
        let ship =
            NomotoShip::new(self.ship.params.clone(), self.heading_start, self.yaw_rate_start, self.rudder_angle_start);
        let p = &ship.params;
        if p.rudder_limit_enabled && ship.rudder_angle.abs() > p.rudder_limit {
            return Err(format!(
                "rudder_angle_start = {} lies outside the enabled rudder_limit = {}",
                ship.rudder_angle, p.rudder_limit
            ));
        }
        ship.validate_state()?;
        self.ship = ship;
        self.time = start_time;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        self.ship.check_step(h)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.ship.step(t, h, self.rudder_command, self.yaw_disturbance)?;
        self.time = t + h;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        self.ship.validate_state()?;
        for (name, v) in [
            ("heading_start", self.heading_start),
            ("yaw_rate_start", self.yaw_rate_start),
            ("rudder_angle_start", self.rudder_angle_start),
            ("rudder_command", self.rudder_command),
            ("yaw_disturbance", self.yaw_disturbance),
            ("time", self.time),
        ] {
            if !v.is_finite() {
                return Err(format!("{name} = {v} is not finite"));
            }
        }
        Ok(())
    }
}
