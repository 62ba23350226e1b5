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

use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{Context, Result, anyhow, bail};
use fmi2::import::{Fmu, Instance, VarKind};
use models::units::DEG_TO_RAD;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::master::FmuCache;
use crate::plot::{self, Panel, Series};
use crate::scenario::{Scenario, Value};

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

/// One zig-zag run: every sample, the reversals and overshoots.
#[derive(Clone, Debug, Serialize)]
pub struct Record {
    /// The manoeuvre.
    pub zigzag: ZigZag,
    /// Sample interval (s).
    pub step: f64,
    /// Sign of the rudder-to-yaw gain seen in the first swing (+1, −1; 0: no reversal).
    pub gain_sign: f64,
    /// Reversal times (s).
    pub reversals: Vec<f64>,
    /// Overshoot beyond ψ_s after each reversal with a complete swing (deg).
    pub overshoots: Vec<f64>,
    /// Sample times (s).
    #[serde(skip)]
    pub time: Vec<f64>,
    /// Yaw rate r (rad/s).
    #[serde(skip)]
    pub yaw_rate: Vec<f64>,
    /// Heading ψ (rad).
    #[serde(skip)]
    pub heading: Vec<f64>,
    /// Actual rudder angle δ (rad).
    #[serde(skip)]
    pub rudder_angle: Vec<f64>,
    /// Rudder command held over the following step (rad).
    #[serde(skip)]
    pub rudder_command: Vec<f64>,
}

impl Record {
    fn new(zigzag: ZigZag, step: f64) -> Self {
        Record {
            zigzag,
            step,
            gain_sign: 0.0,
            reversals: Vec::new(),
            overshoots: Vec::new(),
            time: Vec::new(),
            yaw_rate: Vec::new(),
            heading: Vec::new(),
            rudder_angle: Vec::new(),
            rudder_command: Vec::new(),
        }
    }

    fn push(&mut self, t: f64, r: f64, psi: f64, d: f64, cmd: f64) {
        self.time.push(t);
        self.yaw_rate.push(r);
        self.heading.push(psi);
        self.rudder_angle.push(d);
        self.rudder_command.push(cmd);
    }

    /// The heading excess beyond ψ_s between each reversal and the next (deg).
    fn compute_overshoots(&self, psi_s: f64) -> Vec<f64> {
        let psi0 = self.heading.first().copied().unwrap_or(0.0);
        let mut out = Vec::new();
        for (j, w) in self.reversals.windows(2).enumerate() {
            // Before reversal j the rudder drove the heading to ±ψ_s, alternating.
            let dir = self.gain_sign * if j % 2 == 0 { 1.0 } else { -1.0 };
            let peak = self
                .time
                .iter()
                .zip(&self.heading)
                .filter(|(t, _)| **t >= w[0] && **t <= w[1])
                .map(|(_, p)| dir * (p - psi0))
                .fold(f64::NEG_INFINITY, f64::max);
            out.push((peak - psi_s) / DEG_TO_RAD);
        }
        out
    }
}

/// Which Nomoto model is fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FitModel {
    /// T·ṙ + r = K·(δ + δ₀).
    Linear,
    /// T·ṙ + r + α·r³ = K·(δ + δ₀).
    Cubic,
}

/// Parameters of a fitted model, in SI units (rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Nomoto {
    /// Rudder gain K (1/s).
    pub k: f64,
    /// Time constant T (s).
    pub t: f64,
    /// Cubic coefficient α (s²/rad²); 0 for the linear model.
    pub alpha: f64,
    /// Rudder offset δ₀ (rad).
    pub delta0: f64,
}

impl Nomoto {
    fn theta(&self, model: FitModel) -> Vec<f64> {
        match model {
            FitModel::Linear => vec![self.k, self.t, self.delta0],
            FitModel::Cubic => vec![self.k, self.t, self.delta0, self.alpha],
        }
    }

    fn from_theta(theta: &[f64]) -> Nomoto {
        Nomoto { k: theta[0], t: theta[1], delta0: theta[2], alpha: theta.get(3).copied().unwrap_or(0.0) }
    }

