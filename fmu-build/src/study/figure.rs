//! The study's figure, against the friction of the rig-like plant, one line per reading of
//! Eq. 37: above, the improvement in J_e of tuned LQ-RVI over tuned LQI; below, the share of
//! the tuned LQI's J_e that the RVI terms alone remove (0 %: the best RVI is no RVI).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde_json::Value;

const FORMS: [(&str, RGBColor); 3] = [
    ("recursive", RGBColor(31, 119, 180)),
    ("output_modulation", RGBColor(214, 39, 40)),
    ("increment", RGBColor(44, 160, 44)),
];

/// One line of a panel: reading, colour, (tau_s, value %) points.
type Line<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

fn lines<'a>(doc: &Value, levels: &[f64], key: &str) -> Vec<Line<'a>> {
    FORMS
        .iter()
        .map(|&(f, c)| {
            let v: Vec<f64> = doc
                .pointer(&format!("{key}/{f}"))
                .and_then(Value::as_array)
                .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
                .unwrap_or_default();
            (f, c, levels.iter().copied().zip(v).filter(|p| p.1.is_finite()).collect())
        })
        .collect()
}

fn panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    series: Vec<Line>,
    caption: &str,
    y: &str,
    x_hi: f64,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let ys: Vec<f64> = series.iter().flat_map(|s| s.2.iter().map(|p| p.1)).chain([0.0]).collect();
    let (lo, hi) = ys.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let pad = ((hi - lo) * 0.1).max(1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_hi * 1.02, (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("stiction tau_s [N m] (Coulomb tau_c = 0.6 tau_s)")
        .y_desc(y)
        .draw()
        .map_err(|e| err(&e))?;
    chart
        .draw_series(LineSeries::new(vec![(0.0, 0.0), (x_hi * 1.02, 0.0)], BLACK.stroke_width(1)))
        .map_err(|e| err(&e))?;
    for (name, colour, pts) in series {
        chart
            .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled()))).map_err(|e| err(&e))?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(|e| err(&e))
}

/// Draws `path` from study.json's sweep.
pub fn plot(path: &Path, doc: &Value) -> Result<(), String> {
    crate::run::plot::fonts();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let levels: Vec<f64> = doc
        .pointer("/sweep/tau_s")
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    let x_hi = levels.iter().copied().fold(0.0, f64::max).max(1e-3);
    let root = BitMapBackend::new(path, (900, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (top, bottom) = root.split_vertically(450);
    panel(
        &top,
        lines(doc, &levels, "/sweep/improvement_eq40_pct"),
        "Rig-like plant: tuned LQ-RVI against tuned LQI (same search and budget)",
        "J_e improvement [%] (> 0: LQ-RVI better)",
        x_hi,
    )
    .map_err(|e| err(&e))?;
    panel(
        &bottom,
        lines(doc, &levels, "/sweep/rvi_only_removed_pct"),
        "Rig-like plant: the RVI terms alone on the tuned LQI",
        "share of the LQI's J_e removed [%]",
        x_hi,
    )
    .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}
