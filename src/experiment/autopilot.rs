//! The heading-autopilot studies of issue 16 (IMO MSC.64(67) Annex 3):
//! rudder activity in a seaway with and without the CourseController's wave
//! filter, and course changes at a preset rate of turn or turning radius
//! (HeadingReference modes 4 and 5). In-process, through the models the FMUs
//! wrap, like the rest of `helmsman experiment`.

use models::units::DEG_TO_RAD;
use models::{
    ClosedLoopScenario, ControllerInputs, ControllerParams, CourseController, HeadingReference, InSeaway,
    MarinerParams, MarinerShip, NomotoShip, Plant, ReferenceMode, WaveFilterParams, WaveParams,
};
use serde::{Deserialize, Serialize};

use super::{GEAR_LIMIT, GEAR_RATE, Ship, controller};

/// One sample of an autopilot run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AutopilotSample {
    /// t (s).
    pub time: f64,
    /// Measured heading (rad): what the controller is given.
    pub measured_heading: f64,
    /// Low-frequency heading ψ (rad).
    pub heading: f64,
    /// True yaw rate r (rad/s).
    pub yaw_rate: f64,
    /// Rudder angle δ (rad).
    pub rudder_angle: f64,
    /// ψ_d (rad).
    pub heading_desired: f64,
    /// r_d (rad/s).
    pub yaw_rate_desired: f64,
    /// The ship's speed (m/s; NaN on the NomotoShip, which has none).
    pub speed: f64,
    /// The reference's preset rate of turn (rad/s).
    pub preset_rate: f64,
}

/// What the loop needs of a ship beyond [`Plant`]: the true low-frequency
/// heading and yaw rate, and its speed if it has one.
pub trait Vessel: Plant {
    /// Low-frequency heading ψ (rad).
    fn true_heading(&self) -> f64;
    /// True yaw rate r (rad/s).
    fn true_yaw_rate(&self) -> f64;
    /// Speed U (m/s), if the model has one.
    fn speed(&self) -> Option<f64>;
}

impl Vessel for NomotoShip {
    fn true_heading(&self) -> f64 {
        self.heading
    }
    fn true_yaw_rate(&self) -> f64 {
        self.yaw_rate
    }
    fn speed(&self) -> Option<f64> {
        None
    }
}

impl Vessel for MarinerShip {
    fn true_heading(&self) -> f64 {
        self.heading()
    }
    fn true_yaw_rate(&self) -> f64 {
        MarinerShip::yaw_rate(self)
    }
    fn speed(&self) -> Option<f64> {
        Some(MarinerShip::speed(self))
    }
}

impl<P: Vessel> Vessel for InSeaway<P> {
    fn true_heading(&self) -> f64 {
        self.ship.true_heading()
    }
    fn true_yaw_rate(&self) -> f64 {
        self.ship.true_yaw_rate()
    }
    fn speed(&self) -> Option<f64> {
        self.ship.speed()
    }
}

/// The closed loop of `models::simulate_plant` (Gauss–Seidel, SPEC §8), with
/// the ship's speed fed to the reference's `speed` input (mode 5), as the
/// example scenario connects MarinerShip.speed → HeadingReference.speed.
/// Returns every sample; fails naming the model and time.
pub fn run<P: Vessel>(ship: &mut P, s: &ClosedLoopScenario) -> Result<Vec<AutopilotSample>, String> {
    s.controller.validate().map_err(|e| format!("controller: {e}"))?;
    s.reference.validate().map_err(|e| format!("reference: {e}"))?;
    let n = s.steps()?;
    let h = s.step;
    let mut ctrl = CourseController::new(s.controller.clone());
    let mut reference = HeadingReference::new(s.reference.clone());
    let mut out = Vec::with_capacity(n as usize + 1);
    for k in 0..=n {
        let t = k as f64 * h;
        let (psi_d, r_d, a_d) = reference.outputs(t);
        let inputs = ControllerInputs {
            heading_desired: psi_d,
            yaw_rate_desired: r_d,
            yaw_accel_desired: a_d,
            heading: ship.heading(),
            yaw_rate: ship.yaw_rate(),
            rudder_angle: ship.rudder_angle(),
        };
        let command = ctrl.outputs(&inputs).rudder_command;
        let speed = ship.speed();
        reference.speed = speed.unwrap_or(0.0);
        out.push(AutopilotSample {
            time: t,
            measured_heading: inputs.heading,
            heading: ship.true_heading(),
            yaw_rate: ship.true_yaw_rate(),
            rudder_angle: inputs.rudder_angle,
            heading_desired: psi_d,
            yaw_rate_desired: r_d,
            speed: speed.unwrap_or(f64::NAN),
            preset_rate: reference.params.preset_rate_of_turn(reference.speed),
        });
        if k == n {
            break;
        }
        ctrl.step(&inputs, h).map_err(|e| format!("controller at t={t}: {e}"))?;
        ship.advance(t, h, command).map_err(|e| format!("ship at t={t}: {e}"))?;
        reference.step(t, h, s.heading_setpoint).map_err(|e| format!("reference at t={t}: {e}"))?;
    }
    Ok(out)
}

