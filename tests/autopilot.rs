//! Issue 16's seaway, wave filter and turns (IMO MSC.64(67) Annex 3):
//! the ships' waves through the C ABI (seeded, independent of the
//! communication step, in the FMU state), the wave filter's cuts and the
//! rate-of-turn error recomputed and checked against their criteria and the
//! stored EXPERIMENTS.json, and the turning-radius example through the FMUs.

use fmi2::import::{Fmu, Instance};
use helmsman::experiment::autopilot::{self, AutopilotResults, TURN_CASES, turn, turn_meets, wave_row, wave_row_meets};
use helmsman::experiment::{Results, Ship};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn stored() -> AutopilotResults {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/EXPERIMENTS.json");
    let text = std::fs::read_to_string(path).expect("EXPERIMENTS.json (run `helmsman experiment`)");
    serde_json::from_str::<Results>(&text).expect("EXPERIMENTS.json parses").autopilot
}

fn close(a: f64, b: f64, what: &str) {
    let ok = (a == b) || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
    assert!(ok, "{what}: recomputed {a} vs stored {b}");
}

/// A ship FMU in a seaway (seed, compass noise) at a fixed rudder command.
fn ship_in_waves(fmu: &Fmu, seed: i32, waves: bool) -> Instance {
    let mut i = fmu.instantiate("sea", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_boolean_by_name("wave_enabled", waves).unwrap();
    i.set_integer_by_name("wave_seed", seed).unwrap();
    i.set_real_by_name("heading_noise", 0.05 * DEG).unwrap();
    i.exit_initialization_mode().unwrap();
    i.set_real_by_name("rudder_command", 5.0 * DEG).unwrap();
    i
}

/// (heading, heading_low_frequency, wave_heading, yaw_rate) now.
fn read(i: &mut Instance) -> [f64; 4] {
    ["heading", "heading_low_frequency", "wave_heading", "yaw_rate"].map(|n| i.get_real_by_name(n).unwrap())
}

#[test]
fn seeded_waves_through_the_c_abi_do_not_depend_on_the_communication_step() {
    for model in ["NomotoShip", "MarinerShip"] {
        let fmu = Fmu::open(helmsman::fmus::path(model).unwrap()).unwrap();
        let (mut fine, mut coarse, mut odd) =
            (ship_in_waves(&fmu, 7, true), ship_in_waves(&fmu, 7, true), ship_in_waves(&fmu, 7, true));
        let mut other_seed = ship_in_waves(&fmu, 8, true);
        let pattern = [0.003, 0.017, 0.25, 1.0, 0.03, 0.7]; // 2 s
        let (mut t_fine, mut t_odd, mut worst_wave, mut worst_heading) = (0.0, 0.0, 0.0_f64, 0.0_f64);
        let mut moved = 0.0_f64;
        for cycle in 1..=30 {
            let t = cycle as f64 * 2.0;
            for _ in 0..40 {
                fine.do_step(t_fine, 0.05, true).unwrap();
                t_fine += 0.05;
            }
            coarse.do_step(t - 2.0, 2.0, true).unwrap();
            other_seed.do_step(t - 2.0, 2.0, true).unwrap();
            for h in pattern {
                odd.do_step(t_odd, h, true).unwrap();
                t_odd += h;
            }
            let (a, b, c) = (read(&mut fine), read(&mut coarse), read(&mut odd));
            // Whole grid steps: the seaway is the same sequence of operations.
            assert_eq!(a[2].to_bits(), b[2].to_bits(), "{model} t = {t}: wave heading");
            worst_wave = worst_wave.max((a[2] - c[2]).abs());
            // The ship's RK4 on other sub-steps differs by round-off only.
            worst_heading = worst_heading.max((a[0] - b[0]).abs()).max((a[0] - c[0]).abs());
            moved = moved.max(a[2].abs());
            let d = read(&mut other_seed);
            assert_ne!(a[2], d[2], "{model}: another seed, another sea");
            // heading = ψ + ψ_w + v, the sensor noise of 0.05° on top.
            assert!((a[0] - a[1] - a[2]).abs() < 0.3 * DEG, "{model}: noise beyond 6σ");
        }
        println!("{model}: irregular vs 0.05 s steps: wave {worst_wave:e} rad, heading {worst_heading:e} rad");
        assert!(worst_wave < 1e-12 && worst_heading < 1e-9, "{model}");
        assert!(moved > 0.2 * DEG, "{model}: the sea must move the heading");
    }
}

#[test]
fn the_seaway_is_part_of_the_fmu_state_and_off_changes_nothing() {
    for model in ["NomotoShip", "MarinerShip"] {
        let fmu = Fmu::open(helmsman::fmus::path(model).unwrap()).unwrap();
        let mut i = ship_in_waves(&fmu, 3, true);
        let mut t = 0.0;
        for _ in 0..300 {
            i.do_step(t, 0.1, true).unwrap();
            t += 0.1;
        }
        let state = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&state).unwrap();
        let run = |i: &mut Instance, t0: f64| {
            let mut out = Vec::new();
            for k in 0..200 {
                i.do_step(t0 + k as f64 * 0.1, 0.1, true).unwrap();
                out.push(read(i));
            }
            out
        };
        let first = run(&mut i, t);
        // A fresh instance restored from the serialized state continues alike.
        let mut j = ship_in_waves(&fmu, 3, true);
        let restored = j.deserialize_fmu_state(&bytes).unwrap();
        j.set_fmu_state(&restored).unwrap();
        assert_eq!(first, run(&mut j, t), "{model}: restored seaway");
        // Waves off (the start value) and no noise: the measurements are the ship's own.
        let mut calm = fmu.instantiate("calm", false).unwrap();
        calm.setup_experiment(None, 0.0, None).unwrap();
        calm.enter_initialization_mode().unwrap();
        calm.exit_initialization_mode().unwrap();
        calm.set_real_by_name("rudder_command", 5.0 * DEG).unwrap();
        for k in 0..500 {
            calm.do_step(k as f64 * 0.1, 0.1, true).unwrap();
            let [h, lf, w, _] = read(&mut calm);
            assert_eq!((h.to_bits(), w), (lf.to_bits(), 0.0), "{model}");
        }
    }
}

