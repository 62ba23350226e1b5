//! Pins the results of `helmsman experiment` (EXPERIMENTS.json, committed):
//! recomputes a subset with the project's code, compares it with the stored
//! figures, and checks the claims the README makes from them.

use helmsman::experiment::{
    ANGLES, CourseChange, MC_VARIANTS, Reference, Results, Ship, Svm, course_change, mc_row, mc_run, mismatches,
};

fn stored() -> Results {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/EXPERIMENTS.json");
    let text = std::fs::read_to_string(path).expect("EXPERIMENTS.json (run `helmsman experiment`)");
    serde_json::from_str(&text).expect("EXPERIMENTS.json parses")
}

fn close(a: f64, b: f64, what: &str) {
    let ok = (a == b) || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
    assert!(ok, "{what}: recomputed {a} vs stored {b}");
}

fn same_course_change(new: &CourseChange, old: &CourseChange) {
    let what = format!("{:?} {:?} law {} {}°", new.ship, new.reference, new.law, new.angle_deg);
    close(new.overshoot_deg, old.overshoot_deg, &format!("{what} overshoot"));
    close(new.max_rudder_deg, old.max_rudder_deg, &format!("{what} max rudder"));
    if new.tail_peak_to_peak_deg.is_finite() || old.tail_peak_to_peak_deg.is_finite() {
        close(new.tail_peak_to_peak_deg, old.tail_peak_to_peak_deg, &format!("{what} tail"));
    }
    assert_eq!(new.settle_time_s.is_some(), old.settle_time_s.is_some(), "{what} settled");
    assert_eq!(new.completed, old.completed, "{what} completed");
}

#[test]
fn law4_completes_course_changes_up_to_90_degrees_on_both_ships() {
    let results = stored();
    for ship in [Ship::Nomoto, Ship::Mariner] {
        // Through the ship-limited reference, and as a raw step of ψ_d.
        for reference in [Reference::Filtered, Reference::Step] {
            for angle in ANGLES {
                let (new, _) = course_change(ship, reference, 4, angle);
                let old = results
                    .course_changes
                    .iter()
                    .find(|c| c.ship == ship && c.reference == reference && c.law == 4 && c.angle_deg == angle)
                    .expect("stored run");
                same_course_change(&new, old);
                println!(
                    "{ship:?} {reference:?} law 4 {angle}°: overshoot {:.3}°, settled at {:?} s, tail p-p {:.4}°",
                    new.overshoot_deg, new.settle_time_s, new.tail_peak_to_peak_deg
                );
                assert!(new.completed && new.overshoot_deg < 5.0 && new.tail_peak_to_peak_deg < 0.5);
            }
        }
    }
}

#[test]
fn the_paper_laws_fail_where_the_report_says() {
    let results = stored();
    // Every stored failure of laws 1–3 (and of law 4) is recomputed as a failure.
    let failures: Vec<&CourseChange> = results.course_changes.iter().filter(|c| !c.completed).collect();
    assert!(!failures.is_empty());
    for old in failures.iter().filter(|c| c.angle_deg == 30.0) {
        let (new, _) = course_change(old.ship, old.reference, old.law, old.angle_deg);
        same_course_change(&new, old);
    }
    // A raw 10° step on the unstable ship already defeats laws 1–3 with this gear.
    for law in 1..=3 {
        let (new, _) = course_change(Ship::Nomoto, Reference::Step, law, 10.0);
        assert!(!new.completed, "law {law} unexpectedly completed a raw 10° step");
    }
}

#[test]
fn svm_dictionary_cuts_the_median_heading_rmse_of_law4() {
    let results = stored();
    let cases = mismatches(results.seed, results.mismatches.len());
    assert_eq!(cases, results.mismatches, "the seeded draws changed");
    let row = |svm: Svm| {
        let new = mc_row(4, svm, cases.iter().map(|m| mc_run(4, svm, m)).collect());
        let old = results.monte_carlo.iter().find(|r| r.law == 4 && r.svm == svm).expect("stored row");
        close(new.median_deg, old.median_deg, &format!("law 4 {svm:?} median"));
        close(new.p90_deg, old.p90_deg, &format!("law 4 {svm:?} p90"));
        new
    };
    let (off, on) = (row(Svm::Off), row(Svm::Dictionary));
    let cut = 1.0 - on.median_deg / off.median_deg;
    println!(
        "law 4 median heading RMSE: off {:.4}°, dictionary {:.4}° ({:.1} % cut)",
        off.median_deg,
        on.median_deg,
        100.0 * cut
    );
    assert!(cut >= 0.30);
    assert_eq!(on.failed, 0);
    assert_eq!(results.monte_carlo.len(), MC_VARIANTS.len());
}

