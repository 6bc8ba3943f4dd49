//! The search: the article's start point (and any given points, at their exact values), a
//! coarse global sample of the box (Halton points, shifted per replicate, evaluated in
//! parallel), then Nelder-Mead (argmin) from the `starts` best points, one after the other,
//! each on an equal share of what is left of one budget of k_max trials, all stopping at the
//! threshold. When the simplexes have converged before the budget is spent, Nelder-Mead
//! restarts (from the best point so far with a smaller simplex, and from the next points in
//! turn) until it is: every search that does not reach its threshold spends exactly k_max
//! trials (issue 36.1). One simplex at a time keeps a search reproducible: which trials a
//! budget shared by simultaneous simplexes ends on would depend on the scheduler.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::archives::shared;
use super::cost::{trial_for, Tuning, FAILED};
use super::space::{coarse_point, shift};
use crate::run::{Archives, RunOptions};

/// One co-simulation of the search.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Order of completion, from 0.
    pub index: usize,
    /// start, given, coarse, or nm-<n>.
    pub phase: String,
    /// The parameters (space::NAMES order).
    pub params: [f64; 8],
    /// J_e.
    pub cost: f64,
}

/// How the search is bounded.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Most trials in all (the article's k_max).
    pub k_max: usize,
    /// Coarse sample size.
    pub coarse: usize,
    /// Nelder-Mead searches run side by side.
    pub starts: usize,
    /// Stop when a trial's J_e reaches this; None: 0.01 J_e of the start (the article's rule).
    pub threshold: Option<f64>,
    /// The replicate whose shift moves the Halton points (`space::shift`); None: unshifted.
    pub replicate: Option<u64>,
}

/// What the search found.
pub struct Outcome {
    /// Every trial, in completion order.
    pub trials: Vec<Trial>,
    /// J_e at the start point.
    pub j0: f64,
    /// The threshold in use.
    pub threshold: f64,
    /// Why it stopped.
    pub stopped: String,
    /// Nelder-Mead runs after the first ones (to spend the budget).
    pub restarts: usize,
}

impl Outcome {
    /// The cheapest trial (of equals, the first by parameters: the order of completion of
    /// the parallel coarse sample is the scheduler's, so it decides nothing).
    pub fn best(&self) -> Option<&Trial> {
        self.trials.iter().min_by(|a, b| rank(a, b))
    }
}

/// Cost, then the parameters (lexicographically), so that a ranking never depends on the
/// order the parallel coarse sample completed in.
fn rank(a: &Trial, b: &Trial) -> std::cmp::Ordering {
    a.cost.total_cmp(&b.cost).then_with(|| {
        a.params
            .iter()
            .zip(&b.params)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    })
}

/// The shared record and budget of every search thread.
struct Recorder<'a> {
    base: &'a RunOptions,
    tuning: &'a Tuning,
    /// A bar shared with other searches (the study's): advanced by one per trial.
    shared: bool,
    trials: Mutex<Vec<Trial>>,
    k_max: usize,
    /// The current simplex's end: no trial past this count (at most k_max).
    cap: std::sync::atomic::AtomicUsize,
    threshold: Mutex<f64>,
    done: AtomicBool,
    bar: ProgressBar,
}

impl Recorder<'_> {
    /// Runs a trial at the point `x` of the unit box unless the budget is spent or the
    /// threshold reached (then None).
    fn evaluate(&self, archives: &Archives, x: &[f64], phase: &str) -> Option<f64> {
        self.evaluate_params(archives, self.tuning.space.params(x), phase)
    }

    /// As `evaluate`, at exact parameters (a given point may lie off the box: a term off).
    fn evaluate_params(&self, archives: &Archives, params: [f64; 8], phase: &str) -> Option<f64> {
        if self.spent() {
            return None;
        }
        let cost = trial_for(archives, self.base, self.tuning, &params);
        let mut t = self.trials.lock().ok()?;
        if t.len() >= self.limit() {
            return None;
        }
        let index = t.len();
        t.push(Trial { index, phase: phase.to_string(), params, cost });
        let best = t.iter().map(|t| t.cost).fold(f64::INFINITY, f64::min);
        if best <= self.threshold.lock().map(|v| *v).unwrap_or(0.0) {
            self.done.store(true, Ordering::SeqCst);
        }
        if self.shared {
            self.bar.inc(1);
        } else {
            self.bar.set_position(t.len() as u64);
            self.bar.set_message(format!("best J_e {best:.4e}"));
        }
        Some(cost)
    }

    /// The most trials the current phase may reach.
    fn limit(&self) -> usize {
        self.cap.load(Ordering::SeqCst).min(self.k_max)
    }

    /// Whether the current phase's budget is spent or the threshold reached.
    fn spent(&self) -> bool {
        self.done.load(Ordering::SeqCst) || self.trials.lock().map_or(true, |t| t.len() >= self.limit())
    }

    /// Trials so far.
    fn count(&self) -> usize {
        self.trials.lock().map_or(self.k_max, |t| t.len())
    }
}

/// argmin's view of a trial: a Nelder-Mead search over the unit box.
struct Problem<'a, 'r> {
    recorder: &'r Recorder<'a>,
    archives: Arc<Archives>,
    phase: String,
}

impl CostFunction for Problem<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        // Outside the box the search sees the clamped point's cost plus a penalty, so the
        // simplex is pushed back in instead of stalling on a flat face.
        let outside: f64 = x.iter().map(|v| (v - v.clamp(0.0, 1.0)).abs()).sum();
        // Past the budget or the threshold no co-simulation runs and the point costs FAILED.
        // (Not an Err: argmin's Nelder-Mead unwraps the costs of its initial simplex.) The
        // simplex then ends within max_iters cheap iterations; the record keeps the trials.
        Ok(self.recorder.evaluate(&self.archives, x, &self.phase).map_or(FAILED, |c| c * (1.0 + outside)))
    }
}