    /// Keeps T > 0, α ≥ 0 and |δ₀| ≤ 0.5 rad.
    fn project(theta: &mut [f64]) {
        theta[1] = theta[1].clamp(1e-3, 1e6);
        theta[2] = theta[2].clamp(-0.5, 0.5);
        if let Some(a) = theta.get_mut(3) {
            *a = a.clamp(0.0, 1e12);
        }
    }

    /// ṙ of the model.
    fn rhs(&self, r: f64, delta: f64) -> f64 {
        (self.k * (delta + self.delta0) - r - self.alpha * r * r * r) / self.t
    }

    /// The model's yaw rate and heading along a record, driven by its rudder
    /// angle (RK4 on the record's grid, δ linear in between).
    pub fn replay(&self, rec: &Record) -> (Vec<f64>, Vec<f64>) {
        let n = rec.time.len();
        let mut r = Vec::with_capacity(n);
        let mut psi = Vec::with_capacity(n);
        let (mut x, mut p) = (rec.yaw_rate[0], rec.heading[0]);
        r.push(x);
        psi.push(p);
        for i in 1..n {
            let h = rec.time[i] - rec.time[i - 1];
            let (d0, d1) = (rec.rudder_angle[i - 1], rec.rudder_angle[i]);
            let dm = 0.5 * (d0 + d1);
            let k1 = self.rhs(x, d0);
            let k2 = self.rhs(x + 0.5 * h * k1, dm);
            let k3 = self.rhs(x + 0.5 * h * k2, dm);
            let k4 = self.rhs(x + h * k3, d1);
            // ψ' = r: the same stages integrate the heading.
            p += h / 6.0 * (x + 2.0 * (x + 0.5 * h * k1) + 2.0 * (x + 0.5 * h * k2) + (x + h * k3));
            x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            if !x.is_finite() {
                x = f64::NAN;
            }
            r.push(x);
            psi.push(p);
        }
        (r, psi)
    }
}

/// One fitted model with its quality.
#[derive(Clone, Debug, Serialize)]
pub struct Fit {
    /// E.g. `10/10 + 20/20 cubic`.
    pub name: String,
    /// Which model.
    pub model: FitModel,
    /// The zig-zags it was fitted to.
    pub records: Vec<String>,
    /// The parameters.
    #[serde(flatten)]
    pub nomoto: Nomoto,
    /// δ₀ in degrees.
    pub delta0_deg: f64,
    /// K/T (1/s²): the yaw acceleration per unit rudder.
    pub k_over_t: f64,
    /// Per record: RMS of r_model − r_ship (rad/s), open-loop replay.
    pub rms_yaw_rate: Vec<f64>,
    /// Per record: RMS of ψ_model − ψ_ship (rad), open-loop replay.
    pub rms_heading: Vec<f64>,
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
    /// Final cost ½·Σ residual².
    pub cost: f64,
}

/// Indices of the samples the residual uses: every `sample` seconds.
fn sample_indices(rec: &Record, sample: f64) -> Vec<usize> {
    let every = ((sample / rec.step).round() as usize).max(1);
    (0..rec.time.len()).step_by(every).collect()
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 { 0.0 } else { (s / n as f64).sqrt() }
}

/// Output-error residuals of `m` over all records (each divided by its RMS r).
fn residuals(m: &Nomoto, records: &[&Record], idx: &[Vec<usize>], scale: &[f64]) -> DVector<f64> {
    let mut out = Vec::new();
    for ((rec, ix), s) in records.iter().zip(idx).zip(scale) {
        let (r, _) = m.replay(rec);
        out.extend(ix.iter().map(|&i| {
            let e = (r[i] - rec.yaw_rate[i]) / s;
            if e.is_finite() { e } else { 1e6 }
        }));
    }
    DVector::from_vec(out)
}

