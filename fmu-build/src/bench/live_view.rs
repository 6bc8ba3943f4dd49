//! What the live view costs a rig run: the runner's own rig run (`fmu-build run --plant rig`,
//! scenario A, LQI, with the model run beside it) against the emulator, once with no view and
//! once with the live view drawing ten times a second into an in-memory terminal of a usual
//! size (the same layout, charts and text as on a real one, without a terminal to write to),
//! alternated, in one command. Per run: the adapter's per-step lateness (from the CSV's
//! `lateness` column) and the stepping thread's time in the view's per-row call.

use std::time::Instant;

use rig_adapter::emulator::{spawn, EmulatorConfig};
use vtol_fmi::scenario::ScenarioId;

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
    /// Lateness p50, p99, max, us.
    pub lateness_us: [f64; 3],
    /// Mean time of the view's per-row call in the stepping thread, ns.
    pub row_ns: f64,
}

fn percentiles(mut v: Vec<f64>) -> [f64; 3] {
    if v.is_empty() {
        return [f64::NAN; 3];
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize] * 1e6;
    [at(0.5), at(0.99), at(1.0)]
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
        let csv = tmp.path().join(format!("run{i}.csv"));
        let mut on_row = |rec: &crate::run::record::Recorder| {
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
        out.push(ViewRun {
            view: if with_view { "live view" } else { "none" },
            steps,
            lateness_us: percentiles(lateness),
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
         was when its command had gone out). Per row: the stepping thread's time in the view's call (it copies a few \
         numbers under a lock; the drawing is on its own thread).\n\n| view | steps | lateness p50 / p99 / max us | \
         view call per row ns |\n|---|---|---|---|\n",
    );
    for r in runs {
        md.push_str(&format!(
            "| {} | {} | {:.0} / {:.0} / {:.0} | {} |\n",
            r.view,
            r.steps,
            r.lateness_us[0],
            r.lateness_us[1],
            r.lateness_us[2],
            if r.view == "none" { "-".to_string() } else { format!("{:.0}", r.row_ns) }
        ));
    }
    let p99 = |v: &str| {
        let xs: Vec<f64> = runs.iter().filter(|r| r.view == v).map(|r| r.lateness_us[1]).collect();
        xs.iter().sum::<f64>() / xs.len().max(1) as f64
    };
    let (without, with) = (p99("none"), p99("live view"));
    md.push_str(&format!(
        "\nMean p99 lateness: {without:.0} us without the view, {with:.0} us with it ({:+.1} %; target: within 10 %, \
         read against the machine's run-to-run noise, which the alternation shows).\n",
        100.0 * (with - without) / without.max(1e-9)
    ));
    md
}
