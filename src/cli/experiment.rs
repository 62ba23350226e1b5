//! `helmsman experiment`: the command line over [`helmsman::experiment`].

use std::path::PathBuf;

use anyhow::Result;
use helmsman::experiment::{self, ExperimentOptions};

/// Arguments of `helmsman experiment`.
#[derive(clap::Args, Debug)]
pub struct ExperimentArgs {
    /// Folder for EXPERIMENTS.md, EXPERIMENTS.json and docs/figures/experiments/ (created if missing).
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// Monte Carlo cases.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..))]
    pub cases: u32,
    /// Seed of the Monte Carlo draws and the PSO runs.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// `helmsman experiment`: compute every study, write the report.
pub fn run(a: ExperimentArgs) -> Result<()> {
    let opts = ExperimentOptions { cases: a.cases as usize, seed: a.seed };
    let studies = experiment::compute(&opts, |what| eprintln!("{what}"))?;
    let [md, json, figures] = experiment::write(&a.out, &studies)?;
    println!("wrote {}, {} and {}", md.display(), json.display(), figures.display());
    Ok(())
}
