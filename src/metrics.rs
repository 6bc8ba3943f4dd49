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

/// One event's segment while its samples arrive: the samples from the event up to the next.
#[derive(Debug, Clone, Copy)]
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
/// grow with the run: what `fmu-build run` uses while it streams a run to disk, and what
/// `compute` runs over a finished run (one implementation, so both give the same bits).
#[derive(Debug, Clone)]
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

    /// The metrics of the samples so far (the run may be cut short: a partial run's metrics
    /// cover what was measured).
    pub fn metrics(&self) -> Metrics {
        let n = self.n.max(1) as f64;
        let e_ss = (self.sum_e2 / n).sqrt().to_degrees();
        let u_ms = self.sum_u2 / n;
        let (mut os_each, mut t_s_each, mut t_rec_each, mut m_p_each) = (vec![], vec![], vec![], vec![]);
        for seg in self.finished.iter().chain(self.current.as_ref()) {
            let into_band = if !seg.any_outside {
                Some(0.0)
            } else if seg.last_outside {
                None
            } else {
                Some(seg.t_after_outside - seg.event.time())
            };
            match seg.event {
                Event::Step { .. } => {
                    os_each.push(seg.peak.max(0.0).to_degrees());
                    t_s_each.push(into_band);
                }
                Event::Disturbance { .. } => {
                    t_rec_each.push(into_band);
                    m_p_each.push(seg.peak.to_degrees());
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