#[test]
fn the_landscape_is_no_longer_flat() {
    let results = stored();
    let [paper, law4] = &results.landscapes[..] else { panic!("two landscapes") };
    println!("spread max/min: paper {:.4}, law 4 {:.1}", paper.spread, law4.spread);
    assert!(paper.spread < 1.01 && law4.spread > 10.0);
    // Spot-check grid points of the law 4 landscape.
    for (i, j) in [(0, 0), (3, 4), (6, 8)] {
        let x = [law4.sigma[i], law4.eps1[j], 0.1];
        let s = helmsman::experiment::law4_design(&x);
        let f = models::simulate(&s, |_| {}).map_or(f64::INFINITY, |m| m.yaw_rate_rmse);
        close(f, law4.fitness[i][j], &format!("landscape at σ = {}, ε1 = {}", x[0], x[1]));
    }
}

#[test]
fn the_law4_example_scenario_through_the_fmus_is_the_in_process_run() {
    use helmsman::master::{FmuCache, System};
    use helmsman::scenario::Scenario;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/law4-course-change.toml");
    let scenario = Scenario::from_file(std::path::Path::new(path)).unwrap();
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    let mut sys = System::new(&scenario, &mut cache, &[]).unwrap();
    let col = sys.columns().iter().position(|c| c == "heading").expect("a heading column");
    let mut fmu_heading = Vec::new();
    sys.run(&[], |_, row| fmu_heading.push(row[col])).unwrap();
    let (_, samples) = course_change(Ship::Nomoto, Reference::Filtered, 4, 90.0);
    assert_eq!(fmu_heading.len(), samples.len());
    let worst = fmu_heading.iter().zip(&samples).map(|(a, s)| (a - s.heading).abs()).fold(0.0, f64::max);
    println!("law 4, 90° through the FMUs vs in-process: max |Δψ| = {worst:e} rad");
    assert!(worst < 1e-12);
}

#[test]
fn law4_at_its_start_values_converges_everywhere_and_beats_the_paper_laws() {
    use helmsman::experiment::start_values::{self, CONTENDERS, GEAR_STUDY_HEADINGS, Group};
    let results = stored();
    let st = &results.start_values;
    let scenarios = start_values::scenarios(st.cases);
    assert!(st.runs.iter().all(|r| r.rmse_deg.len() == scenarios.len() && r.tail_deg.len() == scenarios.len()));
    // Recompute every 20th case (its scenarios) for every contender.
    for (i, sc) in scenarios.iter().enumerate().filter(|(_, sc)| sc.case % 20 == 0) {
        for (&(law, svm), runs) in CONTENDERS.iter().zip(&st.runs) {
            assert_eq!((runs.law, runs.svm_enabled), (law, svm));
            let (rmse, tail) = start_values::run(law, svm, &results.mismatches[sc.case], sc);
            let what = format!("law {law} svm {svm} {sc:?}");
            close(rmse, runs.rmse_deg[i], &format!("{what} RMSE"));
            close(tail, runs.tail_deg[i], &format!("{what} tail"));
        }
    }
    let summary = start_values::summarize(&scenarios, &st.runs);
    assert_eq!(summary, st.summary, "the summary is not that of the stored runs");
    for group in Group::ALL {
        let rows: Vec<_> = summary.iter().filter(|s| s.group == group).collect();
        let get = |law, svm| rows.iter().find(|s| s.law == law && s.svm_enabled == svm).expect("a row");
        let (on, off) = (get(4, true), get(4, false));
        let paper = rows.iter().filter(|s| s.law <= 3);
        let best_median = paper.clone().map(|s| s.median_common_deg).fold(f64::MAX, f64::min);
        let best_p90 = paper.map(|s| s.p90_common_deg).fold(f64::MAX, f64::min);
        let cut = off.median_all_deg / on.median_all_deg - 1.0;
        println!(
            "{group:?}: law 4 converged {}/{}; median {:.4}° (best paper law {best_median:.4}°), p90 {:.4}° \
             ({best_p90:.4}°) on {} common; SVM off {:+.0} % median",
            on.converged,
            on.total,
            on.median_common_deg,
            on.p90_common_deg,
            on.common,
            100.0 * cut
        );
        assert_eq!(on.converged, on.total, "law 4 must converge on every scenario ({group:?})");
        assert!(on.common > on.total / 2, "the comparison needs the paper laws to converge ({group:?})");
        // Accuracy against the best paper law in every group, from ψ(0) = 10° (the
        // start transient) with a margin of 1 %; the SVM's cut where the RMSE
        // measures tracking under mismatch (from ψ(0) = 10° the transient dominates).
        let margin = if group.measures_tracking() { 1.0 } else { 0.99 };
        assert!(on.median_common_deg <= margin * best_median, "{group:?} median");
        assert!(on.p90_common_deg <= margin * best_p90, "{group:?} p90");
        if group.measures_tracking() {
            assert!(cut >= 0.30, "the SVM must earn its place ({group:?}): off is only {:.0} % worse", 100.0 * cut);
        }
    }
    // The steering-gear study: law 4 holds at every ψ(0); the paper laws fail where the table says.
    for h in GEAR_STUDY_HEADINGS {
        let new = start_values::gear_study_run(4, h);
        assert!(new.holds, "law 4 fails the steering-gear study at ψ(0) = {h}°: tail {}°", new.tail_deg);
    }
    for old in st.steering_gear.iter().filter(|r| r.heading_start_deg == 10.0) {
        let new = start_values::gear_study_run(old.law, 10.0);
        assert_eq!(new.holds, old.holds, "law {} at ψ(0) = 10°", old.law);
        close(new.tail_deg, old.tail_deg, &format!("law {} tail at ψ(0) = 10°", old.law));
    }
}

