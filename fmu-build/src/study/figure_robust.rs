//! The robustness figure (J_e over the Monte Carlo, one box per controller, one panel per
//! plant) and the sensor figure (the LQ-RVI's improvement over its own source's LQI along each
//! sweep of the rig-like plant).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde_json::Value;

use super::report_robust::{label, CONTENDERS};

const TUNED: RGBColor = RGBColor(31, 119, 180);
const ARTICLE: RGBColor = RGBColor(230, 120, 20);
const FORMS: [(&str, RGBColor); 3] = [
    ("recursive", RGBColor(31, 119, 180)),
    ("output_modulation", RGBColor(214, 39, 40)),
    ("increment", RGBColor(44, 160, 44)),
];

fn err(e: &dyn std::fmt::Display) -> String {
    e.to_string()
}

fn get(v: &Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or(f64::NAN)
}

/// `x` rounded to two significant figures (the log axis's labels).
fn two_figures(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return String::new();
    }
    let scale = 10f64.powi(x.log10().floor() as i32 - 1);
    format!("{:.0}", (x / scale).round() * scale)
}

/// One plant's boxes: q1-q3 box, median bar, p5-p95 whiskers, best and worst as dots.
fn boxes(area: &DrawingArea<BitMapBackend, Shift>, plant: &str, p: &Value) -> Result<(), String> {
    let stats: Vec<&Value> = CONTENDERS.iter().map(|(s, l)| &p["controllers"][s][l]["J_e"]).collect();
    // The boxes are over the samples that ran stably; the label says how many did not.
    let unstable: Vec<f64> = CONTENDERS.iter().map(|(s, l)| get(&p["controllers"][s][l], "unstable_pct")).collect();
    let hi = stats.iter().map(|s| get(s, "worst")).filter(|x| x.is_finite()).fold(1.0, f64::max) * 1.3;
    let lo = stats.iter().map(|s| get(s, "best")).filter(|x| x.is_finite() && *x > 0.0).fold(hi, f64::min) / 1.3;
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "{plant} plant: J_e over {} samples of model error, the stable ones (experiment A, 40 s; box: quartiles, \
                 bar: median, whiskers: 5 to 95 %, dots: best and worst)",
                p["samples"]
            ),
            ("sans-serif", 16),
        )
        .margin(12)
        .x_label_area_size(60)
        .y_label_area_size(80)
        // log10 of J_e on a linear axis: plotters' log scale labels only the decades here.
        .build_cartesian_2d(-0.5..(CONTENDERS.len() as f64 - 0.5), lo.log10()..hi.log10())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(CONTENDERS.len())
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() > 1e-6 || !(0.0..CONTENDERS.len() as f64).contains(&i) {
                return String::new();
            }
            let (s, l) = CONTENDERS[i as usize];
            label(s, l).replace("LQ-RVI (", "").replace(')', "").replace("output modulation", "output mod.")
        })
        .y_labels(8)
        .y_label_formatter(&|y| two_figures(10f64.powf(*y)))
        .y_desc("J_e [deg^2 s + V^2 s] (log)")
        .draw()
        .map_err(|e| err(&e))?;
    for (i, s) in stats.iter().enumerate() {
        let x = i as f64;
        let colour = if i < CONTENDERS.len() / 2 { TUNED } else { ARTICLE };
        let l = |k: &str| get(s, k).log10();
        let (q1, med, q3) = (l("q1"), l("median"), l("q3"));
        if !med.is_finite() {
            continue;
        }
        chart
            .draw_series([Rectangle::new([(x - 0.3, q1), (x + 0.3, q3)], colour.mix(0.35).filled())])
            .map_err(|e| err(&e))?;
        chart
            .draw_series([Rectangle::new([(x - 0.3, q1), (x + 0.3, q3)], colour.stroke_width(2))])
            .map_err(|e| err(&e))?;
        chart
            .draw_series([PathElement::new(vec![(x - 0.3, med), (x + 0.3, med)], BLACK.stroke_width(3))])
            .map_err(|e| err(&e))?;
        for (a, b) in [(l("p5"), q1), (q3, l("p95"))] {
            chart.draw_series([PathElement::new(vec![(x, a), (x, b)], colour.stroke_width(2))]).map_err(|e| err(&e))?;
        }
        for y in [l("p5"), l("p95")] {
            chart
                .draw_series([PathElement::new(vec![(x - 0.12, y), (x + 0.12, y)], colour.stroke_width(2))])
                .map_err(|e| err(&e))?;
        }
        for y in [l("best"), l("worst")] {
            chart.draw_series([Circle::new((x, y), 3, colour.filled())]).map_err(|e| err(&e))?;
        }
    }
    // Above each box's slot, the share of samples left out of it (unstable).
    let style = TextStyle::from(("sans-serif", 13).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    for (i, u) in unstable.iter().enumerate().filter(|(_, u)| **u > 0.0) {
        let text = if *u < 1.0 { format!("{u:.1} % unstable") } else { format!("{u:.0} % unstable") };
        chart
            .draw_series([Text::new(text, (i as f64, hi.log10() - 0.02 * (hi.log10() - lo.log10())), style.clone())])
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

/// The members of the object at `pointer` in study.json, in its order (none if it is absent).
fn entries(doc: &Value, pointer: &str) -> Vec<(String, Value)> {
    doc.pointer(pointer)
        .and_then(Value::as_object)
        .map(|m| m.iter().map(|(k, v)| (k.clone(), v.clone())).collect())
        .unwrap_or_default()
}

/// Draws `path` from study.json's robustness.
pub fn plot_robustness(path: &Path, doc: &Value) -> Result<(), String> {
    crate::run::plot::fonts();
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let plants = entries(doc, "/robustness/plants");
    let n = plants.len().max(1) as u32;
    let root = BitMapBackend::new(path, (1200, 420 * n)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| at(&e))?;
    for (area, (plant, p)) in root.split_evenly((n as usize, 1)).iter().zip(&plants) {
        boxes(area, plant, p).map_err(|e| at(&e))?;
    }
    root.present().map_err(|e| at(&e))
}

/// The sweep lines: per pair (article's, tuned) and reading, its colour, width and the
/// (point index, log10 of J_e(LQ-RVI) / J_e(its LQI)) points where both ran.
type SweepLine = (&'static str, &'static str, RGBColor, u32, Vec<(f64, f64)>);

fn sweep_lines(w: &Value, n: usize) -> Vec<SweepLine> {
    let mut out = Vec::new();
    for (source, width) in [("article", 3), ("tuned", 1)] {
        for (form, colour) in FORMS {
            let v = &w["improvement_pct"][source][form];
            let pts: Vec<(f64, f64)> = (0..n)
                .filter_map(|i| v[i].as_f64().map(|y| (i as f64, (1.0 - y / 100.0).log10())))
                .filter(|p| p.1.is_finite())
                .collect();
            out.push((source, form, colour, width, pts));
        }
    }
    out
}

/// One sweep's panel: per reading, the ratio of the LQ-RVI's J_e to its own pair's LQI's
/// (log axis, 1: equal, above: the LQ-RVI worse), the article's pair thick with circles, the
/// tuned pair thin with triangles; the points evenly spaced, labelled with their values.
fn sweep_panel(area: &DrawingArea<BitMapBackend, Shift>, what: &str, w: &Value) -> Result<(), String> {
    let xs: Vec<f64> = w["points"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    let n = xs.len().max(1);
    let series = sweep_lines(w, n);
    let ys: Vec<f64> = series.iter().flat_map(|s| s.4.iter().map(|p| p.1)).chain([0.0]).collect();
    let (lo, hi) = ys.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let pad = ((hi - lo) * 0.08).max(0.02);
    let unit = w["unit"].as_str().unwrap_or("");
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{what} [{unit}]"), ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.3..(n as f64 - 0.7), (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() > 1e-6 || i < 0.0 {
                return String::new();
            }
            xs.get(i as usize).map_or(String::new(), |v| format!("{v}"))
        })
        .x_desc(format!("{what} [{unit}]"))
        .y_labels(8)
        .y_label_formatter(&|y| format!("x {}", two_figures_small(10f64.powf(*y))))
        .y_desc("J_e of the LQ-RVI / J_e of its LQI (log)")
        .draw()
        .map_err(|e| err(&e))?;
    let right = n as f64 - 0.7;
    chart
        .draw_series([PathElement::new(vec![(-0.3, 0.0), (right, 0.0)], BLACK.stroke_width(1))])
        .map_err(|e| err(&e))?;
    for (source, _, colour, width, pts) in series {
        chart.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(width))).map_err(|e| err(&e))?;
        if source == "article" {
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 5, colour.filled()))).map_err(|e| err(&e))?;
        } else {
            chart
                .draw_series(pts.into_iter().map(|p| TriangleMarker::new(p, 5, colour.filled())))
                .map_err(|e| err(&e))?;
        }
    }
    Ok(())
}