/// The ship of the studies with the ±35°, 2.3 °/s gear, no disturbance pulse.
fn nomoto_ship(s: &ClosedLoopScenario) -> NomotoShip {
    let mut p = s.ship.clone();
    p.rudder_limit_enabled = true;
    p.rudder_rate_limit_enabled = true;
    (p.rudder_limit, p.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
    p.disturbance_amplitude = 0.0;
    NomotoShip::new(p, s.heading_start, 0.0, 0.0)
}

fn mariner_ship() -> MarinerShip {
    let p = MarinerParams { rudder_limit: GEAR_LIMIT, rudder_rate_limit: GEAR_RATE, ..Default::default() };
    MarinerShip::new(p, [0.0; 7])
}

/// Length and step of a run on each ship (as the course-change study).
fn timing(ship: Ship) -> (f64, f64) {
    match ship {
        Ship::Nomoto => (400.0, 0.01),
        Ship::Mariner => (800.0, 0.1),
    }
}

// ---------------------------------------------------------------- waves --

/// The seaway of the wave study: the ship FMUs' start values switched on
/// (ω₀ = 0.8 rad/s, λ = 0.1, K_w·σ = 0.01 rad·s^-1/2: ψ_w ≈ 1.0° RMS) and
/// a 0.1° RMS compass noise.
pub fn study_seaway(seed: i32) -> WaveParams {
    WaveParams { enabled: true, seed, heading_noise: 0.1 * DEG_TO_RAD, ..WaveParams::OFF }
}

/// Course change of the wave study (deg): a turn through the ship-limited
/// reference, then course keeping in the seaway.
pub const WAVE_COURSE_CHANGE_DEG: f64 = 20.0;

/// One run of the wave study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveRun {
    /// RMS of ψ_d − ψ with the low-frequency ψ (deg).
    pub lf_heading_rmse_deg: f64,
    /// RMS of the rudder rate dδ/dt (deg/s).
    pub rudder_rate_rms_deg_s: f64,
    /// Mean |δ| (deg).
    pub mean_abs_rudder_deg: f64,
    /// max |δ| (deg).
    pub max_abs_rudder_deg: f64,
    /// Whether the run finished (no model refused a step).
    pub finished: bool,
}

/// The wave study on one ship and law: the same seaway with and without the
/// wave filter, and the changes it makes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveRow {
    /// Ship.
    pub ship: Ship,
    /// Law 1–4.
    pub law: i32,
    /// Without the filter.
    pub without: WaveRun,
    /// With the filter (start values).
    pub with: WaveRun,
    /// 1 − with/without of the RMS rudder rate.
    pub rudder_rate_cut: f64,
    /// 1 − with/without of the mean |δ|.
    pub mean_rudder_cut: f64,
    /// with/without − 1 of the low-frequency heading RMSE.
    pub lf_error_change: f64,
}

/// The wave filter of the study on either ship: its start values (the gains
/// derived from the controller's nominal T), switched on.
pub fn wave_filter_for(_ship: Ship) -> WaveFilterParams {
    WaveFilterParams { enabled: true, ..WaveFilterParams::OFF }
}

/// The scenario of the wave study: a 20° turn through HeadingReference mode 3
/// (limits from the gear and the controller's nominal model), then course
/// keeping, in the seaway of [`study_seaway`].
pub fn wave_scenario(ship: Ship, law: i32, filter: bool) -> ClosedLoopScenario {
    let mut s = ClosedLoopScenario::paper();
    s.controller = controller(ship, law);
    s.controller.wave_filter = wave_filter_for(ship);
    s.controller.wave_filter.enabled = filter;
    s.heading_start = 0.0;
    s.heading_setpoint = WAVE_COURSE_CHANGE_DEG * DEG_TO_RAD;
    let r = &mut s.reference;
    r.mode = ReferenceMode::ShipLimited;
    (r.ship_k, r.ship_t, r.ship_alpha) = (s.controller.k, s.controller.t, s.controller.alpha);
    (r.rudder_limit, r.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
    (s.t_end, s.step) = timing(ship);
    s
}

fn wave_run_of(samples: &Result<Vec<AutopilotSample>, String>, h: f64) -> WaveRun {
    let Ok(x) = samples else {
        let inf = f64::INFINITY;
        return WaveRun {
            lf_heading_rmse_deg: inf,
            rudder_rate_rms_deg_s: inf,
            mean_abs_rudder_deg: inf,
            max_abs_rudder_deg: inf,
            finished: false,
        };
    };
    let n = x.len() as f64;
    let rmse = (x.iter().map(|s| (s.heading_desired - s.heading).powi(2)).sum::<f64>() / n).sqrt();
    let rates = x.windows(2).map(|w| ((w[1].rudder_angle - w[0].rudder_angle) / h).powi(2));
    let rate_rms = (rates.sum::<f64>() / (n - 1.0)).sqrt();
    let mean_abs = x.iter().map(|s| s.rudder_angle.abs()).sum::<f64>() / n;
    let max_abs = x.iter().map(|s| s.rudder_angle.abs()).fold(0.0, f64::max);
    WaveRun {
        lf_heading_rmse_deg: rmse / DEG_TO_RAD,
        rudder_rate_rms_deg_s: rate_rms / DEG_TO_RAD,
        mean_abs_rudder_deg: mean_abs / DEG_TO_RAD,
        max_abs_rudder_deg: max_abs / DEG_TO_RAD,
        finished: true,
    }
}

/// One run of the wave study and its samples. Each ship has the steering
/// gear of its FMU's start values: none on the NomotoShip (the paper's),
/// 40°, 5 °/s on the MarinerShip (the source's).
pub fn wave_run(ship: Ship, law: i32, filter: bool, seed: i32) -> (WaveRun, Vec<AutopilotSample>) {
    wave_run_with(wave_scenario(ship, law, filter), ship, seed)
}

/// [`wave_run`] of the scenario `s` (a [`wave_scenario`], its controller changed).
fn wave_run_with(s: ClosedLoopScenario, ship: Ship, seed: i32) -> (WaveRun, Vec<AutopilotSample>) {
    wave_run_geared(s, ship, seed, false)
}

/// [`wave_run_with`], the NomotoShip with the ±35°, 2.3 °/s gear if `gear`.
fn wave_run_geared(s: ClosedLoopScenario, ship: Ship, seed: i32, gear: bool) -> (WaveRun, Vec<AutopilotSample>) {
    let sea = study_seaway(seed);
    let res = match ship {
        Ship::Nomoto => {
            let mut p = models::NomotoParams { disturbance_amplitude: 0.0, ..s.ship.clone() };
            if gear {
                (p.rudder_limit_enabled, p.rudder_rate_limit_enabled) = (true, true);
                (p.rudder_limit, p.rudder_rate_limit) = (GEAR_LIMIT, GEAR_RATE);
            }
            run(&mut InSeaway::new(NomotoShip::new(p, s.heading_start, 0.0, 0.0), sea, 0.0), &s)
        }
        Ship::Mariner => run(&mut InSeaway::new(MarinerShip::new(MarinerParams::default(), [0.0; 7]), sea, 0.0), &s),
    };
    let summary = wave_run_of(&res, s.step);
    (summary, res.unwrap_or_default())
}

/// The wave study's row of one ship and law.
pub fn wave_row(ship: Ship, law: i32, seed: i32) -> (WaveRow, [Vec<AutopilotSample>; 2]) {
    let (without, a) = wave_run(ship, law, false, seed);
    let (with, b) = wave_run(ship, law, true, seed);
    let row = WaveRow {
        ship,
        law,
        rudder_rate_cut: 1.0 - with.rudder_rate_rms_deg_s / without.rudder_rate_rms_deg_s,
        mean_rudder_cut: 1.0 - with.mean_abs_rudder_deg / without.mean_abs_rudder_deg,
        lf_error_change: with.lf_heading_rmse_deg / without.lf_heading_rmse_deg - 1.0,
        without,
        with,
    };
    (row, [a, b])
}

/// Law 4 in the wave study with one thing changed, to show what breaks it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law4Variant {
    /// Its start values (the wave study's row).
    StartValues,
    /// `svm_enabled = false`.
    SvmOff,
    /// `filter_rudder_rate_limit` = 20 °/s: no rate budget of its own below the ship's.
    NoRateBudget,
    /// Both.
    SvmOffNoRateBudget,
    /// `law4_wave_eps1` = `law4_eps1` (3): the calm-water learning rate in the seaway too.
    CalmLearningRate,
}