/// The initial simplex: x0 and one vertex per axis, `size` of the box away, turned inwards.
fn simplex(x0: &[f64], size: f64) -> Vec<Vec<f64>> {
    let mut s = vec![x0.to_vec()];
    for i in 0..x0.len() {
        let mut v = x0.to_vec();
        v[i] += if v[i] > 1.0 - size { -size } else { size };
        s.push(v);
    }
    s
}

/// One Nelder-Mead run from `x0` with a simplex of `size`, on the recorder's budget.
fn nelder_mead(
    rec: &Recorder<'_>,
    archives: Arc<Archives>,
    x0: Vec<f64>,
    size: f64,
    phase: String,
) -> Result<(), String> {
    let problem = Problem { recorder: rec, archives, phase };
    let solver = NelderMead::new(simplex(&x0, size)).with_sd_tolerance(1e-9).map_err(|e| e.to_string())?;
    // Every iteration costs at least one evaluation, so k_max iterations outlast the budget.
    let _ = Executor::new(problem, solver).configure(|s| s.max_iters(rec.k_max as u64)).run();
    Ok(())
}

/// Runs Section 4's search (LQ-RVI, all eight parameters, J_e) over `base`'s preset and RVI form.
pub fn search(base: &RunOptions, limits: Limits) -> Result<Outcome, String> {
    search_with(base, limits, &Tuning::article(), None)
}

/// Runs the search `tuning` describes; `bar`, when given, is shared with other searches and
/// advanced by one per trial (else the search shows its own).
pub fn search_with(
    base: &RunOptions,
    limits: Limits,
    tuning: &Tuning,
    bar: Option<&ProgressBar>,
) -> Result<Outcome, String> {
    let shared_bar = bar.is_some();
    let bar = bar.cloned().unwrap_or_else(|| {
        let b = ProgressBar::new(limits.k_max as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:30} {pos}/{len} trials {elapsed} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    });
    let space = &tuning.space;
    let dims = space.free.len();
    let rec = Recorder {
        base,
        tuning,
        shared: shared_bar,
        trials: Mutex::new(Vec::new()),
        k_max: limits.k_max.max(1),
        cap: std::sync::atomic::AtomicUsize::new(usize::MAX),
        threshold: Mutex::new(f64::NEG_INFINITY),
        done: AtomicBool::new(false),
        bar,
    };
    let archives = shared(base)?;
    let j0 = rec.evaluate(&archives, &space.unit(&tuning.start), "start").unwrap_or(FAILED);
    for p in &tuning.given {
        rec.evaluate_params(&archives, *p, "given");
    }
    let threshold = limits.threshold.unwrap_or(0.01 * j0);
    if let Ok(mut t) = rec.threshold.lock() {
        *t = threshold;
    }
    // Coarse global sample, in parallel (the archives are shared; each trial instantiates).
    let moved = limits.replicate.map(shift);
    (0..limits.coarse).into_par_iter().for_each(|k| {
        rec.evaluate(&archives, &coarse_point(k, moved.as_ref())[..dims], "coarse");
    });
    // Nelder-Mead from the best distinct points, side by side.
    // The local starts: the replicate's own points (the given ones and its coarse sample),
    // not the start every replicate shares, so that replicates are independent searches (the
    // start still counts as a trial and may be the best); with nothing else, the start.
    let ranked = || {
        let all: Vec<Trial> = rec.trials.lock().map(|t| t.clone()).unwrap_or_default();
        let mut r: Vec<Trial> = all.iter().filter(|t| t.phase != "start").cloned().collect();
        if r.is_empty() {
            r = all;
        }
        r.sort_by(rank);
        r
    };
    let first = ranked();
    let starts: Vec<Vec<f64>> = first.iter().take(limits.starts.max(1)).map(|t| space.unit(&t.params)).collect();
    for (n, x0) in starts.iter().enumerate() {
        // This simplex's share: an equal part of what the ones still to run have left.
        let left = rec.k_max.saturating_sub(rec.count());
        rec.cap.store(rec.count() + left / (starts.len() - n), Ordering::SeqCst);
        nelder_mead(&rec, Arc::clone(&archives), x0.clone(), 0.15, format!("nm-{}", n + 1))?;
    }
    rec.cap.store(usize::MAX, Ordering::SeqCst);
    // Restarts until the budget is spent: odd ones from the replicate's best point so far with
    // a simplex half the last one's, even ones from the next point of the first ranking.
    let mut restarts: i32 = 0;
    while !rec.spent() && dims > 0 {
        restarts += 1;
        let (x0, size) = if restarts % 2 == 1 {
            (ranked().first().map(|t| space.unit(&t.params)), (0.15 * 0.5f64.powi((restarts + 1) / 2)).max(1e-3))
        } else {
            let k = (limits.starts.max(1) + restarts as usize / 2 - 1) % first.len().max(1);
            (first.get(k).map(|t| space.unit(&t.params)), 0.15)
        };
        let Some(x0) = x0 else { break };
        nelder_mead(&rec, Arc::clone(&archives), x0, size, format!("restart-{restarts}"))?;
    }
    if !shared_bar {
        rec.bar.finish_and_clear();
    }
    let trials = rec.trials.into_inner().unwrap_or_default();
    let stopped = if trials.iter().any(|t| t.cost <= threshold) {
        format!("J_e reached the threshold {threshold:.4e}")
    } else if trials.len() >= limits.k_max {
        format!("k_max = {} trials", limits.k_max)
    } else {
        "no free parameter to search".to_string()
    };
    Ok(Outcome { trials, j0, threshold, stopped, restarts: restarts as usize })
}
