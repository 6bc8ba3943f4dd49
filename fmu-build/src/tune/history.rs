//! The cost history of a search: a CSV of every trial and a PNG of J_e and the best so far.

use std::path::Path;

use plotters::prelude::*;

use super::search::Trial;
use super::space::NAMES;

/// Writes `path` (CSV): trial, phase, J_e, best so far, the parameters.
pub fn write_csv(path: &Path, trials: &[Trial]) -> Result<(), String> {
    let err = |e: csv::Error| format!("{}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(err)?;
    let mut header = vec!["trial", "phase", "J_e", "best_J_e"];
    header.extend(NAMES);
    w.write_record(&header).map_err(err)?;
    let mut best = f64::INFINITY;
    for t in trials {
        best = best.min(t.cost);
        let mut row = vec![t.index.to_string(), t.phase.clone(), format!("{:e}", t.cost), format!("{best:e}")];
        row.extend(t.params.iter().map(|v| format!("{v:e}")));
        w.write_record(&row).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

/// Draws `path` (PNG): every trial's J_e and the best so far, log scale.
pub fn plot(path: &Path, trials: &[Trial], threshold: f64) -> Result<(), String> {
    crate::run::plot::fonts();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let real: Vec<(f64, f64)> =
        trials.iter().filter(|t| t.cost < super::cost::FAILED).map(|t| (t.index as f64, t.cost.log10())).collect();
    let mut best = f64::INFINITY;
    let best_line: Vec<(f64, f64)> = trials
        .iter()
        .map(|t| {
            best = best.min(t.cost);
            (t.index as f64, best.log10())
        })
        .filter(|p| p.1.is_finite() && p.1 < 17.0)
        .collect();
    let (lo, hi) = real.iter().fold((threshold.log10(), f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let hi = if hi.is_finite() { hi } else { lo + 1.0 };
    let mut chart = ChartBuilder::on(&root)
        .caption("Tuning: J_e per trial (log10, deg^2 s + V^2 s)", ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..(trials.len().max(2) as f64), (lo - 0.2)..(hi + 0.2))
        .map_err(|e| err(&e))?;
    chart.configure_mesh().x_desc("trial").y_desc("log10 J_e").draw().map_err(|e| err(&e))?;
    chart
        .draw_series(real.iter().map(|&p| Circle::new(p, 3, RGBColor(120, 120, 120).filled())))
        .map_err(|e| err(&e))?
        .label("trial")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, RGBColor(120, 120, 120).filled()));
    chart
        .draw_series(LineSeries::new(best_line, RGBColor(31, 119, 180).stroke_width(2)))
        .map_err(|e| err(&e))?
        .label("best so far")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RGBColor(31, 119, 180)));
    let t = threshold.log10();
    chart
        .draw_series(LineSeries::new([(0.0, t), (trials.len().max(2) as f64, t)], RGBColor(214, 39, 40)))
        .map_err(|e| err(&e))?
        .label("threshold")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RGBColor(214, 39, 40)));
    chart.configure_series_labels().background_style(WHITE).border_style(BLACK).draw().map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}