impl Law4Variant {
    /// In table order.
    pub const ALL: [Law4Variant; 5] = [
        Law4Variant::StartValues,
        Law4Variant::SvmOff,
        Law4Variant::NoRateBudget,
        Law4Variant::SvmOffNoRateBudget,
        Law4Variant::CalmLearningRate,
    ];

    fn label(self) -> &'static str {
        match self {
            Law4Variant::StartValues => "start values",
            Law4Variant::SvmOff => "svm_enabled = false",
            Law4Variant::NoRateBudget => "filter_rudder_rate_limit = 20 °/s",
            Law4Variant::SvmOffNoRateBudget => "both",
            Law4Variant::CalmLearningRate => "law4_wave_eps1 = law4_eps1 = 3",
        }
    }

    fn apply(self, c: &mut ControllerParams) {
        if matches!(self, Law4Variant::SvmOff | Law4Variant::SvmOffNoRateBudget) {
            c.svm_enabled = false;
        }
        if matches!(self, Law4Variant::NoRateBudget | Law4Variant::SvmOffNoRateBudget) {
            c.filter_rudder_rate_limit = 20.0 * DEG_TO_RAD;
        }
        if self == Law4Variant::CalmLearningRate {
            c.law4_wave_eps1 = c.law4_eps1;
        }
    }
}

/// One row of the law-4 wave ablation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Law4WaveRow {
    /// Ship.
    pub ship: Ship,
    /// What is changed.
    pub variant: Law4Variant,
    /// Without the wave filter.
    pub without: WaveRun,
    /// With it.
    pub with: WaveRun,
}

/// Law 4 in the wave study on `ship` with `variant`, without and with the filter.
pub fn law4_wave_row(ship: Ship, variant: Law4Variant, seed: i32) -> Law4WaveRow {
    let run = |filter: bool| {
        let mut s = wave_scenario(ship, 4, filter);
        variant.apply(&mut s.controller);
        wave_run_with(s, ship, seed).0
    };
    Law4WaveRow { ship, variant, without: run(false), with: run(true) }
}

/// The wave study on the NomotoShip with the ±35°, 2.3 °/s gear law 4's
/// start values are made for (the wave study's NomotoShip has none).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GearWaveRow {
    /// Law.
    pub law: i32,
    /// svm_enabled.
    pub svm_enabled: bool,
    /// Without the wave filter.
    pub without: WaveRun,
    /// With it.
    pub with: WaveRun,
}

/// Contenders of the geared wave runs: laws 1–4 at start values, law 4 without its SVM.
pub const GEAR_WAVE_CONTENDERS: [(i32, bool); 5] = [(1, true), (2, true), (3, true), (4, true), (4, false)];

/// One contender of the geared wave runs.
pub fn gear_wave_row(law: i32, svm_enabled: bool, seed: i32) -> GearWaveRow {
    let run = |filter: bool| {
        let mut s = wave_scenario(Ship::Nomoto, law, filter);
        s.controller.svm_enabled = svm_enabled;
        wave_run_geared(s, Ship::Nomoto, seed, true).0
    };
    GearWaveRow { law, svm_enabled, without: run(false), with: run(true) }
}

// ---------------------------------------------------------------- turns --

/// Preset rate of turn of the mode-4 turns (deg/s): NomotoShip 1 °/s (the
/// upper setting of fast craft), MarinerShip 0.3 °/s (18 °/min).
pub fn preset_rate_deg_s(ship: Ship) -> f64 {
    match ship {
        Ship::Nomoto => 1.0,
        Ship::Mariner => 0.3,
    }
}

/// Preset turning radius of the Mariner's mode-5 turns (m): at 7.7 m/s a
/// rate of turn of 0.29 °/s.
pub const MARINER_TURN_RADIUS: f64 = 1500.0;

/// Yaw-acceleration limit of the turns (deg/s²): within what each ship's
/// steering gear can deliver.
fn turn_accel_deg_s2(ship: Ship) -> f64 {
    match ship {
        Ship::Nomoto => 0.2,
        Ship::Mariner => 0.03,
    }
}

