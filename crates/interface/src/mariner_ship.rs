//! `MarinerShip`: the Mariner-class cargo vessel of `mariner.md` (3-DOF
//! nonlinear manoeuvring model with its steering gear), a higher-fidelity test
//! plant for the course controller. Names follow NomotoShip where the meaning
//! is the same; the rudder input and output are in the helm sign.

use fmi2::{DefaultExperiment, Model, ModelInfo, Variable as V, units};
use models::mariner::{EAST, HEADING, NORTH, RUDDER_HYDRO, SURGE_PERTURBATION, SWAY, YAW_RATE};
use models::{MarinerParams, MarinerShip};
use serde::{Deserialize, Serialize};

const RUDDER_COMMAND: u32 = 1;
const HEADING_OUT: u32 = 3;
const YAW_RATE_OUT: u32 = 4;
const RUDDER_ANGLE: u32 = 5;
const YAW_ACCEL: u32 = 6;
const NORTH_OUT: u32 = 7;
const EAST_OUT: u32 = 8;
const SURGE_SPEED: u32 = 9;
const SWAY_SPEED: u32 = 10;
const SPEED: u32 = 11;
const COURSE_OVER_GROUND: u32 = 12;
const U0: u32 = 20;
const HEADING_START: u32 = 21;
const YAW_RATE_START: u32 = 22;
const RUDDER_ANGLE_START: u32 = 23;
const SURGE_PERTURBATION_START: u32 = 24;
const SWAY_SPEED_START: u32 = 25;
const NORTH_START: u32 = 26;
const EAST_START: u32 = 27;
const RUDDER_LIMIT: u32 = 28;
const RUDDER_RATE_LIMIT: u32 = 29;
const INTERNAL_STEP: u32 = 30;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The source's values (`mariner.md` §1): U0 = 7.7175 m/s, 40°, 5 °/s, RK4 at 0.05 s.
const P: MarinerParams =
    MarinerParams { u0: 7.7175, rudder_limit: 40.0 * DEG, rudder_rate_limit: 5.0 * DEG, internal_step: 0.05 };

/// What the speed outputs depend on at initialization.
const SPEED_KNOWNS: &[u32] = &[U0, SURGE_PERTURBATION_START, SWAY_SPEED_START];
const COURSE_KNOWNS: &[u32] = &[U0, SURGE_PERTURBATION_START, SWAY_SPEED_START, HEADING_START];

static VARIABLES: [V; 23] = [
    V::time(0),
    V::real(
        "rudder_command",
        RUDDER_COMMAND,
        "Commanded rudder angle δ_c, helm sign: > 0 turns to starboard (held over a step; clamped to ±rudder_limit)",
    )
    .input()
    .unit(units::RAD)
    .start(0.0),
    V::real("heading", HEADING_OUT, "Heading ψ, clockwise from North, unwrapped")
        .output()
        .unit(units::RAD)
        .initially_depends_on(&[HEADING_START]),
    V::real("yaw_rate", YAW_RATE_OUT, "Yaw rate r = ψ' (> 0: bow swings to starboard)")
        .output()
        .unit(units::RAD_PER_S)
        .initially_depends_on(&[YAW_RATE_START]),
    V::real("rudder_angle", RUDDER_ANGLE, "Actual rudder angle δ, helm sign (the same sign as rudder_command)")
        .output()
        .unit(units::RAD)
        .initially_depends_on(&[RUDDER_ANGLE_START]),
    V::real("north", NORTH_OUT, "North position x of the body origin (3.7 m ahead of the CG)")
        .output()
        .unit(units::M)
        .initially_depends_on(&[NORTH_START]),
    V::real("east", EAST_OUT, "East position y of the body origin")
        .output()
        .unit(units::M)
        .initially_depends_on(&[EAST_START]),
    V::real("surge_speed", SURGE_SPEED, "Total surge speed u = U0 + Δu")
        .output()
        .unit(units::M_PER_S)
        .initially_depends_on(&[U0, SURGE_PERTURBATION_START]),
    V::real("sway_speed", SWAY_SPEED, "Sway speed v (> 0: to starboard)")
        .output()
        .unit(units::M_PER_S)
        .initially_depends_on(&[SWAY_SPEED_START]),
    V::real("speed", SPEED, "Total speed U = √(u² + v²)")
        .output()
        .unit(units::M_PER_S)
        .initially_depends_on(SPEED_KNOWNS),
    V::real("course_over_ground", COURSE_OVER_GROUND, "Course over ground χ = ψ + atan2(v, u), unwrapped like ψ")
        .output()
        .unit(units::RAD)
        .initially_depends_on(COURSE_KNOWNS),
    V::real("U0", U0, "Nominal speed U0: the self-propelled equilibrium built into the model (no engine input)")
        .parameter()
        .unit(units::M_PER_S)
        .start(P.u0)
        .min(0.0),
    V::real("heading_start", HEADING_START, "Initial heading ψ(0)").parameter().unit(units::RAD).start(0.0),
    V::real("yaw_rate_start", YAW_RATE_START, "Initial yaw rate r(0)").parameter().unit(units::RAD_PER_S).start(0.0),
    V::real("rudder_angle_start", RUDDER_ANGLE_START, "Initial rudder angle δ(0), helm sign, within ±rudder_limit")
        .parameter()
        .unit(units::RAD)
        .start(0.0),
    V::real("surge_speed_perturbation_start", SURGE_PERTURBATION_START, "Initial Δu(0) = u(0) − U0 (0: sailing at U0)")
        .parameter()
        .unit(units::M_PER_S)
        .start(0.0),
    V::real("sway_speed_start", SWAY_SPEED_START, "Initial sway speed v(0)")
        .parameter()
        .unit(units::M_PER_S)
        .start(0.0),
    V::real("north_start", NORTH_START, "Initial North position x(0)").parameter().unit(units::M).start(0.0),
    V::real("east_start", EAST_START, "Initial East position y(0)").parameter().unit(units::M).start(0.0),
    V::real("rudder_limit", RUDDER_LIMIT, "Rudder angle limit δ_max of the steering gear (40° in the source)")
        .parameter()
        .unit(units::RAD)
        .start(P.rudder_limit)
        .range(0.0, std::f64::consts::FRAC_PI_2),
    V::real(
        "rudder_rate_limit",
        RUDDER_RATE_LIMIT,
        "Rudder rate limit δ'_max of the steering gear (5 °/s in the source)",
    )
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
    V::real("yaw_accel", YAW_ACCEL, "Yaw acceleration r' at the current state and input").unit(units::RAD_PER_S2),
];

