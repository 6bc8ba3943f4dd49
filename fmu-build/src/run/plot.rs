//! One PNG per scenario, like the article's figures: the reference and both controllers'
//! theta (with the 2 % settling band, and a rig run's model twin), the voltage u (with u_max
//! when it comes near), the integral eps, and the disturbances the scenario applies on an
//! axis of their own. The title and subtitle say what ran (`config::RunConfig::title`); the
//! legends sit in a margin right of the data.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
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
        Controller::LqiAw => RGBColor(44, 160, 44),
    }
}

/// The controller as the tables and plots name it.
pub fn label(c: Controller) -> &'static str {
    match c {
        Controller::Lqi => "LQI",
        Controller::LqRvi => "LQ-RVI",
        Controller::LqiAw => "LQI-AW",
    }
}

/// The controllers' saturation, V (the presets' u_max).
const U_MAX: f64 = 12.0;
/// Width of the legend margin, px.
const LEGEND: u32 = 150;
/// Width of the image, px.
const WIDTH: u32 = 1100;
/// Space kept free left and right of a title line, px.
pub const TITLE_MARGIN: u32 = 10;

/// `text` broken at spaces into lines that each fit `width` pixels in `font` (a word longer
/// than a line gets a line of its own).
pub fn wrap(text: &str, font: &FontDesc, width: u32) -> Vec<String> {
    let fits = |s: &str| font.box_size(s).map_or(true, |(w, _)| w <= width);
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if fits(&candidate) || line.is_empty() {
            line = candidate;
        } else {
            lines.push(std::mem::take(&mut line));
            line = word.to_string();
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// One line of a panel: points, colour, width, dashed, legend label.
struct Line {
    points: Vec<(f64, f64)>,
    colour: RGBAColor,
    width: u32,
    dashed: bool,
    label: String,
}

/// Draws `path` from the runs of one scenario, with a title and a subtitle saying what ran.
pub fn plot(path: &Path, title: &(String, String), runs: &[&RunResult]) -> Result<(), String> {
    fonts();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let disturbed = runs.first().map(|r| disturbances(&r.trace)).unwrap_or_default();
    // A rig run's models: the rig minus each, on a panel of its own (where the lines coincide
    // on the theta panel, the difference still shows).
    let differences = model_differences(runs);
    let panels = 3 + usize::from(!disturbed.is_empty()) + usize::from(!differences.is_empty());
    let height = 1000 + 250 * (panels as u32 - 3);
    let head_font = FontDesc::new(FontFamily::SansSerif, 20.0, FontStyle::Normal);
    let sub_font = FontDesc::new(FontFamily::SansSerif, 14.0, FontStyle::Normal);
    let head = wrap(&title.0, &head_font, WIDTH - 2 * TITLE_MARGIN);
    let sub = wrap(&title.1, &sub_font, WIDTH - 2 * TITLE_MARGIN);
    let top_height = 8 + 24 * head.len() as u32 + 18 * sub.len() as u32 + 8;
    let root = BitMapBackend::new(path, (WIDTH, height + top_height - 60)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (top, rest) = root.split_vertically(top_height);
    let mut y = 8;
    for (lines, font, step) in [(&head, &head_font, 24), (&sub, &sub_font, 18)] {
        for line in lines {
            let w = font.box_size(line).map_or(0, |(w, _)| w);
            let x = (WIDTH.saturating_sub(w) / 2) as i32;
            top.draw_text(line, &font.color(&BLACK), (x, y)).map_err(|e| err(&e))?;
            y += step;
        }
    }
    let areas = rest.split_evenly((panels, 1));
    let t_end = runs.iter().filter_map(|r| r.trace.last()).map(|r| r[0]).fold(0.0, f64::max).max(1e-3);
    let deg = 1f64.to_degrees();
    // theta: the controllers, the model twins of a rig run, then the reference and its band on top.
    let mut theta: Vec<Line> = runs
        .iter()
        .map(|r| line(&r.trace, "theta", deg, colour(r.controller).into(), 2, label(r.controller)))
        .collect();
    // The models beside a rig run, dashed over the rig's line in a darker and a lighter shade
    // of its colour, so that they stay visible where they coincide with it.
    for r in runs {
        for (col, name, shade) in
            [("theta_model", "linear model", 0.45), ("theta_model_rig_like", "rig-like model", 1.6)]
        {
            let c = colour(r.controller);
            let twin = line(&r.trace, col, deg, scale(c, shade).into(), 2, &format!("{} {name}", label(r.controller)));
            if !twin.points.is_empty() {
                theta.push(Line { dashed: true, ..twin });
            }
        }
    }
    // A run cut short: where it stopped.
    for r in runs {
        if let super::End::Stopped { t, .. } = &r.end {
            let (lo, hi) = theta
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.1))
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
            if lo <= hi {
                theta.push(Line {
                    points: vec![(*t, lo), (*t, hi)],
                    colour: RGBColor(200, 0, 0).into(),
                    width: 2,
                    dashed: true,
                    label: format!("{} PARTIAL: stopped at {:.2} s", label(r.controller), t),
                });
            }
        }
    }
    if let Some(r) = runs.first() {
        let reference = line(&r.trace, "theta_ref", deg, BLACK.into(), 1, "reference");
        let band = |sign: f64| Line {
            points: reference.points.iter().map(|&(t, v)| (t, v * (1.0 + sign * 0.02))).collect(),
            colour: RGBColor(120, 120, 120).into(),
            width: 1,
            dashed: true,
            label: if sign > 0.0 { "2 % band".into() } else { String::new() },
        };
        theta.push(band(1.0));
        theta.push(band(-1.0));
        theta.push(reference);
    }
    panel(&areas[0], "theta [deg]", t_end, theta, None).map_err(|e| err(&e))?;
    let u: Vec<Line> =
        runs.iter().map(|r| line(&r.trace, "u", 1.0, colour(r.controller).into(), 2, label(r.controller))).collect();
    let near = u.iter().flat_map(|l| l.points.iter()).any(|p| p.1.abs() > 0.8 * U_MAX);
    panel(&areas[1], "u [V]", t_end, u, near.then_some(U_MAX)).map_err(|e| err(&e))?;
    let eps: Vec<Line> =
        runs.iter().map(|r| line(&r.trace, "eps", deg, colour(r.controller).into(), 2, label(r.controller))).collect();
    panel(&areas[2], "eps [deg s]", t_end, eps, None).map_err(|e| err(&e))?;
    let mut next = 3;
    if !differences.is_empty() {
        panel(&areas[next], "rig - model [deg]", t_end, differences, None).map_err(|e| err(&e))?;
        next += 1;
    }
    if !disturbed.is_empty() {
        panel(&areas[next], "disturbance", t_end, disturbed, None).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

/// `c` darker (factor < 1) or lighter (> 1, towards white).
fn scale(c: RGBColor, f: f64) -> RGBColor {
    let ch = |v: u8| {
        let v = f64::from(v);
        let out = if f <= 1.0 { v * f } else { v + (255.0 - v) * (f - 1.0).min(1.0) * 0.6 };
        out.round().clamp(0.0, 255.0) as u8
    };
    RGBColor(ch(c.0), ch(c.1), ch(c.2))
}

/// theta_rig - theta_model of each model beside each rig run, deg.
fn model_differences(runs: &[&RunResult]) -> Vec<Line> {
    let mut out = Vec::new();
    for r in runs {
        let theta = r.trace.column("theta");
        for (col, name, shade, dashed) in
            [("theta_model", "linear model", 0.45, false), ("theta_model_rig_like", "rig-like model", 1.6, true)]
        {
            let model = r.trace.column(col);
            if model.is_empty() {
                continue;
            }
            let mut diff = Trace::new(vec!["t", "d"]);
            for ((t, a), b) in r.trace.column("t").iter().zip(&theta).zip(&model) {
                diff.push(&[*t, a - b]);
            }
            let c = scale(colour(r.controller), shade);
            let l = line(&diff, "d", 1f64.to_degrees(), c.into(), 2, &format!("{} - {name}", label(r.controller)));
            out.push(Line { dashed, ..l });
        }
    }
    out
}

/// The scenario's disturbances that are not zero throughout, each in its own unit.
fn disturbances(trace: &Trace) -> Vec<Line> {
    [
        ("u_dist", "u_dist [V]", 1.0, RGBColor(148, 103, 189)),
        ("tau_d", "tau_d [N m]", 1.0, RGBColor(140, 86, 75)),
        ("e_noise", "e_noise [deg]", 1f64.to_degrees(), RGBColor(44, 160, 44)),
    ]
    .into_iter()
    .map(|(col, name, scale, c)| line(trace, col, scale, c.into(), 2, name))
    .filter(|l| l.points.iter().any(|p| p.1 != 0.0))
    .collect()
}

/// (t, scale * column) of a trace, at most ~3000 buckets: each bucket of samples gives its
/// smallest and largest value in the order they came, so a chattering sampled signal is drawn
/// as its unbroken envelope, not as the dots that taking every Nth sample would leave.
fn line(trace: &Trace, col: &str, scale: f64, colour: RGBAColor, width: u32, label: &str) -> Line {
    let t = trace.column("t");
    let v = trace.column(col);
    let every = (t.len() / 3000).max(1);
    let mut points = Vec::with_capacity(2 * t.len() / every + 2);
    for (tb, vb) in t.chunks(every).zip(v.chunks(every)) {
        let lo = (0..vb.len()).min_by(|&a, &b| vb[a].total_cmp(&vb[b]));
        let hi = (0..vb.len()).max_by(|&a, &b| vb[a].total_cmp(&vb[b]));
        let (Some(lo), Some(hi)) = (lo, hi) else { continue };
        let (first, second) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        points.push((tb[first], vb[first] * scale));
        if second != first {
            points.push((tb[second], vb[second] * scale));
        }
    }
    Line { points, colour, width, dashed: false, label: label.to_string() }
}

type Err = DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

/// One panel: the lines over [0, t_end], a ±`limit` line when given, the legend right of it.
fn panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    ylabel: &str,
    t_end: f64,
    lines: Vec<Line>,
    limit: Option<f64>,
) -> Result<(), Err> {
    let mut values: Vec<f64> =
        lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)).filter(|v| v.is_finite()).collect();
    if let Some(m) = limit {
        // The limit on the side(s) the signal reaches towards.
        let sides: Vec<f64> = [m, -m].into_iter().filter(|v| values.iter().any(|x| x.signum() == v.signum())).collect();
        values.extend(sides);
    }
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    // Nothing finite to draw (a run that failed at once): a unit range, not an endless axis.
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (-1.0, 1.0) };
    let pad = ((hi - lo) * 0.05).max(1e-3);
    let (plot_area, legend_area) = area.split_horizontally(area.dim_in_pixel().0 - LEGEND);
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))?;
    chart.configure_mesh().x_desc("t [s]").y_desc(ylabel).draw()?;
    let mut legend: Vec<(String, RGBAColor, u32, bool)> = Vec::new();
    if let Some(m) = limit {
        for v in [m, -m] {
            chart.draw_series(DashedLineSeries::new(
                vec![(0.0, v), (t_end, v)],
                6,
                4,
                RGBColor(230, 120, 0).stroke_width(1),
            ))?;
        }
        legend.push((format!("±u_max ({m} V)"), RGBColor(230, 120, 0).into(), 1, true));
    }
    for l in lines {
        let style = l.colour.stroke_width(l.width);
        if l.dashed {
            chart.draw_series(DashedLineSeries::new(l.points, 6, 4, style))?;
        } else if l.width > 1 {
            // Segment by segment: plotters joins a thick polyline with miters, which a
            // chattering signal (u reversing every sample) turns into spikes far outside the panel.
            chart.draw_series(l.points.windows(2).map(|w| PathElement::new(vec![w[0], w[1]], style)))?;
        } else {
            chart.draw_series(LineSeries::new(l.points, style))?;
        }
        if !l.label.is_empty() {
            legend.push((l.label, l.colour, l.width, l.dashed));
        }
    }
    for (i, (text, c, w, dashed)) in legend.iter().enumerate() {
        let y = 20 + 18 * i as i32;
        let style = c.stroke_width(*w);
        if *dashed {
            legend_area.draw(&PathElement::new(vec![(5, y), (11, y)], style))?;
            legend_area.draw(&PathElement::new(vec![(15, y), (21, y)], style))?;
        } else {
            legend_area.draw(&PathElement::new(vec![(5, y), (21, y)], style))?;
        }
        legend_area.draw(&Text::new(text.clone(), (27, y - 7), ("sans-serif", 13).into_font()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The title's rendered pixels, read back from the PNG: no text in the margins at either
    /// edge, and a title too long for one line wrapped onto several.
    #[test]
    fn a_long_title_wraps_inside_the_image() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("plot.png");
        let long = "Scenario A | rig-like model, plant.tau_c=0.03, plant.v_db=0.5 | jacobi | increment | LQI the \
                    calibrated preset's (sign-corrected published), LQ-RVI Riccati design from tuned Q and R"
            .to_string();
        let sub = ["lqrvi.q_th=50.12 (tuned)"; 12].join(" ");
        plot(&path, &(long.clone(), sub.clone()), &[]).expect("plot");
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).expect("png")));
        let mut reader = decoder.read_info().expect("png header");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("png frame");
        let (w, bpp) = (info.width as usize, info.line_size / info.width as usize);
        let font = |size| FontDesc::new(FontFamily::SansSerif, size, FontStyle::Normal);
        fonts();
        let lines = wrap(&long, &font(20.0), WIDTH - 2 * TITLE_MARGIN).len()
            + wrap(&sub, &font(14.0), WIDTH - 2 * TITLE_MARGIN).len();
        assert!(lines >= 4, "{lines} lines");
        let band = 8 + 24 * 2 + 18 * 2;
        let ink = |x: usize, y: usize| buf[y * info.line_size + x * bpp..][..3].iter().any(|&c| c < 200);
        let inked: Vec<usize> = (0..band).filter(|&y| (0..w).any(|x| ink(x, y))).collect();
        assert!(inked.len() > 4 * 8, "the title's lines are drawn: {} inked rows", inked.len());
        for y in 0..band {
            for x in (0..TITLE_MARGIN as usize / 2).chain(w - TITLE_MARGIN as usize / 2..w) {
                assert!(!ink(x, y), "text at the image's edge: pixel ({x}, {y})");
            }
        }
    }
}