/// One course change at a preset rate of turn or radius.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Turn {
    /// Ship.
    pub ship: Ship,
    /// HeadingReference mode, 4 or 5.
    pub mode: i32,
    /// Law.
    pub law: i32,
    /// Course change (deg), to starboard.
    pub angle_deg: f64,
    /// Mean preset rate of turn over the steady part (deg/s).
    pub preset_rate_deg_s: f64,
    /// Mean achieved rate of turn r over the steady part (deg/s); `None`: no steady part.
    pub achieved_rate_deg_s: Option<f64>,
    /// max |r − preset| / preset over the steady part; `None`: no steady part.
    pub worst_rate_error: Option<f64>,
    /// Mode 5: mean achieved radius U/r over the steady part (m).
    pub achieved_radius_m: Option<f64>,
    /// max (ψ − target) beyond the target (deg), ≥ 0.
    pub overshoot_deg: f64,
    /// Last time |ψ − target| > 1° (s).
    pub settle_time_s: f64,
}

/// Minimum length of a steady part (s): the second half of the time the
/// reference holds the preset rate, at least this long.
const MIN_STEADY: f64 = 10.0;

/// The scenario of a turn: mode 4 or 5 to `angle_deg`, law `law`.
pub fn turn_scenario(ship: Ship, mode: i32, law: i32, angle_deg: f64) -> ClosedLoopScenario {
    let mut s = ClosedLoopScenario::paper();
    s.controller = controller(ship, law);
    s.heading_start = 0.0;
    s.heading_setpoint = angle_deg * DEG_TO_RAD;
    let r = &mut s.reference;
    r.mode = ReferenceMode::from_i32(mode).expect("mode 4 or 5");
    r.rate_of_turn = preset_rate_deg_s(ship) * DEG_TO_RAD;
    r.turn_radius = MARINER_TURN_RADIUS;
    r.max_yaw_accel = turn_accel_deg_s2(ship) * DEG_TO_RAD;
    (s.t_end, s.step) = timing(ship);
    s
}

/// Figures of merit of a turn from its samples.
pub fn turn_of(ship: Ship, mode: i32, law: i32, angle_deg: f64, x: &[AutopilotSample]) -> Turn {
    let target = angle_deg * DEG_TO_RAD;
    // Where the reference holds the preset rate (to 0.1 %): its second half.
    let at_rate: Vec<&AutopilotSample> = x
        .iter()
        .filter(|s| s.preset_rate > 0.0 && (s.yaw_rate_desired - s.preset_rate).abs() <= 1e-3 * s.preset_rate)
        .collect();
    let (first, last) = (at_rate.first().map_or(0.0, |s| s.time), at_rate.last().map_or(0.0, |s| s.time));
    let mid = 0.5 * (first + last);
    let steady: Vec<&&AutopilotSample> = at_rate.iter().filter(|s| s.time >= mid).collect();
    let has_steady = last - mid >= MIN_STEADY;
    let mean = |f: &dyn Fn(&AutopilotSample) -> f64| steady.iter().map(|s| f(s)).sum::<f64>() / steady.len() as f64;
    let preset =
        if steady.is_empty() { x.iter().map(|s| s.preset_rate).fold(0.0, f64::max) } else { mean(&|s| s.preset_rate) };
    let achieved = has_steady.then(|| mean(&|s| s.yaw_rate) / DEG_TO_RAD);
    let worst = has_steady
        .then(|| steady.iter().map(|s| (s.yaw_rate - s.preset_rate).abs() / s.preset_rate).fold(0.0, f64::max));
    let radius = (has_steady && mode == 5).then(|| mean(&|s| s.speed / s.yaw_rate));
    let overshoot = x.iter().map(|s| s.heading - target).fold(0.0, f64::max) / DEG_TO_RAD;
    let settle = x.iter().filter(|s| (s.heading - target).abs() > DEG_TO_RAD).map(|s| s.time).fold(0.0, f64::max);
    Turn {
        ship,
        mode,
        law,
        angle_deg,
        preset_rate_deg_s: preset / DEG_TO_RAD,
        achieved_rate_deg_s: achieved,
        worst_rate_error: worst,
        achieved_radius_m: radius,
        overshoot_deg: overshoot,
        settle_time_s: settle,
    }
}

/// One turn and its samples; `None` if a model refused a step.
pub fn turn(ship: Ship, mode: i32, law: i32, angle_deg: f64) -> Result<(Turn, Vec<AutopilotSample>), String> {
    let s = turn_scenario(ship, mode, law, angle_deg);
    let x = match ship {
        Ship::Nomoto => run(&mut nomoto_ship(&s), &s)?,
        Ship::Mariner => run(&mut mariner_ship(), &s)?,
    };
    Ok((turn_of(ship, mode, law, angle_deg, &x), x))
}

/// The controller's parameters with the wave filter, for tests that build their own runs.
pub fn filtered(mut c: ControllerParams) -> ControllerParams {
    c.wave_filter.enabled = true;
    c
}

// ------------------------------------------------------- study and report --

/// Laws of the autopilot studies.
pub const LAWS: [i32; 4] = [1, 2, 3, 4];

/// Course changes of the turn study (deg).
pub const TURN_ANGLES: [f64; 4] = [10.0, 30.0, 60.0, 90.0];

/// The (ship, mode) pairs of the turn study: mode 4 on both ships, mode 5 on
/// the MarinerShip, whose `speed` drives it (the NomotoShip has no speed).
pub const TURN_CASES: [(Ship, i32); 3] = [(Ship::Nomoto, 4), (Ship::Mariner, 4), (Ship::Mariner, 5)];

