//! `helmsman identify`: the command line over [`helmsman::identify`].

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use helmsman::identify::{self, IdentifyOptions, Settings, ShipSignals, ShipSource};
use helmsman::master::FmuCache;
use helmsman::plot;
use helmsman::scenario::{Scenario, Value};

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

impl IdentifyArgs {
    /// The plain options the library takes.
    fn options(&self) -> Result<IdentifyOptions> {
        let ship = match (&self.scenario, &self.fmu) {
            (Some(path), None) => ShipSource::Scenario(Box::new(Scenario::from_file(path)?)),
            (None, Some(spec)) => ShipSource::Fmu {
                spec: spec.clone(),
                signals: ShipSignals {
                    input: self.input.clone(),
                    yaw_rate: self.yaw_rate.clone(),
                    heading: self.heading.clone(),
                    rudder_angle: self.rudder_angle.clone(),
                },
            },
            (None, None) => bail!("identify needs --fmu PATH (or a model identifier) or --scenario FILE"),
            (Some(_), Some(_)) => bail!("give either --fmu or --scenario, not both"),
        };
        let set = self
            .set
            .iter()
            .map(|item| {
                let (name, value) = item
                    .split_once('=')
                    .ok_or_else(|| anyhow!("--set '{item}' is not of the form instance.variable=value"))?;
                let value = Value::parse(value).with_context(|| format!("--set '{item}'"))?;
                Ok((name.trim().to_string(), value))
            })
            .collect::<Result<_>>()?;
        let mut settings =
            Settings { duration: self.duration, step: self.step, sample: self.sample, ..Settings::default() };
        if !self.zigzags.is_empty() {
            settings.zigzags = self.zigzags.iter().map(|z| z.parse()).collect::<Result<_>>()?;
        }
        Ok(IdentifyOptions { ship, set, settings })
    }
}

/// `helmsman identify`: run, print the table, write the JSON and the plot.
pub fn run(a: IdentifyArgs, fmu_dir: &Path) -> Result<()> {
    let opts = a.options()?;
    let report = identify::run(&mut FmuCache::new(fmu_dir), &opts)?;
    print!("{}", identify::table(&report));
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
        plot::write_svg(p, "helmsman identify", &identify::plot_panels(&report), 1000, 280).map_err(|e| anyhow!(e))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
