//! The metrics of SPEC.md section 5 on sampled runs: E_ss, OS, t_s, t_rec, M_p, U_ms.
//! Angles are reported in degrees (like Table 2), times in seconds, U_ms in V^2.

use serde::{Deserialize, Serialize};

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

/// The six metrics of Table 2 alone (what `Metrics` reports besides the per-event lists),
/// computed without allocating: what the loop FMU's metric outputs show at every step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Summary {
    /// RMS error, deg.
    pub e_ss: f64,
    /// Overshoot, deg.
    pub os: Option<f64>,
    /// Settling time, s.
    pub t_s: Option<f64>,
    /// Recovery time, s.
    pub t_rec: Option<f64>,
    /// Peak deviation after the disturbances, deg.
    pub m_p: Option<f64>,
    /// Mean of u^2, V^2.
    pub u_ms: f64,
}

/// What one segment contributes: a step's overshoot and settling time, or a disturbance's
/// peak deviation and recovery time (None: not back in the band).
enum Outcome {
    Step { os: f64, t_s: Option<f64> },
    Disturbance { m_p: f64, t_rec: Option<f64> },
}

/// One event's segment while its samples arrive: the samples from the event up to the next.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Segment {
    event: Event,
    /// The settling (step) or recovery (disturbance) band, set at the segment's first sample.
    band: f64,
    /// Largest signed (step) or absolute (disturbance) deviation so far.
    peak: f64,
    /// Whether any sample was outside the band, and whether the latest one is.
    any_outside: bool,
    last_outside: bool,
    /// Time of the sample right after the latest one outside the band.
    t_after_outside: f64,
    /// Samples in the segment so far.
    samples: usize,
}

/// The metrics of a run computed sample by sample, in time order, with memory that does not
/// grow with the run: what `fmu-build run` uses while it streams a run to disk, what the loop
/// FMU's metric outputs show, and what `compute` runs over a finished run (one
/// implementation, so all give the same bits).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Accumulator {
    events: Vec<Event>,
    /// Index of the next event whose segment has not started.
    next: usize,
    current: Option<Segment>,
    finished: Vec<Segment>,
    n: usize,
    sum_e2: f64,
    sum_u2: f64,
}

impl Accumulator {
    /// An empty run with the given events (in time order).
    pub fn new(events: &[Event]) -> Self {
        Accumulator {
            events: events.to_vec(),
            next: 0,
            current: None,
            finished: Vec::with_capacity(events.len()),
            n: 0,
            sum_e2: 0.0,
            sum_u2: 0.0,
        }
    }

    /// Samples taken so far.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether no sample was taken.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The sample at time `t`: reference `r`, angle `theta`, saturated output `u`.
    pub fn push(&mut self, t: f64, r: f64, theta: f64, u: f64) {
        self.n += 1;
        self.sum_e2 += (r - theta).powi(2);
        self.sum_u2 += u * u;
        // Sample times closer than TIME_TOL to an event belong to it; a later event's start
        // ends the current segment (an event with no sample of its own is skipped).
        while self.events.get(self.next).is_some_and(|e| t >= e.time() - TIME_TOL) {
            let event = self.events[self.next];
            self.next += 1;
            // A segment without a sample of its own (two events at one instant) is dropped.
            if let Some(done) = self.current.take().filter(|s| s.samples > 0) {
                self.finished.push(done);
            }
            let band = match event {
                Event::Step { to, .. } => BAND * to.abs(),
                Event::Disturbance { .. } => BAND * r.abs(),
            };
            let peak = match event {
                Event::Step { .. } => f64::NEG_INFINITY,
                Event::Disturbance { .. } => 0.0,
            };
            self.current = Some(Segment {
                event,
                band,
                peak,
                any_outside: false,
                last_outside: false,
                t_after_outside: 0.0,
                samples: 0,
            });
        }
        let Some(seg) = self.current.as_mut() else { return };
        seg.samples += 1;
        if seg.last_outside {
            seg.t_after_outside = t;
        }
        let dev = theta - r;
        seg.peak = match seg.event {
            Event::Step { from, to, .. } => seg.peak.max(dev * (to - from).signum()),
            Event::Disturbance { .. } => seg.peak.max(dev.abs()),
        };
        seg.last_outside = dev.abs() > seg.band;
        seg.any_outside |= seg.last_outside;
    }

