//! What the live view costs a rig run: the runner's own rig run (`fmu-build run --plant rig`,
//! scenario A, LQI, with the model run beside it) against the emulator, once with no view and
//! once with the live view drawing ten times a second into an in-memory terminal of a usual
//! size (the same layout, charts and text as on a real one, without a terminal to write to),
//! alternated, in one command. Per run: the adapter's per-step lateness (from the CSV's
//! `lateness` column) and the stepping thread's time in the view's per-row call.

use std::time::Instant;

use rig_adapter::emulator::{spawn, EmulatorConfig};
use vtol_fmi::scenario::ScenarioId;

use super::rig::percentiles;
use crate::run::live::Live;
use crate::run::presets::Controller;
use crate::run::view::View;
use crate::run::{run_recorded, Archives, RunOptions};

/// One run's figures.
pub struct ViewRun {
    /// "none" or "live view".
    pub view: &'static str,
    /// Steps.
    pub steps: usize,
    /// The adapter's lateness (its deadline already past when the command had gone out)
    /// p50, p99, max, us.
    pub lateness_us: [f64; 3],
    /// How late each row reached the master against the first row + k h, p50, p99, max, us.
    pub row_lateness_us: [f64; 3],
    /// Mean time of the view's per-row call in the stepping thread, ns.
    pub row_ns: f64,
}

/// `pairs` times: a run without a view, then one with it, each `steps` long.
pub fn cost(base: &RunOptions, steps: usize, pairs: usize) -> Result<Vec<ViewRun>, String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for i in 0..pairs * 2 {
        let with_view = i % 2 == 1;
        let emu = spawn(EmulatorConfig::default())?;
        let mut opts = base.clone();
        opts.plant_fmu = opts.dist.join("RigAdapter.fmu");
        opts.plant_strings = vec![("port".into(), emu.path.clone())];
        // A late step is counted, not fatal (as the rig loop above).
        opts.plant_extra = ["arm_delay=0.05", "max_lateness=1", "comm_timeout=1", "rig_watchdog_ms=1000"]
            .iter()
            .filter_map(|a| a.split_once('='))
            .map(|(k, v)| (k.to_string(), v.parse().unwrap_or(0.0)))
            .collect();
        opts.duration = steps as f64 * crate::run::STEP;
        let archives = Archives::open(&opts)?;
        let mut view: Option<Live> = if with_view { Some(Live::in_memory(true, 140, 44)?) } else { None };
        if let Some(v) = view.as_mut() {
            v.run_started("A lqi", steps, 0, 1);
        }
        let (mut spent, mut rows) = (0u128, 0u64);
        let mut arrivals: Vec<Instant> = Vec::with_capacity(steps + 1);
        let csv = tmp.path().join(format!("run{i}.csv"));
        let mut on_row = |rec: &crate::run::record::Recorder| {
            arrivals.push(Instant::now());
            if let Some(v) = view.as_mut() {
                let t0 = Instant::now();
                v.row(rec);
                spent += t0.elapsed().as_nanos();
                rows += 1;
            }
        };
        let r = run_recorded(&archives, &opts, ScenarioId::A, Controller::Lqi, &csv, &mut on_row)?;
        if let Some(mut v) = view {
            v.close();
        }
        drop(archives);
        emu.stop();
        if let crate::run::End::Stopped { why, .. } = r.end {
            return Err(format!("the rig run stopped: {why}"));
        }
        let text = std::fs::read_to_string(&csv).map_err(|e| e.to_string())?;
        let mut lines = text.lines();
        let col = lines.next().and_then(|h| h.split(',').position(|c| c == "lateness")).ok_or("no lateness column")?;
        let lateness: Vec<f64> =
            lines.skip(1).filter_map(|l| l.split(',').nth(col).and_then(|v| v.parse().ok())).collect();
        let anchor = arrivals.first().copied();
        let row_lateness: Vec<f64> = arrivals
            .iter()
            .enumerate()
            .filter_map(|(k, at)| {
                let due = anchor? + std::time::Duration::from_secs_f64(k as f64 * crate::run::STEP);
                Some(at.saturating_duration_since(due).as_secs_f64())
            })
            .collect();
        out.push(ViewRun {
            view: if with_view { "live view" } else { "none" },
            steps,
            lateness_us: percentiles(lateness),
            row_lateness_us: percentiles(row_lateness),
            row_ns: if rows > 0 { spent as f64 / rows as f64 } else { 0.0 },
        });
    }
    Ok(out)
}

/// The markdown section.
pub fn section(runs: &[ViewRun]) -> String {
    let mut md = String::from(
        "\n## The live view's cost on a rig run\n\n`fmu-build run --plant rig` (scenario A, LQI, the model run beside it) against \
         `rig-emulator`, alternately with no view and with the live view drawing ten times a second into an in-memory \
         140 x 44 terminal, in one command. Lateness: the adapter's per-step `lateness` (how late the step's deadline \
         was when its command had gone out: 0 while the loop keeps up) and the master's: how late each row reached \
         it against the first row plus k x 2 ms (the pacing sleep, the step, the recording and the view's call). Per \
         row: the stepping thread's time in the view's call (it copies a few numbers under a lock; the drawing is on \
         its own thread).\n\n| view | steps | adapter lateness p50 / p99 / max us | row lateness p50 / p99 / max us | \
         view call per row ns |\n|---|---|---|---|---|\n",
    );
    for r in runs {
        md.push_str(&format!(
            "| {} | {} | {:.0} / {:.0} / {:.0} | {:.0} / {:.0} / {:.0} | {} |\n",
            r.view,
            r.steps,
            r.lateness_us[0],
            r.lateness_us[1],
            r.lateness_us[2],
            r.row_lateness_us[0],
            r.row_lateness_us[1],
            r.row_lateness_us[2],
            if r.view == "none" { "-".to_string() } else { format!("{:.0}", r.row_ns) }
        ));
    }
    let p99s = |v: &str| runs.iter().filter(|r| r.view == v).map(|r| r.row_lateness_us[1]).collect::<Vec<f64>>();
    let mean = |xs: &[f64]| xs.iter().sum::<f64>() / xs.len().max(1) as f64;
    let (without, with) = (p99s("none"), p99s("live view"));
    let (lo, hi) = without.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let diff = mean(&with) - mean(&without);
    md.push_str(&format!(
        "\nMean p99 row lateness: {:.0} us without the view, {:.0} us with it ({diff:+.0} us, against a 2000 us \
         step). The runs without the view alone spread from {lo:.0} to {hi:.0} us: {}. The target (the view moves \
         the p99 by at most 10 %) is judged against that noise: {}.\n",
        mean(&without),
        mean(&with),
        if diff.abs() <= hi - lo {
            "the view's difference is within that spread"
        } else {
            "the view's difference is larger than that spread"
        },
        if diff.abs() <= (hi - lo).max(0.1 * mean(&without)) {
            "met (no difference above the machine's noise)"
        } else {
            "MISSED"
        }
    ));
    md
}
