//! Conditions that recur step after step (stale telemetry, a clamped input): reported when
//! they first happen and then at most every `REPORT_EVERY` seconds of simulated time with
//! how often they happened since, counted in between, and summarised when the run ends, so
//! routine jitter informs instead of flooding the log.

/// Simulated seconds between two reports of the same condition.
pub const REPORT_EVERY: f64 = 5.0;

/// One recurring condition.
#[derive(Debug, Clone, Default)]
pub struct Repeated {
    /// How often in this run.
    pub count: u64,
    since_report: u64,
    /// The largest value seen (the oldest sample, the largest |u|).
    pub worst: f64,
    last_report: Option<f64>,
}

impl Repeated {
    /// The condition happened at simulated time `t` with `value`; Some(count since the last
    /// report, this one included) when it is to be reported now.
    pub fn note(&mut self, t: f64, value: f64) -> Option<u64> {
        self.count += 1;
        self.since_report += 1;
        self.worst = self.worst.max(value);
        let due = self.last_report.is_none_or(|last| t - last >= REPORT_EVERY);
        if !due {
            return None;
        }
        self.last_report = Some(t);
        Some(std::mem::take(&mut self.since_report))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reported_first_then_every_five_seconds_with_the_count_since() {
        let mut r = Repeated::default();
        let mut reports = vec![];
        for k in 0..6000 {
            let t = k as f64 * 0.002;
            if let Some(n) = r.note(t, t) {
                reports.push((k, n));
            }
        }
        assert_eq!(reports, vec![(0, 1), (2500, 2500), (5000, 2500)]);
        assert_eq!((r.count, r.since_report), (6000, 999));
        assert_eq!(r.worst, 5999.0 * 0.002);
    }
}