/// The start values of the state, kept apart from it so that a reset state
/// and `exit_initialization` rebuild the ship from them.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Starts {
    heading: f64,
    yaw_rate: f64,
    rudder_angle: f64,
    surge_perturbation: f64,
    sway_speed: f64,
    north: f64,
    east: f64,
}

impl Starts {
    /// The state vector [Δu, v, r, x, y, ψ, δ_h] (hydrodynamic rudder sign).
    fn state(&self) -> [f64; 7] {
        let mut x = [0.0; 7];
        x[SURGE_PERTURBATION] = self.surge_perturbation;
        x[SWAY] = self.sway_speed;
        x[YAW_RATE] = self.yaw_rate;
        x[NORTH] = self.north;
        x[EAST] = self.east;
        x[HEADING] = self.heading;
        x[RUDDER_HYDRO] = -self.rudder_angle;
        x
    }
}

/// MarinerShip as an FMU: the vessel plus its held input and start values.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MarinerShipFmu {
    ship: MarinerShip,
    starts: Starts,
    rudder_command: f64,
}

impl Model for MarinerShipFmu {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "MarinerShip",
        description: "Mariner-class cargo vessel: 3-DOF nonlinear manoeuvring model with rudder servo (MSS mariner.m)",
        version: crate::VERSION,
        author: crate::AUTHOR,
        variables: &VARIABLES,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 300.0, step_size: 0.05 },
        documentation: include_str!("../doc/MarinerShip.html"),
    };

    fn instantiate() -> Self {
        let starts = Starts {
            heading: 0.0,
            yaw_rate: 0.0,
            rudder_angle: 0.0,
            surge_perturbation: 0.0,
            sway_speed: 0.0,
            north: 0.0,
            east: 0.0,
        };
        MarinerShipFmu { ship: MarinerShip::new(P, starts.state()), starts, rudder_command: 0.0 }
    }

    fn check_real(&self, vr: u32, v: f64) -> Result<(), String> {
        match vr {
            U0 | INTERNAL_STEP | RUDDER_LIMIT | RUDDER_RATE_LIMIT if v <= 0.0 => Err("must be > 0".into()),
            _ => Ok(()),
        }
    }

    fn set_real(&mut self, vr: u32, v: f64) {
        let p = &mut self.ship.params;
        let s = &mut self.starts;
        match vr {
            RUDDER_COMMAND => self.rudder_command = v,
            U0 => p.u0 = v,
            RUDDER_LIMIT => p.rudder_limit = v,
            RUDDER_RATE_LIMIT => p.rudder_rate_limit = v,
            INTERNAL_STEP => p.internal_step = v,
            HEADING_START => s.heading = v,
            YAW_RATE_START => s.yaw_rate = v,
            RUDDER_ANGLE_START => s.rudder_angle = v,
            SURGE_PERTURBATION_START => s.surge_perturbation = v,
            SWAY_SPEED_START => s.sway_speed = v,
            NORTH_START => s.north = v,
            EAST_START => s.east = v,
            _ => return,
        }
        // Start values also set the state, so that outputs read during
        // initialization mode are consistent with them.
        if (HEADING_START..=EAST_START).contains(&vr) {
            self.ship.state = self.starts.state();
        }
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        let p = &self.ship.params;
        let s = &self.starts;
        match vr {
            RUDDER_COMMAND => self.rudder_command,
            HEADING_OUT => self.ship.heading(),
            YAW_RATE_OUT => self.ship.yaw_rate(),
            RUDDER_ANGLE => self.ship.rudder_angle(),
            YAW_ACCEL => self.ship.derivatives(self.rudder_command).0[YAW_RATE],
            NORTH_OUT => self.ship.north(),
            EAST_OUT => self.ship.east(),
            SURGE_SPEED => self.ship.surge_speed(),
            SWAY_SPEED => self.ship.sway_speed(),
            SPEED => self.ship.speed(),
            COURSE_OVER_GROUND => self.ship.course_over_ground(),
            U0 => p.u0,
            RUDDER_LIMIT => p.rudder_limit,
            RUDDER_RATE_LIMIT => p.rudder_rate_limit,
            INTERNAL_STEP => p.internal_step,
            HEADING_START => s.heading,
            YAW_RATE_START => s.yaw_rate,
            RUDDER_ANGLE_START => s.rudder_angle,
            SURGE_PERTURBATION_START => s.surge_perturbation,
            SWAY_SPEED_START => s.sway_speed,
            NORTH_START => s.north,
            EAST_START => s.east,
            _ => f64::NAN,
        }
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), String> {
        let ship = MarinerShip::new(self.ship.params.clone(), self.starts.state());
        ship.params.validate()?;
        if ship.rudder_angle().abs() > ship.params.rudder_limit {
            return Err(format!(
                "rudder_angle_start = {} lies outside rudder_limit = {}",
                self.starts.rudder_angle, ship.params.rudder_limit
            ));
        }
        if ship.surge_speed() <= 0.0 {
            return Err(format!(
                "U0 + surge_speed_perturbation_start = {} must be > 0 (the model needs headway)",
                ship.surge_speed()
            ));
        }
        ship.validate_state()?;
        self.ship = ship;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        self.ship.check_step(h)
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        self.ship.step(h, self.rudder_command)
    }

    fn validate_state(&self) -> Result<(), String> {
        self.ship.validate_state()?;
        let s = &self.starts;
        for (name, v) in [
            ("heading_start", s.heading),
            ("yaw_rate_start", s.yaw_rate),
            ("rudder_angle_start", s.rudder_angle),
            ("surge_speed_perturbation_start", s.surge_perturbation),
            ("sway_speed_start", s.sway_speed),
            ("north_start", s.north),
            ("east_start", s.east),
            ("rudder_command", self.rudder_command),
        ] {
            if !v.is_finite() {
                return Err(format!("{name} = {v} is not finite"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_are_in_helm_sign_and_start_values_set_the_state() {
        let mut m = MarinerShipFmu::instantiate();
        m.set_real(HEADING_START, 0.5);
        m.set_real(RUDDER_ANGLE_START, 10.0 * DEG);
        m.set_real(SWAY_SPEED_START, 0.2);
        assert_eq!(m.get_real(HEADING_OUT), 0.5);
        assert_eq!(m.get_real(RUDDER_ANGLE), 10.0 * DEG);
        assert!((m.get_real(COURSE_OVER_GROUND) - (0.5 + (0.2f64).atan2(7.7175))).abs() < 1e-15);
        m.exit_initialization(0.0).unwrap();
        m.set_real(RUDDER_COMMAND, 10.0 * DEG);
        for k in 0..200 {
            m.do_step(k as f64 * 0.1, 0.1).unwrap();
        }
        assert!(m.get_real(YAW_RATE_OUT) > 0.0, "positive helm turns to starboard");
        assert!((m.get_real(RUDDER_ANGLE) - 10.0 * DEG).abs() < 1e-6);
        assert!(m.get_real(SPEED) < 7.7175 && m.get_real(SURGE_SPEED) < 7.7175);
    }

    #[test]
    fn initialization_refuses_a_rudder_beyond_the_limit_and_no_headway() {
        let mut m = MarinerShipFmu::instantiate();
        m.set_real(RUDDER_ANGLE_START, 45.0 * DEG);
        assert!(m.exit_initialization(0.0).unwrap_err().contains("rudder_limit"));
        let mut m = MarinerShipFmu::instantiate();
        m.set_real(SURGE_PERTURBATION_START, -8.0);
        assert!(m.exit_initialization(0.0).unwrap_err().contains("headway"));
    }
}
