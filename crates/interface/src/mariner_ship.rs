//! `MarinerShip`: the Mariner-class cargo vessel of `mariner.md` (3-DOF
//! nonlinear manoeuvring model with its steering gear), a higher-fidelity test
//! plant for the course controller. Names follow NomotoShip where the meaning
//! is the same; the rudder input and output are in the helm sign.

use fmi2::{DefaultExperiment, Model, ModelInfo, units};
use models::mariner::{EAST, HEADING, NORTH, RUDDER_HYDRO, SURGE_PERTURBATION, SWAY, YAW_RATE};
use models::units::DEG_TO_RAD;
use models::{MarinerParams, MarinerShip, WaveParams, Waves};
use serde::{Deserialize, Serialize};

/// The source's values (`mariner.md` §1): U0 = 7.7175 m/s, 40°, 5 °/s, RK4 at 0.05 s.
const P: MarinerParams = MarinerParams {
    u0: 7.7175,
    rudder_limit: 40.0 * DEG_TO_RAD,
    rudder_rate_limit: 5.0 * DEG_TO_RAD,
    internal_step: 0.05,
};

/// What the speed outputs depend on at initialization.
const SPEED_KNOWNS: &[u32] = &[U0, SURGE_PERTURBATION_START, SWAY_SPEED_START];
const COURSE_KNOWNS: &[u32] = &[U0, SURGE_PERTURBATION_START, SWAY_SPEED_START, HEADING_START];
/// Waves off, typical values ready to switch on (as NomotoShip's).
const W: WaveParams = WaveParams::OFF;
/// What the measured heading and yaw rate depend on at initialization.
const HEADING_KNOWNS: &[u32] =
    &[HEADING_START, WAVE_ENABLED, WAVE_PEAK_FREQUENCY, WAVE_DAMPING, WAVE_INTENSITY, WAVE_SEED, HEADING_NOISE];
const YAW_RATE_KNOWNS: &[u32] =
    &[YAW_RATE_START, WAVE_ENABLED, WAVE_PEAK_FREQUENCY, WAVE_DAMPING, WAVE_INTENSITY, WAVE_SEED];

