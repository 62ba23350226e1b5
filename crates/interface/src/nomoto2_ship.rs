//! `Nomoto2Ship`: Nomoto's second-order ship with a first-order rudder servo
//! (SPEC §9), made an FMU by following docs/new-fmu.md.

use fmi2::{DefaultExperiment, Model, ModelInfo, units};
use models::{Nomoto2Params, Nomoto2Ship};
use serde::{Deserialize, Serialize};

const P: Nomoto2Params = Nomoto2Params::CARGO_SHIP;

/// The FMU's data: the ship, its held input and its start heading.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Nomoto2ShipFmu {
    ship: Nomoto2Ship,
    heading_start: f64,
    rudder_command: f64,
}

fmi2::fmu_variables! {
    static VARIABLES for Nomoto2ShipFmu, |m, v|;
    TIME = 0: time;
    RUDDER_COMMAND = 1: real("rudder_command", "Commanded rudder angle δ_c (held over a step)")
        .input().unit(units::RAD).start(0.0) => field(m.rudder_command);
    HEADING = 2: real("heading", "Heading ψ").output().unit(units::RAD).initially_depends_on(&[HEADING_START])
        => get(m.ship.state[0]);
    YAW_RATE = 3: real("yaw_rate", "Yaw rate r = ψ'").output().unit(units::RAD_PER_S).initially_depends_on(&[])
        => get(m.ship.state[1]);
    RUDDER_ANGLE = 4: real("rudder_angle", "Rudder angle δ").output().unit(units::RAD).initially_depends_on(&[])
        => get(m.ship.state[3]);
    K = 10: real("K", "Rudder gain K").parameter().unit(units::PER_S).start(P.k) => field(m.ship.params.k);
    T1 = 11: real("T1", "Time constant T1, > 0").parameter().unit(units::S).start(P.t1).positive()
        => field(m.ship.params.t1);
    T2 = 12: real("T2", "Time constant T2, > 0").parameter().unit(units::S).start(P.t2).positive()
        => field(m.ship.params.t2);
    T3 = 13: real("T3", "Zero time constant T3, ≥ 0").parameter().unit(units::S).start(P.t3).min(0.0)
        => field(m.ship.params.t3);
    T_E = 14: real("T_E", "Rudder servo time constant T_E, > 0").parameter().unit(units::S).start(P.t_e).positive()
        => field(m.ship.params.t_e);
    HEADING_START = 15: real("heading_start", "Initial heading ψ(0)").parameter().unit(units::RAD).start(0.0)
        => get(m.heading_start), set((m.heading_start, m.ship.state[0]) = (v, v));
    RUDDER_LIMIT_ENABLED = 16: boolean("rudder_limit_enabled", "Limit the rudder angle to ±rudder_limit")
        .parameter().bool_start(P.rudder_limit_enabled) => field(m.ship.params.rudder_limit_enabled);
    RUDDER_LIMIT = 17: real("rudder_limit", "Rudder angle limit δ_max (when enabled), > 0").parameter()
        .unit(units::RAD).start(P.rudder_limit).positive() => field(m.ship.params.rudder_limit);
    RUDDER_RATE_LIMIT_ENABLED = 18: boolean("rudder_rate_limit_enabled", "Limit the rudder rate to ±rudder_rate_limit")
        .parameter().bool_start(P.rudder_rate_limit_enabled) => field(m.ship.params.rudder_rate_limit_enabled);
    RUDDER_RATE_LIMIT = 19: real("rudder_rate_limit", "Rudder rate limit δ'_max (when enabled), > 0").parameter()
        .unit(units::RAD_PER_S).start(P.rudder_rate_limit).positive() => field(m.ship.params.rudder_rate_limit);
    INTERNAL_STEP = 20: real("internal_step", "Largest internal RK4 step").parameter().unit(units::S)
        .start(P.internal_step).range(0.0, 1.0).positive() => field(m.ship.params.internal_step);
}

impl Model for Nomoto2ShipFmu {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Nomoto2Ship",
        description: "Nomoto's second-order linear ship with a first-order rudder servo and optional steering-gear limits",
        version: crate::VERSION,
        author: crate::AUTHOR,
        variables: &VARIABLES,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 300.0, step_size: 0.01 },
        documentation: include_str!("../doc/Nomoto2Ship.html"),
    };

    fn instantiate() -> Self {
        Nomoto2ShipFmu { ship: Nomoto2Ship::new(P, 0.0), heading_start: 0.0, rudder_command: 0.0 }
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), String> {
        let ship = Nomoto2Ship::new(self.ship.params.clone(), self.heading_start);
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
        self.ship.validate_state()
    }
}