/// What EXPERIMENTS.json holds of these studies.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AutopilotResults {
    /// Wave study, both ships × laws 1–4.
    pub waves: Vec<WaveRow>,
    /// Turn study.
    pub turns: Vec<Turn>,
    /// Law 4 in waves with its SVM and its own rate budget taken out, both ships.
    #[serde(default)]
    pub law4_waves: Vec<Law4WaveRow>,
    /// The wave study on the NomotoShip with the ±35°, 2.3 °/s gear.
    #[serde(default)]
    pub gear_waves: Vec<GearWaveRow>,
    /// The wave study of [`SEED_STUDY_LAWS`] over the seas of [`SEED_STUDY_SEEDS`]: (seed, row).
    #[serde(default)]
    pub wave_seeds: Vec<(i32, WaveRow)>,
}

/// (ship, law) of the wave study repeated over other seas: PD and law 4, both ships.
pub const SEED_STUDY_LAWS: [(Ship, i32); 4] =
    [(Ship::Nomoto, 2), (Ship::Nomoto, 4), (Ship::Mariner, 2), (Ship::Mariner, 4)];

/// Seeds of the seas of that study (the main study's seed is one of them at `--seed 1`).
pub const SEED_STUDY_SEEDS: std::ops::RangeInclusive<i32> = 1..=6;

/// The runs the figures show.
#[derive(Default)]
pub struct AutopilotRuns {
    /// (ship, law, [without, with the filter]) of the wave study.
    pub waves: Vec<(Ship, i32, [Vec<AutopilotSample>; 2])>,
    /// 90° turns: (ship, mode, law, samples).
    pub turns: Vec<(Ship, i32, i32, Vec<AutopilotSample>)>,
}

/// Runs both studies (in parallel) with the wave seed `seed`.
pub fn compute(seed: u64) -> (AutopilotResults, AutopilotRuns) {
    use rayon::prelude::*;
    let sea_seed = (seed % i32::MAX as u64) as i32;
    let wave_jobs: Vec<(Ship, i32)> =
        [Ship::Nomoto, Ship::Mariner].iter().flat_map(|&s| LAWS.iter().map(move |&l| (s, l))).collect();
    let wave: Vec<(WaveRow, [Vec<AutopilotSample>; 2])> =
        wave_jobs.par_iter().map(|&(s, l)| wave_row(s, l, sea_seed)).collect();
    let mut turn_jobs = Vec::new();
    for (ship, mode) in TURN_CASES {
        for law in LAWS {
            for angle in TURN_ANGLES {
                turn_jobs.push((ship, mode, law, angle));
            }
        }
    }
    let turns: Vec<(Turn, Vec<AutopilotSample>)> = turn_jobs
        .par_iter()
        .map(|&(s, m, l, a)| {
            turn(s, m, l, a).unwrap_or_else(|_| {
                let failed = turn_of(s, m, l, a, &[]);
                (Turn { overshoot_deg: f64::INFINITY, ..failed }, Vec::new())
            })
        })
        .collect();
    let law4_jobs: Vec<(Ship, Law4Variant)> =
        [Ship::Nomoto, Ship::Mariner].iter().flat_map(|&s| Law4Variant::ALL.map(|v| (s, v))).collect();
    let law4_waves = law4_jobs.par_iter().map(|&(s, v)| law4_wave_row(s, v, sea_seed)).collect();
    let gear_waves = GEAR_WAVE_CONTENDERS.par_iter().map(|&(l, svm)| gear_wave_row(l, svm, sea_seed)).collect();
    let seed_jobs: Vec<(Ship, i32, i32)> =
        SEED_STUDY_LAWS.iter().flat_map(|&(s, l)| SEED_STUDY_SEEDS.map(move |k| (s, l, k))).collect();
    let wave_seeds = seed_jobs.par_iter().map(|&(s, l, k)| (k, wave_row(s, l, k).0)).collect();
    let results = AutopilotResults {
        waves: wave.iter().map(|(r, _)| r.clone()).collect(),
        turns: turns.iter().map(|(t, _)| t.clone()).collect(),
        law4_waves,
        gear_waves,
        wave_seeds,
    };
    let runs = AutopilotRuns {
        waves: wave.into_iter().map(|(r, x)| (r.ship, r.law, x)).collect(),
        turns: turns
            .into_iter()
            .filter(|(t, _)| t.angle_deg == 90.0)
            .map(|(t, x)| (t.ship, t.mode, t.law, x))
            .collect(),
    };
    (results, runs)
}

fn ship_label(s: Ship) -> &'static str {
    match s {
        Ship::Nomoto => "NomotoShip",
        Ship::Mariner => "MarinerShip",
    }
}

fn stem(s: Ship) -> &'static str {
    match s {
        Ship::Nomoto => "nomoto",
        Ship::Mariner => "mariner",
    }
}

/// Whether a wave row meets issue 16's criterion: both cuts ≥ 50 %, the
/// low-frequency heading error up by at most 20 %.
pub fn wave_row_meets(r: &WaveRow) -> bool {
    r.without.finished
        && r.with.finished
        && r.rudder_rate_cut >= 0.5
        && r.mean_rudder_cut >= 0.5
        && r.lf_error_change <= 0.2
}

/// Whether a turn meets issue 16's criterion: a steady part within 5 % of
/// the preset rate, overshoot ≤ 1°.
pub fn turn_meets(t: &Turn) -> bool {
    t.worst_rate_error.is_some_and(|e| e <= 0.05) && t.overshoot_deg <= 1.0
}

/// File name of the wave study's figure of `ship` and `law` (PD's keeps the name it had).
fn wave_figure(ship: Ship, law: i32) -> String {
    if law == 2 { format!("waves-{}.svg", stem(ship)) } else { format!("waves-{}-law{law}.svg", stem(ship)) }
}

