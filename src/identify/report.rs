//! An identification [`Report`] for people: the terminal table and the plot
//! of each run's yaw rate against the fitted models.

use models::units::DEG_TO_RAD;

use super::{FitModel, Report};
use crate::plot::{Panel, Series};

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

/// One panel per zig-zag: the ship's yaw rate and each fitted model's replay (deg/s).
pub fn plot_panels(report: &Report) -> Vec<Panel> {
    report
        .runs
        .iter()
        .map(|rec| {
            let mut series =
                vec![Series::new("ship", rec.time.clone(), rec.yaw_rate.iter().map(|v| v / DEG_TO_RAD).collect())];
            for f in report.fits.iter().filter(|f| f.records.contains(&rec.zigzag.label())) {
                let (r, _) = f.nomoto.replay(rec);
                series.push(Series::new(f.name.clone(), rec.time.clone(), r.iter().map(|v| v / DEG_TO_RAD).collect()));
            }
            Panel::new(format!("zig-zag {}: yaw rate", rec.zigzag.label()), "time [s]", "[deg/s]", series)
        })
        .collect()
}