    /// What each segment so far contributes, in time order.
    fn outcomes(&self) -> impl Iterator<Item = Outcome> + '_ {
        self.finished.iter().chain(self.current.as_ref()).map(|seg| {
            let into_band = if !seg.any_outside {
                Some(0.0)
            } else if seg.last_outside {
                None
            } else {
                Some(seg.t_after_outside - seg.event.time())
            };
            match seg.event {
                Event::Step { .. } => Outcome::Step { os: seg.peak.max(0.0).to_degrees(), t_s: into_band },
                Event::Disturbance { .. } => Outcome::Disturbance { m_p: seg.peak.to_degrees(), t_rec: into_band },
            }
        })
    }

    /// E_ss and U_ms of the samples so far.
    fn rms(&self) -> (f64, f64) {
        let n = self.n.max(1) as f64;
        ((self.sum_e2 / n).sqrt().to_degrees(), self.sum_u2 / n)
    }

    /// The metrics of the samples so far (the run may be cut short: a partial run's metrics
    /// cover what was measured).
    pub fn metrics(&self) -> Metrics {
        let (e_ss, u_ms) = self.rms();
        let (mut os_each, mut t_s_each, mut t_rec_each, mut m_p_each) = (vec![], vec![], vec![], vec![]);
        for outcome in self.outcomes() {
            match outcome {
                Outcome::Step { os, t_s } => {
                    os_each.push(os);
                    t_s_each.push(t_s);
                }
                Outcome::Disturbance { m_p, t_rec } => {
                    t_rec_each.push(t_rec);
                    m_p_each.push(m_p);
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

    /// The six metrics of the samples so far, as `metrics` gives them, without allocating.
    pub fn summary(&self) -> Summary {
        let (e_ss, u_ms) = self.rms();
        let mut s = Summary { e_ss, u_ms, ..Summary::default() };
        // The same folds as `metrics`: the largest, and None for a time when any is None.
        let (mut t_s, mut t_rec) = (Largest::default(), Largest::default());
        for outcome in self.outcomes() {
            match outcome {
                Outcome::Step { os, t_s: t } => {
                    s.os = Some(s.os.map_or(os, |a| a.max(os)));
                    t_s.push(t);
                }
                Outcome::Disturbance { m_p, t_rec: t } => {
                    s.m_p = Some(s.m_p.map_or(m_p, |a| a.max(m_p)));
                    t_rec.push(t);
                }
            }
        }
        s.t_s = t_s.get();
        s.t_rec = t_rec.get();
        s
    }
}

/// `largest` as a fold (the same operations in the same order, so the same bits, NaN
/// included): None when empty or when any value is None. Outer None: nothing seen yet.
#[derive(Default)]
struct Largest(Option<Option<f64>>);

impl Largest {
    fn push(&mut self, x: Option<f64>) {
        self.0 = Some(match self.0 {
            None => x.map(|b| f64::NEG_INFINITY.max(b)),
            Some(acc) => acc.zip(x).map(|(a, b)| a.max(b)),
        });
    }

    fn get(&self) -> Option<f64> {
        self.0.flatten()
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
    let mut acc = Accumulator::new(events);
    for k in 0..s.t.len() {
        acc.push(s.t[k], s.r[k], s.theta[k], s.u[k]);
    }
    acc.metrics()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Scenario, ScenarioId};

    /// The summary is the metrics' six values, bit for bit, at every sample of a run with
    /// steps, disturbances, a segment that never settles and one that does.
    #[test]
    fn the_summary_equals_the_metrics_at_every_sample() {
        for id in ScenarioId::ALL {
            let events = Scenario::new(*id).events();
            let mut acc = Accumulator::new(&events);
            for k in 0..30_000 {
                let t = k as f64 * 0.002;
                let r = Scenario::new(*id).reference(t);
                let theta = r * (1.0 - (-t / 3.0).exp()) + 0.01 * (t * 7.0).sin();
                acc.push(t, r, theta, (t * 3.0).cos());
                if k % 997 == 0 || k == 29_999 {
                    let (m, s) = (acc.metrics(), acc.summary());
                    let bits = |x: Option<f64>| x.map(f64::to_bits);
                    assert_eq!(m.e_ss.to_bits(), s.e_ss.to_bits(), "{id:?} {k}");
                    assert_eq!(m.u_ms.to_bits(), s.u_ms.to_bits(), "{id:?} {k}");
                    assert_eq!(bits(m.os), bits(s.os), "{id:?} {k}");
                    assert_eq!(bits(m.t_s), bits(s.t_s), "{id:?} {k}");
                    assert_eq!(bits(m.t_rec), bits(s.t_rec), "{id:?} {k}");
                    assert_eq!(bits(m.m_p), bits(s.m_p), "{id:?} {k}");
                }
            }
        }
        assert_eq!(Accumulator::new(&[]).summary().t_s, None);
    }
}