/// Writes the figures of these studies into `dir`.
pub fn figures(dir: &std::path::Path, runs: &AutopilotRuns) -> Result<(), String> {
    use crate::plot::{self, Panel, Series};
    let thin = |x: &[AutopilotSample], f: &dyn Fn(&AutopilotSample) -> f64| {
        let step = (x.len() / 2000).max(1);
        let v: Vec<&AutopilotSample> = x.iter().step_by(step).collect();
        (v.iter().map(|s| s.time).collect::<Vec<_>>(), v.iter().map(|s| f(s)).collect::<Vec<_>>())
    };
    let deg = |v: f64| v / DEG_TO_RAD;
    for (ship, figure_law) in [(Ship::Nomoto, 2), (Ship::Mariner, 2), (Ship::Nomoto, 4), (Ship::Mariner, 4)] {
        let Some((_, law, [without, with])) = runs.waves.iter().find(|(s, l, _)| *s == ship && *l == figure_law) else {
            continue;
        };
        let series = |label: &str, x: &[AutopilotSample], f: &dyn Fn(&AutopilotSample) -> f64| {
            let (t, y) = thin(x, f);
            Series::new(label, t, y)
        };
        let heading = vec![
            series("ψ_d", with, &|s| deg(s.heading_desired)),
            series("measured ψ + ψ_w + v (with filter)", with, &|s| deg(s.measured_heading)),
            series("low-frequency ψ, no filter", without, &|s| deg(s.heading)),
            series("low-frequency ψ, wave filter", with, &|s| deg(s.heading)),
        ];
        let rudder = vec![
            series("no filter", without, &|s| deg(s.rudder_angle)),
            series("wave filter", with, &|s| deg(s.rudder_angle)),
        ];
        plot::write_svg(
            &dir.join(wave_figure(ship, *law)),
            &format!(
                "{}, law {law}, 20° course change in waves (ψ_w ≈ 1° RMS), with and without the wave filter",
                ship_label(ship)
            ),
            &[Panel::new("heading", "t [s]", "ψ [deg]", heading), Panel::new("rudder", "t [s]", "δ [deg]", rudder)],
            900,
            300,
        )?;
    }
    let mut panels = Vec::new();
    for (ship, mode) in TURN_CASES {
        let mut series = Vec::new();
        for law in [2, 4] {
            if let Some((_, _, _, x)) = runs.turns.iter().find(|(s, m, l, _)| *s == ship && *m == mode && *l == law) {
                if series.is_empty() {
                    let (t, y) = thin(x, &|s| deg(s.preset_rate));
                    series.push(Series::new("preset rate of turn", t, y));
                }
                let (t, y) = thin(x, &|s| deg(s.yaw_rate));
                series.push(Series::new(format!("r, law {law}"), t, y));
            }
        }
        let what = if mode == 4 { "mode 4, preset rate" } else { "mode 5, preset radius 1500 m (U/R)" };
        panels.push(Panel::new(format!("{}, 90°, {what}", ship_label(ship)), "t [s]", "r [deg/s]", series));
    }
    plot::write_svg(&dir.join("turns.svg"), "Course changes at a preset rate of turn or radius", &panels, 900, 260)
}

