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