/// Equation-error start: least squares of ṙ on (r, δ, 1[, r³]).
fn equation_error_start(records: &[&Record], model: FitModel) -> Nomoto {
    let cols = if model == FitModel::Cubic { 4 } else { 3 };
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for rec in records {
        for i in 1..rec.time.len().saturating_sub(1) {
            let h = rec.time[i + 1] - rec.time[i - 1];
            let rdot = (rec.yaw_rate[i + 1] - rec.yaw_rate[i - 1]) / h;
            let r = rec.yaw_rate[i];
            rows.extend([r, rec.rudder_angle[i], 1.0]);
            if cols == 4 {
                rows.push(r * r * r);
            }
            rhs.push(rdot);
        }
    }
    let a = DMatrix::from_row_slice(rhs.len(), cols, &rows);
    let b = DVector::from_vec(rhs);
    let fallback = Nomoto { k: 0.1, t: 10.0, alpha: 0.0, delta0: 0.0 };
    let Ok(x) = a.svd(true, true).solve(&b, 1e-14) else { return fallback };
    // ṙ = −r/T + (K/T)·δ + K·δ₀/T − (α/T)·r³
    let t = -1.0 / x[0];
    if !(t.is_finite() && t > 0.0 && x[1] != 0.0) {
        return Nomoto { k: x[1].signum() * 0.1, ..fallback };
    }
    let k = x[1] * t;
    let alpha = if cols == 4 { (-x[3] * t).max(0.0) } else { 0.0 };
    Nomoto { k, t, alpha, delta0: (x[2] / x[1]).clamp(-0.5, 0.5) }
}

