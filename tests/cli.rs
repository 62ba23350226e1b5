//! The `helmsman` binary: results, determinism of `tune`, and errors that name
//! the problem and exit non-zero.

use std::path::PathBuf;
use std::process::{Command, Output};

fn helmsman(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_helmsman")).args(args).output().expect("run helmsman")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("helmsman-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// The number after `key` in the output.
fn number_after(out: &str, key: &str) -> f64 {
    let rest = &out[out.find(key).unwrap_or_else(|| panic!("{key} not in {out}")) + key.len()..];
    rest.trim_start()
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn simulate_reproduces_the_paper_table_for_each_law() {
    for (law, rmse, dc) in [("svm", 0.003189, 18.07), ("pd", 0.003215, 18.58), ("idc", 0.003652, 25.93)] {
        let o = helmsman(&["simulate", "--law", law]);
        assert!(o.status.success(), "{}", text(&o));
        let out = text(&o);
        let got_rmse = number_after(&out, "yaw-rate RMSE");
        let got_dc = number_after(&out, "max|δc|");
        assert!((got_rmse / rmse - 1.0).abs() < 0.03, "{law}: RMSE {got_rmse} vs {rmse}");
        assert!((got_dc / dc - 1.0).abs() < 0.03, "{law}: max δc {got_dc} vs {dc}");
    }
}

#[test]
fn simulate_writes_the_csv_columns_and_a_plot() {
    let csv = tmp("run.csv");
    let svg = tmp("run.svg");
    let o = helmsman(&[
        "simulate",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--record",
        "controller.V1",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let data = std::fs::read_to_string(&csv).unwrap();
    let header = data.lines().next().unwrap();
    assert_eq!(
        header,
        "time,heading,yaw_rate,rudder_angle,rudder_command,heading_desired,yaw_rate_desired,controller.V1"
    );
    assert_eq!(data.lines().count(), 15002, "header + 15001 samples");
    let last: Vec<f64> = data.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last[0], 150.0);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

#[test]
fn tune_is_deterministic_and_no_worse_than_the_papers_point() {
    let (a, b, c) = (tmp("a.json"), tmp("b.json"), tmp("c.json"));
    for (out, threads) in [(&a, None), (&b, None), (&c, Some("1"))] {
        let mut args = vec!["tune", "--seed", "7", "--out", out.to_str().unwrap()];
        if let Some(t) = threads {
            args.extend(["--threads", t]);
        }
        let o = helmsman(&args);
        assert!(o.status.success(), "{}", text(&o));
    }
    let ja = std::fs::read_to_string(&a).unwrap();
    assert_eq!(ja, std::fs::read_to_string(&b).unwrap(), "two runs with the same seed differ");
    assert_eq!(ja, std::fs::read_to_string(&c).unwrap(), "--threads 1 changed the result");
    let v: serde_json::Value = serde_json::from_str(&ja).unwrap();
    let best = v["best_fitness"].as_f64().unwrap();
    let paper = v["initial_fitness"].as_f64().unwrap();
    assert!(best <= paper, "best {best} is worse than the paper's point {paper}");
    assert_eq!(v["history"].as_array().unwrap().len(), 21);
    assert_eq!(v["evaluations"].as_u64().unwrap(), 420);
    for key in ["controller.sigma", "controller.eps1", "controller.eps2"] {
        assert!(v["best_parameters"][key].is_f64(), "{key} missing");
    }
}

#[test]
fn errors_name_the_problem_and_exit_non_zero() {
    let bad_toml = tmp("bad.toml");
    std::fs::write(&bad_toml, "[simulation]\nstep = 0.01\nstop = \"soon\"\n").unwrap();
    let unknown_var = tmp("unknown.toml");
    std::fs::write(
        &unknown_var,
        "[[fmu]]\nname = \"ship\"\nfmu = \"NomotoShip\"\n[[fmu]]\nname = \"controller\"\nfmu = \"CourseController\"\n[[fmu]]\nname = \"reference\"\nfmu = \"HeadingReference\"\n[parameters]\n\"ship.headng_start\" = 0.1\n",
    )
    .unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["simulate", "--law", "fuzzy"], "invalid value 'fuzzy'"),
        (vec!["simulate", "--set", "ship.headng=1"], "unknown variable 'headng'"),
        (vec!["simulate", "--set", "boat.heading_start=1"], "unknown instance 'boat'"),
        (vec!["simulate", "--set", "controller.sigma=-1"], "sigma"),
        (vec!["simulate", "--set", "controller.law=7"], "law"),
        (vec!["simulate", "--set", "nonsense"], "not of the form"),
        (vec!["simulate", "--scenario", "/nonexistent/x.toml"], "/nonexistent/x.toml"),
        (vec!["simulate", "--scenario", bad_toml.to_str().unwrap()], "line 3"),
        (vec!["simulate", "--scenario", unknown_var.to_str().unwrap()], "did you mean one of 'heading_start'"),
        (vec!["tune", "--particles", "0"], "--particles"),
        (vec!["tune", "--param", "controller.sigma=2:1"], "lo < hi"),
        (vec!["tune", "--param", "controller.sigma=a:1"], "not a number"),
        (
            vec!["tune", "--param", "controller.sigmaa=0:1", "--iterations", "1", "--particles", "1"],
            "unknown variable 'sigmaa'",
        ),
        (vec!["simulate", "--fmu-dir", "/nonexistent"], "not found"),
    ];
    for (args, needle) in cases {
        let o = helmsman(&args);
        let out = text(&o);
        assert!(!o.status.success(), "{args:?} succeeded: {out}");
        assert!(out.contains(needle), "{args:?}: expected {needle:?} in: {out}");
        assert!(!out.contains("panicked"), "{args:?} panicked: {out}");
    }
}

#[test]
fn scenarios_naming_unknown_variables_in_connections_or_signals_are_errors() {
    let paper = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/paper.toml")).unwrap();
    let cases = [
        ("conn-from.toml", paper.replacen("from = \"ship.heading\"", "from = \"ship.headin\"", 1), "headin"),
        (
            "conn-to.toml",
            paper.replacen("to = \"ship.rudder_command\"", "to = \"ship.rudder_comand\"", 1),
            "rudder_comand",
        ),
        ("conn-instance.toml", paper.replacen("from = \"ship.yaw_rate\"", "from = \"boat.yaw_rate\"", 1), "boat"),
        (
            "signal.toml",
            paper.replacen("heading = \"ship.heading\"", "heading = \"ship.heading_deg\"", 1),
            "heading_deg",
        ),
    ];
    for (name, toml, needle) in cases {
        assert_ne!(toml, paper, "{name}: the edit did not apply");
        let path = tmp(name);
        std::fs::write(&path, toml).unwrap();
        let o = helmsman(&["simulate", "--scenario", path.to_str().unwrap()]);
        let out = text(&o);
        assert!(!o.status.success(), "{name} succeeded: {out}");
        assert!(out.contains(needle) && out.contains(name), "{name}: expected {needle:?} and the file in: {out}");
        assert!(!out.contains("panicked"), "{name} panicked: {out}");
    }
}

#[test]
fn tune_counts_and_reports_refused_candidates() {
    // σ ≤ 0 is outside the controller's domain: about half of this range is refused.
    let out = tmp("refused.json");
    let o = helmsman(&[
        "tune",
        "--param",
        "controller.sigma=-1:1",
        "--particles",
        "6",
        "--iterations",
        "2",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    let console = text(&o);
    assert!(o.status.success(), "{console}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let refused = v["refused"].as_u64().unwrap();
    assert!(refused > 0, "no refused candidate counted: {v}");
    assert!(console.contains(&format!("warning: the FMUs refused {refused} of")), "{console}");
    assert!(console.contains("sigma") && console.contains("must be > 0"), "the FMU's message is missing: {console}");
    // The console and the JSON count the same co-simulations.
    assert_eq!(v["evaluations"].as_u64().unwrap(), 18);
    let runs = v["co_simulations"].as_u64().unwrap();
    assert_eq!(runs, 19, "18 PSO evaluations + the scenario's own point");
    assert!(console.contains(&format!("{runs} co-simulations (18 PSO evaluations")), "{console}");
}

#[test]
fn tune_spells_the_fitness_one_way() {
    let out = tmp("spelling.json");
    let o = helmsman(&[
        "tune",
        "--fitness",
        "heading-rmse",
        "--particles",
        "2",
        "--iterations",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    let console = text(&o);
    assert!(o.status.success(), "{console}");
    assert!(console.contains("best heading-rmse = "), "{console}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["fitness"], "heading-rmse");
    assert!(!text(&o).contains("HeadingRmse"), "{console}");
    assert_eq!(v["refused"].as_u64(), Some(0));
}

#[test]
fn simulate_and_compare_warn_on_a_diverged_run() {
    // The printed PD sign is positive feedback for K < 0: the run diverges.
    let o = helmsman(&["simulate", "--law", "pd", "--set", "controller.literal_pd_sign=true"]);
    let out = text(&o);
    assert!(o.status.success(), "a diverged run is still a result: {out}");
    assert!(out.contains("warning: law 2 (PD) diverged: max |δc| = "), "{out}");
    let o = helmsman(&["simulate", "--law", "svm"]);
    assert!(!text(&o).contains("diverged"), "{}", text(&o));
    let figs = tmp("figs-diverged");
    let o = helmsman(&["compare", "--set", "controller.literal_pd_sign=true", "--plot", figs.to_str().unwrap()]);
    let out = text(&o);
    assert!(o.status.success(), "{out}");
    assert!(out.contains("warning: law 2 (PD) diverged"), "{out}");
    assert!(!out.contains("warning: law 1"), "law 1 does not diverge: {out}");
}

#[test]
fn an_unknown_set_variable_is_blamed_on_the_set() {
    for scenario in [None, Some(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/paper.toml"))] {
        let mut args = vec!["simulate", "--set", "controller.sigmaa=1"];
        if let Some(s) = scenario {
            args.extend(["--scenario", s]);
        }
        let o = helmsman(&args);
        let out = text(&o);
        assert!(!o.status.success(), "{out}");
        assert!(out.contains("--set 'controller.sigmaa=1'"), "{out}");
        assert!(out.contains("instance 'controller'") && out.contains("unknown variable 'sigmaa'"), "{out}");
        assert!(out.contains("did you mean 'sigma'"), "{out}");
        assert!(!out.contains("built-in paper scenario") && !out.contains("scenario file"), "{out}");
    }
}