/// A ratio with two significant figures (1.0, 2.5, 11).
fn two_figures_small(x: f64) -> String {
    if x >= 10.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

/// The legend, beside the panels.
fn legend(area: &DrawingArea<BitMapBackend, Shift>) -> Result<(), String> {
    let mut y = 60;
    area.draw(&Text::new("LQ-RVI against its LQI:", (10, y), ("sans-serif", 15))).map_err(|e| err(&e))?;
    for (source, width, what) in [("article", 3, "the article's pair"), ("tuned", 1, "the tuned pair")] {
        y += 30;
        area.draw(&Text::new(what, (10, y), ("sans-serif", 15))).map_err(|e| err(&e))?;
        for (form, colour) in FORMS {
            y += 24;
            area.draw(&PathElement::new(vec![(14, y + 7), (44, y + 7)], colour.stroke_width(width)))
                .map_err(|e| err(&e))?;
            if source == "article" {
                area.draw(&Circle::new((29, y + 7), 5, colour.filled())).map_err(|e| err(&e))?;
            } else {
                area.draw(&TriangleMarker::new((29, y + 7), 5, colour.filled())).map_err(|e| err(&e))?;
            }
            area.draw(&Text::new(form.replace('_', " "), (52, y), ("sans-serif", 14))).map_err(|e| err(&e))?;
        }
    }
    y += 36;
    for line in ["above x 1: the LQ-RVI worse;", "a missing point: one of", "the pair unstable there"] {
        area.draw(&Text::new(line, (10, y), ("sans-serif", 14))).map_err(|e| err(&e))?;
        y += 20;
    }
    Ok(())
}

/// Draws `path` from study.json's sensors.
pub fn plot_sensors(path: &Path, doc: &Value) -> Result<(), String> {
    crate::run::plot::fonts();
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let sweeps = entries(doc, "/sensors/sweeps");
    let n = sweeps.len().max(1);
    let root = BitMapBackend::new(path, (1100, 340 * n as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| at(&e))?;
    let (panels, side) = root.split_horizontally(860);
    for (area, (what, w)) in panels.split_evenly((n, 1)).iter().zip(&sweeps) {
        sweep_panel(area, what, w).map_err(|e| at(&e))?;
    }
    legend(&side).map_err(|e| at(&e))?;
    root.present().map_err(|e| at(&e))
}
