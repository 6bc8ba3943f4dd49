//! The arm's landing after a run: the experiment's last reference ramps down to 0 (the arm's
//! rest) at a set rate and is held there a while before the motors stop, so a rig run ends
//! with the arm down instead of dropping it from the set angle. The landing's rows go to a
//! CSV of their own (`<scenario>/<controller>.landing.csv`), outside the experiment's metrics.

use serde_json::{json, Value};

use super::STEP;

/// The band around 0 within which the arm counts as landed when the motors stop, rad (3 deg:
/// a fall from there is a few degrees of swing, where one from the set angle is tens).
pub const LANDED_BAND: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// How a run lands (`--land-rate`, `--land-hold`, `--land-timeout`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landing {
    /// The reference's rate towards 0, rad/s (> 0).
    pub rate: f64,
    /// How long the arm stays within `LANDED_BAND` of 0, once the ramp is done, before the
    /// motors stop, s.
    pub hold: f64,
    /// The longest wait after the ramp for the arm to land and be held, s: the motors stop
    /// then, wherever the arm is.
    pub timeout: f64,
}

impl Landing {
    /// The ramp's steps from a last reference of `from` rad.
    pub fn ramp_steps(&self, from: f64) -> usize {
        (from.abs() / self.rate / STEP - 1e-9).ceil().max(0.0) as usize
    }

    /// The most steps the landing takes from `from`: the ramp, then the longest wait.
    pub fn max_steps(&self, from: f64) -> usize {
        self.ramp_steps(from) + (self.timeout / STEP).round() as usize
    }

    /// The steps the arm must stay within the band.
    pub fn hold_steps(&self) -> usize {
        (self.hold / STEP).round() as usize
    }

    /// The reference, its rate and its acceleration `j` steps after the experiment's end.
    pub fn reference(&self, from: f64, j: usize) -> [f64; 3] {
        let left = (from.abs() - self.rate * j as f64 * STEP).max(0.0);
        let sign = from.signum();
        let rate = if left > 0.0 { -sign * self.rate } else { 0.0 };
        [sign * left, rate, 0.0]
    }

    /// The settings as run.json keeps them.
    pub fn json(&self) -> Value {
        json!({
            "rate_deg_s": self.rate.to_degrees(), "rate_rad_s": self.rate, "hold_s": self.hold, "timeout_s": self.timeout,
        })
    }

    /// The settings from run.json (None: no landing).
    pub fn from_json(v: &Value) -> Option<Landing> {
        Some(Landing {
            rate: v["rate_rad_s"].as_f64()?,
            hold: v["hold_s"].as_f64()?,
            timeout: v["timeout_s"].as_f64()?,
        })
    }
}

/// Counts the steps after the ramp during which the arm has stayed within the band: the
/// landing is over once they reach the hold.
#[derive(Debug, Clone, Copy)]
pub struct Touchdown {
    ramp: usize,
    hold: usize,
    /// Consecutive steps within the band so far.
    pub within: usize,
}

impl Touchdown {
    /// For a landing from `from`.
    pub fn new(landing: &Landing, from: f64) -> Touchdown {
        Touchdown { ramp: landing.ramp_steps(from), hold: landing.hold_steps(), within: 0 }
    }

    /// After the landing's step `j` (1 the first), with the arm at `theta`: whether it is over.
    pub fn landed_after(&mut self, j: usize, theta: f64) -> bool {
        self.within = if theta.abs() <= LANDED_BAND { self.within + 1 } else { 0 };
        j >= self.ramp && self.within > self.hold
    }
}

/// How a run's landing went, as its record keeps it.
#[derive(Debug, Clone, PartialEq)]
pub struct Landed {
    /// The settings.
    pub landing: Landing,
    /// The experiment's last reference, where the ramp started, rad.
    pub from: f64,
    /// Steps that ran.
    pub done: usize,
    /// The last steps during which the arm stayed within the band.
    pub within: usize,
    /// theta at the landing's last row, when the motors stopped, rad.
    pub theta_end: f64,
    /// The simulated time of that row, s.
    pub t_end: f64,
    /// The experiment's end, s.
    pub t_start: f64,
    /// What cut the landing short, if anything, and whether it was a stop request.
    pub cut: Option<(String, bool)>,
    /// The landing's CSV, relative to the run's folder.
    pub csv: String,
}

impl Landed {
    /// Whether the arm was within `LANDED_BAND` of 0 when the motors stopped.
    pub fn landed(&self) -> bool {
        self.theta_end.abs() <= LANDED_BAND
    }

    /// Whether the landing ran to its end (the hold, or the longest wait), uncut.
    pub fn timed_out(&self) -> bool {
        self.cut.is_none() && self.within <= self.landing.hold_steps()
    }

    /// The record's JSON (the run's `<controller>.run.json` and metrics.json).
    pub fn json(&self) -> Value {
        json!({
            "rate_deg_s": self.landing.rate.to_degrees(),
            "rate_rad_s": self.landing.rate,
            "hold_s": self.landing.hold,
            "timeout_s": self.landing.timeout,
            "from_deg": self.from.to_degrees(),
            "from_rad": self.from,
            "steps": self.done,
            "steps_within_band": self.within,
            "band_deg": LANDED_BAND.to_degrees(),
            "theta_end_deg": self.theta_end.to_degrees(),
            "theta_end_rad": self.theta_end,
            "t_start": self.t_start,
            "t_end": self.t_end,
            "landed": self.landed(),
            "cut": self.cut.as_ref().map(|(why, _)| why),
            "cut_by_request": self.cut.as_ref().map(|(_, r)| r),
            "csv": self.csv,
        })
    }

