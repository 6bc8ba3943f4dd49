//! Runs the chosen scenarios and controllers and writes every output of `fmu-build run`.

use std::fs;
use std::path::Path;
use std::time::Instant;

use super::cosim::Master;
use super::{output, plot, report, run_one, Archives, RunOptions, RunResult};

/// Why simulation and hardware differ (SPEC.md sections 2-5), appended to the report.
pub const KNOWN_REASONS: &str = "## Why rows differ from the article\n\n\
- The article's numbers are hardware measurements; the plant here is the linear model of Eq. 10 \
  with no stiction, Coulomb friction, dead zone, sensor noise, or propeller dynamics. LQ-RVI's \
  modulator was tuned on the rig, largely against stiction (Section 3): without it, much of its \
  advantage has nothing to act on.\n\
- Table 1 cannot hold 60 deg within 12 V (DC gain 0.0302 rad/V: 34.7 V needed). The `calibrated` \
  preset makes the actuator 7.14x stronger and divides the gains by 7.14, so theta(t) is that of \
  Table 1 with the published gains; the factor is fitted to one number (LQI U_ms in test A).\n\
- The published gains do not follow from the published Q and R (the ARE forces |k_eps| = 6.67, \
  11.24 is printed), and their sign is reversed (SPEC.md section 1); we use them sign-corrected.\n\
- The LQ-RVI modulator m = sech(alpha edot^2) has alpha close to alpha_max = 36.8 once the \
  reference is constant, so it suppresses the integral whenever the arm moves (edot = -thetadot). \
  The integral carries the holding voltage, so in simulation the arm sags and creeps to the \
  reference; disturbances (D, E) make it drop further. This is what SPEC.md section 3 means by \
  the printed law behaving badly in simulation.\n\
- Eq. 37 is ambiguous. The recursive form as printed multiplies the running integral by m every \
  sample, so any sustained edot bleeds the integral away; `--rvi-form output-modulation` is the \
  other reading. thd_max and thdd_max are not given (defaults 1 rad/s and 10 rad/s^2).\n\
- Added mass (B): the lever arm is not given (0.10 m assumed). Payload (E): modelled as the \
  static moment at the operating point from 30 s. Noise (C): one held Gaussian sequence, not the \
  rig's noise.\n\
- Settling and recovery use a 2 % band on sampled data (SPEC.md section 5); the article does not \
  define its band. U_ms excludes the D pulses (they are added after the controller).\n";

fn header(opts: &RunOptions) -> String {
    let master = match opts.plant_model.master(opts.master) {
        Master::GaussSeidel => "gauss-seidel",
        Master::Jacobi => "jacobi",
    };
    format!(
        "preset {}, plant model {}, master {master}, rvi form {}, plant {}, {}",
        opts.preset.name(),
        opts.plant_model.name(),
        opts.rvi_form.name(),
        opts.plant_fmu.file_name().map_or("?".into(), |f| f.to_string_lossy().into_owned()),
        opts.fmi.label()
    )
}

/// The fair study's verdict and a link to it, when `fmu-build study` has written one beside
/// this report (out/study/study.json); else nothing.
fn study_link(out: &Path) -> String {
    let Ok(text) = fs::read_to_string(out.join("study").join("study.json")) else { return String::new() };
    let Ok(doc) = serde_json::from_str::<serde_json::Value>(&text) else { return String::new() };
    let lines = doc["conclusion"].as_array().cloned().unwrap_or_default();
    let verdict = lines
        .iter()
        .filter_map(|l| l["text"].as_str())
        .find(|t| t.starts_with("Verdict"))
        .unwrap_or("(the study has no verdict)");
    let quick =
        if doc["quick"].as_bool() == Some(true) { " (the quick variant: too few trials to conclude)" } else { "" };
    format!(
        "\n## Does the rate-varying integral help? The fair study{quick}\n\nThe tables above compare the preset \
         gains, as printed. Tuned against tuned ([study/study.md](study/study.md)): {verdict}\n"
    )
}

/// Runs every combination, prints the tables, writes CSVs, plots, metrics.json, report.md.
pub fn run_suite(opts: &RunOptions, out: &Path) -> Result<(), String> {
    let started = Instant::now();
    let archives = Archives::open(opts)?;
    let mut results: Vec<RunResult> = Vec::new();
    let total = opts.scenarios.len() * opts.controllers.len();
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} runs {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    for &id in &opts.scenarios {
        for &c in &opts.controllers {
            bar.set_message(format!("{} {}", id.letter(), c.name()));
            results.push(run_one(&archives, opts, id, c, |_| {})?);
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    let simulated = started.elapsed();
    let header = header(opts);
    fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for &id in &opts.scenarios {
        println!("{}", output::table(&results, id, &header, opts.source()));
        let dir = out.join(id.letter());
        let runs: Vec<&RunResult> = results.iter().filter(|r| r.scenario == id).collect();
        for r in &runs {
            output::write_csv(&dir, r)?;
        }
        let title = format!("Scenario {}: {} ({}, {:?})", id.letter(), id.what(), opts.preset.name(), opts.rvi_form);
        plot::plot(&dir.join("plot.png"), &title, &runs)?;
    }
    let write = |name: &str, text: String| {
        let p = out.join(name);
        fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    write("metrics.json", output::metrics_json(&results))?;
    let mut md = report::report(&results, &header, &opts.scenarios, KNOWN_REASONS, opts.source());
    md.push_str(&study_link(out));
    write("report.md", md)?;
    println!(
        "{} runs of {} s at 500 Hz simulated in {:.2} s (all outputs written in {:.2} s) -> {}",
        results.len(),
        opts.duration,
        simulated.as_secs_f64(),
        started.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}
