//! The Nomoto models and their output-error fit: pure numerics on recorded
//! zig-zags, no FMU and no I/O.

use anyhow::{Result, bail};
use models::units::DEG_TO_RAD;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::ZigZag;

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
    pub(super) fn new(zigzag: ZigZag, step: f64) -> Self {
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

    pub(super) fn push(&mut self, t: f64, r: f64, psi: f64, d: f64, cmd: f64) {
        self.time.push(t);
        self.yaw_rate.push(r);
        self.heading.push(psi);
        self.rudder_angle.push(d);
        self.rudder_command.push(cmd);
    }

    /// The heading excess beyond ψ_s between each reversal and the next (deg).
    pub(super) fn compute_overshoots(&self, psi_s: f64) -> Vec<f64> {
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