    /// The record from its JSON.
    pub fn from_json(v: &Value) -> Option<Landed> {
        let num = |k: &str| v[k].as_f64();
        Some(Landed {
            landing: Landing::from_json(v)?,
            from: num("from_rad")?,
            done: v["steps"].as_u64()? as usize,
            within: v["steps_within_band"].as_u64()? as usize,
            theta_end: num("theta_end_rad")?,
            t_start: num("t_start")?,
            t_end: num("t_end")?,
            cut: v["cut"].as_str().map(|w| (w.to_string(), v["cut_by_request"].as_bool().unwrap_or(false))),
            csv: v["csv"].as_str()?.to_string(),
        })
    }

    /// The report's sentence for the run labelled `label`, from the record's numbers.
    pub fn words(&self, label: &str) -> String {
        let g = |x: f64| crate::claims::g(x, 3);
        let ramp = format!(
            "theta_ref ramped from {} deg to 0 at {} deg/s ({} s)",
            g(self.from.to_degrees()),
            g(self.landing.rate.to_degrees()),
            g(self.landing.ramp_steps(self.from) as f64 * STEP)
        );
        let band = g(LANDED_BAND.to_degrees());
        let end = format!(
            "theta was {} deg when the motors stopped at t = {:.3} s, {} s after the experiment",
            g(self.theta_end.to_degrees()),
            self.t_end,
            g(self.t_end - self.t_start)
        );
        let rows = format!("its {} rows are in {}, outside the metrics", self.done, self.csv);
        let within = g(self.within as f64 * STEP);
        match &self.cut {
            Some((why, _)) => format!(
                "{label}: the LANDING WAS CUT SHORT ({why}): {end}, and the arm fell from there ({ramp} was \
                 planned); {rows}"
            ),
            None if !self.timed_out() => format!(
                "{label}: landed before the motors stopped: {ramp}, and the arm stayed within {band} deg of rest for \
                 {within} s; {end}; {rows}"
            ),
            None if self.landed() => format!(
                "{label}: landed only at the end of the longest wait (--land-timeout {} s after the ramp): {ramp}, \
                 and the arm was within {band} deg of rest for the last {within} s only (not the {} s hold); {end}; \
                 {rows}",
                g(self.landing.timeout),
                g(self.landing.hold)
            ),
            None => format!(
                "{label}: NOT LANDED when the motors stopped: {ramp}, and after the longest wait (--land-timeout {} s \
                 after the ramp) {end}, beyond {band} deg of rest: the arm fell from there; {rows}",
                g(self.landing.timeout)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn landing() -> Landing {
        Landing { rate: 10f64.to_radians(), hold: 2.0, timeout: 30.0 }
    }

    #[test]
    fn the_reference_ramps_to_zero_and_stays() {
        let l = landing();
        let from = 60f64.to_radians();
        let ramp = l.ramp_steps(from);
        assert_eq!((ramp, l.max_steps(from), l.hold_steps()), (3000, 18000, 1000));
        let [r, rd, rdd] = l.reference(from, 1);
        assert!((r - (60.0 - 10.0 * STEP).to_radians()).abs() < 1e-12);
        assert!((rd + 10f64.to_radians()).abs() < 1e-12 && rdd == 0.0);
        assert_eq!(l.reference(from, ramp), [0.0, 0.0, 0.0]);
        assert_eq!(l.reference(from, ramp + 5000)[0], 0.0);
        // A negative reference lands upwards.
        let [r, rd, _] = l.reference(-from, 10);
        assert!(r < 0.0 && r > -from && rd > 0.0);
        assert_eq!(l.ramp_steps(0.0), 0);
    }

    #[test]
    fn the_landing_ends_after_the_hold_within_the_band() {
        let l = landing();
        let mut t = Touchdown::new(&l, 0.1);
        let ramp = l.ramp_steps(0.1);
        // Within the band during the ramp does not end it; a step outside restarts the count.
        let mut j = 0;
        while j < ramp {
            j += 1;
            assert!(!t.landed_after(j, 0.0));
        }
        assert!(!t.landed_after(j + 1, 0.2));
        let mut ended = None;
        for k in j + 2..j + 3000 {
            if t.landed_after(k, 0.01) {
                ended = Some(k);
                break;
            }
        }
        assert_eq!(ended, Some(j + 2 + l.hold_steps()));
    }

    #[test]
    fn the_record_reads_back_and_judges_the_end() {
        let l = Landed {
            landing: landing(),
            from: 1.0,
            done: 6000,
            within: 1001,
            theta_end: 0.01,
            t_start: 60.0,
            t_end: 72.0,
            cut: None,
            csv: "A/lqi.landing.csv".into(),
        };
        assert!(l.landed() && !l.timed_out());
        let back = Landed::from_json(&l.json()).expect("reads back");
        assert_eq!(back, l, "exact: the rebuilt report quotes the same numbers");
        assert!(l.words("LQI").contains("landed before the motors stopped"), "{}", l.words("LQI"));
        let high = Landed { theta_end: 0.2, within: 0, ..l.clone() };
        assert!(!high.landed() && high.words("LQI").contains("NOT LANDED"));
        let late = Landed { within: 10, ..l.clone() };
        assert!(late.words("LQI").contains("landed only at the end of the longest wait"));
        let cut = Landed { cut: Some(("stopped by SIGINT".into(), true)), done: 10, ..l };
        let back = Landed::from_json(&cut.json()).expect("reads back");
        assert_eq!(back.cut, Some(("stopped by SIGINT".into(), true)));
        assert!(cut.words("LQI").contains("LANDING WAS CUT SHORT (stopped by SIGINT)"));
    }
}
