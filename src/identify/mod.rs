//! `helmsman identify`: Nomoto models of any ship FMU from zig-zag manoeuvres,
//! as in `mariner.md` §7.2, so that the course controller's nominal model
//! (K, T, α) can be set for a new vessel.
//!
//! 1. The ship FMU alone runs δ/ψ_s zig-zags: command +δ; when the heading
//!    change reaches ψ_s in the direction the rudder drives it, reverse;
//!    and so on. The sign of the rudder-to-yaw gain is taken from the first
//!    swing, so ships with K < 0 (the paper's convention) work too.
//! 2. Output-error nonlinear least squares (Levenberg–Marquardt) fits
//!
//!    ```text
//!    T·ṙ + r + α·r³ = K·(δ + δ₀)
//!    ```
//!
//!    driven by the **actual** rudder angle δ(t) of the run (RK4 on the
//!    record's grid, δ linearly interpolated), r(0) from the record. The
//!    residual is r_model − r_ship every `sample` seconds, each record's
//!    divided by its own RMS yaw rate so that different zig-zags weigh
//!    equally. δ₀ is a free rudder offset (it absorbs asymmetries such as the
//!    Mariner's single-screw effect). The linear model fixes α = 0.
//!
//! The starting point of the search is an equation-error regression of ṙ on
//! (r, δ, 1, r³); the bounds T > 0, α ≥ 0, |δ₀| ≤ 0.5 rad are kept by
//! projection.
//!
//! Layout: this module drives the ship FMU (the zig-zags); `fit` is the
//! numerics (pure functions of the records); `report` turns a [`Report`]
//! into a table and plot panels. The command line lives in the binary.

use std::path::Path;
use std::str::FromStr;

use anyhow::{Context, Result, anyhow, bail};
use fmi2::import::{Fmu, Instance, VarKind};
use models::units::DEG_TO_RAD;
use serde::Serialize;

use crate::master::FmuCache;
use crate::scenario::{Scenario, Value};

mod fit;
mod report;

pub use fit::{Fit, FitModel, Nomoto, Record, fit};
pub use report::{plot_panels, table};

/// The instance name of the ship when it is given by `--fmu` (for `--set ship.x=…`).
pub const SHIP_INSTANCE: &str = "ship";

/// Names of the ship's variables the identification uses.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShipSignals {
    /// The rudder command input.
    pub input: String,
    /// The yaw rate output (rad/s).
    pub yaw_rate: String,
    /// The heading output (rad).
    pub heading: String,
    /// The actual rudder angle output (rad), in the sign of the command.
    pub rudder_angle: String,
}

impl Default for ShipSignals {
    fn default() -> Self {
        ShipSignals {
            input: "rudder_command".into(),
            yaw_rate: "yaw_rate".into(),
            heading: "heading".into(),
            rudder_angle: "rudder_angle".into(),
        }
    }
}

/// A ship FMU with its parameter settings and signal names.
#[derive(Clone)]
pub struct ZigZagShip {
    fmu: Fmu,
    /// Where the FMU came from, for reports.
    pub label: String,
    /// Start values and parameters set in initialization mode, by variable name.
    pub parameters: Vec<(String, Value)>,
    /// The variables used.
    pub signals: ShipSignals,
}

impl ZigZagShip {
    /// The ship of `spec` (a model identifier in the FMU folder or a path to
    /// a `.fmu`) with these settings.
    pub fn new(
        cache: &mut FmuCache,
        spec: &str,
        base_dir: Option<&Path>,
        parameters: Vec<(String, Value)>,
        signals: ShipSignals,
    ) -> Result<ZigZagShip> {
        let fmu = cache.get(spec, base_dir)?;
        let plant = ZigZagShip { fmu, label: spec.to_string(), parameters, signals };
        plant.check()?;
        Ok(plant)
    }

