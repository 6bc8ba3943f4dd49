//! One PNG per scenario, like the article's figures: reference and both controllers' theta,
//! the voltage u, and the integral eps.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::FontStyle;

use super::cosim::Trace;
use super::presets::Controller;
use super::RunResult;

/// Registers the embedded font once: plotters' default text path needs fontconfig, which a
/// fresh machine may lack; ab_glyph with a bundled TTF needs nothing.
pub(crate) fn fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    });
}

fn colour(c: Controller) -> RGBColor {
    match c {
        Controller::Lqi => RGBColor(214, 39, 40),
        Controller::LqRvi => RGBColor(31, 119, 180),
    }
}

/// The controller as the tables and plots name it.
pub fn label(c: Controller) -> &'static str {
    match c {
        Controller::Lqi => "LQI",
        Controller::LqRvi => "LQ-RVI",
    }
}

type Panel<'a> = (&'a str, &'a str, f64);

/// Draws `path` from the runs of one scenario, with a title and a subtitle saying what ran.
pub fn plot(path: &Path, title: &(String, String), runs: &[&RunResult]) -> Result<(), String> {
    fonts();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let root = BitMapBackend::new(path, (1100, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (top, rest) = root.split_vertically(60);
    let (head, sub) = top.split_vertically(34);
    head.titled(&title.0, ("sans-serif", 20)).map_err(|e| err(&e))?;
    sub.titled(&title.1, ("sans-serif", 14)).map_err(|e| err(&e))?;
    let areas = rest.split_evenly((3, 1));
    let panels: [Panel; 3] =
        [("theta", "theta [deg]", 1f64.to_degrees()), ("u", "u [V]", 1.0), ("eps", "eps [deg s]", 1f64.to_degrees())];
    for (area, (col, ylabel, scale)) in areas.iter().zip(panels) {
        let series: Vec<(Controller, Vec<(f64, f64)>)> =
            runs.iter().map(|r| (r.controller, xy(&r.trace, col, scale))).collect();
        let mut all: Vec<f64> = series.iter().flat_map(|(_, s)| s.iter().map(|p| p.1)).collect();
        let reference = runs.first().map(|r| xy(&r.trace, "theta_ref", scale)).filter(|_| col == "theta");
        // A rig run's model twin (the same scenario and controller on the model, stepped beside it).
        let models: Vec<(Controller, Vec<(f64, f64)>)> = if col == "theta" {
            runs.iter()
                .map(|r| (r.controller, xy(&r.trace, "theta_model", scale)))
                .filter(|(_, s)| !s.is_empty())
                .collect()
        } else {
            vec![]
        };
        all.extend(models.iter().flat_map(|(_, s)| s.iter().map(|p| p.1)));
        if let Some(r) = &reference {
            all.extend(r.iter().map(|p| p.1));
        }
        let (lo, hi) = all
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        // Nothing finite to draw (a run that failed at once): a unit range, not an endless axis.
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (-1.0, 1.0) };
        let pad = ((hi - lo) * 0.05).max(1e-3);
        let t_end = runs.iter().filter_map(|r| r.trace.last()).map(|r| r[0]).fold(0.0, f64::max).max(1e-3);
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
            .map_err(|e| err(&e))?;
        chart.configure_mesh().x_desc("t [s]").y_desc(ylabel).draw().map_err(|e| err(&e))?;
        if let Some(r) = reference {
            chart
                .draw_series(LineSeries::new(r, BLACK.stroke_width(1)))
                .map_err(|e| err(&e))?
                .label("reference")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        }
        for (c, s) in models {
            let colour = colour(c).mix(0.45);
            chart
                .draw_series(LineSeries::new(s, colour.stroke_width(1)))
                .map_err(|e| err(&e))?
                .label(format!("{} model", label(c)))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(1)));
        }
        for (c, s) in series {
            let colour = colour(c);
            chart
                .draw_series(LineSeries::new(s, colour.stroke_width(2)))
                .map_err(|e| err(&e))?
                .label(label(c))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

/// (t, scale * column), thinned to at most ~3000 points for drawing.
fn xy(trace: &Trace, col: &str, scale: f64) -> Vec<(f64, f64)> {
    let t = trace.column("t");
    let v = trace.column(col);
    let every = (t.len() / 3000).max(1);
    t.iter().zip(v).step_by(every).map(|(&t, v)| (t, v * scale)).collect()
}
