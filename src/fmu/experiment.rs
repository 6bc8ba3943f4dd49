//! The checks of an experiment's times, the same in both standards: the start and stop time
//! (FMI 2.0's fmi2SetupExperiment, FMI 3.0's fmi3EnterInitializationMode) and each
//! communication step (FMI 2.0 section 4.2.2, FMI 3.0 section 4.2.1).

use crate::time::time_tolerance;

/// The stop time, if defined, after checking that both times are usable.
pub fn stop_time(start: f64, stop_defined: bool, stop: f64) -> Result<Option<f64>, String> {
    if !start.is_finite() {
        return Err(format!("startTime {start} is not finite"));
    }
    if !stop_defined {
        return Ok(None);
    }
    if stop.is_nan() || stop < start {
        return Err(format!("stopTime {stop} is before startTime {start}"));
    }
    Ok(Some(stop))
}

/// A step of `h` from `t` for an instance at time `now`: a finite, positive step from the end
/// of the previous one, not past the stop time.
#[inline]
pub fn check_step(now: f64, stop: Option<f64>, t: f64, h: f64) -> Result<(), String> {
    // Written as comparisons alone (NaN fails every one), which the per-step path runs
    // without branching: h in (0, MAX], t finite and within the tolerance of now, and t + h
    // within that of the stop time (+inf without one; t + h is then never NaN).
    let positive = h > 0.0 && h <= f64::MAX;
    let at_the_end = t.abs() <= f64::MAX && (t - now).abs() <= time_tolerance(now);
    let limit = match stop {
        Some(stop) => stop + time_tolerance(stop),
        None => f64::INFINITY,
    };
    if positive & at_the_end & (t + h <= limit) {
        Ok(())
    } else {
        Err(step_refusal(now, stop, t, h))
    }
}

/// Why a step is refused, the first rule it breaks (the slow path, kept out of every step).
#[cold]
#[inline(never)]
fn step_refusal(now: f64, stop: Option<f64>, t: f64, h: f64) -> String {
    if !h.is_finite() || h <= 0.0 {
        return format!("communicationStepSize must be finite and > 0, got {h}");
    }
    if !t.is_finite() || (t - now).abs() > time_tolerance(now) {
        return format!("currentCommunicationPoint {t} is not the end of the previous step ({now})");
    }
    match stop {
        Some(stop) => format!("a step to {} goes past stopTime {stop}", t + h),
        // Not reached: check_step calls this only when a rule is broken.
        None => format!("the step from {t} by {h} is refused"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rules as they read (the form before it was written as comparisons alone).
    fn as_the_rules_read(now: f64, stop: Option<f64>, t: f64, h: f64) -> bool {
        let positive = h.is_finite() && h > 0.0;
        let at_the_end = t.is_finite() && (t - now).abs() <= time_tolerance(now);
        let before_stop = stop.is_none_or(|stop| t + h <= stop + time_tolerance(stop));
        positive && at_the_end && before_stop
    }

    #[test]
    fn the_step_check_is_the_rules() {
        let special = [0.0, -0.0, 1e-300, 0.002, 1.0, 10.0, 1e9, f64::MAX, f64::NAN, f64::INFINITY];
        let values: Vec<f64> = special.iter().flat_map(|&x| [x, -x, x.next_up(), x.next_down()]).collect();
        for now in [0.0_f64, 0.002, 10.0, 1e6] {
            let near = [now, now + 0.5e-9, now + 2e-9, now - 0.5e-9, now * (1.0 + 2e-9), now.next_up()];
            for t in values.iter().chain(&near).copied() {
                for &h in &values {
                    for stop in [None, Some(now), Some(now + 0.002), Some(1e9), Some(f64::MAX)] {
                        assert_eq!(
                            check_step(now, stop, t, h).is_ok(),
                            as_the_rules_read(now, stop, t, h),
                            "now {now}, stop {stop:?}, t {t}, h {h}"
                        );
                    }
                }
            }
        }
    }
}
