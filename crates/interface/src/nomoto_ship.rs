//! `NomotoShip`: the plant of SPEC §1 (Nomoto model, rudder servo, modelling
//! error, disturbance, optional steering-gear limits).

use crate::nonzero;
use fmi2::{DefaultExperiment, Model, ModelInfo, units};
use models::units::DEG_TO_RAD;
use models::{NomotoParams, NomotoShip, WaveParams, Waves};
use serde::{Deserialize, Serialize};

/// The paper scenario's start values, so a master with no settings reproduces it.
const P: NomotoParams = NomotoParams::PAPER;
const HEADING_START_VALUE: f64 = 10.0 * DEG_TO_RAD;
/// Waves off, typical values ready to switch on.
const W: WaveParams = WaveParams::OFF;
/// What the measured heading depends on at initialization.
const HEADING_KNOWNS: &[u32] =
    &[HEADING_START, WAVE_ENABLED, WAVE_PEAK_FREQUENCY, WAVE_DAMPING, WAVE_INTENSITY, WAVE_SEED, HEADING_NOISE];
const YAW_RATE_KNOWNS: &[u32] =
    &[YAW_RATE_START, WAVE_ENABLED, WAVE_PEAK_FREQUENCY, WAVE_DAMPING, WAVE_INTENSITY, WAVE_SEED];

