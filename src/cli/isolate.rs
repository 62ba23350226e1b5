//! `--isolate` and `--timeout`, and the hidden `helmsman serve-fmu` that an
//! isolated instance runs in.

use std::path::PathBuf;

use anyhow::{Result, bail};
use helmsman::scenario::Scenario;

/// Options of `simulate` and `tune` that move instances out of process.
#[derive(clap::Args, Debug, Default)]
pub struct IsolateArgs {
    /// Run this instance in a child process, so a crash or hang of its FMU fails one run, not helmsman (repeatable).
    #[arg(long = "isolate", value_name = "INSTANCE")]
    pub isolate: Vec<String>,
    /// Wall-clock limit of each FMI call, in seconds, for every instance without a timeout_s: an isolated instance is killed when it passes it; an in-process one can only be reported.
    #[arg(long, value_name = "SECONDS")]
    pub timeout: Option<f64>,
}

impl IsolateArgs {
    /// Marks the named instances isolated and gives the limit to those without one.
    pub fn apply(&self, s: &mut Scenario) -> Result<()> {
        for name in &self.isolate {
            let Some(f) = s.fmus.iter_mut().find(|f| &f.name == name) else {
                let names: Vec<&str> = s.fmus.iter().map(|f| f.name.as_str()).collect();
                bail!("--isolate '{name}': no such instance (instances: {})", names.join(", "));
            };
            f.isolate = true;
        }
        if let Some(t) = self.timeout {
            if !(t.is_finite() && t > 0.0 && t <= 1e9) {
                bail!("--timeout must be a number of seconds > 0, got {t}");
            }
            for f in s.fmus.iter_mut().filter(|f| f.timeout_s.is_none()) {
                f.timeout_s = Some(t);
            }
        }
        s.check()
    }
}

/// Arguments of the hidden `helmsman serve-fmu`.
#[derive(clap::Args, Debug)]
pub struct ServeArgs {
    /// The FMU (archive or unpacked folder).
    pub fmu: PathBuf,
    /// The instance name.
    pub name: String,
}

/// Serves one instance over stdin/stdout until the master closes stdin.
pub fn serve(a: ServeArgs) -> Result<()> {
    helmsman::isolate::server::serve(&a.fmu, &a.name)?;
    Ok(())
}

/// `tune --checkpoint` and `--resume`.
#[derive(clap::Args, Debug, Default)]
pub struct CampaignArgs {
    /// Write the PSO state here after every iteration (atomically: a temporary file, then a rename); SIGINT/SIGTERM stop at the last saved one.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Continue the run saved in this checkpoint (same settings; --iterations may grow): the JSON equals an uninterrupted run's.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
}

impl CampaignArgs {
    /// The library's campaign, with SIGINT/SIGTERM handlers when checkpointing.
    pub fn campaign(&self) -> Result<helmsman::tune::Campaign> {
        let mut c =
            helmsman::tune::Campaign { checkpoint: self.checkpoint.clone(), resume: self.resume.clone(), stop: None };
        if c.checkpoint.is_some() {
            c.stop = Some(stop_on_signals()?);
        }
        Ok(c)
    }
}

/// A flag set by SIGINT or SIGTERM (instead of the default of dying at once).
#[cfg(unix)]
fn stop_on_signals() -> Result<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, std::sync::Arc::clone(&flag))
            .map_err(|e| anyhow::anyhow!("cannot handle signal {sig}: {e}"))?;
    }
    Ok(flag)
}

/// Windows: Ctrl-C ends the process as usual; the checkpoint of the last
/// completed iteration is intact all the same (it is replaced by a rename).
#[cfg(not(unix))]
fn stop_on_signals() -> Result<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    Ok(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)))
}
