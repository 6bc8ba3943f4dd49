//! The search: the article's start point, a coarse global sample of the box (Halton points,
//! evaluated in parallel), then Nelder-Mead (argmin) from the best points, one search per
//! core, all drawing on one budget of k_max trials and stopping together at the threshold.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::cost::{trial_for, Tuning, FAILED};
use super::space::halton;
use crate::run::{Archives, RunOptions};

/// One co-simulation of the search.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Order of completion, from 0.
    pub index: usize,
    /// start, coarse, or nm-<n>.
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
}

impl Outcome {
    /// The cheapest trial.
    pub fn best(&self) -> Option<&Trial> {
        self.trials.iter().min_by(|a, b| a.cost.total_cmp(&b.cost))
    }
}

/// The shared record and budget of every search thread.
struct Recorder<'a> {
    base: &'a RunOptions,
    tuning: &'a Tuning,
    /// A bar shared with other searches (the study's): advanced by one per trial.
    shared: bool,
    trials: Mutex<Vec<Trial>>,
    k_max: usize,
    threshold: Mutex<f64>,
    done: AtomicBool,
    bar: ProgressBar,
}

impl Recorder<'_> {
    /// Runs a trial unless the budget is spent or the threshold reached (then None).
    fn evaluate(&self, archives: &Archives, x: &[f64], phase: &str) -> Option<f64> {
        {
            let t = self.trials.lock().ok()?;
            if self.done.load(Ordering::SeqCst) || t.len() >= self.k_max {
                return None;
            }
        }
        let params = self.tuning.space.params(x);
        let cost = trial_for(archives, self.base, self.tuning, &params);
        let mut t = self.trials.lock().ok()?;
        if t.len() >= self.k_max {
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
}

/// argmin's view of a trial: a Nelder-Mead search over the unit box.
struct Problem<'a, 'r> {
    recorder: &'r Recorder<'a>,
    archives: Archives,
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

/// The initial simplex: x0 and one vertex per axis, 0.15 of the box away, turned inwards.
fn simplex(x0: &[f64]) -> Vec<Vec<f64>> {
    let mut s = vec![x0.to_vec()];
    for i in 0..x0.len() {
        let mut v = x0.to_vec();
        v[i] += if v[i] > 0.85 { -0.15 } else { 0.15 };
        s.push(v);
    }
    s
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
    let shared = bar.is_some();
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
        shared,
        trials: Mutex::new(Vec::new()),
        k_max: limits.k_max.max(1),
        threshold: Mutex::new(f64::NEG_INFINITY),
        done: AtomicBool::new(false),
        bar,
    };
    let archives = Archives::open(base)?;
    let j0 = rec.evaluate(&archives, &space.unit(&tuning.start), "start").unwrap_or(FAILED);
    for p in &tuning.given {
        rec.evaluate(&archives, &space.unit(p), "given");
    }
    let threshold = limits.threshold.unwrap_or(0.01 * j0);
    if let Ok(mut t) = rec.threshold.lock() {
        *t = threshold;
    }
    // Coarse global sample, in parallel (one set of unzipped FMUs per worker).
    (0..limits.coarse).into_par_iter().try_for_each_init(
        || Archives::open(base),
        |a, k| match a {
            Ok(a) => {
                rec.evaluate(a, &halton(k)[..dims], "coarse");
                Ok(())
            }
            Err(e) => Err(e.clone()),
        },
    )?;
    // Nelder-Mead from the best distinct points, side by side.
    let mut ranked: Vec<Trial> = rec.trials.lock().map(|t| t.clone()).unwrap_or_default();
    ranked.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    let starts: Vec<Vec<f64>> = ranked.iter().take(limits.starts.max(1)).map(|t| space.unit(&t.params)).collect();
    let results: Vec<Result<(), String>> = starts
        .into_par_iter()
        .enumerate()
        .map(|(n, x0)| {
            let problem = Problem { recorder: &rec, archives: Archives::open(base)?, phase: format!("nm-{}", n + 1) };
            let solver = NelderMead::new(simplex(&x0)).with_sd_tolerance(1e-9).map_err(|e| e.to_string())?;
            // Every iteration costs at least one evaluation, so k_max iterations outlast the budget.
            let _ = Executor::new(problem, solver).configure(|s| s.max_iters(limits.k_max as u64)).run();
            Ok(())
        })
        .collect();
    results.into_iter().collect::<Result<Vec<()>, String>>()?;
    if !shared {
        rec.bar.finish_and_clear();
    }
    let trials = rec.trials.into_inner().unwrap_or_default();
    let stopped = if trials.iter().any(|t| t.cost <= threshold) {
        format!("J_e reached the threshold {threshold:.4e}")
    } else if trials.len() >= limits.k_max {
        format!("k_max = {} trials", limits.k_max)
    } else {
        "every Nelder-Mead simplex converged".to_string()
    };
    Ok(Outcome { trials, j0, threshold, stopped })
}