#[test]
fn bad_sea_parameters_are_refused_by_name() {
    let fmu = Fmu::open(helmsman::fmus::path("NomotoShip").unwrap()).unwrap();
    let mut i = fmu.instantiate("bad", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    assert!(i.set_real_by_name("wave_damping", 0.0).is_err());
    let mut i = fmu.instantiate("bad", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    assert!(i.set_real_by_name("heading_noise", -0.1).is_err());
    let ctrl = Fmu::open(helmsman::fmus::path("CourseController").unwrap()).unwrap();
    let mut c = ctrl.instantiate("bad", false).unwrap();
    c.setup_experiment(None, 0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    // A notch needs ζ_n > λ: refused as a joint check, the instance keeps its values.
    assert!(c.set_real_by_name("wave_filter_notch_damping", 0.05).is_err());
    // The derived gains (start value) need waves faster than the ship: ω₀·T > 1.
    let mut c = ctrl.instantiate("bad", false).unwrap();
    c.setup_experiment(None, 0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    assert!(c.get_boolean_by_name("wave_filter_derive_gains").unwrap());
    c.set_boolean_by_name("wave_filter_enabled", true).unwrap();
    assert!(c.set_real_by_name("T", 1.0).is_err());
    // With the gains as set, the same T is fine.
    let mut c = ctrl.instantiate("ok", false).unwrap();
    c.setup_experiment(None, 0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    c.set_boolean_by_name("wave_filter_enabled", true).unwrap();
    c.set_boolean_by_name("wave_filter_derive_gains", false).unwrap();
    c.set_real_by_name("T", 1.0).unwrap();
}

#[test]
fn the_wave_filter_halves_rudder_activity_without_losing_the_heading() {
    let stored = stored();
    let mut met = Vec::new();
    for (ship, law) in [(Ship::Nomoto, 1), (Ship::Nomoto, 2), (Ship::Mariner, 2), (Ship::Nomoto, 4), (Ship::Mariner, 4)]
    {
        let (row, _) = wave_row(ship, law, 1);
        let old = stored.waves.iter().find(|r| r.ship == ship && r.law == law).expect("stored wave row");
        let what = format!("{ship:?} law {law}");
        close(row.rudder_rate_cut, old.rudder_rate_cut, &format!("{what} rudder-rate cut"));
        close(row.mean_rudder_cut, old.mean_rudder_cut, &format!("{what} mean |δ| cut"));
        close(row.lf_error_change, old.lf_error_change, &format!("{what} LF error change"));
        println!(
            "{what}: RMS rudder rate −{:.0} %, mean |δ| −{:.0} %, LF heading error {:+.0} %",
            100.0 * row.rudder_rate_cut,
            100.0 * row.mean_rudder_cut,
            100.0 * row.lf_error_change
        );
        assert!(wave_row_meets(&row), "{what}: {row:?}");
        met.push(ship);
    }
    assert!(met.contains(&Ship::Nomoto) && met.contains(&Ship::Mariner), "on both ships");
    // The report's verdicts follow from its numbers.
    for r in &stored.waves {
        let again = wave_row_meets(r);
        assert_eq!(
            again,
            r.with.finished
                && r.without.finished
                && r.rudder_rate_cut >= 0.5
                && r.mean_rudder_cut >= 0.5
                && r.lf_error_change <= 0.2
        );
    }
}

#[test]
fn the_wave_filter_meets_the_criterion_in_every_sea_of_the_seed_study_for_pd_and_law4() {
    let stored = stored();
    let expected = autopilot::SEED_STUDY_LAWS.len() * autopilot::SEED_STUDY_SEEDS.count();
    assert_eq!(stored.wave_seeds.len(), expected);
    for (seed, row) in &stored.wave_seeds {
        assert!(wave_row_meets(row), "seed {seed}: {row:?}");
    }
    // One row recomputed: the stored numbers are this code's.
    let (seed, old) = stored.wave_seeds.iter().find(|(k, w)| *k == 3 && w.ship == Ship::Mariner && w.law == 4).unwrap();
    let (row, _) = wave_row(Ship::Mariner, 4, *seed);
    close(row.rudder_rate_cut, old.rudder_rate_cut, "Mariner law 4 seed 3 rudder-rate cut");
    close(row.with.lf_heading_rmse_deg, old.with.lf_heading_rmse_deg, "Mariner law 4 seed 3 LF error");
}

#[test]
fn turns_hold_the_preset_rate_within_five_percent_without_overshoot() {
    let stored = stored();
    assert_eq!(stored.turns.len(), TURN_CASES.len() * autopilot::LAWS.len() * autopilot::TURN_ANGLES.len());
    for (ship, mode) in TURN_CASES {
        for (law, angle) in [(2, 60.0), (2, 90.0), (4, 60.0), (4, 90.0)] {
            let (t, _) = turn(ship, mode, law, angle).unwrap();
            let old = stored
                .turns
                .iter()
                .find(|x| x.ship == ship && x.mode == mode && x.law == law && x.angle_deg == angle)
                .expect("stored turn");
            let what = format!("{ship:?} mode {mode} law {law} {angle}°");
            close(t.worst_rate_error.unwrap(), old.worst_rate_error.unwrap(), &what);
            close(t.overshoot_deg, old.overshoot_deg, &what);
            println!(
                "{what}: preset {:.3} °/s, achieved {:.4} °/s (worst {:.2} %), overshoot {:.3}°",
                t.preset_rate_deg_s,
                t.achieved_rate_deg_s.unwrap(),
                100.0 * t.worst_rate_error.unwrap(),
                t.overshoot_deg
            );
            assert!(turn_meets(&t), "{what}: {t:?}");
            if mode == 5 {
                let radius = t.achieved_radius_m.unwrap();
                assert!((radius / autopilot::MARINER_TURN_RADIUS - 1.0).abs() < 0.05, "{what}: radius {radius}");
            }
        }
    }
}

#[test]
fn the_turn_radius_example_through_the_fmus_is_the_in_process_run() {
    use helmsman::master::{FmuCache, System};
    use helmsman::scenario::Scenario;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mariner-turn-radius.toml");
    let scenario = Scenario::from_file(std::path::Path::new(path)).unwrap();
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    let mut sys = System::new(&scenario, &mut cache, &[]).unwrap();
    let col = sys.columns().iter().position(|c| c == "heading").expect("a heading column");
    let mut fmu_heading = Vec::new();
    sys.run(&[], |_, row| fmu_heading.push(row[col])).unwrap();
    let (t, samples) = turn(Ship::Mariner, 5, 2, 90.0).unwrap();
    assert_eq!(fmu_heading.len(), samples.len());
    let worst = fmu_heading.iter().zip(&samples).map(|(a, s)| (a - s.heading).abs()).fold(0.0, f64::max);
    println!(
        "mode 5, 90° through the FMUs vs in-process: max |Δψ| = {worst:e} rad; radius {:?} m",
        t.achieved_radius_m
    );
    assert!(worst < 1e-9);
    assert!(turn_meets(&t));
}

#[test]
fn the_wave_filter_example_through_the_fmus_is_the_in_process_run() {
    use helmsman::master::{FmuCache, System};
    use helmsman::scenario::Scenario;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/nomoto-waves.toml");
    let scenario = Scenario::from_file(std::path::Path::new(path)).unwrap();
    let mut cache = FmuCache::new(helmsman::fmus::dir());
    let mut sys = System::new(&scenario, &mut cache, &[]).unwrap();
    let heading = sys.columns().iter().position(|c| c == "heading").expect("a heading column");
    let rudder = sys.columns().iter().position(|c| c == "rudder_angle").expect("a rudder column");
    let mut rows = Vec::new();
    sys.run(&[], |_, row| rows.push((row[heading], row[rudder]))).unwrap();
    let (_, samples) = autopilot::wave_run(Ship::Nomoto, 2, true, 1);
    assert_eq!(rows.len(), samples.len());
    let worst = rows
        .iter()
        .zip(&samples)
        .map(|(a, s)| (a.0 - s.measured_heading).abs().max((a.1 - s.rudder_angle).abs()))
        .fold(0.0, f64::max);
    println!("waves + filter through the FMUs vs in-process: max difference {worst:e} rad");
    assert!(worst < 1e-9);
}

#[test]
fn law4_without_the_wave_filter_loses_its_heading_to_its_own_rate_budget_and_its_svm() {
    // The diagnosis EXPERIMENTS.md ("Law 4 in waves") gives: without the
    // filter, law 4 at its start values wanders on the NomotoShip; taking out
    // its SVM or its own 2 °/s rate budget each brings the LF heading error
    // down by more than half.
    use autopilot::{Law4Variant, law4_wave_row};
    let stored = stored();
    let mut lf = std::collections::HashMap::new();
    for v in Law4Variant::ALL {
        let row = law4_wave_row(Ship::Nomoto, v, 1);
        let old = stored.law4_waves.iter().find(|r| r.ship == Ship::Nomoto && r.variant == v).expect("stored row");
        close(row.without.lf_heading_rmse_deg, old.without.lf_heading_rmse_deg, &format!("{v:?} without"));
        close(row.with.rudder_rate_rms_deg_s, old.with.rudder_rate_rms_deg_s, &format!("{v:?} with"));
        println!(
            "NomotoShip law 4 {v:?}: LF {:.3}° → {:.3}°, RMS rate {:.3} → {:.3} °/s",
            row.without.lf_heading_rmse_deg,
            row.with.lf_heading_rmse_deg,
            row.without.rudder_rate_rms_deg_s,
            row.with.rudder_rate_rms_deg_s
        );
        lf.insert(v, row.without.lf_heading_rmse_deg);
    }
    let start = lf[&Law4Variant::StartValues];
    assert!(lf[&Law4Variant::SvmOff] < 0.5 * start && lf[&Law4Variant::NoRateBudget] < 0.5 * start, "{lf:?}");
    // With the filter every variant holds it, and keeps its rudder calm,
    // except with the calm-water learning rate: the reason law4_wave_eps1 exists.
    for r in &stored.law4_waves {
        let calm_rate = r.variant == Law4Variant::CalmLearningRate;
        assert!(r.with.lf_heading_rmse_deg < 6.0, "{r:?}");
        assert_eq!(r.with.rudder_rate_rms_deg_s > 0.5 * r.without.rudder_rate_rms_deg_s, calm_rate, "{r:?}");
    }
    // Its own rate budget is what saturates: at start values the RMS rudder rate sits at the filter's limit.
    let row = stored.waves.iter().find(|r| r.ship == Ship::Nomoto && r.law == 4).expect("law 4 row");
    assert!(row.without.rudder_rate_rms_deg_s > 0.9 * 2.0, "{row:?}");
}

#[test]
fn with_a_real_steering_gear_only_law4_holds_the_heading_in_waves() {
    // EXPERIMENTS.md: the NomotoShip of the wave study with the ±35°, 2.3 °/s
    // gear. The filtered runs of laws 1–3 lose the heading (LF error above
    // 5°); law 4 holds it, with its SVM and without.
    use autopilot::{GEAR_WAVE_CONTENDERS, gear_wave_row};
    let stored = stored();
    assert_eq!(stored.gear_waves.len(), GEAR_WAVE_CONTENDERS.len());
    for (law, svm) in GEAR_WAVE_CONTENDERS {
        let old = stored.gear_waves.iter().find(|g| g.law == law && g.svm_enabled == svm).expect("stored row");
        if law == 4 {
            let new = gear_wave_row(law, svm, 1);
            close(new.with.lf_heading_rmse_deg, old.with.lf_heading_rmse_deg, &format!("law {law} svm {svm}"));
            close(
                new.without.rudder_rate_rms_deg_s,
                old.without.rudder_rate_rms_deg_s,
                &format!("law {law} svm {svm}"),
            );
        }
        println!(
            "geared law {law} svm {svm}: LF {:.3}° → {:.3}°",
            old.without.lf_heading_rmse_deg, old.with.lf_heading_rmse_deg
        );
        assert_eq!(old.with.lf_heading_rmse_deg < 5.0, law == 4, "law {law} svm {svm}: {old:?}");
    }
}