/// The Markdown sections of these studies.
pub fn report(o: &mut String, r: &AutopilotResults, figures: &str) {
    use std::fmt::Write as _;
    let pct = |x: f64| format!("{:+.0} %", 100.0 * x);
    let _ = writeln!(o, "## Waves: rudder activity with and without the wave filter\n");
    let sea = study_seaway(1);
    let _ = writeln!(
        o,
        "IMO MSC.64(67) Annex 3: *prevent unnecessary rudder activity caused by the normal yaw motion of the ship in a \
         seaway*. Scenario: a {WAVE_COURSE_CHANGE_DEG:.0}° course change through HeadingReference mode 3, then course \
         keeping; the ship FMUs' seaway switched on (ω₀ = {} rad/s, λ = {}, K_w·σ = {} rad·s^-1/2: ψ_w ≈ {:.2}° RMS) \
         and a {:.1}° RMS compass noise; each ship with its FMU's steering gear (NomotoShip: none, the paper's; \
         MarinerShip: 40°, 5 °/s); NomotoShip 400 s at 0.01 s, MarinerShip 800 s at 0.1 s. The same law and gains \
         without and with `wave_filter_enabled`, every other filter parameter at its start value on both ships (the \
         gains derived from the nominal T: ω_o = √(ω₀/T), l_r = 1/T). *LF error* = RMS of ψ_d − ψ with the low-frequency heading ψ \
         (`heading_low_frequency`). *Meets* = both cuts ≥ 50 % and the LF error up by at most 20 %.\n",
        sea.peak_frequency,
        sea.damping,
        sea.intensity,
        sea.heading_std() / DEG_TO_RAD,
        sea.heading_noise / DEG_TO_RAD,
    );
    let _ = writeln!(
        o,
        "| ship | law | RMS dδ/dt [deg/s] no filter → filter | change | mean \\|δ\\| [deg] no filter → filter | change | LF error [deg] no filter → filter | change | meets |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---|---|---|---|");
    for w in &r.waves {
        let _ = writeln!(
            o,
            "| {} | {} | {:.3} → {:.3} | {} | {:.3} → {:.3} | {} | {:.3} → {:.3} | {} | {} |",
            ship_label(w.ship),
            w.law,
            w.without.rudder_rate_rms_deg_s,
            w.with.rudder_rate_rms_deg_s,
            pct(-w.rudder_rate_cut),
            w.without.mean_abs_rudder_deg,
            w.with.mean_abs_rudder_deg,
            pct(-w.mean_rudder_cut),
            w.without.lf_heading_rmse_deg,
            w.with.lf_heading_rmse_deg,
            pct(w.lf_error_change),
            if wave_row_meets(w) { "yes" } else { "**no**" }
        );
    }
    for ship in [Ship::Nomoto, Ship::Mariner] {
        let laws: Vec<String> =
            r.waves.iter().filter(|w| w.ship == ship && wave_row_meets(w)).map(|w| w.law.to_string()).collect();
        let laws = if laws.is_empty() { "none".to_string() } else { laws.join(", ") };
        let _ = writeln!(o, "\n{}: the wave filter meets the criterion with law(s) {laws}.", ship_label(ship));
    }
    seed_report(o, r);
    law4_wave_report(o, r);
    for law in [2, 4] {
        for ship in [Ship::Nomoto, Ship::Mariner] {
            let _ = writeln!(o, "\n![waves, {}, law {law}]({figures}/{})", ship_label(ship), wave_figure(ship, law));
        }
    }
    let _ = writeln!(o);
    let _ = writeln!(o, "## Turns at a preset rate of turn or turning radius\n");
    let _ = writeln!(
        o,
        "MSC.64(67) Annex 3: *perform turns at a preset rate of turn or a preset turning radius* and *change to a new \
         heading without significant overshoot*. HeadingReference mode 4 (`rate_of_turn`: NomotoShip {} °/s, \
         MarinerShip {} °/s) and mode 5 (`turn_radius` {MARINER_TURN_RADIUS:.0} m, the rate U/R from MarinerShip's \
         `speed` output), `max_yaw_accel` 0.2 °/s² (NomotoShip) and 0.03 °/s² (MarinerShip); both ships with the \
         ±35°, 2.3 °/s gear of the course-change study, gains as there. *Steady part* = the second half of the time \
         the reference holds the preset rate (at least {MIN_STEADY:.0} s; short turns have none, —); *rate error* = \
         max |r − preset|/preset there. *Meets* = rate error ≤ 5 % and overshoot ≤ 1°.\n",
        preset_rate_deg_s(Ship::Nomoto),
        preset_rate_deg_s(Ship::Mariner),
    );
    let _ = writeln!(
        o,
        "| ship | mode | law | change | preset [deg/s] | achieved [deg/s] | rate error | achieved radius [m] | overshoot [deg] | within 1° after [s] | meets |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---|---|---|---|---|---|");
    for t in &r.turns {
        let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("—".into(), f);
        let _ = writeln!(
            o,
            "| {} | {} | {} | {}° | {:.3} | {} | {} | {} | {:.2} | {:.0} | {} |",
            ship_label(t.ship),
            t.mode,
            t.law,
            t.angle_deg,
            t.preset_rate_deg_s,
            opt(t.achieved_rate_deg_s, &|v| format!("{v:.4}")),
            opt(t.worst_rate_error, &|v| format!("{:.2} %", 100.0 * v)),
            opt(t.achieved_radius_m, &|v| format!("{v:.0}")),
            t.overshoot_deg,
            t.settle_time_s,
            if turn_meets(t) {
                "yes"
            } else if t.worst_rate_error.is_none() && t.overshoot_deg <= 1.0 {
                "(no steady part)"
            } else {
                "**no**"
            }
        );
    }
    for (ship, mode) in TURN_CASES {
        let with_steady: Vec<&Turn> =
            r.turns.iter().filter(|t| t.ship == ship && t.mode == mode && t.worst_rate_error.is_some()).collect();
        let meeting: Vec<&&Turn> = with_steady.iter().filter(|t| turn_meets(t)).collect();
        let worst = meeting.iter().filter_map(|t| t.worst_rate_error).fold(0.0, f64::max);
        let overshoot = meeting.iter().map(|t| t.overshoot_deg).fold(0.0, f64::max);
        let laws: std::collections::BTreeSet<i32> = meeting.iter().map(|t| t.law).collect();
        let _ = writeln!(
            o,
            "\n{} mode {mode}: {} of {} turns with a steady part meet the criterion (laws {:?}); among them the largest \
             steady rate-of-turn error is {:.2} % and the largest overshoot {:.2}°.",
            ship_label(ship),
            meeting.len(),
            with_steady.len(),
            laws,
            100.0 * worst,
            overshoot
        );
    }
    let _ = writeln!(o, "\n![turns]({figures}/turns.svg)\n");
}

/// The wave study over other seas: how many meet the criterion and the spread of the figures.
fn seed_report(o: &mut String, r: &AutopilotResults) {
    use std::fmt::Write as _;
    if r.wave_seeds.is_empty() {
        return;
    }
    let range = |xs: &[f64]| {
        let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        (lo, hi)
    };
    let _ = writeln!(
        o,
        "\nThe same study in the seas of seeds {}–{} (each seed its own sea and compass noise), PD and law 4 with \
         their start values:\n",
        SEED_STUDY_SEEDS.start(),
        SEED_STUDY_SEEDS.end()
    );
    let _ = writeln!(
        o,
        "| ship | law | meets | RMS dδ/dt cut | mean \\|δ\\| cut | LF error [deg] no filter | LF error [deg] filter |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---|---|");
    for (ship, law) in SEED_STUDY_LAWS {
        let rows: Vec<&WaveRow> =
            r.wave_seeds.iter().filter(|(_, w)| w.ship == ship && w.law == law).map(|(_, w)| w).collect();
        let pct = |v: f64| 100.0 * v;
        let rate = range(&rows.iter().map(|w| pct(w.rudder_rate_cut)).collect::<Vec<_>>());
        let mean = range(&rows.iter().map(|w| pct(w.mean_rudder_cut)).collect::<Vec<_>>());
        let lf0 = range(&rows.iter().map(|w| w.without.lf_heading_rmse_deg).collect::<Vec<_>>());
        let lf1 = range(&rows.iter().map(|w| w.with.lf_heading_rmse_deg).collect::<Vec<_>>());
        let _ = writeln!(
            o,
            "| {} | {law} | {} of {} | {:.0} to {:.0} % | {:.0} to {:.0} % | {:.2}–{:.2} | {:.2}–{:.2} |",
            ship_label(ship),
            rows.iter().filter(|w| wave_row_meets(w)).count(),
            rows.len(),
            -rate.1,
            -rate.0,
            -mean.1,
            -mean.0,
            lf0.0,
            lf0.1,
            lf1.0,
            lf1.1
        );
    }
}

