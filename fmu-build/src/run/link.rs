//! The rig link judged: each rig run's figures (from its CSV's diagnostic columns) against
//! stated thresholds. A run whose link exceeded one is degraded: the console, the report and
//! the exit status say so, and the tables mark its rows, since its numbers may measure the
//! link as much as the controller.

use serde_json::{json, Value};

use super::signals::LinkFigures;

/// The thresholds, each a share of the run's frames or steps, in %, or a time.
pub const LOST_TELEMETRY_PCT: f64 = 1.0;
/// Bad frames the host received, % of the telemetry frames expected.
pub const CRC_ERRORS_PCT: f64 = 0.5;
/// Bad frames and lost bytes the rig counted, % of the commands sent (one per step).
pub const RIG_RX_ERRORS_PCT: f64 = 0.5;
/// Steps on a stale sample, % of the steps.
pub const STALE_STEPS_PCT: f64 = 1.0;
/// Steps that ended late, % of the steps.
pub const LATE_STEPS_PCT: f64 = 1.0;
/// The round trip's 99th percentile, s.
pub const RTT_P99_MAX: f64 = 0.010;

/// A run's link: its figures and the thresholds they exceeded.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The figures.
    pub figures: LinkFigures,
    /// Telemetry frames the run should have received.
    pub frames: f64,
    /// Each threshold exceeded, in words with its figure.
    pub exceeded: Vec<String>,
}

impl Verdict {
    /// Whether the link was degraded.
    pub fn degraded(&self) -> bool {
        !self.exceeded.is_empty()
    }

    /// As metrics.json's "link".
    pub fn json(&self) -> Value {
        let f = &self.figures;
        json!({
            "steps": f.steps, "telemetry_frames_expected": self.frames,
            "lost_telemetry": f.lost_telemetry, "crc_errors": f.crc_errors, "rig_rx_errors": f.rig_rx_errors,
            "stale_steps": f.stale_steps, "late_steps": f.late_steps,
            "rtt_p50_s": finite(f.rtt_p50), "rtt_p99_s": finite(f.rtt_p99),
            "verdict": if self.degraded() { "degraded" } else { "good" },
            "exceeded": self.exceeded,
            "thresholds": {
                "lost_telemetry_pct": LOST_TELEMETRY_PCT, "crc_errors_pct": CRC_ERRORS_PCT,
                "rig_rx_errors_pct": RIG_RX_ERRORS_PCT, "stale_steps_pct": STALE_STEPS_PCT,
                "late_steps_pct": LATE_STEPS_PCT, "rtt_p99_max_s": RTT_P99_MAX,
            },
        })
    }

    /// The figures in words.
    pub fn words(&self) -> String {
        let f = &self.figures;
        format!(
            "lost telemetry {} of {} frames ({:.2} %), host CRC errors {} ({:.2} %), rig rx errors {} ({:.2} %), stale \
             steps {} of {} ({:.2} %), late steps {} ({:.2} %), round trip p50 {:.2} ms, p99 {:.2} ms",
            f.lost_telemetry,
            self.frames,
            pct(f.lost_telemetry, self.frames),
            f.crc_errors,
            pct(f.crc_errors, self.frames),
            f.rig_rx_errors,
            pct(f.rig_rx_errors, f.steps as f64),
            f.stale_steps,
            f.steps,
            pct(f.stale_steps, f.steps as f64),
            f.late_steps,
            pct(f.late_steps, f.steps as f64),
            f.rtt_p50 * 1e3,
            f.rtt_p99 * 1e3
        )
    }
}

fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn pct(n: f64, of: f64) -> f64 {
    if of > 0.0 {
        100.0 * n / of
    } else {
        0.0
    }
}

/// Judges `f`, a run of `steps` at `step` s whose rig sends telemetry every `period` s.
pub fn judge(f: LinkFigures, step: f64, period: f64) -> Verdict {
    let frames = (f.steps as f64 * step / period.max(1e-6)).round();
    let steps = f.steps as f64;
    let mut exceeded = Vec::new();
    let mut check = |what: &str, n: f64, of: f64, limit: f64| {
        let p = pct(n, of);
        if p > limit {
            exceeded.push(format!("{what} {p:.2} % (limit {limit} %)"));
        }
    };
    check("lost telemetry", f.lost_telemetry, frames, LOST_TELEMETRY_PCT);
    check("host CRC errors", f.crc_errors, frames, CRC_ERRORS_PCT);
    check("rig rx errors", f.rig_rx_errors, steps, RIG_RX_ERRORS_PCT);
    check("stale steps", f.stale_steps, steps, STALE_STEPS_PCT);
    check("late steps", f.late_steps, steps, LATE_STEPS_PCT);
    if f.rtt_p99 > RTT_P99_MAX {
        exceeded.push(format!("round trip p99 {:.2} ms (limit {} ms)", f.rtt_p99 * 1e3, RTT_P99_MAX * 1e3));
    }
    Verdict { figures: f, frames, exceeded }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures(lost: f64, crc: f64, stale: f64) -> LinkFigures {
        LinkFigures {
            steps: 5000,
            lost_telemetry: lost,
            crc_errors: crc,
            rig_rx_errors: 0.0,
            stale_steps: stale,
            late_steps: 0.0,
            rtt_p50: 0.004,
            rtt_p99: 0.005,
        }
    }

    #[test]
    fn a_quarter_of_the_telemetry_lost_is_a_degraded_link() {
        // The run: 1252 frames lost, 1186 CRC errors, 46 stale steps in 5000.
        let v = judge(figures(1252.0, 1186.0, 46.0), 0.002, 0.002);
        assert!(v.degraded());
        assert_eq!(v.exceeded.len(), 2, "{:?}", v.exceeded);
        assert!(v.exceeded[0].starts_with("lost telemetry 25.04 %"));
        assert!(!judge(figures(3.0, 1.0, 5.0), 0.002, 0.002).degraded());
    }
}