fmi2::fmu_variables! {
    static VARIABLES for MarinerShipFmu, |m, v|,
        // Parameters are fixed, so this runs before initialization only: the
        // seaway's start state follows its parameters (see NomotoShip).
        on_parameter_set(m.waves = Waves::new(m.waves.params.clone(), 0.0));
    TIME = 0: time;
    RUDDER_COMMAND = 1: real("rudder_command", "Commanded rudder angle δ_c, helm sign: > 0 turns to starboard (held over a step; clamped to ±rudder_limit)")
        .input().unit(units::RAD).start(0.0)
        => field(m.rudder_command);
    HEADING_OUT = 3: real("heading", "Measured heading: ψ clockwise from North, unwrapped, plus the wave yaw ψ_w and sensor noise when enabled")
        .output().unit(units::RAD).initially_depends_on(HEADING_KNOWNS)
        => get(m.waves.measured_heading(m.ship.heading()));
    YAW_RATE_OUT = 4: real("yaw_rate", "Measured yaw rate: r = ψ' (> 0: bow swings to starboard), plus ψ̇_w when the waves are on")
        .output().unit(units::RAD_PER_S).initially_depends_on(YAW_RATE_KNOWNS)
        => get(m.waves.measured_yaw_rate(m.ship.yaw_rate()));
    RUDDER_ANGLE = 5: real("rudder_angle", "Actual rudder angle δ, helm sign (the same sign as rudder_command)")
        .output().unit(units::RAD).initially_depends_on(&[RUDDER_ANGLE_START])
        => get(m.ship.rudder_angle());
    NORTH_OUT = 7: real("north", "North position x of the body origin (3.7 m ahead of the CG)").output().unit(units::M)
        .initially_depends_on(&[NORTH_START])
        => get(m.ship.north());
    EAST_OUT = 8: real("east", "East position y of the body origin").output().unit(units::M)
        .initially_depends_on(&[EAST_START])
        => get(m.ship.east());
    SURGE_SPEED = 9: real("surge_speed", "Total surge speed u = U0 + Δu").output().unit(units::M_PER_S)
        .initially_depends_on(&[U0, SURGE_PERTURBATION_START])
        => get(m.ship.surge_speed());
    SWAY_SPEED = 10: real("sway_speed", "Sway speed v (> 0: to starboard)").output().unit(units::M_PER_S)
        .initially_depends_on(&[SWAY_SPEED_START])
        => get(m.ship.sway_speed());
    SPEED = 11: real("speed", "Total speed U = √(u² + v²)").output().unit(units::M_PER_S)
        .initially_depends_on(SPEED_KNOWNS)
        => get(m.ship.speed());
    COURSE_OVER_GROUND = 12: real("course_over_ground", "Course over ground χ = ψ + atan2(v, u), unwrapped like ψ")
        .output().unit(units::RAD).initially_depends_on(COURSE_KNOWNS)
        => get(m.ship.course_over_ground());
    U0 = 20: real("U0", "Nominal speed U0: the self-propelled equilibrium built into the model (no engine input)")
        .parameter().unit(units::M_PER_S).start(P.u0).positive()
        => field(m.ship.params.u0);
    // Start values also set the state, so that outputs read during
    // initialization mode are consistent with them.
    HEADING_START = 21: real("heading_start", "Initial heading ψ(0)").parameter().unit(units::RAD).start(0.0)
        => get(m.starts.heading), set(m.restart(|s| s.heading = v));
    YAW_RATE_START = 22: real("yaw_rate_start", "Initial yaw rate r(0)").parameter().unit(units::RAD_PER_S).start(0.0)
        => get(m.starts.yaw_rate), set(m.restart(|s| s.yaw_rate = v));
    RUDDER_ANGLE_START = 23: real("rudder_angle_start", "Initial rudder angle δ(0), helm sign, within ±rudder_limit")
        .parameter().unit(units::RAD).start(0.0)
        => get(m.starts.rudder_angle), set(m.restart(|s| s.rudder_angle = v));
    SURGE_PERTURBATION_START = 24: real("surge_speed_perturbation_start", "Initial Δu(0) = u(0) − U0 (0: sailing at U0)")
        .parameter().unit(units::M_PER_S).start(0.0)
        => get(m.starts.surge_perturbation), set(m.restart(|s| s.surge_perturbation = v));
    SWAY_SPEED_START = 25: real("sway_speed_start", "Initial sway speed v(0)").parameter().unit(units::M_PER_S).start(0.0)
        => get(m.starts.sway_speed), set(m.restart(|s| s.sway_speed = v));
    NORTH_START = 26: real("north_start", "Initial North position x(0)").parameter().unit(units::M).start(0.0)
        => get(m.starts.north), set(m.restart(|s| s.north = v));
    EAST_START = 27: real("east_start", "Initial East position y(0)").parameter().unit(units::M).start(0.0)
        => get(m.starts.east), set(m.restart(|s| s.east = v));
    RUDDER_LIMIT = 28: real("rudder_limit", "Rudder angle limit δ_max of the steering gear (40° in the source)")
        .parameter().unit(units::RAD).start(P.rudder_limit).range(0.0, std::f64::consts::FRAC_PI_2).positive()
        => field(m.ship.params.rudder_limit);
    RUDDER_RATE_LIMIT = 29: real("rudder_rate_limit", "Rudder rate limit δ'_max of the steering gear (5 °/s in the source)")
        .parameter().unit(units::RAD_PER_S).start(P.rudder_rate_limit).positive()
        => field(m.ship.params.rudder_rate_limit);
    INTERNAL_STEP = 30: real("internal_step", "Largest internal RK4 step; any communication step is cut into equal sub-steps")
        .parameter().unit(units::S).start(P.internal_step).range(0.0, 1.0).positive()
        => field(m.ship.params.internal_step);
    WAVE_ENABLED = 40: boolean("wave_enabled", "Add the first-order wave yaw ψ_w (K_w·s/(s² + 2λω₀s + ω₀²) on white noise) to heading and yaw_rate")
        .parameter().bool_start(W.enabled)
        => field(m.waves.params.enabled);
    WAVE_PEAK_FREQUENCY = 41: real("wave_peak_frequency", "Peak frequency ω₀ of the wave spectrum, > 0")
        .parameter().unit(units::PER_S).start(W.peak_frequency).positive()
        => field(m.waves.params.peak_frequency);
    WAVE_DAMPING = 42: real("wave_damping", "Relative damping λ of the wave-response filter, > 0")
        .parameter().start(W.damping).positive()
        => field(m.waves.params.damping);
    WAVE_INTENSITY = 43: real("wave_intensity", "White-noise intensity K_w·σ in rad·s^-1/2 (ψ_w RMS = K_w·σ/√(4λω₀)), ≥ 0")
        .parameter().start(W.intensity).min(0.0)
        => field(m.waves.params.intensity);
    WAVE_SEED = 44: integer("wave_seed", "Seed of the wave and sensor noise (same seed, same sea)")
        .parameter().int_start(W.seed, 0, i32::MAX)
        => field(m.waves.params.seed);
    HEADING_NOISE = 45: real("heading_noise", "Standard deviation σ_v of the heading sensor's noise (0: none), ≥ 0")
        .parameter().unit(units::RAD).start(W.heading_noise).min(0.0)
        => field(m.waves.params.heading_noise);
    HEADING_LOW_FREQUENCY = 46: real("heading_low_frequency", "Low-frequency heading ψ of the manoeuvring model (without waves and noise)")
        .output().unit(units::RAD).initially_depends_on(&[HEADING_START])
        => get(m.ship.heading());
    WAVE_HEADING = 47: real("wave_heading", "Wave-frequency yaw ψ_w now (0 when the waves are off)").unit(units::RAD)
        => get(m.waves.wave_heading());
    YAW_ACCEL = 6: real("yaw_accel", "Yaw acceleration r' at the current state and input").unit(units::RAD_PER_S2)
        => get(m.ship.derivatives(m.rudder_command).0[YAW_RATE]);
}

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