    /// The ship of a scenario: the instance behind `[signals] heading`, with
    /// the scenario's parameters of that instance, the input fed by
    /// `[signals] rudder_command` (else `rudder_command`) and the outputs
    /// named in `[signals]`.
    pub fn from_scenario(cache: &mut FmuCache, scenario: &Scenario) -> Result<ZigZagShip> {
        let (idx, heading) = scenario.split(&scenario.signals.heading).context("[signals] heading")?;
        let ship = scenario.fmus[idx].name.clone();
        let on_ship = |reference: &str, role: &str| -> Result<String> {
            let (i, var) = scenario.split(reference).with_context(|| format!("[signals] {role}"))?;
            if i != idx {
                bail!("[signals] {role} = '{reference}' is not on the ship instance '{ship}' of [signals] heading");
            }
            Ok(var.to_string())
        };
        let input = scenario
            .connections
            .iter()
            .find(|c| c.from == scenario.signals.rudder_command && c.to.starts_with(&format!("{ship}.")))
            .map_or_else(|| "rudder_command".to_string(), |c| c.to[ship.len() + 1..].to_string());
        let signals = ShipSignals {
            input,
            yaw_rate: on_ship(&scenario.signals.yaw_rate, "yaw_rate")?,
            heading: heading.to_string(),
            rudder_angle: on_ship(&scenario.signals.rudder_angle, "rudder_angle")?,
        };
        let prefix = format!("{ship}.");
        let parameters = scenario
            .parameters
            .iter()
            .filter_map(|(k, v)| k.strip_prefix(&prefix).map(|var| (var.to_string(), *v)))
            .collect();
        let label = format!(
            "{} ({ship} of {})",
            scenario.fmus[idx].fmu,
            scenario.source.as_ref().map_or_else(|| "the built-in scenario".into(), |p| p.display().to_string())
        );
        let fmu = cache.get(&scenario.fmus[idx].fmu, scenario.base_dir.as_deref())?;
        let plant = ZigZagShip { fmu, label, parameters, signals };
        plant.check()?;
        Ok(plant)
    }

    /// Every named variable exists, with the right causality and type.
    fn check(&self) -> Result<()> {
        let md = self.fmu.model_description();
        let s = &self.signals;
        for (role, name, input) in [
            ("input", &s.input, true),
            ("yaw rate", &s.yaw_rate, false),
            ("heading", &s.heading, false),
            ("rudder angle", &s.rudder_angle, false),
        ] {
            let v = md.variable(name).map_err(|e| anyhow!("{} has no {role} variable: {e}", self.label))?;
            if !matches!(v.kind, VarKind::Real { .. }) {
                bail!("{role} variable '{name}' of {} is not a Real", self.label);
            }
            if input && v.causality != fmi2::import::Causality::Input {
                bail!("'{name}' of {} is not an input", self.label);
            }
        }
        for (name, _) in &self.parameters {
            md.variable(name).map_err(|e| anyhow!("parameter '{SHIP_INSTANCE}.{name}' of {}: {e}", self.label))?;
        }
        Ok(())
    }

    fn vr(&self, name: &str) -> Result<u32> {
        Ok(self.fmu.model_description().value_reference(name)?)
    }

    fn apply(&self, inst: &mut Instance, name: &str, value: Value) -> Result<()> {
        let v = self.fmu.model_description().variable(name)?;
        let vr = v.value_reference;
        let r = match v.kind {
            VarKind::Real { .. } => inst.set_real(&[vr], &[value.as_f64()]),
            VarKind::Integer { .. } | VarKind::Enumeration { .. } => inst.set_integer(&[vr], &[value.as_f64() as i32]),
            VarKind::Boolean { .. } => inst.set_boolean(&[vr], &[value.as_f64() != 0.0]),
            VarKind::String { .. } => bail!("'{name}' is a String variable, which is not supported"),
        };
        r.map(|_| ()).map_err(|e| anyhow!("cannot set '{name}' = {}: {e}", value.as_f64()))
    }

