//! Indications and the off-heading alarm of a heading control system (IMO
//! MSC.64(67) Annex 3 §3.3 "rudder angle limitation … indicate when the angle
//! of limitation has been commanded or reached", §5 "off-heading alarm";
//! tested by ISO 11674).
//!
//! Kept apart from the control laws: the indications are read from the
//! law's command and the inputs, and the alarm's only state, the time the
//! heading error has been beyond its limit, advances once per sample like
//! the tuning state (SPEC §8): outputs at t_k use the timer as of t_k, the
//! step to t_k + h then adds h if the error at t_k was beyond the limit.

use super::{ControllerInputs, ControllerParams};
use serde::{Deserialize, Serialize};

/// Share of `command_limit` at which a measured rudder angle counts as at
/// the limit: a gear at its stop reports the stop to round-off, and a
/// limit switch sits just before it.
const REACHED_SHARE: f64 = 0.999;

/// The three Boolean outputs of one sample t_k.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Indications {
    /// |δ_c| ≥ `command_limit`: the command is being clamped (with
    /// `command_limit_enabled`), or asks for the gear's stop (without).
    pub rudder_limit_commanded: bool,
    /// |δ| ≥ 0.999·`command_limit` for the measured rudder angle δ.
    pub rudder_limit_reached: bool,
    /// |ψ_d − ψ| > `off_heading_limit` now and at every sample of the last
    /// `off_heading_delay` seconds.
    pub off_heading_alarm: bool,
}

/// The alarm's state: how long the heading error has been beyond its limit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AlarmState {
    /// Time (s) over which every sample up to, not including, t_k had
    /// |e| > `off_heading_limit`; 0 after a sample within the limit.
    pub off_heading_time: f64,
}

fn off_heading(p: &ControllerParams, inp: &ControllerInputs) -> bool {
    (inp.heading_desired - inp.heading).abs() > p.off_heading_limit
}

impl AlarmState {
    /// The indications at t_k from the inputs, the law's (clamped) command
    /// δ_c(t_k) and the timer as of t_k; no mutation (direct feedthrough).
    pub fn indications(&self, p: &ControllerParams, inp: &ControllerInputs, rudder_command: f64) -> Indications {
        Indications {
            // The clamp gives exactly ±command_limit, so ≥ catches it.
            rudder_limit_commanded: rudder_command.abs() >= p.command_limit,
            rudder_limit_reached: inp.rudder_angle.abs() >= REACHED_SHARE * p.command_limit,
            off_heading_alarm: off_heading(p, inp) && self.off_heading_time >= p.off_heading_delay,
        }
    }

    /// Advances the timer over the sample period `ts` after the sample at
    /// t_k (the caller has checked `ts` and the inputs).
    pub fn advance(&mut self, p: &ControllerParams, inp: &ControllerInputs, ts: f64) {
        self.off_heading_time = if off_heading(p, inp) { self.off_heading_time + ts } else { 0.0 };
    }

    /// Refuses a timer that is negative or not finite (e.g. in a foreign saved state).
    pub fn validate(&self) -> Result<(), String> {
        let t = self.off_heading_time;
        if !t.is_finite() || t < 0.0 {
            return Err(format!("state off_heading_time = {t} must be finite and >= 0"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(e: f64, delta: f64) -> ControllerInputs {
        ControllerInputs { heading_desired: e, rudder_angle: delta, ..Default::default() }
    }

    #[test]
    fn off_heading_alarm_needs_the_delay_and_clears_at_once() {
        let p = ControllerParams::default();
        let (limit, delay) = (p.off_heading_limit, p.off_heading_delay);
        let ts = 0.5;
        let mut a = AlarmState::default();
        let off = at(1.5 * limit, 0.0);
        let mut first = None;
        for k in 0..200 {
            if a.indications(&p, &off, 0.0).off_heading_alarm {
                first.get_or_insert(k);
            }
            a.advance(&p, &off, ts);
        }
        // Beyond the limit from sample 0: the alarm is on from t = delay.
        assert_eq!(first, Some((delay / ts).round() as usize));
        // Within the limit (and just at it) it clears and the timer restarts.
        for e in [0.5 * limit, limit, -limit] {
            let inp = at(e, 0.0);
            assert!(!a.indications(&p, &inp, 0.0).off_heading_alarm);
        }
        a.advance(&p, &at(limit, 0.0), ts);
        assert_eq!(a.off_heading_time, 0.0);
        assert!(!a.indications(&p, &off, 0.0).off_heading_alarm, "a fresh excursion waits the delay again");
        // Either sign of error counts.
        let mut b = AlarmState::default();
        for _ in 0..=(delay / ts) as usize {
            b.advance(&p, &at(-1.5 * limit, 0.0), ts);
        }
        assert!(b.indications(&p, &at(-1.5 * limit, 0.0), 0.0).off_heading_alarm);
    }

    #[test]
    fn rudder_indications_follow_the_command_and_the_measured_angle() {
        let p = ControllerParams::default();
        let a = AlarmState::default();
        let lim = p.command_limit;
        let i = a.indications(&p, &at(0.0, 0.0), lim);
        assert!(i.rudder_limit_commanded && !i.rudder_limit_reached);
        let i = a.indications(&p, &at(0.0, -lim), -0.9 * lim);
        assert!(!i.rudder_limit_commanded && i.rudder_limit_reached);
        let i = a.indications(&p, &at(0.0, 0.99 * lim), 0.99 * lim);
        assert_eq!(i, Indications::default());
    }

    #[test]
    fn a_bad_timer_is_refused() {
        assert!(AlarmState::default().validate().is_ok());
        for t in [f64::NAN, -1.0, f64::INFINITY] {
            let err = AlarmState { off_heading_time: t }.validate().unwrap_err();
            assert!(err.contains("off_heading_time"), "{err}");
        }
    }
}