impl MarinerShipFmu {
    /// Changes a start value and the state with it.
    fn restart(&mut self, change: impl FnOnce(&mut Starts)) {
        change(&mut self.starts);
        self.ship.state = self.starts.state();
    }
}

/// MarinerShip as an FMU: the vessel plus its held input and start values.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MarinerShipFmu {
    ship: MarinerShip,
    starts: Starts,
    rudder_command: f64,
    waves: Waves,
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
        MarinerShipFmu {
            ship: MarinerShip::new(P, starts.state()),
            starts,
            rudder_command: 0.0,
            waves: Waves::new(W, 0.0),
        }
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        let ship = MarinerShip::new(self.ship.params.clone(), self.starts.state());
        ship.params.validate()?;
        let name = |vr| Self::INFO.name_of(vr);
        if ship.rudder_angle().abs() > ship.params.rudder_limit {
            return Err(format!(
                "{} = {} lies outside {} = {}",
                name(RUDDER_ANGLE_START),
                self.starts.rudder_angle,
                name(RUDDER_LIMIT),
                ship.params.rudder_limit
            ));
        }
        if ship.surge_speed() <= 0.0 {
            return Err(format!(
                "{} + {} = {} must be > 0 (the model needs headway)",
                name(U0),
                name(SURGE_PERTURBATION_START),
                ship.surge_speed()
            ));
        }
        ship.validate_state()?;
        self.waves.params.validate()?;
        self.waves = Waves::new(self.waves.params.clone(), start_time);
        self.ship = ship;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        self.ship.check_step(h)
    }

    // Inlined into the layer's step: one call frame less on every step.
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        // The seaway is taken only once the ship accepted the step: a
        // refused step changes nothing.
        let (ship, u) = (&mut self.ship, self.rudder_command);
        self.waves.advance_with(t + h, || ship.step(h, u))?;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        // The layer checks the parameters and inputs of a restored state as
        // their setters do; what is left is the ship's and the seaway's state.
        self.ship.validate_state()?;
        self.waves.validate_state()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2::Variables;

    #[test]
    fn outputs_are_in_helm_sign_and_start_values_set_the_state() {
        let mut m = MarinerShipFmu::instantiate();
        m.set_real(HEADING_START, 0.5);
        m.set_real(RUDDER_ANGLE_START, 10.0 * DEG_TO_RAD);
        m.set_real(SWAY_SPEED_START, 0.2);
        assert_eq!(m.get_real(HEADING_OUT), 0.5);
        assert_eq!(m.get_real(RUDDER_ANGLE), 10.0 * DEG_TO_RAD);
        assert!((m.get_real(COURSE_OVER_GROUND) - (0.5 + (0.2f64).atan2(7.7175))).abs() < 1e-15);
        m.exit_initialization(0.0).unwrap();
        m.set_real(RUDDER_COMMAND, 10.0 * DEG_TO_RAD);
        for k in 0..200 {
            m.do_step(k as f64 * 0.1, 0.1).unwrap();
        }
        assert!(m.get_real(YAW_RATE_OUT) > 0.0, "positive helm turns to starboard");
        assert!((m.get_real(RUDDER_ANGLE) - 10.0 * DEG_TO_RAD).abs() < 1e-6);
        assert!(m.get_real(SPEED) < 7.7175 && m.get_real(SURGE_SPEED) < 7.7175);
    }

    #[test]
    fn initialization_refuses_a_rudder_beyond_the_limit_and_no_headway() {
        let mut m = MarinerShipFmu::instantiate();
        m.set_real(RUDDER_ANGLE_START, 45.0 * DEG_TO_RAD);
        assert!(m.exit_initialization(0.0).unwrap_err().contains("rudder_limit"));
        let mut m = MarinerShipFmu::instantiate();
        m.set_real(SURGE_PERTURBATION_START, -8.0);
        assert!(m.exit_initialization(0.0).unwrap_err().contains("headway"));
    }
}