    /// Runs one zig-zag for `duration` seconds with communication step `step`
    /// and records every sample.
    pub fn zigzag(&self, z: ZigZag, duration: f64, step: f64) -> Result<Record> {
        if !(step.is_finite() && step > 0.0 && duration.is_finite() && duration >= step) {
            bail!("zig-zag timing: step {step} s and duration {duration} s must be finite with 0 < step <= duration");
        }
        let n = (duration / step).round() as usize;
        let ctx = |e: fmi2::import::CallError| anyhow!("{}: {e}", self.label);
        let (vin, vr, vpsi, vd) = (
            self.vr(&self.signals.input)?,
            self.vr(&self.signals.yaw_rate)?,
            self.vr(&self.signals.heading)?,
            self.vr(&self.signals.rudder_angle)?,
        );
        let mut inst = self.fmu.instantiate(SHIP_INSTANCE, false)?;
        inst.setup_experiment(None, 0.0, Some(n as f64 * step)).map_err(ctx)?;
        inst.enter_initialization_mode().map_err(ctx)?;
        for (name, value) in &self.parameters {
            self.apply(&mut inst, name, *value)?;
        }
        let (delta, psi_s) = (z.rudder * DEG_TO_RAD, z.heading * DEG_TO_RAD);
        let mut side = 1.0;
        inst.set_real(&[vin], &[delta]).map_err(ctx)?;
        inst.exit_initialization_mode().map_err(ctx)?;

        let mut rec = Record::new(z, step);
        let mut y = [0.0; 3];
        let mut psi0 = None;
        let mut gain_sign: Option<f64> = None;
        for k in 0..=n {
            let t = k as f64 * step;
            inst.get_real(&[vr, vpsi, vd], &mut y).map_err(ctx)?;
            let [r, psi, d] = y;
            let change = psi - *psi0.get_or_insert(psi);
            // Reverse when the heading change reaches ψ_s in the direction
            // the current rudder drives it (the first swing tells which).
            let reverse = match gain_sign {
                None if change.abs() >= psi_s => {
                    gain_sign = Some(change.signum());
                    true
                }
                Some(s) => s * side * change >= psi_s,
                None => false,
            };
            if reverse {
                side = -side;
                inst.set_real(&[vin], &[side * delta]).map_err(ctx)?;
                rec.reversals.push(t);
            }
            rec.push(t, r, psi, d, side * delta);
            if k == n {
                break;
            }
            inst.do_step(t, step, true).map_err(|e| anyhow!("{} at t = {t} s: {e}", self.label))?;
        }
        inst.terminate().map_err(ctx)?;
        rec.gain_sign = gain_sign.unwrap_or(0.0);
        rec.overshoots = rec.compute_overshoots(psi_s);
        Ok(rec)
    }
}

/// A δ/ψ_s zig-zag in degrees, written `10/10`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ZigZag {
    /// Rudder angle δ (deg).
    pub rudder: f64,
    /// Heading change ψ_s that triggers a reversal (deg).
    pub heading: f64,
}

impl ZigZag {
    /// `δ/ψ_s`, e.g. `10/10`.
    pub fn label(&self) -> String {
        format!("{}/{}", self.rudder, self.heading)
    }
}

impl FromStr for ZigZag {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        let (a, b) = s
            .split_once('/')
            .ok_or_else(|| anyhow!("zig-zag '{s}' is not of the form RUDDER/HEADING in degrees, e.g. 10/10"))?;
        let num = |x: &str| x.trim().parse::<f64>().map_err(|_| anyhow!("zig-zag '{s}': '{x}' is not a number"));
        let z = ZigZag { rudder: num(a)?, heading: num(b)? };
        if !(z.rudder > 0.0 && z.rudder <= 90.0 && z.heading > 0.0 && z.heading <= 180.0) {
            bail!("zig-zag '{s}': need 0 < rudder <= 90 and 0 < heading <= 180 degrees");
        }
        Ok(z)
    }
}

/// Settings of an identification.
#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    /// The zig-zags to run.
    pub zigzags: Vec<ZigZag>,
    /// Length of each run (s).
    pub duration: f64,
    /// Communication step (s).
    pub step: f64,
    /// Residual sample interval (s).
    pub sample: f64,
}

impl Default for Settings {
    /// `mariner.md` §7.2: 10/10 and 20/20, 0–900 s, residuals every 0.2 s.
    fn default() -> Self {
        Settings {
            zigzags: vec![ZigZag { rudder: 10.0, heading: 10.0 }, ZigZag { rudder: 20.0, heading: 20.0 }],
            duration: 900.0,
            step: 0.05,
            sample: 0.2,
        }
    }
}

/// The result of `helmsman identify`, as written to JSON.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The ship.
    pub plant: String,
    /// Its parameter settings.
    pub parameters: Vec<(String, f64)>,
    /// The settings.
    pub settings: Settings,
    /// The zig-zag runs (reversals, overshoots).
    pub runs: Vec<Record>,
    /// Each zig-zag alone (linear), all together (linear, if more than one),
    /// all together (cubic).
    pub fits: Vec<Fit>,
}

