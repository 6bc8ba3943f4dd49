//! The study's figure: per plant, each contender's margin over the LQI in each case with its
//! 95 % interval (a bar that crosses 0 is a tie); below, the same against the rig-like plant's
//! friction.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde_json::Value;

const SERIES: [(&str, RGBColor); 4] = [
    ("lqi_aw", RGBColor(120, 120, 120)),
    ("recursive", RGBColor(31, 119, 180)),
    ("output_modulation", RGBColor(214, 39, 40)),
    ("increment", RGBColor(44, 160, 44)),
];

/// One point with its interval: x, value, lo, hi.
type Bar = (f64, f64, f64, f64);

fn bar(v: &Value, x: f64) -> Option<Bar> {
    let g = |p: &str| v.pointer(p).and_then(Value::as_f64);
    Some((x, g("/value")?, g("/ci95/0").unwrap_or(f64::NAN), g("/ci95/1").unwrap_or(f64::NAN)))
}

/// One panel: per series, its bars at the x positions `groups` gives (group i at x = i, the
/// series side by side); `names` label the groups.
fn panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    caption: &str,
    names: &[String],
    series: &[(&str, RGBColor, Vec<Bar>)],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|s| s.2.iter().flat_map(|b| [b.1, b.2, b.3]))
        .filter(|y| y.is_finite())
        .chain([0.0])
        .collect();
    let (lo, hi) = ys.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let pad = ((hi - lo) * 0.1).max(0.5);
    let n = names.len().max(1);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..(n as f64 - 0.5), (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    let labels = names.to_vec();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() > 1e-6 || i < 0.0 {
                return String::new();
            }
            labels.get(i as usize).cloned().unwrap_or_default()
        })
        .y_desc("margin over the LQI [%] (> 0: cheaper), 95 % interval")
        .draw()
        .map_err(|e| err(&e))?;
    chart
        .draw_series([PathElement::new(vec![(-0.5, 0.0), (n as f64 - 0.5, 0.0)], BLACK.stroke_width(1))])
        .map_err(|e| err(&e))?;
    for (name, colour, bars) in series {
        let c = *colour;
        chart
            .draw_series(
                bars.iter()
                    .filter(|b| b.2.is_finite() && b.3.is_finite())
                    .map(|b| PathElement::new(vec![(b.0, b.2), (b.0, b.3)], c.stroke_width(3))),
            )
            .map_err(|e| err(&e))?;
        chart
            .draw_series(bars.iter().map(|b| Circle::new((b.0, b.1), 5, c.filled())))
            .map_err(|e| err(&e))?
            .label(if *name == "lqi_aw" { "LQI-AW".to_string() } else { format!("LQ-RVI {}", name.replace('_', " ")) })
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))
}

/// Draws `path` from study.json.
pub fn plot(path: &Path, doc: &Value) -> Result<(), String> {
    crate::run::plot::fonts();
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    let cases: Vec<String> = super::CASES.iter().map(|c| c.0.to_string()).collect();
    let root = BitMapBackend::new(path, (1000, 380 * (plants.len() as u32 + 1))).into_drawing_area();
    root.fill(&WHITE).map_err(|e| at(&e))?;
    let areas = root.split_evenly((plants.len() + 1, 1));
    let offset = |j: usize| (j as f64 - 1.5) * 0.15;
    for (area, plant) in areas.iter().zip(&plants) {
        let series: Vec<(&str, RGBColor, Vec<Bar>)> = SERIES
            .iter()
            .enumerate()
            .map(|(j, &(c, colour))| {
                let bars = cases
                    .iter()
                    .enumerate()
                    .filter_map(|(i, case)| {
                        bar(&doc["plants"][plant]["cases"][case]["vs_lqi_pct"][c], i as f64 + offset(j))
                    })
                    .collect();
                (c, colour, bars)
            })
            .collect();
        panel(area, &format!("{plant} plant: tuned against the tuned LQI, per case"), &cases, &series)
            .map_err(|e| at(&e))?;
    }
    let levels = doc["sweep"]["levels"].as_array().cloned().unwrap_or_default();
    let names: Vec<String> = levels.iter().map(|l| format!("tau_s {}", l["tau_s"])).collect();
    let series: Vec<(&str, RGBColor, Vec<Bar>)> = SERIES
        .iter()
        .enumerate()
        .map(|(j, &(c, colour))| {
            let bars =
                levels.iter().enumerate().filter_map(|(i, l)| bar(&l["vs_lqi_pct"][c], i as f64 + offset(j))).collect();
            (c, colour, bars)
        })
        .collect();
    if let Some(area) = areas.last() {
        panel(area, "rig-like plant against friction (stiction tau_s N m, Coulomb 0.6 of it)", &names, &series)
            .map_err(|e| at(&e))?;
    }
    root.present().map_err(|e| at(&e))
}
