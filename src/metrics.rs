//! The metrics of SPEC.md section 5 on sampled runs: E_ss, OS, t_s, t_rec, M_p, U_ms.
//! Angles are reported in degrees (like Table 2), times in seconds, U_ms in V^2.

use serde::Serialize;

use crate::scenario::Event;

/// The 2 % band of the settling and recovery times.
pub const BAND: f64 = 0.02;

/// Sample times closer than this to an event belong to it (masters accumulate time).
const TIME_TOL: f64 = 1e-9;

/// One run's samples t_k = k T: reference, angle and saturated controller output.
#[derive(Debug, Clone, Copy)]
pub struct Samples<'a> {
    /// Times, s.
    pub t: &'a [f64],
    /// Reference (noise-free), rad.
    pub r: &'a [f64],
    /// Angle, rad.
    pub theta: &'a [f64],
    /// Controller output, V (disturbance pulses not included).
    pub u: &'a [f64],
}

/// Every metric of one run; `None` where the quantity is not settled (or not defined).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of e = r - theta over the whole run, deg.
    pub e_ss: f64,
    /// Overshoot, deg: the largest over the reference steps.
    pub os: Option<f64>,
    /// 2 % settling time after the steps, s: the largest; None if a step never settles.
    pub t_s: Option<f64>,
    /// 2 % recovery time after the disturbances, s: the largest; None if one never recovers.
    pub t_rec: Option<f64>,
    /// Peak deviation after the disturbances, deg: the largest.
    pub m_p: Option<f64>,
    /// Mean of u^2, V^2.
    pub u_ms: f64,
    /// Overshoot of each step, deg.
    pub os_each: Vec<f64>,
    /// Settling time of each step, s.
    pub t_s_each: Vec<Option<f64>>,
    /// Recovery time of each disturbance, s.
    pub t_rec_each: Vec<Option<f64>>,
    /// Peak deviation after each disturbance, deg.
    pub m_p_each: Vec<f64>,
}

/// Index range [start, end) of the samples from `events[i]` up to the next event.
fn segment(s: &Samples, events: &[Event], i: usize) -> (usize, usize) {
    let from = events[i].time();
    let to = events.get(i + 1).map_or(f64::INFINITY, Event::time);
    let start = s.t.iter().position(|&t| t >= from - TIME_TOL).unwrap_or(s.t.len());
    let end = s.t.iter().position(|&t| t >= to - TIME_TOL).unwrap_or(s.t.len());
    (start, end.max(start))
}

/// Time from `t0` to the first sample after the last one outside the band in [start, end):
/// 0 if none is outside, None if the last sample is still outside.
fn time_into_band(s: &Samples, start: usize, end: usize, band: f64, t0: f64) -> Option<f64> {
    let outside = (start..end).rev().find(|&k| (s.theta[k] - s.r[k]).abs() > band);
    match outside {
        None => Some(0.0),
        Some(j) if j + 1 < end => Some(s.t[j + 1] - t0),
        Some(_) => None,
    }
}

fn largest(v: &[Option<f64>]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.iter().try_fold(f64::NEG_INFINITY, |acc, x| x.map(|x| acc.max(x)))
}

/// Computes every metric of a run with the given events (in time order).
pub fn compute(s: &Samples, events: &[Event]) -> Metrics {
    let n = s.t.len().max(1) as f64;
    let e_ss = (s.r.iter().zip(s.theta).map(|(r, th)| (r - th).powi(2)).sum::<f64>() / n).sqrt().to_degrees();
    let u_ms = s.u.iter().map(|u| u * u).sum::<f64>() / n;
    let (mut os_each, mut t_s_each, mut t_rec_each, mut m_p_each) = (vec![], vec![], vec![], vec![]);
    for (i, ev) in events.iter().enumerate() {
        let (a, b) = segment(s, events, i);
        if a >= b {
            continue;
        }
        match *ev {
            Event::Step { t, from, to } => {
                let sign = (to - from).signum();
                let peak = (a..b).map(|k| (s.theta[k] - s.r[k]) * sign).fold(f64::NEG_INFINITY, f64::max);
                os_each.push(peak.max(0.0).to_degrees());
                t_s_each.push(time_into_band(s, a, b, BAND * to.abs(), t));
            }
            Event::Disturbance { t } => {
                let band = BAND * s.r[a].abs();
                t_rec_each.push(time_into_band(s, a, b, band, t));
                let peak = (a..b).map(|k| (s.theta[k] - s.r[k]).abs()).fold(0.0, f64::max);
                m_p_each.push(peak.to_degrees());
            }
        }
    }
    Metrics {
        e_ss,
        os: os_each.iter().copied().reduce(f64::max),
        t_s: largest(&t_s_each),
        t_rec: largest(&t_rec_each),
        m_p: m_p_each.iter().copied().reduce(f64::max),
        u_ms,
        os_each,
        t_s_each,
        t_rec_each,
        m_p_each,
    }
}