/// Fits `model` to `records` by output-error least squares on the samples
/// every `sample` seconds.
pub fn fit(records: &[&Record], model: FitModel, sample: f64) -> Result<Fit> {
    if records.is_empty() {
        bail!("nothing to fit: no zig-zag record");
    }
    for rec in records {
        if rec.time.len() < 10 {
            bail!("zig-zag {} has only {} samples", rec.zigzag.label(), rec.time.len());
        }
    }
    let idx: Vec<Vec<usize>> = records.iter().map(|r| sample_indices(r, sample)).collect();
    let scale: Vec<f64> =
        records.iter().zip(&idx).map(|(r, ix)| rms(ix.iter().map(|&i| r.yaw_rate[i])).max(1e-12)).collect();
    let start = equation_error_start(records, model);
    let mut theta = start.theta(model);
    Nomoto::project(&mut theta);
    let p = theta.len();
    let eval = |th: &[f64]| residuals(&Nomoto::from_theta(th), records, &idx, &scale);
    let mut res = eval(&theta);
    let mut cost = 0.5 * res.norm_squared();
    let mut mu = 1e-3;
    let mut iterations = 0;
    let floors = [1e-4, 1e-2, 1e-4, 1e-2];
    let mut small_steps = 0;
    while iterations < 200 {
        iterations += 1;
        // Central-difference Jacobian.
        let mut jac = DMatrix::zeros(res.len(), p);
        for j in 0..p {
            let hj = 1e-6 * theta[j].abs().max(floors[j]);
            let mut plus = theta.clone();
            let mut minus = theta.clone();
            plus[j] += hj;
            minus[j] -= hj;
            let col = (eval(&plus) - eval(&minus)) / (2.0 * hj);
            jac.set_column(j, &col);
        }
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * &res;
        let mut accepted = false;
        while mu < 1e12 {
            let mut a = jtj.clone();
            for j in 0..p {
                a[(j, j)] += mu * jtj[(j, j)].max(1e-300);
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                mu *= 10.0;
                continue;
            };
            let mut cand: Vec<f64> = theta.iter().zip(step.iter()).map(|(t, s)| t + s).collect();
            Nomoto::project(&mut cand);
            let r_new = eval(&cand);
            let c_new = 0.5 * r_new.norm_squared();
            if c_new.is_finite() && c_new < cost {
                let rel = (cost - c_new) / cost.max(1e-300);
                let moved =
                    cand.iter().zip(&theta).map(|(a, b)| ((a - b) / b.abs().max(1e-12)).abs()).fold(0.0, f64::max);
                theta = cand;
                res = r_new;
                cost = c_new;
                mu = (mu / 3.0).max(1e-12);
                accepted = true;
                small_steps = if rel < 1e-12 || moved < 1e-10 { small_steps + 1 } else { 0 };
                break;
            }
            mu *= 4.0;
        }
        if !accepted || small_steps >= 2 {
            break;
        }
    }
    let nomoto = Nomoto::from_theta(&theta);
    if !nomoto.k.is_finite() || !nomoto.t.is_finite() {
        bail!("the fit did not converge to finite values");
    }
    let mut rms_yaw_rate = Vec::new();
    let mut rms_heading = Vec::new();
    for (rec, ix) in records.iter().zip(&idx) {
        let (r, psi) = nomoto.replay(rec);
        rms_yaw_rate.push(rms(ix.iter().map(|&i| r[i] - rec.yaw_rate[i])));
        rms_heading.push(rms(ix.iter().map(|&i| psi[i] - rec.heading[i])));
    }
    let labels: Vec<String> = records.iter().map(|r| r.zigzag.label()).collect();
    let kind = match model {
        FitModel::Linear => "linear",
        FitModel::Cubic => "cubic",
    };
    Ok(Fit {
        name: format!("{} {kind}", labels.join(" + ")),
        model,
        records: labels,
        nomoto,
        delta0_deg: nomoto.delta0 / DEG_TO_RAD,
        k_over_t: nomoto.k / nomoto.t,
        rms_yaw_rate,
        rms_heading,
        iterations,
        cost,
    })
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

/// The report as a table for the terminal.
pub fn table(report: &Report) -> String {
    let mut s =
        format!("Nomoto fits of {} (output error, residual every {} s):\n", report.plant, report.settings.sample);
    for rec in &report.runs {
        let os: Vec<String> = rec.overshoots.iter().take(3).map(|o| format!("{o:.2}°")).collect();
        s.push_str(&format!(
            "  zig-zag {}: first reversal at {:.1} s, overshoots {}\n",
            rec.zigzag.label(),
            rec.reversals.first().copied().unwrap_or(f64::NAN),
            os.join(", ")
        ));
    }
    s.push_str(&format!(
        "{:<24} {:>10} {:>9} {:>10} {:>8} {:>12} {:>24} {:>20}\n",
        "fit", "K [1/s]", "T [s]", "K/T [1/s²]", "δ0 [°]", "α [s²/rad²]", "RMS r error [°/s]", "RMS ψ error [°]"
    ));
    for f in &report.fits {
        let r: Vec<String> = f.rms_yaw_rate.iter().map(|v| format!("{:.3}", v / DEG_TO_RAD)).collect();
        let p: Vec<String> = f.rms_heading.iter().map(|v| format!("{:.2}", v / DEG_TO_RAD)).collect();
        s.push_str(&format!(
            "{:<24} {:>10.5} {:>9.2} {:>10.5} {:>8.2} {:>12} {:>24} {:>20}\n",
            f.name,
            f.nomoto.k,
            f.nomoto.t,
            f.k_over_t,
            f.delta0_deg,
            if f.model == FitModel::Cubic { format!("{:.4e}", f.nomoto.alpha) } else { "-".into() },
            r.join(" / "),
            p.join(" / ")
        ));
    }
    s
}

/// Arguments of `helmsman identify`.
#[derive(clap::Args, Debug)]
pub struct IdentifyArgs {
    /// Take the ship from this scenario: the instance of [signals] heading, its parameters, the input fed by [signals] rudder_command.
    #[arg(long, conflicts_with = "fmu")]
    pub scenario: Option<PathBuf>,
    /// The ship FMU: a model identifier of the FMU folder (e.g. MarinerShip) or a path to a .fmu.
    #[arg(long)]
    pub fmu: Option<String>,
    /// Set a parameter of the ship: ship.variable=value (with --fmu the instance is called `ship`; repeatable).
    #[arg(long = "set", value_name = "INSTANCE.VARIABLE=VALUE")]
    pub set: Vec<String>,
    /// Zig-zag RUDDER/HEADING in degrees (repeatable; default 10/10 and 20/20).
    #[arg(long = "zigzag", value_name = "DEG/DEG")]
    pub zigzags: Vec<String>,
    /// Length of each zig-zag run [s].
    #[arg(long, default_value_t = 900.0)]
    pub duration: f64,
    /// Communication step of the runs [s].
    #[arg(long, default_value_t = 0.05)]
    pub step: f64,
    /// Interval of the residual samples [s].
    #[arg(long, default_value_t = 0.2)]
    pub sample: f64,
    /// With --fmu: the rudder command input.
    #[arg(long, default_value = "rudder_command")]
    pub input: String,
    /// With --fmu: the yaw rate output.
    #[arg(long, default_value = "yaw_rate")]
    pub yaw_rate: String,
    /// With --fmu: the heading output.
    #[arg(long, default_value = "heading")]
    pub heading: String,
    /// With --fmu: the actual rudder angle output (same sign as the command).
    #[arg(long, default_value = "rudder_angle")]
    pub rudder_angle: String,
    /// Write the report (fits, runs, settings) as JSON here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write a plot (SVG) of each run's yaw rate against the fitted models.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Parses `instance.variable=value` items for the ship instance `ship`.
fn parse_sets(items: &[String], ship: &str) -> Result<Vec<(String, Value)>> {
    items
        .iter()
        .map(|item| {
            let (name, value) = item
                .split_once('=')
                .ok_or_else(|| anyhow!("--set '{item}' is not of the form instance.variable=value"))?;
            let (inst, var) = name
                .trim()
                .split_once('.')
                .ok_or_else(|| anyhow!("--set '{item}': '{name}' is not of the form instance.variable"))?;
            if inst != ship {
                bail!("--set '{item}': only the ship instance '{ship}' is simulated");
            }
            Ok((var.to_string(), Value::parse(value).with_context(|| format!("--set '{item}'"))?))
        })
        .collect()
}

/// `helmsman identify`.
pub fn run(a: IdentifyArgs, fmu_dir: &Path) -> Result<()> {
    let mut cache = FmuCache::new(fmu_dir);
    let plant = match (&a.scenario, &a.fmu) {
        (Some(path), None) => {
            let scenario = Scenario::from_file(path)?;
            let mut plant = ZigZagShip::from_scenario(&mut cache, &scenario)?;
            let ship = scenario.split(&scenario.signals.heading)?.0;
            let sets = parse_sets(&a.set, &scenario.fmus[ship].name)?;
            for (k, v) in sets {
                plant.parameters.retain(|(name, _)| *name != k);
                plant.parameters.push((k, v));
            }
            plant.check()?;
            plant
        }
        (None, Some(spec)) => {
            let signals = ShipSignals {
                input: a.input.clone(),
                yaw_rate: a.yaw_rate.clone(),
                heading: a.heading.clone(),
                rudder_angle: a.rudder_angle.clone(),
            };
            ZigZagShip::new(&mut cache, spec, None, parse_sets(&a.set, SHIP_INSTANCE)?, signals)?
        }
        (None, None) => bail!("identify needs --fmu PATH (or a model identifier) or --scenario FILE"),
        (Some(_), Some(_)) => bail!("give either --fmu or --scenario, not both"),
    };
    let mut settings = Settings { duration: a.duration, step: a.step, sample: a.sample, ..Settings::default() };
    if !a.zigzags.is_empty() {
        settings.zigzags = a.zigzags.iter().map(|z| z.parse()).collect::<Result<_>>()?;
    }
    let report = identify(&plant, &settings)?;
    print!("{}", table(&report));
    let best = report.cubic();
    println!(
        "CourseController nominal model from the cubic fit: K = {:.6}, T = {:.4}, alpha = {:.6e}",
        best.nomoto.k, best.nomoto.t, best.nomoto.alpha
    );
    if let Some(p) = &a.out {
        let json = serde_json::to_string_pretty(&report)?;
        std::fs::write(p, json + "\n").with_context(|| format!("cannot write {}", p.display()))?;
        eprintln!("wrote {}", p.display());
    }
    if let Some(p) = &a.plot {
        let panels: Vec<Panel> = report
            .runs
            .iter()
            .map(|rec| {
                let mut series =
                    vec![Series::new("ship", rec.time.clone(), rec.yaw_rate.iter().map(|v| v / DEG_TO_RAD).collect())];
                for f in report.fits.iter().filter(|f| f.records.contains(&rec.zigzag.label())) {
                    let (r, _) = f.nomoto.replay(rec);
                    series.push(Series::new(
                        f.name.clone(),
                        rec.time.clone(),
                        r.iter().map(|v| v / DEG_TO_RAD).collect(),
                    ));
                }
                Panel::new(format!("zig-zag {}: yaw rate", rec.zigzag.label()), "time [s]", "[deg/s]", series)
            })
            .collect();
        plot::write_svg(p, "helmsman identify", &panels, 1000, 280).map_err(|e| anyhow!(e))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