impl Report {
    /// The fit of this name.
    pub fn fit(&self, name: &str) -> Option<&Fit> {
        self.fits.iter().find(|f| f.name == name)
    }

    /// The joint cubic fit over every run (the last one).
    pub fn cubic(&self) -> &Fit {
        self.fits.last().expect("a report has fits")
    }
}

/// Runs the zig-zags on `plant` and fits the models.
pub fn identify(plant: &ZigZagShip, settings: &Settings) -> Result<Report> {
    if settings.zigzags.is_empty() {
        bail!("no zig-zag to run");
    }
    if !(settings.sample.is_finite() && settings.sample > 0.0) {
        bail!("the residual sample interval must be > 0, got {}", settings.sample);
    }
    let mut runs = Vec::new();
    for z in &settings.zigzags {
        let rec = plant.zigzag(*z, settings.duration, settings.step)?;
        if rec.reversals.len() < 2 {
            bail!(
                "zig-zag {} on {}: only {} reversal(s) in {} s (the ship does not turn through ±{}°; is it course-unstable or the rudder too small?)",
                z.label(),
                plant.label,
                rec.reversals.len(),
                settings.duration,
                z.heading
            );
        }
        runs.push(rec);
    }
    let mut fits = Vec::new();
    for rec in &runs {
        fits.push(fit(&[rec], FitModel::Linear, settings.sample)?);
    }
    let all: Vec<&Record> = runs.iter().collect();
    if runs.len() > 1 {
        fits.push(fit(&all, FitModel::Linear, settings.sample)?);
    }
    fits.push(fit(&all, FitModel::Cubic, settings.sample)?);
    Ok(Report {
        plant: plant.label.clone(),
        parameters: plant.parameters.iter().map(|(k, v)| (k.clone(), v.as_f64())).collect(),
        settings: settings.clone(),
        runs,
        fits,
    })
}

/// Where the ship to identify comes from.
#[derive(Clone, Debug)]
pub enum ShipSource {
    /// The instance behind `[signals] heading` of a scenario, with the
    /// scenario's parameters of that instance.
    Scenario(Box<Scenario>),
    /// A ship FMU (a model identifier of the FMU folder or a `.fmu` path),
    /// instantiated as [`SHIP_INSTANCE`], and the names of its variables.
    Fmu {
        /// Model identifier or path.
        spec: String,
        /// Its variables.
        signals: ShipSignals,
    },
}

/// An identification as plain options: the ship, parameter settings on top
/// of its own, and the runs.
#[derive(Clone, Debug)]
pub struct IdentifyOptions {
    /// The ship.
    pub ship: ShipSource,
    /// Settings by `instance.variable`; the instance must be the ship's.
    pub set: Vec<(String, Value)>,
    /// The zig-zags and the fit.
    pub settings: Settings,
}

impl ZigZagShip {
    /// The ship of `source` with `set` applied over its parameters.
    pub fn from_source(cache: &mut FmuCache, source: &ShipSource, set: &[(String, Value)]) -> Result<ZigZagShip> {
        let instance = match source {
            ShipSource::Scenario(s) => s.fmus[s.split(&s.signals.heading)?.0].name.clone(),
            ShipSource::Fmu { .. } => SHIP_INSTANCE.to_string(),
        };
        let mut overrides = Vec::new();
        for (name, value) in set {
            let (inst, var) =
                name.trim().split_once('.').ok_or_else(|| anyhow!("'{name}' is not of the form instance.variable"))?;
            if inst != instance {
                bail!("'{name}': only the ship instance '{instance}' is simulated");
            }
            overrides.push((var.to_string(), *value));
        }
        match source {
            ShipSource::Scenario(s) => {
                let mut plant = ZigZagShip::from_scenario(cache, s)?;
                for (k, v) in overrides {
                    plant.parameters.retain(|(name, _)| *name != k);
                    plant.parameters.push((k, v));
                }
                plant.check()?;
                Ok(plant)
            }
            ShipSource::Fmu { spec, signals } => ZigZagShip::new(cache, spec, None, overrides, signals.clone()),
        }
    }
}

/// The ship of `opts`, its zig-zags and fits.
pub fn run(cache: &mut FmuCache, opts: &IdentifyOptions) -> Result<Report> {
    let plant = ZigZagShip::from_source(cache, &opts.ship, &opts.set)?;
    identify(&plant, &opts.settings)
}