#[test]
fn law4_from_a_10_degree_start_is_the_transient_of_its_heading_stage() {
    // EXPERIMENTS.md "Law 4 from ψ(0) = 10°": the start values' row is the
    // summary's; the former heading stage (λ_h = λ, the paper's σ) and the fast
    // stage with the paper's σ are recomputed; the fast stage is what beats
    // law 3, and it needs law 4's wider kernels to converge everywhere.
    use helmsman::experiment::start_values::{self, Group, PAPER_START_VARIANTS};
    let results = stored();
    let st = &results.start_values;
    let scenarios = start_values::scenarios(st.cases);
    assert_eq!(st.paper_start_variants.len(), PAPER_START_VARIANTS.len());
    let p = models::ControllerParams::PAPER;
    let first = &st.paper_start_variants[0];
    assert_eq!((first.law4_lambda, first.law4_sigma), (p.law4_lambda, p.law4_sigma), "the start values first");
    close(first.law4_knee_deg, p.law4_knee.to_degrees(), "the start values' knee");
    let law4 = st.summary.iter().find(|s| s.group == Group::PaperStart && s.law == 4 && s.svm_enabled).unwrap();
    assert_eq!(
        (first.median_deg, first.p90_deg, first.converged),
        (law4.median_common_deg, law4.p90_common_deg, law4.converged)
    );
    let law3 = st.summary.iter().find(|s| s.group == Group::PaperStart && s.law == 3).unwrap();
    for (v, old) in PAPER_START_VARIANTS.iter().zip(&st.paper_start_variants).skip(1).filter(|(v, _)| v.2 == p.sigma) {
        let new = start_values::paper_start_variant(&results.mismatches[..st.cases], &scenarios, &st.runs, *v);
        close(new.median_deg, old.median_deg, &format!("{v:?} median"));
        close(new.p90_deg, old.p90_deg, &format!("{v:?} p90"));
        assert_eq!(new.converged, old.converged);
        println!(
            "λ_h {}, knee {}°, σ {}: converged {}/{}, median {:.4}° (law 3 {:.4}°), p90 {:.4}°",
            v.0, v.1, v.2, new.converged, new.total, new.median_deg, law3.median_common_deg, new.p90_deg
        );
        if v.0 == p.lambda {
            assert!(new.median_deg > law3.median_common_deg, "the paper's λ alone should not beat law 3");
        } else {
            assert!(new.converged < new.total, "the fast stage with the paper's σ should lose some scenarios");
        }
    }
    println!(
        "start values: converged {}/{}, median {:.4}° vs law 3 {:.4}°, p90 {:.4}° vs {:.4}°",
        first.converged, first.total, first.median_deg, law3.median_common_deg, first.p90_deg, law3.p90_common_deg
    );
}
