//! The CourseController's indications and off-heading alarm (issue 16 item 6,
//! IMO MSC.64(67) Annex 3 §3.3 and the off-heading alarm) through the FMI C
//! ABI: a closed loop of the CourseController and MarinerShip FMUs in which
//! each Boolean output rises and clears, the alarm's timing against its
//! delay, and its timer in the FMU state.

use fmi2::import::{Fmu, Instance};

const DEG: f64 = std::f64::consts::PI / 180.0;
/// Mariner's identified Nomoto model (`helmsman identify`, README).
const MARINER_KTA: [f64; 3] = [0.10942, 64.45, 15693.0];

fn open(id: &str) -> Fmu {
    Fmu::open(helmsman::fmus::path(id).unwrap()).unwrap_or_else(|e| panic!("{id}: {e}"))
}

fn ready(fmu: &Fmu, setup: impl FnOnce(&mut Instance)) -> Instance {
    let mut i = fmu.instantiate("test", false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    setup(&mut i);
    i.exit_initialization_mode().unwrap();
    i
}

const INDICATIONS: [&str; 3] = ["rudder_limit_commanded", "rudder_limit_reached", "off_heading_alarm"];

fn indications(c: &mut Instance) -> [bool; 3] {
    INDICATIONS.map(|n| c.get_boolean_by_name(n).unwrap())
}

/// One sample of the controller with the given inputs: its command and indications.
fn sample(c: &mut Instance, psi_d: f64, psi: f64, r: f64, delta: f64) -> (f64, [bool; 3]) {
    for (name, v) in [("heading_desired", psi_d), ("heading", psi), ("yaw_rate", r), ("rudder_angle", delta)] {
        c.set_real_by_name(name, v).unwrap();
    }
    (c.get_real_by_name("rudder_command").unwrap(), indications(c))
}

#[test]
fn each_indication_rises_and_clears_in_a_course_change_of_the_mariner() {
    // PD (law 2) on the Mariner with a ±35°, 2.3 °/s gear and a raw 30° step
    // of ψ_d: full rudder at first (commanded and reached), 30° off course
    // for longer than the 30 s delay, settled within 1° by 88 s (EXPERIMENTS.md).
    let (ctl_fmu, ship_fmu) = (open("CourseController"), open("MarinerShip"));
    let mut ship = ready(&ship_fmu, |s| {
        s.set_real_by_name("rudder_limit", 35.0 * DEG).unwrap();
        s.set_real_by_name("rudder_rate_limit", 2.3 * DEG).unwrap();
    });
    let mut ctl = ready(&ctl_fmu, |c| {
        c.set_integer_by_name("law", 2).unwrap();
        for (name, v) in ["K", "T", "alpha"].iter().zip(MARINER_KTA) {
            c.set_real_by_name(name, v).unwrap();
        }
        c.set_boolean_by_name("command_limit_enabled", true).unwrap();
    });
    let (limit, delay) =
        (ctl.get_real_by_name("off_heading_limit").unwrap(), ctl.get_real_by_name("off_heading_delay").unwrap());
    assert_eq!((limit, delay), (5.0 * DEG, 30.0), "the start values the report cites");
    let (h, n) = (0.1, 8000);
    let target = 30.0 * DEG;
    // Rising and falling times of each indication.
    let mut rises: [Vec<f64>; 3] = Default::default();
    let mut falls: [Vec<f64>; 3] = Default::default();
    let mut prev = [false; 3];
    // Time of the first sample of the current excursion beyond the limit.
    let mut off_since: Option<f64> = None;
    for k in 0..=n {
        let t = k as f64 * h;
        let [psi, r, delta] = ["heading", "yaw_rate", "rudder_angle"].map(|n| ship.get_real_by_name(n).unwrap());
        let (cmd, now) = sample(&mut ctl, target, psi, r, delta);
        // Each indication is what its definition says of this sample.
        assert_eq!(now[0], cmd.abs() >= 35.0 * DEG, "commanded at t = {t}");
        assert_eq!(now[1], delta.abs() >= 0.999 * 35.0 * DEG, "reached at t = {t}");
        // The alarm: off for the delay (to a sample: the timer sums the steps).
        if (target - psi).abs() <= limit {
            off_since = None;
            assert!(!now[2], "alarm within the limit at t = {t}");
        } else {
            let since = *off_since.get_or_insert(t);
            if t - since > delay + 0.5 * h {
                assert!(now[2], "no alarm after {} s off heading at t = {t}", t - since);
            } else if t - since < delay - 0.5 * h {
                assert!(!now[2], "alarm after only {} s off heading at t = {t}", t - since);
            }
        }
        for j in 0..3 {
            if now[j] && !prev[j] {
                rises[j].push(t);
            }
            if !now[j] && prev[j] {
                falls[j].push(t);
            }
        }
        prev = now;
        if k < n {
            ship.set_real_by_name("rudder_command", cmd).unwrap();
            ctl.do_step(t, h, true).unwrap();
            ship.do_step(t, h, true).unwrap();
        }
    }
    for j in 0..3 {
        println!("{}: rises at {:?} s, clears at {:?} s", INDICATIONS[j], rises[j], falls[j]);
        assert!(!rises[j].is_empty(), "{} never rose", INDICATIONS[j]);
        assert!(!prev[j], "{} still on at the end", INDICATIONS[j]);
    }
    // Off course from t = 0: the alarm rises once the delay has passed (to a sample).
    assert!((rises[2][0] - delay).abs() < 1.5 * h, "alarm rose at {} s", rises[2][0]);
}

#[test]
fn the_alarm_timer_advances_only_in_do_step_and_lives_in_the_fmu_state() {
    let fmu = open("CourseController");
    let mut c = ready(&fmu, |c| {
        c.set_real_by_name("off_heading_delay", 1.0).unwrap();
    });
    let (off, on) = (10.0 * DEG, 0.0);
    let h = 0.25;
    // Setting and reading inputs without stepping never starts the timer.
    for _ in 0..10 {
        assert!(!sample(&mut c, off, 0.0, 0.0, 0.0).1[2]);
    }
    for k in 0..4 {
        c.do_step(k as f64 * h, h, true).unwrap();
    }
    // 1 s off heading: the alarm is on; within the limit it clears at once
    // (feedthrough), and comes back until a step sees the heading within.
    assert!(sample(&mut c, off, 0.0, 0.0, 0.0).1[2]);
    assert!(!sample(&mut c, on, 0.0, 0.0, 0.0).1[2]);
    assert!(sample(&mut c, off, 0.0, 0.0, 0.0).1[2]);
    sample(&mut c, on, 0.0, 0.0, 0.0);
    c.do_step(1.0, h, true).unwrap();
    assert!(!sample(&mut c, off, 0.0, 0.0, 0.0).1[2], "a step within the limit restarts the timer");

    // Half-way through a new excursion, save the state; the replay, in this
    // instance and from the serialized blob in a fresh one, raises the alarm
    // at the same sample.
    let mut t = 1.25;
    for _ in 0..2 {
        c.do_step(t, h, true).unwrap();
        t += h;
    }
    let state = c.get_fmu_state().unwrap();
    let bytes = c.serialize_fmu_state(&state).unwrap();
    let replay = |c: &mut Instance| -> Vec<bool> {
        (0..4)
            .map(|k| {
                let a = sample(c, off, 0.0, 0.0, 0.0).1[2];
                c.do_step(t + k as f64 * h, h, true).unwrap();
                a
            })
            .collect()
    };
    let original = replay(&mut c);
    assert_eq!(original, [false, false, true, true]);
    c.set_fmu_state(&state).unwrap();
    assert_eq!(replay(&mut c), original);
    let mut other = fmu.instantiate("other", false).unwrap();
    let s = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&s).unwrap();
    assert_eq!(replay(&mut other), original);
}