fmi2::fmu_variables! {
    static VARIABLES for NomotoShipFmu, |m, v|,
        // Parameters are fixed, so this runs before initialization only: the
        // seaway's start state follows its parameters, so that the measured
        // outputs read in initialization mode are the ones after it.
        on_parameter_set(m.waves = Waves::new(m.waves.params.clone(), m.time));
    TIME = 0: time;
    RUDDER_COMMAND = 1: real("rudder_command", "Commanded rudder angle δ_c (held over a step)")
        .input().unit(units::RAD).start(0.0)
        => field(m.rudder_command);
    YAW_DISTURBANCE = 2: real("yaw_disturbance", "External yaw disturbance w, added to the built-in pulse")
        .input().unit(units::RAD_PER_S).start(0.0)
        => field(m.yaw_disturbance);
    HEADING = 3: real("heading", "Measured heading: ψ, plus the wave yaw ψ_w and sensor noise when enabled")
        .output().unit(units::RAD).initially_depends_on(HEADING_KNOWNS)
        => get(m.waves.measured_heading(m.ship.heading));
    YAW_RATE = 4: real("yaw_rate", "Measured yaw rate: r = ψ', plus the wave yaw rate ψ̇_w when enabled")
        .output().unit(units::RAD_PER_S).initially_depends_on(YAW_RATE_KNOWNS)
        => get(m.waves.measured_yaw_rate(m.ship.yaw_rate));
    RUDDER_ANGLE = 5: real("rudder_angle", "Rudder angle δ").output().unit(units::RAD)
        .initially_depends_on(&[RUDDER_ANGLE_START])
        => get(m.ship.rudder_angle);
    K = 10: real("K", "Rudder gain K of the Nomoto model").parameter().unit(units::PER_S).start(P.k)
        => field(m.ship.params.k), check(nonzero(v));
    T = 11: real("T", "Time constant T of the Nomoto model").parameter().unit(units::S).start(P.t).positive()
        => field(m.ship.params.t);
    ALPHA = 12: real("alpha", "Coefficient α of the cubic yaw-rate term").parameter().unit(units::S2_PER_RAD2)
        .start(P.alpha)
        => field(m.ship.params.alpha);
    T_E = 13: real("T_E", "Rudder servo time constant T_E").parameter().unit(units::S).start(P.t_e).positive()
        => field(m.ship.params.t_e);
    // Start values also set the state, so that outputs read during
    // initialization mode are consistent with them.
    HEADING_START = 14: real("heading_start", "Initial heading ψ(0)").parameter().unit(units::RAD)
        .start(HEADING_START_VALUE)
        => get(m.heading_start), set((m.heading_start, m.ship.heading) = (v, v));
    YAW_RATE_START = 15: real("yaw_rate_start", "Initial yaw rate r(0)").parameter().unit(units::RAD_PER_S)
        .start(0.0)
        => get(m.yaw_rate_start), set((m.yaw_rate_start, m.ship.yaw_rate) = (v, v));
    RUDDER_ANGLE_START = 16: real("rudder_angle_start", "Initial rudder angle δ(0)").parameter().unit(units::RAD)
        .start(0.0)
        => get(m.rudder_angle_start), set((m.rudder_angle_start, m.ship.rudder_angle) = (v, v));
    C_PSI = 17: real("modeling_error_heading", "Modelling error coefficient c_ψ of Δ = c_ψ·ψ + c_r·r + c_r3·r³")
        .parameter().unit(units::PER_S).start(P.c_psi)
        => field(m.ship.params.c_psi);
    C_R = 18: real("modeling_error_yaw_rate", "Modelling error coefficient c_r (−2: open-loop unstable ship)")
        .parameter().start(P.c_r)
        => field(m.ship.params.c_r);
    C_R3 = 19: real("modeling_error_yaw_rate3", "Modelling error coefficient c_r3")
        .parameter().unit(units::S2_PER_RAD2).start(P.c_r3)
        => field(m.ship.params.c_r3);
    DIST_AMPLITUDE = 20: real("disturbance_amplitude", "Amplitude of the built-in rectangular disturbance pulse")
        .parameter().unit(units::RAD_PER_S).start(P.disturbance_amplitude)
        => field(m.ship.params.disturbance_amplitude);
    DIST_START = 21: real("disturbance_start", "Time the pulse switches on (inclusive)")
        .parameter().unit(units::S).start(P.disturbance_start)
        => field(m.ship.params.disturbance_start);
    DIST_END = 22: real("disturbance_end", "Time the pulse switches off (exclusive)")
        .parameter().unit(units::S).start(P.disturbance_end)
        => field(m.ship.params.disturbance_end);
    RUDDER_LIMIT = 23: real("rudder_limit", "Rudder angle limit δ_max (when enabled)")
        .parameter().unit(units::RAD).start(P.rudder_limit).positive()
        => field(m.ship.params.rudder_limit);
    RUDDER_RATE_LIMIT = 24: real("rudder_rate_limit", "Rudder rate limit δ'_max (when enabled)")
        .parameter().unit(units::RAD_PER_S).start(P.rudder_rate_limit).positive()
        => field(m.ship.params.rudder_rate_limit);
    INTERNAL_STEP = 25: real("internal_step", "Largest internal RK4 step; any communication step is cut into equal sub-steps")
        .parameter().unit(units::S).start(P.internal_step).range(0.0, 1.0).positive()
        => field(m.ship.params.internal_step);
    RUDDER_LIMIT_ENABLED = 26: boolean("rudder_limit_enabled", "Limit the rudder angle to ±rudder_limit")
        .parameter().bool_start(P.rudder_limit_enabled)
        => field(m.ship.params.rudder_limit_enabled);
    RUDDER_RATE_LIMIT_ENABLED = 27: boolean("rudder_rate_limit_enabled", "Limit the rudder rate to ±rudder_rate_limit")
        .parameter().bool_start(P.rudder_rate_limit_enabled)
        => field(m.ship.params.rudder_rate_limit_enabled);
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
        => get(m.ship.heading);
    WAVE_HEADING = 47: real("wave_heading", "Wave-frequency yaw ψ_w now (0 when the waves are off)").unit(units::RAD)
        => get(m.waves.wave_heading());
    YAW_ACCEL = 6: real("yaw_accel", "Yaw acceleration r' at the current time and inputs").unit(units::RAD_PER_S2)
        => get(m.ship.derivatives(m.time, m.ship.state(), m.rudder_command, m.yaw_disturbance)[1]);
    TOTAL_DISTURBANCE = 7: real("total_disturbance", "Disturbance w acting now: input plus pulse")
        .unit(units::RAD_PER_S)
        => get(m.yaw_disturbance + m.ship.params.pulse(m.time));
}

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
    waves: Waves,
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
            waves: Waves::new(W, 0.0),
        }
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        self.ship.params.validate()?;
        let ship =
            NomotoShip::new(self.ship.params.clone(), self.heading_start, self.yaw_rate_start, self.rudder_angle_start);
        let p = &ship.params;
        if p.rudder_limit_enabled && ship.rudder_angle.abs() > p.rudder_limit {
            let name = |vr| Self::INFO.name_of(vr);
            return Err(format!(
                "{} = {} lies outside the enabled {} = {}",
                name(RUDDER_ANGLE_START),
                ship.rudder_angle,
                name(RUDDER_LIMIT),
                p.rudder_limit
            ));
        }
        ship.validate_state()?;
        self.waves.params.validate()?;
        self.waves = Waves::new(self.waves.params.clone(), start_time);
        self.ship = ship;
        self.time = start_time;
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
        let (ship, u, w) = (&mut self.ship, self.rudder_command, self.yaw_disturbance);
        self.waves.advance_with(t + h, || ship.step(t, h, u, w))?;
        self.time = t + h;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        // The layer checks the parameters and inputs of a restored state as
        // their setters do; what is left is the state and the clock.
        self.ship.validate_state()?;
        self.waves.validate_state()?;
        if !self.time.is_finite() {
            return Err(format!("time = {} is not finite", self.time));
        }
        Ok(())
    }
}