/// The law-4 wave ablation's table and what it shows.
fn law4_wave_report(o: &mut String, r: &AutopilotResults) {
    use std::fmt::Write as _;
    if r.law4_waves.is_empty() {
        return;
    }
    let _ = writeln!(
        o,
        "\n### Law 4 in waves: its seaway mode\n\nWithout the wave filter law 4 keeps its rudder inside its own command \
         filter's rate limit R = `filter_rudder_rate_limit` (2 °/s, for the ±35°, 2.3 °/s gear). In the seaway its \
         demand at the wave frequency alone asks for more than R, so the filter is rate-saturated nearly all the time \
         (RMS rudder rate ≈ R above) and the low-frequency part of the command is lost: the compensating signals χ \
         take up the deficit, the compensated errors the law and its tuning see stay small, and the heading wanders. \
         With `wave_filter_enabled` law 4 runs in its seaway mode ([docs/law4.md](docs/law4.md), *Law 4 in a \
         seaway*): its yaw-rate command follows the analytic derivative a_d + s'(e)·(r_d − r̂) of the estimate instead \
         of differentiating ψ̂ at ω_f, corrected at ω_o/3 and smoothed at 2ω_o; its SVM learns at \
         `law4_wave_eps1` = 0.05 instead of 3; λ, λ1 and w are capped at their start values × 10.31 s / T (no change \
         on the paper's ship; on the Mariner 0.016, 0.048 1/s and 0.056 1/s). The same study with one thing changed \
         (LF error, RMS rudder rate, mean |δ|; without → with the wave filter):\n"
    );
    let _ = writeln!(
        o,
        "| ship | law 4 with | LF error [deg] | RMS dδ/dt [deg/s] | mean \\|δ\\| [deg] | filter meets the criterion |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---|");
    for w in &r.law4_waves {
        let row = WaveRow {
            ship: w.ship,
            law: 4,
            rudder_rate_cut: 1.0 - w.with.rudder_rate_rms_deg_s / w.without.rudder_rate_rms_deg_s,
            mean_rudder_cut: 1.0 - w.with.mean_abs_rudder_deg / w.without.mean_abs_rudder_deg,
            lf_error_change: w.with.lf_heading_rmse_deg / w.without.lf_heading_rmse_deg - 1.0,
            without: w.without.clone(),
            with: w.with.clone(),
        };
        let _ = writeln!(
            o,
            "| {} | {} | {:.3} → {:.3} | {:.3} → {:.3} | {:.3} → {:.3} | {} |",
            ship_label(w.ship),
            w.variant.label(),
            w.without.lf_heading_rmse_deg,
            w.with.lf_heading_rmse_deg,
            w.without.rudder_rate_rms_deg_s,
            w.with.rudder_rate_rms_deg_s,
            w.without.mean_abs_rudder_deg,
            w.with.mean_abs_rudder_deg,
            if wave_row_meets(&row) { "yes" } else { "no" }
        );
    }
    if !r.gear_waves.is_empty() {
        let rates =
            r.waves.iter().filter(|w| w.ship == Ship::Nomoto && w.law <= 3).map(|w| w.without.rudder_rate_rms_deg_s);
        let (lo, hi) = rates.fold((f64::MAX, 0.0_f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let _ = writeln!(
            o,
            "\nThe wave study's NomotoShip has no steering gear (the paper's), so laws 1–3 answer the waves with an \
             RMS rudder rate of {lo:.1}–{hi:.1} °/s. With the ±35°, 2.3 °/s gear law 4 is made for, the same runs:\n"
        );
        let _ = writeln!(o, "| law | LF error [deg] no filter → filter | RMS dδ/dt [deg/s] | mean \\|δ\\| [deg] |");
        let _ = writeln!(o, "|---|---|---|---|");
        for g in &r.gear_waves {
            let name = if g.svm_enabled { g.law.to_string() } else { format!("{}, svm_enabled = false", g.law) };
            let _ = writeln!(
                o,
                "| {name} | {:.3} → {:.3} | {:.3} → {:.3} | {:.3} → {:.3} |",
                g.without.lf_heading_rmse_deg,
                g.with.lf_heading_rmse_deg,
                g.without.rudder_rate_rms_deg_s,
                g.with.rudder_rate_rms_deg_s,
                g.without.mean_abs_rudder_deg,
                g.with.mean_abs_rudder_deg
            );
        }
        let held: Vec<String> = r
            .gear_waves
            .iter()
            .filter(|g| g.with.lf_heading_rmse_deg < 5.0)
            .map(|g| if g.svm_enabled { g.law.to_string() } else { format!("{} without its SVM", g.law) })
            .collect();
        let _ = writeln!(
            o,
            "\nWith this gear and the filter, the LF error stays below 5° only for: {}.",
            if held.is_empty() { "none".to_string() } else { held.join(", ") }
        );
    }
    let get = |ship, v| r.law4_waves.iter().find(|w| w.ship == ship && w.variant == v);
    for ship in [Ship::Nomoto, Ship::Mariner] {
        if let (Some(a), Some(b), Some(c)) =
            (get(ship, Law4Variant::StartValues), get(ship, Law4Variant::SvmOff), get(ship, Law4Variant::NoRateBudget))
        {
            let _ = writeln!(
                o,
                "\n{}: without the filter, law 4's LF error is {:.2}° at its start values, {:.2}° with its SVM off, \
                 {:.2}° without its own rate budget; with the filter {:.2}°, {:.2}° and {:.2}° (switching the SVM off \
                 changes the filtered LF error by {:+.0} %).",
                ship_label(ship),
                a.without.lf_heading_rmse_deg,
                b.without.lf_heading_rmse_deg,
                c.without.lf_heading_rmse_deg,
                a.with.lf_heading_rmse_deg,
                b.with.lf_heading_rmse_deg,
                c.with.lf_heading_rmse_deg,
                100.0 * (b.with.lf_heading_rmse_deg / a.with.lf_heading_rmse_deg - 1.0)
            );
        }
    }
}
