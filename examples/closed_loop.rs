//! The paper scenario (SPEC §4) as the in-process Rust closed loop of the
//! `models` crate: reference, controller and ship in the Gauss–Seidel order of
//! SPEC §8, no FMI in between. Prints the metrics and, with `--csv`, writes
//! every sample with full f64 precision, so that a co-simulation of the FMUs
//! can be compared with it sample by sample.
//!
//! ```text
//! cargo run --release --example closed_loop -- [--law 1|2|3|4] [--svm-enabled true|false] [--csv PATH]
//! ```

use std::fs::File;
use std::io::{BufWriter, Write};
use std::process::ExitCode;

use models::{ClosedLoopScenario, Law, Sample, simulate_collect};

const USAGE: &str = "usage: closed_loop [--law 1|2|3|4] [--svm-enabled true|false] [--csv PATH]";

/// The command line, parsed by hand (the example has no dependencies).
#[derive(Debug)]
struct Args {
    law: Law,
    svm_enabled: bool,
    csv: Option<String>,
}

/// Parses the arguments after the program name; `Ok(None)` asks for the help text.
fn parse_args(mut it: impl Iterator<Item = String>) -> Result<Option<Args>, String> {
    let mut args = Args { law: Law::SvmL2, svm_enabled: true, csv: None };
    while let Some(arg) = it.next() {
        // Both `--law 2` and `--law=2`.
        let (name, inline) = match arg.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        let mut value = |name: &str| -> Result<String, String> {
            match inline.clone() {
                Some(v) => Ok(v),
                None => it.next().ok_or_else(|| format!("{name} needs a value")),
            }
        };
        match name.as_str() {
            "-h" | "--help" => return Ok(None),
            "--law" => {
                let v = value("--law")?;
                args.law = v
                    .parse::<i32>()
                    .ok()
                    .and_then(Law::from_i32)
                    .ok_or_else(|| format!("--law must be 1, 2, 3 or 4, not '{v}'"))?;
            }
            "--svm-enabled" => {
                let v = value("--svm-enabled")?;
                args.svm_enabled = match v.as_str() {
                    "true" => true,
                    "false" => false,
                    _ => return Err(format!("--svm-enabled must be true or false, not '{v}'")),
                };
            }
            "--csv" => args.csv = Some(value("--csv")?),
            _ => return Err(format!("unknown argument '{arg}'")),
        }
    }
    Ok(Some(args))
}

/// Writes the samples as CSV; `{:?}` prints the shortest text that reads back
/// as the same f64, so nothing is lost.
fn write_csv(path: &str, samples: &[Sample]) -> std::io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    writeln!(w, "time,heading,yaw_rate,rudder_angle,rudder_command,heading_desired,yaw_rate_desired")?;
    for s in samples {
        writeln!(
            w,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            s.time, s.heading, s.yaw_rate, s.rudder_angle, s.rudder_command, s.heading_desired, s.yaw_rate_desired
        )?;
    }
    w.flush()
}

fn law_name(law: Law) -> &'static str {
    match law {
        Law::SvmL2 => "SVM + L2-gain",
        Law::Pd => "PD",
        Law::SvmIdc => "SVM + inverse dynamics",
        Law::SvmL2Filtered => "SVM + L2-gain, command-filtered",
    }
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("closed_loop: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };

    let mut scenario = ClosedLoopScenario::paper();
    scenario.controller.law = args.law;
    scenario.controller.svm_enabled = args.svm_enabled;
    let (samples, m) = match simulate_collect(&scenario) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("closed_loop: simulation failed: {e}");
            return ExitCode::FAILURE;
        }
    };

    println!(
        "law {} ({}), svm_enabled = {}, {} samples, 0..{} s, step {} s",
        args.law.as_i32(),
        law_name(args.law),
        args.svm_enabled,
        samples.len(),
        scenario.t_end,
        scenario.step
    );
    println!("yaw_rate_rmse                  {:.9} rad/s", m.yaw_rate_rmse);
    println!("heading_rmse                   {:.9} rad", m.heading_rmse);
    println!("heading_iae                    {:.9} rad*s", m.heading_iae);
    println!(
        "max_abs_rudder_command         {:.9} rad ({:.4} deg)",
        m.max_abs_rudder_command,
        m.max_abs_rudder_command.to_degrees()
    );
    println!(
        "max_abs_rudder_angle           {:.9} rad ({:.4} deg)",
        m.max_abs_rudder_angle,
        m.max_abs_rudder_angle.to_degrees()
    );
    println!("rudder_command_total_variation {:.9} rad", m.rudder_command_total_variation);

    if let Some(path) = &args.csv {
        if let Err(e) = write_csv(path, &samples) {
            eprintln!("closed_loop: cannot write {path}: {e}");
            return ExitCode::FAILURE;
        }
        println!("wrote {} samples to {path}", samples.len());
    }
    ExitCode::SUCCESS
}
